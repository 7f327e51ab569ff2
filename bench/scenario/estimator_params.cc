// Keys of the [estimator] section: the flight computer's state estimator.

#include <cmath>

#include "bench/scenario/param_types.h"
#include "bench/scenario/scenario_params.h"
#include "estimator/estimator_factory.h"
#include "physics/sensors.h"

namespace deltabench::bench {
namespace {

// A number, or "sensors" (NaN): the estimator is told what the sensor configuration says.
template <typename F>
Param SensorModelParam(std::string key, F acc, Range range, std::string unit, std::string help) {
  return NumberOrWordParam(std::move(key), acc, range, "sensors", std::move(unit),
                           std::move(help));
}

}  // namespace

void RegisterEstimatorParams(ParamTable* t) {
  std::vector<std::pair<std::string, std::string>> types;
  for (const std::string& n : SplitList(estimator::kEstimatorTypes)) types.emplace_back(n, n);
  t->Add(ChoiceParam<std::string>(
      "estimator.type", [](auto& c) -> auto& { return c.estimator.type; }, types,
      "the flight computer's state estimate: an error-state EKF fusing the IMU with the delayed "
      "motion capture at its stamp, a complementary filter, or raw (the latest mocap pose and "
      "velocity and the gyro as they arrive: the bench before the estimator)"));
  const auto e = [](auto& c) -> auto& { return c.estimator.config; };
  // the sensor model: by default what the sensor configuration says
  t->Add(SensorModelParam("estimator.accel_noise_density",
                          [e](auto& c) -> auto& { return e(c).accel_noise_density; },
                          Range{0.0, 1.0}, "m/s^2/sqrt(Hz)",
                          "accelerometer white noise the filter assumes (sensors: imu.*)"));
  t->Add(SensorModelParam("estimator.gyro_noise_density",
                          [e](auto& c) -> auto& { return e(c).gyro_noise_density; },
                          Range{0.0, 1.0}, "rad/s/sqrt(Hz)", "gyro white noise the filter assumes"));
  t->Add(SensorModelParam("estimator.accel_bias_random_walk",
                          [e](auto& c) -> auto& { return e(c).accel_bias_random_walk; },
                          Range{0.0, 1.0}, "m/s^3/sqrt(Hz)",
                          "accelerometer bias random walk the filter assumes"));
  t->Add(SensorModelParam("estimator.gyro_bias_random_walk",
                          [e](auto& c) -> auto& { return e(c).gyro_bias_random_walk; },
                          Range{0.0, 1.0}, "rad/s^2/sqrt(Hz)",
                          "gyro bias random walk the filter assumes"));
  t->Add(SensorModelParam("estimator.accel_bias_initial_std",
                          [e](auto& c) -> auto& { return e(c).accel_bias_initial_std; },
                          Range{0.0, 10.0}, "m/s^2", "initial accelerometer bias uncertainty"));
  t->Add(SensorModelParam("estimator.gyro_bias_initial_std",
                          [e](auto& c) -> auto& { return e(c).gyro_bias_initial_std; },
                          Range{0.0, 1.0}, "rad/s", "initial gyro bias uncertainty"));
  t->Add(SensorModelParam("estimator.position_noise_std",
                          [e](auto& c) -> auto& { return e(c).position_noise_std; },
                          Above(0.0, 1.0), "m",
                          "motion-capture position noise the filter assumes (sensors: mocap.*)"));
  t->Add(SensorModelParam("estimator.attitude_noise_std",
                          [e](auto& c) -> auto& { return e(c).attitude_noise_std; },
                          Above(0.0, 1.0), "rad", "motion-capture attitude noise the filter assumes"));
  t->Add(SensorModelParam("estimator.pose_latency",
                          [e](auto& c) -> auto& { return e(c).pose_latency; }, Range{0.0, 1.0},
                          "s", "longest motion-capture latency the filter buffers for (sensors: "
                               "mocap.latency)"));
  // the filters
  t->Add(DoubleParam("estimator.fusion_horizon",
                     [e](auto& c) -> auto& { return e(c).fusion_horizon; }, Above(0.0, 10.0), "s",
                     "how far the delayed filter may lag the newest IMU sample (IMU buffer)"));
  t->Add(DoubleParam("estimator.prediction_period",
                     [e](auto& c) -> auto& { return e(c).prediction_period; }, Above(0.0, 1.0),
                     "s", "longest covariance prediction step of the EKF"));
  t->Add(BoolParam("estimator.fuse_attitude", [e](auto& c) -> auto& { return e(c).fuse_attitude; },
                   "fuse the motion-capture attitude (false: position only)"));
  t->Add(DoubleParam("estimator.initial_position_std",
                     [e](auto& c) -> auto& { return e(c).initial_position_std; }, Above(0.0, 100.0),
                     "m", "position uncertainty at the first pose"));
  t->Add(DoubleParam("estimator.initial_velocity_std",
                     [e](auto& c) -> auto& { return e(c).initial_velocity_std; }, Above(0.0, 100.0),
                     "m/s", "velocity uncertainty at the first pose (velocity starts at 0)"));
  t->Add(DoubleParam("estimator.initial_attitude_std",
                     [e](auto& c) -> auto& { return e(c).initial_attitude_std; }, Above(0.0, 3.2),
                     "rad", "attitude uncertainty at the first pose"));
  t->Add(DoubleParam("estimator.cf_attitude_gain",
                     [e](auto& c) -> auto& { return e(c).cf_attitude_gain; }, Range{0.0, 1e3}, "1/s",
                     "complementary filter: attitude correction toward the pose"));
  t->Add(DoubleParam("estimator.cf_gyro_bias_gain",
                     [e](auto& c) -> auto& { return e(c).cf_gyro_bias_gain; }, Range{0.0, 1e6},
                     "1/s^2", "complementary filter: gyro bias from the attitude error"));
  t->Add(DoubleParam("estimator.cf_position_gain",
                     [e](auto& c) -> auto& { return e(c).cf_position_gain; }, Range{0.0, 1e3}, "1/s",
                     "complementary filter: position correction toward the pose"));
  t->Add(DoubleParam("estimator.cf_velocity_gain",
                     [e](auto& c) -> auto& { return e(c).cf_velocity_gain; }, Range{0.0, 1e6},
                     "1/s^2", "complementary filter: velocity from the position error"));
  t->Add(DoubleParam("estimator.cf_accel_bias_gain",
                     [e](auto& c) -> auto& { return e(c).cf_accel_bias_gain; }, Range{0.0, 1e9},
                     "1/s^3", "complementary filter: accelerometer bias from the position error"));
}

estimator::EstimatorConfig ResolveEstimatorConfig(const ScenarioConfig& config) {
  estimator::EstimatorConfig c = config.estimator.config;
  const physics::SensorConfig s =
      config.sensors.ideal ? physics::Noiseless(config.sensors) : config.sensors;
  const auto from = [&config](double set, double sensors) {
    if (!std::isnan(set)) return set;
    return config.sensors.ideal ? std::max(sensors, kIdealNoiseFloor) : sensors;
  };
  c.accel_noise_density = from(c.accel_noise_density, s.imu.accel_noise_density);
  c.gyro_noise_density = from(c.gyro_noise_density, s.imu.gyro_noise_density);
  c.accel_bias_random_walk = from(c.accel_bias_random_walk, s.imu.accel_bias_random_walk);
  c.gyro_bias_random_walk = from(c.gyro_bias_random_walk, s.imu.gyro_bias_random_walk);
  c.accel_bias_initial_std = from(c.accel_bias_initial_std, s.imu.accel_bias_initial_std);
  c.gyro_bias_initial_std = from(c.gyro_bias_initial_std, s.imu.gyro_bias_initial_std);
  c.position_noise_std = from(c.position_noise_std, s.mocap.position_noise_std);
  c.attitude_noise_std = from(c.attitude_noise_std, s.mocap.attitude_noise_std);
  if (std::isnan(c.pose_latency)) c.pose_latency = s.mocap.latency;
  c.imu_rate_hz = s.imu.rate_hz;
  c.pose_rate_hz = s.mocap.rate_hz;
  c.gravity = config.vehicle.world.gravity;
  return c;
}

}  // namespace deltabench::bench
