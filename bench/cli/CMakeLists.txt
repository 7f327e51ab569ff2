# The commands: one file per command (cmd_<name>.cc), option parsing and help, and the
# `deltabench` executable.
deltabench_module(cli
  SOURCES
    cli.cc
    cmd_batch.cc
    cmd_configs.cc
    cmd_demo.cc
    cmd_envelope.cc
    cmd_falsify.cc
    cmd_keys.cc
    cmd_kin.cc
    cmd_merge.cc
    cmd_reproduce.cc
    cmd_run.cc
    cmd_sensitivity.cc
    cmd_sim.cc
    cmd_snapshot.cc
    cmd_sweep.cc
    cmd_view.cc
    cmd_wind.cc
    interrupt.cc
    mc_options.cc
    options.cc
    snapshot_options.cc
  PUBLIC_DEPS deltabench::snapshot deltabench::studies deltabench::montecarlo
    Boost::program_options)
if(TARGET deltabench_viewer)
  target_link_libraries(deltabench_cli PRIVATE deltabench::viewer)
  target_compile_definitions(deltabench_cli PRIVATE DELTABENCH_HAVE_VIEWER=1)
endif()

add_executable(deltabench main.cc)
target_link_libraries(deltabench PRIVATE deltabench::cli deltabench::options)
# the binary stays where the README says: build/<preset>/bench/deltabench
set_target_properties(deltabench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

deltabench_test(cli_test SOURCES test/cli_test.cc DEPS deltabench::cli LABELS cli)
if(DELTABENCH_BUILD_TESTS)
  target_compile_definitions(cli_test PRIVATE DELTABENCH_BINARY="$<TARGET_FILE:deltabench>")
  add_dependencies(cli_test deltabench)
endif()
deltabench_test(cli_run_test SOURCES test/run_cli_test.cc DEPS deltabench::cli LABELS cli)
deltabench_test(cli_wind_test SOURCES test/wind_cli_test.cc DEPS deltabench::cli LABELS cli)
# batches, sweeps and reproduce through the command line (they fly short episodes)
deltabench_test(cli_batch_test SOURCES test/batch_test.cc DEPS deltabench::cli LABELS cli)
deltabench_test(cli_reproduce_test SOURCES test/reproduce_cli_test.cc DEPS deltabench::cli
  LABELS cli)
deltabench_test(cli_sweep_test SOURCES test/sweep_test.cc DEPS deltabench::cli LABELS cli)
# beyond one machine: scheduler array shards and MPI ranks (skipped without mpirun / MPI)
deltabench_test(cli_shard_test SOURCES test/shard_test.cc DEPS deltabench::cli LABELS cli)
deltabench_test(cli_mpi_test SOURCES test/mpi_test.cc DEPS deltabench::montecarlo LABELS cli)
if(DELTABENCH_BUILD_TESTS)
  target_compile_definitions(cli_mpi_test PRIVATE DELTABENCH_BINARY="$<TARGET_FILE:deltabench>")
  add_dependencies(cli_mpi_test deltabench)
endif()
# the analyses end to end through the command line (flies short episodes)
deltabench_test(cli_analysis_test SOURCES test/analysis_cli_test.cc DEPS deltabench::cli
  LABELS cli)
if(TARGET deltabench_render AND DELTABENCH_BUILD_TESTS)
  deltabench_test(cli_snapshot_test SOURCES test/snapshot_cli_test.cc
    DEPS deltabench::cli deltabench::render LABELS render)
  target_compile_definitions(cli_snapshot_test PRIVATE DELTABENCH_BINARY="$<TARGET_FILE:deltabench>")
  add_dependencies(cli_snapshot_test deltabench)
endif()
# the command-line ends of the lower rooms' tests: bad configs (bench/scenario/test), events
# and controller plug-ins (bench/episode/test) through run, batch and keys
deltabench_test(cli_config_test SOURCES test/config_cli_test.cc DEPS deltabench::cli LABELS cli)
deltabench_test(cli_events_test SOURCES test/events_cli_test.cc DEPS deltabench::cli
  LABELS closed_loop)
deltabench_test(cli_plugin_test SOURCES test/plugin_cli_test.cc DEPS deltabench::cli LABELS cli)
if(DELTABENCH_BUILD_TESTS)
  target_compile_definitions(cli_plugin_test PRIVATE ${DELTABENCH_PLUGIN_DEFINITIONS})
  add_dependencies(cli_plugin_test ${DELTABENCH_TEST_PLUGINS})
endif()
