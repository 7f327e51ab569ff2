"""Shared set-up of the Python tests: the deltabench command and the example plug-in of the
same build (CTest passes their paths), the repository root as working directory."""

import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.path.join(ROOT, "build", "release")
sys.path.insert(0, os.path.join(ROOT, "examples", "python"))
if not any(os.path.exists(os.path.join(p, "deltabench", "__init__.py")) for p in sys.path if p):
    sys.path.insert(0, os.path.join(BUILD, "python"))


@pytest.fixture(scope="session")
def cli():
    """Runs the deltabench command; returns the completed process."""
    binary = os.environ.get("DELTABENCH_BINARY", os.path.join(BUILD, "bench", "deltabench"))

    def run(*args, check=True):
        p = subprocess.run([binary, *args], cwd=ROOT, capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"deltabench {' '.join(args)}: exit {p.returncode}\n{p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def plugin():
    return os.environ.get("DELTABENCH_EXAMPLE_PLUGIN",
                          os.path.join(BUILD, "examples", "controller_plugin", "libpd_controller.so"))


@pytest.fixture(autouse=True)
def at_root(monkeypatch):
    monkeypatch.chdir(ROOT)


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()
