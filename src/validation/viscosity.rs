//! `einstein` (docs/physics.md §12): the viscosity rigid spheres add to a fluid, from the stresslets of
//! `stokesian`, against Einstein's `1 + (5/2) phi`. An isolated sphere gives `5/2` exactly; force-free random
//! clouds in simple shear approach it as `phi -> 0`, their departure bounded by the `phi^2` term of the dilute
//! theory (Batchelor & Green 1972: at most `7.6 phi^2`, i.e. `7.6 phi` in the intrinsic viscosity).

use super::clusters::random_cluster;
use super::{Check, Effort, Report};
use crate::scene::Scene;
use nalgebra::Vector3;
use std::path::Path;

const A: f64 = 1e-6;

/// The intrinsic viscosity `[eta]` (observables.csv's `intrinsic_viscosity`) of free spheres of radius `A` at
/// `positions` (m) in simple shear, after one overdamped step: the spheres then move force- and torque-free.
fn intrinsic_viscosity(positions: &[Vector3<f64>]) -> f64 {
    let mut text = "[fluid]\nviscosity = 1e-3\n[hydrodynamics]\nmodel = \"stokesian\"\n[flow]\nkind = \"shear\"\n\
                    rate = 10.0\n[integrator]\nscheme = \"overdamped\"\ndt = 1e-9\nsteps = 1\n"
        .to_string();
    for x in positions {
        text +=
            &format!("[[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {A:e}\ndensity = 1000.0\n", x.x, x.y, x.z);
    }
    let scene = Scene::parse(&text, "einstein", &[]).expect("einstein scene");
    let mut sim = scene.simulation();
    sim.step().expect("einstein step");
    let s = crate::runner::stresslet_tensors(&mut sim).expect("stokesian has stresslets");
    crate::io::observables::stress(&sim.system, &s, None, None)[6]
}

pub fn einstein(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("einstein");
    let one = intrinsic_viscosity(&[Vector3::zeros()]);
    rep.checks.push(Check::new(
        "isolated sphere: intrinsic viscosity",
        2.5,
        one,
        1e-12,
        "S = (20/3) pi mu a^3 E_inf exactly (Batchelor 1970), so [eta] = 5/2 (Einstein 1906)",
    ));
    let (count, seeds) = if effort == Effort::Quick { (50, 4) } else { (100, 12) };
    let mut points = Vec::new();
    let mut rows =
        vec!["| phi | clouds | [eta] | standard error | bound 7.6 phi |".to_string(), "|---|---|---|---|---|".into()];
    for phi in [0.02, 0.01, 0.005, 0.0025] {
        let samples: Vec<f64> =
            (0..seeds).map(|seed| intrinsic_viscosity(&random_cluster(count, phi, seed as u64 + 1))).collect();
        let k = samples.len() as f64;
        let mean = samples.iter().sum::<f64>() / k;
        let se = (samples.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / (k - 1.0) / k).sqrt();
        points.push((phi, mean, se));
        rows.push(format!("| {phi} | {seeds} x {count} spheres | {mean:.4} | {se:.4} | {:.4} |", 7.6 * phi));
        rep.checks.push(Check::new(
            format!("random clouds at phi = {phi}: intrinsic viscosity"),
            2.5,
            mean,
            (7.6 * phi + 3.0 * se) / 2.5,
            format!(
                "Einstein's 5/2 plus at most the O(phi) term of the dilute theory (7.6 phi, Batchelor & Green 1972) \
                 and 3 standard errors of {seeds} clouds"
            ),
        ));
    }
    // weighted least-squares line [eta] = c0 + c1 phi through the means: c0 is Einstein's coefficient, c1 the
    // clouds' phi^2 coefficient (reported, not checked: a finite cloud's differs from a suspension's)
    let w: Vec<f64> = points.iter().map(|p| 1.0 / (p.2 * p.2)).collect();
    let sum = |f: &dyn Fn(usize) -> f64| (0..points.len()).map(|i| w[i] * f(i)).sum::<f64>();
    let (s0, sx, sy) = (sum(&|_| 1.0), sum(&|i| points[i].0), sum(&|i| points[i].1));
    let (sxx, sxy) = (sum(&|i| points[i].0 * points[i].0), sum(&|i| points[i].0 * points[i].1));
    let det = s0 * sxx - sx * sx;
    let (c0, c1) = ((sxx * sy - sx * sxy) / det, (s0 * sxy - sx * sy) / det);
    rep.checks.push(Check::within_se(
        "Einstein's coefficient: intercept of the line [eta](phi) through the clouds' means",
        2.5,
        c0,
        (sxx / det).sqrt(),
        3.0,
        &format!("{} clouds at four volume fractions", 4 * seeds),
    ));
    rep.notes.push(format!(
        "Weighted line through the means: [eta] = {c0:.4} (+- {:.4}) + {c1:.2} phi, i.e. eta_r = 1 + {c0:.3} phi + {c1:.2} phi^2 \
         for these clouds",
        (sxx / det).sqrt()
    ));
    rep.notes.push(format!(
        "Force-free random clouds (gaps >= 0.1 a) in simple shear with `stokesian`: intrinsic viscosity \
         sum S : E / (2 mu sum V E : E) against Einstein's 5/2:\n\n{}",
        rows.join("\n")
    ));
    rep
}
