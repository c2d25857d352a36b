"""Shared fixtures: the repository, the `dhd` command line to compare with, and a scene of settling spheres."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli():
    """Runs the `dhd` binary (DHD_BIN, or the repository's release build, built if missing): returns
    (exit code, stdout + stderr)."""
    binary = os.environ.get("DHD_BIN") or str(ROOT / "target" / "release" / "dhd")
    if not os.path.exists(binary):
        if shutil.which("cargo") is None:
            pytest.skip("no dhd binary to compare with: set DHD_BIN or build it with cargo build --release")
        subprocess.run(["cargo", "build", "--release", "--bin", "dhd"], cwd=ROOT, check=True)

    def run(*args):
        p = subprocess.run([binary, *map(str, args)], capture_output=True, text=True, cwd=ROOT)
        return p.returncode, p.stdout + p.stderr

    return run


SETTLING = """
# three unequal glass spheres settling, non-Brownian, overdamped
[fluid]
viscosity = 1.0e-3
density = 1000.0
[gravity]
acceleration = [0.0, 0.0, -9.81]
[hydrodynamics]
model = "{model}"
[integrator]
scheme = "overdamped"
dt = 1.0e-3
steps = 50
[output]
every = 1
[[particles]]
position = [0.0, 0.0, 0.0]
radius = 1.0e-5
density = 2500.0
[[particles]]
position = [2.3e-5, 0.0, 0.4e-5]
radius = 1.2e-5
density = 2500.0
[[particles]]
position = [0.5e-5, 2.1e-5, -0.3e-5]
radius = 0.8e-5
density = 2500.0
"""


@pytest.fixture
def settling(tmp_path):
    """Writes the settling scene with `model` and returns its path."""

    def write(model="rpy+lubrication"):
        path = tmp_path / f"settling_{model.replace('+', '_')}.toml"
        path.write_text(SETTLING.format(model=model))
        return path

    return write
