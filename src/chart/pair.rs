//! Reference problem 3 of `dhd chart`: the equilibrium of a Brownian pair with lubrication and contact
//! (the `pair_equilibrium` validation's scene, docs/physics.md §1, §5.5), as error against cost.
//!
//! Quantity: the fraction of the time spent at gaps below 0.05 a (outside contact), where a missing
//! `kT div M` piles the pair up, against its Boltzmann value. `dt` is held at `1e-3 a^2/D` (the validation's,
//! fine enough for the configuration: a step diffuses 0.045 a) and `tau` varied through the particles'
//! density, so the chart isolates what inertia and the drift correction do; the stationary distribution does
//! not depend on the mass. (Varying `dt` at fixed `tau` instead mixes in the configurational error: at
//! `dt = 0.01 a^2/D` every scheme is 50 % or more off, a step crossing the whole lubrication layer.) Every
//! point covers the same simulated time in independent runs from the Boltzmann distribution; the standard
//! error is the spread of the runs. `drag-implicit` is also run without its drift correction, to show what
//! the correction buys. The cost grows with `dt / tau` at fixed `dt`: lighter particles have shorter contacts,
//! resolved by more sub-steps.

use super::{classify, Point};
use crate::integrate::Scheme;
use crate::problems::pair_trap::{ensemble, reference, Setup, EDGES};
use crate::problems::stats::mean_se;

pub const QUANTITY: &str = "pair near contact (gap < 0.05 a)";
/// `dt / tau` of the pair points. At 100 the light particles' contacts take thousands of sub-steps, and
/// `exponential` and `overdamped`, which recompute `R` at every sub-step when corrected, take 20 ms per
/// step (half an hour per point).
pub const RATIOS: [f64; 4] = [0.01, 0.1, 1.0, 10.0];
/// Label of `drag-implicit` without its drift correction, a series of its own.
pub const UNCORRECTED: &str = "drag-implicit without drift correction";

/// Runs per point and simulated time per run, in `a^2 / D`.
fn effort(quick: bool) -> (usize, f64) {
    if quick {
        (16, 4.0)
    } else {
        (16, 10.0)
    }
}

/// Whether `--quick` runs this point: `drag-implicit` (with and without the correction) at `dt / tau = 10`,
/// and `explicit` (refused) at 1 and 10; the others take minutes.
fn in_quick(scheme: Scheme, ratio: f64) -> bool {
    match scheme {
        Scheme::Explicit => (1.0..=10.0).contains(&ratio),
        Scheme::DragImplicit => ratio == 10.0,
        _ => false,
    }
}

/// Bins of [`EDGES`] below 0.05 a (outside contact).
fn near(f: &[f64]) -> f64 {
    (1..EDGES.len()).filter(|&b| EDGES[b] <= 0.05).map(|b| f[b]).sum()
}

/// Appends one point per ratio for `scheme`, with or without its drift correction, labelled `label`.
pub fn points(label: &'static str, scheme: Scheme, drift: bool, quick: bool, out: &mut Vec<Point>) {
    let exact = near(&reference());
    let (runs, span) = effort(quick);
    for (k, &ratio) in RATIOS.iter().enumerate() {
        if quick && !in_quick(scheme, ratio) {
            continue;
        }
        let setup = Setup::new(scheme, ratio).drift(drift);
        let steps = (span / DT).round() as usize;
        let seed = 9000 + 100 * k as u64;
        let (error, se, cost) = match ensemble(&setup, runs, steps, seed) {
            Ok(e) => {
                let (m, s) = mean_se(&e.runs.iter().map(|f| near(f)).collect::<Vec<_>>());
                let simulated = steps as f64 * dt_seconds();
                ((m - exact).abs() / exact, s / exact, e.seconds / simulated)
            }
            Err(_) => (f64::INFINITY, 0.0, f64::NAN),
        };
        out.push(Point { scheme: label, ratio, quantity: QUANTITY, error, se, cost, status: classify(error, se) });
    }
}

/// The step in units of `a^2 / D`.
const DT: f64 = 1e-3;

/// `dt = 1e-3 a^2 / D` in seconds (the base scene's).
fn dt_seconds() -> f64 {
    crate::problems::scene("pair_trap", &[]).integrator.dt
}
