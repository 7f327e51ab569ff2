"""The command's rules hold from Python: output directories (lock, kind, the same files
written the same way), the episode of run() in a process of its own with a time limit,
failures of the bench or the machine raised, Ctrl-C, and arguments checked as the command
checks its options."""

import fcntl
import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

import deltabench
from conftest import BUILD, ROOT, read_bytes
from pd_controller import PDController

CONFIG = "configs/hover_arm_payload.ini"
SHORT = {"episode.duration": 0.3, "episode.settle_time": 0.1}


def shim():
    path = os.environ.get("DELTABENCH_FAULT_SHIM", os.path.join(BUILD, "tests", "libfault_shim.so"))
    if not os.path.exists(path):
        pytest.skip("the fault shim is not built (tests/faults/fault_shim.c)")
    return path


def python(script, env=None, new_session=False):
    """Starts `script` in another interpreter (the module on its path), from the root."""
    paths = [os.path.dirname(os.path.dirname(deltabench.__file__)),
             os.path.join(ROOT, "examples", "python")]
    full = dict(os.environ, PYTHONPATH=os.pathsep.join(paths))
    full.update(env or {})
    return subprocess.Popen([sys.executable, "-c", textwrap.dedent(script)], cwd=ROOT, env=full,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=new_session)


def finish(p, timeout=120):
    out, err = p.communicate(timeout=timeout)
    return p.returncode, out, err


def wait_for(path, p, timeout=60):
    deadline = time.monotonic() + timeout
    while not os.path.exists(path):
        assert p.poll() is None, p.communicate()
        assert time.monotonic() < deadline, f"{path} never appeared"
        time.sleep(0.02)


def manifest_without_command_line(path):
    with open(path) as f:
        m = json.load(f)
    m.pop("command_line")
    return list(m.items())


# ---------------------------------------------------------------- run(out=DIR)

def test_run_writes_the_commands_run_directory(cli, tmp_path):
    """The same files, the same bytes (the manifest's command line aside: it records the
    call), the manifest's start record included."""
    cli("run", CONFIG, "--seed", "7", "--duration", "0.5", "--set", "payload.mass=0.3",
        "--out", str(tmp_path / "cli"))
    deltabench.run(deltabench.Scenario(CONFIG, set={"payload.mass": 0.3}), seed=7, duration=0.5,
                   out=tmp_path / "py")
    assert sorted(os.listdir(tmp_path / "py")) == sorted(os.listdir(tmp_path / "cli"))
    for name in ("telemetry.csv", "summary.json"):
        assert read_bytes(tmp_path / "py" / name) == read_bytes(tmp_path / "cli" / name), name
    py = manifest_without_command_line(tmp_path / "py" / "manifest.json")
    assert py == manifest_without_command_line(tmp_path / "cli" / "manifest.json")
    assert "start" in dict(py)


def logged_calls(env, command, tmp_path, name):
    """The renames and fsyncs under tmp_path of `command` (a Popen), as its paths below
    its own output directory."""
    rc, out, err = finish(command)
    assert rc == 0, err
    with open(env["DBFAULT_LOG"]) as f:
        return [line.replace(str(tmp_path / name), "DIR") for line in f.read().splitlines()]


@pytest.mark.parametrize("op", ["rename", "fsync"])
def test_run_renames_and_syncs_as_the_command(tmp_path, op):
    """Every rename of run(out=DIR) and every fsync (the files, then their directory after
    each rename) is the command's, in the command's order."""
    lib = shim()
    binary = os.environ.get("DELTABENCH_BINARY", os.path.join(BUILD, "bench", "deltabench"))
    calls = {}
    (tmp_path / "logs").mkdir()
    for name in ("cli", "py"):
        env = dict(os.environ, LD_PRELOAD=lib, DBFAULT_OP=op, DBFAULT_PATH=f"{tmp_path}/{name}*",
                   DBFAULT_NTH="0", DBFAULT_LOG=str(tmp_path / "logs" / name))
        if name == "cli":
            p = subprocess.Popen([binary, "run", CONFIG, "--seed", "3", "--duration", "0.3",
                                  "--out", str(tmp_path / name)], cwd=ROOT, env=env,
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        else:
            p = python(f"""
                import deltabench
                deltabench.run({CONFIG!r}, seed=3, duration=0.3, out={str(tmp_path / name)!r})
                """, env=env)
        calls[name] = logged_calls(env, p, tmp_path, name)
    assert calls["py"] == calls["cli"]
    # the record is written in DIR.partial beside DIR, which then takes DIR's place whole
    assert any(line.endswith("DIR.partial/telemetry.csv") for line in calls["cli"]) or op == "fsync"
    assert "rename DIR" in calls["cli"] or op == "fsync"  # the swap
    assert f"{op} DIR.partial" in calls["cli"] or op == "rename"  # synced after renames


def test_run_refuses_a_batch_directory_and_changes_nothing(tmp_path):
    scenario = deltabench.Scenario(CONFIG, set=SHORT)
    deltabench.batch(scenario, episodes=2, jobs=1, seed=1, out=tmp_path / "b")
    before = {n: read_bytes(tmp_path / "b" / n) for n in os.listdir(tmp_path / "b")
              if n != ".lock"}
    with pytest.raises(deltabench.InputError, match="holds the outputs of a batch"):
        deltabench.run(scenario, seed=1, out=tmp_path / "b")
    after = {n: read_bytes(tmp_path / "b" / n) for n in os.listdir(tmp_path / "b") if n != ".lock"}
    assert after == before


def test_run_takes_the_directorys_lock(tmp_path):
    out = tmp_path / "r"
    out.mkdir()
    with open(out / ".lock", "w") as holder:  # another command in DIR
        fcntl.flock(holder, fcntl.LOCK_EX | fcntl.LOCK_NB)
        holder.write("4242 deltabench batch\n")
        holder.flush()
        with pytest.raises(deltabench.InputError, match="in use by pid 4242"):
            deltabench.run(CONFIG, duration=0.2, out=out)
    assert sorted(os.listdir(out)) == [".lock"]
    deltabench.run(CONFIG, duration=0.2, out=out)  # free again
    assert "manifest.json" in os.listdir(out)


# ---------------------------------------------------------------- run(): a process of its own

class Sleeps(PDController):
    """The PD law that stops answering at t = 0.1 s."""

    name = "sleeps"

    def update(self, o, r):
        if o.t >= 0.1:
            time.sleep(3600)
        return super().update(o, r)


def test_a_controller_that_never_returns_is_stopped_at_the_timeout(tmp_path):
    start = time.monotonic()
    with pytest.raises(deltabench.BenchError, match=r"time limit of 1 s .*timeout="):
        deltabench.run(CONFIG, duration=0.5, controller=Sleeps(), timeout=1, out=tmp_path / "r")
    assert time.monotonic() - start < 60  # (not a timing figure: the test is not left hanging)
    assert not any(n in os.listdir(tmp_path / "r") for n in ("telemetry.csv", "summary.json",
                                                             "manifest.json"))


@pytest.mark.parametrize("how, message", [
    ("os._exit(0)", "exited with status 0 before it finished"),
    ("ctypes.string_at(0)", "killed by signal 11"),
])
def test_exit_and_crash_in_update_are_errors_of_the_call(tmp_path, how, message):
    """os._exit(0) or a segmentation fault in update() ends the episode's process, not the
    caller: run() raises BenchError naming how it ended, and the caller goes on."""
    p = python(f"""
        import ctypes, os
        import deltabench
        from pd_controller import PDController

        class Dies(PDController):
            def update(self, o, r):
                if o.t >= 0.1:
                    {how}
                return super().update(o, r)

        try:
            deltabench.run({CONFIG!r}, duration=0.3, controller=Dies(), out={str(tmp_path / "r")!r})
            print("returned")
        except deltabench.BenchError as e:
            print("BenchError:", e)
        print("still here")
        """)
    rc, out, err = finish(p)
    assert rc == 0, err
    assert "BenchError:" in out and message in out and "still here" in out, out + err
    assert sorted(os.listdir(tmp_path / "r")) == [".lock"]


def test_run_returns_the_childs_results():
    """The summary and the telemetry come back from the episode's process; the controller
    object itself is the caller's, not changed by the flight."""
    pd = PDController()
    r = deltabench.run(CONFIG, seed=2, duration=0.3, controller=pd, telemetry=False)
    assert r.status == "ok" and r.summary["seed"] == 2 and r.telemetry == {}
    with_series = deltabench.run(CONFIG, seed=2, duration=0.3, controller=pd)
    assert with_series.summary == r.summary and len(with_series.telemetry["t[s]"]) == 31


@pytest.mark.parametrize("to", ["group", "caller"])
def test_ctrl_c_during_run_raises_keyboard_interrupt(tmp_path, to):
    """Ctrl-C (SIGINT to the process group, as a terminal sends it, or to the caller alone)
    while an episode flies: KeyboardInterrupt in the caller, not an episode with status
    controller_error."""
    marker = tmp_path / "flying"
    p = python(f"""
        import os, time
        import deltabench
        from pd_controller import PDController

        class Waits(PDController):
            def update(self, o, r):
                if o.t >= 0.1:
                    open({str(marker)!r}, "w").close()
                    time.sleep(0.05)
                return super().update(o, r)

        try:
            r = deltabench.run({CONFIG!r}, duration=60, controller=Waits(), out={str(tmp_path / "r")!r})
            print("returned", r.status, r.reason)
        except KeyboardInterrupt:
            print("KeyboardInterrupt")
        """, new_session=True)
    wait_for(marker, p)
    (os.killpg if to == "group" else os.kill)(p.pid, signal.SIGINT)
    rc, out, err = finish(p)
    assert out.strip() == "KeyboardInterrupt", out + err
    assert sorted(os.listdir(tmp_path / "r")) == [".lock"]


# ---------------------------------------------------------------- batch(): failures raised

class KilledOnce(PDController):
    """The PD law; the first episode to reach t = 0.1 s has its worker killed (SIGKILL, as
    the out-of-memory killer does) unless MARKER exists."""

    name = "killed_once"

    def __init__(self, marker):
        super().__init__()
        self.marker = marker

    def update(self, o, r):
        if o.t >= 0.1 and not os.path.exists(self.marker):
            try:  # one worker only: the one that makes the marker
                os.close(os.open(self.marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
            except FileExistsError:
                return super().update(o, r)
            os.kill(os.getpid(), signal.SIGKILL)
        return super().update(o, r)


def test_a_batch_with_a_killed_worker_raises_and_resume_finishes_it(tmp_path):
    scenario = deltabench.Scenario(CONFIG, set=SHORT)
    marker = str(tmp_path / "killed")
    with pytest.raises(deltabench.BenchError, match=r"1 of 3 episodes were lost.*resume=True"):
        deltabench.batch(scenario, episodes=3, jobs=2, seed=5, controller=KilledOnce(marker),
                         out=tmp_path / "b")
    assert not os.path.exists(tmp_path / "b" / "summary.json")
    done = deltabench.batch(scenario, episodes=3, jobs=2, seed=5, controller=KilledOnce(marker),
                            out=tmp_path / "b", resume=True)
    assert done.summary and done.report["ran"] == 1
    deltabench.batch(scenario, episodes=3, jobs=2, seed=5, controller=KilledOnce(marker),
                     out=tmp_path / "whole")
    assert read_bytes(tmp_path / "b" / "episodes.csv") == read_bytes(tmp_path / "whole" / "episodes.csv")


def test_a_sweep_with_a_killed_worker_raises(tmp_path):
    scenario = deltabench.Scenario(CONFIG, set=SHORT)
    marker = str(tmp_path / "killed")
    with pytest.raises(deltabench.BenchError, match="resume=True"):
        deltabench.sweep(scenario, {"payload.mass": [0.0, 0.1]}, episodes=2, jobs=2, seed=5,
                         controller=KilledOnce(marker), metrics=["base_rmse"], out=tmp_path / "s")
    assert not os.path.exists(tmp_path / "s" / "sweep.csv")
    done = deltabench.sweep(scenario, {"payload.mass": [0.0, 0.1]}, episodes=2, jobs=2, seed=5,
                            controller=KilledOnce(marker), metrics=["base_rmse"],
                            out=tmp_path / "s", resume=True)
    assert len(done.episodes) == 4 and (done.episodes["status"] == "ok").all()


def test_a_batch_on_a_full_disk_raises(tmp_path):
    lib = shim()
    env = dict(os.environ, LD_PRELOAD=lib, DBFAULT_OP="write", DBFAULT_NTH="1",
               DBFAULT_PATH=f"{tmp_path}/b/telemetry/*", DBFAULT_ACTION="ENOSPC")
    p = python(f"""
        import deltabench
        try:
            b = deltabench.batch(deltabench.Scenario({CONFIG!r}, set={SHORT!r}), episodes=2,
                                 jobs=1, seed=1, out={str(tmp_path / "b")!r}, telemetry="all")
            print("returned", b.summary)
        except deltabench.BenchError as e:
            print("BenchError:", e)
        """, env=env)
    rc, out, err = finish(p)
    assert rc == 0, err
    assert out.startswith("BenchError:") and "bench_error" in out, out + err


def test_ctrl_c_during_a_batch_writes_no_row_that_resume_keeps(tmp_path):
    """Ctrl-C (SIGINT to the process group) while a Python controller flies on the workers:
    KeyboardInterrupt in the caller; the interrupted episodes are not controller_error rows
    (an interrupt is not a flight result): resume=True flies them, to the bytes of an
    uninterrupted batch."""
    marker = tmp_path / "flying"
    script = f"""
        import os, time
        import deltabench
        from pd_controller import PDController

        class Waits(PDController):
            name = "waits"

            def update(self, o, r):
                if o.t >= 0.1 and os.environ.get("WAIT"):
                    open({str(marker)!r}, "w").close()
                    time.sleep(0.05)
                return super().update(o, r)

        try:
            b = deltabench.batch(deltabench.Scenario({CONFIG!r}, set={SHORT!r}), episodes=4,
                                 jobs=2, seed=2, controller=Waits(), out=OUT, resume=RESUME)
            print("returned", b.report)
        except KeyboardInterrupt:
            print("KeyboardInterrupt")
        """
    p = python(script.replace("OUT", repr(str(tmp_path / "b"))).replace("RESUME", "False"),
               env={"WAIT": "1"}, new_session=True)
    wait_for(marker, p)
    os.killpg(p.pid, signal.SIGINT)
    rc, out, err = finish(p)
    assert out.strip() == "KeyboardInterrupt", out + err
    rows = (tmp_path / "b" / "episodes.csv").read_text()
    assert "controller_error" not in rows and "KeyboardInterrupt" not in rows
    for out_dir, resume in (("b", "True"), ("whole", "False")):
        rc, out, err = finish(python(script.replace("OUT", repr(str(tmp_path / out_dir)))
                                     .replace("RESUME", resume)))
        assert out.startswith("returned"), out + err
    assert read_bytes(tmp_path / "b" / "episodes.csv") == read_bytes(tmp_path / "whole" / "episodes.csv")


# ---------------------------------------------------------------- arguments

@pytest.mark.parametrize("call, key", [
    (lambda: deltabench.run(CONFIG, seed=1.7, duration=0.1), "seed"),
    (lambda: deltabench.run(CONFIG, seed="3", duration=0.1), "seed"),
    (lambda: deltabench.run(CONFIG, seed=True, duration=0.1), "seed"),
    (lambda: deltabench.run(CONFIG, seed=-1, duration=0.1), "seed"),
    (lambda: deltabench.run(CONFIG, seed=2**64, duration=0.1), "seed"),
    (lambda: deltabench.run(CONFIG, duration="1"), "duration"),
    (lambda: deltabench.run(CONFIG, duration=0.1, timeout="5"), "timeout"),
    (lambda: deltabench.run(CONFIG, duration=0.1, timeout=-1), "timeout"),
    (lambda: deltabench.run(CONFIG, duration=0.1, events="0.05 payload.release"), "events"),
    (lambda: deltabench.run(CONFIG, duration=0.1, events=[0.05]), "events"),
    (lambda: deltabench.run(CONFIG, duration=0.1, out=3), "out"),
    (lambda: deltabench.run(CONFIG, duration=0.1, telemetry="no"), "telemetry"),
    (lambda: deltabench.batch(CONFIG, episodes=2.5), "episodes"),
    (lambda: deltabench.batch(CONFIG, episodes="2"), "episodes"),
    (lambda: deltabench.batch(CONFIG, episodes=2, jobs=1.5), "jobs"),
    (lambda: deltabench.batch(CONFIG, episodes=2, seed=1.0), "seed"),
    (lambda: deltabench.batch(CONFIG, episodes=2, resume="yes"), "resume"),
    (lambda: deltabench.batch(CONFIG, episodes=2, telemetry=1), "telemetry"),
    (lambda: deltabench.batch(CONFIG, episodes=2, timeout=[1]), "timeout"),
    (lambda: deltabench.sweep(CONFIG, {"payload.mass": [0, 0.1]}, episodes=1, seed=0.5), "seed"),
    (lambda: deltabench.sweep(CONFIG, {"payload.mass": [0, 0.1]}, episodes=1.0), "episodes"),
    (lambda: deltabench.Simulator(CONFIG).reset(seed=1.7), "seed"),
    (lambda: deltabench.batch(CONFIG, episodes=1, controller=42), "controller"),
    (lambda: deltabench.Scenario(CONFIG, set="payload.mass=0.1"), "set"),
])
def test_bad_arguments_are_input_errors_naming_the_argument(call, key, tmp_path, monkeypatch):
    monkeypatch.setattr(deltabench.tempfile, "tempdir", str(tmp_path))
    with pytest.raises(deltabench.InputError) as info:
        call()
    assert info.value.key == key and str(info.value).startswith(key), str(info.value)
    assert os.listdir(tmp_path) == []  # raised before anything was written


def test_a_numpy_integer_is_a_seed():
    import numpy as np
    a = deltabench.run(CONFIG, seed=np.uint64(2**64 - 1), duration=0.1, telemetry=False)
    assert a.summary["seed"] == 2**64 - 1
