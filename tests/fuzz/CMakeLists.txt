# Fuzz targets (libFuzzer, clang): the INI reader, the --set parser and the event parser,
# each checking that bad input of any shape is an InputError and nothing else. Built when
# DELTABENCH_FUZZ is on (the `fuzz` preset: clang, every module instrumented with
# -fsanitize=fuzzer-no-link,address,undefined); `make fuzz` builds and runs them.
foreach(target IN ITEMS ini set event)
  add_executable(fuzz_${target} fuzz_${target}.cc)
  target_link_libraries(fuzz_${target} PRIVATE deltabench::options deltabench::scenario)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
