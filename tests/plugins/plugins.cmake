# Controllers under test for the suite: the example plug-in (its own CMake project, built
# here) and tiny broken plug-ins for the error paths (and the fault-injection suite's looping,
# crashing and exiting ones, and those that fault only from their second call, change the
# working directory or fork), all plain C against
# control/plugin_abi.h. Included from the top level before bench/, so that every test
# directory sees DELTABENCH_PLUGIN_DEFINITIONS (the plug-ins' paths as compile
# definitions) and DELTABENCH_TEST_PLUGINS (their targets).
enable_language(C)
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/../../examples/controller_plugin
  ${CMAKE_BINARY_DIR}/examples/controller_plugin)
set(DELTABENCH_BROKEN_PLUGINS MISSING_UPDATE ABI_VERSION NAN ERROR LOOP SEGV EXIT ABORT
  CREATE_SEGV CREATE_LOOP CTOR_EXIT LATE_CREATE_SEGV LATE_CREATE_EXIT LATE_CREATE_LOOP
  LATE_CTOR_EXIT CREATE_CHDIR FORK_SLEEP)
# the example built as a version-1 plug-in (it reports ABI 1 and reads the version-1 fields)
add_library(pd_controller_v1 MODULE ${CMAKE_CURRENT_LIST_DIR}/../../examples/controller_plugin/pd_controller.c)
target_include_directories(pd_controller_v1 PRIVATE ${DELTABENCH_ROOT})
target_compile_definitions(pd_controller_v1 PRIVATE PD_CONTROLLER_ABI_V1=1)
set_target_properties(pd_controller_v1 PROPERTIES C_STANDARD 99 PREFIX "lib" C_VISIBILITY_PRESET hidden)
target_link_libraries(pd_controller_v1 PRIVATE m)
set(DELTABENCH_TEST_PLUGINS pd_controller pd_controller_v1)
foreach(kind IN LISTS DELTABENCH_BROKEN_PLUGINS)
  string(TOLOWER ${kind} lower)
  add_library(broken_${lower} MODULE ${CMAKE_CURRENT_LIST_DIR}/broken_plugin.c)
  target_include_directories(broken_${lower} PRIVATE ${DELTABENCH_ROOT})
  target_compile_definitions(broken_${lower} PRIVATE BROKEN_${kind}=1)
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(broken_${lower} PRIVATE -Wall -Wextra)
  endif()
  target_link_libraries(broken_${lower} PRIVATE m)
  list(APPEND DELTABENCH_TEST_PLUGINS broken_${lower})
endforeach()
set(DELTABENCH_PLUGIN_DEFINITIONS
  DELTABENCH_EXAMPLE_PLUGIN="$<TARGET_FILE:pd_controller>"
  DELTABENCH_EXAMPLE_PLUGIN_V1="$<TARGET_FILE:pd_controller_v1>"
  DELTABENCH_BROKEN_MISSING_UPDATE="$<TARGET_FILE:broken_missing_update>"
  DELTABENCH_BROKEN_ABI_VERSION="$<TARGET_FILE:broken_abi_version>"
  DELTABENCH_BROKEN_NAN="$<TARGET_FILE:broken_nan>"
  DELTABENCH_BROKEN_ERROR="$<TARGET_FILE:broken_error>"
  DELTABENCH_BROKEN_LOOP="$<TARGET_FILE:broken_loop>"
  DELTABENCH_BROKEN_SEGV="$<TARGET_FILE:broken_segv>"
  DELTABENCH_BROKEN_EXIT="$<TARGET_FILE:broken_exit>"
  DELTABENCH_BROKEN_ABORT="$<TARGET_FILE:broken_abort>"
  DELTABENCH_BROKEN_CREATE_SEGV="$<TARGET_FILE:broken_create_segv>"
  DELTABENCH_BROKEN_CREATE_LOOP="$<TARGET_FILE:broken_create_loop>"
  DELTABENCH_BROKEN_CTOR_EXIT="$<TARGET_FILE:broken_ctor_exit>"
  DELTABENCH_BROKEN_LATE_CREATE_SEGV="$<TARGET_FILE:broken_late_create_segv>"
  DELTABENCH_BROKEN_LATE_CREATE_EXIT="$<TARGET_FILE:broken_late_create_exit>"
  DELTABENCH_BROKEN_LATE_CREATE_LOOP="$<TARGET_FILE:broken_late_create_loop>"
  DELTABENCH_BROKEN_LATE_CTOR_EXIT="$<TARGET_FILE:broken_late_ctor_exit>"
  DELTABENCH_BROKEN_CREATE_CHDIR="$<TARGET_FILE:broken_create_chdir>"
  DELTABENCH_BROKEN_FORK_SLEEP="$<TARGET_FILE:broken_fork_sleep>")
