#!/usr/bin/env python3
"""Speed of the Python module (`make bench` runs it after deltabench_perf).

Prints, for the full model of bench/perf's target 1 (configs/hover_arm_payload.ini with
episode.duration=10, wind.speed=3, moderate Dryden turbulence: base + closed-chain arm +
0.2 kg payload + sensors + EKF, 1 kHz physics, 100 Hz outer loop, no telemetry):

  A  the episode flown by deltabench.run with the Python PD controller
     (examples/python/pd_controller.py) at the 100 Hz outer loop: CPU seconds of this
     process and of the episode's process it forks (one core at a time) and the real-time
     factor (target >= 30x);
  B  the same episode flown by the example C plug-in (the same law in C): the C++ cost of
     one outer-loop period of 10 physics ticks at 1 kHz;
  C  the same episode stepped from Python (deltabench.Simulator, one step per outer-loop
     period) with the Python PD computing each command: CPU time per step and its ratio to
     B's period (target <= 2x); and the part of it spent in sim.step alone;
  D  C and B with controller.outer_loop_rate=1000: one step per physics tick at 1 kHz, the
     step API against the C++ tick.

Each figure is the median of ROUNDS rounds; in each round A, B and C run one after the
other, and the ratios are taken per round, so that machine load hits both sides alike.

usage: PYTHONPATH=build/release/python python3 bench/perf/python_perf.py [--rounds N]
       [--plugin build/release/examples/controller_plugin/libpd_controller.so]
"""

import argparse
import os
import resource
import statistics
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "examples", "python"))

import deltabench  # noqa: E402
from pd_controller import PDController  # noqa: E402

FULL_MODEL = {"episode.duration": 10, "wind.speed": 3,
              "wind.turbulence": "moderate", "wind.turbulence_model": "dryden"}


def cpu_seconds():
    """CPU time of this process and of its children that have ended (run() flies each
    episode in a process of its own)."""
    total = 0.0
    for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN):
        u = resource.getrusage(who)
        total += u.ru_utime + u.ru_stime
    return total


def cpu(f):
    start = cpu_seconds()
    out = f()
    return cpu_seconds() - start, out


def fly_step_api(sim, pd, seed):
    """Steps one episode with the PD law; returns (steps, CPU s in sim.step only)."""
    obs = sim.reset(seed=seed)
    pd.reset()
    steps, in_step = 0, 0.0
    clock = time.process_time
    while True:
        command = pd.update(obs, sim.reference)
        t0 = clock()
        obs, info = sim.step(command)
        in_step += clock() - t0
        steps += 1
        if info["done"]:
            return steps, in_step, info


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--plugin", default=os.path.join(
        ROOT, "build", "release", "examples", "controller_plugin", "libpd_controller.so"))
    args = ap.parse_args()
    os.chdir(ROOT)
    scenario = deltabench.Scenario("configs/hover_arm_payload.ini",
                                   set=dict(FULL_MODEL, **{"controller.plugin": args.plugin}))
    tick_scenario = scenario.updated(set={"controller.outer_loop_rate": 1000})
    duration = scenario.duration
    rows = []
    for r in range(args.rounds):
        seed = r + 1
        a_s, a = cpu(lambda: deltabench.run(scenario, seed=seed, controller=PDController(),
                                            telemetry=False))
        b_s, b = cpu(lambda: deltabench.run(scenario, seed=seed, controller="plugin",
                                            telemetry=False))
        sim = deltabench.Simulator(scenario)
        c_s, (steps, in_step, info) = cpu(lambda: fly_step_api(sim, PDController(), seed))
        assert a.status == b.status == info["status"] == "ok", (a.reason, b.reason, info["reason"])
        periods = round(duration * scenario.outer_loop_rate)
        d_c_s, d_c = cpu(lambda: deltabench.run(tick_scenario, seed=seed, controller="plugin",
                                                telemetry=False))
        tick_sim = deltabench.Simulator(tick_scenario)
        d_s, (ticks, d_in_step, d_info) = cpu(lambda: fly_step_api(tick_sim, PDController(), seed))
        assert d_c.status == d_info["status"] == "ok", (d_c.reason, d_info["reason"])
        tick_c = d_c_s / ticks
        rows.append({
            "rtf_py": duration / a_s,
            "rtf_c": duration / b_s,
            "py_over_c": a_s / b_s,
            "c_period_us": b_s / periods * 1e6,
            "step_us": c_s / steps * 1e6,
            "step_only_us": in_step / steps * 1e6,
            "step_over_c": (c_s / steps) / (b_s / periods),
            "step_only_over_c": (in_step / steps) / (b_s / periods),
            "controller_us": (a_s - b_s) / periods * 1e6,
            "tick_c_us": tick_c * 1e6,
            "tick_step_us": d_s / ticks * 1e6,
            "tick_step_only_us": d_in_step / ticks * 1e6,
            "tick_over_c": (d_s / ticks) / tick_c,
            "tick_only_over_c": (d_in_step / ticks) / tick_c,
        })
        print(f"round {r + 1}: run(Python PD) {duration / a_s:.1f}x real time, "
              f"C plug-in {duration / b_s:.1f}x, step API {c_s / steps * 1e6:.0f} us/step "
              f"({(c_s / steps) / (b_s / periods):.2f}x the C++ period)", flush=True)

    def med(key):
        return statistics.median(row[key] for row in rows)

    print()
    print(f"full model, {duration:g} s episodes, 1 kHz physics, 100 Hz outer loop, "
          f"medians of {len(rows)} rounds (CPU time of one process)")
    print(f"A run(), Python PD controller     real-time factor {med('rtf_py'):7.1f}x"
          f"   target >= 30x   {'met' if med('rtf_py') >= 30 else 'NOT met'}")
    print(f"B run(), C plug-in (same law)     real-time factor {med('rtf_c'):7.1f}x"
          f"   A/B CPU {med('py_over_c'):.3f}; Python controller {med('controller_us'):.1f} us per call")
    print(f"  C++ outer-loop period (10 ticks at 1 kHz)       {med('c_period_us'):7.1f} us")
    print(f"C step API, Python PD in the loop {med('step_us'):7.1f} us per step"
          f"   {med('step_over_c'):.2f}x the C++ period   target <= 2x   "
          f"{'met' if med('step_over_c') <= 2 else 'NOT met'}")
    print(f"  of which sim.step alone         {med('step_only_us'):7.1f} us"
          f"   {med('step_only_over_c'):.2f}x the C++ period")
    print(f"D 1 kHz outer loop: C++ tick (C plug-in) {med('tick_c_us'):7.1f} us; step API with "
          f"the Python PD {med('tick_step_us'):.1f} us per step ({med('tick_over_c'):.2f}x), "
          f"sim.step alone {med('tick_step_only_us'):.1f} us ({med('tick_only_over_c'):.2f}x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
