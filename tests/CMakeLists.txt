# Closed-loop tests across the modules: every controller flies (tests of one module or one
# bench room sit in <module>/test/ and bench/<room>/test/). Tests run with the repository
# root as working directory; tests/test_support.h has the helpers they share.
deltabench_test(closed_loop_test SOURCES closed_loop_test.cc DEPS deltabench::episode
  LABELS closed_loop)

deltabench_test(constant_wind_test SOURCES constant_wind_test.cc DEPS deltabench::episode
  LABELS closed_loop)

deltabench_test(controllers_test SOURCES controllers_test.cc DEPS deltabench::cli
  LABELS closed_loop)
target_compile_definitions(controllers_test PRIVATE ${DELTABENCH_PLUGIN_DEFINITIONS})
add_dependencies(controllers_test pd_controller)

deltabench_test(shipped_scenarios_test SOURCES shipped_scenarios_test.cc DEPS deltabench::episode
  LABELS closed_loop)

deltabench_test(trimmed_start_test SOURCES trimmed_start_test.cc DEPS deltabench::episode
  LABELS closed_loop)
