#include "estimator/estimator_config.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/number_text.h"

namespace deltabench::estimator {
namespace {

using E = EstimatorConfig;
using params::Above;
using params::Range;

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument(what); }

template <typename F>
std::string Key(const F& field) {
  for (const auto* specs : {&SensorModelSpecs(), &FilterSpecs()}) {
    for (const params::Spec<E>& s : *specs) {
      if (s.offset == params::OffsetOf<E>(field)) return s.key;
    }
  }
  throw std::logic_error("a field without a key");
}

// the fields no key sets (the bench takes them from the sensors and the world)
void CheckDerived(double value, const char* field, const char* unit) {
  if (!(std::isfinite(value) && value > 0.0)) {
    Fail("EstimatorConfig: " + std::string(field) + " = " + FormatDouble(value) + " " + unit +
         " must be positive and finite");
  }
}

// gain * period^order must stay <= 1: a larger correction overshoots within one pose period
void CheckGainPerPeriod(double gain, int order, double E::*field, const char* unit,
                        double pose_period) {
  const double per_period = gain * std::pow(pose_period, order);
  if (per_period > 1.0) {
    Fail(Key(field) + " = " + FormatDouble(gain) + " " + unit + " times the pose period " +
         FormatDouble(pose_period) + " s (1 / pose_rate_hz)" +
         (order == 2   ? " squared"
          : order == 3 ? " cubed"
                       : "") +
         " is " + FormatDouble(per_period) + ", must be <= 1 (the correction would overshoot)");
  }
}

}  // namespace

const params::SpecList<EstimatorConfig>& SensorModelSpecs() {
  static const params::SpecList<E> specs{
      params::Number<E>("estimator.accel_noise_density", &E::accel_noise_density,
                        Range{0.0, 1.0}, "m/s^2/sqrt(Hz)",
                        "accelerometer white noise the filter assumes (sensors: imu.*)"),
      params::Number<E>("estimator.gyro_noise_density", &E::gyro_noise_density, Range{0.0, 1.0},
                        "rad/s/sqrt(Hz)", "gyro white noise the filter assumes"),
      params::Number<E>("estimator.accel_bias_random_walk", &E::accel_bias_random_walk,
                        Range{0.0, 1.0}, "m/s^3/sqrt(Hz)",
                        "accelerometer bias random walk the filter assumes"),
      params::Number<E>("estimator.gyro_bias_random_walk", &E::gyro_bias_random_walk,
                        Range{0.0, 1.0}, "rad/s^2/sqrt(Hz)",
                        "gyro bias random walk the filter assumes"),
      params::Number<E>("estimator.accel_bias_initial_std", &E::accel_bias_initial_std,
                        Range{0.0, 10.0}, "m/s^2", "initial accelerometer bias uncertainty"),
      params::Number<E>("estimator.gyro_bias_initial_std", &E::gyro_bias_initial_std,
                        Range{0.0, 1.0}, "rad/s", "initial gyro bias uncertainty"),
      // a zero measurement noise would make the innovation covariance singular
      params::Number<E>("estimator.position_noise_std", &E::position_noise_std, Above(0.0, 1.0),
                        "m", "motion-capture position noise the filter assumes (sensors: mocap.*)"),
      params::Number<E>("estimator.attitude_noise_std", &E::attitude_noise_std, Above(0.0, 1.0),
                        "rad", "motion-capture attitude noise the filter assumes"),
      params::Number<E>("estimator.pose_latency", &E::pose_latency, Range{0.0, 1.0}, "s",
                        "longest motion-capture latency the filter buffers for (sensors: "
                        "mocap.latency)"),
  };
  return specs;
}

const params::SpecList<EstimatorConfig>& FilterSpecs() {
  static const params::SpecList<E> specs{
      params::Number<E>("estimator.fusion_horizon", &E::fusion_horizon, Above(0.0, 10.0), "s",
                        "how far the delayed filter may lag the newest IMU sample (IMU buffer)"),
      params::Number<E>("estimator.prediction_period", &E::prediction_period, Above(0.0, 1.0),
                        "s", "longest covariance prediction step of the EKF"),
      params::Boolean<E>("estimator.fuse_attitude", &E::fuse_attitude,
                         "fuse the motion-capture attitude (false: position only)"),
      params::Number<E>("estimator.initial_position_std", &E::initial_position_std,
                        Above(0.0, 100.0), "m", "position uncertainty at the first pose"),
      params::Number<E>("estimator.initial_velocity_std", &E::initial_velocity_std,
                        Above(0.0, 100.0), "m/s",
                        "velocity uncertainty at the first pose (velocity starts at 0)"),
      params::Number<E>("estimator.initial_attitude_std", &E::initial_attitude_std,
                        Above(0.0, 3.2), "rad", "attitude uncertainty at the first pose"),
      params::Number<E>("estimator.cf_attitude_gain", &E::cf_attitude_gain, Range{0.0, 1e3},
                        "1/s", "complementary filter: attitude correction toward the pose"),
      params::Number<E>("estimator.cf_gyro_bias_gain", &E::cf_gyro_bias_gain, Range{0.0, 1e6},
                        "1/s^2", "complementary filter: gyro bias from the attitude error"),
      params::Number<E>("estimator.cf_position_gain", &E::cf_position_gain, Range{0.0, 1e3},
                        "1/s", "complementary filter: position correction toward the pose"),
      params::Number<E>("estimator.cf_velocity_gain", &E::cf_velocity_gain, Range{0.0, 1e6},
                        "1/s^2", "complementary filter: velocity from the position error"),
      params::Number<E>("estimator.cf_accel_bias_gain", &E::cf_accel_bias_gain, Range{0.0, 1e9},
                        "1/s^3", "complementary filter: accelerometer bias from the position error"),
  };
  return specs;
}

void Validate(const EstimatorConfig& c) {
  params::Check(c, SensorModelSpecs());
  params::Check(c, FilterSpecs());
  CheckDerived(c.imu_rate_hz, "imu_rate_hz", "Hz");
  CheckDerived(c.pose_rate_hz, "pose_rate_hz", "Hz");
  if (!(std::isfinite(c.gravity) && c.gravity >= 0.0)) {
    Fail("EstimatorConfig: gravity = " + FormatDouble(c.gravity) + " m/s^2 must be finite and >= 0");
  }

  // the IMU buffer must cover the latency plus one pose interval (or one prediction step),
  // plus one IMU period, or poses would arrive after the delayed filter passed their stamp
  const double pose_period = 1.0 / c.pose_rate_hz;
  const double needed =
      c.pose_latency + std::max(pose_period, c.prediction_period) + 1.0 / c.imu_rate_hz;
  if (needed > c.fusion_horizon * (1.0 + 1e-9)) {
    Fail(Key(&E::pose_latency) + " = " + FormatDouble(c.pose_latency) +
         " s does not fit in the fusion horizon: pose_latency + max(1 / pose_rate_hz, " +
         "prediction_period) + 1 / imu_rate_hz = " + FormatDouble(needed) + " s must be <= " +
         Key(&E::fusion_horizon) + " = " + FormatDouble(c.fusion_horizon) + " s");
  }
  const double samples = c.fusion_horizon * c.imu_rate_hz;
  if (samples > kMaxHorizonSamples) {
    Fail(Key(&E::fusion_horizon) + " = " + FormatDouble(c.fusion_horizon) + " s at an IMU rate of " +
         FormatDouble(c.imu_rate_hz) + " Hz is " + FormatDouble(samples) +
         " IMU samples, must be <= " + FormatDouble(kMaxHorizonSamples));
  }

  CheckGainPerPeriod(c.cf_attitude_gain, 1, &E::cf_attitude_gain, "1/s", pose_period);
  CheckGainPerPeriod(c.cf_gyro_bias_gain, 2, &E::cf_gyro_bias_gain, "1/s^2", pose_period);
  CheckGainPerPeriod(c.cf_position_gain, 1, &E::cf_position_gain, "1/s", pose_period);
  CheckGainPerPeriod(c.cf_velocity_gain, 2, &E::cf_velocity_gain, "1/s^2", pose_period);
  CheckGainPerPeriod(c.cf_accel_bias_gain, 3, &E::cf_accel_bias_gain, "1/s^3", pose_period);
}

}  // namespace deltabench::estimator
