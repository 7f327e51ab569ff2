#include "estimator/estimator_config.h"

#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimator/estimator_factory.h"

namespace deltabench::estimator {
namespace {

std::string ErrorOf(const EstimatorConfig& config) {
  try {
    Validate(config);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(EstimatorConfigTest, DefaultsAreValid) {
  EXPECT_NO_THROW(Validate(EstimatorConfig()));
  for (const char* type : {"ekf", "complementary", "raw"}) {
    const auto estimator = MakeStateEstimator(type, EstimatorConfig());
    ASSERT_NE(estimator, nullptr);
    EXPECT_EQ(estimator->name(), type);
    EXPECT_FALSE(estimator->Estimate().valid);
  }
}

struct BadCase {
  const char* key;  // the field the message must start with
  std::function<void(EstimatorConfig*)> change;
};

TEST(EstimatorConfigTest, BadValuesNameTheirField) {
  const std::vector<BadCase> cases = {
      {"estimator.accel_noise_density", [](auto* c) { c->accel_noise_density = -0.001; }},
      {"estimator.gyro_noise_density", [](auto* c) { c->gyro_noise_density = -1e-4; }},
      {"estimator.accel_bias_random_walk", [](auto* c) { c->accel_bias_random_walk = -1.0; }},
      {"estimator.gyro_bias_random_walk", [](auto* c) { c->gyro_bias_random_walk = NAN; }},
      {"estimator.position_noise_std", [](auto* c) { c->position_noise_std = 0.0; }},
      {"estimator.attitude_noise_std", [](auto* c) { c->attitude_noise_std = -0.002; }},
      {"estimator.imu_rate_hz", [](auto* c) { c->imu_rate_hz = 0.0; }},
      {"estimator.imu_rate_hz", [](auto* c) { c->imu_rate_hz = -400.0; }},
      {"estimator.pose_rate_hz", [](auto* c) { c->pose_rate_hz = 0.0; }},
      {"estimator.pose_rate_hz", [](auto* c) { c->pose_rate_hz = INFINITY; }},
      {"estimator.pose_latency", [](auto* c) { c->pose_latency = -0.01; }},
      {"estimator.gravity", [](auto* c) { c->gravity = -9.81; }},
      {"estimator.fusion_horizon", [](auto* c) { c->fusion_horizon = 0.0; }},
      {"estimator.prediction_period", [](auto* c) { c->prediction_period = -0.01; }},
      {"estimator.initial_velocity_std", [](auto* c) { c->initial_velocity_std = 0.0; }},
      {"estimator.accel_bias_initial_std", [](auto* c) { c->accel_bias_initial_std = -1.0; }},
      // latency (plus a pose period and an IMU period) beyond the horizon
      {"estimator.pose_latency", [](auto* c) { c->pose_latency = 0.095; }},
      {"estimator.pose_latency",
       [](auto* c) {
         c->pose_latency = 0.05;
         c->fusion_horizon = 0.05;
       }},
      // a slow mocap stretches what the horizon must cover
      {"estimator.pose_latency", [](auto* c) { c->pose_rate_hz = 10.0; }},
      // a horizon the buffer cannot hold
      {"estimator.fusion_horizon",
       [](auto* c) {
         c->fusion_horizon = 30.0;
         c->imu_rate_hz = 1000.0;
       }},
      {"estimator.cf_position_gain", [](auto* c) { c->cf_position_gain = 150.0; }},
      {"estimator.cf_velocity_gain", [](auto* c) { c->cf_velocity_gain = 2e4; }},
      {"estimator.cf_attitude_gain", [](auto* c) { c->cf_attitude_gain = -1.0; }},
      {"estimator.cf_gyro_bias_gain", [](auto* c) { c->cf_gyro_bias_gain = 1e5; }},
  };
  for (const BadCase& bad : cases) {
    EstimatorConfig config;
    bad.change(&config);
    const std::string message = ErrorOf(config);
    // a key's message names the key; the fields no key sets (rates, gravity) are named as
    // the struct's
    const std::string field = std::string(bad.key).substr(std::string("estimator.").size());
    EXPECT_TRUE(message.find(bad.key) != std::string::npos ||
                message.rfind("EstimatorConfig: " + field + " = ", 0) == 0)
        << "expected a message naming " << bad.key << ", got '" << message << "'";
    // the factory and the constructors check as well
    EXPECT_THROW(MakeStateEstimator("ekf", config), std::invalid_argument) << bad.key;
    EXPECT_THROW(MakeStateEstimator("raw", config), std::invalid_argument) << bad.key;
  }
  EstimatorConfig config;
  config.pose_latency = 0.095;
  std::cout << "example: " << ErrorOf(config) << "\n";
  EXPECT_NE(ErrorOf(config).find("estimator.fusion_horizon = 0.1"), std::string::npos);
}

TEST(EstimatorConfigTest, LatencyThatFitsIsAccepted) {
  EstimatorConfig config;
  config.pose_latency = 0.05;  // 0.05 + 0.01 + 0.0025 <= 0.1
  EXPECT_NO_THROW(Validate(config));
  config.pose_latency = 0.0875;  // exactly at the bound
  EXPECT_NO_THROW(Validate(config));
}

TEST(EstimatorConfigTest, UnknownTypeNamesTheKey) {
  try {
    (void)MakeStateEstimator("kalman", EstimatorConfig());
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("estimator.type: 'kalman'", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace deltabench::estimator
