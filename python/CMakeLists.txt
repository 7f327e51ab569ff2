# The Python module `deltabench` (pybind11 and numpy from Debian): the package in
# python/deltabench/ and its native part _deltabench, both put in
# ${CMAKE_BINARY_DIR}/python/deltabench, so that PYTHONPATH=build/release/python imports it;
# `cmake --install` puts it in the interpreter's site directory under the prefix. It links the
# bench rooms below it and the command line (`python3 -m deltabench`); nothing links it.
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
  deltabench::studies deltabench::cli)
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

# where `cmake --install` puts the package, relative to the prefix: the site directory the
# interpreter reads (python/site_dir.py; Debian's python3: lib/python3.X/dist-packages, which
# it reads under /usr and /usr/local alike); -DDELTABENCH_PYTHON_INSTALL_DIR=... another
execute_process(COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/site_dir.py
    ${CMAKE_INSTALL_PREFIX}
  OUTPUT_VARIABLE site_dir OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set(DELTABENCH_PYTHON_INSTALL_DIR ${site_dir} CACHE PATH
  "where the Python module is installed (relative to the prefix: the interpreter's site directory)")
# what the module was built for, for the message of an import under another interpreter, and,
# installed, where its shipped configs are (relative to the package)
file(RELATIVE_PATH data_from_package /p/${DELTABENCH_PYTHON_INSTALL_DIR}/deltabench
  /p/${CMAKE_INSTALL_DATADIR}/deltabench)
set(DELTABENCH_PY_DATA_DIR None)
configure_file(build_info.py.in ${DELTABENCH_PYTHON_DIR}/deltabench/_build_info.py @ONLY)
set(DELTABENCH_PY_DATA_DIR "\"${data_from_package}\"")
configure_file(build_info.py.in ${CMAKE_CURRENT_BINARY_DIR}/install/_build_info.py @ONLY)
install(TARGETS deltabench_python LIBRARY DESTINATION ${DELTABENCH_PYTHON_INSTALL_DIR}/deltabench)
install(FILES ${DELTABENCH_PY_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/install/_build_info.py
  DESTINATION ${DELTABENCH_PYTHON_INSTALL_DIR}/deltabench)

# the Debian package's Depends on Python (cmake/DeltabenchInstall.cmake): the interpreter's
# version and the Debian packages holding the modules the package imports, as dpkg knows them
math(EXPR Python3_VERSION_NEXT_MINOR "${Python3_VERSION_MINOR} + 1")
set(python_depends "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR})"
  "python3 (<< ${Python3_VERSION_MAJOR}.${Python3_VERSION_NEXT_MINOR})")
find_program(DELTABENCH_DPKG_QUERY dpkg-query)
foreach(module numpy pandas)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import ${module}; print(${module}.__file__)"
    OUTPUT_VARIABLE module_file OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE failed
    ERROR_QUIET)
  set(package "")
  if(NOT failed AND DELTABENCH_DPKG_QUERY)
    execute_process(COMMAND ${DELTABENCH_DPKG_QUERY} -S ${module_file}
      OUTPUT_VARIABLE owner OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE failed ERROR_QUIET)
    if(NOT failed)
      string(REGEX REPLACE ":.*" "" package "${owner}")
    endif()
  endif()
  if(package)
    list(APPEND python_depends ${package})
  else()
    message(STATUS "deltabench: ${module} is not from a Debian package here: the .deb will not name it")
  endif()
endforeach()
set_property(GLOBAL PROPERTY DELTABENCH_DEB_PYTHON_DEPENDS ${python_depends})

if(DELTABENCH_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
    RESULT_VARIABLE pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(pytest_missing)
    message(STATUS "deltabench: Python tests off (needs python3-pytest)")
  else()
    # one CTest test per test file; the CLI and the example plug-in are what they compare with,
    # the fault shim (tests/faults) fails writes and logs renames and fsyncs under them
    file(GLOB DELTABENCH_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.py)
    foreach(test_file ${DELTABENCH_PY_TESTS})
      get_filename_component(test_name ${test_file} NAME_WE)
      add_test(NAME Python.${test_name}
        COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
        WORKING_DIRECTORY ${DELTABENCH_ROOT})
      set_tests_properties(Python.${test_name} PROPERTIES LABELS python
        ENVIRONMENT "PYTHONPATH=${DELTABENCH_PYTHON_DIR};DELTABENCH_BINARY=$<TARGET_FILE:deltabench>;DELTABENCH_EXAMPLE_PLUGIN=$<TARGET_FILE:pd_controller>;DELTABENCH_FAULT_SHIM=$<TARGET_FILE:fault_shim>;PYTHONDONTWRITEBYTECODE=1")
    endforeach()
  endif()
endif()
