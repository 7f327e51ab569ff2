#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "bench/render/scene.h"
#include "physics/aerial_manipulator.h"
#include "physics/vehicle_config.h"

namespace deltabench::render {

/// Colours (sRGB) of the vehicle drawing.
struct VehicleStyle {
  Eigen::Vector3f frame{0.20f, 0.21f, 0.23f};      ///< hub and arms
  Eigen::Vector3f top_plate{0.15f, 0.27f, 0.42f};  ///< battery / top cover
  Eigen::Vector3f motor{0.62f, 0.63f, 0.66f};
  Eigen::Vector3f prop_front{0.93f, 0.42f, 0.16f};  ///< rotors 0 and 3 (front)
  Eigen::Vector3f prop_rear{0.55f, 0.58f, 0.63f};   ///< rotors 1 and 2 (rear)
  float prop_disc_opacity{0.28f};                   ///< swept disc around each blade
  Eigen::Vector3f servo{0.13f, 0.13f, 0.14f};
  Eigen::Vector3f arm_plate{0.24f, 0.25f, 0.27f};  ///< static platform of the delta
  Eigen::Vector3f upper_arm{0.16f, 0.42f, 0.80f};
  Eigen::Vector3f rod{0.80f, 0.81f, 0.83f};
  Eigen::Vector3f joint{0.32f, 0.33f, 0.36f};
  Eigen::Vector3f platform{0.96f, 0.66f, 0.13f};
  Eigen::Vector3f payload{0.80f, 0.17f, 0.20f};
  Eigen::Vector3f unknown{0.55f, 0.55f, 0.55f};  ///< bodies with an unknown name
  Eigen::Vector3f cable{0.10f, 0.10f, 0.10f};
};

/// Which trajectory a polyline shows; sets its colour and dash.
enum class TrajectoryKind { kBaseReference, kBaseActual, kEffectorReference, kEffectorActual };

/// Builds a render::Scene from the physics' body poses and the vehicle's configuration:
/// the base as a hub with four arms, motors and rotor discs in the X layout (rotor i at
/// azimuth 45° + i·90°, distance arm_length, in the rotor plane rotor_height above B's
/// origin), servo housings and the delta's static plate at mount_B, upper arms and
/// parallelogram rods as capsules with ball joints, the platform as a thin disc, the
/// payload as its shape. Names follow physics::AerialManipulator::BodyPoses; a body with
/// an unknown name is drawn as a grey sphere sized from its mass (water density).
class SceneBuilder {
 public:
  explicit SceneBuilder(const physics::VehicleConfig& config, const VehicleStyle& style = {});

  /// Adds the bodies in `poses`. Returns how many had an unknown name.
  int AddVehicle(const std::vector<physics::BodyPose>& poses);
  /// A trajectory through world points [m].
  void AddTrajectory(const std::vector<Eigen::Vector3d>& points_W, TrajectoryKind kind);
  /// A suspended payload's cable from `top_W` to `bottom_W` [m].
  void AddCable(const Eigen::Vector3d& top_W, const Eigen::Vector3d& bottom_W);
  /// A translucent outline of the base at the pose p_W [m], q_W (the flight computer's state
  /// estimate beside the true vehicle).
  void AddGhost(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_W);
  /// The wind arrow at `origin_W` [m] for the local wind `wind_W` [m/s].
  void SetWind(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& wind_W);
  /// One frame of an episode (snapshots and the viewer): the vehicle at `poses`, the base's
  /// reference and flown paths, the end-effector's (with an arm), and the wind `wind_W` as
  /// an arrow 0.35 m above the base at p_WB [m].
  void AddEpisodeFrame(const std::vector<physics::BodyPose>& poses,
                       const std::vector<Eigen::Vector3d>& base_ref,
                       const std::vector<Eigen::Vector3d>& base_path,
                       const std::vector<Eigen::Vector3d>& ee_ref,
                       const std::vector<Eigen::Vector3d>& ee_path, const Eigen::Vector3d& p_WB,
                       const Eigen::Vector3d& wind_W);
  /// Overlay: "t = 2.000 s", "controller: <name>", and the base and end-effector position
  /// errors [m] in mm (a negative error leaves its line out).
  void SetOverlay(double t, const std::string& controller, double base_error,
                  double effector_error);

  [[nodiscard]] const Scene& scene() const { return scene_; }
  Scene& scene() { return scene_; }

  /// Body poses of the vehicle at rest by the closed-form kinematics, with the names and
  /// body frames of physics::AerialManipulator::BodyPoses (base at p_WB [m] with attitude
  /// q_WB, servo angles q [rad]; a payload only if its mass is positive; no arm bodies if
  /// the arm is disabled). Throws kinematics::KinematicsError if q is outside the workspace.
  static std::vector<physics::BodyPose> KinematicPoses(const physics::VehicleConfig& config,
                                                       const Eigen::Vector3d& p_WB,
                                                       const Eigen::Quaterniond& q_WB,
                                                       const Eigen::Vector3d& q);

 private:
  void AddBase(const physics::BodyPose& pose);
  void AddPart(SceneBody::Kind kind, const Eigen::Vector3d& size, const Eigen::Vector3f& colour,
               const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_W, float specular = 0.3f,
               float opacity = 1.0f);

  physics::VehicleConfig config_;
  VehicleStyle style_;
  Scene scene_;
};

}  // namespace deltabench::render
