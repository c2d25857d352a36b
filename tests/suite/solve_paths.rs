//! The `rpy` step never forms `R`: it solves through the Cholesky factor of `M` (hydro/mod.rs,
//! `solve_shifted`). Against the path that inverts `M` and factors `M_m + dt R`, the deterministic
//! trajectory agrees to round-off, and the noise has the same covariance.

use dhd::hydro::PairCorrection;
use dhd::scene::Scene;
use nalgebra::Vector3;

/// A correction that adds nothing but makes the hydrodynamics form `R` (the inverse path).
struct Zero;
impl PairCorrection for Zero {
    fn cutoff(&self, _: f64, _: f64) -> f64 {
        0.0
    }
    fn correction(&self, _: f64, _: f64, _: &Vector3<f64>, _: f64) -> Option<[[f64; 12]; 12]> {
        None
    }
}

fn cluster(temperature: f64) -> Scene {
    let text = format!(
        "[fluid]\nviscosity = 1e-3\ntemperature = {temperature}\n[gravity]\nacceleration = [0.0, 0.0, -9.81]\n\
         [hydrodynamics]\nmodel = \"rpy\"\n[integrator]\ndt = 2e-7\nsteps = 20\n\
         [[lattice]]\ncount = [3, 3, 3]\nspacing = 2.5e-6\nradius = 1e-6\ndensity = 3000.0\n\
         [[particles]]\nposition = [1e-6, 1e-6, 8e-6]\nradius = 2e-6\ndensity = 2000.0\n"
    );
    Scene::parse(&text, "cluster.toml", &[]).expect("scene")
}

#[test]
fn factor_path_matches_inverse_path_to_round_off() {
    let scene = cluster(0.0);
    let (mut a, mut b) = (scene.simulation(), scene.simulation());
    b.hydro.add_correction(Box::new(Zero));
    for _ in 0..20 {
        a.step().expect("factor path");
        b.step().expect("inverse path");
    }
    let mut worst: f64 = 0.0;
    for k in 0..a.system.state.velocity.len() {
        let (x, y) = (a.system.state.velocity[k], b.system.state.velocity[k]);
        worst = worst.max((x - y).abs());
    }
    let scale = b.system.state.velocity.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // cond(M) ~ 10 here: both paths are backward stable, so they agree to a few hundred ulps
    assert!(worst <= 1e-12 * scale, "worst velocity difference {worst:e} of {scale:e}");
}

#[test]
fn factor_path_noise_has_covariance_r() {
    // L_M^-T xi has covariance L_M^-T L_M^-1 = R: check E[(L_M^-T xi)(L_M^-T xi)^T] = R column-wise
    // through R e_k = E[y y_k], exactly: y y^T averaged equals R when xi runs over the unit vectors.
    let scene = cluster(298.15);
    let mut sim = scene.simulation();
    sim.hydro.update(&sim.system).expect("update");
    let n = 6 * sim.system.len();
    let mut cols = vec![vec![0.0; n]; n];
    let mut e = vec![0.0; n];
    for (k, col) in cols.iter_mut().enumerate() {
        e.fill(0.0);
        e[k] = 1.0;
        sim.hydro.noise_mul(&e, col); // column k of B = L_M^-T
    }
    let r = sim.hydro.dense_resistance().expect("dense").to_owned();
    let mut worst: f64 = 0.0;
    for i in 0..n {
        for j in 0..=i {
            let bbt: f64 = (0..n).map(|k| cols[k][i] * cols[k][j]).sum();
            worst = worst.max((bbt - r[(i, j)]).abs() / (r[(i, i)] * r[(j, j)]).sqrt());
        }
    }
    assert!(worst < 1e-12, "B B^T - R: {worst:e}");
}
