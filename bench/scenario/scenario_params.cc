#include "bench/scenario/scenario_params.h"

#include "bench/scenario/param_types.h"

namespace deltabench::bench {
namespace {

void RegisterEpisode(ParamTable* t) {
  t->Add(DoubleParam("episode.duration", [](auto& c) -> auto& { return c.episode.duration; },
                     0.001, 86400.0, "s", "simulated duration of one episode"));
  t->Add(Uint64Param("episode.seed", [](auto& c) -> auto& { return c.episode.seed; },
                     "episode seed (wind, sensor noise and parameter draws derive from it)"));
  t->Add(TextParam("episode.name", [](auto& c) -> auto& { return c.episode.name; },
                   "scenario name used in outputs"));
  t->Add(ChoiceParam<StartMode>(
      "episode.start", [](auto& c) -> auto& { return c.episode.start; },
      {{"trimmed", StartMode::kTrimmed}, {"still_air", StartMode::kStillAir}},
      "trimmed: the vehicle starts at the trim for the mean wind at world.initial_position "
      "(attitude, rotor speeds), the estimator and the controller started there (a plug-in "
      "without dbc_trim starts cold); still_air: level still-air hover, controller and "
      "estimator cold (the old start: the mean wind arrives as a step)"));
}

void RegisterWorld(ParamTable* t) {
  t->Add(DoubleParam("world.dt", [](auto& c) -> auto& { return c.vehicle.world.dt; }, 1e-5,
                     0.01, "s", "physics step"));
  t->Add(DoubleParam("world.gravity", [](auto& c) -> auto& { return c.vehicle.world.gravity; },
                     Above(0.0, 30.0), "m/s^2", "gravitational acceleration (along -z)"));
  t->Add(BoolParam("world.ground", [](auto& c) -> auto& { return c.vehicle.world.ground; },
                   "ground plane at z = 0"));
  t->Add(Vec3Param("world.initial_position",
                   [](auto& c) -> auto& { return c.vehicle.world.initial_position; }, -1e4, 1e4,
                   "m", "base position at t = 0 (world, ENU)"));
  t->Add(DoubleParam("world.initial_yaw",
                     [](auto& c) -> auto& { return c.vehicle.world.initial_yaw; }, -M_PI, M_PI,
                     "rad", "base yaw at t = 0"));
}

void RegisterQuad(ParamTable* t) {
  t->Add(DoubleParam("quad.mass", [](auto& c) -> auto& { return c.vehicle.quad.mass; }, 0.01,
                     100.0, "kg", "rigid base mass (without the arm)"));
  t->Add(Vec3Param("quad.inertia", [](auto& c) -> auto& { return c.vehicle.quad.inertia_diag; },
                   1e-6, 100.0, "kg m^2", "principal moments of inertia of the base"));
  t->Add(DoubleParam("quad.arm_length", [](auto& c) -> auto& { return c.vehicle.quad.arm_length; },
                     0.01, 5.0, "m", "centre to rotor axis"));
  t->Add(DoubleParam("quad.rotor_height",
                     [](auto& c) -> auto& { return c.vehicle.quad.rotor_height; }, -1.0, 1.0, "m",
                     "rotor plane above the base centre of mass"));
  t->Add(DoubleParam("quad.k_f", [](auto& c) -> auto& { return c.vehicle.quad.k_f; }, 1e-9, 1e-2,
                     "N/(rad/s)^2", "thrust coefficient"));
  t->Add(DoubleParam("quad.km_over_kf", [](auto& c) -> auto& { return c.vehicle.quad.km_over_kf; },
                     Above(0.0, 1.0), "m", "yaw moment per unit thrust"));
  t->Add(DoubleParam("quad.motor_time_constant",
                     [](auto& c) -> auto& { return c.vehicle.quad.motor_time_constant; }, 1e-4, 1.0,
                     "s", "first-order lag of the rotor speed"));
  t->Add(DoubleParam("quad.omega_min", [](auto& c) -> auto& { return c.vehicle.quad.omega_min; },
                     0.0, 1e4, "rad/s", "lowest rotor speed"));
  t->Add(DoubleParam("quad.omega_max", [](auto& c) -> auto& { return c.vehicle.quad.omega_max; },
                     1.0, 1e4, "rad/s", "highest rotor speed"));
  t->Add(Vec3Param("quad.rotor_drag", [](auto& c) -> auto& { return c.vehicle.quad.rotor_drag; },
                   0.0, 10.0, "1/s", "mass-normalised rotor drag D (body axes)"));
  t->Add(DoubleParam("quad.body_drag", [](auto& c) -> auto& { return c.vehicle.quad.body_drag; },
                     0.0, 10.0, "N/(m/s)^2", "quadratic body drag coefficient"));
  t->Add(Vec3Param("quad.collision_box",
                   [](auto& c) -> auto& { return c.vehicle.quad.collision_box; }, 1e-3, 10.0, "m",
                   "full extents of the base's collision box"));
}

void RegisterArm(ParamTable* t) {
  t->Add(BoolParam("arm.enabled", [](auto& c) -> auto& { return c.vehicle.arm.enabled; },
                   "fly with the delta arm (false: a plain quadrotor)"));
  t->Add(DoubleParam("arm.base_radius",
                     [](auto& c) -> auto& { return c.vehicle.arm.geometry.base_radius; }, 1e-3, 1.0,
                     "m", "static-platform circumradius R (servo axes)"));
  t->Add(DoubleParam("arm.effector_radius",
                     [](auto& c) -> auto& { return c.vehicle.arm.geometry.effector_radius; }, 0.0,
                     1.0, "m", "moving-platform circumradius r"));
  t->Add(DoubleParam("arm.upper_arm",
                     [](auto& c) -> auto& { return c.vehicle.arm.geometry.upper_arm; }, 1e-3, 2.0,
                     "m", "upper-arm length L_u"));
  t->Add(DoubleParam("arm.lower_arm",
                     [](auto& c) -> auto& { return c.vehicle.arm.geometry.lower_arm; }, 1e-3, 2.0,
                     "m", "lower-arm (parallelogram) length L_l"));
  t->Add(DoubleParam("arm.q_min", [](auto& c) -> auto& { return c.vehicle.arm.geometry.q_min; },
                     Between(-M_PI, M_PI), "rad", "lowest servo angle (below horizontal positive)"));
  t->Add(DoubleParam("arm.q_max", [](auto& c) -> auto& { return c.vehicle.arm.geometry.q_max; },
                     Between(-M_PI, M_PI), "rad", "highest servo angle"));
  t->Add(DoubleParam("arm.singularity_tolerance",
                     [](auto& c) -> auto& { return c.vehicle.arm.geometry.singularity_tolerance; },
                     1e-9, 0.5, "", "normalised conditioning bound for singularities"));
  t->Add(Vec3Param("arm.mount", [](auto& c) -> auto& { return c.vehicle.arm.mount_B; }, -2.0, 2.0,
                   "m", "arm base (frame A origin) in the body frame"));
  t->Add(DoubleParam("arm.servo_mass", [](auto& c) -> auto& { return c.vehicle.arm.servo_mass; },
                     0.0, 5.0, "kg", "mass of one servo housing (part of the base body)"));
  t->Add(DoubleParam("arm.upper_arm_mass",
                     [](auto& c) -> auto& { return c.vehicle.arm.upper_arm_mass; }, 1e-5, 5.0, "kg",
                     "mass of one upper arm"));
  t->Add(DoubleParam("arm.rod_mass", [](auto& c) -> auto& { return c.vehicle.arm.rod_mass; }, 1e-5,
                     5.0, "kg", "mass of one lower-arm rod (two per arm)"));
  t->Add(DoubleParam("arm.platform_mass",
                     [](auto& c) -> auto& { return c.vehicle.arm.platform_mass; }, 1e-5, 5.0, "kg",
                     "mass of the moving platform"));
  t->Add(DoubleParam("arm.parallelogram_width",
                     [](auto& c) -> auto& { return c.vehicle.arm.parallelogram_width; }, 1e-3, 0.5,
                     "m", "spacing of the two rods of a lower arm"));
  using physics::LowerArmModel;
  t->Add(ChoiceParam<LowerArmModel>(
      "arm.lower_arm_model", [](auto& c) -> auto& { return c.vehicle.arm.lower_arm_model; },
      {{"equivalent_rod", LowerArmModel::kEquivalentRod}, {"two_rods", LowerArmModel::kTwoRods}},
      "lower arms as one body per parallelogram with both rods' mass and the platform's "
      "orientation held to the base (6 ball joints), or as two rods each (12 ball joints); "
      "same motion, the second at about 1.6x the cost per step"));
  t->Add(DoubleParam("arm.link_diameter",
                     [](auto& c) -> auto& { return c.vehicle.arm.link_diameter; }, 1e-4, 0.1, "m",
                     "diameter of the upper arms and rods (inertia, drag)"));
  t->Add(DoubleParam("arm.platform_thickness",
                     [](auto& c) -> auto& { return c.vehicle.arm.platform_thickness; }, 1e-4, 0.1,
                     "m", "thickness of the moving platform disc"));
  t->Add(Vec3Param("arm.q_initial", [](auto& c) -> auto& { return c.vehicle.arm.q_initial; }, -M_PI,
                   M_PI, "rad", "servo angles at t = 0"));
}

void RegisterServo(ParamTable* t) {
  t->Add(DoubleParam("servo.velocity_limit",
                     [](auto& c) -> auto& { return c.vehicle.arm.servo.velocity_limit; }, 0.01,
                     100.0, "rad/s", "servo speed limit"));
  t->Add(DoubleParam("servo.profile_acceleration",
                     [](auto& c) -> auto& { return c.vehicle.arm.servo.profile_acceleration; }, 0.01,
                     1e5, "rad/s^2", "acceleration of the servo's velocity profile"));
  t->Add(DoubleParam("servo.torque_limit",
                     [](auto& c) -> auto& { return c.vehicle.arm.servo.torque_limit; }, 1e-4, 100.0,
                     "N m", "servo torque limit"));
  t->Add(IntParam("servo.counts_per_turn",
                  [](auto& c) -> auto& { return c.vehicle.arm.servo.counts_per_turn; }, 16, 1 << 24,
                  "", "encoder counts per turn"));
  t->Add(DoubleParam("servo.velocity_unit",
                     [](auto& c) -> auto& { return c.vehicle.arm.servo.velocity_unit; }, 1e-6, 1.0,
                     "rad/s", "resolution of the velocity feedback"));
}

void RegisterAero(ParamTable* t) {
  t->Add(DoubleParam("aero.air_density", [](auto& c) -> auto& { return c.vehicle.aero.air_density; },
                     0.0, 5.0, "kg/m^3", "air density"));
  t->Add(DoubleParam("aero.link_cd", [](auto& c) -> auto& { return c.vehicle.aero.link_cd; }, 0.0,
                     5.0, "", "drag coefficient of arm links (cylinder in cross-flow)"));
  t->Add(DoubleParam("aero.platform_cd", [](auto& c) -> auto& { return c.vehicle.aero.platform_cd; },
                     0.0, 5.0, "", "drag coefficient of the moving platform (disc)"));
  t->Add(DoubleParam("aero.payload_cd", [](auto& c) -> auto& { return c.vehicle.aero.payload_cd; },
                     0.0, 5.0, "", "drag coefficient of the payload"));
}

void RegisterPayload(ParamTable* t) {
  using payloads::Shape;
  t->Add(DoubleParam("payload.mass", [](auto& c) -> auto& { return c.vehicle.payload.mass; }, 0.0,
                     10.0, "kg", "payload mass (0: none)"));
  t->Add(Vec3Param("payload.com_offset",
                   [](auto& c) -> auto& { return c.vehicle.payload.com_offset; }, -1.0, 1.0, "m",
                   "payload centre of mass from the platform centre (frame A)"));
  t->Add(EnumParam("payload.shape", [](auto& c) -> auto& { return c.vehicle.payload.shape; },
                   {Shape::kSphere, Shape::kBox, Shape::kCylinder, Shape::kGiven},
                   payloads::ShapeName, "shape the inertia is derived from"));
  t->Add(DoubleParam("payload.radius", [](auto& c) -> auto& { return c.vehicle.payload.radius; },
                     1e-4, 1.0, "m", "sphere / cylinder radius"));
  t->Add(Vec3Param("payload.box_size", [](auto& c) -> auto& { return c.vehicle.payload.box_size; },
                   1e-4, 2.0, "m", "box edge lengths"));
  t->Add(DoubleParam("payload.height", [](auto& c) -> auto& { return c.vehicle.payload.height; },
                     1e-4, 2.0, "m", "cylinder height"));
  t->Add(Vec3Param("payload.inertia",
                   [](auto& c) -> auto& { return c.vehicle.payload.inertia_diag; }, 0.0, 10.0,
                   "kg m^2", "principal inertia for shape = given"));
  using payloads::Attachment;
  using payloads::CableModel;
  t->Add(EnumParam(
      "payload.attachment", [](auto& c) -> auto& { return c.vehicle.payload.attachment; },
      {Attachment::kRigid, Attachment::kCable}, payloads::AttachmentName,
      "rigid: fixed at com_offset; cable: hanging cable_length below cable_anchor"));
  t->Add(Vec3Param(
      "payload.cable_anchor", [](auto& c) -> auto& { return c.vehicle.payload.cable_anchor; }, -1.0,
      1.0, "m", "cable's top point from the platform centre (frame A)"));
  t->Add(DoubleParam(
      "payload.cable_length", [](auto& c) -> auto& { return c.vehicle.payload.cable_length; }, 1e-3,
      10.0, "m", "cable anchor to payload centre of mass (spring: rest length)"));
  t->Add(EnumParam(
      "payload.cable_model", [](auto& c) -> auto& { return c.vehicle.payload.cable_model; },
      {CableModel::kRigidLink, CableModel::kSpringDamper}, payloads::CableModelName,
      "cable as a massless rigid rod (ball joint at the anchor) or a pull-only spring-damper"));
  t->Add(DoubleParam(
      "payload.cable_stiffness", [](auto& c) -> auto& { return c.vehicle.payload.cable_stiffness; },
      1e-3, 1e7, "N/m", "spring-damper cable stiffness"));
  t->Add(DoubleParam(
      "payload.cable_damping", [](auto& c) -> auto& { return c.vehicle.payload.cable_damping; },
      0.0, 1e5, "N s/m", "spring-damper cable axial damping"));
}

// One trajectory section ("base_trajectory", "effector_trajectory"); `get` picks the
// TrajectoryConfig out of the scenario.
template <typename G>
void RegisterTrajectory(ParamTable* t, const std::string& section, G get, const std::string& what) {
  const std::string s = section + ".";
  std::vector<std::pair<std::string, std::string>> types;
  for (const std::string& n : control::TrajectoryTypes()) types.emplace_back(n, n);
  t->Add(ChoiceParam<std::string>(
      s + "type", [get](auto& c) -> auto& { return get(c).type; }, types,
      what + ": trajectory type"));
  t->Add(Vec3Param(s + "centre", [get](auto& c) -> auto& { return get(c).centre; }, -1e4, 1e4, "m",
                   what + ": held point (hold) or centre (circle, figure8)"));
  t->Add(DoubleParam(s + "yaw", [get](auto& c) -> auto& { return get(c).yaw; }, -M_PI, M_PI, "rad",
                     what + ": constant yaw"));
  t->Add(DoubleParam(s + "start_time", [get](auto& c) -> auto& { return get(c).start_time; }, 0.0,
                     1e6, "s", what + ": time the motion starts"));
  t->Add(DoubleParam(s + "radius", [get](auto& c) -> auto& { return get(c).radius; }, 0.0, 1e3, "m",
                     what + ": circle radius / figure-eight half-width"));
  t->Add(DoubleParam(s + "radius_y", [get](auto& c) -> auto& { return get(c).radius_y; }, 0.0, 1e3,
                     "m", what + ": figure-eight half-height (0: same as radius)"));
  t->Add(DoubleParam(s + "speed", [get](auto& c) -> auto& { return get(c).speed; }, 0.0, 100.0,
                     "m/s", what + ": circle speed / figure-eight peak speed"));
  t->Add(DoubleParam(s + "period", [get](auto& c) -> auto& { return get(c).period; }, 0.0, 1e6, "s",
                     what + ": period, instead of speed"));
  t->Add(Vec3Param(s + "normal", [get](auto& c) -> auto& { return get(c).normal; }, -1.0, 1.0, "",
                   what + ": normal of the circle / figure-eight plane"));
  t->Add(DoubleParam(s + "phase", [get](auto& c) -> auto& { return get(c).phase; }, -10.0, 10.0,
                     "rad", what + ": start phase"));
  t->Add(DoubleParam(s + "ramp_time", [get](auto& c) -> auto& { return get(c).ramp_time; }, 0.0,
                     1e3, "s", what + ": speed ramps up from rest over this time"));
  t->Add(Vec3ListParam(s + "waypoints", [get](auto& c) -> auto& { return get(c).waypoints; }, 0,
                       -1e4, 1e4, "m", what + ": waypoints (first = start)"));
  t->Add(DoubleParam(s + "v_max", [get](auto& c) -> auto& { return get(c).v_max; }, 1e-6, 100.0,
                     "m/s", what + ": waypoint speed limit"));
  t->Add(DoubleParam(s + "a_max", [get](auto& c) -> auto& { return get(c).a_max; }, 1e-6, 1e3,
                     "m/s^2", what + ": waypoint acceleration limit"));
  t->Add(DoubleParam(s + "j_max", [get](auto& c) -> auto& { return get(c).j_max; }, 0.0, 1e5,
                     "m/s^3", what + ": waypoint jerk limit (0: none)"));
  t->Add(DoubleParam(s + "dwell", [get](auto& c) -> auto& { return get(c).dwell; }, 0.0, 1e4, "s",
                     what + ": wait at each waypoint"));
  t->Add(BoolParam(s + "cyclic", [get](auto& c) -> auto& { return get(c).cyclic; },
                   what + ": repeat the waypoints forever"));
}

void RegisterReferences(ParamTable* t) {
  RegisterTrajectory(t, "base_trajectory", [](auto& c) -> auto& { return c.reference.base; },
                     "base (world frame)");
  RegisterTrajectory(t, "effector_trajectory",
                     [](auto& c) -> auto& { return c.reference.effector; },
                     "end-effector (frame given by effector_trajectory.frame)");
  using Frame = messages::Reference::EffectorFrame;
  t->Add(ChoiceParam<Frame>("effector_trajectory.frame",
                            [](auto& c) -> auto& { return c.reference.effector_frame; },
                            {{"arm", Frame::kArm}, {"world", Frame::kWorld}},
                            "frame of the end-effector reference: arm (frame A) or world"));
}

}  // namespace

void RegisterScenarioParams(ParamTable* table) {
  RegisterEpisode(table);
  RegisterWorld(table);
  RegisterQuad(table);
  RegisterArm(table);
  RegisterServo(table);
  RegisterAero(table);
  RegisterPayload(table);
  RegisterReferences(table);
  RegisterFlightParams(table);
  RegisterEstimatorParams(table);
  RegisterWindParams(table);
}

}  // namespace deltabench::bench
