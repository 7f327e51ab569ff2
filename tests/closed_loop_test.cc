// Closed-loop flights through the whole stack (physics + sensors + controller + rate
// loop + mixer), asserting the figures of validation.md and issue "First flight".

#include <gtest/gtest.h>

#include <cmath>

#include "bench/episode/episode.h"
#include "bench/scenario/scenario.h"
#include "control/controller_factory.h"

namespace deltabench::bench {
namespace {

EpisodeResult Fly(const std::string& config, const std::vector<std::string>& sets) {
  const ScenarioConfig c = LoadScenario(config, sets);
  return RunEpisode(c);
}

class HoverTest : public testing::TestWithParam<std::string> {};

// Every controller closes the loop (validation.md): hover without disturbance (no wind, arm
// still, no payload: a payload is a disturbance to the controllers that do not know it,
// model.md §3; default noisy sensors), started at the hover point; after 8 s of settling
// (the start transient of the hanging arm and the integrators), the base error is < 2 mm RMS
// over the next 6 s and nothing is NaN.
TEST_P(HoverTest, HoldsTheHoverPoint) {
  const EpisodeResult r =
      Fly("configs/vehicle.ini", {"controller.name=" + GetParam(), "payload.mass=0",
                                  "episode.duration=14", "episode.settle_time=8"});
  ASSERT_EQ(StatusName(r.status), "ok") << r.reason;
  for (const auto& [name, value] : MetricList(r.metrics)) {
    EXPECT_TRUE(std::isfinite(value)) << name;
  }
  std::cout << "measured: " << GetParam() << " hover base RMSE " << r.metrics.base_rmse * 1e3
            << " mm, max " << r.metrics.base_max_error * 1e3 << " mm\n";
  EXPECT_LT(r.metrics.base_rmse, 2e-3);
  EXPECT_LT(r.metrics.base_max_error, 5e-3);
  EXPECT_LT(r.metrics.max_tilt, 0.02);
  EXPECT_NEAR(r.metrics.duration, 14.0, 1e-9);  // flew to the end
}

INSTANTIATE_TEST_SUITE_P(EveryController, HoverTest, testing::ValuesIn(control::ControllerNames()),
                         [](const testing::TestParamInfo<std::string>& p) { return p.param; });

// The arm tracks a slow circle (2 cm radius, 1 cm/s) in its workspace while the vehicle
// hovers: the end-effector error, relative to the arm base, stays below 1 mm with the
// encoders' 4096-count resolution.
TEST(ClosedLoopTest, ArmTracksASlowCircle) {
  const EpisodeResult r = Fly("configs/vehicle.ini",
                              {"payload.mass=0.1", "effector_trajectory.type=circle",
                               "effector_trajectory.centre=0,0,-0.12",
                               "effector_trajectory.radius=0.02",
                               "effector_trajectory.speed=0.01", "effector_trajectory.ramp_time=1",
                               "episode.duration=12", "episode.settle_time=3"});
  ASSERT_EQ(StatusName(r.status), "ok") << r.reason;
  std::cout << "measured: arm circle error RMSE " << r.metrics.ee_rmse * 1e3 << " mm, max "
            << r.metrics.ee_max_error * 1e3 << " mm\n";
  EXPECT_LT(r.metrics.ee_rmse, 1e-3);
  EXPECT_LT(r.metrics.ee_max_error, 2e-3);
}

// The arm's motion disturbs the base: with the px4 baseline, moving a 400 g payload at
// 10 cm/s gives a base error clearly larger than moving no payload.
TEST(ClosedLoopTest, ArmMotionDisturbsTheBase) {
  const auto fast = [](const char* payload_mass) {
    return std::vector<std::string>{"controller.name=px4", "effector_trajectory.v_max=0.1",
                                    "episode.duration=15", payload_mass};
  };
  const std::vector<std::string> heavy = fast("payload.mass=0.4");
  const std::vector<std::string> none = fast("payload.mass=0");
  const EpisodeResult h = Fly("configs/hover_arm_payload.ini", heavy);
  const EpisodeResult n = Fly("configs/hover_arm_payload.ini", none);
  ASSERT_EQ(StatusName(h.status), "ok") << h.reason;
  ASSERT_EQ(StatusName(n.status), "ok") << n.reason;
  std::cout << "measured: base RMSE 400 g " << h.metrics.base_rmse * 1e3 << " mm vs 0 g "
            << n.metrics.base_rmse * 1e3 << " mm\n";
  EXPECT_GT(h.metrics.base_rmse, 2.0 * n.metrics.base_rmse);
  EXPECT_GT(h.metrics.base_max_error, 2.0 * n.metrics.base_max_error);
}

}  // namespace
}  // namespace deltabench::bench
