#!/usr/bin/env python3
"""A payload-mass x controller sweep from Python, as a DataFrame and a matplotlib figure:
the README's sweep plot (docs/images/sweep_payload_mass.png, which `make images` draws with
gnuplot from `deltabench sweep`), what one would paste into a notebook.

usage (from the repository root, after `make build`):
  PYTHONPATH=build/release/python python3 examples/python/sweep_analysis.py \\
      [--episodes 12] [--duration 16] [--jobs 0] [--python-pd] [--out out/sweep_py]
writes OUT/ (the sweep's files, as `deltabench sweep` writes them) and
OUT/sweep_payload_mass.png; prints the table of means. --python-pd adds the Python PD
controller (pd_controller.py) as a fourth line.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

import deltabench  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pd_controller import PDController  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default="configs/figure_eight_wind.ini")
    ap.add_argument("--episodes", type=int, default=12)
    ap.add_argument("--duration", type=float, default=16.0)
    ap.add_argument("--settle-time", type=float, default=None,
                    help="episode.settle_time (default: the scenario's)")
    ap.add_argument("--jobs", type=int, default=0)
    ap.add_argument("--masses", default="0:0.1:0.4")
    ap.add_argument("--python-pd", action="store_true")
    ap.add_argument("--out", default="out/sweep_py")
    args = ap.parse_args()

    controllers = ["ndob", "ndob_hpf", "eso"] + ([PDController()] if args.python_pd else [])
    sets = {"episode.duration": args.duration}
    if args.settle_time is not None:
        sets["episode.settle_time"] = args.settle_time
    scenario = deltabench.Scenario(args.config, set=sets)
    result = deltabench.sweep(scenario, {"payload.mass": args.masses, "controller": controllers},
                              episodes=args.episodes, jobs=args.jobs, metrics=["base_rmse"],
                              out=args.out)

    # one row per cell: mean and 95 % CI of the base position RMSE, in mm
    table = result.table[result.table["metric"] == "base_rmse"].copy()
    table["controller"] = table["controller.name"].replace({"external": "python_pd"})
    for col in ("mean", "ci95_lo", "ci95_hi"):
        table[col + "_mm"] = table[col] * 1e3
    print(table.pivot(index="payload.mass", columns="controller", values="mean_mm").round(2))

    fig, ax = plt.subplots(figsize=(8, 5.3), dpi=150)
    names = list(dict.fromkeys(table["controller"]))
    step = float(table["payload.mass"].diff().abs().replace(0, float("nan")).min() or 0.1)
    # the gnuplot plot's markers and colours for the three, then matplotlib's
    styles = {"ndob": ("s", "#1f77b4"), "ndob_hpf": ("o", "#d62728"), "eso": ("^", "#2ca02c")}
    for i, name in enumerate(names):
        marker, color = styles.get(name, ("D", None))
        rows = table[table["controller"] == name].sort_values("payload.mass")
        offset = (i - (len(names) - 1) / 2) * 0.05 * step  # side by side, as the gnuplot plot
        ax.errorbar(rows["payload.mass"] + offset, rows["mean_mm"],
                    yerr=[rows["mean_mm"] - rows["ci95_lo_mm"], rows["ci95_hi_mm"] - rows["mean_mm"]],
                    marker=marker, color=color, capsize=4, linewidth=2, label=name)
    ax.set_xlabel("payload.mass [kg]")
    ax.set_ylabel("base position RMSE [mm]")
    ax.set_ylim(bottom=0)
    ax.grid(axis="y", linestyle=":")
    ax.set_title("base position RMSE vs payload.mass\n"
                 f"mean with 95 % CI of the mean, {args.episodes} episodes per point, "
                 "common random numbers", fontsize=10)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    path = os.path.join(args.out, "sweep_payload_mass.png")
    fig.savefig(path)
    print(f"wrote {path} ({len(result.episodes)} episodes in {args.out}/cells)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
