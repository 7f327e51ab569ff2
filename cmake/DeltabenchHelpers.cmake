# Helpers shared by every module: a warnings target, a module library and its tests.

add_library(deltabench_options INTERFACE)
add_library(deltabench::options ALIAS deltabench_options)
target_compile_features(deltabench_options INTERFACE cxx_std_17)
target_compile_options(deltabench_options INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wconversion -Wno-sign-conversion>)
# warnings are errors for the project's own code where DELTABENCH_WERROR is on (CI sets it)
option(DELTABENCH_WERROR "treat compiler warnings in the project's own code as errors" OFF)
if(DELTABENCH_WERROR)
  target_compile_options(deltabench_options INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-Werror>)
endif()
set(DELTABENCH_ROOT ${CMAKE_CURRENT_LIST_DIR}/..)

# deltabench_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# A static library deltabench_<NAME> (alias deltabench::<NAME>); headers are included
# from the repository root as "<module>/<file>.h".
function(deltabench_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(deltabench_${name} STATIC ${ARG_SOURCES})
  add_library(deltabench::${name} ALIAS deltabench_${name})
  target_include_directories(deltabench_${name} PUBLIC
    $<BUILD_INTERFACE:${DELTABENCH_ROOT}>)
  target_link_libraries(deltabench_${name}
    PUBLIC ${ARG_PUBLIC_DEPS}
    PRIVATE deltabench::options ${ARG_PRIVATE_DEPS})
  set_target_properties(deltabench_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# One precompiled header of Eigen and GoogleTest for every test executable (each test file
# would otherwise parse them again: about a third of its compile time). Off with
# -DDELTABENCH_TEST_PCH=OFF.
option(DELTABENCH_TEST_PCH "precompile Eigen and GoogleTest once for the tests" ON)
function(deltabench_test_pch target)
  if(NOT DELTABENCH_TEST_PCH)
    return()
  endif()
  if(NOT TARGET deltabench_test_pch)
    add_library(deltabench_test_pch OBJECT ${DELTABENCH_ROOT}/cmake/test_pch.cc)
    target_link_libraries(deltabench_test_pch PRIVATE deltabench::options Eigen3::Eigen
      GTest::gtest)
    target_precompile_headers(deltabench_test_pch PRIVATE <Eigen/Dense> <Eigen/Geometry>
      <gtest/gtest.h>)
  endif()
  target_precompile_headers(${target} REUSE_FROM deltabench_test_pch)
endfunction()

# deltabench_test(NAME SOURCES ... DEPS ... [LABELS ...])
# A GoogleTest executable registered with CTest, one CTest test per gtest case.
function(deltabench_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT DELTABENCH_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE deltabench::options ${ARG_DEPS} GTest::gtest_main)
  deltabench_test_pch(${name})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  # executables of the unit and physics tests of the core modules (common, wind, payloads,
  # control, physics), for the sanitizer build (`make test-asan`), which so need not build the bench
  # rooms; a test executable that is not built has no label, so `ctest -L` skips it
  if(ARG_LABELS MATCHES "unit|physics" AND NOT ARG_DEPS MATCHES
     "deltabench::(stats|io|scenario|episode|montecarlo|studies|snapshot|render|viewer|cli)")
    set_property(GLOBAL APPEND PROPERTY DELTABENCH_UNIT_PHYSICS_TESTS ${name})
  endif()
  # one label per test: gtest_discover_tests flattens a list value of PROPERTIES
  list(GET ARG_LABELS 0 labels)
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${DELTABENCH_ROOT}
    PROPERTIES LABELS "${labels}"
    DISCOVERY_TIMEOUT 60)
endfunction()
