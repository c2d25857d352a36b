"""dhd.mobility, dhd.resistance, dhd.velocities: against an RPY tensor written out here, against each
other, and against the command line's velocities."""

import numpy as np
import pytest

import dhd

MU = 1.0e-3


def random_spheres(n, seed):
    """n unequal spheres (0.5-1.5 um), none overlapping, in a box a few radii wide."""
    rng = np.random.default_rng(seed)
    x, a = [], []
    while len(x) < n:
        p, r = rng.uniform(-4e-6, 4e-6, 3), rng.uniform(0.5e-6, 1.5e-6)
        if all(np.linalg.norm(p - q) > r + s for q, s in zip(x, a)):
            x.append(p)
            a.append(r)
    return np.array(x), np.array(a)


def cross(e):
    """[e]x: the matrix of v -> e x v."""
    return np.array([[0, -e[2], e[1]], [e[2], 0, -e[0]], [-e[1], e[0], 0]])


def rpy(x, a, mu):
    """The RPY grand mobility of non-overlapping spheres (Rotne & Prager 1969; unequal radii as in Zuk et
    al. 2014), written out independently: the velocity of sphere i from a force on j is
    `(1/(8 pi mu r)) [(1 + (a_i^2 + a_j^2)/(3 r^2)) I + (1 - (a_i^2 + a_j^2)/r^2) e e]` with e = (x_i - x_j)/r;
    a rotlet's velocity `T_j x e / (8 pi mu r^2)` and a stokeslet's vorticity `F_j x e / (8 pi mu r^2)`;
    rotation from a torque `(3 e e - I) / (16 pi mu r^3)`."""
    n = len(x)
    m = np.zeros((6 * n, 6 * n))
    for i in range(n):
        m[6 * i : 6 * i + 3, 6 * i : 6 * i + 3] = np.eye(3) / (6 * np.pi * mu * a[i])
        m[6 * i + 3 : 6 * i + 6, 6 * i + 3 : 6 * i + 6] = np.eye(3) / (8 * np.pi * mu * a[i] ** 3)
        for j in range(n):
            if i == j:
                continue
            d = x[i] - x[j]
            r = np.linalg.norm(d)
            e = d / r
            s = a[i] ** 2 + a[j] ** 2
            ee = np.outer(e, e)
            tt = ((1 + s / (3 * r * r)) * np.eye(3) + (1 - s / (r * r)) * ee) / (8 * np.pi * mu * r)
            rt = -cross(e) / (8 * np.pi * mu * r * r)  # v -> v x e
            rr = (3 * ee - np.eye(3)) / (16 * np.pi * mu * r**3)
            m[6 * i : 6 * i + 3, 6 * j : 6 * j + 3] = tt
            m[6 * i : 6 * i + 3, 6 * j + 3 : 6 * j + 6] = rt
            m[6 * i + 3 : 6 * i + 6, 6 * j : 6 * j + 3] = rt
            m[6 * i + 3 : 6 * i + 6, 6 * j + 3 : 6 * j + 6] = rr
    return m


def own(a):
    """The square roots of each sphere's own mobilities, 6N."""
    return np.concatenate([[1 / np.sqrt(6 * np.pi * MU * r)] * 3 + [1 / np.sqrt(8 * np.pi * MU * r**3)] * 3 for r in a])


def scaled(m, a):
    """A mobility in units of each sphere's own (so translation and rotation blocks weigh alike)."""
    return m / np.outer(own(a), own(a))


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_rpy_mobility_is_the_tensor_written_out(seed):
    x, a = random_spheres(5, seed)
    m = dhd.mobility(x, a, MU, model="rpy")
    assert m.shape == (30, 30) and m.dtype == np.float64
    # round-off: the mobility comes back through its Cholesky factor, L L^T
    assert np.abs(scaled(m - rpy(x, a, MU), a)).max() < 1e-13
    assert np.array_equal(m, m.T)


def test_free_draining_is_stokes_drag():
    x, a = random_spheres(3, 4)
    m = dhd.mobility(x, a, MU, model="free-draining")
    d = np.concatenate([[1 / (6 * np.pi * MU * r)] * 3 + [1 / (8 * np.pi * MU * r**3)] * 3 for r in a])
    assert np.allclose(m, np.diag(d), rtol=1e-15, atol=0)


@pytest.mark.parametrize("model", [m for m in dhd.MODELS if m != "none"])
def test_every_model_mobility_resistance_and_velocities_agree(model):
    x, a = random_spheres(4, 5)
    m = dhd.mobility(x, a, MU, model=model)
    r = dhd.resistance(x, a, MU, model=model)
    rng = np.random.default_rng(0)
    f, t = rng.normal(size=(4, 3)) * 1e-12, rng.normal(size=(4, 3)) * 1e-18
    u, w = dhd.velocities(x, a, MU, f, t, model=model)
    assert u.shape == (4, 3) and w.shape == (4, 3)
    q = np.hstack([f, t]).ravel()
    uw = np.hstack([u, w]).ravel()
    # the mobility is the inverse of the resistance, and the velocities are its product with the loads
    assert np.abs(scaled(m, a) @ (r * np.outer(own(a), own(a))) - np.eye(24)).max() < 1e-9
    assert np.allclose(m @ q, uw, rtol=1e-10, atol=1e-10 * np.abs(uw).max())
    assert np.allclose(r @ uw, q, rtol=1e-8, atol=1e-8 * np.abs(q).max())


def test_lubrication_slows_an_approach_and_rpy_does_not():
    """Two spheres pushed together at a gap of 1e-3 a: the near field resists as 1/gap, RPY does not."""
    x = np.array([[0.0, 0, 0], [2.001e-6, 0, 0]])
    f = np.array([[1e-12, 0, 0], [-1e-12, 0, 0]])
    u_rpy, _ = dhd.velocities(x, 1e-6, MU, f, model="rpy")
    u_lub, _ = dhd.velocities(x, 1e-6, MU, f, model="rpy+lubrication")
    approach = lambda u: u[0, 0] - u[1, 0]
    assert approach(u_lub) < 1e-2 * approach(u_rpy)


@pytest.mark.parametrize("model", ["rpy", "rpy+lubrication"])
def test_velocities_are_the_command_lines(cli, settling, tmp_path, model):
    """The first overdamped step of `dhd run` moves the spheres with R^-1 Q at the start: the same numbers."""
    path = settling(model)
    out = tmp_path / "out"
    code, text = cli("run", path, "--out", out)
    assert code == 0, text
    traj = dhd.read_trajectory(out)
    sim = dhd.Scene.from_toml(path).simulation()
    loads = sim.loads()
    u, w = dhd.velocities(traj.positions[0], traj.radii[0], MU, loads[:, :3], loads[:, 3:], model=model)
    assert np.allclose(u, traj.velocities[1], rtol=1e-12, atol=0)
    assert np.allclose(w, traj.angular_velocities[1], rtol=1e-10, atol=1e-12 * np.abs(w).max())


def test_bad_input_is_a_value_error_naming_it():
    x = np.zeros((2, 3))
    x[1, 0] = 3e-6
    with pytest.raises(ValueError, match=r"positions: shape \(2, 2\), expected \(N, 3\)"):
        dhd.mobility(x[:, :2], 1e-6, MU)
    with pytest.raises(ValueError, match=r"radii\[1\] = -1e-6"):
        dhd.mobility(x, [1e-6, -1e-6], MU)
    with pytest.raises(ValueError, match="unknown; use one of none, free-draining, rpy"):
        dhd.mobility(x, 1e-6, MU, model="rpy+lub")
    with pytest.raises(ValueError, match="viscosity = 0"):
        dhd.mobility(x, 1e-6, 0.0)
    with pytest.raises(ValueError, match="forces: 1 rows for 2 positions"):
        dhd.velocities(x, 1e-6, MU, np.zeros((1, 3)))
    with pytest.raises(ValueError, match="same centre"):
        dhd.mobility(np.zeros((2, 3)), 1e-6, MU)
    with pytest.raises(ValueError, match="not a finite number"):
        dhd.mobility([[0, 0, np.nan]], 1e-6, MU)


def test_stimson_jeffery():
    # the touching doublet's drag factor 0.645 (Stimson & Jeffery 1926); far apart each sphere moves in the
    # other's Stokeslet, 1 / (1 + 3 a / (2 r)), to O((a/r)^3)
    assert abs(dhd.stimson_jeffery(2.0001) - 0.645) < 1e-3
    assert abs(dhd.stimson_jeffery(1000.0) - 1 / (1 + 1.5e-3)) < 1e-8
    for r in [1.5, 2.0, np.nan]:
        with pytest.raises(ValueError, match="needs r_over_a > 2"):
            dhd.stimson_jeffery(r)


def test_too_many_spheres_for_the_memory_is_a_memory_error():
    """40 000 spheres would need terabytes of 6N x 6N matrices: refused before anything is allocated."""
    x = np.zeros((40000, 3))
    x[:, 0] = np.arange(40000) * 3e-6
    with pytest.raises(MemoryError, match=r"40000 spheres with model \"rpy\" need .* GB"):
        dhd.mobility(x, 1e-6, MU)
