// The constraint solvers (world.solver) fly the same episode: every metric of the full
// model's episode (arm, 0.2 kg payload, Dryden wind, sensors, EKF, ndob_hpf) with the
// structured solver against Bullet's dense MLCP, within the solve's rounding.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "bench/episode/episode.h"
#include "bench/scenario/scenario.h"

namespace deltabench::bench {
namespace {

TEST(SolverEpisode, MetricsAgreeWithTheDenseMlcp) {
  const std::vector<std::string> keys = {"episode.duration=4", "controller.name=ndob_hpf",
                                         "wind.speed=3", "wind.turbulence=light",
                                         "wind.turbulence_model=dryden"};
  std::vector<std::string> mlcp = keys;
  mlcp.push_back("world.solver=mlcp");
  const EpisodeResult a = RunEpisode(LoadScenario("configs/hover_arm_payload.ini", keys), {});
  const EpisodeResult b = RunEpisode(LoadScenario("configs/hover_arm_payload.ini", mlcp), {});
  ASSERT_EQ(a.status, EpisodeStatus::kOk);
  ASSERT_EQ(b.status, EpisodeStatus::kOk);
  const auto ma = MetricList(a.metrics);
  const auto mb = MetricList(b.metrics);
  ASSERT_EQ(ma.size(), mb.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < ma.size(); ++i) {
    const double scale = std::max(std::abs(mb[i].second), 1e-12);
    const double rel = std::abs(ma[i].second - mb[i].second) / scale;
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 1e-6) << ma[i].first << ": " << ma[i].second << " vs " << mb[i].second;
  }
  std::cout << "measured: solver_episode_metric_rel_diff_max = " << worst << std::endl;
}

}  // namespace
}  // namespace deltabench::bench
