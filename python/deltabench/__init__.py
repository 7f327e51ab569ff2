"""deltabench from Python: scenarios, episodes, Monte Carlo batches and sweeps, a step API.

Everything runs in the bench's C++ code (the same episode, batch engine and writers as the
``deltabench`` command), so Python and the command line give the same bytes for the same
configuration and seed. Controllers under test may be written in Python: any object with
``reset()`` and ``update(observation, reference) -> command`` (see ``Observation``,
``Reference``, ``Command``).

    import deltabench
    scenario = deltabench.Scenario("configs/hover_arm_payload.ini", set={"payload.mass": 0.4})
    result = deltabench.run(scenario, seed=3)
    result.summary["metrics"]["base_rmse"], result.telemetry_frame()
"""

import json
import math
import os
import sys
import tempfile
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

from ._build_info import DATA_DIR as _DATA_DIR, PYTHON as _BUILT_FOR, \
    PYTHON_VERSION as _BUILT_FOR_VERSION


def _import_error(error):
    """An ImportError that says which interpreter the module was built for and what to do."""
    here = f"{sys.executable} (Python {sys.version_info[0]}.{sys.version_info[1]})"
    if os.path.realpath(sys.executable) == os.path.realpath(_BUILT_FOR):
        return ImportError(
            f"deltabench: {error} under {here}, the interpreter it was built for; it needs "
            "numpy and pandas there (Debian: apt install python3-numpy python3-pandas; a "
            "virtual environment: python3 -m venv --system-site-packages)")
    return ImportError(
        f"deltabench was built for {_BUILT_FOR} (Python {_BUILT_FOR_VERSION}), not for {here} "
        f"({error}): run {_BUILT_FOR}, or build the module for this interpreter with "
        f"`make PYTHON={sys.executable}` (docs/python.md)")


try:
    import numpy as np
except ImportError as _error:
    raise _import_error(_error) from None


class InputError(ValueError):
    """Bad input (a key, a value, a file): the bench's message, naming the key, the value and
    what was expected, as the command line prints it. ``key``, ``value`` and ``expected``
    hold those for errors of one key's value (empty otherwise)."""

    def __init__(self, message, key="", value="", expected=""):
        super().__init__(message)
        self.key = key
        self.value = value
        self.expected = expected


class BenchError(RuntimeError):
    """The bench or the machine failed, where the command exits 1: an output that could not
    be written (a full disk), episodes of a batch or sweep lost to the machine (a worker
    killed from outside, Ctrl-C: ``resume=True`` flies them again), or the process of
    ``run()``'s episode that crashed, exited or ran past its time limit. The message is the
    command's."""


try:
    from . import _deltabench as _core  # noqa: E402  (the errors first: the native part raises them)
except ImportError as _error:
    raise _import_error(_error) from None
from ._deltabench import (  # noqa: E402
    ABI_VERSION,
    VERSION,
    Command,
    Estimate,
    Observation,
    Reference,
    Truth,
)

# an installed module reads the shipped configs beside it (<prefix>/share/deltabench), as
# the installed command does: a relative config path missing here is looked for there
if _DATA_DIR is not None:
    _core.set_data_dir(os.path.normpath(os.path.join(os.path.dirname(__file__), _DATA_DIR)))

__all__ = [
    "InputError", "BenchError", "Scenario", "run", "batch", "sweep", "Simulator", "RunResult", "BatchResult",
    "SweepResult", "Box", "Observation", "Estimate", "Reference", "Command", "Truth",
    "OBSERVATION_FIELDS", "REFERENCE_FIELDS", "COMMAND_FIELDS", "ABI_VERSION", "VERSION",
]


def _fields(spec):
    names = []
    for name, n in spec:
        names += [name] if n == 1 else [f"{name}[{i}]" for i in range(n)]
    return tuple(names)


#: the flat order of Observation.array() (dbc_observation of control/plugin_abi.h)
OBSERVATION_FIELDS = _fields([
    ("t", 1), ("mocap_stamp", 1), ("p_WB", 3), ("q_WB", 4), ("v_WB", 3), ("imu_stamp", 1),
    ("specific_force_B", 3), ("omega_B", 3), ("servo_stamp", 1), ("servo_q", 3),
    ("servo_q_dot", 3), ("motor_command", 4), ("estimate.stamp", 1), ("estimate.valid", 1),
    ("estimate.p_WB", 3), ("estimate.v_WB", 3), ("estimate.q_WB", 4), ("estimate.omega_B", 3),
    ("estimate.accel_bias_B", 3), ("estimate.gyro_bias_B", 3),
    ("estimate.covariance_diag", 15)])
#: the flat order of Reference.array() (dbc_reference)
REFERENCE_FIELDS = _fields([
    ("p_WB", 3), ("v_WB", 3), ("a_WB", 3), ("j_WB", 3), ("yaw", 1), ("yaw_rate", 1),
    ("effector_frame", 1), ("p_E", 3), ("v_E", 3), ("a_E", 3)])
#: the flat order of Command.array() and Command.from_array() (dbc_command)
COMMAND_FIELDS = _fields([("thrust", 1), ("body_rates", 3), ("torque_ff", 3),
                          ("servo_velocity", 3)])


def _text(value):
    """A Python value as the text of a key's value."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (list, tuple, np.ndarray)):
        return ",".join(_text(v) for v in value)
    return str(value)


def _bad(key, value, expected):
    """The InputError of an argument of the wrong type or value, as the command names an option."""
    return InputError(f"{key} {value!r}: expected {expected}", key, repr(value), expected)


def _integer(value, key, expected):
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise _bad(key, value, expected)
    return int(value)


def _seed(value, key="seed"):
    """None or an integer in [0, 2^64-1], checked as the command checks --seed."""
    if value is None:
        return None
    expected = f"an integer in [0, {2**64 - 1}]"
    return _core.parse_seed(str(_integer(value, key, expected)), key)


def _real(value, key, expected="a number"):
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(
            value, (int, float, np.integer, np.floating)):
        raise _bad(key, value, expected)
    return float(value)


def _flag(value, key):
    if not isinstance(value, (bool, np.bool_)):
        raise _bad(key, value, "True or False")
    return bool(value)


def _texts(values, key):
    """Strings from a list, tuple or other iterable (not one string: its characters would be
    taken)."""
    texts = None
    if not isinstance(values, (str, bytes)) and hasattr(values, "__iter__"):
        texts = list(values)
    if texts is None or not all(isinstance(v, str) for v in texts):
        raise _bad(key, values, "a list of strings")
    return texts


def _out(value, key="out"):
    if value is None:
        return None
    if not isinstance(value, (str, os.PathLike)) or not isinstance(os.fspath(value), str):
        raise _bad(key, value, "a directory (a str or os.PathLike), or None")
    return os.fspath(value)


def _timeout(value):
    """The episode's wall-clock limit [s]: None (or 0) for the command's default, max(60 s,
    20 x episode.duration); the native part checks the range as --episode-timeout's."""
    if value is None:
        return 0.0
    return _real(value, "timeout", "seconds in (0, 1e9], or None")


def _overrides(values, what):
    """{"key": value} or ["key=value", ...] as ["key=value", ...]."""
    if values is None:
        return []
    if isinstance(values, dict):
        return [f"{k}={_text(v)}" for k, v in values.items()]
    expected = "a dict {key: value} or a list of 'key=value'"
    if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
        raise _bad(what, values, expected)
    return [str(v) for v in values]


class Scenario:
    """A scenario file with overrides, checked as the command line checks it.

    ``set``: {key: value} (or ["key=value"]) applied after the file, as ``--set``;
    ``randomize``: {key: "uniform(0, 0.4)"} (or ["key=dist"]) drawn per episode in batches and
    sweeps, as ``--randomize``. Raises InputError naming the file, line, key, value and what
    was expected."""

    def __init__(self, path, set=None, randomize=None):  # noqa: A002 (the CLI's name)
        self.path = os.fspath(path)
        self.sets = _overrides(set, "set")
        self.randomize = _overrides(randomize, "randomize")
        info = _core.check_scenario(self.path, self.sets)
        self.controller = info["controller"]
        self.duration = info["duration"]
        self.seed = info["seed"]
        self.dt = info["dt"]
        self.outer_loop_rate = info["outer_loop_rate"]

    def updated(self, set=None, randomize=None):  # noqa: A002
        """This scenario with more overrides (later ones win)."""
        s = Scenario.__new__(Scenario)
        s.__init__(self.path, self.sets + _overrides(set, "set"),
                   self.randomize + _overrides(randomize, "randomize"))
        return s

    def __repr__(self):
        return f"Scenario({self.path!r}, set={self.sets!r}, randomize={self.randomize!r})"


def _scenario(scenario):
    return scenario if isinstance(scenario, Scenario) else Scenario(scenario)


def _controller(sets, controller):
    """The overrides and the Python controller (or None) for `controller`: None (the
    scenario's), a name of a built-in controller, or a Python controller / factory."""
    if controller is None:
        return sets, None
    if isinstance(controller, str):
        return sets + ["controller.name=" + controller], None
    if not hasattr(controller, "update") and not callable(controller):
        raise _bad("controller", controller,
                   "a controller name, an object with reset() and update(observation, "
                   "reference), or a class / callable that makes one")
    return sets + ["controller.name=external"], controller


def _call_text(name, **kwargs):
    shown = ", ".join(f"{k}={v!r}" for k, v in kwargs.items() if v is not None)
    return [f"python: deltabench.{name}({shown})"]


def _read_csv(path):
    import pandas as pd
    frame = pd.read_csv(path, float_precision="round_trip", keep_default_na=False,
                        na_values=["nan", "-nan"])
    for col in frame.columns:
        if frame[col].dtype == object:
            frame[col] = frame[col].astype(str)
    return frame


# ---------------------------------------------------------------- run

@dataclass
class RunResult:
    """One episode: ``summary`` is summary.json as a dict (seed, status, reason, metrics in SI
    units); ``telemetry`` the telemetry columns (named as in telemetry.csv's header) as numpy
    arrays; ``out`` the directory the files were written to (None: none kept)."""

    summary: Dict[str, Any]
    telemetry: Dict[str, np.ndarray]
    controller: str
    wall_s: float
    out: Optional[str] = None

    @property
    def status(self):
        return self.summary["status"]

    @property
    def reason(self):
        return self.summary["reason"]

    @property
    def metrics(self):
        return self.summary["metrics"]

    def telemetry_frame(self):
        """The telemetry as a pandas DataFrame (the columns of telemetry.csv)."""
        import pandas as pd
        return pd.DataFrame(self.telemetry)


def run(scenario, seed=None, events=(), controller=None, duration=None, out=None,
        telemetry=True, timeout=None):
    """Flies one episode, as ``deltabench run``: ``seed`` (default: episode.seed), ``events``
    (["2.0 payload.release", ...], after the scenario's, as ``--event``), ``controller`` (a
    built-in name or a Python controller), ``duration`` [s], ``timeout`` [s] (the episode's
    wall-clock limit, as ``--episode-timeout``; None: max(60 s, 20 x episode.duration)).
    With ``out`` writes telemetry.csv, summary.json and manifest.json there, byte for byte
    what the command writes for the same configuration, under the command's lock and only
    into a directory of a run. ``telemetry=False`` (without ``out``) records no time series:
    only the summary.

    The episode flies in a process of its own, forked from this one, as the command's does:
    a Python controller's update() runs there, on the interpreter's copy (the object in
    this process is not changed by the flight). A crash, an exit (even ``os._exit(0)``) or
    a hang there raises BenchError, with nothing written; Ctrl-C raises KeyboardInterrupt."""
    scenario = _scenario(scenario)
    seed = _seed(seed)
    duration = _real(duration, "duration", "a number of seconds")
    limit = _timeout(timeout)
    events = _texts(events, "events")
    out = _out(out)
    telemetry = _flag(telemetry, "telemetry")
    sets, py_controller = _controller(list(scenario.sets), controller)
    if duration is not None:
        sets.append("episode.duration=" + _text(duration))
    if seed is not None:
        sets.append("episode.seed=" + str(seed))
    cmdline = _call_text("run", scenario=scenario.path, seed=seed, duration=duration,
                         timeout=timeout)
    if out is None and not telemetry:
        r = _core.run(scenario.path, sets, events, py_controller, "", cmdline, limit)
        return RunResult(summary=r["summary"], telemetry={}, controller=r["controller"],
                         wall_s=r["wall_s"])
    with tempfile.TemporaryDirectory(prefix="deltabench-run-") as tmp:
        directory = out if out is not None else tmp
        r = _core.run(scenario.path, sets, events, py_controller, directory, cmdline, limit)
        frame = _read_csv(os.path.join(directory, "telemetry.csv"))
    series = {c: frame[c].to_numpy() for c in frame.columns}
    return RunResult(summary=r["summary"], telemetry=series, controller=r["controller"],
                     wall_s=r["wall_s"], out=out)


# ---------------------------------------------------------------- batch and sweep

@dataclass
class BatchResult:
    """A batch: ``episodes`` is episodes.csv as a DataFrame (one row per episode: index, seed,
    drawn parameters, metrics, status, reason), ``summary`` summary.json as a dict."""

    episodes: Any
    summary: Dict[str, Any]
    report: Dict[str, Any]
    out: Optional[str] = None


def _batch_args(scenario, controller, seed, episodes, jobs, telemetry, out, resume, timeout):
    """The arguments of batch and sweep, each of the type the command's option takes."""
    scenario = _scenario(scenario)
    episodes = _integer(episodes, "episodes", "an integer >= 1")
    jobs = _integer(jobs, "jobs", "an integer >= 0 (0: every core)")
    seed = _seed(seed)
    if not isinstance(telemetry, str):
        raise _bad("telemetry", telemetry, "none, failed, all or first:K")
    out = _out(out)
    resume = _flag(resume, "resume")
    limit = _timeout(timeout)
    sets, py_controller = _controller(list(scenario.sets), controller)
    return scenario, sets, py_controller, seed, episodes, jobs, telemetry, out, resume, limit


def batch(scenario, episodes, jobs=0, seed=None, controller=None, out=None, resume=False,
          telemetry="none", timeout=None):
    """N seeded episodes on worker processes, as ``deltabench batch`` (the scenario's
    ``randomize`` drawn per episode; ``jobs`` = 0: every core; ``seed``: the master seed,
    default episode.seed; ``timeout``: each episode's wall-clock limit [s], as
    ``--episode-timeout``). Writes episodes.csv, summary.json, summary.md and manifest.json
    to ``out`` (a temporary directory when None), byte for byte the command's episodes.csv.
    A Python controller flies on every worker; its exception is that episode's row.
    Episodes lost to the bench or the machine (a worker killed from outside, a full disk,
    Ctrl-C) raise BenchError, as the command exits 1: ``resume=True`` flies them again."""
    scenario, sets, py_controller, seed, episodes, jobs, telemetry, out, resume, limit = \
        _batch_args(scenario, controller, seed, episodes, jobs, telemetry, out, resume, timeout)
    cmdline = _call_text("batch", scenario=scenario.path, episodes=episodes, seed=seed)
    with tempfile.TemporaryDirectory(prefix="deltabench-batch-") as tmp:
        directory = out if out is not None else os.path.join(tmp, "batch")
        report = _core.batch(scenario.path, sets, scenario.randomize, py_controller, directory,
                             episodes, jobs, seed, resume, telemetry, cmdline, limit)
        frame = _read_csv(os.path.join(directory, "episodes.csv"))
        summary_path = os.path.join(directory, "summary.json")
        summary = json.load(open(summary_path)) if os.path.exists(summary_path) else {}
    return BatchResult(episodes=frame, summary=summary, report=report, out=out)


@dataclass
class SweepResult:
    """A sweep: ``table`` is sweep.csv (one row per cell and metric: mean, std, percentiles,
    CI, failure rate), ``episodes`` every cell's episodes.csv with the cell's coordinates as
    columns, ``paired`` paired.csv, ``text`` the table the command prints."""

    table: Any
    episodes: Any
    paired: Any
    text: str
    out: Optional[str] = None


def _axis_text(key, values):
    if isinstance(values, str):
        return f"{key}={values}"
    return f"{key}=" + ",".join(_text(v) for v in values)


def sweep(scenario, axes, episodes, jobs=0, seed=None, metrics=("base_rmse", "base_max_error",
          "ee_rmse"), compare=None, controller=None, out=None, resume=False, telemetry="none",
          timeout=None):
    """A grid of batches over the swept keys, as ``deltabench sweep``: ``axes`` is
    {key: [values]} or {key: "a:step:b"}, first key slowest; every cell runs the same master
    seed (common random numbers). A Python controller may be one of the values of the
    "controller" axis (it flies as controller.name = external), or ``controller`` for every
    cell. Writes OUT/cells/, sweep.csv, sweep.md, paired.csv, the plots (with gnuplot) and
    manifest.json. ``timeout`` and lost episodes as in batch()."""
    import pandas as pd
    scenario, sets, py_controller, seed, episodes, jobs, telemetry, out, resume, limit = \
        _batch_args(scenario, controller, seed, episodes, jobs, telemetry, out, resume, timeout)
    metrics = _texts(metrics, "metrics")
    if compare is not None and not isinstance(compare, str):
        raise _bad("compare", compare, "a key, or None")
    axis_texts = []
    for key, values in dict(axes).items():
        if key in ("controller", "controller.name") and not isinstance(values, str):
            names = []
            for v in values:
                if isinstance(v, str):
                    names.append(v)
                    continue
                if py_controller is not None and v is not py_controller:
                    raise ValueError("sweep: one Python controller per sweep (it flies as "
                                     "controller.name = external)")
                py_controller = v
                names.append("external")
            values = names
        axis_texts.append(_axis_text(key, values))
    cmdline = _call_text("sweep", scenario=scenario.path, axes=axis_texts, episodes=episodes,
                         seed=seed)
    with tempfile.TemporaryDirectory(prefix="deltabench-sweep-") as tmp:
        directory = out if out is not None else os.path.join(tmp, "sweep")
        r = _core.sweep(scenario.path, sets, scenario.randomize, axis_texts, metrics,
                        compare or "", py_controller, directory, episodes, jobs, seed,
                        resume, telemetry, cmdline, limit)
        table = _read_csv(os.path.join(directory, "sweep.csv"))
        paired_path = os.path.join(directory, "paired.csv")
        paired = _read_csv(paired_path) if os.path.exists(paired_path) else pd.DataFrame()
        frames = []
        for dir_name, labels in r["cells"]:
            f = _read_csv(os.path.join(directory, "cells", dir_name, "episodes.csv"))
            for key, value in labels.items():
                f.insert(0, key, _number_or_text(value))
            frames.append(f)
        episodes_frame = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
    return SweepResult(table=table, episodes=episodes_frame, paired=paired, text=r["text"],
                       out=out)


def _number_or_text(value):
    try:
        return float(value)
    except ValueError:
        return value


# ---------------------------------------------------------------- the step API

class Box:
    """A box of real vectors (what Gymnasium calls spaces.Box): ``low``, ``high``, ``shape``,
    ``dtype`` and the name of each entry in ``fields``."""

    def __init__(self, low, high, fields):
        self.fields = tuple(fields)
        self.shape = (len(self.fields),)
        self.dtype = np.float64
        self.low = np.broadcast_to(np.asarray(low, dtype=np.float64), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=np.float64), self.shape).copy()

    def contains(self, x):
        x = np.asarray(x, dtype=np.float64)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def sample(self, rng):
        """A uniform draw where both bounds are finite, a standard normal elsewhere, from the
        numpy Generator ``rng`` (no global generator)."""
        finite = np.isfinite(self.low) & np.isfinite(self.high)
        x = rng.standard_normal(self.shape)
        x[finite] = rng.uniform(self.low[finite], self.high[finite])
        return np.clip(x, self.low, self.high)

    def __repr__(self):
        return f"Box(shape={self.shape}, fields={self.fields[:3]}...)"


class Simulator:
    """The episode stepped from Python, one outer-loop (controller) period per step, in the
    shape of a Gymnasium environment without depending on it::

        sim = deltabench.Simulator(scenario)
        obs = sim.reset(seed=1)
        while True:
            obs, info = sim.step(my_command(obs, sim.reference))
            if info["done"]:
                break

    ``reset(seed)`` builds a fresh episode (world, wind, sensors, estimator) and returns the
    observation of its first control tick; ``step(command)`` holds the command (a Command,
    an object or dict with its fields, or an array in COMMAND_FIELDS order) for one
    controller period of physics ticks through the shared rate loop and mixer, and returns
    the next observation and ``info``: t, truth (Truth), reference (Reference for the next
    observation), done, and once done the status, reason and summary (summary.json).
    Observations are what the controllers see (sensors and the state estimate), never the
    truth. ``observation_space`` and ``action_space`` are Boxes over the flat arrays
    (Observation.array(), Command.array())."""

    def __init__(self, scenario, events=()):
        scenario = _scenario(scenario)
        self.scenario = scenario
        self._sim = _core.Simulator(scenario.path, list(scenario.sets), [str(e) for e in events])
        self.observation_space = Box(-np.inf, np.inf, OBSERVATION_FIELDS)
        high = np.full(len(COMMAND_FIELDS), np.inf)
        low = -high
        low[0], high[0] = 0.0, self._sim.thrust_max
        self.action_space = Box(low, high, COMMAND_FIELDS)
        self.dt = self._sim.dt
        self.control_dt = self._sim.control_dt

    def reset(self, seed=None):
        return self._sim.reset(_seed(seed))

    def step(self, command):
        if isinstance(command, np.ndarray):
            command = Command.from_array(command)
        return self._sim.step(command)

    @property
    def reference(self):
        """The reference of the next control tick (what a controller's update gets)."""
        return self._sim.reference

    @property
    def trim_point(self):
        """The steady flight a trimmed start (``episode.start = trimmed``, the default in a
        mean wind) begins in, a TrimPoint, or None for a still-air start: pass it to your
        controller's ``trim`` so that it starts where the vehicle does, as ``run`` does."""
        return self._sim.trim_point

    @property
    def truth(self):
        return self._sim.truth

    @property
    def done(self):
        return self._sim.done
