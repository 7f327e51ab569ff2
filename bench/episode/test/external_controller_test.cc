// Controllers commanded from outside the episode (controller.name = external): what the
// step API of the Python module flies on. Episode::ControlInputs shows a control tick's
// inputs exactly as the controller's Update gets them, and a command held for one
// outer-loop period flies the episode a built-in controller flies.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bench/episode/episode.h"
#include "bench/episode/external_controller.h"
#include "bench/episode/metrics.h"
#include "bench/episode/plugin_controller.h"
#include "bench/io/errors.h"
#include "bench/scenario/scenario.h"
#include "control/controller_factory.h"

namespace deltabench::bench {
namespace {

const std::vector<std::string> kSets = {"episode.duration=1.5", "episode.settle_time=0.5",
                                        "payload.mass=0.3", "wind.speed=2",
                                        "wind.turbulence=light"};

// px4 computed outside the episode from ControlInputs, its command held for each period,
// flies bit for bit the episode px4 flies inside it.
TEST(ExternalControllerTest, HeldCommandsFlyTheBuiltInEpisode) {
  std::vector<std::string> sets = kSets;
  sets.push_back("controller.name=px4");
  const ScenarioConfig inside = LoadScenario("configs/hover_arm_payload.ini", sets);
  const EpisodeResult expected = RunEpisode(inside);

  sets.back() = "controller.name=external";
  ScenarioConfig outside = LoadScenario("configs/hover_arm_payload.ini", sets);
  const auto source = std::make_shared<HeldCommandSource>("outside_px4");
  outside.external_controller = source;
  const std::unique_ptr<control::Controller> px4 =
      control::MakeController("px4", ResolveControllerConfig(inside));

  Episode episode(outside, {});
  ASSERT_EQ(episode.control_period(), 10);
  // the episode starts trimmed in its 2 m/s wind: the outside px4 starts at the same trim
  ASSERT_NE(episode.trim_point(), nullptr);
  ASSERT_TRUE(px4->Trim(*episode.trim_point()));
  messages::Observation o;
  messages::Reference r;
  std::int64_t control_ticks = 0;
  while (!episode.done()) {
    const bool control_tick = episode.ControlInputs(&o, &r);
    EXPECT_EQ(control_tick, episode.tick() % 10 == 0);
    if (control_tick) {
      source->held().command = px4->Update(o, r);
      ++control_ticks;
    }
    episode.Step();
    if (control_tick) {  // what Update was given is what ControlInputs showed
      EXPECT_EQ(source->held().observation.t, o.t);
      EXPECT_EQ(source->held().observation.estimate.p_WB, o.estimate.p_WB);
      EXPECT_EQ(source->held().observation.omega_B, o.omega_B);
      EXPECT_EQ(source->held().reference.p_E, r.p_E);
    }
  }
  EXPECT_EQ(control_ticks, 150);
  EXPECT_EQ(source->held().updates, 150);
  const EpisodeResult got = episode.Finish();
  EXPECT_EQ(got.status, EpisodeStatus::kOk);
  for (const auto& [name, value] : MetricList(expected.metrics)) {
    bool found = false;
    for (const auto& [n, v] : MetricList(got.metrics)) {
      if (n == name) {
        EXPECT_EQ(v, value) << name;
        found = true;
      }
    }
    EXPECT_TRUE(found) << name;
  }
  EXPECT_GT(expected.metrics.base_rmse, 0.0);
}

TEST(ExternalControllerTest, ExternalWithoutAControllerIsAnInputError) {
  std::vector<std::string> sets = kSets;
  sets.push_back("controller.name=external");
  const ScenarioConfig c = LoadScenario("configs/hover_arm_payload.ini", sets);
  try {
    CheckEpisode(c, false);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.name = external"), std::string::npos);
  }
}

// A controller that reports its own failure (a Python exception) ends the episode with
// status controller_error and its message; a non-finite command with non_finite.
class Failing : public ExternalControllerSource {
 public:
  explicit Failing(bool nan) : nan_(nan) {}
  [[nodiscard]] std::string name() const override { return "failing"; }
  [[nodiscard]] std::unique_ptr<control::Controller> Make() const override {
    struct C : control::Controller {
      bool nan;
      void Reset() override {}
      messages::Command Update(const messages::Observation& o,
                               const messages::Reference&) override {
        messages::Command cmd;
        cmd.thrust = 15.0;
        if (o.t < 0.2) return cmd;
        if (nan) {
          cmd.thrust = std::nan("");
          return cmd;
        }
        throw ControllerFailure("failing: gave up");
      }
      [[nodiscard]] std::string name() const override { return "failing"; }
    };
    auto c = std::make_unique<C>();
    c->nan = nan_;
    return c;
  }

 private:
  bool nan_;
};

TEST(ExternalControllerTest, ReportedFailuresAndNonFiniteCommandsAreStatuses) {
  std::vector<std::string> sets = kSets;
  sets.push_back("controller.name=external");
  ScenarioConfig c = LoadScenario("configs/hover_arm_payload.ini", sets);
  c.external_controller = std::make_shared<Failing>(false);
  EpisodeResult r = RunEpisode(c);
  EXPECT_EQ(r.status, EpisodeStatus::kControllerError);
  EXPECT_EQ(r.reason, "failing: gave up");
  EXPECT_DOUBLE_EQ(r.metrics.duration, 0.2);
  c.external_controller = std::make_shared<Failing>(true);
  r = RunEpisode(c);
  EXPECT_EQ(r.status, EpisodeStatus::kNonFinite);
  EXPECT_NE(r.reason.find("t = 0.2 s"), std::string::npos);
  EXPECT_EQ(ControllerDisplayName(c), "failing");
}

}  // namespace
}  // namespace deltabench::bench
