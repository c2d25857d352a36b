"""A settling doublet from Python: the velocity of two equal spheres falling along their line of centres,
from `dhd.velocities` with three models and from a stepped scene, against the exact solution of Stimson &
Jeffery (1926), and a matplotlib plot.

    pip install . matplotlib
    python examples/python/settling_doublet.py [--out settling_doublet.png]
"""

import argparse

import numpy as np

import dhd

MU, RHO_F = 1.0e-3, 1000.0  # water, Pa s and kg/m^3
A, RHO = 1.0e-5, 2500.0  # glass spheres, m and kg/m^3
G = 9.81
WEIGHT = 4 / 3 * np.pi * A**3 * (RHO - RHO_F) * G  # buoyant weight, N
STOKES = WEIGHT / (6 * np.pi * MU * A)  # one sphere's settling velocity, m/s


def doublet_velocity(r_over_a, model):
    """Settling velocity (m/s) of the vertical doublet at centre distance r_over_a radii."""
    x = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, r_over_a * A]])
    f = np.array([[0.0, 0.0, -WEIGHT]] * 2)
    u, _ = dhd.velocities(x, A, MU, f, model=model)
    return -u[:, 2].mean()


def stepped_velocity(r_over_a):
    """The same doublet as a scene (rpy+lubrication, drag-implicit, dt = 20 relaxation times), stepped:
    its mean velocity over 10 steps after the first."""
    scene = dhd.Scene(
        {
            "fluid": {"viscosity": MU, "density": RHO_F},
            "gravity": {"acceleration": [0.0, 0.0, -G]},
            "hydrodynamics": {"model": "rpy+lubrication"},
            "integrator": {"scheme": "drag-implicit", "dt": 1e-3, "steps": 11},
            "particles": [
                {"position": [0.0, 0.0, 0.0], "radius": A, "density": RHO},
                {"position": [0.0, 0.0, r_over_a * A], "radius": A, "density": RHO},
            ],
        }
    )
    sim = scene.simulation()
    sim.step()
    z0, t0 = sim.positions[:, 2].mean(), sim.time
    sim.step(10)
    return -(sim.positions[:, 2].mean() - z0) / (sim.time - t0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="settling_doublet.png", help="the plot (PNG)")
    args = parser.parse_args()

    distances = np.concatenate([2 + np.geomspace(1e-3, 1, 14), np.linspace(3.2, 10, 12)])
    exact = np.array([1 / dhd.stimson_jeffery(r) for r in distances])
    models = ["rpy", "rpy+lubrication", "multiblob"]
    speed = {m: np.array([doublet_velocity(r, m) for r in distances]) / STOKES for m in models}

    print(f"one sphere settles at {STOKES:.4e} m/s; the doublet's velocity in units of it:")
    print(f"{'r/a':>8} {'exact':>8} " + " ".join(f"{m:>16}" for m in models))
    for k in range(0, len(distances), 3):
        print(f"{distances[k]:8.4f} {exact[k]:8.5f} " + " ".join(f"{speed[m][k]:16.5f}" for m in models))
    for m in models:
        print(f"{m}: largest relative error {np.abs(speed[m] / exact - 1).max():.2e}")

    stepped = stepped_velocity(3.0) / STOKES
    analytic = 1 / dhd.stimson_jeffery(3.0)
    print(f"stepped scene at r = 3 a: {stepped:.6f} of Stokes against the exact {analytic:.6f} ({stepped / analytic - 1:+.1e})")
    # rpy+lubrication of two spheres is their exact resistance within the lubrication cutoff (r < 6 a), to the
    # series' truncation (1e-4, docs/validation.md, two_spheres); the stepped velocity also carries the lag of
    # its first steps (drag-implicit: the velocity relaxes by tau / (tau + dt) = 0.05 a step)
    assert abs(stepped / analytic - 1) < 1e-3
    near = distances < 6
    assert np.abs(speed["rpy+lubrication"][near] / exact[near] - 1).max() < 1e-4

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(distances, exact, "k-", lw=2, label="exact (Stimson & Jeffery 1926)")
    for m, style in zip(models, ["o", "s", "^"]):
        ax.plot(distances, speed[m], style, mfc="none", label=f"dhd.velocities, {m}")
    ax.plot([3.0], [stepped], "r*", ms=12, label="stepped scene, rpy+lubrication")
    ax.set_xlabel("centre distance r / a")
    ax.set_ylabel("settling velocity / Stokes velocity")
    ax.set_title("A doublet settling along its line of centres")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"plot: {args.out}")


if __name__ == "__main__":
    main()
