//! `brownian_stress` (docs/physics.md §12): Brady's Brownian stress `S_B = -kT div (R_SU R_FU^-1)` of
//! `stokesian`, as `observables.csv` computes it (`Simulation::brownian_split`).
//! - The random finite difference against central finite differences of `R_SU M` at fixed pairs (its mean
//!   is the divergence to `O(delta^2)`; its noise averages out over draws).
//! - Equilibrium has no particle stress: over Boltzmann-distributed configurations the stresslets that the
//!   forces drive, `-R_SU M F`, and the Brownian stress cancel exactly (`F = kT grad ln p`, so their sum is
//!   `-kT int div (p R_SU M) = 0`). Two spheres in one harmonic trap, pushed apart by opposite constant forces,
//!   have independent Gaussian positions, drawn here directly: the forced part alone is many standard errors
//!   from zero, so the check sees a Brownian stress of the wrong size or sign. The forces of a stiff trap are
//!   large and of zero mean: the forced part is averaged less the stresslets the same forces drive at the
//!   mean configuration (linear in the forces, so of mean zero exactly), which leaves its mean and removes
//!   most of its noise.

use super::{mean_se, Check, Effort, Report};
use crate::hydro::Displaced;
use crate::scene::Scene;
use crate::simulation::Simulation;
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use std::path::Path;

const A: f64 = 1e-6;
const TEMPERATURE: f64 = 300.0;

/// A two-sphere `stokesian` scene at temperature 300 K: radii `A` and `ratio A`, the second sphere at
/// `(2 + ratio) A + gap A` along `e`, with `extra` TOML appended (forces) and `force` on the spheres (N).
fn pair(ratio: f64, gap: f64, e: Vector3<f64>, force: f64, extra: &str) -> Simulation {
    let x = e * ((1.0 + ratio + gap) * A);
    let f = e * force;
    let text = format!(
        "[fluid]\nviscosity = 1e-3\ntemperature = {TEMPERATURE}\n[hydrodynamics]\nmodel = \"stokesian\"\n\
         [integrator]\nscheme = \"overdamped\"\ndt = 1e-6\nsteps = 1\n{extra}\
         [[particles]]\nposition = [0.0, 0.0, 0.0]\nradius = {A:e}\ndensity = 1000.0\nforce = [{:e}, {:e}, {:e}]\n\
         [[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {:e}\ndensity = 1000.0\nforce = [{:e}, {:e}, {:e}]\n",
        -f.x,
        -f.y,
        -f.z,
        x.x,
        x.y,
        x.z,
        ratio * A,
        f.x,
        f.y,
        f.z
    );
    Scene::parse(&text, "brownian_stress", &[]).expect("brownian_stress scene").simulation()
}

/// The stresslets `-R_SU M e_j` (10) that a unit force along translational coordinate `j` drives, at the
/// positions of `sim` displaced by `shift` along `j`, in a fluid at rest.
fn unit_force_stresslets(sim: &Simulation, at: &mut Displaced, j: usize, shift: f64) -> Vec<f64> {
    let mut d = vec![0.0; 12];
    d[j] = 1.0;
    at.update_at(&sim.system, &d, shift).expect("displaced pair");
    let Displaced { hydro, system, .. } = at;
    hydro.solve_resistance(&mut d);
    let mut s = vec![0.0; 10];
    hydro.stresslets_at(system, &d, &[0.0; 10], &mut s);
    s
}

/// `-kT div (R_SU M)` (10) at the state of `sim`, by central differences of the stresslets of unit forces
/// (step `1e-5 a`, error `O(1e-10)` relative).
fn divergence(sim: &mut Simulation) -> Vec<f64> {
    let kt = sim.system.fluid.kt();
    let mut at = Displaced::new(&sim.system, &sim.hydro, true);
    let h = 1e-5 * A;
    let mut out = vec![0.0; 10];
    for j in (0..12).filter(|j| j % 6 < 3) {
        let d = unit_force_stresslets(sim, &mut at, j, h);
        let s = unit_force_stresslets(sim, &mut at, j, -h);
        out.iter_mut().zip(d.iter().zip(&s)).for_each(|(o, (p, m))| *o += kt * (p - m) / (2.0 * h));
    }
    out
}

/// The projection of `x` on `y`, over `|y|^2`.
fn along(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>() / y.iter().map(|b| b * b).sum::<f64>()
}

pub fn brownian_stress(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("brownian_stress");
    let draws = if effort == Effort::Quick { 400 } else { 4000 };
    let oblique = Vector3::new(1.0, 0.6, 0.3).normalize();
    for (ratio, gap) in [(1.0, 0.2), (2.0, 0.5)] {
        let mut sim = pair(ratio, gap, oblique, 0.0, "");
        let exact = divergence(&mut sim);
        let (mut h, mut b) = (vec![0.0; 10], vec![0.0; 10]);
        let t: Vec<f64> = (0..draws)
            .map(|k| {
                sim.system.state.step = k as u64;
                sim.brownian_split(&mut h, &mut b).expect("pair split");
                along(&b, &exact)
            })
            .collect();
        let (m, se) = mean_se(&t);
        rep.checks.push(Check::within_se(
            format!(
                "radii 1 : {ratio}, gap {gap} a: random finite difference of -kT div(R_SU M) over central differences"
            ),
            1.0,
            m,
            se,
            3.0,
            &format!("{draws} draws, projected on the central differences (|S_B| = {:.3} kT)", norm(&exact) / kt()),
        ));
    }

    // equilibrium: sphere centres Gaussian about c -+ 1.2 a e with standard deviation 0.05 a (stiffness
    // kT / (0.05 a)^2, force 1.2 a times it): gap 0.4 a, overlaps beyond 5 standard deviations
    let k = kt() / (0.05 * A).powi(2);
    let e = Vector3::z();
    let trap = format!("[[forces]]\nkind = \"harmonic_trap\"\nstiffness = {k:e}\n");
    let mut sim = pair(1.0, 0.4, e, 1.2 * A * k, &trap);
    let centres = [-1.2 * A * e, 1.2 * A * e];
    sim.system.state.positions.copy_from_slice(&centres);
    let mut at = Displaced::new(&sim.system, &sim.hydro, true);
    let at_mean: Vec<Vec<f64>> = (0..12).map(|j| unit_force_stresslets(&sim, &mut at, j, 0.0)).collect();
    let samples = if effort == Effort::Quick { 2000 } else { 20000 };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    let (mut h, mut b) = (vec![0.0; 10], vec![0.0; 10]);
    let (mut forced, mut total) = (Vec::new(), Vec::new());
    for draw in 0..samples {
        for (i, c) in centres.iter().enumerate() {
            let xi = Vector3::from_fn(|_, _| StandardNormal.sample(&mut rng));
            sim.system.state.positions[i] = c + xi * (0.05 * A);
        }
        sim.system.state.step = draw as u64;
        sim.brownian_split(&mut h, &mut b).expect("trapped pair split");
        // less the control variate sum_j F_j S_j(mean configuration), F = -k (x - mean)
        for (i, c) in centres.iter().enumerate() {
            let f = -(sim.system.state.positions[i] - c) * k;
            for a in 0..3 {
                h.iter_mut().zip(&at_mean[6 * i + a]).for_each(|(h, s)| *h -= f[a] * s);
            }
        }
        // e . (S_1 + S_2) . e in kT
        let zz = |s: &[f64]| {
            (crate::hydro::stresslet::to_tensor(&s[..5]) + crate::hydro::stresslet::to_tensor(&s[5..]))[(2, 2)] / kt()
        };
        forced.push(zz(&h));
        total.push(zz(&h) + zz(&b));
    }
    let (mf, sef) = mean_se(&forced);
    let (mt, set) = mean_se(&total);
    rep.checks.push(Check::new(
        "trapped pair at equilibrium: particle stress e.S.e (forced + Brownian), kT",
        0.0,
        mt,
        3.0 * set,
        format!("zero at equilibrium; 3 SE, SE = {set:.3e} kT, {samples} Boltzmann configurations"),
    ));
    rep.checks.push(Check::at_least(
        "trapped pair: the forced part alone, in its standard errors (what the Brownian stress must cancel)",
        10.0,
        mf.abs() / sef,
        format!("forced part {mf:.3} +- {sef:.3} kT: a missing or mis-sized Brownian stress would show"),
    ));
    rep.notes.push(format!(
        "Trapped pair at equilibrium (gap 0.4 a, positions spread 0.05 a): e.S.e forced {mf:.4} +- {sef:.4} kT, \
         Brownian {:.4} kT, sum {mt:.4} +- {set:.4} kT",
        mt - mf
    ));
    rep
}

fn kt() -> f64 {
    crate::system::K_B * TEMPERATURE
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}
