find_package(benchmark REQUIRED)
add_executable(deltabench_perf perf_main.cc physics_perf.cc episode_perf.cc)
target_link_libraries(deltabench_perf PRIVATE deltabench::bench deltabench::physics deltabench::options benchmark::benchmark)
