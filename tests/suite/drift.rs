//! The random-finite-difference drift (src/integrate/drift.rs, docs/physics.md §5.5, §9) against the same
//! contraction of `d M` computed by deterministic central differences:
//! - an unequal pair near contact with `rpy+lubrication` (where `div M` is large and not along one axis);
//! - rigid bodies in `rpy` and `free-draining`, whose spheres' mobility is divergence-free but whose
//!   `K^T R K` turns with them: the divergence over the frame's rotations is `kT` times the axial vector
//!   of the antisymmetric part of the translation-rotation coupling, `-2 D_r d` for a doublet whose
//!   centre of mass is `d` from its centre of mobility, zero for a symmetric one.

use dhd::integrate::drift::{self, RandomFiniteDifference};
use dhd::integrate::Noise;
use dhd::scene::Scene;
use dhd::simulation::Simulation;
use nalgebra::{DMatrix, Vector3};
use std::sync::Arc;

fn scene(model: &str, body: bool, spheres: &[([f64; 3], f64, f64)]) -> Simulation {
    scene_with(model, body, spheres, "")
}

fn scene_with(model: &str, body: bool, spheres: &[([f64; 3], f64, f64)], extra: &str) -> Simulation {
    let mut text = format!(
        "[fluid]\nviscosity = 1e-3\ntemperature = 298.15\n[hydrodynamics]\nmodel = \"{model}\"\n\
         [integrator]\nscheme = \"overdamped\"\ndt = 1e-4\nsteps = 1\n{extra}"
    );
    if body {
        text.push_str("[bodies.b]\njoint = \"rigid\"\n");
    }
    for (x, a, rho) in spheres {
        text.push_str(&format!(
            "[[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {a:e}\ndensity = {rho:e}\n{}",
            x[0],
            x[1],
            x[2],
            if body { "body = \"b\"\n" } else { "" }
        ));
    }
    Scene::parse(&text, "drift.toml", &[]).expect("scene").simulation()
}

fn pair() -> Simulation {
    // radii 1 and 0.6 um, centres 1.63 um apart (gap 0.03 um) along (1.2, 0.8, 0.6)
    scene(
        "rpy+lubrication",
        false,
        &[([0.0; 3], 1e-6, 1050.0), ([1.252201e-6, 0.834800e-6, 0.626100e-6], 0.6e-6, 1050.0)],
    )
}

/// Spheres near a hydrodynamic floor (docs/physics.md §10.3): the mobility depends on the heights.
fn near_wall(model: &str) -> Simulation {
    let floor = "[[walls]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nhydrodynamic = true\n";
    scene_with(model, false, &[([0.0, 0.0, 1.08e-6], 1e-6, 1050.0), ([2.3e-6, 0.4e-6, 0.9e-6], 0.7e-6, 1050.0)], floor)
}

/// An L-shaped rigid trimer of 1, 1.5 and 0.8 um spheres, touching, of unequal densities.
fn trimer(model: &str) -> Simulation {
    scene(
        model,
        true,
        &[([0.0; 3], 1e-6, 1050.0), ([2.5e-6, 0.0, 0.0], 1.5e-6, 2500.0), ([0.0, 0.0, 1.8e-6], 0.8e-6, 1050.0)],
    )
}

/// The mobility of the degrees of freedom at the system's configuration (`solve_resistance` on unit
/// vectors).
fn mobility(sim: &mut Simulation) -> DMatrix<f64> {
    let n = sim.system.kinematics.dofs();
    let mut m = DMatrix::zeros(n, n);
    for k in 0..n {
        let mut v = vec![0.0; n];
        v[k] = 1.0;
        sim.hydro.solve_resistance(&mut v);
        m.column_mut(k).copy_from_slice(&v);
    }
    m
}

/// `kT sum_k d_k (M P)_lk` for a constant diagonal `P = diag(p)`, by central differences of `M` applied
/// to `P e_k` over every coordinate the mobility depends on: translations by `1e-5 a`, a body frame's
/// rotations (on its axes) by `1e-5` rad, each as [`Kinematics::displace`] moves it.
fn exact(sim: &mut Simulation, p: &[f64]) -> Vec<f64> {
    let n = p.len();
    let kt = sim.system.fluid.kt();
    let a = sim.system.particles[0].radius;
    let moves = sim.system.kinematics.moves_mobility();
    let rotation = rotations(sim);
    let mut out = vec![0.0; n];
    let base = sim.system.clone();
    for k in (0..n).filter(|&k| moves[k]) {
        let eps = if rotation[k] { 1e-5 } else { 1e-5 * a };
        for sign in [1.0, -1.0] {
            let mut s = base.clone();
            let mut d = vec![0.0; n];
            d[k] = sign * eps;
            Arc::make_mut(&mut s.kinematics).displace(&mut s.state, &d);
            sim.hydro.update(&s).expect("update");
            let mut v = vec![0.0; n];
            v[k] = p[k];
            sim.hydro.solve_resistance(&mut v);
            for l in 0..n {
                out[l] += sign * kt * v[l] / (2.0 * eps);
            }
        }
    }
    sim.hydro.update(&base).expect("update");
    out
}

/// Per degree of freedom, whether it is a rotation (a free sphere's or a body frame's).
fn rotations(sim: &Simulation) -> Vec<bool> {
    let kin = &sim.system.kinematics;
    let mut out = vec![false; kin.dofs()];
    for (_, o) in kin.free_spheres() {
        out[o + 3..o + 6].fill(true);
    }
    for (o, body) in kin.bodies() {
        out[o + 3..o + body.frame_width()].fill(true);
    }
    out
}

/// The analytic drift of one rigid body (docs/physics.md §9): translation `kT eps_ikc C_ck` with `C` the
/// lab-frame coupling (velocity per torque), rotation zero.
fn axial(sim: &mut Simulation) -> Vec<f64> {
    let kt = sim.system.fluid.kt();
    let m = mobility(sim);
    let (_, body) = sim.system.kinematics.bodies().next().expect("one body");
    // the generalised rotations are on the body's axes: C_lab = C_gen R^T
    let r = body.orientation.to_rotation_matrix().into_inner();
    let c = m.view((0, 3), (3, 3)).into_owned();
    let c = nalgebra::Matrix3::from_fn(|i, j| c[(i, j)]) * r.transpose();
    let mut out = vec![0.0; 6];
    for i in 0..3 {
        for k in 0..3 {
            for cc in 0..3 {
                out[i] += kt * levi_civita(i, k, cc) * c[(cc, k)];
            }
        }
    }
    out
}

fn levi_civita(i: usize, j: usize, k: usize) -> f64 {
    match (i, j, k) {
        (0, 1, 2) | (1, 2, 0) | (2, 0, 1) => 1.0,
        (0, 2, 1) | (2, 1, 0) | (1, 0, 2) => -1.0,
        _ => 0.0,
    }
}

fn check(mut sim: Simulation, p: Vec<f64>, seed: u64) {
    assert!(drift::needed(&sim.system, &sim.hydro), "the drift must be built");
    let reference = exact(&mut sim, &p);
    let mut rfd = RandomFiniteDifference::new(&sim.system, &sim.hydro);
    let mut noise = Noise::new(seed);
    let n = p.len();
    let draws = 20_000;
    let (mut sum, mut sq) = (vec![0.0; n], vec![0.0; n]);
    let mut out = vec![0.0; n];
    for _ in 0..draws {
        let pp = p.clone();
        rfd.drift_paired(
            &sim.system,
            &mut noise,
            |w, pw| {
                for k in 0..w.len() {
                    pw[k] = pp[k] * w[k];
                }
            },
            &mut out,
        )
        .expect("drift");
        for l in 0..n {
            sum[l] += out[l];
            sq[l] += out[l] * out[l];
        }
    }
    let scale = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for l in 0..n {
        let mean = sum[l] / draws as f64;
        let se = ((sq[l] / draws as f64 - mean * mean) / (draws as f64 - 1.0)).sqrt();
        // 20 000 draws: 4 standard errors per component
        assert!(
            (mean - reference[l]).abs() <= 4.0 * se + 1e-6 * scale,
            "component {l}: {mean:e} +- {se:e} against {:e}",
            reference[l]
        );
        if reference[l].abs() == scale {
            assert!(scale > 10.0 * se, "the drift must be resolved: {scale:e} against SE {se:e}");
        }
    }
}

#[test]
fn random_finite_differences_give_div_m() {
    check(pair(), vec![1.0; 12], 1);
}

#[test]
fn paired_random_finite_differences_give_the_weighted_contraction() {
    // a weight per coordinate, as the exponential scheme's modal weights would give
    let p = (0..12).map(|k| 0.2 + 0.15 * (k % 5) as f64).collect();
    check(pair(), p, 2);
}

#[test]
fn random_finite_differences_give_a_rigid_bodys_drift() {
    check(trimer("rpy"), vec![1.0; 6], 3);
}

#[test]
fn a_rigid_bodys_drift_is_the_axial_vector_of_its_coupling() {
    for model in ["rpy", "free-draining", "rpy+lubrication"] {
        let mut sim = trimer(model);
        let (fd, want) = (exact(&mut sim, &[1.0; 6]), axial(&mut sim));
        let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(scale > 0.0);
        for l in 0..6 {
            // central differences of step 1e-5: O(1e-10) relative, round-off O(1e-11); rotations (rad/s)
            // against the translational scale over the radius
            let tol = if l < 3 { 1e-7 * scale } else { 1e-7 * scale / 1e-6 };
            assert!((fd[l] - want[l]).abs() < tol, "{model}, component {l}: {:e} against {:e}", fd[l], want[l]);
        }
    }
}

/// A doublet of equal 1 um spheres along `axis`, the second `density` times as dense as the first: its
/// centre of mobility is the midpoint (inversion symmetry), its centre of mass `d` from it along the
/// axis, so its drift is `-2 D_r d` with `D_r` its rotational diffusivity across the axis.
#[test]
fn a_doublets_drift_points_from_its_centre_of_mass_to_its_centre_of_mobility() {
    let axis = Vector3::new(0.3, -0.5, 0.8).normalize();
    for model in ["rpy", "free-draining"] {
        for density in [1.0, 9.0] {
            let x = axis * 2.2e-6;
            let mut sim = scene(model, true, &[([0.0; 3], 1e-6, 1000.0), ([x.x, x.y, x.z], 1e-6, 1000.0 * density)]);
            let fd = exact(&mut sim, &[1.0; 6]);
            let m = mobility(&mut sim);
            let (_, body) = sim.system.kinematics.bodies().next().expect("one body");
            let r = body.orientation.to_rotation_matrix().into_inner();
            let rot = nalgebra::Matrix3::from_fn(|i, j| m[(3 + i, 3 + j)]);
            let across = r * rot * r.transpose();
            let perp = axis.cross(&Vector3::x()).normalize();
            let d_r = sim.system.fluid.kt() * perp.dot(&(across * perp));
            // centre of mass from the midpoint: (density - 1) / (density + 1) of half the distance
            let d = axis * 1.1e-6 * (density - 1.0) / (density + 1.0);
            let want = -2.0 * d_r * d;
            let scale = 2.0 * d_r * 1.1e-6;
            for c in 0..3 {
                assert!((fd[c] - want[c]).abs() < 1e-7 * scale, "{model}, {density}: {:?} against {want:?}", &fd[..3]);
            }
            for c in 3..6 {
                assert!(fd[c].abs() < 1e-7 * scale / 1e-6, "{model}, {density}: rotational drift {:e}", fd[c]);
            }
        }
    }
}

#[test]
fn random_finite_differences_give_div_m_near_a_wall() {
    check(near_wall("rpy+lubrication"), vec![1.0; 12], 4);
    check(near_wall("rpy"), vec![1.0; 12], 5);
}
