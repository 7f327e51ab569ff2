# Files and tools: durable writes, output directories (locks, kinds), the process boundary
# for untrusted code, CSV, gnuplot plots, external programs, the version, the directory of the
# shipped files (configs/ ... under <prefix>/share/deltabench once installed).
deltabench_module(io
  SOURCES
    atomic_file.cc
    child_process.cc
    csv.cc
    data_dir.cc
    output_dir.cc
    plot.cc
    subprocess.cc
    version.cc
  PUBLIC_DEPS deltabench::common)
target_compile_definitions(deltabench_io PRIVATE
  DELTABENCH_VERSION="${PROJECT_VERSION}"
  DELTABENCH_BIN_TO_DATA="${DELTABENCH_BIN_TO_DATA}"
  DELTABENCH_BUILD_TYPE="$<IF:$<BOOL:${CMAKE_BUILD_TYPE}>,${CMAKE_BUILD_TYPE},unknown>")

deltabench_test(io_test
  SOURCES test/atomic_file_test.cc test/csv_test.cc test/output_dir_test.cc test/plot_test.cc
    test/process_test.cc
  DEPS deltabench::io)
if(DELTABENCH_BUILD_TESTS)
  # atomic_file_test's own fsync finds libc's with dlsym
  target_link_libraries(io_test PRIVATE ${CMAKE_DL_LIBS})
endif()
