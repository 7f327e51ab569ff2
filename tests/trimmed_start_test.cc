// episode.start = trimmed: a vehicle that has been hovering in its mean wind starts trimmed
// in it, so the wind does not arrive as a step. With ideal sensors every built-in controller
// then holds the start point from the first tick (its integrators and estimates at the trim,
// the vehicle at the trim's attitude and rotor speeds), where a still-air start meets the
// mean wind as a step.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "bench/episode/episode.h"
#include "bench/scenario/scenario.h"
#include "control/controller_factory.h"
#include "physics/aerial_manipulator.h"

namespace deltabench::bench {
namespace {

EpisodeResult Fly(const std::string& controller, const std::string& start) {
  const ScenarioConfig config = LoadScenario(
      "configs/vehicle.ini",
      {"controller.name=" + controller, "wind.speed=3", "wind.turbulence=none",
       "sensors.ideal=true", "episode.duration=4", "episode.settle_time=0",
       "episode.start=" + start});
  return RunEpisode(config, {});
}

// The bound: at a trim the forces balance to the solver's residual (1e-11 N) and every
// controller's first command is the trim's, so what is left is the discretisation (the
// controller at 100 Hz and the inner loop at 500 Hz against the 1 kHz physics, the motor
// lag) acting on a balanced vehicle: well under a millimetre. 1 mm is a hundredth of the
// still-air start's peak, which the same wind makes with any of these controllers.
TEST(TrimmedStartTest, EveryBuiltInHoldsItsStartPointInAMeanWind) {
  for (const std::string& controller : control::ControllerNames()) {
    const EpisodeResult trimmed = Fly(controller, "trimmed");
    const EpisodeResult still = Fly(controller, "still_air");
    std::cout << "measured: " << controller << " in 3 m/s: peak base error "
              << trimmed.metrics.base_max_error * 1e3 << " mm trimmed ("
              << trimmed.start.controller_note << "), "
              << still.metrics.base_max_error * 1e3 << " mm from still air\n";
    ASSERT_EQ(StatusName(trimmed.status), "ok") << trimmed.reason;
    EXPECT_TRUE(trimmed.start.controller_trimmed) << controller;
    EXPECT_TRUE(trimmed.start.estimator_started) << controller;
    EXPECT_LT(trimmed.metrics.base_max_error, 1e-3) << controller;
    EXPECT_GT(still.metrics.base_max_error, 100.0 * 1e-3) << controller;
    EXPECT_FALSE(still.start.controller_trimmed);
  }
}

// In still air without a payload the trim is the level hover at the hover speed: the two
// starts put the vehicle in the same place.
TEST(TrimmedStartTest, InStillAirTheTrimIsTheLevelHover) {
  const ScenarioConfig config =
      LoadScenario("configs/vehicle.ini", {"episode.start=trimmed", "wind.speed=0"});
  const EpisodeStartRecord start = CheckEpisode(config, false);
  const Eigen::Vector3d z_B = start.trim.q_WB * Eigen::Vector3d::UnitZ();
  std::cout << "measured: still-air trim tilt " << std::acos(z_B.z()) << " rad, rotor speeds "
            << start.trim.motor_omega.transpose() << " rad/s\n";
  EXPECT_LT(std::acos(std::min(1.0, z_B.z())), 1e-9);
  const physics::AerialManipulator sim(config.vehicle, nullptr);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(start.trim.motor_omega(i), sim.HoverOmega(), 1e-6 * sim.HoverOmega());
  }
}

// A mean wind the vehicle cannot hover in is an input error at load, naming the key.
TEST(TrimmedStartTest, AWindWithoutATrimIsAnInputError) {
  const ScenarioConfig config = LoadScenario(
      "configs/vehicle.ini", {"wind.speed=60", "wind.turbulence=none", "episode.start=trimmed"});
  try {
    (void)CheckEpisode(config, false);
    FAIL() << "expected an InputError";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("episode.start"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace deltabench::bench
