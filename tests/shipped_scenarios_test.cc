// No built-in controller diverges in a shipped scenario: every controller flies every
// configs/*.ini (as shipped, its own duration, wind and payload) on three seeds, ends without
// a failure and keeps its tilt bounded. The bound is a property of the task, not a measured
// figure: none of the shipped scenarios asks for more than a few degrees of steady tilt (the
// 1.5 m/s figure-eight in gusty wind the most: up to 17° at its turns), so a base past 30° is a controller that
// has lost the vehicle; the measured maximum is printed beside it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "bench/episode/episode.h"
#include "bench/scenario/scenario.h"
#include "control/controller_factory.h"

namespace deltabench::bench {
namespace {

constexpr double kTiltBoundDeg = 30.0;
constexpr int kSeeds = 3;

std::vector<std::string> ShippedScenarios() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator("configs")) {
    if (entry.path().extension() == ".ini") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

class ShippedScenarioTest : public testing::TestWithParam<std::string> {};

TEST_P(ShippedScenarioTest, EveryBuiltInControllerFliesItWithBoundedTilt) {
  const std::string& file = GetParam();
  for (const std::string& controller : control::ControllerNames()) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const ScenarioConfig config = LoadScenario(
          file, {"controller.name=" + controller, "episode.seed=" + std::to_string(seed)});
      const EpisodeResult r = RunEpisode(config, {});
      const double tilt_deg = r.metrics.max_tilt * 180.0 / M_PI;
      std::cout << "measured: " << file << " " << controller << " seed " << seed << ": "
                << StatusName(r.status) << ", max tilt " << tilt_deg << " deg, base RMSE "
                << r.metrics.base_rmse * 1e3 << " mm over " << r.metrics.duration << " s\n";
      EXPECT_EQ(StatusName(r.status), "ok") << file << " " << controller << " seed " << seed
                                            << ": " << r.reason;
      EXPECT_LT(tilt_deg, kTiltBoundDeg) << file << " " << controller << " seed " << seed;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Configs, ShippedScenarioTest, testing::ValuesIn(ShippedScenarios()),
                         [](const testing::TestParamInfo<std::string>& p) {
                           std::string name = std::filesystem::path(p.param).stem().string();
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace deltabench::bench
