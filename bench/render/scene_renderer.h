#pragma once

#include <memory>

#include "bench/render/camera.h"
#include "bench/render/scene.h"

namespace deltabench::render {

/// The OpenGL 3.3 core drawing of a Scene, on whatever GL context is current: shaders,
/// meshes, font atlas and shadow map. Used by OffscreenRenderer (its EGL context and
/// framebuffers) and by the interactive viewer (a GLFW window's default framebuffer).
///
/// Construct, use and destroy it with the same context current (GL functions through
/// libepoxy, so any EGL or GLX context works). Not thread-safe: one thread at a time,
/// the thread on which the context is current.
class SceneRenderer {
 public:
  /// Compiles the shaders and uploads the meshes on the current context. Throws
  /// std::runtime_error if a shader does not compile or GL reports an error.
  SceneRenderer();
  /// Deletes the GL objects (the context must still be current).
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// Draws `scene` seen by `camera` into framebuffer `target_fbo` (0: the default
  /// framebuffer of a window) over its full width x height [px]: clears colour and depth,
  /// then the shadow pass (into its own framebuffer), ground, bodies, lines, sky,
  /// transparent bodies and the overlay text. Leaves `target_fbo` bound for drawing and
  /// the viewport at (0, 0, width, height); the caller resolves or reads back. Throws
  /// std::runtime_error if GL reports an error.
  void Draw(const Scene& scene, const Camera& camera, unsigned int target_fbo, int width,
            int height);

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
};

}  // namespace deltabench::render
