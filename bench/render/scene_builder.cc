#include "bench/render/scene_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/constants.h"
#include "kinematics/delta_kinematics.h"

namespace deltabench::render {

namespace {

// rotations that turn a capsule's / cylinder's z axis onto a body's x or y axis
Eigen::Quaterniond ZToX() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * kPi, Eigen::Vector3d::UnitY()));
}
Eigen::Quaterniond ZToY() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(-0.5 * kPi, Eigen::Vector3d::UnitX()));
}

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// frame with x along `x` and y as close as possible to `y_hint`
Eigen::Matrix3d FrameFromX(const Eigen::Vector3d& x, const Eigen::Vector3d& y_hint) {
  Eigen::Matrix3d R;
  R.col(0) = x.normalized();
  R.col(2) = R.col(0).cross(y_hint).normalized();
  R.col(1) = R.col(2).cross(R.col(0));
  return R;
}

Eigen::Vector3f TrajectoryColour(TrajectoryKind kind) {
  switch (kind) {
    case TrajectoryKind::kBaseReference:
      return {0.30f, 0.36f, 0.48f};
    case TrajectoryKind::kBaseActual:
      return {0.10f, 0.35f, 0.78f};
    case TrajectoryKind::kEffectorReference:
      return {0.55f, 0.30f, 0.16f};
    case TrajectoryKind::kEffectorActual:
      return {0.90f, 0.36f, 0.08f};
  }
  return {0.1f, 0.1f, 0.1f};
}

}  // namespace

SceneBuilder::SceneBuilder(const physics::VehicleConfig& config, const VehicleStyle& style)
    : config_(config), style_(style) {}

void SceneBuilder::AddPart(SceneBody::Kind kind, const Eigen::Vector3d& size,
                           const Eigen::Vector3f& colour, const Eigen::Vector3d& p_W,
                           const Eigen::Quaterniond& q_W, float specular, float opacity) {
  SceneBody body;
  body.kind = kind;
  body.size = size;
  body.colour = colour;
  body.p_W = p_W;
  body.q_W = q_W;
  body.specular = specular;
  body.opacity = opacity;
  scene_.bodies.push_back(body);
}

void SceneBuilder::AddGhost(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_W) {
  using Kind = SceneBody::Kind;
  const Eigen::Quaterniond q = q_W.normalized();
  const double l = config_.quad.arm_length;
  const double k = l / 0.18;
  const double z_arm = config_.quad.rotor_height - 0.028 * k;
  const Eigen::Vector3f cyan{0.2f, 0.85f, 0.95f};
  constexpr float kOpacity = 0.35f;
  AddPart(Kind::kBox, {0.11 * k, 0.085 * k, 0.030 * k}, cyan, p_W + q * Eigen::Vector3d(0, 0, z_arm),
          q, 0.1f, kOpacity);
  for (int i = 0; i < 4; ++i) {
    const double a = 0.25 * kPi + 0.5 * kPi * i;
    const Eigen::Vector3d radial{std::cos(a), std::sin(a), 0.0};
    const Eigen::Quaterniond q_arm =
        q * Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
    AddPart(Kind::kBox, {l, 0.016 * k, 0.012 * k}, cyan,
            p_W + q * (0.5 * l * radial + Eigen::Vector3d(0.0, 0.0, z_arm)), q_arm, 0.1f, kOpacity);
  }
}

void SceneBuilder::AddBase(const physics::BodyPose& pose) {
  using Kind = SceneBody::Kind;
  const physics::QuadrotorConfig& quad = config_.quad;
  const Eigen::Quaterniond q = pose.q_W.normalized();
  const auto at = [&](const Eigen::Vector3d& p_B) -> Eigen::Vector3d { return pose.p_W + q * p_B; };
  const double l = quad.arm_length;
  const double z_rotor = quad.rotor_height;
  const double z_arm = z_rotor - 0.028 * l / 0.18;
  const double k = l / 0.18;  // the drawing is proportioned for a 0.18 m arm
  const double prop_radius = 0.58 * l;

  // hub, top cover, arms
  AddPart(Kind::kBox, {0.11 * k, 0.085 * k, 0.030 * k}, style_.frame, at({0.0, 0.0, z_arm}), q,
          0.25f);
  AddPart(Kind::kBox, {0.125 * k, 0.052 * k, 0.026 * k}, style_.top_plate,
          at({-0.008 * k, 0.0, z_arm + 0.028 * k}), q, 0.35f);
  for (int i = 0; i < 4; ++i) {
    const double a = 0.25 * kPi + 0.5 * kPi * i;
    const Eigen::Vector3d radial{std::cos(a), std::sin(a), 0.0};
    const Eigen::Quaterniond q_arm =
        q * Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
    AddPart(Kind::kBox, {l, 0.016 * k, 0.012 * k}, style_.frame,
            at(0.5 * l * radial + Eigen::Vector3d(0.0, 0.0, z_arm)), q_arm, 0.3f);
    const Eigen::Vector3d rotor = l * radial + Eigen::Vector3d(0.0, 0.0, z_rotor);
    AddPart(Kind::kCylinder, {0.015 * k, 0.024 * k, 0.0}, style_.motor,
            at(rotor + Eigen::Vector3d(0.0, 0.0, -0.006 * k)), q, 0.6f);
    const bool front = i == 0 || i == 3;
    const Eigen::Vector3f& prop = front ? style_.prop_front : style_.prop_rear;
    const Eigen::Vector3d hub = rotor + Eigen::Vector3d(0.0, 0.0, 0.009 * k);
    AddPart(Kind::kCylinder, {0.006 * k, 0.008 * k, 0.0}, style_.motor, at(hub), q, 0.6f);
    // one two-blade propeller, at a fixed angle per rotor, inside its swept disc
    const double blade = 0.4 + 1.1 * i;
    const Eigen::Quaterniond q_blade =
        q * Eigen::Quaterniond(Eigen::AngleAxisd(blade, Eigen::Vector3d::UnitZ()));
    AddPart(Kind::kBox, {1.9 * prop_radius, 0.016 * k, 0.0025 * k}, prop, at(hub), q_blade, 0.3f);
    AddPart(Kind::kCylinder, {prop_radius, 0.0015 * k, 0.0}, prop,
            at(hub + Eigen::Vector3d(0.0, 0.0, 0.0005 * k)), q, 0.1f, style_.prop_disc_opacity);
  }

  // the delta's static plate and the three servo housings (rigidly part of the base)
  if (!config_.arm.enabled) return;
  const kinematics::DeltaGeometry& g = config_.arm.geometry;
  const Eigen::Vector3d& mount = config_.arm.mount_B;
  AddPart(Kind::kCylinder, {g.base_radius + 0.012, 0.004, 0.0}, style_.arm_plate,
          at(mount + Eigen::Vector3d(0.0, 0.0, 0.017)), q, 0.3f);
  // standoffs from the hub down to the plate
  const double gap = z_arm - 0.015 * k - (mount.z() + 0.019);
  if (gap > 1e-3) {
    for (int i = 0; i < 3; ++i) {
      const double a = kinematics::DeltaKinematics::Azimuth(i) + kPi / 3.0;
      const Eigen::Vector3d p =
          mount + Eigen::Vector3d(0.03 * std::cos(a), 0.03 * std::sin(a), 0.019 + 0.5 * gap);
      AddPart(Kind::kCylinder, {0.003, gap, 0.0}, style_.motor, at(p), q, 0.5f);
    }
  }
  for (int i = 0; i < 3; ++i) {
    const double phi = kinematics::DeltaKinematics::Azimuth(i);
    const Eigen::Vector3d radial{std::cos(phi), std::sin(phi), 0.0};
    const Eigen::Vector3d shoulder = mount + g.base_radius * radial;
    const Eigen::Quaterniond q_servo =
        q * Eigen::Quaterniond(Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()));
    AddPart(Kind::kBox, {0.034, 0.028, 0.046}, style_.servo,
            at(shoulder - 0.014 * radial + Eigen::Vector3d(0.0, 0.0, -0.005)), q_servo, 0.2f);
    // the horn's axle
    AddPart(Kind::kCylinder, {0.007, 0.032, 0.0}, style_.motor, at(shoulder), q_servo * ZToY(),
            0.6f);
  }
}

int SceneBuilder::AddVehicle(const std::vector<physics::BodyPose>& poses) {
  using Kind = SceneBody::Kind;
  const physics::ArmConfig& arm = config_.arm;
  const kinematics::DeltaGeometry& g = arm.geometry;
  const double link_r = std::max(0.5 * arm.link_diameter, 0.0015);
  const double w = arm.parallelogram_width;
  int unknown = 0;
  for (const physics::BodyPose& pose : poses) {
    const Eigen::Quaterniond q = pose.q_W.normalized();
    if (pose.name == "base") {
      AddBase(pose);
    } else if (StartsWith(pose.name, "upper_arm_")) {
      // local x from shoulder to elbow, y along the hinge
      AddPart(Kind::kCapsule, {1.25 * link_r, g.upper_arm, 0.0}, style_.upper_arm, pose.p_W,
              q * ZToX(), 0.45f);
      const Eigen::Vector3d elbow = pose.p_W + q * Eigen::Vector3d(0.5 * g.upper_arm, 0, 0);
      AddPart(Kind::kCapsule, {1.0 * link_r, w, 0.0}, style_.upper_arm, elbow, q * ZToY(), 0.45f);
    } else if (StartsWith(pose.name, "rod_")) {
      // local x from the elbow end to the platform end; the rod's length is the distance
      // of its ball joints, the lower-arm length
      const double length = g.lower_arm;
      AddPart(Kind::kCapsule, {0.7 * link_r, length, 0.0}, style_.rod, pose.p_W, q * ZToX(), 0.7f);
      for (double s : {-0.5, 0.5}) {
        AddPart(Kind::kSphere, {1.35 * link_r, 0.0, 0.0}, style_.joint,
                pose.p_W + q * Eigen::Vector3d(s * length, 0.0, 0.0), q, 0.6f);
      }
    } else if (pose.name == "platform") {
      const double thickness = std::max(arm.platform_thickness, 0.004);
      AddPart(Kind::kCylinder, {g.effector_radius + 0.006, thickness, 0.0}, style_.platform,
              pose.p_W, q, 0.35f);
      for (int i = 0; i < 3; ++i) {
        const double phi = kinematics::DeltaKinematics::Azimuth(i);
        const Eigen::Vector3d radial{std::cos(phi), std::sin(phi), 0.0};
        const Eigen::Quaterniond q_bar =
            q * Eigen::Quaterniond(Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ())) * ZToY();
        AddPart(Kind::kCapsule, {link_r, w, 0.0}, style_.platform,
                pose.p_W + q * (g.effector_radius * radial), q_bar, 0.35f);
      }
    } else if (pose.name == "payload") {
      const payloads::PayloadSpec& p = config_.payload;
      switch (p.shape) {
        case payloads::Shape::kBox:
          AddPart(Kind::kBox, p.box_size, style_.payload, pose.p_W, q, 0.35f);
          break;
        case payloads::Shape::kCylinder:
          AddPart(Kind::kCylinder, {p.radius, p.height, 0.0}, style_.payload, pose.p_W, q, 0.35f);
          break;
        case payloads::Shape::kSphere:
        case payloads::Shape::kGiven:
          AddPart(Kind::kSphere, {p.radius, 0.0, 0.0}, style_.payload, pose.p_W, q, 0.45f);
          break;
      }
    } else if (pose.name == "cable") {
      // p_W its midpoint, x from the anchor down to the payload, `length` long
      const Eigen::Vector3d half = 0.5 * pose.length * (q * Eigen::Vector3d::UnitX());
      AddCable(pose.p_W - half, pose.p_W + half);
    } else {
      ++unknown;
      const double r =
          std::clamp(std::cbrt(std::max(pose.mass, 0.0) / (4.0 / 3.0 * kPi * 1000.0)), 0.005, 0.1);
      AddPart(Kind::kSphere, {r, 0.0, 0.0}, style_.unknown, pose.p_W, q, 0.3f);
    }
  }
  return unknown;
}

void SceneBuilder::AddTrajectory(const std::vector<Eigen::Vector3d>& points_W,
                                 TrajectoryKind kind) {
  // references dashed and thinner than the flown paths
  const bool reference =
      kind == TrajectoryKind::kBaseReference || kind == TrajectoryKind::kEffectorReference;
  Polyline line;
  line.points_W = points_W;
  line.colour = TrajectoryColour(kind);
  line.dashed = reference;
  line.width_px = reference ? 2.0f : 2.6f;
  scene_.lines.push_back(std::move(line));
}

void SceneBuilder::AddCable(const Eigen::Vector3d& top_W, const Eigen::Vector3d& bottom_W) {
  const Eigen::Vector3d d = bottom_W - top_W;
  if (d.norm() < 1e-6) return;
  AddPart(SceneBody::Kind::kCylinder, {0.0012, d.norm(), 0.0}, style_.cable,
          0.5 * (top_W + bottom_W), Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d),
          0.2f);
}

void SceneBuilder::AddEpisodeFrame(const std::vector<physics::BodyPose>& poses,
                                   const std::vector<Eigen::Vector3d>& base_ref,
                                   const std::vector<Eigen::Vector3d>& base_path,
                                   const std::vector<Eigen::Vector3d>& ee_ref,
                                   const std::vector<Eigen::Vector3d>& ee_path,
                                   const Eigen::Vector3d& p_WB, const Eigen::Vector3d& wind_W) {
  AddVehicle(poses);
  AddTrajectory(base_ref, TrajectoryKind::kBaseReference);
  AddTrajectory(base_path, TrajectoryKind::kBaseActual);
  if (config_.arm.enabled) {
    AddTrajectory(ee_ref, TrajectoryKind::kEffectorReference);
    AddTrajectory(ee_path, TrajectoryKind::kEffectorActual);
  }
  SetWind(p_WB + Eigen::Vector3d(0.0, 0.0, 0.35), wind_W);
}

void SceneBuilder::SetWind(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& wind_W) {
  WindArrow arrow;
  arrow.origin_W = origin_W;
  arrow.wind_W = wind_W;
  scene_.wind = arrow;
}

void SceneBuilder::SetOverlay(double t, const std::string& controller, double base_error,
                              double effector_error) {
  char text[128];
  scene_.overlay.clear();
  std::snprintf(text, sizeof(text), "t = %.3f s", t);
  scene_.overlay.emplace_back(text);
  if (!controller.empty()) scene_.overlay.push_back("controller: " + controller);
  if (base_error >= 0.0) {
    std::snprintf(text, sizeof(text), "base error     %6.1f mm", 1000.0 * base_error);
    scene_.overlay.emplace_back(text);
  }
  if (effector_error >= 0.0) {
    std::snprintf(text, sizeof(text), "effector error %6.1f mm", 1000.0 * effector_error);
    scene_.overlay.emplace_back(text);
  }
  if (scene_.wind) {
    std::snprintf(text, sizeof(text), "wind           %6.2f m/s", scene_.wind->wind_W.norm());
    scene_.overlay.emplace_back(text);
  }
}

std::vector<physics::BodyPose> SceneBuilder::KinematicPoses(const physics::VehicleConfig& config,
                                                            const Eigen::Vector3d& p_WB,
                                                            const Eigen::Quaterniond& q_WB,
                                                            const Eigen::Vector3d& q) {
  std::vector<physics::BodyPose> poses;
  const Eigen::Quaterniond q_B = q_WB.normalized();
  const Eigen::Matrix3d R_WB = q_B.toRotationMatrix();
  const physics::ArmConfig& arm = config.arm;
  const auto to_world = [&](const Eigen::Vector3d& p_A) -> Eigen::Vector3d {
    return p_WB + R_WB * (arm.mount_B + p_A);
  };
  const auto add = [&](const std::string& name, const Eigen::Vector3d& p_W,
                       const Eigen::Matrix3d& R_W, double mass) {
    physics::BodyPose pose;
    pose.name = name;
    pose.p_W = p_W;
    pose.q_W = Eigen::Quaterniond(R_W).normalized();
    pose.mass = mass;
    poses.push_back(pose);
  };
  add("base", p_WB, R_WB, config.quad.mass);
  Eigen::Vector3d payload_A = config.payload.com_offset;
  if (arm.enabled) {
    const kinematics::DeltaKinematics kinematics(arm.geometry);
    const Eigen::Vector3d p_AE = kinematics.Forward(q);
    add("platform", to_world(p_AE), R_WB, arm.platform_mass);
    for (int i = 0; i < 3; ++i) {
      const double phi = kinematics::DeltaKinematics::Azimuth(i);
      const Eigen::Vector3d tangent{-std::sin(phi), std::cos(phi), 0.0};
      const Eigen::Vector3d shoulder = kinematics.Shoulder(i);
      const Eigen::Vector3d elbow = kinematics.Elbow(i, q[i]);
      const Eigen::Vector3d joint = kinematics.PlatformJoint(i, p_AE);
      Eigen::Matrix3d R_AU;
      R_AU.col(0) = (elbow - shoulder).normalized();
      R_AU.col(1) = tangent;
      R_AU.col(2) = R_AU.col(0).cross(tangent);
      add("upper_arm_" + std::to_string(i), to_world(0.5 * (shoulder + elbow)), R_WB * R_AU,
          arm.upper_arm_mass);
      for (int side = 0; side < 2; ++side) {
        const double s = (side == 0 ? 0.5 : -0.5) * arm.parallelogram_width;
        const Eigen::Vector3d top = elbow + s * tangent;
        const Eigen::Vector3d bottom = joint + s * tangent;
        add("rod_" + std::to_string(i) + (side == 0 ? "a" : "b"), to_world(0.5 * (top + bottom)),
            R_WB * FrameFromX(bottom - top, tangent), arm.rod_mass);
      }
    }
    payload_A = p_AE + config.payload.com_offset;
  }
  if (config.payload.mass > 0.0) {
    add("payload", to_world(payload_A), R_WB, config.payload.mass);
  }
  return poses;
}

}  // namespace deltabench::render
