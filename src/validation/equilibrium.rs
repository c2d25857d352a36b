//! Equilibrium of a Brownian pair with lubrication and contact repulsion (docs/physics.md §1, §5.5): whatever
//! the mobility, positions are Boltzmann-distributed. Two spheres of radius `a` in a harmonic trap
//! `k = 2 kT / a^2` each: the centre of mass and the separation `r` decouple, and
//! `p(r) ~ r^2 exp(-k r^2 / (4 kT) - U_H(r) / kT)`, `U_H = (8/15) E* sqrt(a/2) (2a - r)^5/2` for overlaps.
//! Lubrication makes `R` diverge as the gap closes; a scheme that loses `kT div M` piles the pair up at
//! contact, where `det R` is large. The statistic: the fraction of time spent in gap bins near contact,
//! over independent runs started from the Boltzmann distribution (standard error from the spread of the
//! runs).

use super::{mean_se, scene, Check, Effort, Report};
use crate::simulation::{FailureKind, Simulation};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;
use std::path::Path;

/// Gap bins `(r - 2a) / a`: overlap (below 0), 0-0.01, 0.01-0.05, 0.05-0.2, 0.2-0.6, above 0.6.
pub const EDGES: [f64; 5] = [0.0, 0.01, 0.05, 0.2, 0.6];
const NB: usize = EDGES.len() + 1;
const A: f64 = 1e-6;
const MU: f64 = 1e-3;

fn bin(gap: f64) -> usize {
    EDGES.iter().position(|&e| gap < e).unwrap_or(EDGES.len())
}

/// Exact Boltzmann fractions (Simpson's rule on a fine grid in `r`, 1e-9 accurate), in the form of
/// [`outside_contact`].
pub fn reference() -> [f64; NB] {
    let sys = scene("pair_trap", &[]).system();
    let kt = sys.fluid.kt();
    let k = 2.0 * kt / (A * A);
    let contact = scene("pair_trap", &[]).contact().expect("the base scene has materials");
    let m = contact.materials[0].clone().expect("material");
    let e_star = 1.0 / (2.0 * (1.0 - m.poisson * m.poisson) / m.young);
    let u_hertz = |xi: f64| 8.0 / 15.0 * e_star * (0.5 * A).sqrt() * xi.powf(2.5);
    let density = |r: f64| {
        let xi = (2.0 * A - r).max(0.0);
        r * r * (-k * r * r / (4.0 * kt) - u_hertz(xi) / kt).exp()
    };
    // overlaps beyond U_H = 50 kT carry no weight; the trap's tail beyond r = 12 a neither
    let mut xi_max = 1e-12;
    while u_hertz(xi_max) < 50.0 * kt {
        xi_max *= 1.1;
    }
    let (lo, hi, n) = (2.0 * A - xi_max, 12.0 * A, 2_000_000usize);
    let h = (hi - lo) / n as f64;
    let mut frac = [0.0; NB];
    for i in 0..=n {
        let r = lo + h * i as f64;
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        frac[bin((r - 2.0 * A) / A)] += w * density(r);
    }
    outside_contact(frac)
}

/// Which pair ensemble: the scheme, `dt / tau` (sets the particles' density; `dt = 1e-3 a^2/D`), the drift
/// correction, and further scene overrides (`key=value`).
#[derive(Clone, Debug)]
pub struct Setup {
    pub scheme: String,
    pub ratio: f64,
    pub drift: bool,
    pub extra: Vec<String>,
}

impl Setup {
    /// `dt = 1e-3 a^2/D` (the validation's), corrected.
    pub fn new(scheme: &str, ratio: f64) -> Self {
        Setup { scheme: scheme.to_string(), ratio, drift: true, extra: Vec::new() }
    }
    pub fn drift(mut self, on: bool) -> Self {
        self.drift = on;
        self
    }
}

/// A pair in the trap for `setup`, started from the Boltzmann distribution (positions) and Maxwell's
/// (velocities), drawn with `seed`.
fn pair(setup: &Setup, seed: u64) -> Simulation {
    let base = scene("pair_trap", &[]);
    let dt = base.integrator.dt;
    // tau = 2 rho a^2 / (9 mu) = dt / ratio
    let rho = 9.0 * MU * dt / (setup.ratio * 2.0 * A * A);
    let Setup { scheme, drift, .. } = setup;
    let sets = [
        format!("integrator.scheme=\"{scheme}\""),
        format!("integrator.seed={seed}"),
        format!("integrator.drift_correction={drift}"),
        format!("particles.0.density={rho:e}"),
        format!("particles.1.density={rho:e}"),
        format!("forces.0.stiffness={:e}", 2.0 * (crate::system::K_B * base.fluid.temperature) / (A * A)),
    ];
    let sets: Vec<String> = sets.into_iter().chain(setup.extra.iter().cloned()).collect();
    let sc = scene("pair_trap", &sets);
    let mut sim = sc.simulation();
    let kt = sim.system.fluid.kt();
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_0fb0_17a4);
    let mut normal3 = |s: f64| Vector3::from_fn(|_, _| s * rng.sample::<f64, _>(StandardNormal));
    // relative coordinate: variance 2kT/k = a^2 per axis; centre of mass: kT/(2k) = a^2/4
    let rel = loop {
        let r = normal3(A);
        if r.norm() > 2.0 * A {
            break r;
        }
    };
    let cm = normal3(0.5 * A);
    sim.system.state.positions = vec![cm + 0.5 * rel, cm - 0.5 * rel];
    let (m, j) = (sim.system.particles[0].mass(), sim.system.particles[0].inertia());
    for i in 0..2 {
        let (v, w) = (normal3((kt / m).sqrt()), normal3((kt / j).sqrt()));
        sim.system.state.velocity[6 * i..6 * i + 3].copy_from_slice(v.as_slice());
        sim.system.state.velocity[6 * i + 3..6 * i + 6].copy_from_slice(w.as_slice());
    }
    sim
}

/// Fractions of steps: `[0]` overlapping, `[b >= 1]` in gap bin `b` among the steps without overlap
/// (the distribution outside contact, docs/physics.md §5.5), and the wall-clock seconds the run took; or the
/// failure that stopped the run.
fn run(setup: &Setup, seed: u64, steps: usize) -> Result<([f64; NB], f64), FailureKind> {
    let mut sim = pair(setup, seed);
    let mut count = [0.0; NB];
    let t0 = std::time::Instant::now();
    for _ in 0..steps {
        sim.step().map_err(|f| f.kind)?;
        let s = &sim.system.state;
        count[bin(((s.positions[0] - s.positions[1]).norm() - 2.0 * A) / A)] += 1.0;
    }
    Ok((outside_contact(count), t0.elapsed().as_secs_f64()))
}

/// Overlap fraction and the fractions of the other bins among the non-overlapping samples.
fn outside_contact(count: [f64; NB]) -> [f64; NB] {
    let total: f64 = count.iter().sum();
    let outside = total - count[0];
    let mut f = count.map(|c| c / outside.max(f64::MIN_POSITIVE));
    f[0] = count[0] / total;
    f
}

/// Outcome of one ensemble: per bin mean fraction and standard error, the runs' fractions, and the mean
/// wall-clock seconds per run.
pub struct Ensemble {
    pub mean: [f64; NB],
    pub se: [f64; NB],
    pub runs: Vec<[f64; NB]>,
    pub seconds: f64,
}

/// `runs` independent runs of `steps` steps each, in parallel; seeds `seed0..seed0 + runs`.
pub fn ensemble(setup: &Setup, runs: usize, steps: usize, seed0: u64) -> Result<Ensemble, FailureKind> {
    let out: Result<Vec<([f64; NB], f64)>, FailureKind> =
        (0..runs as u64).into_par_iter().map(|s| run(setup, seed0 + s, steps)).collect();
    let out = out?;
    let (mut mean, mut se) = ([0.0; NB], [0.0; NB]);
    for b in 0..NB {
        let x: Vec<f64> = out.iter().map(|f| f.0[b]).collect();
        (mean[b], se[b]) = mean_se(&x);
    }
    let seconds = out.iter().map(|f| f.1).sum::<f64>() / runs as f64;
    Ok(Ensemble { mean, se, runs: out.into_iter().map(|f| f.0).collect(), seconds })
}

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
    let cases: &[(&str, f64)] = if effort == Effort::Quick {
        &[("drag-implicit", 10.0), ("exponential", 0.1), ("overdamped", 10.0)]
    } else {
        &[
            ("drag-implicit", 0.1),
            ("drag-implicit", 10.0),
            ("exponential", 0.1),
            ("exponential", 10.0),
            ("overdamped", 10.0),
        ]
    };
    for (ci, &(scheme, ratio)) in cases.iter().enumerate() {
        let name = if scheme == "overdamped" { scheme.to_string() } else { format!("{scheme} dt/tau = {ratio}") };
        match ensemble(&Setup::new(scheme, ratio), runs, steps, 1000 * (ci as u64 + 1)) {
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
    let negative: &[&str] =
        if effort == Effort::Quick { &["drag-implicit"] } else { &["drag-implicit", "exponential", "overdamped"] };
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
    let refused = matches!(run(&Setup::new("explicit", 0.1), 7, steps), Err(FailureKind::Unstable { .. }));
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
        let setup =
            Setup { extra: vec![format!("integrator.dt={:e}", dt / div as f64)], ..Setup::new("overdamped", 0.1) };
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
