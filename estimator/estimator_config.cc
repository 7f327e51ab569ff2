#include "estimator/estimator_config.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

namespace deltabench::estimator {
namespace {

// the shortest of 15 or 17 significant digits that reads back as the same double
std::string Num(double value) {
  for (const int digits : {15, 17}) {
    std::ostringstream out;
    out.precision(digits);
    out << value;
    if (digits == 17 || std::strtod(out.str().c_str(), nullptr) == value) {
      return out.str();
    }
  }
  return "";
}

[[noreturn]] void Fail(const std::string& field, const std::string& what) {
  throw std::invalid_argument("estimator." + field + ": " + what);
}

void CheckFinite(double value, const char* field, const char* unit) {
  if (!std::isfinite(value)) {
    Fail(field, Num(value) + " " + unit + " must be finite");
  }
}

void CheckNonNegative(double value, const char* field, const char* unit) {
  CheckFinite(value, field, unit);
  if (value < 0.0) {
    Fail(field, Num(value) + " " + unit + " must be >= 0");
  }
}

void CheckPositive(double value, const char* field, const char* unit) {
  CheckFinite(value, field, unit);
  if (value <= 0.0) {
    Fail(field, Num(value) + " " + unit + " must be > 0");
  }
}

// gain * period^order must stay <= 1: a larger correction overshoots within one pose period
void CheckGainPerPeriod(double gain, int order, const char* field, const char* unit,
                        double pose_period) {
  CheckNonNegative(gain, field, unit);
  const double per_period = gain * std::pow(pose_period, order);
  if (per_period > 1.0) {
    Fail(field, Num(gain) + " " + unit + " times the pose period " + Num(pose_period) +
                    " s (1 / pose_rate_hz)" +
                    (order == 2   ? " squared"
                     : order == 3 ? " cubed"
                                  : "") +
                    " is " + Num(per_period) + ", must be <= 1 (the correction would overshoot)");
  }
}

}  // namespace

void Validate(const EstimatorConfig& c) {
  CheckPositive(c.imu_rate_hz, "imu_rate_hz", "Hz");
  CheckPositive(c.pose_rate_hz, "pose_rate_hz", "Hz");
  CheckNonNegative(c.pose_latency, "pose_latency", "s");
  CheckNonNegative(c.gravity, "gravity", "m/s^2");
  CheckNonNegative(c.accel_noise_density, "accel_noise_density", "m/s^2/sqrt(Hz)");
  CheckNonNegative(c.gyro_noise_density, "gyro_noise_density", "rad/s/sqrt(Hz)");
  CheckNonNegative(c.accel_bias_random_walk, "accel_bias_random_walk", "m/s^3/sqrt(Hz)");
  CheckNonNegative(c.gyro_bias_random_walk, "gyro_bias_random_walk", "rad/s^2/sqrt(Hz)");
  // a zero measurement noise would make the innovation covariance singular
  CheckPositive(c.position_noise_std, "position_noise_std", "m");
  CheckPositive(c.attitude_noise_std, "attitude_noise_std", "rad");

  CheckPositive(c.fusion_horizon, "fusion_horizon", "s");
  CheckPositive(c.prediction_period, "prediction_period", "s");
  CheckPositive(c.initial_position_std, "initial_position_std", "m");
  CheckPositive(c.initial_velocity_std, "initial_velocity_std", "m/s");
  CheckPositive(c.initial_attitude_std, "initial_attitude_std", "rad");
  CheckNonNegative(c.accel_bias_initial_std, "accel_bias_initial_std", "m/s^2");
  CheckNonNegative(c.gyro_bias_initial_std, "gyro_bias_initial_std", "rad/s");

  // the IMU buffer must cover the latency plus one pose interval (or one prediction step),
  // plus one IMU period, or poses would arrive after the delayed filter passed their stamp
  const double pose_period = 1.0 / c.pose_rate_hz;
  const double needed =
      c.pose_latency + std::max(pose_period, c.prediction_period) + 1.0 / c.imu_rate_hz;
  if (needed > c.fusion_horizon * (1.0 + 1e-9)) {
    Fail("pose_latency", Num(c.pose_latency) + " s does not fit in the fusion horizon: " +
                             "pose_latency + max(1 / pose_rate_hz, prediction_period) + " +
                             "1 / imu_rate_hz = " + Num(needed) +
                             " s must be <= estimator.fusion_horizon = " + Num(c.fusion_horizon) +
                             " s");
  }
  const double samples = c.fusion_horizon * c.imu_rate_hz;
  if (samples > kMaxHorizonSamples) {
    Fail("fusion_horizon",
         Num(c.fusion_horizon) + " s at estimator.imu_rate_hz = " + Num(c.imu_rate_hz) + " Hz is " +
             Num(samples) + " IMU samples, must be <= " + Num(kMaxHorizonSamples));
  }

  CheckGainPerPeriod(c.cf_attitude_gain, 1, "cf_attitude_gain", "1/s", pose_period);
  CheckGainPerPeriod(c.cf_gyro_bias_gain, 2, "cf_gyro_bias_gain", "1/s^2", pose_period);
  CheckGainPerPeriod(c.cf_position_gain, 1, "cf_position_gain", "1/s", pose_period);
  CheckGainPerPeriod(c.cf_velocity_gain, 2, "cf_velocity_gain", "1/s^2", pose_period);
  CheckGainPerPeriod(c.cf_accel_bias_gain, 3, "cf_accel_bias_gain", "1/s^3", pose_period);
}

}  // namespace deltabench::estimator
