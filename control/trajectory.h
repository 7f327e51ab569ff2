#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "common/param_spec.h"

namespace deltabench::control {

/// One sample of a reference trajectory: position and its first three time derivatives,
/// all analytic (v = dp/dt, a = dv/dt, j = da/dt hold exactly between samples). The frame
/// is the caller's: the same library serves the base (world W) and the end-effector
/// (arm frame A or world).
struct TrajectorySample {
  Eigen::Vector3d p{Eigen::Vector3d::Zero()};  ///< m
  Eigen::Vector3d v{Eigen::Vector3d::Zero()};  ///< m/s
  Eigen::Vector3d a{Eigen::Vector3d::Zero()};  ///< m/s^2
  Eigen::Vector3d j{Eigen::Vector3d::Zero()};  ///< m/s^3
  double yaw{0.0};                             ///< rad
  double yaw_rate{0.0};                        ///< rad/s
};

/// A reference trajectory: an immutable function of time, safe to share between threads.
/// Times before 0 sample as t = 0.
class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// The sample at time t [s].
  [[nodiscard]] virtual TrajectorySample Sample(double t) const = 0;
  /// Time [s] after which the sample no longer changes; infinity for a trajectory that
  /// never settles (periodic ones).
  [[nodiscard]] virtual double duration() const = 0;
};

/// Constant position and yaw, zero derivatives.
class Hold : public Trajectory {
 public:
  explicit Hold(const Eigen::Vector3d& p, double yaw = 0.0);
  [[nodiscard]] TrajectorySample Sample(double t) const override;
  [[nodiscard]] double duration() const override { return 0.0; }

 private:
  TrajectorySample sample_;
};

/// Rest-to-rest straight-line motion through a list of waypoints [m]: on each segment the
/// speed follows a profile whose acceleration rises and falls as sin^2 (continuous jerk,
/// peak |a| = the acceleration used, |v| <= v_max), with a cruise phase when the segment
/// is long enough. Per segment, the time is minimal within that family under the limits
/// v_max [m/s], a_max [m/s^2] and j_max [m/s^3] (infinity: no jerk limit). The motion
/// stops at every waypoint and waits `dwell` [s] there; after the last waypoint it holds
/// (or, if `cyclic`, returns to the first and repeats forever). Throws
/// std::invalid_argument for fewer than one waypoint, a non-finite waypoint or
/// non-positive limits.
class PointToPoint : public Trajectory {
 public:
  PointToPoint(std::vector<Eigen::Vector3d> waypoints, double v_max, double a_max,
               double j_max = std::numeric_limits<double>::infinity(), double dwell = 0.0,
               bool cyclic = false, double yaw = 0.0);
  [[nodiscard]] TrajectorySample Sample(double t) const override;
  /// Time of arrival at the last waypoint (plus its dwell); infinity if cyclic.
  [[nodiscard]] double duration() const override;
  /// Time [s] at which waypoint k is reached (k = 0 at t = 0), first pass.
  [[nodiscard]] double ArrivalTime(std::size_t k) const;
  /// Peak speed [m/s] and acceleration [m/s^2] actually used on the segment ending at
  /// waypoint k (k >= 1).
  [[nodiscard]] double SegmentPeakSpeed(std::size_t k) const;
  [[nodiscard]] double SegmentPeakAcceleration(std::size_t k) const;

 private:
  struct Segment {
    Eigen::Vector3d start;
    Eigen::Vector3d end;
    Eigen::Vector3d direction;  // unit, zero for a zero-length segment
    double length{0};           // m
    double peak_a{0};           // m/s^2, A of the sin^2 acceleration
    double ramp{0};             // s, duration of each acceleration phase
    double cruise{0};           // s, duration of the constant-speed phase
    double speed{0};            // m/s, cruise speed
    double t0{0};               // s, start time within one pass
    [[nodiscard]] double moving() const { return 2.0 * ramp + cruise; }
  };
  [[nodiscard]] TrajectorySample SampleSegment(const Segment& s, double tau) const;

  std::vector<Eigen::Vector3d> waypoints_;
  std::vector<Segment> segments_;
  double dwell_;
  bool cyclic_;
  double yaw_;
  double pass_;  // s, duration of one pass (including the closing segment if cyclic)
};

/// Smooth ramp of a phase angle theta(t) from rest: the rate theta_dot rises from 0 to
/// omega over ramp_time with the quintic smoothstep (so theta_ddot and theta_dddot are
/// continuous), then stays at omega. theta(0) = phase.
struct RampedPhase {
  double omega{0.0};      ///< rad/s, final rate
  double ramp_time{0.0};  ///< s, 0: start at full rate
  double phase{0.0};      ///< rad, theta at t = 0
  /// theta [rad] and its first three time derivatives at t [s] (t < 0 samples as t = 0).
  [[nodiscard]] std::array<double, 4> Evaluate(double t) const;
};

/// What Circle and FigureEight share: a closed curve about a centre in a plane (axes e1, e2
/// as described at Circle), run by a RampedPhase, at a constant yaw, without end.
class PlanarLoop : public Trajectory {
 public:
  [[nodiscard]] double duration() const override { return std::numeric_limits<double>::infinity(); }
  /// s, one lap (Circle) or one full eight (FigureEight) at full speed.
  [[nodiscard]] double period() const;

 protected:
  /// Keeps centre and yaw; throws std::invalid_argument "TYPE: centre and yaw must be
  /// finite" where they are not.
  PlanarLoop(const Eigen::Vector3d& centre, double yaw, const char* type);
  /// Checks normal, phase and ramp_time (std::invalid_argument naming `type`), then sets the
  /// plane's axes and the phase ramping to omega [rad/s].
  void SetPlane(const Eigen::Vector3d& normal, double phase, double ramp_time, double omega,
                const char* type);

  Eigen::Vector3d centre_;
  Eigen::Vector3d e1_;
  Eigen::Vector3d e2_;
  RampedPhase phase_;
  double yaw_;
};

/// A circle of radius [m] about centre [m] in the plane normal to `normal`, run
/// counter-clockwise about the normal at tangential speed [m/s] after a ramp-in of
/// ramp_time [s] from rest; phase 0 starts on the plane's first axis e1 (the world x axis
/// projected into the plane, or y if x is parallel to the normal; e2 = normal x e1).
/// Throws std::invalid_argument for a non-positive radius or speed, a negative ramp
/// time or a zero normal.
class Circle : public PlanarLoop {
 public:
  Circle(const Eigen::Vector3d& centre, double radius, double speed,
         const Eigen::Vector3d& normal = Eigen::Vector3d::UnitZ(), double phase = 0.0,
         double ramp_time = 0.0, double yaw = 0.0);
  [[nodiscard]] TrajectorySample Sample(double t) const override;

 private:
  double radius_;
};

/// A Gerono lemniscate (figure eight) about centre [m] in the plane normal to `normal`:
/// p = centre + A sin(theta) e1 + (B/2) sin(2 theta) e2 with A = amplitude [m] the
/// half-width along e1 and B = amplitude_y [m] the half-height along e2 (B = A by
/// default; axes as for Circle). theta ramps up from rest over ramp_time [s] to the rate
/// omega = max_speed / sqrt(A^2 + B^2), so the peak speed (at the crossing, theta = 0, pi)
/// equals max_speed [m/s] and is never exceeded. Period 2 pi / omega. Throws
/// std::invalid_argument for non-positive sizes or speed, a negative ramp time or a zero
/// normal.
class FigureEight : public PlanarLoop {
 public:
  FigureEight(const Eigen::Vector3d& centre, double amplitude, double max_speed,
              double amplitude_y = 0.0, const Eigen::Vector3d& normal = Eigen::Vector3d::UnitZ(),
              double phase = 0.0, double ramp_time = 0.0, double yaw = 0.0);
  [[nodiscard]] TrajectorySample Sample(double t) const override;

 private:
  double a_;
  double b_;
};

/// Another trajectory started at start_time [s] and moved by offset [m]: before
/// start_time it samples the inner trajectory at its t = 0.
class Delayed : public Trajectory {
 public:
  Delayed(std::unique_ptr<Trajectory> inner, double start_time,
          const Eigen::Vector3d& offset = Eigen::Vector3d::Zero());
  [[nodiscard]] TrajectorySample Sample(double t) const override;
  [[nodiscard]] double duration() const override;

 private:
  std::unique_ptr<Trajectory> inner_;
  double start_time_;
  Eigen::Vector3d offset_;
};

/// Parameters of a trajectory, as read from a scenario. Fields not used by `type` are
/// ignored.
struct TrajectoryConfig {
  std::string type{"hold"};  ///< "hold" | "waypoints" | "circle" | "figure8"
  /// m; hold: the held position; circle, figure8: the centre
  Eigen::Vector3d centre{Eigen::Vector3d::Zero()};
  double yaw{0.0};         ///< rad, constant yaw of every type
  double start_time{0.0};  ///< s, the motion starts here (holds its t = 0 sample before)

  // circle / figure8
  double radius{0.0};    ///< m, circle radius; figure8: half-width A along e1
  double radius_y{0.0};  ///< m, figure8 half-height B along e2 (0: same as radius)
  double speed{0.0};     ///< m/s, circle: tangential speed; figure8: peak speed
  double period{0.0};    ///< s, alternative to speed (give exactly one of the two)
  Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};  ///< plane normal (any length > 0)
  double phase{0.0};                                 ///< rad, start phase
  double ramp_time{1.0};  ///< s, speed ramps up smoothly from rest over this time

  // waypoints
  std::vector<Eigen::Vector3d> waypoints;  ///< m, the first is the start (at least one)
  double v_max{0.1};                       ///< m/s, speed limit
  double a_max{1.0};                       ///< m/s^2, acceleration limit
  double j_max{0.0};                       ///< m/s^3, jerk limit (0: none)
  double dwell{0.0};                       ///< s, wait at each waypoint reached
  bool cyclic{false};                      ///< return to the first waypoint and repeat forever
};

/// The trajectory types a TrajectoryConfig names: hold, waypoints, circle, figure8.
const std::vector<std::string>& TrajectoryTypes();

/// The keys of a trajectory section (`<section>.type`, `<section>.centre`, ...), each with
/// its unit, range and help (`what` starts each help text): the one place they are declared.
params::SpecList<TrajectoryConfig> TrajectorySpecs(const std::string& section,
                                                   const std::string& what);

/// Throws std::invalid_argument naming the offending keys as `<key>.<field>`: a value outside
/// its key's range (TrajectorySpecs), or fields that do not fit together (a circle without a
/// radius, both or neither of speed and period, no waypoints, ...).
void ValidateTrajectoryConfig(const TrajectoryConfig& config,
                              const std::string& key = "trajectory");

/// The trajectory a config describes (validated first, see ValidateTrajectoryConfig).
[[nodiscard]] std::unique_ptr<Trajectory> MakeTrajectory(const TrajectoryConfig& config,
                                                         const std::string& key = "trajectory");

}  // namespace deltabench::control
