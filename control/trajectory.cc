#include "control/trajectory.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>
#include <utility>
#include "common/constants.h"
#include "common/number_text.h"

namespace deltabench::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// first and second in-plane axes for a plane with normal n (any length > 0)
std::pair<Eigen::Vector3d, Eigen::Vector3d> PlaneAxes(const Eigen::Vector3d& normal) {
  const Eigen::Vector3d n = normal.normalized();
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX() - n.x() * n;
  if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitY() - n.y() * n;
  e1.normalize();
  return {e1, n.cross(e1)};
}

void RequirePositive(double value, const char* what, const char* type) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(std::string(type) + ": " + what + " must be > 0 (got " +
                                FormatShort(value) + ")");
  }
}

void CheckPlane(const Eigen::Vector3d& normal, double phase, double ramp_time, const char* type) {
  if (!(normal.allFinite() && normal.norm() > 0.0)) {
    throw std::invalid_argument(std::string(type) + ": normal must be a finite non-zero vector");
  }
  if (!std::isfinite(phase)) throw std::invalid_argument(std::string(type) + ": bad phase");
  if (!(std::isfinite(ramp_time) && ramp_time >= 0.0)) {
    throw std::invalid_argument(std::string(type) + ": ramp_time must be >= 0 (got " +
                                FormatShort(ramp_time) + ")");
  }
}

// a sample of a curve c(theta) moved along by a ramped phase: chain rule up to jerk.
// d[k] is the k-th derivative of c with respect to theta, th[k] of theta w.r.t. time.
TrajectorySample ChainRule(const std::array<Eigen::Vector3d, 4>& d, const std::array<double, 4>& th,
                           double yaw) {
  TrajectorySample s;
  s.p = d[0];
  s.v = d[1] * th[1];
  s.a = d[2] * th[1] * th[1] + d[1] * th[2];
  s.j = d[3] * th[1] * th[1] * th[1] + 3.0 * d[2] * th[1] * th[2] + d[1] * th[3];
  s.yaw = yaw;
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------
Hold::Hold(const Eigen::Vector3d& p, double yaw) {
  if (!p.allFinite() || !std::isfinite(yaw)) {
    throw std::invalid_argument("hold: position and yaw must be finite");
  }
  sample_.p = p;
  sample_.yaw = yaw;
}

TrajectorySample Hold::Sample(double /*t*/) const { return sample_; }

// ---------------------------------------------------------------------------------------
PointToPoint::PointToPoint(std::vector<Eigen::Vector3d> waypoints, double v_max, double a_max,
                           double j_max, double dwell, bool cyclic, double yaw)
    : waypoints_(std::move(waypoints)), dwell_(dwell), cyclic_(cyclic), yaw_(yaw), pass_(0.0) {
  if (waypoints_.empty()) throw std::invalid_argument("waypoints: need at least one waypoint");
  for (std::size_t k = 0; k < waypoints_.size(); ++k) {
    if (!waypoints_[k].allFinite()) {
      throw std::invalid_argument("waypoints: waypoint " + std::to_string(k) + " is not finite");
    }
  }
  RequirePositive(v_max, "v_max", "waypoints");
  RequirePositive(a_max, "a_max", "waypoints");
  if (!(j_max > 0.0)) {
    throw std::invalid_argument("waypoints: j_max must be > 0 (got " + FormatShort(j_max) + ")");
  }
  if (!(std::isfinite(dwell) && dwell >= 0.0)) {
    throw std::invalid_argument("waypoints: dwell must be >= 0 (got " + FormatShort(dwell) + ")");
  }
  if (!std::isfinite(yaw)) throw std::invalid_argument("waypoints: yaw must be finite");

  // one segment per consecutive pair, plus the closing one if cyclic
  const std::size_t n = waypoints_.size();
  const std::size_t count = cyclic_ ? n : n - 1;
  double t = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    Segment s;
    s.start = waypoints_[k];
    s.end = waypoints_[(k + 1) % n];
    const Eigen::Vector3d delta = s.end - s.start;
    s.length = delta.norm();
    s.t0 = t;
    if (s.length > 0.0) {
      s.direction = delta / s.length;
      const double D = s.length;
      // cruise at v_max if the two acceleration phases fit in D
      double ramp = std::max(2.0 * v_max / a_max, std::sqrt(2.0 * kPi * v_max / j_max));
      if (v_max * ramp <= D) {
        s.speed = v_max;
        s.ramp = ramp;
        s.peak_a = std::min(a_max, 2.0 * v_max / ramp);
        s.cruise = (D - v_max * ramp) / v_max;
      } else {
        // no cruise: accelerate then decelerate, as hard as the limits allow
        const double a = std::min({a_max, std::pow(j_max * std::sqrt(2.0 * D) / kPi, 2.0 / 3.0),
                                   2.0 * v_max * v_max / D});
        ramp = std::sqrt(2.0 * D / a);
        s.peak_a = a;
        s.ramp = ramp;
        s.speed = std::min(v_max, 0.5 * a * ramp);
        s.cruise = 0.0;
      }
    } else {
      s.direction = Eigen::Vector3d::Zero();
    }
    t += s.moving() + dwell_;
    segments_.push_back(s);
  }
  pass_ = t;
  if (cyclic_ && !(pass_ > 0.0)) {
    throw std::invalid_argument(
        "waypoints: a cyclic path needs two distinct waypoints or a dwell > 0");
  }
}

double PointToPoint::duration() const { return cyclic_ ? kInf : pass_; }

double PointToPoint::ArrivalTime(std::size_t k) const {
  if (k == 0) return 0.0;
  if (k > segments_.size()) throw std::out_of_range("PointToPoint::ArrivalTime: bad index");
  const Segment& s = segments_[k - 1];
  return s.t0 + s.moving();
}

double PointToPoint::SegmentPeakSpeed(std::size_t k) const {
  if (k == 0 || k > segments_.size()) throw std::out_of_range("PointToPoint: bad segment");
  return segments_[k - 1].speed;
}

double PointToPoint::SegmentPeakAcceleration(std::size_t k) const {
  if (k == 0 || k > segments_.size()) throw std::out_of_range("PointToPoint: bad segment");
  return segments_[k - 1].peak_a;
}

TrajectorySample PointToPoint::SampleSegment(const Segment& s, double tau) const {
  TrajectorySample out;
  out.yaw = yaw_;
  if (tau >= s.moving() || s.length == 0.0) {
    out.p = s.end;  // arrived: the waypoint itself, exactly
    return out;
  }
  // acceleration phase of duration T: a = A sin^2(pi tau / T), from rest
  const double A = s.peak_a;
  const double T = s.ramp;
  const double w = 2.0 * kPi / T;
  auto accel = [&](double u, double* pos, double* vel, double* acc, double* jerk) {
    const double c = std::cos(w * u);
    const double sn = std::sin(w * u);
    *pos = 0.5 * A * (0.5 * u * u + (c - 1.0) / (w * w));
    *vel = 0.5 * A * (u - sn / w);
    *acc = 0.5 * A * (1.0 - c);
    *jerk = 0.5 * A * w * sn;
  };
  double pos = 0.0;
  double vel = 0.0;
  double acc = 0.0;
  double jerk = 0.0;
  if (tau < T) {
    accel(tau, &pos, &vel, &acc, &jerk);
  } else if (tau < T + s.cruise) {
    pos = 0.5 * s.speed * T + s.speed * (tau - T);
    vel = s.speed;
  } else {
    // deceleration mirrors the acceleration in time
    accel(s.moving() - tau, &pos, &vel, &acc, &jerk);
    pos = s.length - pos;
    acc = -acc;
  }
  out.p = s.start + pos * s.direction;
  out.v = vel * s.direction;
  out.a = acc * s.direction;
  out.j = jerk * s.direction;
  return out;
}

TrajectorySample PointToPoint::Sample(double t) const {
  if (!(t > 0.0)) t = 0.0;
  if (segments_.empty()) {
    TrajectorySample out;
    out.p = waypoints_.front();
    out.yaw = yaw_;
    return out;
  }
  if (cyclic_) {
    t = std::fmod(t, pass_);
  } else if (t >= pass_) {
    return SampleSegment(segments_.back(), kInf);
  }
  // the last segment starting at or before t
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double time, const Segment& s) { return time < s.t0; });
  const Segment& s = *std::prev(it);
  return SampleSegment(s, t - s.t0);
}

// ---------------------------------------------------------------------------------------
std::array<double, 4> RampedPhase::Evaluate(double t) const {
  if (!(t > 0.0)) t = 0.0;
  const double T = ramp_time;
  if (t >= T) {
    return {phase + omega * (0.5 * T + (t - T)), omega, 0.0, 0.0};
  }
  // rate = omega * s(u) with the quintic smoothstep s(u) = 10u^3 - 15u^4 + 6u^5
  const double u = t / T;
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double s = u3 * (10.0 - 15.0 * u + 6.0 * u2);
  const double ds = 30.0 * u2 * (1.0 - u) * (1.0 - u);
  const double dds = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
  const double integral = u2 * u2 * (2.5 - 3.0 * u + u2);  // of s over [0, u]
  return {phase + omega * T * integral, omega * s, omega * ds / T, omega * dds / (T * T)};
}

// ---------------------------------------------------------------------------------------
PlanarLoop::PlanarLoop(const Eigen::Vector3d& centre, double yaw, const char* type)
    : centre_(centre), yaw_(yaw) {
  if (!centre.allFinite() || !std::isfinite(yaw)) {
    throw std::invalid_argument(std::string(type) + ": centre and yaw must be finite");
  }
}

void PlanarLoop::SetPlane(const Eigen::Vector3d& normal, double phase, double ramp_time,
                          double omega, const char* type) {
  CheckPlane(normal, phase, ramp_time, type);
  std::tie(e1_, e2_) = PlaneAxes(normal);
  phase_ = RampedPhase{omega, ramp_time, phase};
}

double PlanarLoop::period() const { return 2.0 * kPi / phase_.omega; }

// ---------------------------------------------------------------------------------------
Circle::Circle(const Eigen::Vector3d& centre, double radius, double speed,
               const Eigen::Vector3d& normal, double phase, double ramp_time, double yaw)
    : PlanarLoop(centre, yaw, "circle"), radius_(radius) {
  RequirePositive(radius, "radius", "circle");
  RequirePositive(speed, "speed", "circle");
  SetPlane(normal, phase, ramp_time, speed / radius, "circle");
}

TrajectorySample Circle::Sample(double t) const {
  const std::array<double, 4> th = phase_.Evaluate(t);
  const Eigen::Vector3d u = std::cos(th[0]) * e1_ + std::sin(th[0]) * e2_;
  const Eigen::Vector3d w = -std::sin(th[0]) * e1_ + std::cos(th[0]) * e2_;
  return ChainRule({centre_ + radius_ * u, radius_ * w, -radius_ * u, -radius_ * w}, th, yaw_);
}

// ---------------------------------------------------------------------------------------
FigureEight::FigureEight(const Eigen::Vector3d& centre, double amplitude, double max_speed,
                         double amplitude_y, const Eigen::Vector3d& normal, double phase,
                         double ramp_time, double yaw)
    : PlanarLoop(centre, yaw, "figure8"),
      a_(amplitude),
      b_(amplitude_y > 0.0 ? amplitude_y : amplitude) {
  RequirePositive(amplitude, "amplitude", "figure8");
  if (!(std::isfinite(amplitude_y) && amplitude_y >= 0.0)) {
    throw std::invalid_argument("figure8: amplitude_y must be >= 0 (got " +
                                FormatShort(amplitude_y) + ")");
  }
  RequirePositive(max_speed, "max_speed", "figure8");
  // |dc/dtheta|^2 = A^2 cos^2 theta + B^2 cos^2 2 theta <= A^2 + B^2 (at theta = 0, pi)
  SetPlane(normal, phase, ramp_time, max_speed / std::hypot(a_, b_), "figure8");
}

TrajectorySample FigureEight::Sample(double t) const {
  const std::array<double, 4> th = phase_.Evaluate(t);
  const double s1 = std::sin(th[0]);
  const double c1 = std::cos(th[0]);
  const double s2 = std::sin(2.0 * th[0]);
  const double c2 = std::cos(2.0 * th[0]);
  // c(theta) = A sin(theta) e1 + (B/2) sin(2 theta) e2 and its theta derivatives
  const double hb = 0.5 * b_;
  return ChainRule({centre_ + a_ * s1 * e1_ + hb * s2 * e2_, a_ * c1 * e1_ + 2.0 * hb * c2 * e2_,
                    -a_ * s1 * e1_ - 4.0 * hb * s2 * e2_, -a_ * c1 * e1_ - 8.0 * hb * c2 * e2_},
                   th, yaw_);
}

// ---------------------------------------------------------------------------------------
Delayed::Delayed(std::unique_ptr<Trajectory> inner, double start_time,
                 const Eigen::Vector3d& offset)
    : inner_(std::move(inner)), start_time_(start_time), offset_(offset) {
  if (!inner_) throw std::invalid_argument("delayed: no trajectory");
  if (!(std::isfinite(start_time) && start_time >= 0.0)) {
    throw std::invalid_argument("delayed: start_time must be >= 0 (got " + FormatShort(start_time) +
                                ")");
  }
  if (!offset.allFinite()) throw std::invalid_argument("delayed: offset must be finite");
}

TrajectorySample Delayed::Sample(double t) const {
  TrajectorySample s = inner_->Sample(std::max(t - start_time_, 0.0));
  s.p += offset_;
  return s;
}

double Delayed::duration() const { return start_time_ + inner_->duration(); }

// ---------------------------------------------------------------------------------------
params::SpecList<TrajectoryConfig> TrajectorySpecs(const std::string& section,
                                                   const std::string& what) {
  using T = TrajectoryConfig;
  const std::string s = section + ".";
  return {
      params::Names<T>(s + "type", &T::type, TrajectoryTypes(), what + ": trajectory type"),
      params::Vector3<T>(s + "centre", &T::centre, -1e4, 1e4, "m",
                         what + ": held point (hold) or centre (circle, figure8)"),
      params::Number<T>(s + "yaw", &T::yaw, -M_PI, M_PI, "rad", what + ": constant yaw"),
      params::Number<T>(s + "start_time", &T::start_time, 0.0, 1e6, "s",
                        what + ": time the motion starts"),
      params::Number<T>(s + "radius", &T::radius, 0.0, 1e3, "m",
                        what + ": circle radius / figure-eight half-width"),
      params::Number<T>(s + "radius_y", &T::radius_y, 0.0, 1e3, "m",
                        what + ": figure-eight half-height (0: same as radius)"),
      params::Number<T>(s + "speed", &T::speed, 0.0, 100.0, "m/s",
                        what + ": circle speed / figure-eight peak speed"),
      params::Number<T>(s + "period", &T::period, 0.0, 1e6, "s",
                        what + ": period, instead of speed"),
      params::Vector3<T>(s + "normal", &T::normal, -1.0, 1.0, "",
                         what + ": normal of the circle / figure-eight plane"),
      params::Number<T>(s + "phase", &T::phase, -10.0, 10.0, "rad", what + ": start phase"),
      params::Number<T>(s + "ramp_time", &T::ramp_time, 0.0, 1e3, "s",
                        what + ": speed ramps up from rest over this time"),
      params::PointList<T>(s + "waypoints", &T::waypoints, 0, -1e4, 1e4, "m",
                           what + ": waypoints (first = start)"),
      params::Number<T>(s + "v_max", &T::v_max, 1e-6, 100.0, "m/s",
                        what + ": waypoint speed limit"),
      params::Number<T>(s + "a_max", &T::a_max, 1e-6, 1e3, "m/s^2",
                        what + ": waypoint acceleration limit"),
      params::Number<T>(s + "j_max", &T::j_max, 0.0, 1e5, "m/s^3",
                        what + ": waypoint jerk limit (0: none)"),
      params::Number<T>(s + "dwell", &T::dwell, 0.0, 1e4, "s", what + ": wait at each waypoint"),
      params::Boolean<T>(s + "cyclic", &T::cyclic, what + ": repeat the waypoints forever"),
  };
}

void ValidateTrajectoryConfig(const TrajectoryConfig& c, const std::string& key) {
  const params::SpecList<TrajectoryConfig> specs = TrajectorySpecs(key, key);
  params::Check(c, specs);
  const auto name = [&specs](auto field) { return params::KeyOf(specs, field); };
  const auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  const auto type = [&] { return name(&TrajectoryConfig::type) + " = " + c.type; };
  if (c.type == "circle" || c.type == "figure8") {
    if (!(c.radius > 0.0)) fail(name(&TrajectoryConfig::radius) + " must be > 0 for " + type());
    if (c.speed > 0.0 && c.period > 0.0) {
      fail(name(&TrajectoryConfig::speed) + " and " + name(&TrajectoryConfig::period) +
           " are both set: give one of them");
    }
    if (!(c.speed > 0.0) && !(c.period > 0.0)) {
      fail(name(&TrajectoryConfig::speed) + " or " + name(&TrajectoryConfig::period) +
           " must be > 0 for " + type());
    }
    if (!(c.normal.norm() > 0.0)) fail(name(&TrajectoryConfig::normal) + " must be non-zero");
  } else if (c.type == "waypoints") {
    if (c.waypoints.empty()) {
      fail(name(&TrajectoryConfig::waypoints) + " must hold at least one point for " + type());
    }
    if (c.cyclic && c.dwell == 0.0) {
      bool moves = false;
      for (const Eigen::Vector3d& w : c.waypoints) moves = moves || w != c.waypoints.front();
      if (!moves) {
        fail(name(&TrajectoryConfig::cyclic) + " needs two distinct waypoints or " +
             name(&TrajectoryConfig::dwell) + " > 0");
      }
    }
  }
}

const std::vector<std::string>& TrajectoryTypes() {
  static const std::vector<std::string> types = {"hold", "waypoints", "circle", "figure8"};
  return types;
}

std::unique_ptr<Trajectory> MakeTrajectory(const TrajectoryConfig& c, const std::string& key) {
  ValidateTrajectoryConfig(c, key);
  std::unique_ptr<Trajectory> out;
  if (c.type == "hold") {
    out = std::make_unique<Hold>(c.centre, c.yaw);
  } else if (c.type == "waypoints") {
    out = std::make_unique<PointToPoint>(c.waypoints, c.v_max, c.a_max,
                                         c.j_max > 0.0 ? c.j_max : kInf, c.dwell, c.cyclic, c.yaw);
  } else if (c.type == "circle") {
    const double speed = c.speed > 0.0 ? c.speed : 2.0 * kPi * c.radius / c.period;
    out =
        std::make_unique<Circle>(c.centre, c.radius, speed, c.normal, c.phase, c.ramp_time, c.yaw);
  } else {
    const double b = c.radius_y > 0.0 ? c.radius_y : c.radius;
    const double speed = c.speed > 0.0 ? c.speed : 2.0 * kPi * std::hypot(c.radius, b) / c.period;
    out = std::make_unique<FigureEight>(c.centre, c.radius, speed, c.radius_y, c.normal, c.phase,
                                        c.ramp_time, c.yaw);
  }
  if (c.start_time > 0.0) out = std::make_unique<Delayed>(std::move(out), c.start_time);
  return out;
}

}  // namespace deltabench::control
