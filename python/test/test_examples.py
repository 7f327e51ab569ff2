"""The Python examples run as documented (short settings)."""

import os
import subprocess
import sys

from conftest import ROOT


def test_sweep_analysis_draws_the_figure(tmp_path):
    out = tmp_path / "sweep"
    p = subprocess.run(
        [sys.executable, "examples/python/sweep_analysis.py", "--episodes", "2", "--duration",
         "0.5", "--settle-time", "0.2", "--masses", "0:0.2:0.2", "--jobs", "2", "--python-pd", "--out", str(out)],
        cwd=ROOT, capture_output=True, text=True, env=dict(os.environ, MPLBACKEND="Agg"))
    assert p.returncode == 0, p.stderr
    with open(out / "sweep_payload_mass.png", "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    lines = p.stdout.splitlines()
    assert lines[0].split() == ["controller", "eso", "ndob", "ndob_hpf", "python_pd"]
    assert [line.split()[0] for line in lines[2:4]] == ["0.0", "0.2"]
    assert "16 episodes" in p.stdout  # 2 masses x 4 controllers x 2 episodes


def test_pd_example_matches_the_plugin(plugin):
    p = subprocess.run(
        [sys.executable, "examples/python/pd_controller.py", "--plugin", plugin, "--duration",
         "1"], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    largest = float(p.stdout.strip().splitlines()[-1].split(":")[1])
    assert largest <= 1e-9
