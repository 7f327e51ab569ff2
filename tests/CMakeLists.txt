# Closed-loop, reproducibility, CLI and config-error tests (module unit tests live in
# <module>/test/). Tests run with the repository root as working directory.

deltabench_test(config_test SOURCES config_test.cc DEPS deltabench::bench LABELS cli)

deltabench_test(cli_test SOURCES cli_test.cc DEPS deltabench::bench LABELS cli)
target_compile_definitions(cli_test PRIVATE DELTABENCH_BINARY="$<TARGET_FILE:deltabench>")
add_dependencies(cli_test deltabench)

deltabench_test(closed_loop_test SOURCES closed_loop_test.cc DEPS deltabench::bench
  LABELS closed_loop)

deltabench_test(run_cli_test SOURCES run_cli_test.cc DEPS deltabench::bench LABELS cli)

if(TARGET deltabench_render)
  deltabench_test(snapshot_cli_test SOURCES snapshot_cli_test.cc
    DEPS deltabench::bench deltabench::render LABELS render)
endif()

if(TARGET deltabench_viewer)
  deltabench_test(viewer_test SOURCES viewer_test.cc
    DEPS deltabench::viewer deltabench::bench deltabench::render LABELS viewer)
  target_compile_definitions(viewer_test PRIVATE DELTABENCH_BINARY="$<TARGET_FILE:deltabench>")
  add_dependencies(viewer_test deltabench)
endif()

deltabench_test(wind_cli_test SOURCES wind_cli_test.cc DEPS deltabench::bench LABELS cli)

deltabench_test(events_test SOURCES events_test.cc DEPS deltabench::bench LABELS cli closed_loop)

# Monte Carlo: randomisation, batches (worker processes, resume, CRN), sweeps.
deltabench_test(randomize_test SOURCES randomize_test.cc DEPS deltabench::bench LABELS unit)
deltabench_test(batch_test SOURCES batch_test.cc DEPS deltabench::bench LABELS cli)
deltabench_test(sweep_test SOURCES sweep_test.cc DEPS deltabench::bench LABELS cli)
