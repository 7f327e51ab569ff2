find_package(benchmark REQUIRED)
add_executable(deltabench_perf perf_main.cc)
target_link_libraries(deltabench_perf PRIVATE deltabench::bench deltabench::options benchmark::benchmark)
