// Time per 1280x720 snapshot of the default vehicle (render + read-back + PNG), with the
// EGL context created once and reused.

#include <benchmark/benchmark.h>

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

render::Scene PerfScene(Eigen::Vector3d* p_WB) {
  physics::VehicleConfig config;
  config.payload.mass = 0.2;
  *p_WB = config.world.initial_position;
  render::SceneBuilder builder(config);
  builder.AddVehicle(render::SceneBuilder::KinematicPoses(
      config, *p_WB, Eigen::Quaterniond::Identity(), config.arm.q_initial));
  std::vector<Eigen::Vector3d> ref;
  std::vector<Eigen::Vector3d> actual;
  for (int i = 0; i <= 400; ++i) {
    const double s = 6.283185307179586 * i / 400.0;
    ref.emplace_back(std::sin(s), 0.5 * std::sin(2.0 * s), 1.0);
    actual.emplace_back(1.02 * std::sin(s), 0.5 * std::sin(2.0 * s) + 0.02,
                        1.0 + 0.01 * std::cos(s));
  }
  builder.AddTrajectory(ref, render::TrajectoryKind::kBaseReference);
  builder.AddTrajectory(actual, render::TrajectoryKind::kBaseActual);
  builder.SetWind(*p_WB + Eigen::Vector3d(0.4, 0.4, 0.3), {4.0, 1.5, 0.0});
  builder.SetOverlay(2.0, "ndob_hpf", 0.012, 0.008);
  return builder.scene();
}

void BM_Snapshot1280x720(benchmark::State& state) {
  std::string error;
  auto renderer = render::OffscreenRenderer::Create(&error);
  if (!renderer) {
    state.SkipWithError(error.c_str());
    return;
  }
  Eigen::Vector3d p_WB;
  const render::Scene scene = PerfScene(&p_WB);
  const render::Camera camera = render::Camera::Chase(p_WB, 0.0);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const render::Image image = renderer->Render(scene, camera, 1280, 720);
    const std::vector<std::uint8_t> png =
        render::EncodePng(image, static_cast<int>(state.range(0)));
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["png_kB"] = static_cast<double>(bytes) / 1000.0;
  state.SetLabel(renderer->description());
}
BENCHMARK(BM_Snapshot1280x720)
    ->Arg(6)
    ->Arg(3)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_RenderOnly1280x720(benchmark::State& state) {
  std::string error;
  auto renderer = render::OffscreenRenderer::Create(&error);
  if (!renderer) {
    state.SkipWithError(error.c_str());
    return;
  }
  Eigen::Vector3d p_WB;
  const render::Scene scene = PerfScene(&p_WB);
  const render::Camera camera = render::Camera::Chase(p_WB, 0.0);
  for (auto _ : state) {
    const render::Image image = renderer->Render(scene, camera, 1280, 720);
    benchmark::DoNotOptimize(image.rgb.data());
  }
}
BENCHMARK(BM_RenderOnly1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EncodePng1280x720(benchmark::State& state) {
  std::string error;
  auto renderer = render::OffscreenRenderer::Create(&error);
  if (!renderer) {
    state.SkipWithError(error.c_str());
    return;
  }
  Eigen::Vector3d p_WB;
  const render::Scene scene = PerfScene(&p_WB);
  const render::Image image = renderer->Render(scene, render::Camera::Chase(p_WB, 0.0), 1280, 720);
  for (auto _ : state) {
    const std::vector<std::uint8_t> png =
        render::EncodePng(image, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(png.data());
  }
}
BENCHMARK(BM_EncodePng1280x720)
    ->Arg(6)
    ->Arg(3)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
