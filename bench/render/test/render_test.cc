#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <thread>

#include "bench/render/bitmap_font.h"
#include "bench/render/camera.h"
#include "bench/render/image.h"
#include "bench/render/offscreen_renderer.h"
#include "bench/render/scene_builder.h"
#include "common/constants.h"
#include "physics/aerial_manipulator.h"
#include "physics/vehicle_config.h"

namespace deltabench::render {
namespace {

std::array<int, 3> Pixel(const Image& image, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * image.width + x) * 3;
  return {image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]};
}

bool Near(const std::array<int, 3>& a, const Eigen::Vector3i& b, int tolerance) {
  return std::abs(a[0] - b.x()) <= tolerance && std::abs(a[1] - b.y()) <= tolerance &&
         std::abs(a[2] - b.z()) <= tolerance;
}

// centroid (pixel centres) and count of the pixels within `tolerance` of `colour`
Eigen::Vector3d ColourCentroid(const Image& image, const Eigen::Vector3i& colour, int tolerance) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (Near(Pixel(image, x, y), colour, tolerance)) sum += Eigen::Vector3d(x + 0.5, y + 0.5, 1);
    }
  }
  if (sum.z() > 0) {
    sum.x() /= sum.z();
    sum.y() /= sum.z();
  }
  return sum;
}

double LuminanceVariance(const Image& image) {
  double sum = 0.0;
  double sum2 = 0.0;
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  for (std::size_t i = 0; i < n; ++i) {
    const double l =
        0.2126 * image.rgb[3 * i] + 0.7152 * image.rgb[3 * i + 1] + 0.0722 * image.rgb[3 * i + 2];
    sum += l;
    sum2 += l * l;
  }
  const double mean = sum / static_cast<double>(n);
  return sum2 / static_cast<double>(n) - mean * mean;
}

struct DefaultVehicle {
  physics::VehicleConfig config;
  std::vector<physics::BodyPose> poses;
  Scene scene;
  Eigen::Vector3d p_WB;
  Eigen::Vector3d p_WE;
};

DefaultVehicle MakeDefaultVehicle() {
  DefaultVehicle v;
  v.config.payload.mass = 0.2;
  v.p_WB = v.config.world.initial_position;
  v.poses = SceneBuilder::KinematicPoses(v.config, v.p_WB, Eigen::Quaterniond::Identity(),
                                         v.config.arm.q_initial);
  SceneBuilder builder(v.config);
  EXPECT_EQ(builder.AddVehicle(v.poses), 0);
  v.scene = builder.scene();
  for (const auto& pose : v.poses) {
    if (pose.name == "platform") v.p_WE = pose.p_W;
  }
  return v;
}

class RenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { renderer_ = OffscreenRenderer::Create(&error_).release(); }
  static void TearDownTestSuite() {
    delete renderer_;
    renderer_ = nullptr;
  }
  void SetUp() override {
    if (renderer_ == nullptr) GTEST_SKIP() << "no EGL rendering here: " << error_;
  }
  static OffscreenRenderer* renderer_;
  static std::string error_;
};

OffscreenRenderer* RenderTest::renderer_ = nullptr;
std::string RenderTest::error_;

// ---- no GL needed ---------------------------------------------------------------------

TEST(CameraTest, TargetProjectsToTheImageCentreAndRightIsRight) {
  const Camera camera = Camera::Orbit(0.3, 0.4, 2.0, {1.0, 2.0, 1.0});
  const Eigen::Vector2d centre = camera.Project({1.0, 2.0, 1.0}, 640, 480);
  EXPECT_NEAR(centre.x(), 320.0, 1e-9);
  EXPECT_NEAR(centre.y(), 240.0, 1e-9);
  EXPECT_NEAR((camera.eye() - camera.target()).norm(), 2.0, 1e-12);
  // camera right = forward x up; a point displaced along it lands right of the centre
  const Eigen::Vector3d forward = (camera.target() - camera.eye()).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector2d p = camera.Project(camera.target() + 0.1 * right, 640, 480);
  EXPECT_GT(p.x(), 330.0);
  EXPECT_NEAR(p.y(), 240.0, 1e-6);
  // above the target is up in the image (smaller y)
  EXPECT_LT(camera.Project(camera.target() + Eigen::Vector3d(0, 0, 0.1), 640, 480).y(), 230.0);
  // a point behind the camera has no image
  EXPECT_TRUE(std::isnan(camera.Project(camera.eye() - forward, 640, 480).x()));
}

TEST(CameraTest, VerticalFieldOfViewSpansTheImageHeight) {
  const Camera camera({0, 0, 0}, {1, 0, 0}, Eigen::Vector3d::UnitZ(), 60.0);
  // a point at 30° elevation lies on the top edge
  const Eigen::Vector2d p = camera.Project({1.0, 0.0, std::tan(kPi / 6.0)}, 800, 600);
  EXPECT_NEAR(p.y(), 0.0, 1e-9);
  EXPECT_NEAR(p.x(), 400.0, 1e-9);
}

// What each preset intends (camera.cc): its aim point (the subject moved by `aim`), the
// eye's distance from it, its elevation above the horizontal and its azimuth from the heading.
struct PresetIntent {
  const char* name;
  bool effector;        // subject: the end-effector (else the base)
  Eigen::Vector3d aim;  // m, aim point - subject (W)
  double distance;      // m, |eye - aim point|
  double elevation;     // rad, of the eye seen from the aim point
  double azimuth;       // rad, of the eye from the aim point, counter-clockwise from the heading
};

TEST(CameraTest, PresetsParseAndLookAtTheirSubject) {
  const Eigen::Vector3d p_WB{1.0, -0.5, 1.2};
  const Eigen::Vector3d p_WE{1.0, -0.5, 0.95};
  const double yaw = 0.7;
  const PresetIntent intents[] = {
      // chase: behind, a little to the right and above, aimed 9 cm below the base
      {"chase", false, {0.0, 0.0, -0.09}, 1.0, 0.36, kPi + 0.5},
      // side: from the right-hand side, nearly level (5 cm up at 1 m), aimed 12 cm below
      {"side", false, {0.0, 0.0, -0.12}, std::hypot(1.0, 0.05), std::atan2(0.05, 1.0), -0.5 * kPi},
      // top: straight down on the base from 2.5 m, the heading up in the image
      {"top", false, {0.0, 0.0, 0.0}, 2.5, 0.5 * kPi, 0.0},
      // effector: close-up from the front-right, aimed 4 cm above the effector
      {"effector", true, {0.0, 0.0, 0.04}, 0.45, 0.25, -0.6},
  };
  const double fov = 40.0 * kPi / 180.0;  // the default vertical field of view
  for (const PresetIntent& intent : intents) {
    const Camera::Preset preset = Camera::ParsePreset(intent.name);
    EXPECT_EQ(Camera::PresetName(preset), intent.name);
    const Camera camera = Camera::FromPreset(preset, p_WB, yaw, p_WE);
    const Eigen::Vector3d subject = intent.effector ? p_WE : p_WB;
    const Eigen::Vector3d aim = subject + intent.aim;
    // the aim point is the image centre and the target; the eye where intended
    EXPECT_LT((camera.target() - aim).norm(), 1e-12) << intent.name;
    const Eigen::Vector2d c_aim = camera.Project(aim, 1280, 720);
    EXPECT_NEAR(c_aim.x(), 640.0, 1e-9) << intent.name;
    EXPECT_NEAR(c_aim.y(), 360.0, 1e-9) << intent.name;
    const Eigen::Vector3d eye = camera.eye() - aim;
    EXPECT_NEAR(eye.norm(), intent.distance, 1e-12) << intent.name;
    EXPECT_NEAR(std::asin(eye.z() / eye.norm()), intent.elevation, 1e-6) << intent.name;
    if (intent.elevation < 0.5 * kPi) {
      const double azimuth = std::atan2(eye.y(), eye.x()) - yaw;
      EXPECT_NEAR(std::remainder(azimuth - intent.azimuth, 2.0 * kPi), 0.0, 1e-12) << intent.name;
    }
    // so the subject, h above the aim point, lands straight above the centre (below for
    // h < 0) by f h cos(el) / (d - h sin(el)) pixels: f = 360 / tan(fov / 2) is the focal
    // length in pixels, h cos(el) the offset across the view and d - h sin(el) its depth
    // along it (the view looks down by el). This is the preset's intended framing.
    const double h = -intent.aim.z();
    const double f = 360.0 / std::tan(0.5 * fov);
    const double rows_up =
        f * h * std::cos(intent.elevation) / (intent.distance - h * std::sin(intent.elevation));
    const Eigen::Vector2d c = camera.Project(subject, 1280, 720);
    std::printf("%s: subject at (%.3f, %.3f) px, intended (640, %.3f)\n", intent.name, c.x(), c.y(),
                360.0 - rows_up);
    EXPECT_NEAR(c.x(), 640.0, 1e-6) << intent.name;
    EXPECT_NEAR(c.y(), 360.0 - rows_up, 1e-6) << intent.name;
  }
  // top: the heading points up in the image
  const Camera top = Camera::FromPreset(Camera::Preset::kTop, p_WB, yaw, p_WE);
  const Eigen::Vector2d ahead =
      top.Project(p_WB + 0.1 * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0), 1280, 720);
  EXPECT_NEAR(ahead.x(), 640.0, 1e-6);
  EXPECT_LT(ahead.y(), 360.0 - 10.0);
  EXPECT_THROW(Camera::ParsePreset("front"), std::invalid_argument);
  EXPECT_THROW(Camera({0, 0, 0}, {0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(Camera({0, 0, 0}, {0, 0, -1}), std::invalid_argument);
}

TEST(BitmapFontTest, GlyphsHaveTheirPixels) {
  int h = 0;
  int space = 0;
  for (int r = 0; r < kGlyphHeight; ++r) {
    for (int c = 0; c < kGlyphWidth; ++c) {
      h += GlyphPixel('H', c, r) ? 1 : 0;
      space += GlyphPixel(' ', c, r) ? 1 : 0;
    }
    EXPECT_TRUE(GlyphPixel('|', 2, r));
  }
  EXPECT_EQ(h, 17);
  EXPECT_EQ(space, 0);
  // outside the printable range shows '?'
  for (int r = 0; r < kGlyphHeight; ++r) {
    for (int c = 0; c < kGlyphWidth; ++c) EXPECT_EQ(GlyphPixel('\n', c, r), GlyphPixel('?', c, r));
  }
  EXPECT_THROW(GlyphPixel('A', 5, 0), std::out_of_range);
}

TEST(PngTest, WritesTheRequestedSizeAndReadsBackTheSameBytes) {
  Image image;
  image.width = 333;
  image.height = 171;
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  for (std::size_t i = 0; i < image.rgb.size(); ++i) {
    image.rgb[i] = static_cast<std::uint8_t>((i * 7 + i / 999) & 0xFF);
  }
  const std::string path =
      (std::filesystem::temp_directory_path() / "deltabench_render_test.png").string();
  WritePng(image, path);
  const Image back = ReadPng(path);
  EXPECT_EQ(back.width, 333);
  EXPECT_EQ(back.height, 171);
  EXPECT_EQ(back.rgb, image.rgb);
  // no timestamp: the file is exactly the encoded bytes, the same every time
  std::ifstream file(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(file)),
                                        std::istreambuf_iterator<char>());
  EXPECT_EQ(bytes, EncodePng(image));
  std::filesystem::remove(path);
  EXPECT_THROW(WritePng(image, "/nonexistent-dir/x.png"), std::runtime_error);
  EXPECT_THROW(ReadPng("/nonexistent-dir/x.png"), std::runtime_error);
  Image bad = image;
  bad.rgb.pop_back();
  EXPECT_THROW(EncodePng(bad), std::invalid_argument);
}

TEST(SceneBuilderTest, KinematicPosesMatchThePhysicsAtRest) {
  physics::VehicleConfig config;
  config.payload.mass = 0.1;
  const physics::AerialManipulator vehicle(config, nullptr);
  const std::vector<physics::BodyPose> physics_poses = vehicle.BodyPoses();
  const std::vector<physics::BodyPose> poses = SceneBuilder::KinematicPoses(
      config, config.world.initial_position, Eigen::Quaterniond::Identity(), config.arm.q_initial);
  ASSERT_EQ(poses.size(), physics_poses.size());
  ASSERT_EQ(poses.size(), 1u + 1u + 3u + 6u + 1u);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(poses[i].name, physics_poses[i].name);
    EXPECT_LT((poses[i].p_W - physics_poses[i].p_W).norm(), 1e-9) << poses[i].name;
    // the axis the drawing uses: x for arms and rods, all axes for the others
    const Eigen::Matrix3d R = poses[i].q_W.toRotationMatrix();
    const Eigen::Matrix3d R_phys = physics_poses[i].q_W.toRotationMatrix();
    EXPECT_LT((R.col(0) - R_phys.col(0)).norm(), 1e-9) << poses[i].name;
  }
  SceneBuilder builder(config);
  EXPECT_EQ(builder.AddVehicle(physics_poses), 0);
}

TEST(SceneBuilderTest, RotorDiscsSitInTheXLayout) {
  physics::VehicleConfig config;
  config.quad.arm_length = 0.21;
  config.quad.rotor_height = 0.015;
  const Eigen::Vector3d p_WB{0.5, -1.0, 2.0};
  const double yaw = 0.4;
  const Eigen::Quaterniond q_WB(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  SceneBuilder builder(config);
  builder.AddVehicle(SceneBuilder::KinematicPoses(config, p_WB, q_WB, config.arm.q_initial));
  std::vector<Eigen::Vector3d> discs;
  for (const SceneBody& body : builder.scene().bodies) {
    if (body.opacity < 1.0f) discs.push_back(q_WB.inverse() * (body.p_W - p_WB));
  }
  ASSERT_EQ(discs.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const double a = kPi / 4.0 + i * kPi / 2.0;
    EXPECT_NEAR(discs[i].x(), 0.21 * std::cos(a), 1e-12);
    EXPECT_NEAR(discs[i].y(), 0.21 * std::sin(a), 1e-12);
    EXPECT_GT(discs[i].z(), 0.015);
    EXPECT_LT(discs[i].z(), 0.015 + 0.02);
  }
}

// a suspended payload's cable (physics::BodyPose "cable") is drawn as a thin cylinder from
// the anchor to the payload
TEST(SceneBuilderTest, CableIsDrawnFromTheAnchorToThePayload) {
  physics::VehicleConfig config;
  SceneBuilder builder(config);
  physics::BodyPose cable;
  cable.name = "cable";
  cable.p_W = {0.1, 0.2, 0.5};
  cable.length = 0.3;
  cable.q_W =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ());
  EXPECT_EQ(builder.AddVehicle({cable}), 0);
  ASSERT_EQ(builder.scene().bodies.size(), 1u);
  const SceneBody& body = builder.scene().bodies[0];
  EXPECT_EQ(body.kind, SceneBody::Kind::kCylinder);
  EXPECT_NEAR(body.size.y(), 0.3, 1e-12);  // its length
  EXPECT_LT((body.p_W - cable.p_W).norm(), 1e-12);
  EXPECT_NEAR(std::abs((body.q_W * Eigen::Vector3d::UnitZ()).z()), 1.0, 1e-12);  // vertical
}

TEST(SceneBuilderTest, UnknownBodiesGetADefaultShape) {
  physics::VehicleConfig config;
  SceneBuilder builder(config);
  physics::BodyPose odd;
  odd.name = "cable_segment_3";
  odd.mass = 0.004 / 3.0 * kPi;  // a 1 cm sphere of water
  odd.p_W = {0.1, 0.2, 0.3};
  EXPECT_EQ(builder.AddVehicle({odd}), 1);
  ASSERT_EQ(builder.scene().bodies.size(), 1u);
  EXPECT_EQ(builder.scene().bodies[0].kind, SceneBody::Kind::kSphere);
  EXPECT_NEAR(builder.scene().bodies[0].size.x(), 0.01, 1e-12);
}

TEST(NoEglTest, DisabledByEnvironmentGivesAClearError) {
  ::setenv("DELTABENCH_EGL_DISABLE", "1", 1);
  std::string error;
  const auto renderer = OffscreenRenderer::Create(&error);
  ::unsetenv("DELTABENCH_EGL_DISABLE");
  EXPECT_EQ(renderer, nullptr);
  EXPECT_NE(error.find("DELTABENCH_EGL_DISABLE"), std::string::npos) << error;
}

// A process whose EGL has no vendor driver (libglvnd pointed at no vendor file): Create
// returns null and names the missing pieces. Runs in a fresh child process.
TEST(NoEglTest, NoDriverGivesAClearError) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        ::setenv("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/deltabench_no_vendor.json", 1);
        ::setenv("__EGL_VENDOR_LIBRARY_DIRS", "/nonexistent", 1);
        std::string error;
        const auto renderer = OffscreenRenderer::Create(&error);
        std::fprintf(stderr, "%s\n", error.c_str());
        std::exit(renderer == nullptr && !error.empty() ? 3 : 0);
      },
      ::testing::ExitedWithCode(3), "render: .*(EGL|libEGL).*missing");
}

// ---- rendering --------------------------------------------------------------------------

TEST_F(RenderTest, VehicleImageIsNotBlank) {
  const DefaultVehicle v = MakeDefaultVehicle();
  const Camera camera = Camera::Chase(v.p_WB, 0.0);
  Scene empty;
  const Image background = renderer_->Render(empty, camera, 320, 240);
  const Image image = renderer_->Render(v.scene, camera, 320, 240);
  ASSERT_EQ(image.width, 320);
  ASSERT_EQ(image.height, 240);
  ASSERT_EQ(image.rgb.size(), 320u * 240u * 3u);
  const double variance = LuminanceVariance(image);
  std::printf("luminance variance: vehicle %.1f, background %.1f\n", variance,
              LuminanceVariance(background));
  EXPECT_GT(variance, 3.0 * LuminanceVariance(background) + 100.0)
      << "vehicle " << variance << ", background " << LuminanceVariance(background);
  // the vehicle covers a good part of the chase view
  int changed = 0;
  for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
    const int d = std::abs(image.rgb[i] - background.rgb[i]) +
                  std::abs(image.rgb[i + 1] - background.rgb[i + 1]) +
                  std::abs(image.rgb[i + 2] - background.rgb[i + 2]);
    changed += d > 30 ? 1 : 0;
  }
  std::printf("pixels changed by the vehicle: %d of %d\n", changed, 320 * 240);
  EXPECT_GT(changed, 320 * 240 / 50);
  EXPECT_GE(renderer_->samples(), 1);
  EXPECT_FALSE(renderer_->description().empty());
}

TEST_F(RenderTest, MarkersLandWhereTheCameraProjectsThem) {
  DefaultVehicle v = MakeDefaultVehicle();
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3i>> markers = {
      {{0.35, 0.2, 1.1}, {255, 0, 255}},
      {{-0.3, -0.25, 0.8}, {0, 255, 0}},
      {{0.1, -0.4, 1.3}, {255, 255, 0}}};
  for (const auto& [p, colour] : markers) {
    v.scene.markers.push_back(Marker{p, 0.02, colour.cast<float>() / 255.0f});
  }
  const Camera camera = Camera::Orbit(-2.2, 0.35, 2.0, v.p_WB);
  const int w = 640;
  const int h = 480;
  const Image image = renderer_->Render(v.scene, camera, w, h);
  for (const auto& [p, colour] : markers) {
    const Eigen::Vector3d found = ColourCentroid(image, colour, 6);
    const Eigen::Vector2d expected = camera.Project(p, w, h);
    std::printf("marker (%d,%d,%d): %.0f px, centroid off by %.3f px\n", colour.x(), colour.y(),
                colour.z(), found.z(), (found.head<2>() - expected).norm());
    EXPECT_GT(found.z(), 50.0) << colour.transpose();
    EXPECT_LT((found.head<2>() - expected).norm(), 2.0)
        << "colour " << colour.transpose() << " found " << found.head<2>().transpose()
        << " expected " << expected.transpose();
  }
}

TEST_F(RenderTest, SameSceneGivesIdenticalBytes) {
  DefaultVehicle v = MakeDefaultVehicle();
  SceneBuilder builder(v.config);
  builder.AddVehicle(v.poses);
  builder.AddTrajectory({{-1, 0, 1}, {0, 0.5, 1.1}, {1, 0, 1}}, TrajectoryKind::kBaseReference);
  builder.SetWind(v.p_WB + Eigen::Vector3d(0.4, 0.4, 0.2), {3.0, 1.0, 0.0});
  builder.SetOverlay(1.25, "px4", 0.012, 0.008);
  const Camera camera = Camera::Effector(v.p_WE, 0.0);
  const Image a = renderer_->Render(builder.scene(), camera, 400, 300);
  const Image b = renderer_->Render(builder.scene(), camera, 400, 300);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(EncodePng(a), EncodePng(b));
  // the shared context works from another thread as well
  Image c;
  std::thread worker([&] { c = renderer_->Render(builder.scene(), camera, 400, 300); });
  worker.join();
  EXPECT_EQ(a.rgb, c.rgb);
  // a second renderer shares the context and gives the same picture
  std::string error;
  const auto second = OffscreenRenderer::Create(&error);
  ASSERT_NE(second, nullptr) << error;
  EXPECT_EQ(second->Render(builder.scene(), camera, 400, 300).rgb, a.rgb);
}

TEST_F(RenderTest, PngOfARenderHasTheRequestedSize) {
  const DefaultVehicle v = MakeDefaultVehicle();
  const Image image = renderer_->Render(v.scene, Camera::Side(v.p_WB, 0.0), 333, 171);
  const std::string path =
      (std::filesystem::temp_directory_path() / "deltabench_render_side.png").string();
  WritePng(image, path);
  const Image back = ReadPng(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.width, 333);
  EXPECT_EQ(back.height, 171);
  EXPECT_EQ(back.rgb, image.rgb);
  EXPECT_THROW(renderer_->Render(v.scene, Camera(), 0, 10), std::invalid_argument);
  EXPECT_THROW(renderer_->Render(v.scene, Camera(), 10, renderer_->max_size() + 1),
               std::invalid_argument);
}

TEST_F(RenderTest, SolidAndDashedLinesCoverTheirPixels) {
  Scene scene;
  scene.ground = false;
  const Camera camera({0.0, -3.0, 0.0}, {0.0, 0.0, 0.0});
  const int w = 640;
  const int h = 480;
  Polyline solid;
  solid.points_W = {{-1.0, 0.0, 0.2}, {1.0, 0.0, 0.2}};
  solid.colour = {1.0f, 0.0f, 0.0f};
  solid.width_px = 4.0f;
  Polyline dashed = solid;
  dashed.points_W = {{-1.0, 0.0, -0.2}, {1.0, 0.0, -0.2}};
  dashed.colour = {0.0f, 0.0f, 1.0f};
  dashed.dashed = true;
  dashed.dash_length = 0.1;
  scene.lines = {solid, dashed};
  const Image image = renderer_->Render(scene, camera, w, h);
  const int y_solid = static_cast<int>(camera.Project({0.0, 0.0, 0.2}, w, h).y());
  const int y_dashed = static_cast<int>(camera.Project({0.0, 0.0, -0.2}, w, h).y());
  const int x0 = static_cast<int>(camera.Project({-0.9, 0.0, 0.2}, w, h).x());
  const int x1 = static_cast<int>(camera.Project({0.9, 0.0, 0.2}, w, h).x());
  int solid_hits = 0;
  int dashed_hits = 0;
  for (int x = x0; x < x1; ++x) {
    solid_hits += Near(Pixel(image, x, y_solid), {255, 0, 0}, 10) ? 1 : 0;
    dashed_hits += Near(Pixel(image, x, y_dashed), {0, 0, 255}, 10) ? 1 : 0;
  }
  const double n = x1 - x0;
  std::printf("solid %d / %d px, dashed fraction %.3f\n", solid_hits, x1 - x0, dashed_hits / n);
  EXPECT_EQ(solid_hits, x1 - x0);
  // dashes: 55 % of each period drawn
  EXPECT_NEAR(dashed_hits / n, 0.55, 0.05);
  // 4 px at 720 px -> 2.67 px at 480 px: the row 3 px off the line is background
  EXPECT_FALSE(Near(Pixel(image, (x0 + x1) / 2, y_solid - 3), {255, 0, 0}, 60));
}

TEST_F(RenderTest, OverlayTextIsDrawnTopLeft) {
  const DefaultVehicle v = MakeDefaultVehicle();
  Scene with_text = v.scene;
  with_text.overlay = {"t = 1.000 s", "controller: ndob_hpf"};
  const Camera camera = Camera::Chase(v.p_WB, 0.0);
  const Image plain = renderer_->Render(v.scene, camera, 640, 360);
  const Image text = renderer_->Render(with_text, camera, 640, 360);
  int glyph_pixels = 0;
  int changed_outside = 0;
  for (int y = 0; y < 360; ++y) {
    for (int x = 0; x < 640; ++x) {
      const bool differs = Pixel(plain, x, y) != Pixel(text, x, y);
      if (x < 200 && y < 60) {
        glyph_pixels += Near(Pixel(text, x, y), {247, 247, 247}, 2) ? 1 : 0;
      } else {
        changed_outside += differs ? 1 : 0;
      }
    }
  }
  // 1 px per font pixel at 360 px height; "t = 1.000 s" + "controller: ndob_hpf" have
  // well over 150 lit font pixels
  std::printf("overlay glyph pixels: %d\n", glyph_pixels);
  EXPECT_GT(glyph_pixels, 150);
  EXPECT_EQ(changed_outside, 0);
}

}  // namespace
}  // namespace deltabench::render
