#include "bench/viewer/viewer.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "bench/io/errors.h"
#include "bench/scenario/params.h"
#include "bench/render/camera.h"
#include "bench/render/image.h"
#include "bench/render/scene_builder.h"
#include "bench/render/scene_renderer.h"
#include "bench/viewer/viewer_session.h"
#include "control/controller_factory.h"

namespace deltabench::viewer {
namespace {

std::string g_glfw_error;  // last GLFW error (set by its callback, main thread only)

void OnGlfwError(int code, const char* text) {
  g_glfw_error = "GLFW error " + std::to_string(code) + ": " + (text != nullptr ? text : "?");
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// owns the window and the ImGui context; tears them down in order
struct Window {
  GLFWwindow* window{nullptr};
  bool imgui{false};
  bool imgui_glfw{false};
  bool imgui_gl{false};
  ~Window() {
    if (imgui_gl) ImGui_ImplOpenGL3_Shutdown();
    if (imgui_glfw) ImGui_ImplGlfw_Shutdown();
    if (imgui) ImGui::DestroyContext();
    if (window != nullptr) glfwDestroyWindow(window);
    glfwTerminate();
  }
};

// the window's framebuffer (after the frame is drawn, before the swap) as an image
render::Image ReadFramebuffer(int w, int h) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  render::Image image;
  image.width = w;
  image.height = h;
  image.rgb.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  const auto uw = static_cast<std::size_t>(w);
  for (std::size_t y = 0; y < static_cast<std::size_t>(h); ++y) {
    const std::uint8_t* src = rgba.data() + (static_cast<std::size_t>(h) - 1 - y) * uw * 4;
    std::uint8_t* dst = image.rgb.data() + y * uw * 3;
    for (std::size_t x = 0; x < uw; ++x) {
      for (std::size_t c = 0; c < 3; ++c) dst[3 * x + c] = src[4 * x + c];
    }
  }
  return image;
}

// the UI's controls, initialised from the configuration
struct Controls {
  bool paused{false};
  float speed{1.0f};
  float wind_speed{0.0f};      // m/s
  float wind_direction{0.0f};  // deg
  float gust_amplitude{3.0f};  // m/s, along the wind direction
  float gust_rise{0.5f};       // s
  float payload_mass{0.2f};    // kg
  bool tell_controller{false};
  bool show_estimate{true};  // the estimated pose as a ghost beside the true one
  int controller{0};
  int camera{0};  // 0..3 presets, 4 orbit
  double orbit_yaw{0.0};
  double orbit_pitch{0.35};
  double orbit_distance{2.5};
  std::string message;
};

Controls InitialControls(const bench::ScenarioConfig& config,
                         const std::vector<std::string>& controllers) {
  Controls c;
  c.wind_speed = static_cast<float>(config.wind.mean.speed);
  c.wind_direction = static_cast<float>(config.wind.mean.direction_deg);
  if (config.vehicle.payload.mass > 0.0) c.payload_mass = static_cast<float>(config.vehicle.payload.mass);
  const auto it = std::find(controllers.begin(), controllers.end(), config.controller);
  c.controller = it == controllers.end() ? 0 : static_cast<int>(it - controllers.begin());
  c.orbit_yaw = config.vehicle.world.initial_yaw + M_PI;
  return c;
}

// sets the controls an applied event changed
void FollowEvent(const bench::Event& e, const std::vector<std::string>& controllers, Controls* c) {
  switch (e.kind) {
    case bench::EventKind::kWindMeanSpeed:
      c->wind_speed = static_cast<float>(e.value);
      break;
    case bench::EventKind::kWindDirection:
      c->wind_direction = static_cast<float>(e.value);
      break;
    case bench::EventKind::kPayloadAttach:
      c->payload_mass = static_cast<float>(e.payload.mass);
      break;
    case bench::EventKind::kControllerSwitch: {
      const auto it = std::find(controllers.begin(), controllers.end(), e.controller);
      if (it != controllers.end()) c->controller = static_cast<int>(it - controllers.begin());
      break;
    }
    default:
      break;
  }
}

render::Scene BuildScene(const bench::ScenarioConfig& config, const Frame& f, bool ghost) {
  render::SceneBuilder builder(config.vehicle);
  builder.AddEpisodeFrame(f.poses, f.base_ref, f.base_path, f.ee_ref, f.ee_path, f.p_WB,
                          f.wind_W);
  if (ghost && f.estimate_valid) builder.AddGhost(f.p_WB_est, f.q_WB_est);
  return builder.scene();
}

render::Camera ViewCamera(const Controls& c, const Frame& f) {
  const double yaw = render::Yaw(f.q_WB);
  if (c.camera >= 0 && c.camera < 4) {
    return render::Camera::FromPreset(static_cast<render::Camera::Preset>(c.camera), f.p_WB, yaw,
                                      f.p_WE);
  }
  return render::Camera::Orbit(c.orbit_yaw, c.orbit_pitch, c.orbit_distance, f.p_WB);
}

// opens the window with a GL 3.3 core context (vsync unless `fast`) and Dear ImGui on it
void OpenWindow(const ViewerOptions& options, bool fast, Window* win) {
  glfwSetErrorCallback(OnGlfwError);
  if (glfwInit() == GLFW_FALSE) {
    throw bench::InputError("deltabench view: cannot open a window: " + g_glfw_error +
                            " (a display is needed; headless, run it under xvfb-run)");
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, 4);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  const std::string title = "deltabench view " + options.config_path;
  win->window = glfwCreateWindow(options.width, options.height, title.c_str(), nullptr, nullptr);
  if (win->window == nullptr) {
    throw bench::InputError("deltabench view: cannot open a window with an OpenGL 3.3 core "
                            "context: " + g_glfw_error);
  }
  glfwMakeContextCurrent(win->window);
  glfwSwapInterval(fast ? 0 : 1);
  if (epoxy_gl_version() < 33) {
    throw bench::InputError("deltabench view: cannot open a window: OpenGL 3.3 needed, the "
                            "context has " + std::to_string(epoxy_gl_version()));
  }
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  win->imgui = true;
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
  ImGui::StyleColorsDark();
  win->imgui_glfw = ImGui_ImplGlfw_InitForOpenGL(win->window, true);
  win->imgui_gl = ImGui_ImplOpenGL3_Init("#version 330 core");
  if (!win->imgui_glfw || !win->imgui_gl) {
    throw bench::InputError("deltabench view: cannot open a window: Dear ImGui back-ends failed");
  }
}

// the viewer's state from frame to frame: the controls, the pacing clock, the exit, and
// the frame of the episode shown; one method a part of the window
struct ViewerLoop {
  ViewerLoop(const bench::ScenarioConfig& scenario, const ViewerOptions& viewer_options,
             const std::vector<std::string>& controller_names, Session* live, bool fast_run,
             std::int64_t exit)
      : config(scenario),
        options(viewer_options),
        controllers(controller_names),
        session(*live),
        dt(scenario.vehicle.world.dt),
        fast(fast_run),
        exit_tick(exit),
        step_ticks(std::max<std::int64_t>(1, std::llround(0.01 / dt))),
        c(InitialControls(scenario, controller_names)) {}

  const bench::ScenarioConfig& config;
  const ViewerOptions& options;
  const std::vector<std::string>& controllers;
  Session& session;
  double dt;               // s, the physics step
  bool fast;               // scripted with an exit: no real-time pacing
  std::int64_t exit_tick;  // INT64_MAX: fly to the end
  std::int64_t step_ticks;
  Controls c;
  double sim_clock{0.0};  // s, where real-time pacing wants the episode to be
  double last_wall{0.0};
  bool final_frame{false};
  int exit_frames{0};
  std::size_t seen_events{0};
  Frame f;

  void Submit(const std::string& body) {
    const std::string why = session.Submit(body);
    c.message = why.empty() ? "queued: " + body : why;
  }
  double BeginFrame(GLFWwindow* window);
  std::int64_t Pace(double wall_dt);
  void MouseOrbit(const ImGuiIO& io);
  void ControlPanel(int fbh, std::int64_t allowed);
  void PlaybackControls(std::int64_t allowed);
  void WindControls();
  void PayloadControls();
  void ControllerAndCamera();
  void EventLog();
  void ErrorPlots(int fbw, int fbh) const;
};

// polls the window, takes the episode's frame and follows its applied events; returns
// the wall time since the last frame [s]
double ViewerLoop::BeginFrame(GLFWwindow* window) {
  glfwPollEvents();
  const bool closing = glfwWindowShouldClose(window) != 0;
  const double wall = glfwGetTime();
  const double wall_dt = wall - last_wall;
  last_wall = wall;
  f = session.Snapshot();
  // the controls follow the applied events (script and live), as if the user made them
  const std::vector<bench::Event> applied = session.Applied();
  for (; seen_events < applied.size(); ++seen_events)
    FollowEvent(applied[seen_events], controllers, &c);
  // the exit frame: after a few frames (ImGui lays new windows out on their first frames)
  if (closing || (options.exit_after >= 0.0 && (f.tick >= exit_tick || f.finished))) {
    if (closing || ++exit_frames >= 3) final_frame = true;
  }
  return wall_dt;
}

// how far the episode may fly: to the exit (fast), else with the clock at the chosen
// speed unless paused; returns that tick
std::int64_t ViewerLoop::Pace(double wall_dt) {
  std::int64_t allowed = session.allowed_tick();
  if (fast) {
    allowed = exit_tick;
  } else if (!c.paused && !f.finished) {
    sim_clock += wall_dt * static_cast<double>(c.speed);
    sim_clock = std::min(sim_clock, f.t + 0.1 * std::max(1.0, static_cast<double>(c.speed)));
    allowed = static_cast<std::int64_t>(std::floor(sim_clock / dt + 1e-9));
  }
  session.SetAllowedTick(std::min(allowed, exit_tick));
  return allowed;
}

// mouse orbit and zoom in the 3D view (outside the panels)
void ViewerLoop::MouseOrbit(const ImGuiIO& io) {
  if (io.WantCaptureMouse) return;
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    c.camera = 4;
    c.orbit_yaw -= 0.006 * static_cast<double>(io.MouseDelta.x);
    c.orbit_pitch =
        std::clamp(c.orbit_pitch + 0.006 * static_cast<double>(io.MouseDelta.y), -1.5, 1.5);
  }
  if (io.MouseWheel != 0.0f) {
    c.camera = 4;
    c.orbit_distance =
        std::clamp(c.orbit_distance * std::pow(0.9, static_cast<double>(io.MouseWheel)), 0.2, 30.0);
  }
}

// the left panel
void ViewerLoop::ControlPanel(int fbh, std::int64_t allowed) {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_Once);
  ImGui::SetNextWindowSize(ImVec2(340, static_cast<float>(fbh) - 16), ImGuiCond_Once);
  ImGui::Begin("deltabench view", nullptr, ImGuiWindowFlags_NoCollapse);
  PlaybackControls(allowed);
  ImGui::Separator();
  WindControls();
  ImGui::Separator();
  PayloadControls();
  ImGui::Separator();
  ControllerAndCamera();
  ImGui::Separator();
  EventLog();
  ImGui::End();
}

// time, status and controller; run / pause, step, reset and the speed
void ViewerLoop::PlaybackControls(std::int64_t allowed) {
  ImGui::Text("t = %.3f s of %.1f s", f.t, config.episode.duration);
  ImGui::TextWrapped("status: %s", f.status.c_str());
  ImGui::Text("controller: %s", f.controller.c_str());
  if (ImGui::Button(c.paused ? "Run" : "Pause")) {
    c.paused = !c.paused;
    sim_clock = f.t;
  }
  ImGui::SameLine();
  if (ImGui::Button("Step") && !fast) {
    c.paused = true;
    allowed = std::max(f.tick, allowed) + step_ticks;
    sim_clock = static_cast<double>(allowed) * dt;
    session.SetAllowedTick(std::min(allowed, exit_tick));
  }
  ImGui::SameLine();
  if (ImGui::Button("Reset")) {
    session.Restart();
    const bool paused = c.paused;
    const int camera = c.camera;
    c = InitialControls(config, controllers);
    c.paused = paused;
    c.camera = camera;
    sim_clock = 0.0;
    seen_events = 0;
  }
  ImGui::SliderFloat("speed", &c.speed, 0.1f, 10.0f, "%.2fx", ImGuiSliderFlags_Logarithmic);
}

// the mean wind and a gust along it
void ViewerLoop::WindControls() {
  ImGui::TextUnformatted("wind");
  ImGui::SliderFloat("mean [m/s]", &c.wind_speed, 0.0f, 20.0f, "%.1f");
  if (ImGui::IsItemDeactivatedAfterEdit()) Submit("wind.speed=" + Num(c.wind_speed));
  ImGui::SliderFloat("toward [deg]", &c.wind_direction, 0.0f, 360.0f, "%.0f");
  if (ImGui::IsItemDeactivatedAfterEdit()) Submit("wind.direction=" + Num(c.wind_direction));
  ImGui::SliderFloat("gust [m/s]", &c.gust_amplitude, 0.0f, 10.0f, "%.1f");
  ImGui::SliderFloat("gust rise [s]", &c.gust_rise, 0.1f, 3.0f, "%.1f");
  if (ImGui::Button("Fire gust")) {
    const double az = static_cast<double>(c.wind_direction) * M_PI / 180.0;
    const double a = static_cast<double>(c.gust_amplitude);
    Submit("wind.gust amplitude=" + Num(a * std::cos(az)) + "," + Num(a * std::sin(az)) +
           ",0 rise=" + Num(c.gust_rise));
  }
  ImGui::Text("turbulence: %s (as configured)", config.turbulence_on ? "on" : "off");
}

// attach, release or swap the payload, telling the controller or not
void ViewerLoop::PayloadControls() {
  ImGui::Text("payload: %s", f.payload_attached ? "attached" : "none");
  ImGui::SliderFloat("mass [kg]", &c.payload_mass, 0.01f, 1.0f, "%.3f");
  ImGui::Checkbox("tell the controller (belief)", &c.tell_controller);
  const std::string belief = c.tell_controller ? " belief=update" : "";
  if (f.payload_attached) {
    if (ImGui::Button("Release")) Submit("payload.release" + belief);
    ImGui::SameLine();
    if (ImGui::Button("Swap for mass")) {
      Submit("payload.release" + belief);
      Submit("payload.attach mass=" + Num(c.payload_mass) + belief);
    }
  } else if (ImGui::Button("Attach")) {
    Submit("payload.attach mass=" + Num(c.payload_mass) + belief);
  }
}

// the controller to switch to, the camera and the ghost
void ViewerLoop::ControllerAndCamera() {
  const std::string current =
      controllers.empty() ? "" : controllers[static_cast<std::size_t>(c.controller)];
  if (ImGui::BeginCombo("controller", current.c_str())) {
    for (std::size_t i = 0; i < controllers.size(); ++i) {
      if (ImGui::Selectable(controllers[i].c_str(), static_cast<int>(i) == c.controller) &&
          static_cast<int>(i) != c.controller) {
        c.controller = static_cast<int>(i);
        Submit("controller.switch " + controllers[i]);
      }
    }
    ImGui::EndCombo();
  }
  const char* cameras[] = {"chase", "side", "top", "effector", "orbit (drag / wheel)"};
  ImGui::Combo("camera", &c.camera, cameras, 5);
  ImGui::Checkbox("estimated pose (ghost)", &c.show_estimate);
}

// the last events applied, the dropped ones, the last message, and saving the events
void ViewerLoop::EventLog() {
  const std::vector<std::string> recorded = session.Recorded();
  ImGui::Text("events applied: %zu", recorded.size());
  const std::size_t shown = std::min<std::size_t>(recorded.size(), 6);
  for (std::size_t i = recorded.size() - shown; i < recorded.size(); ++i) {
    ImGui::TextWrapped("  %s", recorded[i].c_str());
  }
  for (const std::string& d : session.Dropped()) ImGui::TextWrapped("dropped %s", d.c_str());
  if (!c.message.empty()) ImGui::TextWrapped("%s", c.message.c_str());
  const std::string save_path =
      options.save_events_path.empty() ? "viewer_events.txt" : options.save_events_path;
  if (ImGui::Button("Save events")) {
    try {
      WriteEventScript(save_path, recorded, "");
      c.message = "saved " + save_path;
    } catch (const bench::InputError& e) {
      c.message = e.what();
    }
  }
}

// live plots of the base's and the end-effector's errors, bottom right
void ViewerLoop::ErrorPlots(int fbw, int fbh) const {
  const float plot_x = 356.0f;
  ImGui::SetNextWindowPos(ImVec2(plot_x, static_cast<float>(fbh) - 178.0f), ImGuiCond_Once);
  ImGui::SetNextWindowSize(
      ImVec2(std::max(200.0f, static_cast<float>(fbw) - plot_x - 8.0f), 170.0f), ImGuiCond_Once);
  ImGui::Begin("errors", nullptr, ImGuiWindowFlags_NoCollapse);
  const auto plot = [](const char* label, const std::vector<float>& v) {
    char overlay[64];
    std::snprintf(overlay, sizeof overlay, "%s %.1f mm", label,
                  v.empty() ? 0.0 : static_cast<double>(v.back()));
    const std::size_t n = std::min<std::size_t>(v.size(), 1000);  // last 10 s
    ImGui::PlotLines("##plot", v.data() + (v.size() - n), static_cast<int>(n), 0, overlay, 0.0f,
                     FLT_MAX, ImVec2(ImGui::GetContentRegionAvail().x, 62.0f));
  };
  ImGui::PushID("base");
  plot("base error", f.base_error_mm);
  ImGui::PopID();
  if (config.vehicle.arm.enabled) {
    ImGui::PushID("ee");
    plot("end-effector error", f.ee_error_mm);
    ImGui::PopID();
  }
  ImGui::End();
}

// the 3D view of frame f over the whole window (fbw x fbh px), the UI on top
void DrawWindow(const bench::ScenarioConfig& config, const Frame& f, const Controls& c, int fbw,
                int fbh, render::SceneRenderer* renderer) {
  glViewport(0, 0, fbw, fbh);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);
  if (fbw > 0 && fbh > 0 && f.tick >= 0) {
    renderer->Draw(BuildScene(config, f, c.show_estimate), ViewCamera(c, f), 0, fbw, fbh);
  } else {
    glClearColor(0.95f, 0.96f, 0.97f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

// stops the episode, saves the session's events when asked and says where it stopped
void StopSession(Session* session, const Frame& f, const ViewerOptions& options, std::ostream& out,
                 std::ostream& err) {
  session->Stop();
  const std::vector<std::string> recorded = session->Recorded();
  if (!options.save_events_path.empty()) {
    std::string header = "# deltabench view session: " + options.config_path;
    for (const std::string& s : options.sets) header += " --set " + s;
    header +=
        "\n# replay headless: deltabench run CONFIG [--set ...] --event \"LINE\" for each line\n";
    WriteEventScript(options.save_events_path, recorded, header);
    out << "wrote " << options.save_events_path << " (" << recorded.size() << " events)\n";
  }
  for (const std::string& d : session->Dropped()) err << "warning: dropped " << d << "\n";
  out << "viewer: stopped at t = " << FormatDouble(f.t) << " s, " << f.status << "\n";
}

}  // namespace

int RunViewer(const bench::ScenarioConfig& config, const ViewerOptions& options, std::ostream& out,
              std::ostream& err) {
  const double dt = config.vehicle.world.dt;
  std::vector<bench::Event> script;
  if (!options.script_path.empty()) script = ReadEventScript(options.script_path, config);
  const bool fast = !options.script_path.empty() && options.exit_after >= 0.0;
  const auto end_tick = static_cast<std::int64_t>(std::llround(config.episode.duration / dt));
  std::int64_t exit_tick =
      options.exit_after >= 0.0 ? std::llround(options.exit_after / dt) : INT64_MAX;
  if (exit_tick >= end_tick) exit_tick = INT64_MAX;  // fly to the end (complete telemetry)
  const std::vector<std::string> controllers = control::ControllerNames();

  Window win;
  OpenWindow(options, fast, &win);
  auto renderer = std::make_unique<render::SceneRenderer>();

  Session session(config);
  session.SetScript(script);
  session.SetTelemetryPath(options.telemetry_path);
  session.Restart();
  ViewerLoop loop(config, options, controllers, &session, fast, exit_tick);
  loop.last_wall = glfwGetTime();
  while (true) {
    const double wall_dt = loop.BeginFrame(win.window);
    const std::int64_t allowed = loop.Pace(wall_dt);
    int fbw = 0;
    int fbh = 0;
    glfwGetFramebufferSize(win.window, &fbw, &fbh);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    loop.MouseOrbit(ImGui::GetIO());
    loop.ControlPanel(fbh, allowed);
    loop.ErrorPlots(fbw, fbh);
    ImGui::Render();

    DrawWindow(config, loop.f, loop.c, fbw, fbh, renderer.get());
    if (loop.final_frame) {
      if (!options.screenshot_path.empty()) {
        render::WritePng(ReadFramebuffer(fbw, fbh), options.screenshot_path);
        out << "wrote " << options.screenshot_path << " (" << fbw << "x" << fbh << ")\n";
      }
      break;
    }
    glfwSwapBuffers(win.window);
  }

  const Frame& f = loop.f;
  StopSession(&session, f, options, out, err);
  renderer.reset();  // while the context is current
  const bool failed = f.status.rfind("error", 0) == 0 ||
                      (f.finished && f.status.rfind("ok", 0) != 0 && f.status != "stopped");
  return failed ? bench::kExitFailure : bench::kExitOk;
}

}  // namespace deltabench::viewer
