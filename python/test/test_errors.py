"""Bad input from Python: deltabench.InputError (a ValueError) naming the key, with the
message of the command line, raised before anything is written."""

import os

import pytest

import deltabench

CONFIG = "configs/hover_arm_payload.ini"


def test_a_bad_value_names_the_key_value_and_range(cli):
    with pytest.raises(deltabench.InputError) as info:
        deltabench.Scenario(CONFIG, set={"payload.mass": -1})
    e = info.value
    assert isinstance(e, ValueError)
    assert (e.key, e.value) == ("payload.mass", "-1")
    assert e.expected and e.expected in str(e)
    # the message the command line prints for the same override
    p = cli("run", CONFIG, "--set", "payload.mass=-1", check=False)
    assert p.returncode == 2 and str(e) in p.stderr


def test_an_unknown_key_is_named():
    with pytest.raises(deltabench.InputError) as info:
        deltabench.Scenario(CONFIG, set={"payload.mas": 0.1})
    assert info.value.key == "payload.mas" and "payload.mass" in str(info.value)


def test_errors_of_run_batch_and_sweep_write_nothing(tmp_path):
    scenario = deltabench.Scenario(CONFIG, set={"episode.duration": 0.2})
    with pytest.raises(deltabench.InputError, match="payload.release"):
        deltabench.run(scenario, events=["0.1 payload.release", "0.15 payload.release"],
                       out=tmp_path / "run")
    with pytest.raises(deltabench.InputError, match="episodes"):
        deltabench.batch(scenario, episodes=0, out=tmp_path / "batch")
    with pytest.raises(deltabench.InputError) as info:
        deltabench.batch(deltabench.Scenario(CONFIG, randomize={"payload.mass": "uniform(0"}),
                         episodes=2, out=tmp_path / "batch")
    assert "payload.mass" in str(info.value)
    with pytest.raises(deltabench.InputError) as info:
        deltabench.sweep(scenario, {"wind.speed": [1, -3]}, episodes=1, out=tmp_path / "sweep")
    assert "wind.speed" in str(info.value)
    assert not any(os.path.exists(tmp_path / d) for d in ("run", "batch", "sweep"))


def test_a_controller_must_be_one():
    with pytest.raises(deltabench.InputError, match="update") as info:
        deltabench.run(CONFIG, controller=42, duration=0.1)
    assert info.value.key == "controller"
