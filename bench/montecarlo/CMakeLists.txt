# Monte Carlo: randomisation, the worker pool, the episode table and batch summary, shards,
# MPI ranks, sweeps, the reference study's experiments (the statistics are bench/stats/).
deltabench_module(montecarlo
  SOURCES
    batch.cc
    design.cc
    batch_summary.cc
    episode_table.cc
    mpi_batch.cc
    randomize.cc
    reproduce.cc
    shard.cc
    sweep.cc
    worker_pool.cc
  PUBLIC_DEPS deltabench::episode deltabench::stats)

# optional MPI component: `mpirun -np N deltabench batch ...` (mpi_batch.cc)
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(deltabench_montecarlo PRIVATE MPI::MPI_CXX)
  target_compile_definitions(deltabench_montecarlo PRIVATE DELTABENCH_HAVE_MPI=1)
  message(STATUS "deltabench: MPI component on (MPI ${MPI_CXX_VERSION})")
else()
  message(STATUS "deltabench: MPI component off (no MPI found; install libopenmpi-dev)")
endif()

deltabench_test(montecarlo_reproduce_reach_test SOURCES test/reproduce_reach_test.cc
  DEPS deltabench::montecarlo LABELS unit)
deltabench_test(montecarlo_randomize_test SOURCES test/randomize_test.cc
  DEPS deltabench::montecarlo LABELS unit)
deltabench_test(montecarlo_batch_test SOURCES test/batch_test.cc DEPS deltabench::cli
  LABELS cli)
deltabench_test(montecarlo_reproduce_cli_test SOURCES test/reproduce_cli_test.cc
  DEPS deltabench::cli LABELS cli)
deltabench_test(montecarlo_sweep_test SOURCES test/sweep_test.cc DEPS deltabench::cli
  LABELS cli)
# beyond one machine: scheduler array shards and MPI ranks (skipped without mpirun / MPI)
deltabench_test(montecarlo_shard_test SOURCES test/shard_test.cc DEPS deltabench::cli
  LABELS cli)
deltabench_test(montecarlo_mpi_test SOURCES test/mpi_test.cc DEPS deltabench::montecarlo
  LABELS cli)
if(DELTABENCH_BUILD_TESTS)
  target_compile_definitions(montecarlo_mpi_test PRIVATE DELTABENCH_BINARY="$<TARGET_FILE:deltabench>")
  add_dependencies(montecarlo_mpi_test deltabench)
endif()
