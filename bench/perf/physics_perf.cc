// Cost of one physics step (Bullet, the constraint solve by world.solver) of the aerial
// manipulator; model 2 = full, 3 = full_two_rods, 1 = no_payload, 0 = quad_only.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "physics/aerial_manipulator.h"
#include "physics/vehicle_config.h"

namespace deltabench::physics {
namespace {

// arm: 0 = disabled, 1 = arm without payload, 2 = arm with a 0.2 kg payload, 3 = as 2 with
// both rods of every parallelogram as bodies (arm.lower_arm_model = two_rods); mlcp: 1 =
// world.solver = mlcp (the dense solver before), 0 = the default (structured, factor block),
// 2, 3, 4 = structured with world.solver_factor = graph, amd, dense
void BM_PhysicsStep(benchmark::State& state) {
  const auto variant = state.range(0);
  VehicleConfig config;
  if (state.range(1) == 1) config.world.solver = ConstraintSolver::kMlcp;
  if (state.range(1) == 2) config.world.solver_factor = SolverFactor::kSparseGraph;
  if (state.range(1) == 3) config.world.solver_factor = SolverFactor::kSparseAmd;
  if (state.range(1) == 4) config.world.solver_factor = SolverFactor::kDense;
  config.arm.enabled = variant > 0;
  config.payload.mass = variant >= 2 ? 0.2 : 0.0;
  if (variant == 3) config.arm.lower_arm_model = LowerArmModel::kTwoRods;
  // free flight without a controller: restart every 2 s, before the uncontrolled vehicle
  // drifts far (no ground, so no contacts enter the solve)
  config.world.ground = false;
  auto sim = std::make_unique<AerialManipulator>(config, nullptr);
  sim->SetMotorSpeeds(Eigen::Vector4d::Constant(sim->HoverOmega()));
  double closure = 0.0;
  long fallbacks = 0;
  const double w = 2.0 * M_PI * 2.0;
  for (auto _ : state) {
    if (sim->state().tick == 2000) {
      state.PauseTiming();
      fallbacks += sim->solver_fallbacks();
      sim = std::make_unique<AerialManipulator>(config, nullptr);
      sim->SetMotorSpeeds(Eigen::Vector4d::Constant(sim->HoverOmega()));
      state.ResumeTiming();
    }
    // fast arm motion (2 Hz, +-0.3 rad) so the servos and the linkage are loaded
    const double t = sim->state().t;
    sim->SetServoVelocityCommands(Eigen::Vector3d(0.3 * w * std::cos(w * t),
                                                  0.3 * w * std::cos(w * t + 2.1),
                                                  0.3 * w * std::cos(w * t + 4.2)));
    sim->Step();
    closure = std::max(closure, sim->state().closure_error);
  }
  fallbacks += sim->solver_fallbacks();
  const double steps = static_cast<double>(state.iterations());
  state.counters["us_per_step"] =
      benchmark::Counter(steps * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["realtime_factor_1kHz"] =
      benchmark::Counter(steps * config.world.dt, benchmark::Counter::kIsRate);
  state.counters["closure_error_max_m"] = closure;
  state.counters["solver_fallbacks"] = static_cast<double>(fallbacks);
}
BENCHMARK(BM_PhysicsStep)
    ->ArgNames({"model", "mlcp"})
    ->Args({2, 0})
    ->Args({2, 1})
    ->Args({2, 2})
    ->Args({2, 3})
    ->Args({2, 4})
    ->Args({3, 0})
    ->Args({3, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace deltabench::physics
