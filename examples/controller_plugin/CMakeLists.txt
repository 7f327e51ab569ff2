# An example controller plug-in for deltabench: a PD position controller with the delta
# arm held at its initial joint angles, in plain C against control/plugin_abi.h.
#
# Standalone:
#   cmake -S examples/controller_plugin -B build/plugin -DCMAKE_BUILD_TYPE=Release
#   cmake --build build/plugin
#   deltabench run configs/vehicle.ini --controller-plugin build/plugin/libpd_controller.so
# The deltabench test suite also builds it (tests/plugins/plugins.cmake adds this directory).
cmake_minimum_required(VERSION 3.16)
project(deltabench_example_controller LANGUAGES C)

# where control/plugin_abi.h is (the only thing a plug-in needs from deltabench)
set(DELTABENCH_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." CACHE PATH
  "deltabench source tree (for control/plugin_abi.h)")

add_library(pd_controller MODULE pd_controller.c)
target_include_directories(pd_controller PRIVATE "${DELTABENCH_SOURCE_DIR}")
set_target_properties(pd_controller PROPERTIES
  C_STANDARD 99
  C_STANDARD_REQUIRED ON
  PREFIX "lib"
  # export only the dbc_* entry points (marked DBC_EXPORT in the header)
  C_VISIBILITY_PRESET hidden)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(pd_controller PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
endif()
find_library(DELTABENCH_EXAMPLE_LIBM m)
if(DELTABENCH_EXAMPLE_LIBM)
  target_link_libraries(pd_controller PRIVATE ${DELTABENCH_EXAMPLE_LIBM})
endif()
