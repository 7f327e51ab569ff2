#include "bench/episode/metrics.h"

#include "common/enum_names.h"

#include <algorithm>
#include <limits>

namespace deltabench::bench {

constexpr EnumNames<EpisodeStatus, 8> kStatuses{{
    {EpisodeStatus::kOk, "ok"},
    {EpisodeStatus::kNonFinite, "non_finite"},
    {EpisodeStatus::kFlipped, "flipped"},
    {EpisodeStatus::kGroundContact, "ground_contact"},
    {EpisodeStatus::kPositionBound, "position_bound"},
    {EpisodeStatus::kSpeedBound, "speed_bound"},
    {EpisodeStatus::kServoSingularity, "servo_singularity"},
    {EpisodeStatus::kControllerError, "controller_error"}}};

std::string StatusName(EpisodeStatus status) { return NameOf(kStatuses, status); }

namespace {

// every metric once: its name in the output files, its unit and what it is
struct MetricInfo {
  const char* name;
  const char* unit;
  const char* label;
  double EpisodeMetrics::*value;
};

constexpr MetricInfo kMetrics[] = {
    {"base_rmse", "m", "base position RMSE", &EpisodeMetrics::base_rmse},
    {"base_max_error", "m", "base max position error", &EpisodeMetrics::base_max_error},
    {"ee_rmse", "m", "end-effector RMSE (world)", &EpisodeMetrics::ee_rmse},
    {"ee_std", "m", "end-effector error std (world)", &EpisodeMetrics::ee_std},
    {"ee_max_error", "m", "end-effector max error (world)", &EpisodeMetrics::ee_max_error},
    {"max_tilt", "rad", "max tilt", &EpisodeMetrics::max_tilt},
    {"motor_saturation_time", "s", "motor saturation time", &EpisodeMetrics::motor_saturation_time},
    {"servo_saturation_time", "s", "servo saturation time", &EpisodeMetrics::servo_saturation_time},
    {"closure_error_max", "m", "max loop-closure error", &EpisodeMetrics::closure_error_max},
    {"estimate_position_rmse", "m", "estimated position RMSE",
     &EpisodeMetrics::estimate_position_rmse},
    {"estimate_velocity_rmse", "m/s", "estimated velocity RMSE",
     &EpisodeMetrics::estimate_velocity_rmse},
    {"estimate_attitude_rmse", "rad", "estimated attitude RMSE",
     &EpisodeMetrics::estimate_attitude_rmse},
    {"duration", "s", "flown duration", &EpisodeMetrics::duration},
};

const MetricInfo* Find(const std::string& metric) {
  for (const MetricInfo& m : kMetrics) {
    if (metric == m.name) return &m;
  }
  return nullptr;
}

}  // namespace

std::vector<std::pair<std::string, double>> MetricList(const EpisodeMetrics& metrics) {
  std::vector<std::pair<std::string, double>> out;
  for (const MetricInfo& m : kMetrics) out.emplace_back(m.name, metrics.*m.value);
  return out;
}

std::string MetricUnit(const std::string& metric) {
  const MetricInfo* m = Find(metric);
  return m == nullptr ? std::string() : m->unit;
}

std::string MetricLabel(const std::string& metric) {
  const MetricInfo* m = Find(metric);
  return m == nullptr ? metric : m->label;
}

MetricsRecorder::MetricsRecorder(double settle_time, double dt, double servo_limit, bool arm)
    : settle_time_(settle_time), dt_(dt), servo_limit_(servo_limit), arm_(arm) {}

void MetricsRecorder::Add(const MetricSample& s) {
  if (Counts(s.t)) {
    base_err_.Add(s.base_error.norm());
    if (arm_) ee_err_.Add(s.ee_error.norm());
    m_.max_tilt = std::max(m_.max_tilt, s.tilt);
    if (s.motor_saturated) m_.motor_saturation_time += dt_;
    if (arm_ && s.servo_command_max >= servo_limit_ * (1.0 - 1e-9)) {
      m_.servo_saturation_time += dt_;
    }
  }
  m_.closure_error_max = std::max(m_.closure_error_max, s.closure_error);
  m_.duration = s.t;
}

void MetricsRecorder::AddEstimate(double t, const Eigen::Vector3d& position_error,
                                  const Eigen::Vector3d& velocity_error, double attitude_error) {
  if (!Counts(t)) return;
  est_p_err_.Add(position_error.norm());
  est_v_err_.Add(velocity_error.norm());
  est_att_err_.Add(attitude_error);
}

EpisodeMetrics MetricsRecorder::Finish() const {
  EpisodeMetrics m = m_;
  if (base_err_.count() == 0) {
    // no tick after the settle time: the windowed metrics have no value (not a perfect 0)
    const double none = std::numeric_limits<double>::quiet_NaN();
    m.base_rmse = m.base_max_error = m.ee_rmse = m.ee_std = m.ee_max_error = none;
    m.max_tilt = m.motor_saturation_time = m.servo_saturation_time = none;
    m.estimate_position_rmse = m.estimate_velocity_rmse = m.estimate_attitude_rmse = none;
    return m;
  }
  m.base_rmse = base_err_.rms();
  m.base_max_error = base_err_.max();
  m.ee_rmse = ee_err_.rms();
  m.ee_std = ee_err_.stddev();
  m.ee_max_error = ee_err_.max();
  m.estimate_position_rmse = est_p_err_.rms();
  m.estimate_velocity_rmse = est_v_err_.rms();
  m.estimate_attitude_rmse = est_att_err_.rms();
  return m;
}

}  // namespace deltabench::bench
