# The Python module `deltabench` (pybind11 and numpy from Debian): the package in
# python/deltabench/ and its native part _deltabench, both put in
# ${CMAKE_BINARY_DIR}/python/deltabench, so that PYTHONPATH=build/release/python imports it.
# It links the bench rooms below it; nothing links it.
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND OR NOT pybind11_FOUND)
  message(STATUS "deltabench: Python module off (needs python3-dev, python3-numpy, pybind11-dev)")
  return()
endif()
message(STATUS "deltabench: Python module on (${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION})")

pybind11_add_module(deltabench_python MODULE NO_EXTRAS module.cc py_controller.cc)
target_include_directories(deltabench_python PRIVATE ${DELTABENCH_ROOT})
target_link_libraries(deltabench_python PRIVATE deltabench::options deltabench::montecarlo
  deltabench::studies)
set(DELTABENCH_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
set_target_properties(deltabench_python PROPERTIES
  OUTPUT_NAME _deltabench
  LIBRARY_OUTPUT_DIRECTORY ${DELTABENCH_PYTHON_DIR}/deltabench)

# the pure-Python part, copied beside the native module at build time
file(GLOB DELTABENCH_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/deltabench/*.py)
set(copied)
foreach(src ${DELTABENCH_PY_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${DELTABENCH_PYTHON_DIR}/deltabench/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${DELTABENCH_PYTHON_DIR}/deltabench/${name}
    DEPENDS ${src})
  list(APPEND copied ${DELTABENCH_PYTHON_DIR}/deltabench/${name})
endforeach()
add_custom_target(deltabench_python_package ALL DEPENDS ${copied})
add_dependencies(deltabench_python deltabench_python_package)

if(DELTABENCH_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
    RESULT_VARIABLE pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(pytest_missing)
    message(STATUS "deltabench: Python tests off (needs python3-pytest)")
  else()
    # one CTest test per test file; the CLI and the example plug-in are what they compare with
    file(GLOB DELTABENCH_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.py)
    foreach(test_file ${DELTABENCH_PY_TESTS})
      get_filename_component(test_name ${test_file} NAME_WE)
      add_test(NAME Python.${test_name}
        COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
        WORKING_DIRECTORY ${DELTABENCH_ROOT})
      set_tests_properties(Python.${test_name} PROPERTIES LABELS python
        ENVIRONMENT "PYTHONPATH=${DELTABENCH_PYTHON_DIR};DELTABENCH_BINARY=$<TARGET_FILE:deltabench>;DELTABENCH_EXAMPLE_PLUGIN=$<TARGET_FILE:pd_controller>;PYTHONDONTWRITEBYTECODE=1")
    endforeach()
  endif()
endif()
