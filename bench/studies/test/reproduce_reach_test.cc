// Every experiment of `reproduce` stays inside the arm's reach with margin: the planned
// end-effector path of each case of experiments 1 and 3 (the tours in the arm frame, and the
// world hold point seen from the base's reference circle) keeps at least 15 % of each joint's
// range in reserve, and experiment 3's arm starts at its hold point.

#include <gtest/gtest.h>

#include <iostream>

#include "bench/scenario/arm_path.h"
#include "bench/scenario/scenario.h"
#include "bench/studies/reproduce.h"
#include "kinematics/delta_kinematics.h"

namespace deltabench::bench {
namespace {

constexpr double kReserve = 0.15;

TEST(ReproduceReachTest, EveryCaseKeepsFifteenPercentOfEachJointRange) {
  int checked = 0;
  for (const Experiment& e : ReferenceExperiments()) {
    if (e.id.rfind("exp2", 0) == 0) continue;  // the arm tracks a world path: no planned tour
    for (const ExperimentCase& c : e.cases) {
      const ScenarioConfig config = LoadScenario(e.config, c.sets);
      const ArmPathReserve r = PlannedPathReserve(config);
      std::cout << "measured: " << e.id << ", " << c.label << ": smallest reserve "
                << 100.0 * r.reserve << " % (joint " << r.joint << " at t = " << r.t
                << " s, p_AE = " << r.p_AE.transpose() << " m) over " << r.samples
                << " points\n";
      ASSERT_TRUE(r.reachable) << e.id << ", " << c.label;
      EXPECT_GE(r.reserve, kReserve) << e.id << ", " << c.label;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3 + 4);
}

TEST(ReproduceReachTest, ExperimentThreeStartsTheArmAtItsHoldPoint) {
  for (const Experiment& e : ReferenceExperiments()) {
    if (e.id.rfind("exp3", 0) != 0) continue;
    for (const ExperimentCase& c : e.cases) {
      const ScenarioConfig config = LoadScenario(e.config, c.sets);
      const kinematics::DeltaKinematics kin(config.vehicle.arm.geometry);
      const Eigen::Vector3d start = kin.Forward(config.vehicle.arm.q_initial);
      EXPECT_LT((start - PlannedEffectorInArm(config, 0.0)).norm(), 1e-6) << c.label;
    }
  }
}

}  // namespace
}  // namespace deltabench::bench
