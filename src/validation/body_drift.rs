//! The drift of a Brownian rigid body tracked away from its centre of mobility (docs/physics.md §9), part
//! of `rigid_bodies`, through the whole program.
//!
//! A touching doublet of equal 1 um spheres in `rpy`, one nine times as dense as the other: by inversion
//! symmetry its centre of mobility `C` is the midpoint, whatever the hydrodynamic model, and its centre of
//! mass `G`, which the program tracks, is `d = 0.8 a` from it along the axis `e`. `C` diffuses without
//! drift, so `G = C + d e` relaxes towards where `C` started: `<(G(t) - G(0)) . e(0)> = d (<e(t) . e(0)> - 1)`,
//! `-d (1 - e^-1)` at `t = 1 / (2 D_r)`. The spheres' RPY mobility is divergence-free, so a scheme stepping
//! over `tau` gets this only from its drift correction (`kT` times the axial vector of the coupling's
//! antisymmetric part): each scheme's displacement of `G` is checked against the prediction from its own
//! axis correlation, and a run without the correction must miss it.

use super::{Check, Effort, Report};
use crate::problems::stats::mean_se;
use crate::scene::Scene;
use nalgebra::Vector3;

const A: f64 = 1e-6;
/// The second sphere's density over the first's; the centre of mass is `(ratio - 1) / (ratio + 1) a`
/// from the midpoint.
const RATIO: f64 = 9.0;

fn text(scheme: &str, dt: f64, steps: u64, seed: u64, drift: bool) -> String {
    format!(
        "[fluid]\nviscosity = 1e-3\ndensity = 1000.0\ntemperature = 300.0\n[hydrodynamics]\nmodel = \"rpy\"\n\
         [integrator]\nscheme = \"{scheme}\"\ndt = {dt:e}\nsteps = {steps}\nseed = {seed}\ndrift_correction = {drift}\n\
         [bodies.doublet]\njoint = \"rigid\"\n\
         [[particles]]\nposition = [0.0, 0.0, 0.0]\nradius = {A:e}\ndensity = 1000.0\nbody = \"doublet\"\n\
         [[particles]]\nposition = [0.0, 0.0, {:e}]\nradius = {A:e}\ndensity = {:e}\nbody = \"doublet\"\n",
        2.0 * A,
        1000.0 * RATIO
    )
}

/// The doublet's rotational diffusivity across its axis, from the program's mobility at the start.
fn rotational_diffusivity() -> f64 {
    let mut sim = Scene::parse(&text("overdamped", 1.0, 1, 1, true), "validation/drift_doublet", &[])
        .expect("doublet scene")
        .simulation();
    let kt = sim.system.fluid.kt();
    sim.hydro.update(&sim.system).expect("doublet hydrodynamics");
    // the frame's rotations are on its principal axes: the two across the axis are the slower ones
    (3..6)
        .map(|k| {
            let mut v = vec![0.0; 6];
            v[k] = 1.0;
            sim.hydro.solve_resistance(&mut v);
            kt * v[k]
        })
        .fold(f64::INFINITY, f64::min)
}

/// Per run, `(G(t) - G(0)) . e(0)` and `e(t) . e(0)` after `steps` steps of `dt`.
fn runs(scheme: &str, drift: bool, dt: f64, steps: u64, runs: u64, seed: u64) -> Vec<(f64, f64)> {
    (0..runs)
        .map(|run| {
            let scene = Scene::parse(&text(scheme, dt, steps, seed + run, drift), "validation/drift_doublet", &[])
                .expect("doublet scene");
            let mut sim = scene.simulation();
            let frame = |s: &crate::simulation::Simulation| {
                let x = &s.system.state.positions;
                let g = (x[0] + x[1] * RATIO) / (1.0 + RATIO);
                (g, (x[1] - x[0]).normalize())
            };
            let (g0, e0): (Vector3<f64>, Vector3<f64>) = frame(&sim);
            for _ in 0..steps {
                sim.step().expect("Brownian doublet step");
            }
            let (g, e) = frame(&sim);
            ((g - g0).dot(&e0), e.dot(&e0))
        })
        .collect()
}

/// `<dG . e0> / (d (<e . e0> - 1))` and its standard error, from the spread of the runs'
/// `dC . e0 = dG . e0 - d (e . e0 - 1)` (the centre of mobility's displacement, of mean zero).
fn ratio(samples: &[(f64, f64)]) -> (f64, f64) {
    let d = A * (RATIO - 1.0) / (RATIO + 1.0);
    let c: Vec<f64> = samples.iter().map(|s| s.1).collect();
    let dc: Vec<f64> = samples.iter().map(|(g, e)| g - d * (e - 1.0)).collect();
    let ((mc, _), (m, se)) = (mean_se(&c), mean_se(&dc));
    let expected = d * (mc - 1.0);
    (1.0 + m / expected, se / expected.abs())
}

pub(super) fn centre_of_mobility(effort: Effort, rep: &mut Report) {
    let d_r = rotational_diffusivity();
    // 20 steps to t = 1 / (2 D_r): dt / tau ~ 1e6
    let steps = 20;
    let dt = 0.5 / d_r / steps as f64;
    let count = if effort == Effort::Quick { 4000 } else { 20_000 };
    let mut schemes = vec!["overdamped", "drag-implicit"];
    if effort == Effort::Full {
        schemes.push("exponential");
    }
    for (k, scheme) in schemes.into_iter().enumerate() {
        let (r, se) = ratio(&runs(scheme, true, dt, steps, count, 1 + 100_000 * k as u64));
        rep.checks.push(Check::within_se(
            format!(
                "Brownian doublet of densities 1 : {RATIO}, rpy, {scheme} at dt = {dt:.3e} s: the centre of mass's \
                 mean displacement along its axis over 1 / (2 D_r) against d (<e(t) . e(0)> - 1) (the centre of \
                 mobility does not drift)"
            ),
            1.0,
            r,
            se,
            3.5,
            &format!("{count} runs"),
        ));
    }
    let (r, se) = ratio(&runs("overdamped", false, dt, steps, count, 900_000));
    rep.checks.push(Check::at_least(
        "negative case, overdamped without drift correction: the centre of mass's missing displacement, in SE",
        5.0,
        (1.0 - r).abs() / se,
        format!("{count} runs; at least 5 SE (the mean displacement is then zero)"),
    ));
}
