"""Batches and sweeps from Python: the CLI's bytes, Python controllers on worker processes."""

import numpy as np
import pytest

import deltabench
from conftest import read_bytes
from pd_controller import PDController

CONFIG = "configs/hover_arm_payload.ini"


def test_batch_writes_the_cli_episodes_csv(cli, tmp_path):
    cli("batch", CONFIG, "--episodes", "4", "--jobs", "2", "--seed", "11", "--set",
        "episode.duration=0.5", "--set", "episode.settle_time=0.2", "--randomize", "payload.mass=uniform(0,0.3)", "--quiet",
        "--out", str(tmp_path / "cli"))
    scenario = deltabench.Scenario(CONFIG, set={"episode.duration": 0.5, "episode.settle_time": 0.2},
                                   randomize={"payload.mass": "uniform(0,0.3)"})
    b = deltabench.batch(scenario, episodes=4, jobs=2, seed=11, out=tmp_path / "py")
    for name in ("episodes.csv", "summary.json"):
        assert read_bytes(tmp_path / "py" / name) == read_bytes(tmp_path / "cli" / name), name
    assert list(b.episodes["index"]) == [0, 1, 2, 3]
    assert b.report["episodes"] == 4 and b.report["failed"] == 0
    masses = b.episodes["payload.mass"].to_numpy()
    assert np.all((masses >= 0) & (masses <= 0.3)) and len(set(masses)) == 4


def test_python_controller_batch_is_the_same_on_1_and_2_workers(tmp_path):
    scenario = deltabench.Scenario(CONFIG, set={"episode.duration": 0.5, "episode.settle_time": 0.2})
    one = deltabench.batch(scenario, episodes=4, jobs=1, seed=3, controller=PDController(),
                           out=tmp_path / "j1")
    two = deltabench.batch(scenario, episodes=4, jobs=2, seed=3, controller=PDController(),
                           out=tmp_path / "j2")
    assert read_bytes(tmp_path / "j1" / "episodes.csv") == read_bytes(tmp_path / "j2" / "episodes.csv")
    assert two.report["jobs"] == 2 and list(two.episodes["status"]) == ["ok"] * 4
    # episode 2 of the batch is the episode run() flies with its seed
    row = two.episodes.iloc[2]
    alone = deltabench.run(scenario, seed=int(row["seed"]), controller=PDController())
    assert row["base_rmse"] == pytest.approx(alone.metrics["base_rmse"], rel=1e-5)
    # a class is a factory: a fresh controller per episode, the same rows
    fresh = deltabench.batch(scenario, episodes=4, jobs=2, seed=3, controller=PDController,
                             out=tmp_path / "factory")
    assert fresh.episodes["base_rmse"].tolist() == two.episodes["base_rmse"].tolist()


class FailsOnYaw:
    """The PD law; raises at t >= 0.2 s in episodes whose reference heading is not zero."""

    name = "fails_on_yaw"

    def __init__(self):
        self.pd = PDController()

    def reset(self):
        self.pd.reset()

    def update(self, o, r):
        if o.t >= 0.2 and r.yaw > 0.1:
            raise RuntimeError(f"heading {r.yaw:g} rad not supported")
        return self.pd.update(o, r)


def test_an_exception_is_that_episodes_row(tmp_path):
    scenario = deltabench.Scenario(CONFIG, set={"episode.duration": 0.5, "episode.settle_time": 0.2},
                                   randomize={"base_trajectory.yaw": "choice(0,0.2)"})
    b = deltabench.batch(scenario, episodes=6, jobs=2, seed=4, controller=FailsOnYaw(),
                         out=tmp_path / "b")
    e = b.episodes
    assert len(e) == 6 and list(e["index"]) == list(range(6))
    failing = e["base_trajectory.yaw"] > 0.1
    assert 0 < failing.sum() < 6  # both kinds among the seeded draws
    assert (e.loc[failing, "status"] == "controller_error").all()
    assert e.loc[failing, "reason"].str.contains(
        "fails_on_yaw: update\\(\\) raised RuntimeError: heading 0.2 rad not supported at t = 0.2 s").all()
    assert (e.loc[~failing, "status"] == "ok").all()
    assert (e.loc[~failing, "reason"] == "").all()
    assert b.report["failed"] == failing.sum()


def test_sweep_with_a_python_controller_among_the_built_in_ones(tmp_path):
    scenario = deltabench.Scenario(CONFIG, set={"episode.duration": 0.5, "episode.settle_time": 0.2})
    s = deltabench.sweep(scenario, {"payload.mass": [0.0, 0.2], "controller": ["px4", PDController()]},
                         episodes=2, jobs=2, seed=1, metrics=["base_rmse"], out=tmp_path / "s")
    assert len(s.episodes) == 8
    assert sorted(set(s.episodes["payload.mass"])) == [0.0, 0.2]
    assert sorted(set(s.episodes["controller.name"])) == ["external", "px4"]
    assert (s.episodes["status"] == "ok").all()
    rmse = s.table[s.table["metric"] == "base_rmse"]
    assert len(rmse) == 4 and (rmse["episodes"] == 2).all()  # one row per cell
    # the table's mean is the mean of the cell's episodes
    cell = s.episodes[(s.episodes["controller.name"] == "external")
                      & (s.episodes["payload.mass"] == 0.2)]
    row = rmse[(rmse["controller.name"] == "external") & (rmse["payload.mass"] == 0.2)]
    assert float(row["mean"].iloc[0]) == pytest.approx(cell["base_rmse"].mean(), rel=1e-5)
    # common random numbers: episode i has the same seed in every cell
    seeds = s.episodes.groupby("index")["seed"].nunique()
    assert (seeds == 1).all()


def test_resume_finds_the_batch_done(tmp_path):
    scenario = deltabench.Scenario(CONFIG, set={"episode.duration": 0.3, "episode.settle_time": 0.1})
    first = deltabench.batch(scenario, episodes=3, jobs=2, seed=9, controller=PDController(),
                             out=tmp_path / "b")
    before = read_bytes(tmp_path / "b" / "episodes.csv")
    again = deltabench.batch(scenario, episodes=3, jobs=2, seed=9, controller=PDController(),
                             out=tmp_path / "b", resume=True)
    assert first.report["ran"] == 3 and again.report["ran"] == 0
    assert read_bytes(tmp_path / "b" / "episodes.csv") == before
    # another controller is another batch: resume refuses it
    with pytest.raises(deltabench.InputError, match="different batch"):
        deltabench.batch(scenario, episodes=3, jobs=2, seed=9, controller=FailsOnYaw(),
                         out=tmp_path / "b", resume=True)
