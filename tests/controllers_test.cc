// Every controller under test (each name of control::ControllerNames(), so a new built-in
// is tested without editing this file, and the example plug-in) against the same contract:
// finite commands, Reset restores the state bit for bit, independent instances, same seed
// same bytes in closed loop, and recovery from an offset. Then the NDOB's force estimate and
// its closed-loop effect, and the reference study's ordering on the
// hover-with-moving-payload scenario. (Hover holding, validation.md's "controllers close the
// loop", is tests/closed_loop_test.cc's HoverTest over the same names.)

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bench/episode/episode.h"
#include "bench/episode/plugin_controller.h"
#include "bench/scenario/scenario.h"
#include "control/controller_factory.h"
#include "control/reference_controller.h"
#include "control/test/raw_estimate.h"
#include "control/test/recorded_inputs.h"
#include "tests/test_support.h"

namespace deltabench::bench {
namespace {

// The example plug-in (examples/controller_plugin) under its dbc_name()
const char* const kPlugin = "example_pd";

// every controller the factory builds, in its order, then the example plug-in
std::vector<std::string> EveryController() {
  std::vector<std::string> names = control::ControllerNames();
  names.emplace_back(kPlugin);
  return names;
}

std::vector<std::string> ControllerSets(const std::string& name) {
  if (name == kPlugin) {
    return {std::string("controller.plugin=") + DELTABENCH_EXAMPLE_PLUGIN,
            "controller.name=plugin"};
  }
  return {"controller.name=" + name};
}

ScenarioConfig Scenario(const std::string& name, std::vector<std::string> sets = {}) {
  std::vector<std::string> all = ControllerSets(name);
  all.insert(all.end(), sets.begin(), sets.end());
  return LoadScenario("configs/vehicle.ini", all);
}

std::unique_ptr<control::Controller> Make(const ScenarioConfig& config) {
  return MakeScenarioController(config, config.controller, ResolveControllerConfig(config));
}

using control::test::ExpectSame;
using control::test::Fly;
using control::test::Step;

// The recorded inputs (control/test/recorded_inputs.h) with the arm moving a little about
// its initial pose and the motors near this scenario's hover speed.
std::vector<Step> Inputs(const ScenarioConfig& config) {
  const control::ControllerConfig c = ResolveControllerConfig(config);
  const double hover_omega =
      std::sqrt(c.vehicle.TotalMass() * c.vehicle.gravity / (4.0 * c.vehicle.k_f));
  return control::test::RecordedInputs(
      hover_omega, {config.vehicle.arm.q_initial, Eigen::Vector3d(0.05, -0.03, 0.02), 1.0});
}

class EveryControllerTest : public testing::TestWithParam<std::string> {};

TEST_P(EveryControllerTest, CommandsAreFinite) {
  const ScenarioConfig config = Scenario(GetParam());
  const std::unique_ptr<control::Controller> c = Make(config);
  const double max_thrust = ResolveControllerConfig(config).vehicle.MaxCollectiveThrust();
  for (const messages::Command& cmd : Fly(c.get(), Inputs(config))) {
    ASSERT_TRUE(std::isfinite(cmd.thrust));
    ASSERT_TRUE(cmd.body_rates.allFinite());
    ASSERT_TRUE(cmd.torque_ff.allFinite());
    ASSERT_TRUE(cmd.servo_velocity.allFinite());
    EXPECT_GT(cmd.thrust, 0.0);
    EXPECT_LE(cmd.thrust, max_thrust * (1.0 + 1e-9));
  }
}

TEST_P(EveryControllerTest, ResetRestoresTheInitialBehaviour) {
  const ScenarioConfig config = Scenario(GetParam());
  const std::vector<Step> steps = Inputs(config);
  const std::unique_ptr<control::Controller> c = Make(config);
  const std::vector<messages::Command> first = Fly(c.get(), steps);
  c->Reset();
  ExpectSame(Fly(c.get(), steps), first);
  // after a partial flight too, and against a new instance
  c->Reset();
  (void)Fly(c.get(), steps, 77);
  c->Reset();
  ExpectSame(Fly(c.get(), steps), first);
  const std::unique_ptr<control::Controller> fresh = Make(config);
  ExpectSame(Fly(fresh.get(), steps), first);
}

TEST_P(EveryControllerTest, SameInputsGiveTheSameOutputs) {
  const ScenarioConfig config = Scenario(GetParam());
  const std::vector<Step> steps = Inputs(config);
  // two instances alive at once, called alternately (no shared state between instances)
  const std::unique_ptr<control::Controller> a = Make(config);
  const std::unique_ptr<control::Controller> b = Make(config);
  std::vector<messages::Command> out_a, out_b;
  for (const Step& s : steps) {
    out_a.push_back(a->Update(control::test::WithRawEstimate(s.observation), s.reference));
    out_b.push_back(b->Update(control::test::WithRawEstimate(s.observation), s.reference));
  }
  ExpectSame(out_a, out_b);
}

// Closed loop, the whole stack (noisy sensors, payload, physics): the same seed flies the
// same bytes of telemetry, and another seed (other sensor noise) does not. 1 s episodes.
TEST_P(EveryControllerTest, SameSeedSameBytesInClosedLoop) {
  std::vector<std::string> sets = {"payload.mass=0.2", "episode.duration=1",
                                   "episode.settle_time=0.5"};
  if (GetParam() == kPlugin) sets.push_back("plugin.mass=1.582");
  const std::string root = test::FreshDir("controllers_test", "same_seed_" + GetParam());
  std::filesystem::create_directories(root);
  std::vector<std::string> paths;
  for (const char* seed : {"7", "7", "8"}) {
    std::vector<std::string> run = sets;
    run.push_back(std::string("episode.seed=") + seed);
    EpisodeOptions options;
    options.telemetry_path = root + "/" + std::to_string(paths.size()) + ".csv";
    const EpisodeResult r = RunEpisode(Scenario(GetParam(), run), options);
    ASSERT_EQ(StatusName(r.status), "ok") << r.reason;
    paths.push_back(options.telemetry_path);
  }
  EXPECT_TRUE(test::SameFileBytes(paths[0], paths[1]));
  EXPECT_NE(test::Slurp(paths[0]), test::Slurp(paths[2]));  // the seed reaches the loop
}

// Closed loop: from a (10, -5, -5) cm offset (asserted at the first control step), 0.2 kg
// payload, noisy sensors; after 4 s the base is back at the hover point.
TEST_P(EveryControllerTest, HoverConverges) {
  std::vector<std::string> sets = {"payload.mass=0.2", "world.initial_position=0.1,-0.05,0.95",
                                   "episode.duration=6", "episode.settle_time=4"};
  // the controllers without a disturbance estimate do not know the payload (their thrust
  // law is the vehicle's m_B, model.md §3): their velocity integrators (and px4's
  // hover-thrust estimator) take the 0.2 kg over the first seconds, at the vertical loop's
  // slowest pole (px4: about 0.46 1/s): a longer wait
  if (GetParam() == "px4" || GetParam() == "reference_outer") {
    sets[2] = "episode.duration=16";
    sets[3] = "episode.settle_time=12";
  }
  // the plug-in is told the mass by its own key (the built-ins by their vehicle belief)
  if (GetParam() == kPlugin) sets.push_back("plugin.mass=1.582");
  const ScenarioConfig config = Scenario(GetParam(), sets);
  // the offset it recovers from: the base against the reference at the first control step
  // (10 ms in: the trimmed start has not moved it by more than a fraction of a millimetre)
  Eigen::Vector3d start_error = Eigen::Vector3d::Constant(std::nan(""));
  EpisodeOptions options;
  options.on_tick = [&](const TickView& v) {
    if (std::isnan(start_error.x()) && v.sim.state().t >= 0.01 - 1e-9) {
      start_error = v.sim.state().p_WB - v.reference.p_WB;
    }
  };
  const EpisodeResult r = RunEpisode(config, options);
  ASSERT_EQ(StatusName(r.status), "ok") << r.reason;
  EXPECT_LT((start_error - Eigen::Vector3d(0.1, -0.05, -0.05)).norm(), 1e-3)
      << "start error " << start_error.transpose();
  std::cout << "measured: " << GetParam() << " hover after " << config.episode.settle_time
            << " s: base RMSE " << r.metrics.base_rmse * 1e3 << " mm, max "
            << r.metrics.base_max_error * 1e3 << " mm\n";
  // measured (trimmed start at the offset): 0.8 (reference_outer) to 1.6 mm (px4, ndob) RMS
  EXPECT_LT(r.metrics.base_rmse, 0.01);
  EXPECT_LT(r.metrics.base_max_error, 0.02);
  EXPECT_LT(r.metrics.max_tilt, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Controllers, EveryControllerTest, testing::ValuesIn(EveryController()),
                         [](const testing::TestParamInfo<std::string>& p) { return p.param; });

// NDOB: at rest under a constant external force (the motors give 3 N less than the weight,
// so something else holds the vehicle up), the estimate follows 1 - exp(-t c / m).
TEST(NdobTest, EstimateConvergesWithTimeConstantMassOverGain) {
  const ScenarioConfig config = Scenario("ndob");
  const control::ControllerConfig cc = ResolveControllerConfig(config);
  control::ReferenceController c(control::DisturbanceMode::kNdob, cc.reference_method, cc.arm,
                                 cc.vehicle, cc.outer_loop_rate);
  const double m = cc.vehicle.TotalMass();
  const double tau = m / cc.reference_method.ndob_gain;
  const double f = 3.0;  // N, upward
  const double omega = std::sqrt((m * cc.vehicle.gravity - f) / (4.0 * cc.vehicle.k_f));
  messages::Observation o;
  o.p_WB = {0.0, 0.0, 1.0};
  o.specific_force_B = {0.0, 0.0, cc.vehicle.gravity};
  o.servo_q = config.vehicle.arm.q_initial;
  o.motor_command = Eigen::Vector4d::Constant(omega);
  messages::Reference ref;
  ref.p_WB = o.p_WB;
  double crossing = -1.0;
  double at_tau = 0.0;
  for (int k = 0; k <= 200 * static_cast<int>(std::ceil(tau)); ++k) {
    o.t = k / cc.outer_loop_rate;
    o.mocap_stamp = o.imu_stamp = o.servo_stamp = o.t;
    (void)c.Update(control::test::WithRawEstimate(o), ref);
    const double ratio = c.f_low().z() / f;
    if (crossing < 0.0 && ratio >= 1.0 - std::exp(-1.0)) crossing = o.t;
    if (std::abs(o.t - tau) < 0.5 / cc.outer_loop_rate) at_tau = ratio;
    EXPECT_NEAR(c.f_low().x(), 0.0, 1e-9);
    EXPECT_NEAR(c.f_low().y(), 0.0, 1e-9);
  }
  std::cout << "measured: NDOB tau = m/c = " << tau << " s, 63.2 % reached at " << crossing
            << " s, estimate at tau " << at_tau << " of the force\n";
  // the 20 Hz smoothing adds ~11 ms of delay to the first-order lag
  EXPECT_NEAR(crossing, tau, 0.05 * tau);
  EXPECT_NEAR(at_tau, 1.0 - std::exp(-1.0), 0.03);
  EXPECT_NEAR(c.f_low().z(), f, 1e-3 * f);  // after 5+ tau
}

// Closed loop: 300 g the controller does not know about (belief.payload_mass = 0) is a
// constant downward force of about 2.9 N. With the velocity integrators off, the loop
// alone leaves a steady sag of d / (K_pp K_vp); the NDOB's compensation removes it.
TEST(NdobTest, CompensationRemovesTheSteadyErrorOfAConstantForce) {
  const std::vector<std::string> sets = {
      "payload.mass=0.3",           "belief.payload_mass=0", "reference_method.xy_vel_i=0",
      "reference_method.z_vel_i=0", "episode.duration=8",    "episode.settle_time=5"};
  std::vector<std::string> off = sets;
  off.push_back("reference_method.compensation_max=0");
  const EpisodeResult with = RunEpisode(Scenario("ndob", sets));
  const EpisodeResult without = RunEpisode(Scenario("ndob", off));
  ASSERT_EQ(StatusName(with.status), "ok") << with.reason;
  ASSERT_EQ(StatusName(without.status), "ok") << without.reason;
  std::cout << "measured: unknown 0.3 kg, integrators off: base RMSE without compensation "
            << without.metrics.base_rmse * 1e3 << " mm, with the NDOB "
            << with.metrics.base_rmse * 1e3 << " mm\n";
  // d / (K_pp K_vp) = (0.3 g / 1.382 kg) / (1.6 * 4.0) = 0.333 m
  EXPECT_NEAR(without.metrics.base_rmse, 0.333, 0.05);
  EXPECT_LT(with.metrics.base_rmse, 0.05 * without.metrics.base_rmse);
}

// Experiment 1 (docs/model.md §7), 400 g at 10 cm/s, 10 s episodes on two seeds; what
// the figures of docs/validation.md say dominates, held per seed rather than as an ordering
// of the controllers (the statistics are `deltabench reproduce`'s):
// - from the default trimmed start every controller already holds the payload's weight; the
//   base error is the weight's moment as the arm carries it sideways, a torque that the NDOB
//   and f_high (forces) do not estimate: the high-passed end-effector force helps a little
//   (ndob > ndob_hpf, about 4 %) and the weight-moment feed-forward of ndob_hpf_plus
//   removes most of it (measured 140 vs 17 mm);
// - from a still-air start the weight arrives as a step, which the NDOB takes with its
//   0.2 s time constant and px4's integrators over several seconds: px4 > 1.25 ndob
//   (measured 205 vs 146 mm); from the trimmed start px4 holds the weight already (142 mm;
//   ndob 146 mm either way), which is not asserted.
TEST(ExperimentOneTest, WeightMomentDominatesAndTheNdobTakesAColdStartsWeightStep) {
  const char* const names[4] = {"px4", "ndob", "ndob_hpf", "ndob_hpf_plus"};
  for (const char* start : {"trimmed", "still_air"}) {
    for (const int seed : {1, 2}) {
      double rmse[4] = {0.0, 0.0, 0.0, 0.0};
      for (int i = 0; i < 4; ++i) {
        const ScenarioConfig config = LoadScenario(
            "configs/hover_arm_payload.ini",
            {std::string("controller.name=") + names[i], "payload.mass=0.4",
             "effector_trajectory.v_max=0.1", "episode.duration=10",
             std::string("episode.start=") + start, "episode.seed=" + std::to_string(seed)});
        const EpisodeResult r = RunEpisode(config);
        ASSERT_EQ(StatusName(r.status), "ok") << names[i] << ": " << r.reason;
        rmse[i] = r.metrics.base_rmse;
      }
      std::cout << "measured: " << start << " start, seed " << seed << ": base RMSE px4 "
                << rmse[0] * 1e3 << " mm, ndob " << rmse[1] * 1e3 << " mm, ndob_hpf "
                << rmse[2] * 1e3 << " mm, ndob_hpf_plus " << rmse[3] * 1e3 << " mm\n";
      EXPECT_GT(rmse[1], rmse[2]) << start << ", seed " << seed;
      EXPECT_GT(rmse[2], 3.0 * rmse[3]) << start << ", seed " << seed;
      if (std::string(start) == "still_air") {
        EXPECT_GT(rmse[0], 1.25 * rmse[1]) << "seed " << seed;
      }
    }
  }
}

}  // namespace
}  // namespace deltabench::bench
