# Closed-loop, reproducibility, CLI and config-error tests (module unit tests live in
# <module>/test/). Tests run with the repository root as working directory.

deltabench_test(config_test SOURCES config_test.cc DEPS deltabench::bench LABELS cli)

deltabench_test(cli_test SOURCES cli_test.cc DEPS deltabench::bench LABELS cli)
target_compile_definitions(cli_test PRIVATE DELTABENCH_BINARY="$<TARGET_FILE:deltabench>")
add_dependencies(cli_test deltabench)

deltabench_test(closed_loop_test SOURCES closed_loop_test.cc DEPS deltabench::bench
  LABELS closed_loop)

deltabench_test(constant_wind_test SOURCES constant_wind_test.cc DEPS deltabench::bench
  LABELS closed_loop)

deltabench_test(run_cli_test SOURCES run_cli_test.cc DEPS deltabench::bench LABELS cli)

if(TARGET deltabench_render)
  deltabench_test(snapshot_cli_test SOURCES snapshot_cli_test.cc
    DEPS deltabench::bench deltabench::render LABELS render)
  target_compile_definitions(snapshot_cli_test PRIVATE DELTABENCH_BINARY="$<TARGET_FILE:deltabench>")
  add_dependencies(snapshot_cli_test deltabench)
endif()

if(TARGET deltabench_viewer)
  deltabench_test(viewer_test SOURCES viewer_test.cc
    DEPS deltabench::viewer deltabench::bench deltabench::render LABELS viewer)
  target_compile_definitions(viewer_test PRIVATE DELTABENCH_BINARY="$<TARGET_FILE:deltabench>")
  add_dependencies(viewer_test deltabench)
endif()

deltabench_test(wind_cli_test SOURCES wind_cli_test.cc DEPS deltabench::bench LABELS cli)

deltabench_test(events_test SOURCES events_test.cc DEPS deltabench::bench LABELS closed_loop)

# Monte Carlo: randomisation, batches (worker processes, resume, CRN), sweeps.
deltabench_test(randomize_test SOURCES randomize_test.cc DEPS deltabench::bench LABELS unit)
deltabench_test(batch_test SOURCES batch_test.cc DEPS deltabench::bench LABELS cli)
deltabench_test(sweep_test SOURCES sweep_test.cc DEPS deltabench::bench LABELS cli)
# Beyond one machine: scheduler array shards and MPI ranks (skipped without mpirun / MPI).
deltabench_test(shard_test SOURCES shard_test.cc DEPS deltabench::bench LABELS cli)
deltabench_test(mpi_test SOURCES mpi_test.cc DEPS deltabench::bench LABELS cli)
target_compile_definitions(mpi_test PRIVATE DELTABENCH_BINARY="$<TARGET_FILE:deltabench>")
add_dependencies(mpi_test deltabench)

# Controllers under test: the example plug-in (its own CMake project, built here) and tiny
# broken plug-ins for the error paths, all plain C against control/plugin_abi.h.
enable_language(C)
add_subdirectory(${DELTABENCH_ROOT}/examples/controller_plugin
  ${CMAKE_CURRENT_BINARY_DIR}/examples/controller_plugin)
set(DELTABENCH_BROKEN_PLUGINS MISSING_UPDATE ABI_VERSION NAN ERROR)
foreach(kind IN LISTS DELTABENCH_BROKEN_PLUGINS)
  string(TOLOWER ${kind} lower)
  add_library(broken_${lower} MODULE plugins/broken_plugin.c)
  target_include_directories(broken_${lower} PRIVATE ${DELTABENCH_ROOT})
  target_compile_definitions(broken_${lower} PRIVATE BROKEN_${kind}=1)
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(broken_${lower} PRIVATE -Wall -Wextra)
  endif()
  target_link_libraries(broken_${lower} PRIVATE m)
endforeach()
set(DELTABENCH_PLUGIN_DEFINITIONS
  DELTABENCH_EXAMPLE_PLUGIN="$<TARGET_FILE:pd_controller>"
  DELTABENCH_BROKEN_MISSING_UPDATE="$<TARGET_FILE:broken_missing_update>"
  DELTABENCH_BROKEN_ABI_VERSION="$<TARGET_FILE:broken_abi_version>"
  DELTABENCH_BROKEN_NAN="$<TARGET_FILE:broken_nan>"
  DELTABENCH_BROKEN_ERROR="$<TARGET_FILE:broken_error>")

deltabench_test(controllers_test SOURCES controllers_test.cc DEPS deltabench::bench
  LABELS closed_loop)
target_compile_definitions(controllers_test PRIVATE ${DELTABENCH_PLUGIN_DEFINITIONS})
add_dependencies(controllers_test pd_controller)

deltabench_test(plugin_test SOURCES plugin_test.cc DEPS deltabench::bench LABELS cli)
target_compile_definitions(plugin_test PRIVATE ${DELTABENCH_PLUGIN_DEFINITIONS})
add_dependencies(plugin_test pd_controller broken_missing_update broken_abi_version broken_nan
  broken_error)
