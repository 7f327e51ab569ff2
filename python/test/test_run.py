"""One episode from Python: the same bytes as `deltabench run`, Python controllers, the step
API."""

import json
import math
import os

import numpy as np
import pytest

import deltabench
from conftest import read_bytes
from pd_controller import PDController

CONFIG = "configs/hover_arm_payload.ini"


def test_run_writes_the_cli_bytes(cli, tmp_path):
    cli("run", CONFIG, "--seed", "7", "--duration", "1", "--set", "payload.mass=0.3",
        "--event", "0.5 wind.speed=2", "--out", str(tmp_path / "cli"))
    scenario = deltabench.Scenario(CONFIG, set={"payload.mass": 0.3})
    r = deltabench.run(scenario, seed=7, duration=1, events=["0.5 wind.speed=2"],
                       out=tmp_path / "py")
    for name in ("telemetry.csv", "summary.json"):
        assert read_bytes(tmp_path / "py" / name) == read_bytes(tmp_path / "cli" / name), name
    with open(tmp_path / "cli" / "summary.json") as f:
        assert r.summary == json.load(f)
    assert r.status == "ok" and r.summary["seed"] == 7
    # the arrays are the file's values, and the DataFrame the same columns
    frame = r.telemetry_frame()
    header = read_bytes(tmp_path / "cli" / "telemetry.csv").decode().splitlines()[0].split(",")
    assert list(frame.columns) == header
    t = r.telemetry["t[s]"]
    assert t[0] == 0.0 and t[-1] == pytest.approx(1.0) and len(t) == 101
    assert np.all(np.diff(t) > 0)
    assert any("wind.speed" in e for e in r.telemetry["event"])


def test_python_controller_flies_as_the_c_plugin(plugin):
    scenario = deltabench.Scenario(CONFIG, set={"controller.plugin": plugin,
                                                "episode.duration": 1.5})
    c = deltabench.run(scenario, seed=3, controller="plugin")
    py = deltabench.run(scenario, seed=3, controller=PDController())
    assert c.controller == "example_pd" and py.controller == "python_pd"
    assert c.status == py.status == "ok"
    for key, value in c.metrics.items():
        assert py.metrics[key] == pytest.approx(value, rel=1e-9, abs=1e-12), key
    for column, values in c.telemetry.items():
        if values.dtype.kind == "f":
            np.testing.assert_allclose(py.telemetry[column], values, rtol=0, atol=1e-9,
                                       err_msg=column)


class Raises:
    """Hovers with the PD law, then raises (or returns NaN) from t_fail on."""

    def __init__(self, t_fail, nan=False):
        self.pd, self.t_fail, self.nan = PDController(), t_fail, nan

    def reset(self):
        self.pd.reset()

    def update(self, o, r):
        if o.t >= self.t_fail:
            if self.nan:
                return {"thrust": math.nan, "body_rates": [0, 0, 0]}
            raise ValueError("boom at the test's time")
        return self.pd.update(o, r)


def test_controller_exception_and_nan_end_the_episode_with_a_status():
    scenario = deltabench.Scenario(CONFIG, set={"episode.duration": 1})
    r = deltabench.run(scenario, seed=1, controller=Raises(0.5))
    assert r.status == "controller_error"
    assert "ValueError: boom at the test's time" in r.reason and "t = 0.5 s" in r.reason
    assert r.telemetry["t[s]"][-1] == pytest.approx(0.5)
    r = deltabench.run(scenario, seed=1, controller=Raises(0.3, nan=True))
    assert r.status == "non_finite" and "t = 0.3 s" in r.reason


def test_a_bad_command_is_a_controller_error():
    class NoRates:
        def reset(self):
            pass

        def update(self, o, r):
            return {"thrust": 13.0}

    r = deltabench.run(deltabench.Scenario(CONFIG, set={"episode.duration": 0.2}),
                       controller=NoRates())
    assert r.status == "controller_error" and "body_rates" in r.reason


def test_step_api_flies_what_run_flies():
    """The same controller stepped from Python and flown by run(): the same episode."""
    scenario = deltabench.Scenario(CONFIG, set={"episode.duration": 1})
    flown = deltabench.run(scenario, seed=5, controller=PDController())

    sim = deltabench.Simulator(scenario)
    assert sim.control_dt == pytest.approx(0.01) and sim.dt == pytest.approx(0.001)
    assert sim.observation_space.shape == (len(deltabench.OBSERVATION_FIELDS),)
    assert sim.action_space.shape == (10,) and sim.action_space.low[0] == 0.0
    pd = PDController()
    obs = sim.reset(seed=5)
    if sim.trim_point is not None:  # the episode starts trimmed: so does the controller
        assert pd.trim(sim.trim_point)
    assert obs.t == 0.0 and obs.array().shape == sim.observation_space.shape
    steps = 0
    while True:
        obs, info = sim.step(pd.update(obs, sim.reference))
        steps += 1
        if info["done"]:
            break
        assert info["t"] == pytest.approx(steps * 0.01) and obs.t == pytest.approx(info["t"])
    assert steps == 100
    assert info["status"] == "ok"
    assert info["summary"] == flown.summary
    # the truth at the end is the last telemetry row
    last = {k: v[-1] for k, v in flown.telemetry.items()}
    assert info["truth"].p_WB[2] == pytest.approx(last["p_WB.z[m]"], abs=1e-6)


def test_step_api_takes_arrays_and_reset_repeats():
    """reset(seed) starts the same episode again; another seed meets other sensor noise."""
    sim = deltabench.Simulator(CONFIG)
    hover = np.zeros(10)
    hover[0] = 9.81 * 1.585  # about the weight; the episode need not hold position

    def fly(seed, command):
        sim.reset(seed=seed)
        for _ in range(5):
            obs, _ = sim.step(command)
        return obs.array()

    a = fly(2, hover)
    b = fly(2, deltabench.Command.from_array(hover))
    c = fly(3, {"thrust": hover[0], "body_rates": (0.0, 0.0, 0.0)})
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    assert a[0] == c[0] == pytest.approx(0.05)  # t of both


def test_trim_is_optional_and_its_exception_is_the_episodes_status(tmp_path):
    """A trimmed start calls trim(point) when the controller has one; an exception there
    ends the episode with controller_error at its first update, naming trim()."""
    scenario = deltabench.Scenario(CONFIG, set={"episode.duration": 0.3, "wind.speed": 2,
                                                "episode.start": "trimmed"})
    seen = tmp_path / "seen"

    class Trims(PDController):
        def trim(self, point):  # (in the episode's process: what it saw goes to a file)
            with open(seen, "a") as f:
                f.write(f"{point.thrust!r}|{point.q_WB.shape}|{point.reference.p_WB.shape}\n")
            return super().trim(point)

    class Raises(PDController):
        def trim(self, point):
            raise RuntimeError("no trim here")

    ok = deltabench.run(scenario, seed=1, controller=Trims(), out=tmp_path / "ok")
    # once: run() checks the configuration with a stand-in, never calling the controller here
    lines = seen.read_text().splitlines()
    assert ok.status == "ok" and len(lines) == 1
    thrust, q_shape, p_shape = lines[0].split("|")
    assert float(thrust) > 0.0 and q_shape == "(4,)" and p_shape == "(3,)"
    with open(tmp_path / "ok" / "manifest.json") as f:
        assert json.load(f)["start"]["controller_trimmed"] is True
    bad = deltabench.run(scenario, seed=1, controller=Raises())
    assert bad.status == "controller_error"
    assert "trim() raised RuntimeError: no trim here" in bad.reason
