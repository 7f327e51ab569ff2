#include "control/mixer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace deltabench::control {
namespace {

TEST(MixerTest, AllocationRoundTripIsExactWhenUnsaturated) {
  const VehicleModel vehicle;
  const Mixer mixer(vehicle);
  int cases = 0;
  for (double thrust : {8.0, 13.56, 19.0}) {
    for (double tx : {-0.3, 0.0, 0.25}) {
      for (double ty : {-0.2, 0.0, 0.3}) {
        for (double tz : {-0.03, 0.0, 0.04}) {
          const Eigen::Vector3d torque(tx, ty, tz);
          const MixerResult r = mixer.Mix(thrust, torque);
          ASSERT_FALSE(r.saturated) << thrust << " " << torque.transpose();
          const Eigen::Vector4d w = mixer.Wrench(r.omega);
          EXPECT_NEAR(w(0), thrust, 1e-9);
          EXPECT_NEAR((w.tail<3>() - torque).norm(), 0.0, 1e-9);
          EXPECT_NEAR(r.thrust, thrust, 1e-9);
          EXPECT_DOUBLE_EQ(r.roll_pitch_scale, 1.0);
          EXPECT_DOUBLE_EQ(r.yaw_scale, 1.0);
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 81);
}

TEST(MixerTest, RotorLayoutSignsFollowTheConvention) {
  const VehicleModel vehicle;
  const Mixer mixer(vehicle);
  // positive roll (about +x_B) speeds up the left rotors 0 and 1
  const MixerResult roll = mixer.Mix(13.0, {0.2, 0.0, 0.0});
  EXPECT_GT(roll.omega(0), roll.omega(3));
  EXPECT_GT(roll.omega(1), roll.omega(2));
  // positive pitch (about +y_B, nose down) speeds up the rear rotors 1 and 2
  const MixerResult pitch = mixer.Mix(13.0, {0.0, 0.2, 0.0});
  EXPECT_GT(pitch.omega(1), pitch.omega(0));
  EXPECT_GT(pitch.omega(2), pitch.omega(3));
  // positive yaw speeds up rotors 0 and 2 (s = +1)
  const MixerResult yaw = mixer.Mix(13.0, {0.0, 0.0, 0.05});
  EXPECT_GT(yaw.omega(0), yaw.omega(1));
  EXPECT_GT(yaw.omega(2), yaw.omega(3));
}

TEST(MixerTest, RollAtHighCollectiveKeepsTorqueAndLowersThrust) {
  const VehicleModel vehicle;
  const Mixer mixer(vehicle);
  const double t_max = vehicle.MaxRotorThrust();  // 6.776 N
  const double d = vehicle.arm_length * std::sqrt(0.5);
  const double thrust = 24.0;
  const double tau_x = 0.8;  // needs ±1.571 N per rotor: 6 + 1.571 > t_max
  const MixerResult r = mixer.Mix(thrust, {tau_x, 0.0, 0.0});
  EXPECT_TRUE(r.saturated);
  EXPECT_TRUE(r.saturation.thrust_upper);
  EXPECT_FALSE(r.saturation.upper[0]);
  EXPECT_NEAR(r.torque.x(), tau_x, 1e-9);
  EXPECT_NEAR(r.torque.y(), 0.0, 1e-9);
  EXPECT_NEAR(r.torque.z(), 0.0, 1e-9);
  // left rotors at the top, collective lowered by exactly the excess
  const double delta = tau_x / (4.0 * d);
  EXPECT_NEAR(r.thrust, 4.0 * (t_max - delta), 1e-9);
  EXPECT_LT(r.thrust, thrust - 3.0);
  EXPECT_NEAR(r.omega(0), vehicle.omega_max, 1e-9);
  EXPECT_NEAR(r.omega(1), vehicle.omega_max, 1e-9);
}

TEST(MixerTest, YawIsSacrificedBeforeRollAndPitch) {
  const VehicleModel vehicle;
  const Mixer mixer(vehicle);
  const Eigen::Vector3d demand(1.0, -0.4, 0.2);
  const MixerResult r = mixer.Mix(13.56, demand);
  EXPECT_TRUE(r.saturated);
  EXPECT_NEAR(r.torque.x(), demand.x(), 1e-9);
  EXPECT_NEAR(r.torque.y(), demand.y(), 1e-9);
  EXPECT_FALSE(r.saturation.upper[0] || r.saturation.lower[0]);
  EXPECT_FALSE(r.saturation.upper[1] || r.saturation.lower[1]);
  EXPECT_TRUE(r.saturation.upper[2]);
  EXPECT_GT(r.torque.z(), 0.0);
  EXPECT_LT(r.torque.z(), 0.5 * demand.z());
  EXPECT_NEAR(r.torque.z(), r.yaw_scale * demand.z(), 1e-9);
  // negative yaw reports the lower direction
  const MixerResult n = mixer.Mix(13.56, {1.0, -0.4, -0.2});
  EXPECT_TRUE(n.saturation.lower[2]);
  EXPECT_FALSE(n.saturation.upper[2]);
}

TEST(MixerTest, RollBeyondAuthorityIsScaledKeepingDirection) {
  const VehicleModel vehicle;
  const Mixer mixer(vehicle);
  const Eigen::Vector3d demand(3.0, 1.5, 0.0);  // more than the 1.725 N m roll authority
  const MixerResult r = mixer.Mix(13.56, demand);
  EXPECT_TRUE(r.saturation.upper[0]);
  EXPECT_TRUE(r.saturation.upper[1]);
  EXPECT_LT(r.roll_pitch_scale, 1.0);
  EXPECT_GT(r.roll_pitch_scale, 0.3);
  EXPECT_NEAR(r.torque.x() / r.torque.y(), 2.0, 1e-9);
}

TEST(MixerTest, AirmodeRaisesCollectiveAtLowThrust) {
  const VehicleModel vehicle;
  const MixerConfig airmode{true};
  const Mixer normal(vehicle);
  const Mixer air(vehicle, airmode);
  const Eigen::Vector3d demand(0.3, 0.0, 0.0);
  const MixerResult a = air.Mix(1.0, demand);
  EXPECT_NEAR(a.torque.x(), 0.3, 1e-9);
  EXPECT_TRUE(a.saturation.thrust_lower);
  EXPECT_GT(a.thrust, 1.0);
  const MixerResult n = normal.Mix(1.0, demand);
  EXPECT_NEAR(n.thrust, 1.0, 1e-9);
  EXPECT_LT(n.torque.x(), 0.3 - 0.1);
  EXPECT_TRUE(n.saturation.upper[0]);
}

TEST(MixerTest, OutputsStayInsideSpeedRange) {
  VehicleModel vehicle;
  vehicle.omega_min = 150.0;
  for (bool airmode : {false, true}) {
    const Mixer mixer(vehicle, MixerConfig{airmode});
    int cases = 0;
    for (double thrust : {-5.0, 0.0, 2.0, 13.56, 26.0, 40.0}) {
      for (double tx : {-4.0, -0.5, 0.0, 0.7, 4.0}) {
        for (double ty : {-4.0, 0.0, 1.2}) {
          for (double tz : {-1.0, 0.0, 0.1, 1.0}) {
            const MixerResult r = mixer.Mix(thrust, {tx, ty, tz});
            ASSERT_TRUE(r.omega.allFinite());
            EXPECT_GE(r.omega.minCoeff(), vehicle.omega_min);
            EXPECT_LE(r.omega.maxCoeff(), vehicle.omega_max);
            const Eigen::Vector4d w = mixer.Wrench(r.omega);
            EXPECT_NEAR(w(0), r.thrust, 1e-9);
            // delivered torques never exceed the demand, nor flip its sign
            for (int a = 0; a < 3; ++a) {
              const double demand = Eigen::Vector3d(tx, ty, tz)(a);
              EXPECT_LE(std::abs(r.torque(a)), std::abs(demand) + 1e-9);
              EXPECT_GE(r.torque(a) * demand, -1e-12);
            }
            ++cases;
          }
        }
      }
    }
    EXPECT_EQ(cases, 360);
  }
}

TEST(MixerTest, RejectsBadVehicle) {
  VehicleModel vehicle;
  vehicle.k_f = 0.0;
  EXPECT_THROW(Mixer{vehicle}, std::invalid_argument);
  vehicle = VehicleModel{};
  vehicle.omega_max = vehicle.omega_min;
  EXPECT_THROW(Mixer{vehicle}, std::invalid_argument);
}

}  // namespace
}  // namespace deltabench::control
