"""dhd.Simulation and dhd.run against `dhd run`: the same scene and seed give the same numbers, bit for bit."""

import _thread
import json
import threading

import numpy as np
import pytest

import dhd
from conftest import ROOT

PAIR = ROOT / "configs" / "brownian_pair.toml"
FILES = ["trajectory.xyz", "observables.csv", "scene.resolved.toml"]


def test_run_writes_what_the_command_line_writes(cli, tmp_path):
    sets = ["integrator.steps=2000", "output.every=100"]
    code, text = cli("run", PAIR, "--out", tmp_path / "cli", *[a for s in sets for a in ("--set", s)])
    assert code == 0, text
    summary = dhd.run(dhd.Scene.from_toml(PAIR, sets=sets), tmp_path / "py")
    assert summary["steps"] == 2000 and summary["frames"] == 21
    for name in FILES:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    info = json.loads((tmp_path / "py" / "run.json").read_text())
    assert info["status"] == "completed" and info["scene"] == str(PAIR)


def test_stepping_gives_the_runs_trajectory(cli, tmp_path):
    """sim.step(n) from Python and the last frame of `dhd run`: equal to the last bit, and the arrays'
    shapes and units (positions in m, time in s)."""
    code, text = cli("run", PAIR, "--out", tmp_path, "--set", "integrator.steps=3000")
    assert code == 0, text
    last = dhd.read_trajectory(tmp_path)
    sim = dhd.Scene.from_toml(PAIR).simulation()
    sim.step(1000)
    sim.step(2000)
    assert sim.timestep == 3000 and len(sim) == 2
    assert sim.time == last.time[-1]
    for name in ["positions", "velocities", "angular_velocities", "orientations"]:
        value = getattr(sim, name)
        assert value.shape == (2, 4 if name == "orientations" else 3), name
        assert np.array_equal(value, getattr(last, name)[-1]), name
    assert np.array_equal(sim.radii, [1e-6, 0.5e-6])
    assert np.allclose(np.linalg.norm(sim.orientations, axis=1), 1, atol=1e-12)
    # copies: stepping changes no array already handed out
    before = sim.positions
    kept = before.copy()
    sim.step()
    assert np.array_equal(before, kept) and not np.array_equal(sim.positions, kept)


def test_trajectory_shapes(tmp_path):
    dhd.run(dhd.Scene.from_toml(PAIR, sets=["integrator.steps=500", "output.every=100"]), tmp_path)
    t = dhd.read_trajectory(tmp_path / "trajectory.xyz")
    assert len(t) == 6 and t.positions.shape == (6, 2, 3) and t.orientations.shape == (6, 2, 4)
    assert np.array_equal(t.step, [0, 100, 200, 300, 400, 500])
    assert t.radii.shape == (6, 2) and t.forces.shape == (6, 2, 3)


def interrupt_after(seconds):
    """Ctrl-C as the terminal sends it, `seconds` from now."""
    threading.Timer(seconds, _thread.interrupt_main).start()


def test_ctrl_c_stops_a_long_step_cleanly():
    sim = dhd.Scene.from_toml(PAIR).simulation()
    interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        sim.step(10**12)
    done = sim.timestep
    assert 0 < done < 10**12
    sim.step(5)
    assert sim.timestep == done + 5


def test_ctrl_c_in_a_run_writes_a_checkpoint_and_resume_finishes_it(cli, tmp_path):
    sets = ["integrator.steps=2000000", "output.every=100000"]
    scene = dhd.Scene.from_toml(PAIR, sets=sets)
    interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        dhd.run(scene, tmp_path / "py")
    info = json.loads((tmp_path / "py" / "run.json").read_text())
    assert info["status"].startswith("interrupted after step")
    assert (tmp_path / "py" / "checkpoint.json").exists()
    dhd.run(scene, tmp_path / "py", resume=True)
    code, text = cli("run", PAIR, "--out", tmp_path / "cli", *[a for s in sets for a in ("--set", s)])
    assert code == 0, text
    for name in FILES[:2]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_a_numerical_failure_is_a_simulation_error():
    """An explicit step far beyond its stability limit: the error names the step; the state stays finite."""
    scene = dhd.Scene.from_toml(
        ROOT / "configs" / "settling_doublet.toml", sets=['integrator.scheme="explicit"', "integrator.dt=1.0"]
    )
    sim = scene.simulation()
    with pytest.raises(dhd.SimulationError, match="step"):
        sim.step(100)
    assert np.isfinite(sim.positions).all()


def test_simulations_step_on_threads_of_their_own():
    """The GIL is released while stepping: two simulations on two Python threads give what each gives alone."""
    scene = dhd.Scene.from_toml(PAIR)
    alone = scene.simulation()
    alone.step(3000)
    sims = [scene.simulation(), scene.with_sets(["integrator.seed=2"]).simulation()]
    threads = [threading.Thread(target=s.step, args=(3000,)) for s in sims]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.array_equal(sims[0].positions, alone.positions)
    assert not np.array_equal(sims[1].positions, alone.positions)


def test_the_example_runs_and_meets_its_checks(tmp_path):
    """examples/python/settling_doublet.py, as a user runs it (its own assertions against Stimson-Jeffery)."""
    import subprocess
    import sys

    pytest.importorskip("matplotlib")
    out = tmp_path / "doublet.png"
    script = ROOT / "examples" / "python" / "settling_doublet.py"
    p = subprocess.run([sys.executable, script, "--out", out], capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "rpy+lubrication: largest relative error" in p.stdout and out.stat().st_size > 10000


def test_h5md_trajectory_is_the_xyz_one(cli, tmp_path):
    """read_trajectory(format="h5md") on a run of the command line built with the hdf5 feature (`.ci/run` runs
    this after that build; the default build refuses the format and the test is skipped)."""
    pytest.importorskip("h5py")
    code, text = cli(
        "run", PAIR, "--out", tmp_path, "--set", 'output.format=["xyz","csv","h5md"]', "--set", "integrator.steps=300",
        "--set", "output.every=100",
    )
    if code != 0 and "needs the hdf5 feature" in text:
        pytest.skip("the dhd binary is built without the hdf5 feature")
    assert code == 0, text
    xyz, h5 = dhd.read_trajectory(tmp_path), dhd.read_trajectory(tmp_path, format="h5md")
    assert np.array_equal(xyz.time, h5.time) and np.array_equal(xyz.step, h5.step)
    for name in ["positions", "radii", "velocities", "angular_velocities", "orientations", "forces"]:
        assert np.array_equal(getattr(xyz, name), getattr(h5, name)), name


def test_trajectory_of_rigid_bodies_and_a_frame_cut_short(tmp_path):
    """The integer body column, and a killed run's last, partial frame dropped."""
    scene = dhd.Scene.from_toml(ROOT / "configs" / "settling_rigid_trimer.toml", sets=["integrator.steps=20", "output.every=10"])
    dhd.run(scene, tmp_path)
    t = dhd.read_trajectory(tmp_path)
    assert t.bodies.dtype == np.int64 and t.bodies.shape == (3, len(scene)) and (t.bodies >= 0).all()
    path = tmp_path / "trajectory.xyz"
    text = path.read_text()
    path.write_text(text[: len(text) - 200])
    cut = dhd.read_trajectory(path)
    assert len(cut) == 2 and np.array_equal(cut.positions, t.positions[:2])
