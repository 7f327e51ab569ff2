# Statistics: summaries and their confidence intervals, quantiles, paired comparisons,
# distributions, and the Saltelli / Sobol sensitivity estimators with their bootstrap.
# Below every other room of the bench: it includes nothing of the bench (common only).
deltabench_module(stats
  SOURCES
    sobol.cc
    stats.cc
  PUBLIC_DEPS deltabench::common
  PRIVATE_DEPS Boost::headers)

# the estimators on inputs with known answers (one executable: one link)
deltabench_test(stats_test SOURCES test/sobol_test.cc test/stats_test.cc
  DEPS deltabench::stats LABELS unit)
