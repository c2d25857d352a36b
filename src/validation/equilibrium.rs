//! `pair_equilibrium`: a Brownian pair with lubrication and contact in a harmonic trap is Boltzmann-
//! distributed whatever the mobility (the problem and its exact fractions: [`crate::problems::pair_trap`]).

use super::{scene, Check, Effort, Report};
use crate::integrate::{Scheme, SchemeError};
use crate::problems::pair_trap::{ensemble, reference, run, Setup, EDGES, NB};
use crate::simulation::FailureKind;
use std::path::Path;

fn label(b: usize) -> String {
    match b {
        0 => "overlap (gap < 0)".to_string(),
        1 => format!("contact 0 < gap < {} a", EDGES[1]),
        b if b == NB - 1 => format!("gap > {} a", EDGES[NB - 2]),
        b => format!("{} a < gap < {} a", EDGES[b - 1], EDGES[b]),
    }
}

pub fn pair_equilibrium(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("pair_equilibrium");
    let reference = reference();
    let (runs, steps) = if effort == Effort::Quick { (16, 4000) } else { (32, 10000) };
    let k = 3.5;
    let samples = format!("{runs} independent runs x {steps} steps, dt = 1e-3 a^2/D");
    rep.notes.push(format!(
        "Boltzmann fractions of the gap bins outside contact: {}; overlapping (soft Hertz, U = kT at 0.005 a): {:.5} of the time",
        (1..NB).map(|b| format!("{}: {:.5}", label(b), reference[b])).collect::<Vec<_>>().join(", "),
        reference[0]
    ));
    rep.notes.push(
        "The checks are on the distribution outside contact. The time spent overlapping is reported: at dt = 1e-3 \
         a^2/D it is a step-size error of the large-step schemes (a step moves about 0.009 a near contact, the scale of \
         the lubrication layer above the roughness gap), checked below to shrink with dt, not a bias of the drift."
            .into(),
    );
    // schemes that should sample Boltzmann; ratios dt / tau (tau of a free sphere)
    // and with the matrix-free solver (docs/methods.md, "Large N"): its near field as a sparse list of pairs,
    // solved with the far field by CG, the noise by Lanczos and pair factors, the drift through the same
    let (dense, iterative) = ("dense", "iterative");
    let cases: &[(Scheme, f64, &str)] = if effort == Effort::Quick {
        &[
            (Scheme::DragImplicit, 10.0, dense),
            (Scheme::Exponential, 0.1, dense),
            (Scheme::Overdamped, 10.0, dense),
            (Scheme::Overdamped, 10.0, iterative),
        ]
    } else {
        &[
            (Scheme::DragImplicit, 0.1, dense),
            (Scheme::DragImplicit, 10.0, dense),
            (Scheme::Exponential, 0.1, dense),
            (Scheme::Exponential, 10.0, dense),
            (Scheme::Overdamped, 10.0, dense),
            (Scheme::DragImplicit, 0.1, iterative),
            (Scheme::Overdamped, 10.0, iterative),
        ]
    };
    for (ci, &(scheme, ratio, solver)) in cases.iter().enumerate() {
        let mut name =
            if scheme == Scheme::Overdamped { scheme.to_string() } else { format!("{scheme} dt/tau = {ratio}") };
        let mut setup = Setup::new(scheme, ratio);
        if solver == iterative {
            name += " (iterative solver)";
            setup.extra.push(format!("hydrodynamics.solver=\"{solver}\""));
        }
        match ensemble(&setup, runs, steps, 1000 * (ci as u64 + 1)) {
            Ok(e) => {
                for b in 1..NB {
                    rep.checks.push(Check::within_se(
                        format!("{name}: fraction {}", label(b)),
                        reference[b],
                        e.mean[b],
                        e.se[b],
                        k,
                        &samples,
                    ));
                }
                rep.notes.push(format!(
                    "{name}: overlapping {:.5} +- {:.5} of the time against {:.5} ({:+.1} SE)",
                    e.mean[0],
                    e.se[0],
                    reference[0],
                    (e.mean[0] - reference[0]) / e.se[0]
                ));
            }
            Err(f) => rep.checks.push(Check::new(format!("{name}: ran ({f:?})"), 1.0, 0.0, 0.0, "must not fail")),
        }
    }
    // documented negative cases: without the correction the pair piles up at contact
    let negative: &[Scheme] = if effort == Effort::Quick {
        &[Scheme::DragImplicit]
    } else {
        &[Scheme::DragImplicit, Scheme::Exponential, Scheme::Overdamped]
    };
    for (ci, &scheme) in negative.iter().enumerate() {
        match ensemble(&Setup::new(scheme, 10.0).drift(false), runs, steps, 50_000 + 1000 * ci as u64) {
            Ok(e) => {
                // the contact bin: the pile-up of a missing drift
                let z = (e.mean[1] - reference[1]) / e.se[1];
                rep.notes.push(format!(
                    "negative case, {scheme} without drift correction: fraction {} = {:.5} +- {:.5} against {:.5} ({:.1} SE, x{:.2})",
                    label(1),
                    e.mean[1],
                    e.se[1],
                    reference[1],
                    z,
                    e.mean[1] / reference[1]
                ));
                rep.checks.push(Check::at_least(
                    format!("{scheme} without drift correction: excess time at contact, in SE"),
                    5.0,
                    z,
                    "negative case: the error must be visible",
                ));
            }
            Err(f) => rep.checks.push(Check::new(
                format!("{scheme} without correction: ran ({f:?})"),
                1.0,
                0.0,
                0.0,
                "must not fail",
            )),
        }
    }
    if effort == Effort::Full {
        overlap_convergence(&mut rep, reference[0], runs, steps);
    }
    // explicit: lubrication stiffens the relative mode far beyond tau; the run must be refused
    let refused = matches!(
        run(&Setup::new(Scheme::Explicit, 0.1), 7, steps),
        Err(FailureKind::Scheme(SchemeError::Unstable { .. }))
    );
    rep.checks.push(Check::new(
        "explicit at dt/tau = 0.1 is refused (lubrication's stiff mode)",
        1.0,
        if refused { 1.0 } else { 0.0 },
        0.0,
        "stability error expected",
    ));
    rep
}

/// The time spent overlapping is a step-size error, not a bias of the drift: `overdamped` at `dt`, `dt/4`
/// and `dt/16` over the same simulated time. A step of `1e-3 a^2/D` moves about 0.009 a near contact, the
/// scale on which the lubrication mobility changes above the roughness gap; the excess must shrink with `dt`.
fn overlap_convergence(rep: &mut Report, boltzmann: f64, runs: usize, steps: usize) {
    let dt = scene("pair_trap", &[]).integrator.dt;
    let mut excess = Vec::new();
    for (k, div) in [1usize, 4, 16].into_iter().enumerate() {
        let setup = Setup {
            extra: vec![format!("integrator.dt={:e}", dt / div as f64)],
            ..Setup::new(Scheme::Overdamped, 0.1)
        };
        match ensemble(&setup, runs, steps * div, 70_000 + 1000 * k as u64) {
            Ok(e) => {
                rep.notes.push(format!(
                    "overdamped at dt = 1e-3 a^2/D / {div}: overlapping {:.5} +- {:.5} of the time against {boltzmann:.5} (x{:.2}); contact bin {:.5} +- {:.5}",
                    e.mean[0],
                    e.se[0],
                    e.mean[0] / boltzmann,
                    e.mean[1],
                    e.se[1]
                ));
                excess.push(e.mean[0] - boltzmann);
            }
            Err(f) => {
                rep.checks.push(Check::new(
                    format!("overdamped at dt / {div}: ran ({f:?})"),
                    1.0,
                    0.0,
                    0.0,
                    "must not fail",
                ));
                return;
            }
        }
    }
    // measured: excess 0.011, 0.0067, 0.0016 (SE about 0.001 each)
    let ratio = excess[2] / excess[0];
    rep.checks.push(Check::new(
        "overdamped: excess time overlapping at dt/16 over that at dt (step-size error: must shrink)",
        0.0,
        ratio.max(0.0),
        0.5,
        "at most half: the excess is 0.011 at dt with SE 0.001",
    ));
}
