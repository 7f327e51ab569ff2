#pragma once

#include <memory>
#include <string>

#include "bench/render/camera.h"
#include "bench/render/image.h"
#include "bench/render/scene.h"

namespace deltabench::render {

/// Headless OpenGL 3.3 core renderer on EGL (no window system, no display server).
///
/// EGL display choice: a hardware EGL device (EGL_EXT_device_enumeration +
/// EGL_EXT_platform_device, e.g. the NVIDIA driver) first, then Mesa's surfaceless
/// platform (EGL_MESA_platform_surfaceless, llvmpipe without a GPU), then Mesa's software
/// device. DELTABENCH_EGL_PLATFORM=device|surfaceless restricts the choice;
/// DELTABENCH_EGL_DISABLE=1 makes Create fail (to test the no-EGL path).
/// DELTABENCH_MSAA=N sets the multisample count (default 4, clamped to what the driver
/// offers; 1 turns anti-aliasing off, about 40 % less render time on llvmpipe).
///
/// One EGL context per process, created by the first successful Create and shared by
/// every renderer; Render serialises on a process-wide mutex and releases the context
/// afterwards, so renderers may be used from any thread (one frame at a time).
/// GL functions are resolved through libepoxy, which opens libEGL at run time: a machine
/// without EGL links and runs the rest of the bench, and Create reports what is missing.
class OffscreenRenderer {
 public:
  /// A renderer, or null with `*error` (if not null) saying what is missing (library,
  /// EGL extension, driver, GL version). Never throws.
  static std::unique_ptr<OffscreenRenderer> Create(std::string* error);

  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Renders `scene` seen by `camera` into a width x height RGB image (4x MSAA where
  /// supported, resolved before read-back). Deterministic: the same scene, camera and
  /// size give the same bytes on the same driver. Throws std::invalid_argument for a size
  /// outside 1..max_size() and std::runtime_error if GL reports an error.
  Image Render(const Scene& scene, const Camera& camera, int width, int height);

  /// e.g. "EGL surfaceless (Mesa Project), GL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe".
  [[nodiscard]] const std::string& description() const;
  /// MSAA samples per pixel in use (1: none).
  [[nodiscard]] int samples() const;
  /// Largest width or height Render accepts [px].
  [[nodiscard]] int max_size() const;

  struct Context;  ///< implementation detail (the process-wide EGL/GL state)

 private:
  explicit OffscreenRenderer(Context* context) : context_(context) {}
  Context* context_;  ///< process-wide, never destroyed
};

}  // namespace deltabench::render
