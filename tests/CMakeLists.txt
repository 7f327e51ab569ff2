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

# The fault-injection suite (tests/faults/): the deltabench binary under failing writes,
# fsyncs and renames (an LD_PRELOAD shim built here) of run, batch, sweep, merge, reproduce,
# sensitivity, envelope, falsify and snapshot --video, kills at every rename of a batch,
# workers killed from outside, controllers that loop, crash or exit, concurrent commands,
# re-runs over an earlier run or sweep and output directories of another kind.
add_library(fault_shim MODULE faults/fault_shim.c)
target_link_libraries(fault_shim PRIVATE ${CMAKE_DL_LIBS})
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(fault_shim PRIVATE -Wall -Wextra)
endif()
deltabench_test(faults_test SOURCES faults/faults_test.cc DEPS nlohmann_json::nlohmann_json
  LABELS faults)
target_include_directories(faults_test PRIVATE ${DELTABENCH_ROOT})
target_compile_definitions(faults_test PRIVATE ${DELTABENCH_PLUGIN_DEFINITIONS}
  DELTABENCH_BINARY="$<TARGET_FILE:deltabench>"
  DELTABENCH_FAULT_SHIM="$<TARGET_FILE:fault_shim>")
add_dependencies(faults_test deltabench fault_shim ${DELTABENCH_TEST_PLUGINS})
