//! `schemes` and `deterministic_limit` (docs/physics.md §5): every integrator on free Brownian spheres against
//! its exact discrete kinetic temperature and the long-time diffusion, and on a settling doublet at kT = 0,
//! converging to a Richardson reference at its observed order.

use super::ou::{ensemble, A, MU, RHO};
use super::{Check, Effort, Report};
use crate::hydro::stokes;
use crate::integrate::Scheme;
use crate::problems::stats::{mean_se, Ring};
use nalgebra::Vector3;
use std::path::Path;

/// Kinetic temperature a scheme should give for a free sphere at `r = dt/tau` (§5; derivations in the
/// schemes' docs): drag-implicit `1/(1 + r/2)`, explicit `1/(1 - r/2)` (r < 2), exponential 1.
pub fn temperature_ratio(scheme: Scheme, r: f64) -> Option<f64> {
    match scheme {
        Scheme::DragImplicit => Some(1.0 / (1.0 + 0.5 * r)),
        Scheme::Explicit => Some(1.0 / (1.0 - 0.5 * r)),
        Scheme::Exponential => Some(1.0),
        _ => None,
    }
}

/// `schemes`: every scheme on free Brownian spheres: kinetic temperature against its exact discrete value,
/// long-time diffusion against `kT/zeta`, explicit refused beyond its bound, overdamped missing the
/// ballistic regime by the expected factor.
pub fn schemes(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("schemes");
    let tau = 2.0 * RHO * A * A / (9.0 * MU);
    let k = 3.5;
    let window = if effort == Effort::Quick { 2000 } else { 10000 };
    for (si, scheme) in Scheme::ALL.into_iter().enumerate() {
        // explicit: the rotational relaxation (tau_r = 0.3 tau) sets its bound, dt < 0.6 tau
        let ratios: &[f64] = if scheme == Scheme::Explicit { &[0.1, 0.5] } else { &[0.1, 1.0, 10.0] };
        for (ri, &ratio) in ratios.iter().enumerate() {
            let mut e = ensemble(effort, ratio * tau, 300 + (10 * si + ri) as u64);
            e.sim.integrator = scheme.build();
            e.sim.integrator.setup(&e.sim.system, &mut e.sim.hydro);
            let n = e.n;
            for _ in 0..((30.0 / ratio) as usize).max(30) {
                e.step();
            }
            let lag = ((20.0 / ratio).ceil() as usize).max(5);
            let mut ring: Ring<Vec<Vector3<f64>>> = Ring::new(2);
            let (mut temp, mut msd, mut count) = (vec![0.0; n], vec![0.0; n], 0usize);
            for step in 0..window {
                e.step();
                let s = &e.sim.system.state;
                for i in 0..n {
                    temp[i] += e.m * s.translational(i).norm_squared() / (3.0 * e.kt);
                }
                if step % lag == 0 {
                    ring.push(s.positions.clone());
                    if let (Some(new), Some(old)) = (ring.back(0), ring.back(1)) {
                        for i in 0..n {
                            msd[i] += (new[i] - old[i]).norm_squared() / 3.0;
                        }
                        count += 1;
                    }
                }
            }
            let label = format!("{n} spheres x {window} steps");
            if let Some(want) = temperature_ratio(scheme, ratio) {
                let (m, se) = mean_se(&temp.iter().map(|t| t / window as f64).collect::<Vec<_>>());
                rep.checks.push(Check::within_se(
                    format!("{scheme}, dt/tau = {ratio}: T_trans / T"),
                    want,
                    m,
                    se,
                    k,
                    &label,
                ));
            }
            // MSD over a lag of >= 20 tau: 2 D (t - tau) for inertial schemes (offset from the OU formula,
            // exact discrete offsets differ by O(dt)); overdamped: 2 D t.
            let t = lag as f64 * ratio * tau;
            let d = e.kt / stokes::drag(MU, A);
            let offset = if scheme == Scheme::Overdamped { 0.0 } else { tau };
            let (m, se) = mean_se(&msd.iter().map(|v| v / count as f64).collect::<Vec<_>>());
            let want = 2.0 * d * (t - offset);
            let tol_offset = if scheme == Scheme::Overdamped { 0.0 } else { 2.0 * d * ratio * tau };
            rep.checks.push(Check::new(
                format!("{scheme}, dt/tau = {ratio}: MSD/axis over {t:.2e} s, m^2 (long-time diffusion kT/zeta)"),
                want,
                m,
                (k * se + tol_offset) / want,
                format!("{k} SE + discrete O(dt) offset of the ballistic start, SE = {se:.2e}, {label}"),
            ));
        }
    }
    // explicit beyond its bound: the run is refused with the stability error
    let mut e = ensemble(Effort::Quick, 3.0 * tau, 9);
    e.sim.integrator = crate::integrate::Scheme::Explicit.build();
    e.sim.integrator.setup(&e.sim.system, &mut e.sim.hydro);
    let refused = matches!(e.sim.step(), Err(f) if matches!(f.kind, crate::simulation::FailureKind::Scheme(crate::integrate::SchemeError::Unstable { .. })));
    rep.checks.push(Check::new(
        "explicit at dt = 3 tau: refused with the stability error (1 = yes)",
        1.0,
        f64::from(u8::from(refused)),
        0.0,
        "dt lambda_max = 3 > 2",
    ));
    // overdamped misses the ballistic regime: MSD over one step of 0.1 tau is 2 D t instead of 2 D (t - tau (1 - e^-t/tau))
    let mut e = ensemble(Effort::Quick, 0.1 * tau, 11);
    e.sim.integrator = crate::integrate::Scheme::Overdamped.build();
    e.sim.integrator.setup(&e.sim.system, &mut e.sim.hydro);
    let x0 = e.sim.system.state.positions.clone();
    e.step();
    let n = e.n;
    let msd: Vec<f64> = (0..n).map(|i| (e.sim.system.state.positions[i] - x0[i]).norm_squared() / 3.0).collect();
    let (m, se) = mean_se(&msd);
    let d = e.kt / stokes::drag(MU, A);
    let t = 0.1 * tau;
    let exact = 2.0 * d * (t - tau * (1.0 - (-t / tau).exp()));
    rep.checks.push(Check::within_se(
        format!("overdamped MSD at t = 0.1 tau over the exact OU value (expected factor {:.2})", 2.0 * d * t / exact),
        2.0 * d * t / exact,
        m / exact,
        se / exact,
        3.0,
        &format!("{n} spheres, one step"),
    ));
    rep
}

/// Duration of the doublet runs, in units of the larger sphere's tau.
const DOUBLET_TAUS: f64 = 400.0;

/// Final position of the small sphere of a settling unequal doublet (glass spheres of 10 and 6 um, RPY,
/// kT = 0; the large one overtakes the small one, so the configuration and `R` change) after
/// `DOUBLET_TAUS` tau, with `scheme` at `dt = tau / per_tau`.
fn doublet_end(scheme: Scheme, per_tau: f64) -> Vector3<f64> {
    let (scene, steps, _) = crate::problems::doublet::doublet_scene(scheme, per_tau, DOUBLET_TAUS);
    let mut sim = scene.simulation();
    for _ in 0..steps {
        sim.step().expect("doublet step");
    }
    sim.system.state.positions[1]
}

/// `deterministic_limit`: at kT = 0 every inertial scheme converges to the same settling trajectory of an
/// unequal doublet as dt -> 0; the observed order of convergence is measured from dt = tau/8 .. tau/64
/// against a Richardson-extrapolated reference (drag-implicit at tau/512 and tau/1024). (For a constant
/// `R` and force, drag-implicit and exponential positions are exact after a few tau: the error measured
/// here comes from the configuration dependence of `R`.) Overdamped converges to the inertia-free
/// trajectory, which lags the inertial one by about U_s tau.
pub fn deterministic_limit(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("deterministic_limit");
    let fine = if effort == Effort::Quick { 256.0 } else { 1024.0 };
    let r1 = doublet_end(Scheme::DragImplicit, fine / 2.0);
    let r2 = doublet_end(Scheme::DragImplicit, fine);
    let reference = r2 * 2.0 - r1; // first-order Richardson
    let (a, rho) = (1e-5, 2500.0);
    let us = 2.0 * (rho - 1000.0) * 9.81 * a * a / (9.0 * MU);
    let tau = 2.0 * rho * a * a / (9.0 * MU);
    let travelled = 0.36 * us * DOUBLET_TAUS * tau;
    let schemes: &[Scheme] = if effort == Effort::Quick {
        &[Scheme::DragImplicit, Scheme::Explicit]
    } else {
        &[Scheme::DragImplicit, Scheme::Explicit, Scheme::Exponential]
    };
    for &scheme in schemes {
        let errs: Vec<f64> =
            [8.0, 16.0, 32.0, 64.0].iter().map(|&p| (doublet_end(scheme, p) - reference).norm() / travelled).collect();
        let order = (errs[2] / errs[3]).log2();
        rep.checks.push(Check::new(
            format!("{scheme}: position error at dt = tau/64, over the distance settled"),
            0.0,
            errs[3],
            0.01,
            "converging: below 1 % at tau/64",
        ));
        rep.checks.push(Check::new(
            format!(
                "{scheme}: observed order between dt = tau/32 and tau/64 (errors {:.2e} ... {:.2e})",
                errs[0], errs[3]
            ),
            1.0,
            order,
            0.25,
            "first-order schemes",
        ));
    }
    let od = doublet_end(Scheme::Overdamped, 8.0);
    rep.notes.push(format!(
        "overdamped at dt = tau/8 ends {:.3e} m from the inertial reference ({:.3} U_s tau; the inertial lag is ~U_s tau)",
        (od - reference).norm(),
        (od - reference).norm() / (us * tau)
    ));
    rep
}
