// Time per 1280x720 headless snapshot (bench/render): scene drawing + MSAA resolve +
// read-back, then PNG encoding, with the EGL context created once and reused, as
// `deltabench snapshot` does it. BM_Snapshot reports the split as counters (render_ms:
// draw + read-back, png_ms: encoding); the other benchmarks time each part alone.
//
//   build/release/bench/perf/deltabench_render_perf --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true      (one command line)

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bench/render/camera.h"
#include "bench/render/image.h"
#include "bench/render/offscreen_renderer.h"
#include "bench/render/scene_builder.h"
#include "physics/vehicle_config.h"

namespace {

using namespace deltabench;

// the default vehicle with its payload, a figure-eight base path (reference and actual),
// the wind arrow and the overlay: what a snapshot of an episode holds
struct PerfScene {
  render::Scene scene;
  render::Camera camera;
};

PerfScene MakeScene() {
  physics::VehicleConfig config;
  config.payload.mass = 0.2;
  const Eigen::Vector3d p_WB = config.world.initial_position;
  render::SceneBuilder builder(config);
  builder.AddVehicle(render::SceneBuilder::KinematicPoses(
      config, p_WB, Eigen::Quaterniond::Identity(), config.arm.q_initial));
  std::vector<Eigen::Vector3d> ref;
  std::vector<Eigen::Vector3d> actual;
  for (int i = 0; i <= 400; ++i) {
    const double s = 6.283185307179586 * i / 400.0;
    ref.emplace_back(p_WB.x() + std::sin(s), p_WB.y() + 0.5 * std::sin(2.0 * s), p_WB.z());
    actual.emplace_back(p_WB.x() + 1.02 * std::sin(s), p_WB.y() + 0.5 * std::sin(2.0 * s) + 0.02,
                        p_WB.z() + 0.01 * std::cos(s));
  }
  builder.AddTrajectory(ref, render::TrajectoryKind::kBaseReference);
  builder.AddTrajectory(actual, render::TrajectoryKind::kBaseActual);
  builder.SetWind(p_WB + Eigen::Vector3d(0.0, 0.0, 0.35), {4.0, 1.5, 0.0});
  builder.SetOverlay(2.0, "ndob_hpf", 0.012, 0.008);
  return {builder.scene(), render::Camera::Chase(p_WB, 0.0)};
}

std::unique_ptr<render::OffscreenRenderer> Renderer(benchmark::State& state) {
  std::string error;
  auto renderer = render::OffscreenRenderer::Create(&error);
  if (!renderer) state.SkipWithError(error.c_str());
  return renderer;
}

constexpr int kWidth = 1280;
constexpr int kHeight = 720;

// the whole snapshot at the PNG level the CLI uses, with its split
void BM_Snapshot(benchmark::State& state) {
  const auto renderer = Renderer(state);
  if (!renderer) return;
  const PerfScene s = MakeScene();
  double render_s = 0.0;
  double png_s = 0.0;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const render::Image image = renderer->Render(s.scene, s.camera, kWidth, kHeight);
    const auto t1 = std::chrono::steady_clock::now();
    const std::vector<std::uint8_t> png = render::EncodePng(image);
    const auto t2 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(png.data());
    render_s += std::chrono::duration<double>(t1 - t0).count();
    png_s += std::chrono::duration<double>(t2 - t1).count();
    bytes = png.size();
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["render_ms"] = 1e3 * render_s / n;
  state.counters["png_ms"] = 1e3 * png_s / n;
  state.counters["png_kB"] = static_cast<double>(bytes) / 1e3;
  state.SetLabel(renderer->description());
}
BENCHMARK(BM_Snapshot)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// draw + resolve + read-back alone
void BM_RenderReadback(benchmark::State& state) {
  const auto renderer = Renderer(state);
  if (!renderer) return;
  const PerfScene s = MakeScene();
  for (auto _ : state) {
    const render::Image image = renderer->Render(s.scene, s.camera, kWidth, kHeight);
    benchmark::DoNotOptimize(image.rgb.data());
  }
}
BENCHMARK(BM_RenderReadback)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// PNG encoding alone, per zlib level (the CLI default is EncodePng's default)
void BM_EncodePng(benchmark::State& state) {
  const auto renderer = Renderer(state);
  if (!renderer) return;
  const PerfScene s = MakeScene();
  const render::Image image = renderer->Render(s.scene, s.camera, kWidth, kHeight);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::vector<std::uint8_t> png =
        render::EncodePng(image, static_cast<int>(state.range(0)));
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["png_kB"] = static_cast<double>(bytes) / 1e3;
}
BENCHMARK(BM_EncodePng)
    ->Arg(9)
    ->Arg(6)
    ->Arg(3)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
