find_package(benchmark REQUIRED)
add_executable(deltabench_perf perf_main.cc physics_perf.cc episode_perf.cc batch_perf.cc solver_perf.cc)
target_link_libraries(deltabench_perf PRIVATE deltabench::montecarlo deltabench::physics deltabench::options benchmark::benchmark)

# time per headless snapshot (bench/render: EGL, read-back, PNG); built with the renderer
if(TARGET deltabench_render)
  add_executable(deltabench_render_perf render_perf.cc)
  target_link_libraries(deltabench_render_perf
    PRIVATE deltabench::render deltabench::physics deltabench::options benchmark::benchmark)
endif()
