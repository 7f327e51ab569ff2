deltabench_module(bench
  SOURCES
    batch.cc
    cli.cc
    cmd_batch.cc
    cmd_kin.cc
    cmd_merge.cc
    cmd_reproduce.cc
    cmd_run.cc
    cmd_sim.cc
    cmd_snapshot.cc
    cmd_sweep.cc
    cmd_view.cc
    cmd_wind.cc
    csv_writer.cc
    episode.cc
    events.cc
    flight_params.cc
    ini.cc
    mpi_batch.cc
    options.cc
    outputs.cc
    params.cc
    plot.cc
    plugin_controller.cc
    randomize.cc
    reproduce.cc
    scenario.cc
    scenario_params.cc
    snapshots.cc
    shard.cc
    stats.cc
    subprocess.cc
    sweep.cc
    version.cc
    wind_params.cc
  PUBLIC_DEPS deltabench::physics deltabench::control deltabench::wind deltabench::payloads
    Boost::program_options nlohmann_json::nlohmann_json)

# controller plug-ins are loaded with dlopen (bench/plugin_controller.cc)
target_link_libraries(deltabench_bench PRIVATE ${CMAKE_DL_LIBS})

# optional MPI component: `mpirun -np N deltabench batch ...` (bench/mpi_batch.cc)
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(deltabench_bench PRIVATE MPI::MPI_CXX)
  target_compile_definitions(deltabench_bench PRIVATE DELTABENCH_HAVE_MPI=1)
  message(STATUS "deltabench: MPI component on (MPI ${MPI_CXX_VERSION})")
else()
  message(STATUS "deltabench: MPI component off (no MPI found; install libopenmpi-dev)")
endif()

add_executable(deltabench main.cc)
target_link_libraries(deltabench PRIVATE deltabench::bench deltabench::options)

add_subdirectory(render)
if(TARGET deltabench_render)
  target_link_libraries(deltabench_bench PRIVATE deltabench::render)
  target_compile_definitions(deltabench_bench PRIVATE DELTABENCH_HAVE_RENDER=1)
endif()

add_subdirectory(viewer)
if(TARGET deltabench_viewer)
  target_link_libraries(deltabench_bench PRIVATE deltabench::viewer)
  target_compile_definitions(deltabench_bench PRIVATE DELTABENCH_HAVE_VIEWER=1)
endif()

if(DELTABENCH_BUILD_BENCHMARKS)
  add_subdirectory(perf)
endif()

target_compile_definitions(deltabench_bench PRIVATE
  DELTABENCH_VERSION="${PROJECT_VERSION}"
  DELTABENCH_BUILD_TYPE="$<IF:$<BOOL:${CMAKE_BUILD_TYPE}>,${CMAKE_BUILD_TYPE},unknown>")

deltabench_test(bench_stats_test SOURCES test/stats_test.cc DEPS deltabench::bench LABELS unit)
