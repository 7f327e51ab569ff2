#include "bench/render/offscreen_renderer.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/render/gl_check.h"
#include "bench/render/scene_renderer.h"

namespace deltabench::render {

namespace {

constexpr int kWantedSamples = 4;

// ---- EGL ----------------------------------------------------------------------------

bool HasToken(const char* list, const char* token) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(token);
  for (const char* p = list; (p = std::strstr(p, token)) != nullptr; p += n) {
    const bool starts = p == list || p[-1] == ' ';
    const bool ends = p[n] == '\0' || p[n] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

std::string EglErrorName(EGLint code) {
  switch (code) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    default: {
      std::ostringstream s;
      s << "EGL error 0x" << std::hex << code;
      return s.str();
    }
  }
}

struct DisplayCandidate {
  EGLenum platform;
  void* native;
  std::string label;
};

bool EnvSet(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && v[0] != '\0' && std::strcmp(v, "0") != 0;
}

// A new renderbuffer of `format`, width x height px with `samples` samples per pixel (1: not
// multisampled), attached at `attachment` of the bound framebuffer.
GLuint AttachRenderbuffer(int samples, GLenum format, GLenum attachment, int width, int height) {
  GLuint renderbuffer = 0;
  glGenRenderbuffers(1, &renderbuffer);
  glBindRenderbuffer(GL_RENDERBUFFER, renderbuffer);
  if (samples > 1) {
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
  } else {
    glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
  }
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, renderbuffer);
  return renderbuffer;
}

// A framebuffer with an RGBA8 colour and a 24-bit depth renderbuffer.
struct RenderTarget {
  GLuint fbo{0};
  GLuint colour{0};
  GLuint depth{0};

  // Creates the GL objects at width x height px, `samples` samples per pixel, and leaves the
  // framebuffer bound. Throws std::runtime_error if the framebuffer is incomplete.
  void Create(int samples, int width, int height) {
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    colour = AttachRenderbuffer(samples, GL_RGBA8, GL_COLOR_ATTACHMENT0, width, height);
    depth = AttachRenderbuffer(samples, GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT, width, height);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("render: framebuffer incomplete (" + std::to_string(width) + "x" +
                               std::to_string(height) + ", " + std::to_string(samples) +
                               " samples)");
    }
  }
  // Deletes the GL objects, if there are any.
  void Delete() {
    if (fbo == 0) return;
    glDeleteFramebuffers(1, &fbo);
    glDeleteRenderbuffers(1, &colour);
    glDeleteRenderbuffers(1, &depth);
    fbo = colour = depth = 0;
  }
};

}  // namespace

// ---- the process-wide context -------------------------------------------------------

struct OffscreenRenderer::Context {
  EGLDisplay display{EGL_NO_DISPLAY};
  EGLContext context{EGL_NO_CONTEXT};
  EGLSurface surface{EGL_NO_SURFACE};  // 1x1 pbuffer only without surfaceless contexts
  std::string description;
  int samples{1};
  int max_size{0};

  std::unique_ptr<SceneRenderer> scene_renderer;

  int width{0};
  int height{0};
  RenderTarget msaa;
  RenderTarget resolve;
  std::vector<std::uint8_t> rgba;

  void MakeCurrent() {
    if (eglMakeCurrent(display, surface, surface, context) == EGL_FALSE) {
      throw std::runtime_error("render: eglMakeCurrent failed: " + EglErrorName(eglGetError()));
    }
  }
  void Release() const { eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }

  void InitGl();
  void EnsureTargets(int w, int h);
  Image Render(const Scene& scene, const Camera& camera, int w, int h);
};

namespace {

std::mutex g_mutex;
OffscreenRenderer::Context* g_context = nullptr;  // intentionally never destroyed
std::string g_failure;                            // set once creation failed for good

// Tries one display: initialise, pick a config, create a GL 3.3 core context, make it
// current. On failure returns a reason and leaves nothing initialised.
std::string TryDisplay(const DisplayCandidate& candidate, bool platform_ext,
                       OffscreenRenderer::Context* out) {
  EGLDisplay display = platform_ext
                           ? eglGetPlatformDisplayEXT(candidate.platform, candidate.native, nullptr)
                           : eglGetPlatformDisplay(candidate.platform, candidate.native, nullptr);
  if (display == EGL_NO_DISPLAY) {
    return candidate.label + ": no display (" + EglErrorName(eglGetError()) + ")";
  }
  EGLint major = 0;
  EGLint minor = 0;
  if (eglInitialize(display, &major, &minor) == EGL_FALSE) {
    return candidate.label + ": eglInitialize failed (" + EglErrorName(eglGetError()) + ")";
  }
  auto fail = [&](const std::string& why) {
    eglTerminate(display);
    return candidate.label + ": " + why;
  };
  if (eglBindAPI(EGL_OPENGL_API) == EGL_FALSE) {
    return fail("desktop OpenGL not supported by this EGL (eglBindAPI(EGL_OPENGL_API))");
  }
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT,
                                   EGL_SURFACE_TYPE,
                                   0,
                                   EGL_RED_SIZE,
                                   8,
                                   EGL_GREEN_SIZE,
                                   8,
                                   EGL_BLUE_SIZE,
                                   8,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(display, config_attribs, &config, 1, &count) == EGL_FALSE || count < 1) {
    return fail("no EGL config with desktop OpenGL and 8-bit RGB");
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                    3,
                                    EGL_CONTEXT_MINOR_VERSION,
                                    3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
  if (context == EGL_NO_CONTEXT) {
    return fail("no OpenGL 3.3 core context (" + EglErrorName(eglGetError()) + ")");
  }
  EGLSurface surface = EGL_NO_SURFACE;
  const char* display_ext = eglQueryString(display, EGL_EXTENSIONS);
  if (!HasToken(display_ext, "EGL_KHR_surfaceless_context")) {
    const EGLint pbuffer_attribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    surface = eglCreatePbufferSurface(display, config, pbuffer_attribs);
    if (surface == EGL_NO_SURFACE) {
      eglDestroyContext(display, context);
      return fail("neither EGL_KHR_surfaceless_context nor a pbuffer surface");
    }
  }
  if (eglMakeCurrent(display, surface, surface, context) == EGL_FALSE) {
    const std::string why = EglErrorName(eglGetError());
    if (surface != EGL_NO_SURFACE) eglDestroySurface(display, surface);
    eglDestroyContext(display, context);
    return fail("eglMakeCurrent failed (" + why + ")");
  }
  if (epoxy_gl_version() < 33) {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface != EGL_NO_SURFACE) eglDestroySurface(display, surface);
    eglDestroyContext(display, context);
    return fail("OpenGL 3.3 needed, the context has " + std::to_string(epoxy_gl_version()));
  }
  out->display = display;
  out->context = context;
  out->surface = surface;
  const char* vendor = eglQueryString(display, EGL_VENDOR);
  const auto* gl_version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* gl_renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  out->description = candidate.label + " (" + (vendor != nullptr ? vendor : "?") + "), GL " +
                     (gl_version != nullptr ? gl_version : "?") + ", " +
                     (gl_renderer != nullptr ? gl_renderer : "?");
  return {};
}

// Creates the context, or returns why not.
std::string CreateContext(OffscreenRenderer::Context* out) {
  if (!epoxy_has_egl()) {
    return "libEGL.so.1 cannot be loaded (install libegl1 with a vendor driver: libegl-mesa0 "
           "for Mesa, or the NVIDIA driver)";
  }
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (client == nullptr) {
    return "EGL has no client extensions (EGL_EXT_client_extensions missing; is a vendor "
           "driver such as libegl-mesa0 installed?)";
  }
  const bool platform_ext = HasToken(client, "EGL_EXT_platform_base");
  const char* choice_env = std::getenv("DELTABENCH_EGL_PLATFORM");
  const std::string choice = choice_env != nullptr ? choice_env : "auto";
  if (choice != "auto" && choice != "device" && choice != "surfaceless") {
    return "DELTABENCH_EGL_PLATFORM='" + choice + "' (expected auto, device or surfaceless)";
  }
  std::vector<std::string> reasons;
  std::vector<DisplayCandidate> hardware;
  std::vector<DisplayCandidate> software;
  if (choice != "surfaceless") {
    const bool enumerate =
        HasToken(client, "EGL_EXT_device_enumeration") || HasToken(client, "EGL_EXT_device_base");
    const bool device_platform = HasToken(client, "EGL_EXT_platform_device");
    if (!enumerate || !device_platform || !platform_ext) {
      reasons.push_back(
          "device platform: EGL_EXT_device_enumeration / EGL_EXT_platform_device missing");
    } else {
      EGLint n = 0;
      eglQueryDevicesEXT(0, nullptr, &n);
      std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(std::max(n, 0)));
      if (n > 0) eglQueryDevicesEXT(n, devices.data(), &n);
      if (n <= 0) reasons.push_back("device platform: no EGL devices");
      for (EGLint i = 0; i < n; ++i) {
        EGLDeviceEXT device = devices[static_cast<std::size_t>(i)];
        const char* ext = eglQueryDeviceStringEXT(device, EGL_EXTENSIONS);
        const bool is_software = HasToken(ext, "EGL_MESA_device_software");
        std::string label = "EGL device " + std::to_string(i);
        if (HasToken(ext, "EGL_EXT_device_drm")) {
          const char* file = eglQueryDeviceStringEXT(device, EGL_DRM_DEVICE_FILE_EXT);
          if (file != nullptr) label += std::string(" ") + file;
        }
        if (is_software) label += " (software)";
        (is_software ? software : hardware)
            .push_back(DisplayCandidate{EGL_PLATFORM_DEVICE_EXT, device, label});
      }
    }
  }
  std::vector<DisplayCandidate> order = hardware;
  if (choice != "device") {
    if (HasToken(client, "EGL_MESA_platform_surfaceless") && platform_ext) {
      order.push_back(DisplayCandidate{EGL_PLATFORM_SURFACELESS_MESA, nullptr, "EGL surfaceless"});
    } else {
      reasons.push_back("surfaceless: EGL_MESA_platform_surfaceless missing (Mesa's libegl-mesa0)");
    }
  }
  order.insert(order.end(), software.begin(), software.end());
  for (const DisplayCandidate& candidate : order) {
    const std::string why = TryDisplay(candidate, platform_ext, out);
    if (why.empty()) return {};
    reasons.push_back(why);
  }
  std::string message = "no usable EGL display for OpenGL 3.3 core";
  for (const std::string& r : reasons) message += "; " + r;
  return message;
}

}  // namespace

void OffscreenRenderer::Context::InitGl() {
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  int wanted = kWantedSamples;
  if (const char* env = std::getenv("DELTABENCH_MSAA"); env != nullptr && env[0] != '\0') {
    wanted = std::atoi(env);  // 0 or 1: no multisampling
  }
  samples = std::clamp(static_cast<int>(max_samples), 1, std::max(wanted, 1));
  GLint max_rb = 0;
  GLint max_viewport[2] = {0, 0};
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_viewport);
  max_size = std::min({static_cast<int>(max_rb), static_cast<int>(max_viewport[0]),
                       static_cast<int>(max_viewport[1]), 16384});
  description += ", " + std::to_string(samples) + "x MSAA";

  scene_renderer = std::make_unique<SceneRenderer>();
  CheckGl("initialisation");
}

void OffscreenRenderer::Context::EnsureTargets(int w, int h) {
  if (w == width && h == height) return;
  msaa.Delete();
  resolve.Delete();
  if (samples > 1) msaa.Create(samples, w, h);
  resolve.Create(1, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  width = w;
  height = h;
  CheckGl("framebuffer set-up");
}

Image OffscreenRenderer::Context::Render(const Scene& scene, const Camera& camera, int w, int h) {
  EnsureTargets(w, h);
  scene_renderer->Draw(scene, camera, samples > 1 ? msaa.fbo : resolve.fbo, w, h);

  // resolve and read back
  if (samples > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa.fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve.fbo);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve.fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  const std::size_t pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  rgba.resize(pixels * 4);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  CheckGl("render");

  Image image;
  image.width = w;
  image.height = h;
  image.rgb.resize(pixels * 3);
  const auto uw = static_cast<std::size_t>(w);
  for (std::size_t y = 0; y < static_cast<std::size_t>(h); ++y) {
    const std::uint8_t* src = rgba.data() + (static_cast<std::size_t>(h) - 1 - y) * uw * 4;
    std::uint8_t* dst = image.rgb.data() + y * uw * 3;
    for (std::size_t x = 0; x < uw; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return image;
}

// ---- public API ---------------------------------------------------------------------

std::unique_ptr<OffscreenRenderer> OffscreenRenderer::Create(std::string* error) {
  const auto report = [error](const std::string& message) {
    if (error != nullptr) *error = "render: " + message;
    return std::unique_ptr<OffscreenRenderer>();
  };
  if (EnvSet("DELTABENCH_EGL_DISABLE")) {
    return report("EGL disabled by DELTABENCH_EGL_DISABLE (unset it to render)");
  }
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_context == nullptr && g_failure.empty()) {
    auto context = std::make_unique<Context>();
    std::string why = CreateContext(context.get());
    if (why.empty()) {
      try {
        context->InitGl();
      } catch (const std::exception& e) {
        why = e.what();
      }
      context->Release();
    }
    if (why.empty()) {
      g_context = context.release();
    } else {
      g_failure = why;
    }
  }
  if (g_context == nullptr) return report(g_failure);
  if (error != nullptr) error->clear();
  return std::unique_ptr<OffscreenRenderer>(new OffscreenRenderer(g_context));
}

OffscreenRenderer::~OffscreenRenderer() = default;

Image OffscreenRenderer::Render(const Scene& scene, const Camera& camera, int width, int height) {
  if (width < 1 || height < 1 || width > context_->max_size || height > context_->max_size) {
    throw std::invalid_argument("render: image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " outside 1.." +
                                std::to_string(context_->max_size));
  }
  std::lock_guard<std::mutex> lock(g_mutex);
  context_->MakeCurrent();
  try {
    Image image = context_->Render(scene, camera, width, height);
    context_->Release();
    return image;
  } catch (...) {
    while (glGetError() != GL_NO_ERROR) {
    }
    context_->Release();
    throw;
  }
}

const std::string& OffscreenRenderer::description() const { return context_->description; }
int OffscreenRenderer::samples() const { return context_->samples; }
int OffscreenRenderer::max_size() const { return context_->max_size; }

}  // namespace deltabench::render
