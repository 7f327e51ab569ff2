#include "physics/aerial_manipulator.h"

#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "kinematics/delta_as_built.h"
#include "kinematics/delta_kinematics.h"
#include "physics/aero_drag.h"
#include "physics/arm_calibration.h"
#include "physics/config_validation.h"
#include "physics/constraint_solver.h"
#include "physics/rotor_model.h"
#include "physics/servo_actuator.h"
#include "physics/servo_profile.h"

namespace deltabench::physics {
namespace {

// collision groups: only the base and the payload touch the ground; arm parts touch nothing
constexpr int kGroupGround = 1;
constexpr int kGroupBase = 2;
constexpr int kGroupPayload = 4;

// btHingeConstraint::getHingeAngle() reads minus the rotation of the upper arm about the
// hinge frame's z axis (the tangential axis t_i), and q is the positive rotation about t_i,
// so q = kHingeSign * hinge angle; the hinge motor's target velocity is d(hinge angle)/dt.
// Checked by physics_servo_test (SignMatchesKinematics).
constexpr double kHingeSign = -1.0;

// a box's collision margin (Bullet's default 0.04 m would exceed thin boxes)
constexpr double kBoxMargin = 0.002;
// a joint this close to a range limit counts as resting on its stop [rad]
constexpr double kAtStopTolerance = 1e-6;
// a manifold point closer than this counts as ground contact [m]
constexpr double kContactDistance = 1e-3;
// largest sqrt(k/m) dt (and c dt / m) of a spring-damper cable (explicit forces)
constexpr double kMaxCableOmegaDt = 0.5;

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d ToEigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

btMatrix3x3 ToBtMatrix(const Eigen::Matrix3d& m) {
  return btMatrix3x3(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1),
                     m(2, 2));
}

Eigen::Matrix3d ToEigen(const btMatrix3x3& m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = m[i][j];
  }
  return r;
}

btTransform MakeTransform(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  return btTransform(ToBtMatrix(R), ToBt(p));
}

// an orthonormal right-handed frame whose x axis is the unit vector x
Eigen::Matrix3d FrameFromX(const Eigen::Vector3d& x, const Eigen::Vector3d& hint) {
  Eigen::Vector3d y = hint - hint.dot(x) * x;
  if (y.norm() < 1e-6) y = x.unitOrthogonal();
  y.normalize();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = x.cross(y);
  return r;
}

// inertia of a solid cylinder along x [kg m^2]
Eigen::Vector3d RodInertia(double mass, double length, double diameter) {
  const double r2 = 0.25 * diameter * diameter;
  const double transverse = mass * (3.0 * r2 + length * length) / 12.0;
  return {0.5 * mass * r2, transverse, transverse};
}

// hinge axis (tangential, z of the hinge frames) in W, from the base's frame
Eigen::Vector3d HingeAxis(const btHingeConstraint& h) {
  return ToEigen(h.getRigidBodyA().getWorldTransform().getBasis() *
                 h.getAFrame().getBasis().getColumn(2));
}

// joint angle q from the two hinge frames (exact atan2, in the kinematics' convention)
double HingeQ(const btHingeConstraint& h) {
  const btMatrix3x3 frame_a =
      h.getRigidBodyA().getWorldTransform().getBasis() * h.getAFrame().getBasis();
  const btVector3 swing =
      h.getRigidBodyB().getWorldTransform().getBasis() * h.getBFrame().getBasis().getColumn(1);
  const double hinge_angle =
      std::atan2(swing.dot(frame_a.getColumn(0)), swing.dot(frame_a.getColumn(1)));
  return kHingeSign * hinge_angle;
}

// A ball joint whose buildJacobian() does nothing: btPoint2PointConstraint's fills
// Jacobian entries that only Bullet's obsolete solver path reads (about 3 % of a step);
// the constraint rows (getInfo1/getInfo2) are btPoint2PointConstraint's.
class BallJointConstraint : public btPoint2PointConstraint {
 public:
  using btPoint2PointConstraint::btPoint2PointConstraint;
  void buildJacobian() override {}
};

// Holds the orientation of a frame on body B to that of a frame on body A (three angular
// rows, translation free): R_WA R_A = R_WB R_B. The rows are along the world axes; the
// drift is corrected by erp per step like Bullet's joints, from the rotation vector that
// takes A's frame to B's.
class OrientationLock : public btTypedConstraint {
 public:
  // a type of its own (Bullet's debug drawer and serializer skip it)
  OrientationLock(btRigidBody& a, btRigidBody& b, const btMatrix3x3& frame_a,
                  const btMatrix3x3& frame_b)
      : btTypedConstraint(MAX_CONSTRAINT_TYPE, a, b), frame_a_(frame_a), frame_b_(frame_b) {}

  void SetFrameB(const btMatrix3x3& frame_b) { frame_b_ = frame_b; }

  void getInfo1(btConstraintInfo1* info) override {
    info->m_numConstraintRows = 3;
    info->nub = 3;
  }

  void getInfo2(btConstraintInfo2* info) override {
    const btVector3 theta = ErrorVector();
    const btScalar k = info->fps * info->erp;
    for (int r = 0; r < 3; ++r) {
      const int row = r * info->rowskip;
      info->m_J1angularAxis[row + r] = 1.0;
      info->m_J2angularAxis[row + r] = -1.0;
      info->m_constraintError[row] = k * theta[r];
      info->m_lowerLimit[row] = -SIMD_INFINITY;
      info->m_upperLimit[row] = SIMD_INFINITY;
    }
  }

  void setParam(int /*num*/, btScalar /*value*/, int /*axis*/) override {}
  [[nodiscard]] btScalar getParam(int /*num*/, int /*axis*/) const override { return 0.0; }

 private:
  // rotation vector theta [W] with R_WB R_B = exp(theta) R_WA R_A
  [[nodiscard]] btVector3 ErrorVector() const {
    const btMatrix3x3 q_a = m_rbA.getWorldTransform().getBasis() * frame_a_;
    const btMatrix3x3 q_b = m_rbB.getWorldTransform().getBasis() * frame_b_;
    btQuaternion e;
    (q_b * q_a.transpose()).getRotation(e);
    if (e.w() < 0.0) e = -e;
    const btVector3 v(e.x(), e.y(), e.z());
    const btScalar s = v.length();
    if (s < 1e-300) return btVector3(0, 0, 0);
    return v * (2.0 * std::atan2(s, e.w()) / s);
  }

  btMatrix3x3 frame_a_;
  btMatrix3x3 frame_b_;
};

enum class BodyKind { kBase, kUpperArm, kRod, kRodPair, kPlatform, kPayload };

struct Body {
  std::string name;
  BodyKind kind{BodyKind::kBase};
  double mass{0.0};
  double length{0.0};  // links: along local x
  btRigidBody* rb{nullptr};
  // kRodPair: the lower arm's rod spacing (w t_i, one rod at +1/2 of it, the other at -1/2)
  // in the base frame B; t_i is fixed in B
  Eigen::Vector3d spacing_B{Eigen::Vector3d::Zero()};
  int payload{-1};  // payloads: index into Impl::payload_bodies
  // the body's own frame (origin at its centre of mass) in rb's frame: identity unless the
  // body shares its rigid body with others (platform and a merged rigid payload)
  bool offset{false};
  btTransform local{btTransform::getIdentity()};
};

// the body's own frame in W
btTransform Frame(const Body& b) {
  return b.offset ? b.rb->getWorldTransform() * b.local : b.rb->getWorldTransform();
}
// the body's centre of mass and its velocity [W]
btVector3 Com(const Body& b) {
  return b.offset ? b.rb->getWorldTransform() * b.local.getOrigin()
                  : b.rb->getCenterOfMassPosition();
}
btVector3 Velocity(const Body& b) {
  if (!b.offset) return b.rb->getLinearVelocity();
  return b.rb->getLinearVelocity() +
         b.rb->getAngularVelocity().cross(Com(b) - b.rb->getCenterOfMassPosition());
}

// one payload body, attached or released
struct PayloadBody {
  payloads::PayloadSpec spec;
  btRigidBody* rb{nullptr};
  std::size_t body{0};                // index into Impl::bodies
  btTypedConstraint* joint{nullptr};  // fixed joint or cable ball joint while attached
  bool attached{false};
  // rigid on the platform: no body and no joint of its own while attached, its mass merged
  // into the platform's rigid body (rb is the platform's then)
  bool merged{false};
  btTransform in_platform{btTransform::getIdentity()};  // merged: its frame in the platform's
  btCollisionShape* shape{nullptr};
  btVector3 anchor_in_parent{0, 0, 0};  // cable: the top point, parent's local frame
  btVector3 top_in_payload{0, 0, 0};    // rigid-link cable: the ball joint, payload frame
};

btCollisionShape* NewPayloadShape(const payloads::PayloadSpec& spec) {
  switch (spec.shape) {
    case payloads::Shape::kBox: {
      auto* b = new btBoxShape(ToBt(0.5 * spec.box_size));
      b->setMargin(std::min(kBoxMargin, 0.25 * spec.box_size.minCoeff()));
      return b;
    }
    case payloads::Shape::kCylinder: {
      auto* c = new btCylinderShapeZ(btVector3(spec.radius, spec.radius, 0.5 * spec.height));
      c->setMargin(std::min(kBoxMargin, 0.25 * std::min(spec.radius, spec.height)));
      return c;
    }
    case payloads::Shape::kSphere:
    case payloads::Shape::kGiven:
      break;
  }
  return new btSphereShape(spec.radius);
}

// one ball joint of the linkage (its pivots live in the constraint)
struct BallJoint {
  BallJointConstraint* constraint{nullptr};
};

// inertia of a point mass m at r about the origin [kg m^2]
Eigen::Matrix3d PointInertia(double m, const Eigen::Vector3d& r) {
  return m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
}

// the principal moments of `inertia` and, where it has off-diagonal terms, its principal
// axes `R` (right-handed); otherwise R is left as it is and the moments are the diagonal
void PrincipalAxes(const Eigen::Matrix3d& inertia, Eigen::Matrix3d* R, Eigen::Vector3d* moments) {
  *moments = inertia.diagonal();
  const double off_diagonal =
      std::max({std::abs(inertia(0, 1)), std::abs(inertia(0, 2)), std::abs(inertia(1, 2))});
  if (off_diagonal > 1e-12 * inertia.trace()) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
    *R = eig.eigenvectors();
    if (R->determinant() < 0.0) R->col(2) = -R->col(2);
    *moments = eig.eigenvalues();
  }
}

// the base's pose at t = 0 and A's true mount on it: points given in A to W
struct StartPose {
  Eigen::Matrix3d R_WB0;
  Eigen::Vector3d p_WB0;
  ArmMount mount;
  [[nodiscard]] Eigen::Vector3d ToWorld(const Eigen::Vector3d& p_A) const {
    return p_WB0 + R_WB0 * mount.ToB(p_A);
  }
  // the true axes of A in W
  [[nodiscard]] Eigen::Matrix3d R_WA0() const { return mount.tilted ? R_WB0 * mount.R_BA : R_WB0; }
};

// one leg of the delta at t = 0, in A
struct LegPose {
  int i{0};
  Eigen::Vector3d radial;
  Eigen::Vector3d tangent;  // the hinge axis
  Eigen::Vector3d shoulder;
  Eigen::Vector3d elbow;
  Eigen::Vector3d joint;  // the lower arm's end on the platform
  // upper arm: local x from shoulder to elbow, local y along the hinge axis; its centre
  Eigen::Matrix3d R_AU;
  Eigen::Vector3d com_U;
};

LegPose LegAtStart(const kinematics::AsBuiltDelta& kinematics, int i, double q_i,
                   const Eigen::Vector3d& p_AE) {
  LegPose leg;
  leg.i = i;
  const double phi = kinematics::DeltaKinematics::Azimuth(i);
  leg.radial = Eigen::Vector3d{std::cos(phi), std::sin(phi), 0.0};
  leg.tangent = Eigen::Vector3d{-std::sin(phi), std::cos(phi), 0.0};
  leg.shoulder = kinematics.Shoulder(i);
  leg.elbow = kinematics.Elbow(i, q_i);
  leg.joint = kinematics.PlatformJoint(i, p_AE);
  leg.R_AU.col(0) = (leg.elbow - leg.shoulder).normalized();
  leg.R_AU.col(1) = leg.tangent;
  leg.R_AU.col(2) = leg.R_AU.col(0).cross(leg.tangent);
  leg.com_U = 0.5 * (leg.shoulder + leg.elbow);
  return leg;
}

// Bullet's world with its continuous-collision pass skipped where it has nothing to do.
// btDiscreteDynamicsWorld::createPredictiveContacts integrates every moving body's transform
// once more each step (btTransformUtil::integrateTransform: a sine, a cosine, a quaternion
// product) only to compare the motion with the body's CCD threshold; no body here sets one
// (the threshold 0 turns the test off), so the prediction is discarded. Without a threshold
// this does what Bullet's pass then does (release the last step's predictive manifolds, hit
// fraction 1 on every body), bit for bit; a body with a threshold gets Bullet's pass.
class World : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;

 protected:
  void createPredictiveContacts(btScalar time_step) override {
    for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) {
      if (m_nonStaticRigidBodies[i]->getCcdSquareMotionThreshold() != 0.0) {
        btDiscreteDynamicsWorld::createPredictiveContacts(time_step);
        return;
      }
    }
    releasePredictiveContacts();
    for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) {
      m_nonStaticRigidBodies[i]->setHitFraction(1.0);
    }
  }
};

}  // namespace

struct AerialManipulator::Impl {
  explicit Impl(const VehicleConfig& cfg, wind::WindField* w)
      : config(cfg), wind(w), rotors(cfg.quad, cfg.world.dt) {}
  ~Impl();
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void Build();
  // Build's parts: the base's mass (the quadrotor and the servo housings) about B's origin,
  // its principal axes R_BC, returning its principal moments; the masses and hover speed;
  // the world; the ground and the anchor; the arm at q_initial (returns p_AE at t = 0)
  Eigen::Vector3d SetBaseMassProperties();
  void SetMasses();
  void MakeWorld();
  void AddGroundAndAnchor();
  Eigen::Vector3d AddArm(const StartPose& start);
  void AddHinge(const LegPose& leg, btRigidBody* upper);
  void AddLowerArm(const LegPose& leg, btRigidBody* upper, btCollisionShape* link_shape,
                   const StartPose& start, const Eigen::Vector3d& p_AE0);
  btRigidBody* AddBody(const std::string& name, BodyKind kind, double mass,
                       const Eigen::Vector3d& inertia, btCollisionShape* shape,
                       const Eigen::Matrix3d& R_W, const Eigen::Vector3d& p_W, int group, int mask,
                       double length = 0.0);
  btRigidBody* NewRigidBody(double mass, const Eigen::Vector3d& inertia, btCollisionShape* shape,
                            const btTransform& pose, int group, int mask);
  // rebuilds the platform's rigid body for the merged payload `merged` (null: the platform
  // alone): mass, centre of mass, principal axes, collision shape, the ball joints' pivots;
  // the platform's pose and velocity field are kept
  void SetPlatformMassProperties(const PayloadBody* merged);
  void AddConstraint(btTypedConstraint* c);
  btCollisionShape* Own(btCollisionShape* shape) {
    shapes.emplace_back(shape);
    return shape;
  }

  [[nodiscard]] Eigen::Matrix3d R_WB() const {
    return ToEigen(base->getWorldTransform().getBasis()) * R_BC.transpose();
  }
  void ApplyForces();
  void FindWind(const std::array<Eigen::Vector3d, 4>& r_rotor_W, const Eigen::Vector3d& v_WB);
  Eigen::Vector3d ApplyRotorForces(const Eigen::Matrix3d& R,
                                   const std::array<Eigen::Vector3d, 4>& r_rotor_W,
                                   const Eigen::Vector3d& v_WB, const Eigen::Vector3d& omega_W);
  void ApplyLinkDrag(Eigen::Vector3d* aero);
  [[nodiscard]] Eigen::Vector3d LinkDrag(const Body& b, const Eigen::Vector3d& v_air) const;
  void AdvanceServos();
  void AdvanceActuators();
  [[nodiscard]] double LightestJointInertia() const;
  [[nodiscard]] std::optional<Eigen::Matrix3d> ArmJacobian(const Eigen::Vector3d& q) const;
  [[nodiscard]] Eigen::Vector3d HoldingTorques(const Eigen::Matrix3d& R_WA) const;
  void ApplyCableForces();
  // frame of a point p_M given in A's axes from the payload mount (platform centre, or the
  // arm base without an arm), in the mount body's local frame
  [[nodiscard]] btTransform MountFrame(const Eigen::Vector3d& p_M) const;
  // adds a payload body at `pose` with the given velocities and attaches it
  void AddPayload(const payloads::PayloadSpec& spec, const btTransform& pose, const btVector3& v_W,
                  const btVector3& omega_W);
  [[nodiscard]] PayloadBody* Attached() {
    return !payload_bodies.empty() && payload_bodies.back().attached ? &payload_bodies.back()
                                                                     : nullptr;
  }
  [[nodiscard]] const PayloadBody* Attached() const {
    return !payload_bodies.empty() && payload_bodies.back().attached ? &payload_bodies.back()
                                                                     : nullptr;
  }
  [[nodiscard]] btVector3 CableAnchorWorld(const PayloadBody& p) const {
    return mount_parent->getWorldTransform() * p.anchor_in_parent;
  }
  // the rigid link's ball joint as carried by the payload (equals the anchor up to the
  // constraint error)
  [[nodiscard]] btVector3 CableJointOnPayload(const PayloadBody& p) const {
    return p.rb->getWorldTransform() * p.top_in_payload;
  }
  void RemoveConstraint(btTypedConstraint* c);
  void UpdatePayloadState();
  void UpdateState(const Eigen::Vector3d& v_prev, const Eigen::Vector3d& omega_prev,
                   bool differentiate);
  void UpdateServoState(bool differentiate);
  void UpdatePlatformState(const Eigen::Matrix3d& R);
  [[nodiscard]] bool GroundContact() const;

  VehicleConfig config;
  wind::WindField* wind;
  RotorModel rotors;
  // the arm as built (ArmConfig::calibration): its kinematics with the true link lengths
  // and its true mount on the base
  std::optional<kinematics::AsBuiltDelta> kinematics;
  ArmMount mount;
  // `spec` as built: a rigid payload's centre of mass moved by calibration.payload_com
  [[nodiscard]] payloads::PayloadSpec AsBuilt(const payloads::PayloadSpec& spec) const {
    payloads::PayloadSpec built = spec;
    if (built.attachment == payloads::Attachment::kRigid) {
      built.com_offset += config.arm.calibration.payload_com;
    }
    return built;
  }
  std::vector<ServoProfile> servos;      // servo.model = ideal
  std::vector<ServoActuator> actuators;  // servo.model = dc_motor
  std::array<double, 3> gear_torque{};   // N m, the dc_motor gear trains' torques this step

  double base_mass{0.0};
  double vehicle_mass{0.0};  // base + arm, no payload
  double total_mass{0.0};
  double hover_omega{0.0};
  // the rotor-drag model's mass and hover speed (fixed at construction)
  double drag_mass{0.0};
  double drag_hover_omega{0.0};
  Eigen::Matrix3d R_BC{Eigen::Matrix3d::Identity()};  // base body's principal axes in B

  // Bullet objects; the world is declared last so that it goes first
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btMLCPSolverInterface> lcp;
  std::unique_ptr<btMLCPSolver> solver;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> rigid_bodies;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints;
  std::unique_ptr<btDiscreteDynamicsWorld> world;

  std::vector<Body> bodies;  // dynamic bodies; bodies[0] is the base
  btRigidBody* base{nullptr};
  btRigidBody* ground{nullptr};
  btRigidBody* anchor{nullptr};
  btRigidBody* platform{nullptr};
  std::size_t platform_body{0};  // index into bodies
  btCollisionShape* platform_shape{nullptr};
  Eigen::Vector3d platform_inertia{Eigen::Vector3d::Zero()};
  // the linkage's ball joints on the platform and their pivots in the platform's frame
  std::vector<std::pair<BallJointConstraint*, btVector3>> platform_joints;
  // equivalent-rod lower arms: the platform's orientation held to the base's
  OrientationLock* platform_lock{nullptr};
  btRigidBody* mount_parent{nullptr};       // body the payload hangs on: platform, or base
  std::vector<PayloadBody> payload_bodies;  // in attach order; only the last may be attached
  std::array<btHingeConstraint*, 3> hinges{};
  // hinge axis and the arm's lever (pivot - COM) at the start of the tick [W], where the
  // solver evaluated the joint rows
  std::array<Eigen::Vector3d, 3> hinge_axis_pre{};
  std::array<Eigen::Vector3d, 3> hinge_lever_pre{};
  std::array<btJointFeedback, 3> hinge_feedback{};
  std::vector<BallJoint> balls;
  // ApplyForces' drag points (rotors, base, every other body's centre) and the wind found
  // there (kept to reuse the memory)
  std::vector<Eigen::Vector3d> wind_points;
  std::vector<Eigen::Vector3d> wind_at;
  btFixedConstraint* hold{nullptr};
  btJointFeedback hold_feedback{};

  TruthState state;
};

AerialManipulator::Impl::~Impl() {
  if (world) {
    for (auto& c : constraints) world->removeConstraint(c.get());
    for (auto& rb : rigid_bodies) world->removeRigidBody(rb.get());
  }
  world.reset();
}

btRigidBody* AerialManipulator::Impl::AddBody(const std::string& name, BodyKind kind, double mass,
                                              const Eigen::Vector3d& inertia,
                                              btCollisionShape* shape, const Eigen::Matrix3d& R_W,
                                              const Eigen::Vector3d& p_W, int group, int mask,
                                              double length) {
  btRigidBody* raw = NewRigidBody(mass, inertia, shape, MakeTransform(R_W, p_W), group, mask);
  if (mass > 0.0) bodies.push_back(Body{name, kind, mass, length, raw});
  return raw;
}

btRigidBody* AerialManipulator::Impl::NewRigidBody(double mass, const Eigen::Vector3d& inertia,
                                                   btCollisionShape* shape, const btTransform& pose,
                                                   int group, int mask) {
  btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, ToBt(inertia));
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  info.m_restitution = 0.0;
  info.m_friction = 0.5;
  info.m_startWorldTransform = pose;
  auto rb = std::make_unique<btRigidBody>(info);
  rb->setDamping(0.0, 0.0);
  rb->setSleepingThresholds(0.0, 0.0);
  rb->setActivationState(DISABLE_DEACTIVATION);
  btRigidBody* raw = rb.get();
  world->addRigidBody(raw, group, mask);
  rigid_bodies.push_back(std::move(rb));
  return raw;
}

void AerialManipulator::Impl::AddConstraint(btTypedConstraint* c) {
  constraints.emplace_back(c);
  world->addConstraint(c, true);
}

void AerialManipulator::Impl::Build() {
  const ArmConfig& arm = config.arm;
  const payloads::PayloadSpec spec = AsBuilt(config.payload);
  mount = TrueMount(arm.mount_B, arm.calibration);
  if (arm.enabled) {
    kinematics.emplace(arm.geometry, TrueLegs(arm.geometry, arm.calibration));
    for (int i = 0; i < 3; ++i) {
      if (arm.servo.model == ServoModel::kIdeal) {
        servos.emplace_back(arm.servo, config.world.dt);
      } else {
        actuators.emplace_back(arm.servo, config.world.dt);
        actuators.back().Reset(arm.q_initial[i]);
      }
    }
  }
  const Eigen::Vector3d I_C = SetBaseMassProperties();
  SetMasses();
  MakeWorld();
  AddGroundAndAnchor();

  // base
  const StartPose start{config.world.initial_attitude
                            ? config.world.initial_attitude->normalized().toRotationMatrix()
                            : Eigen::AngleAxisd(config.world.initial_yaw, Eigen::Vector3d::UnitZ())
                                  .toRotationMatrix(),
                        config.world.initial_position, mount};
  const QuadrotorConfig& quad = config.quad;
  auto* box = new btBoxShape(ToBt(0.5 * quad.collision_box));
  box->setMargin(std::min(kBoxMargin, 0.25 * quad.collision_box.minCoeff()));
  Own(box);
  base = AddBody("base", BodyKind::kBase, base_mass, I_C, box, start.R_WB0 * R_BC, start.p_WB0,
                 kGroupBase, config.world.ground ? kGroupGround : 0);

  mount_parent = base;
  Eigen::Vector3d p_AM0 = Eigen::Vector3d::Zero();  // payload mount point in A at t = 0
  if (arm.enabled) {
    p_AM0 = AddArm(start);
    mount_parent = platform;
  }

  // payload: its own body, fixed to the platform (or to the base without an arm) or on a
  // cable, at rest
  if (spec.mass > 0.0) {
    const bool cable = spec.attachment == payloads::Attachment::kCable;
    Eigen::Vector3d p_W = start.ToWorld(p_AM0 + spec.com_offset);
    if (cable) {
      p_W = start.ToWorld(p_AM0 + spec.cable_anchor) - spec.cable_length * Eigen::Vector3d::UnitZ();
    }
    AddPayload(spec, MakeTransform(start.R_WA0(), p_W), btVector3(0, 0, 0), btVector3(0, 0, 0));
  }

  state.motor_command = rotors.command();
  state.motor_omega = rotors.omega();
  UpdateState(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), false);
  // the dc_motor servos start holding the arm where it is, as the base starts at its pose
  if (!actuators.empty()) {
    const Eigen::Vector3d holding = HoldingTorques(start.R_WB0 * mount.R_BA);
    for (std::size_t i = 0; i < actuators.size(); ++i) {
      actuators[i].Hold(arm.q_initial[static_cast<Eigen::Index>(i)],
                        holding[static_cast<Eigen::Index>(i)]);
    }
  }
}

// The joint torques [N m, sense of q] that hold the arm still against gravity with its base
// (frame A as built) at attitude R_WA: minus the gradient of the arm's potential energy in q, with
// each upper arm's mass at its middle, each lower arm's half at the elbow and half with the
// platform, and a rigid payload at the platform's centre (its offset's moment is carried by the
// parallelograms, not the servos). The base's acceleration and the rotors' thrust are not in
// it: a hover's servos carry the weight.
Eigen::Vector3d AerialManipulator::Impl::HoldingTorques(const Eigen::Matrix3d& R_WA) const {
  const ArmConfig& a = config.arm;
  const Eigen::Vector3d g_A = R_WA.transpose() * Eigen::Vector3d(0.0, 0.0, -config.world.gravity);
  const double lower = 2.0 * a.rod_mass;
  const PayloadBody* p = Attached();
  const double payload =
      p != nullptr && p->spec.attachment == payloads::Attachment::kRigid ? p->spec.mass : 0.0;
  const double m_e = a.platform_mass + 1.5 * lower + payload;
  const Eigen::Vector3d& q = a.q_initial;
  const std::optional<Eigen::Matrix3d> J = ArmJacobian(q);
  Eigen::Vector3d tau = J ? Eigen::Vector3d(J->transpose() * (m_e * g_A)) : Eigen::Vector3d::Zero();
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    // d(elbow)/dq_i by central differences of the closed-form elbow position
    const Eigen::Vector3d de =
        (kinematics->Elbow(i, q[i] + h) - kinematics->Elbow(i, q[i] - h)) / (2.0 * h);
    tau[i] += (0.5 * a.upper_arm_mass + 0.5 * lower) * g_A.dot(de);
  }
  return -tau;
}

Eigen::Vector3d AerialManipulator::Impl::SetBaseMassProperties() {
  const QuadrotorConfig& quad = config.quad;
  const ArmConfig& arm = config.arm;
  const bool arm_on = arm.enabled;
  std::array<Eigen::Vector3d, 3> servo_B;
  Eigen::Vector3d servo_sum = Eigen::Vector3d::Zero();
  const double m_servo = arm_on ? arm.servo_mass : 0.0;
  for (int i = 0; i < 3; ++i) {
    servo_B[i] =
        arm_on ? Eigen::Vector3d(mount.ToB(kinematics->Shoulder(i))) : Eigen::Vector3d::Zero();
    servo_sum += servo_B[i];
  }
  const Eigen::Vector3d d_B = -(m_servo / quad.mass) * servo_sum;
  base_mass = quad.mass + 3.0 * m_servo;
  Eigen::Matrix3d I_B = quad.inertia_diag.asDiagonal();
  I_B += PointInertia(quad.mass, d_B);
  for (int i = 0; i < 3; ++i) I_B += PointInertia(m_servo, servo_B[i]);
  Eigen::Vector3d I_C;
  PrincipalAxes(I_B, &R_BC, &I_C);
  return I_C;
}

void AerialManipulator::Impl::SetMasses() {
  const ArmConfig& arm = config.arm;
  total_mass = base_mass;
  if (arm.enabled) {
    total_mass += 3.0 * arm.upper_arm_mass + 6.0 * arm.rod_mass + arm.platform_mass;
  }
  vehicle_mass = total_mass;
  if (config.payload.mass > 0.0) total_mass += config.payload.mass;
  hover_omega = std::sqrt(total_mass * config.world.gravity / (4.0 * config.quad.k_f));
  drag_mass = total_mass;
  drag_hover_omega = hover_omega;
}

// the MLCP solved by config.world.solver (physics/constraint_solver.h); no split impulse (it would
// solve a second LCP). Small pools: the world has a handful of contact pairs at most (base,
// payloads and the ground; Bullet allocates beyond a pool when one runs out), and the default pools
// of 4096 manifolds and algorithms cost about 1 ms of allocation and page faults per world.
void AerialManipulator::Impl::MakeWorld() {
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = 32;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = 32;
  collision_config = std::make_unique<btDefaultCollisionConfiguration>(pools);
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  lcp = std::make_unique<EqualityAwareDantzigSolver>();
  solver = MakeConstraintSolver(config.world, lcp.get());
  world = std::make_unique<World>(dispatcher.get(), broadphase.get(), solver.get(),
                                  collision_config.get());
  world->setGravity(btVector3(0.0, 0.0, -config.world.gravity));
  btContactSolverInfo& info = world->getSolverInfo();
  info.m_splitImpulse = 0;
  info.m_globalCfm = 0.0;  // joints stay rigid; contacts are regularised in the LCP
  // joint drift correction per step (Baumgarte); 0.8 instead of Bullet's 0.2 cut the ball-joint
  // gap of a tumbling vehicle (8 rad/s) from 26 to 6 um with the exact MLCP solve
  info.m_erp = 0.8;
  info.m_numIterations = 50;  // only used by the iterative fallback
}

// the ground plane (if any) and the anchor that holds the base on request
void AerialManipulator::Impl::AddGroundAndAnchor() {
  if (config.world.ground) {
    btCollisionShape* plane = Own(new btStaticPlaneShape(btVector3(0.0, 0.0, 1.0), 0.0));
    ground = AddBody("ground", BodyKind::kBase, 0.0, Eigen::Vector3d::Zero(), plane,
                     Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), kGroupGround,
                     kGroupBase | kGroupPayload);
  }
  btCollisionShape* point = Own(new btSphereShape(0.001));
  anchor = AddBody("anchor", BodyKind::kBase, 0.0, Eigen::Vector3d::Zero(), point,
                   Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0, 0);
}

Eigen::Vector3d AerialManipulator::Impl::AddArm(const StartPose& start) {
  const ArmConfig& arm = config.arm;
  const kinematics::DeltaGeometry& g = arm.geometry;
  const Eigen::Vector3d& q0 = arm.q_initial;
  const Eigen::Vector3d p_AE0 = kinematics->Forward(q0);
  const double link_d = arm.link_diameter;
  btCollisionShape* link_shape = Own(new btSphereShape(0.5 * link_d));

  // moving platform: a disc in A's axes at p_AE
  const double r = g.effector_radius;
  const double t_p = arm.platform_thickness;
  const double m_p = arm.platform_mass;
  const Eigen::Vector3d I_p{m_p * (3.0 * r * r + t_p * t_p) / 12.0,
                            m_p * (3.0 * r * r + t_p * t_p) / 12.0, 0.5 * m_p * r * r};
  platform = AddBody("platform", BodyKind::kPlatform, m_p, I_p, link_shape, start.R_WA0(),
                     start.ToWorld(p_AE0), 0, 0);
  platform_body = bodies.size() - 1;
  platform_shape = link_shape;
  platform_inertia = I_p;

  for (int i = 0; i < 3; ++i) {
    const LegPose leg = LegAtStart(*kinematics, i, q0[i], p_AE0);
    const double upper_arm = kinematics->legs().upper(i);  // as built
    btRigidBody* upper =
        AddBody("upper_arm_" + std::to_string(i), BodyKind::kUpperArm, arm.upper_arm_mass,
                RodInertia(arm.upper_arm_mass, upper_arm, link_d), link_shape,
                start.R_WA0() * leg.R_AU, start.ToWorld(leg.com_U), 0, 0, upper_arm);
    AddHinge(leg, upper);
    AddLowerArm(leg, upper, link_shape, start, p_AE0);
  }
  if (arm.lower_arm_model == LowerArmModel::kEquivalentRod) {
    // the platform frame (A's true axes at rest) keeps its orientation on the base, as the
    // parallelograms hold it
    platform_lock =
        new OrientationLock(*base, *platform,
                            ToBtMatrix(mount.tilted ? Eigen::Matrix3d(R_BC.transpose() * mount.R_BA)
                                                    : R_BC.transpose()),
                            btMatrix3x3::getIdentity());
    AddConstraint(platform_lock);
  }
  return p_AE0;
}

// hinge: frame z = tangent in both bodies; frame x = radial (q = 0) in the base and the
// upper arm's direction in the arm, so that the hinge angle reads -q
void AerialManipulator::Impl::AddHinge(const LegPose& leg, btRigidBody* upper) {
  const ArmConfig& arm = config.arm;
  const kinematics::DeltaGeometry& g = arm.geometry;
  Eigen::Matrix3d F_A;  // in A's true axes, turned into B's with the mount
  F_A.col(0) = leg.radial;
  F_A.col(1) = -Eigen::Vector3d::UnitZ();
  F_A.col(2) = leg.tangent;
  const Eigen::Matrix3d F_B = mount.Rotate(F_A);
  Eigen::Matrix3d F_U;
  F_U << 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0;
  const btTransform frame_base =
      MakeTransform(R_BC.transpose() * F_B, R_BC.transpose() * mount.ToB(leg.shoulder));
  const btTransform frame_upper =
      MakeTransform(F_U, Eigen::Vector3d(-0.5 * kinematics->legs().upper(leg.i), 0.0, 0.0));
  auto* hinge = new btHingeConstraint(*base, *upper, frame_base, frame_upper, false);
  const double lo = kHingeSign * g.q_min;
  const double hi = kHingeSign * g.q_max;
  hinge->setLimit(std::min(lo, hi), std::max(lo, hi));
  hinge->setUseFrameOffset(false);
  if (arm.servo.model == ServoModel::kIdeal) {
    hinge->enableAngularMotor(true, 0.0, arm.servo.torque_limit * config.world.dt);
  }
  hinge->setJointFeedback(&hinge_feedback[static_cast<std::size_t>(leg.i)]);
  AddConstraint(hinge);
  hinges[static_cast<std::size_t>(leg.i)] = hinge;
}

// the lower arm: the two rods of the parallelogram, or one body on its centre line with
// both rods' mass and inertia; ball-jointed to the upper arm and to the platform
void AerialManipulator::Impl::AddLowerArm(const LegPose& leg, btRigidBody* upper,
                                          btCollisionShape* link_shape, const StartPose& start,
                                          const Eigen::Vector3d& p_AE0) {
  const ArmConfig& arm = config.arm;
  const double w = arm.parallelogram_width;
  const bool two_rods = arm.lower_arm_model == LowerArmModel::kTwoRods;
  const Eigen::Vector3d& tangent = leg.tangent;
  for (int side = 0; side < (two_rods ? 2 : 1); ++side) {
    const double s = !two_rods ? 0.0 : side == 0 ? 0.5 * w : -0.5 * w;
    const Eigen::Vector3d top = leg.elbow + s * tangent;
    const Eigen::Vector3d bottom = leg.joint + s * tangent;
    const Eigen::Matrix3d R_AR = FrameFromX((bottom - top).normalized(), tangent);
    const Eigen::Vector3d com_R = 0.5 * (top + bottom);
    const double length = (bottom - top).norm();
    const double mass = two_rods ? arm.rod_mass : 2.0 * arm.rod_mass;
    const std::string name = "rod_" + std::to_string(leg.i) +
                             (!two_rods   ? ""
                              : side == 0 ? "a"
                                          : "b");
    btRigidBody* rod = AddBody(name, two_rods ? BodyKind::kRod : BodyKind::kRodPair, mass,
                               RodInertia(mass, length, arm.link_diameter), link_shape,
                               start.R_WA0() * R_AR, start.ToWorld(com_R), 0, 0, length);
    if (!two_rods) bodies.back().spacing_B = mount.Rotate(Eigen::Vector3d(w * tangent));
    auto* ball_top =
        new BallJointConstraint(*upper, *rod, ToBt(leg.R_AU.transpose() * (top - leg.com_U)),
                                btVector3(-0.5 * length, 0.0, 0.0));
    auto* ball_bottom = new BallJointConstraint(*rod, *platform, btVector3(0.5 * length, 0.0, 0.0),
                                                ToBt(bottom - p_AE0));
    AddConstraint(ball_top);
    AddConstraint(ball_bottom);
    platform_joints.emplace_back(ball_bottom, ToBt(bottom - p_AE0));
    balls.push_back(BallJoint{ball_top});
    balls.push_back(BallJoint{ball_bottom});
  }
}

btTransform AerialManipulator::Impl::MountFrame(const Eigen::Vector3d& p_M) const {
  if (config.arm.enabled) return MakeTransform(Eigen::Matrix3d::Identity(), p_M);
  return MakeTransform(mount.tilted ? Eigen::Matrix3d(R_BC.transpose() * mount.R_BA)
                                    : Eigen::Matrix3d(R_BC.transpose()),
                       R_BC.transpose() * mount.ToB(p_M));
}

void AerialManipulator::Impl::RemoveConstraint(btTypedConstraint* c) {
  world->removeConstraint(c);
  auto it = std::find_if(constraints.begin(), constraints.end(),
                         [&](const auto& owned) { return owned.get() == c; });
  constraints.erase(it);
}

namespace {

// a spring-damper cable is integrated explicitly with the other forces: keep its natural
// frequency and damping rate well inside the step's stability limit
void CheckCableStep(const payloads::PayloadSpec& spec, double dt) {
  if (spec.attachment != payloads::Attachment::kCable ||
      spec.cable_model != payloads::CableModel::kSpringDamper) {
    return;
  }
  const double omega_dt = std::sqrt(spec.cable_stiffness / spec.mass) * dt;
  if (omega_dt > kMaxCableOmegaDt) {
    throw std::invalid_argument(
        "payload.cable_stiffness " + std::to_string(spec.cable_stiffness) +
        " N/m is too stiff for world.dt with this payload mass (sqrt(k/m) dt = " +
        std::to_string(omega_dt) + ", must be <= " + std::to_string(kMaxCableOmegaDt) + ")");
  }
  if (spec.cable_damping * dt / spec.mass > kMaxCableOmegaDt) {
    throw std::invalid_argument("payload.cable_damping " + std::to_string(spec.cable_damping) +
                                " N s/m is too high for world.dt with this payload mass (c dt / m "
                                "must be <= " +
                                std::to_string(kMaxCableOmegaDt) + ")");
  }
}

}  // namespace

void AerialManipulator::Impl::AddPayload(const payloads::PayloadSpec& spec, const btTransform& pose,
                                         const btVector3& v_W, const btVector3& omega_W) {
  CheckCableStep(spec, config.world.dt);
  // the previous (released) payload gives up the name "payload"
  if (!payload_bodies.empty()) {
    bodies[payload_bodies.back().body].name =
        "payload_dropped_" + std::to_string(payload_bodies.size());
  }
  btCollisionShape* shape = Own(NewPayloadShape(spec));
  const Eigen::Matrix3d R = ToEigen(pose.getBasis());
  const Eigen::Vector3d p = ToEigen(pose.getOrigin());
  PayloadBody pb;
  pb.spec = spec;
  pb.shape = shape;
  if (spec.attachment == payloads::Attachment::kRigid && mount_parent == platform) {
    // rigid on the platform: one rigid body with the platform (no joint rows in the solve);
    // it moves with the platform's velocity field, so `v_W` and `omega_W` are implied
    pb.rb = platform;
    pb.merged = true;
    pb.attached = true;
    pb.in_platform = Frame(bodies[platform_body]).inverse() * pose;
    pb.body = bodies.size();
    Body body{"payload", BodyKind::kPayload, spec.mass, 0.0, platform};
    body.payload = static_cast<int>(payload_bodies.size());
    body.offset = true;
    bodies.push_back(body);
    payload_bodies.push_back(pb);
    SetPlatformMassProperties(&payload_bodies.back());
    total_mass = vehicle_mass + spec.mass;
    hover_omega = std::sqrt(total_mass * config.world.gravity / (4.0 * config.quad.k_f));
    return;
  }
  pb.rb = AddBody("payload", BodyKind::kPayload, spec.mass, payloads::PrincipalInertia(spec), shape,
                  R, p, kGroupPayload, config.world.ground ? kGroupGround : 0);
  pb.body = bodies.size() - 1;
  bodies.back().payload = static_cast<int>(payload_bodies.size());
  pb.rb->setLinearVelocity(v_W);
  pb.rb->setAngularVelocity(omega_W);
  pb.attached = true;
  if (spec.attachment == payloads::Attachment::kRigid) {
    auto* fixed = new btFixedConstraint(*mount_parent, *pb.rb, MountFrame(spec.com_offset),
                                        btTransform::getIdentity());
    AddConstraint(fixed);
    pb.joint = fixed;
  } else {
    pb.anchor_in_parent = MountFrame(spec.cable_anchor).getOrigin();
    const btVector3 anchor_W = mount_parent->getWorldTransform() * pb.anchor_in_parent;
    pb.top_in_payload = pb.rb->getWorldTransform().invXform(anchor_W);
    if (spec.cable_model == payloads::CableModel::kRigidLink) {
      auto* ball = new btPoint2PointConstraint(*mount_parent, *pb.rb, pb.anchor_in_parent,
                                               pb.top_in_payload);
      AddConstraint(ball);
      pb.joint = ball;
    } else {
      // the spring acts on the payload's centre of mass
      pb.top_in_payload = btVector3(0, 0, 0);
    }
  }
  payload_bodies.push_back(pb);
  total_mass = vehicle_mass + spec.mass;
  hover_omega = std::sqrt(total_mass * config.world.gravity / (4.0 * config.quad.k_f));
}

void AerialManipulator::Impl::SetPlatformMassProperties(const PayloadBody* merged) {
  Body& plat = bodies[platform_body];
  const btTransform T_WP = Frame(plat);  // platform frame: its centre, A's axes at attach
  const btVector3 v_P = Velocity(plat);
  const btVector3 omega = platform->getAngularVelocity();

  // mass, centre of mass c and inertia about c, in the platform frame
  const double m_p = plat.mass;
  double mass = m_p;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = platform_inertia.asDiagonal();
  Eigen::Matrix3d R_PC = Eigen::Matrix3d::Identity();  // rigid body axes in the platform frame
  Eigen::Vector3d I_C = platform_inertia;
  if (merged != nullptr) {
    const double m_l = merged->spec.mass;
    const Eigen::Vector3d d = ToEigen(merged->in_platform.getOrigin());
    const Eigen::Matrix3d R_PL = ToEigen(merged->in_platform.getBasis());
    mass = m_p + m_l;
    c = (m_l / mass) * d;
    const Eigen::Vector3d I_L = payloads::PrincipalInertia(merged->spec);
    inertia += PointInertia(m_p, -c) + R_PL * I_L.asDiagonal() * R_PL.transpose() +
               PointInertia(m_l, d - c);
    PrincipalAxes(inertia, &R_PC, &I_C);
  }
  const btTransform T_PC = MakeTransform(R_PC, c);  // rigid body frame in the platform frame
  const btTransform T_CP = T_PC.inverse();

  world->removeRigidBody(platform);
  btCollisionShape* shape = platform_shape;
  int group = 0;
  int mask = 0;
  if (merged != nullptr) {
    auto* compound = new btCompoundShape(false, 1);
    compound->addChildShape(T_CP * merged->in_platform, merged->shape);
    shape = Own(compound);
    group = kGroupPayload;
    mask = config.world.ground ? kGroupGround : 0;
  }
  platform->setCollisionShape(shape);
  platform->setMassProps(mass, ToBt(I_C));
  platform->setCenterOfMassTransform(T_WP * T_PC);
  platform->setLinearVelocity(v_P +
                              omega.cross(platform->getCenterOfMassPosition() - T_WP.getOrigin()));
  platform->setAngularVelocity(omega);
  world->addRigidBody(platform, group, mask);

  plat.offset = merged != nullptr;
  plat.local = T_CP;
  if (merged != nullptr) {
    Body& payload_body = bodies[merged->body];
    payload_body.offset = true;
    payload_body.local = T_CP * merged->in_platform;
  }
  for (auto& [joint, pivot_P] : platform_joints) joint->setPivotB(T_CP * pivot_P);
  if (platform_lock != nullptr) platform_lock->SetFrameB(T_CP.getBasis());
}

void AerialManipulator::Impl::ApplyCableForces() {
  const PayloadBody* p = Attached();
  if (p == nullptr || p->spec.attachment != payloads::Attachment::kCable ||
      p->spec.cable_model != payloads::CableModel::kSpringDamper) {
    return;
  }
  const btVector3 top = CableAnchorWorld(*p);
  const btVector3 r_parent = top - mount_parent->getCenterOfMassPosition();
  const Eigen::Vector3d d =
      ToEigen(top) - ToEigen(p->rb->getCenterOfMassPosition());  // payload -> anchor
  const double length = d.norm();
  if (!(length > 0.0)) return;
  const Eigen::Vector3d u = d / length;
  const Eigen::Vector3d v_anchor = ToEigen(mount_parent->getLinearVelocity() +
                                           mount_parent->getAngularVelocity().cross(r_parent));
  const double length_rate = u.dot(v_anchor - ToEigen(p->rb->getLinearVelocity()));
  // a cable only pulls
  const double tension = std::max(0.0, p->spec.cable_stiffness * (length - p->spec.cable_length) +
                                           p->spec.cable_damping * length_rate);
  if (length <= p->spec.cable_length || tension <= 0.0) return;
  p->rb->applyCentralForce(ToBt(tension * u));
  mount_parent->applyForce(ToBt(-tension * u), r_parent);
}

void AerialManipulator::Impl::ApplyForces() {
  const Eigen::Matrix3d R = R_WB();
  const Eigen::Vector3d v_WB = ToEigen(base->getLinearVelocity());
  const Eigen::Vector3d omega_W = ToEigen(base->getAngularVelocity());
  std::array<Eigen::Vector3d, 4> r_rotor_W;
  for (int i = 0; i < 4; ++i) r_rotor_W[static_cast<std::size_t>(i)] = R * rotors.Position(i);
  FindWind(r_rotor_W, v_WB);

  Eigen::Vector3d aero = ApplyRotorForces(R, r_rotor_W, v_WB, omega_W);
  // body drag at the base centre of mass
  const Eigen::Vector3d wind_base = wind_at[4];
  const Eigen::Vector3d body_drag = QuadraticDrag(v_WB - wind_base, config.quad.body_drag);
  base->applyCentralForce(ToBt(body_drag));
  aero += body_drag;
  ApplyLinkDrag(&aero);
  state.wind_W = wind_base;
  state.aero_force_W = aero;
  ApplyCableForces();
  AdvanceServos();
}

// the wind at every point that feels drag, in one query: the four rotors (at r_rotor_W
// from the base's centre of mass), the base's centre of mass, then the centre of every
// other body (still air without a field); into wind_points and wind_at
void AerialManipulator::Impl::FindWind(const std::array<Eigen::Vector3d, 4>& r_rotor_W,
                                       const Eigen::Vector3d& v_WB) {
  const double t = static_cast<double>(state.tick) * config.world.dt;
  const Eigen::Vector3d p_WB = ToEigen(base->getCenterOfMassPosition());
  const std::size_t n_points = 5 + (bodies.size() - 1);
  wind_points.resize(n_points);
  wind_at.assign(n_points, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < 4; ++i) wind_points[i] = p_WB + r_rotor_W[i];
  wind_points[4] = p_WB;
  for (std::size_t k = 1; k < bodies.size(); ++k) wind_points[4 + k] = ToEigen(Com(bodies[k]));
  if (wind != nullptr) {
    wind->Advance(t, p_WB, v_WB);
    wind->AddVelocitiesAt(t, wind_points.data(), wind_at.data(), n_points);
  }
}

// rotors: thrust and rotor drag at each rotor, yaw moments about z_B; returns the sum of
// the rotor drags [N, W]
Eigen::Vector3d AerialManipulator::Impl::ApplyRotorForces(
    const Eigen::Matrix3d& R, const std::array<Eigen::Vector3d, 4>& r_rotor_W,
    const Eigen::Vector3d& v_WB, const Eigen::Vector3d& omega_W) {
  rotors.Advance();
  const Eigen::Vector4d thrust = rotors.Thrust();
  const Eigen::Vector3d z_W = R.col(2);
  const QuadrotorConfig& quad = config.quad;
  Eigen::Vector3d aero = Eigen::Vector3d::Zero();
  Eigen::Vector3d yaw_torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3d& r_W = r_rotor_W[k];
    const Eigen::Vector3d v_air = v_WB + omega_W.cross(r_W) - wind_at[k];
    const Eigen::Vector3d drag =
        RotorDrag(v_air, R, quad.rotor_drag, drag_mass, rotors.omega()[i], drag_hover_omega);
    base->applyForce(ToBt(thrust[i] * z_W + drag), ToBt(r_W));
    aero += drag;
    yaw_torque += rotors.YawMoment(i) * z_W;
  }
  base->applyTorque(ToBt(yaw_torque));
  return aero;
}

// arm links, platform and payload: drag from the wind at their centres, added to *aero
void AerialManipulator::Impl::ApplyLinkDrag(Eigen::Vector3d* aero) {
  for (std::size_t k = 1; k < bodies.size(); ++k) {
    const Body& b = bodies[k];
    const btVector3 com = ToBt(wind_points[4 + k]);
    const Eigen::Vector3d v_air = ToEigen(Velocity(b)) - wind_at[4 + k];
    const Eigen::Vector3d f = LinkDrag(b, v_air);
    if (b.offset) {
      b.rb->applyForce(ToBt(f), com - b.rb->getCenterOfMassPosition());
    } else {
      b.rb->applyCentralForce(ToBt(f));
    }
    *aero += f;
  }
}

// the drag on body b (not the base) in the air velocity v_air [m/s, W]
Eigen::Vector3d AerialManipulator::Impl::LinkDrag(const Body& b,
                                                  const Eigen::Vector3d& v_air) const {
  const AeroConfig& air = config.aero;
  const double speed = v_air.norm();
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  if (!(speed > 0.0)) return f;
  const Eigen::Matrix3d R_b = ToEigen(Frame(b).getBasis());
  switch (b.kind) {
    case BodyKind::kUpperArm:
    case BodyKind::kRod:
      f = CylinderCrossflowDrag(v_air, R_b.col(0), config.arm.link_diameter, b.length,
                                air.air_density, air.link_cd);
      break;
    case BodyKind::kRodPair:
      // both rods, with the air at the centre line (they are w apart)
      f = 2.0 * CylinderCrossflowDrag(v_air, R_b.col(0), config.arm.link_diameter, b.length,
                                      air.air_density, air.link_cd);
      break;
    case BodyKind::kPlatform:
      f = BluffDrag(v_air,
                    DiscProjectedArea(config.arm.geometry.effector_radius,
                                      config.arm.platform_thickness, R_b.col(2), v_air / speed),
                    air.air_density, air.platform_cd);
      break;
    case BodyKind::kPayload:
      f = BluffDrag(v_air,
                    PayloadProjectedArea(payload_bodies[static_cast<std::size_t>(b.payload)].spec,
                                         R_b.transpose() * v_air / speed),
                    air.air_density, air.payload_cd);
      break;
    case BodyKind::kBase:
      break;
  }
  return f;
}

// servos: the ideal servo's profile velocity is the hinge motor's target, torque-limited in
// the solver; the dc_motor servo's gear-train torque acts on the upper arm about the hinge
// axis and back on the base (ServoActuator::Drive); the hinge axes and levers as the solver
// will see them
void AerialManipulator::Impl::AdvanceServos() {
  const double max_impulse = config.arm.servo.torque_limit * config.world.dt;
  const double inertia = actuators.empty() ? 0.0 : LightestJointInertia();
  for (std::size_t i = 0; i < hinges.size() && hinges[i] != nullptr; ++i) {
    btHingeConstraint* h = hinges[i];
    if (actuators.empty()) {
      h->enableAngularMotor(true, kHingeSign * servos[i].Advance(), max_impulse);
    } else {
      const auto e = static_cast<Eigen::Index>(i);
      gear_torque[i] = actuators[i].Drive(HingeQ(*h), state.servo_q_dot[e], inertia);
      // q grows as the upper arm turns about +axis relative to the base (UpdateServoState)
      const btVector3 t = ToBt(HingeAxis(*h) * gear_torque[i]);
      h->getRigidBodyB().applyTorque(t);
      h->getRigidBodyA().applyTorque(-t);
    }
    const btTransform& T_upper = h->getRigidBodyB().getWorldTransform();
    hinge_axis_pre[i] = HingeAxis(*h);
    hinge_lever_pre[i] = ToEigen(T_upper.getBasis() * h->getBFrame().getOrigin());
  }
}

// d p_AE / d q of the arm as built, by central differences of its closed-form forward
// kinematics (frame A as built); empty near a pose that does not close
std::optional<Eigen::Matrix3d> AerialManipulator::Impl::ArmJacobian(
    const Eigen::Vector3d& q) const {
  const double h = 1e-6;
  Eigen::Matrix3d J;
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d lo = q;
    Eigen::Vector3d hi = q;
    lo[j] -= h;
    hi[j] += h;
    const std::optional<Eigen::Vector3d> a = kinematics->TryForward(lo);
    const std::optional<Eigen::Vector3d> b = kinematics->TryForward(hi);
    if (!a || !b) return std::nullopt;
    J.col(j) = (*b - *a) / (2.0 * h);
  }
  return J;
}

// The smallest eigenvalue of the arm's joint-space inertia M(q) = I_u 1 + m_E J^T J (each upper
// arm with half its lower arm at the elbow, the platform with the other halves and a rigid
// payload at the platform's centre, J the closed-form Jacobian): the lightest way the joints
// can move, for the gear springs' implicit step. At a singular pose, the upper arms alone.
double AerialManipulator::Impl::LightestJointInertia() const {
  const ArmConfig& a = config.arm;
  const double lower = 2.0 * a.rod_mass;
  const double l_u = a.geometry.upper_arm;
  const double i_u = (a.upper_arm_mass / 3.0 + 0.5 * lower) * l_u * l_u;
  const PayloadBody* p = Attached();
  const double payload =
      p != nullptr && p->spec.attachment == payloads::Attachment::kRigid ? p->spec.mass : 0.0;
  const double m_e = a.platform_mass + 1.5 * lower + payload;
  const std::optional<Eigen::Matrix3d> J = ArmJacobian(state.servo_q);
  if (!J) return i_u;
  const Eigen::Matrix3d M = i_u * Eigen::Matrix3d::Identity() + m_e * J->transpose() * *J;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(M, Eigen::EigenvaluesOnly);
  return std::max(i_u, eig.eigenvalues().minCoeff());
}

// the dc_motor servos' rotors over the step just taken, driven back by the gear torque
void AerialManipulator::Impl::AdvanceActuators() {
  for (std::size_t i = 0; i < actuators.size(); ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    actuators[i].Advance(gear_torque[i], state.servo_q_dot[e]);
    const ServoReadout& r = actuators[i].readout();
    state.servo_torque[e] = gear_torque[i];  // on the arm along the axis, as the ideal's
    state.servo_current[e] = r.current;
    state.servo_voltage[e] = r.voltage;
    state.servo_deflection[e] = r.deflection;
    state.servo_energy[e] = r.energy_drawn;
    state.servo_work[e] = r.work_done;
  }
}

void AerialManipulator::Impl::UpdatePayloadState() {
  const PayloadBody* attached = Attached();
  state.payload_attached = attached != nullptr;
  state.payload_mass = attached != nullptr ? attached->spec.mass : 0.0;
  state.cable_length = 0.0;
  state.cable_error = 0.0;
  if (!payload_bodies.empty()) {
    const Body& b = bodies[payload_bodies.back().body];
    state.p_WP = ToEigen(Com(b));
    state.v_WP = ToEigen(Velocity(b));
  }
  if (attached != nullptr && attached->spec.attachment == payloads::Attachment::kCable) {
    const btVector3 top = CableAnchorWorld(*attached);
    state.cable_length =
        static_cast<double>((top - attached->rb->getCenterOfMassPosition()).length());
    if (attached->joint != nullptr) {
      state.cable_error = static_cast<double>((top - CableJointOnPayload(*attached)).length());
    }
  }
}

void AerialManipulator::Impl::UpdateState(const Eigen::Vector3d& v_prev,
                                          const Eigen::Vector3d& omega_prev, bool differentiate) {
  const double dt = config.world.dt;
  const Eigen::Matrix3d R = R_WB();
  const Eigen::Vector3d omega_W = ToEigen(base->getAngularVelocity());
  state.t = static_cast<double>(state.tick) * dt;
  state.p_WB = ToEigen(base->getCenterOfMassPosition());
  state.q_WB = Eigen::Quaterniond(R).normalized();
  state.v_WB = ToEigen(base->getLinearVelocity());
  state.omega_B = R.transpose() * omega_W;
  if (differentiate) {
    state.a_WB = (state.v_WB - v_prev) / dt;
    state.alpha_B = R.transpose() * (omega_W - omega_prev) / dt;
  } else {
    state.a_WB.setZero();
    state.alpha_B.setZero();
  }
  state.motor_omega = rotors.omega();
  state.motor_command = rotors.command();
  state.rotor_thrust = rotors.Thrust();
  state.p_WA = state.p_WB + R * config.arm.mount_B;
  if (config.arm.enabled) {
    UpdateServoState(differentiate);
    UpdatePlatformState(R);
  }
  UpdatePayloadState();
  state.ground_contact = GroundContact();
}

// the servos' angles, rates, torques and stops from the hinges
void AerialManipulator::Impl::UpdateServoState(bool differentiate) {
  const kinematics::DeltaGeometry& g = config.arm.geometry;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    btHingeConstraint* h = hinges[i];
    const Eigen::Vector3d axis = HingeAxis(*h);
    const double q = HingeQ(*h);
    state.servo_q[e] = q;
    state.servo_q_dot[e] =
        ToEigen(h->getRigidBodyB().getAngularVelocity() - h->getRigidBodyA().getAngularVelocity())
            .dot(axis);
    // the feedback torque is about the arm's COM: shift it to the pivot and project it on
    // the axis, both as the solver saw them at the start of the tick
    const btJointFeedback& fb = hinge_feedback[i];
    const Eigen::Vector3d torque = ToEigen(fb.m_appliedTorqueBodyB) -
                                   hinge_lever_pre[i].cross(ToEigen(fb.m_appliedForceBodyB));
    state.servo_torque[e] = differentiate ? torque.dot(hinge_axis_pre[i]) : 0.0;
    state.servo_at_stop[i] = h->getSolveLimit() != 0 || q <= g.q_min + kAtStopTolerance ||
                             q >= g.q_max - kAtStopTolerance;
  }
}

// the platform's pose and velocity, the linkage's closure error and the platform's tilt
// against the base (attitude R)
void AerialManipulator::Impl::UpdatePlatformState(const Eigen::Matrix3d& R) {
  const Body& plat = bodies[platform_body];
  const btTransform T_WP = Frame(plat);
  state.p_WE = ToEigen(T_WP.getOrigin());
  state.v_WE = ToEigen(Velocity(plat));
  state.p_AE = R.transpose() * (state.p_WE - state.p_WA);
  double gap = 0.0;
  for (const BallJoint& b : balls) {
    const BallJointConstraint* c = b.constraint;
    const btVector3 a = c->getRigidBodyA().getWorldTransform() * c->getPivotInA();
    const btVector3 bb = c->getRigidBodyB().getWorldTransform() * c->getPivotInB();
    gap = std::max(gap, static_cast<double>((a - bb).length()));
  }
  state.closure_error = gap;
  const Eigen::Matrix3d R_WP = ToEigen(T_WP.getBasis());
  const Eigen::Matrix3d R_WA = mount.tilted ? Eigen::Matrix3d(R * mount.R_BA) : R;  // true A
  state.platform_tilt = Eigen::AngleAxisd(R_WA.transpose() * R_WP).angle();
}

// ground contact of the vehicle (a released payload on the ground does not count)
bool AerialManipulator::Impl::GroundContact() const {
  const auto released = [&](const btCollisionObject* o) {
    for (const PayloadBody& p : payload_bodies) {
      if (!p.attached && p.rb == o) return true;
    }
    return false;
  };
  bool contact = false;
  if (ground != nullptr) {
    const int n = dispatcher->getNumManifolds();
    for (int k = 0; k < n && !contact; ++k) {
      const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(k);
      if (m->getBody0() != ground && m->getBody1() != ground) continue;
      if (released(m->getBody0() == ground ? m->getBody1() : m->getBody0())) continue;
      for (int c = 0; c < m->getNumContacts(); ++c) {
        if (m->getContactPoint(c).getDistance() < kContactDistance) contact = true;
      }
    }
  }
  return contact;
}

AerialManipulator::AerialManipulator(const VehicleConfig& config, wind::WindField* wind) {
  ValidateVehicleConfig(config);
  impl_ = std::make_unique<Impl>(config, wind);
  impl_->Build();
}

AerialManipulator::~AerialManipulator() = default;

void AerialManipulator::SetMotorCommands(const Eigen::Vector4d& omega_cmd) {
  impl_->rotors.SetCommand(omega_cmd);
  impl_->state.motor_command = impl_->rotors.command();
}

void AerialManipulator::SetServoVelocityCommands(const Eigen::Vector3d& q_dot_cmd) {
  for (std::size_t i = 0; i < impl_->servos.size(); ++i) {
    impl_->servos[i].SetCommand(q_dot_cmd[static_cast<Eigen::Index>(i)]);
  }
  for (std::size_t i = 0; i < impl_->actuators.size(); ++i) {
    impl_->actuators[i].SetCommand(q_dot_cmd[static_cast<Eigen::Index>(i)]);
  }
}

void AerialManipulator::Step() {
  Impl& s = *impl_;
  const Eigen::Vector3d v_prev = ToEigen(s.base->getLinearVelocity());
  const Eigen::Vector3d omega_prev = ToEigen(s.base->getAngularVelocity());
  s.ApplyForces();
  s.world->stepSimulation(s.config.world.dt, 0, s.config.world.dt);
  ++s.state.tick;
  s.UpdateState(v_prev, omega_prev, true);
  s.AdvanceActuators();
}

const TruthState& AerialManipulator::state() const { return impl_->state; }
const VehicleConfig& AerialManipulator::config() const { return impl_->config; }
double AerialManipulator::TotalMass() const { return impl_->total_mass; }
double AerialManipulator::HoverOmega() const { return impl_->hover_omega; }

Eigen::Vector3d AerialManipulator::SystemCom() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (const Body& b : impl_->bodies) {
    sum += b.mass * ToEigen(Com(b));
    mass += b.mass;
  }
  return sum / mass;
}

Eigen::Vector3d AerialManipulator::SystemMomentum() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Body& b : impl_->bodies) sum += b.mass * ToEigen(Velocity(b));
  return sum;
}

void AerialManipulator::SetMotorSpeeds(const Eigen::Vector4d& omega) {
  impl_->rotors.SetSpeeds(omega);
  impl_->state.motor_omega = impl_->rotors.omega();
  impl_->state.motor_command = impl_->rotors.command();
  impl_->state.rotor_thrust = impl_->rotors.Thrust();
}

void AerialManipulator::HoldBase(bool hold) {
  Impl& s = *impl_;
  if (hold == (s.hold != nullptr)) return;
  if (hold) {
    auto* fixed = new btFixedConstraint(*s.base, *s.anchor, btTransform::getIdentity(),
                                        s.base->getWorldTransform());
    fixed->setJointFeedback(&s.hold_feedback);
    s.AddConstraint(fixed);
    s.hold = fixed;
  } else {
    s.RemoveConstraint(s.hold);
    s.hold = nullptr;
    s.hold_feedback = btJointFeedback{};
  }
}

Eigen::Vector3d AerialManipulator::BaseHoldForce() const {
  if (impl_->hold == nullptr) return Eigen::Vector3d::Zero();
  return ToEigen(impl_->hold_feedback.m_appliedForceBodyA);
}

Eigen::Vector3d AerialManipulator::BaseHoldTorque() const {
  if (impl_->hold == nullptr) return Eigen::Vector3d::Zero();
  return ToEigen(impl_->hold_feedback.m_appliedTorqueBodyA);
}

void AerialManipulator::AttachPayload(const payloads::PayloadSpec& given) {
  Impl& s = *impl_;
  if (s.Attached() != nullptr) {
    throw std::logic_error("AttachPayload: a payload is already attached");
  }
  CheckPayload(given, s.config.world.dt);
  const payloads::PayloadSpec spec = s.AsBuilt(given);
  const btTransform& T_parent = s.mount_parent->getWorldTransform();
  const btVector3 c_parent = s.mount_parent->getCenterOfMassPosition();
  const btVector3 v_parent = s.mount_parent->getLinearVelocity();
  const btVector3 w_parent = s.mount_parent->getAngularVelocity();
  if (spec.attachment == payloads::Attachment::kRigid) {
    const btTransform pose = T_parent * s.MountFrame(spec.com_offset);
    const btVector3 v = v_parent + w_parent.cross(pose.getOrigin() - c_parent);
    s.AddPayload(spec, pose, v, w_parent);
  } else {
    const btTransform anchor = T_parent * s.MountFrame(spec.cable_anchor);
    const btVector3 v = v_parent + w_parent.cross(anchor.getOrigin() - c_parent);
    const btTransform pose(anchor.getBasis(),
                           anchor.getOrigin() - btVector3(0, 0, spec.cable_length));
    s.AddPayload(spec, pose, v, btVector3(0, 0, 0));
  }
  s.UpdatePayloadState();
}

void AerialManipulator::ReleasePayload() {
  Impl& s = *impl_;
  PayloadBody* p = s.Attached();
  if (p == nullptr) throw std::logic_error("ReleasePayload: no payload is attached");
  if (p->merged) {
    // split the platform's rigid body: the payload leaves as its own body with the velocity
    // of its point of the common rigid body (momentum unchanged), the platform keeps its own
    Body& b = s.bodies[p->body];
    const btTransform pose = Frame(b);
    const btVector3 v = Velocity(b);
    const btVector3 omega = s.platform->getAngularVelocity();
    p->merged = false;
    s.SetPlatformMassProperties(nullptr);
    p->rb = s.NewRigidBody(p->spec.mass, payloads::PrincipalInertia(p->spec), p->shape, pose,
                           kGroupPayload, s.config.world.ground ? kGroupGround : 0);
    p->rb->setLinearVelocity(v);
    p->rb->setAngularVelocity(omega);
    b.rb = p->rb;
    b.offset = false;
    b.local = btTransform::getIdentity();
  }
  if (p->joint != nullptr) s.RemoveConstraint(p->joint);
  p->joint = nullptr;
  p->attached = false;
  s.total_mass = s.vehicle_mass;
  s.hover_omega = std::sqrt(s.total_mass * s.config.world.gravity / (4.0 * s.config.quad.k_f));
  s.UpdatePayloadState();
}

void AerialManipulator::CheckPayload(const payloads::PayloadSpec& spec, double dt) {
  if (!(spec.mass > 0.0)) throw std::invalid_argument("payload.mass must be > 0 to attach");
  payloads::Validate(spec);
  CheckCableStep(spec, dt);
}

bool AerialManipulator::payload_attached() const { return impl_->Attached() != nullptr; }

const payloads::PayloadSpec& AerialManipulator::attached_payload() const {
  const PayloadBody* p = impl_->Attached();
  if (p == nullptr) throw std::logic_error("attached_payload: no payload is attached");
  return p->spec;
}

void AerialManipulator::KickPayload(const Eigen::Vector3d& delta_v_W) {
  Impl& s = *impl_;
  if (s.payload_bodies.empty()) throw std::logic_error("KickPayload: there is no payload");
  const PayloadBody& p = s.payload_bodies.back();
  btRigidBody* rb = p.rb;
  if (p.merged) {
    // an impulse m delta_v at the payload's centre of mass, on the common rigid body
    rb->applyImpulse(ToBt(p.spec.mass * delta_v_W),
                     Com(s.bodies[p.body]) - rb->getCenterOfMassPosition());
    return;
  }
  rb->setLinearVelocity(rb->getLinearVelocity() + ToBt(delta_v_W));
}

void AerialManipulator::EnableGravity(bool enabled) {
  impl_->world->setGravity(btVector3(0.0, 0.0, enabled ? -impl_->config.world.gravity : 0.0));
}

long AerialManipulator::solver_fallbacks() const { return impl_->solver->getNumFallbacks(); }

namespace {
const StructuredMlcpSolver* Structured(const btMLCPSolver* solver) {
  return dynamic_cast<const StructuredMlcpSolver*>(solver);
}
}  // namespace

long AerialManipulator::solver_pattern_builds() const {
  const StructuredMlcpSolver* s = Structured(impl_->solver.get());
  return s != nullptr ? s->pattern_builds() : 0;
}
int AerialManipulator::solver_rows() const {
  const StructuredMlcpSolver* s = Structured(impl_->solver.get());
  return s != nullptr ? s->rows() : 0;
}
int AerialManipulator::solver_bounded_rows() const {
  const StructuredMlcpSolver* s = Structured(impl_->solver.get());
  return s != nullptr ? s->bounded_rows() : 0;
}
void AerialManipulator::CrossCheckSolver(bool on) {
  auto* s = dynamic_cast<StructuredMlcpSolver*>(impl_->solver.get());
  if (s != nullptr) s->EnableCrossCheck(on);
}
AerialManipulator::SolverCrossCheck AerialManipulator::solver_cross_check() const {
  const StructuredMlcpSolver* s = Structured(impl_->solver.get());
  if (s == nullptr) return {};
  const auto& c = s->cross_check();
  return {c.steps, c.failures, c.difference, c.largest};
}

std::vector<BodyPose> AerialManipulator::BodyPoses() const {
  std::vector<BodyPose> poses;
  poses.reserve(impl_->bodies.size());
  for (const Body& b : impl_->bodies) {
    BodyPose pose;
    pose.name = b.name;
    pose.p_W = ToEigen(Com(b));
    const Eigen::Matrix3d R =
        b.kind == BodyKind::kBase ? impl_->R_WB() : ToEigen(Frame(b).getBasis());
    pose.q_W = Eigen::Quaterniond(R).normalized();
    pose.v_W = ToEigen(Velocity(b));
    pose.omega_W = ToEigen(b.rb->getAngularVelocity());
    pose.mass = b.mass;
    if (b.kind != BodyKind::kRodPair) {
      poses.push_back(pose);
      continue;
    }
    // an equivalent rod stands for the parallelogram's two rods, each at half the spacing
    // from the centre line; the spacing turns with the base
    const Eigen::Vector3d half = 0.5 * (impl_->R_WB() * b.spacing_B);
    const Eigen::Vector3d omega_base = ToEigen(impl_->base->getAngularVelocity());
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;
      BodyPose rod = pose;
      rod.name = b.name + (side == 0 ? "a" : "b");
      rod.p_W = pose.p_W + sign * half;
      rod.v_W = pose.v_W + sign * omega_base.cross(half);
      rod.mass = 0.5 * b.mass;
      poses.push_back(rod);
    }
  }
  const PayloadBody* p = impl_->Attached();
  if (p != nullptr && p->spec.attachment == payloads::Attachment::kCable) {
    const Eigen::Vector3d top = ToEigen(impl_->CableAnchorWorld(*p));
    const Eigen::Vector3d bottom = ToEigen(p->rb->getCenterOfMassPosition());
    BodyPose cable;
    cable.name = "cable";
    cable.p_W = 0.5 * (top + bottom);
    cable.length = (bottom - top).norm();
    const Eigen::Vector3d x = cable.length > 0.0 ? Eigen::Vector3d((bottom - top) / cable.length)
                                                 : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
    cable.q_W = Eigen::Quaterniond(FrameFromX(x, Eigen::Vector3d::UnitY())).normalized();
    poses.push_back(cable);
  }
  return poses;
}

int AerialManipulator::BulletVersion() { return btGetVersion(); }

}  // namespace deltabench::physics
