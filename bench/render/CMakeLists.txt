# Headless snapshots: OpenGL 3.3 core on EGL (libepoxy opens libEGL at run time), PNG via
# libpng. Needs libepoxy-dev and libpng-dev at build time; without them the module is
# left out (check `if(TARGET deltabench_render)`) and the rest of the bench builds.
find_package(PNG QUIET)
pkg_check_modules(EPOXY QUIET IMPORTED_TARGET epoxy)
if(NOT PNG_FOUND OR NOT EPOXY_FOUND)
  message(WARNING "deltabench: render module disabled (needs libepoxy-dev and libpng-dev)")
  return()
endif()

deltabench_module(render
  SOURCES
    bitmap_font.cc
    camera.cc
    gl_check.cc
    image.cc
    mesh_data.cc
    offscreen_renderer.cc
    scene_builder.cc
    scene_renderer.cc
  PUBLIC_DEPS Eigen3::Eigen deltabench::common deltabench::physics deltabench::control
    deltabench::payloads
  PRIVATE_DEPS PkgConfig::EPOXY PNG::PNG)

# writes a PNG of the default vehicle (docs/images/snapshot_default.png)
add_executable(deltabench_render_sample render_sample.cc)
target_link_libraries(deltabench_render_sample PRIVATE deltabench::render deltabench::options)

deltabench_test(render_test
  SOURCES test/render_test.cc
  DEPS deltabench::render deltabench::physics
  LABELS render)

# snapshot timing: bench/perf/render_perf.cc (deltabench_render_perf)
