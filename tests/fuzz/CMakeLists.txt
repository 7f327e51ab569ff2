# Fuzz targets (libFuzzer, clang): the INI reader, the --set parser and the event parser,
# each checking that bad input of any shape is an InputError and nothing else; the
# episodes.csv reader (a malformed file is a std::runtime_error) and a shard's manifest and
# episodes.csv as merge reads them (an InputError). Built when
# DELTABENCH_FUZZ is on (the `fuzz` preset); `make fuzz` builds and runs them.
#
# What is fuzzed, the rooms that read what a user types or a batch left on disk (common:
# numbers as text; io; scenario: the INI reader, --set, events, the parameter table;
# montecarlo: the episode table, the shards' merge), is compiled with coverage
# for libFuzzer, AddressSanitizer and UBSan at -O1. The rooms below them that the scenario
# checks call (wind, payloads, kinematics, estimator, control, physics: Eigen and Bullet,
# most of the build time) are compiled plainly at -O0 (the preset's flags), so that the fuzz
# build costs CI a fraction of a sanitized build of everything.
set(DELTABENCH_FUZZ_FLAGS -O1 -gline-tables-only -fsanitize=fuzzer-no-link,address,undefined
  -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
foreach(room IN ITEMS common io scenario montecarlo)
  target_compile_options(deltabench_${room} PRIVATE ${DELTABENCH_FUZZ_FLAGS})
endforeach()
foreach(target IN ITEMS ini set event)
  add_executable(fuzz_${target} fuzz_${target}.cc)
  target_compile_options(fuzz_${target} PRIVATE ${DELTABENCH_FUZZ_FLAGS})
  target_link_libraries(fuzz_${target} PRIVATE deltabench::options deltabench::scenario)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
foreach(target IN ITEMS episodes merge)
  add_executable(fuzz_${target} fuzz_${target}.cc)
  target_compile_options(fuzz_${target} PRIVATE ${DELTABENCH_FUZZ_FLAGS})
  target_link_libraries(fuzz_${target} PRIVATE deltabench::options deltabench::montecarlo)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
