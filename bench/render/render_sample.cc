// Renders the default vehicle at its initial pose to a PNG.
//
//   deltabench_render_sample OUT.png [chase|side|top|effector] [WIDTH HEIGHT]

#include <cstdlib>
#include <iostream>
#include <string>

#include "bench/render/camera.h"
#include "bench/render/offscreen_renderer.h"
#include "bench/render/scene_builder.h"
#include "physics/vehicle_config.h"

int main(int argc, char** argv) {
  using namespace deltabench;
  if (argc < 2) {
    std::cerr << "usage: " << argv[0] << " OUT.png [chase|side|top|effector] [WIDTH HEIGHT]\n";
    return 2;
  }
  try {
    const std::string out = argv[1];
    const render::Camera::Preset preset = render::Camera::ParsePreset(argc > 2 ? argv[2] : "chase");
    const int width = argc > 4 ? std::atoi(argv[3]) : 1280;
    const int height = argc > 4 ? std::atoi(argv[4]) : 720;

    const physics::VehicleConfig config;
    const Eigen::Vector3d p_WB = config.world.initial_position;
    const double yaw = config.world.initial_yaw;
    const Eigen::Quaterniond q_WB(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    const auto poses =
        render::SceneBuilder::KinematicPoses(config, p_WB, q_WB, config.arm.q_initial);
    render::SceneBuilder builder(config);
    builder.AddVehicle(poses);
    Eigen::Vector3d p_WE = p_WB;
    for (const auto& pose : poses) {
      if (pose.name == "platform") p_WE = pose.p_W;
    }

    std::string error;
    auto renderer = render::OffscreenRenderer::Create(&error);
    if (!renderer) {
      std::cerr << error << "\n";
      return 1;
    }
    const render::Camera camera = render::Camera::FromPreset(preset, p_WB, yaw, p_WE);
    render::WritePng(renderer->Render(builder.scene(), camera, width, height), out);
    std::cout << out << " (" << width << "x" << height << ", " << renderer->description() << ")\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
