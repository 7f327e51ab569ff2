deltabench_module(bench
  SOURCES
    version.cc
  PUBLIC_DEPS deltabench::physics deltabench::control deltabench::wind deltabench::payloads
    Boost::program_options nlohmann_json::nlohmann_json)

add_executable(deltabench main.cc)
target_link_libraries(deltabench PRIVATE deltabench::bench deltabench::options)

if(DELTABENCH_BUILD_BENCHMARKS)
  add_subdirectory(perf)
endif()

target_compile_definitions(deltabench_bench PRIVATE
  DELTABENCH_VERSION="${PROJECT_VERSION}"
  DELTABENCH_BUILD_TYPE="$<IF:$<BOOL:${CMAKE_BUILD_TYPE}>,${CMAKE_BUILD_TYPE},unknown>")
