#include "bench/episode/metrics.h"

#include <algorithm>
#include <limits>
#include <map>

namespace deltabench::bench {

std::string StatusName(EpisodeStatus status) {
  switch (status) {
    case EpisodeStatus::kOk: return "ok";
    case EpisodeStatus::kNonFinite: return "non_finite";
    case EpisodeStatus::kFlipped: return "flipped";
    case EpisodeStatus::kGroundContact: return "ground_contact";
    case EpisodeStatus::kPositionBound: return "position_bound";
    case EpisodeStatus::kSpeedBound: return "speed_bound";
    case EpisodeStatus::kServoSingularity: return "servo_singularity";
    case EpisodeStatus::kControllerError: return "controller_error";
  }
  return "unknown";
}

std::vector<std::pair<std::string, double>> MetricList(const EpisodeMetrics& m) {
  return {{"base_rmse", m.base_rmse},
          {"base_max_error", m.base_max_error},
          {"ee_rmse", m.ee_rmse},
          {"ee_std", m.ee_std},
          {"ee_max_error", m.ee_max_error},
          {"max_tilt", m.max_tilt},
          {"motor_saturation_time", m.motor_saturation_time},
          {"servo_saturation_time", m.servo_saturation_time},
          {"closure_error_max", m.closure_error_max},
          {"duration", m.duration}};
}

std::string MetricUnit(const std::string& metric) {
  static const std::map<std::string, std::string> units = {
      {"base_rmse", "m"},          {"base_max_error", "m"},
      {"ee_rmse", "m"},            {"ee_std", "m"},
      {"ee_max_error", "m"},       {"max_tilt", "rad"},
      {"motor_saturation_time", "s"}, {"servo_saturation_time", "s"},
      {"closure_error_max", "m"},  {"duration", "s"}};
  const auto it = units.find(metric);
  return it == units.end() ? std::string() : it->second;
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

EpisodeMetrics MetricsRecorder::Finish() const {
  EpisodeMetrics m = m_;
  if (base_err_.count() == 0) {
    // no tick after the settle time: the windowed metrics have no value (not a perfect 0)
    const double none = std::numeric_limits<double>::quiet_NaN();
    m.base_rmse = m.base_max_error = m.ee_rmse = m.ee_std = m.ee_max_error = none;
    m.max_tilt = m.motor_saturation_time = m.servo_saturation_time = none;
    return m;
  }
  m.base_rmse = base_err_.rms();
  m.base_max_error = base_err_.max();
  m.ee_rmse = ee_err_.rms();
  m.ee_std = ee_err_.stddev();
  m.ee_max_error = ee_err_.max();
  return m;
}

}  // namespace deltabench::bench
