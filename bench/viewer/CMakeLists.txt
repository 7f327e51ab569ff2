# Interactive viewer (`deltabench view`): a GLFW window with an OpenGL 3.3 core context,
# Dear ImGui (Debian's libimgui-dev: static libimgui with the glfw and opengl3 back-ends)
# and the renderer's SceneRenderer. Needs libglfw3-dev and libimgui-dev (and the render
# module); without them the module is left out (check `if(TARGET deltabench_viewer)`)
# and `deltabench view` says what is missing.
if(NOT TARGET deltabench_render)
  message(WARNING "deltabench: viewer disabled (needs the render module)")
  return()
endif()
find_package(glfw3 3.3 QUIET)
pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
pkg_check_modules(VIEWER_EPOXY QUIET IMPORTED_TARGET epoxy)
if(NOT glfw3_FOUND OR NOT IMGUI_FOUND OR NOT VIEWER_EPOXY_FOUND)
  message(WARNING "deltabench: viewer disabled (needs libglfw3-dev and libimgui-dev)")
  return()
endif()

deltabench_module(viewer
  SOURCES
    viewer.cc
    viewer_session.cc
  PUBLIC_DEPS deltabench::episode deltabench::render
  PRIVATE_DEPS PkgConfig::IMGUI glfw PkgConfig::VIEWER_EPOXY Threads::Threads ${CMAKE_DL_LIBS})

deltabench_test(viewer_test SOURCES test/viewer_test.cc
  DEPS deltabench::viewer deltabench::cli LABELS viewer)
if(DELTABENCH_BUILD_TESTS)
  target_compile_definitions(viewer_test PRIVATE DELTABENCH_BINARY="$<TARGET_FILE:deltabench>")
  add_dependencies(viewer_test deltabench)
endif()
