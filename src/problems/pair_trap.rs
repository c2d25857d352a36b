//! Equilibrium of a Brownian pair with lubrication and contact repulsion (docs/physics.md §1, §5.5): whatever
//! the mobility, positions are Boltzmann-distributed. Two spheres of radius `a` in a harmonic trap
//! `k = 2 kT / a^2` each: the centre of mass and the separation `r` decouple, and
//! `p(r) ~ r^2 exp(-k r^2 / (4 kT) - U_H(r) / kT)`, `U_H = (8/15) E* sqrt(a/2) (2a - r)^5/2` for overlaps.
//! Lubrication makes `R` diverge as the gap closes; a scheme that loses `kT div M` piles the pair up at
//! contact, where `det R` is large. The statistic: the fraction of time spent in gap bins near contact,
//! over independent runs started from the Boltzmann distribution (standard error from the spread of the
//! runs).

use super::scene;
use super::stats::mean_se;
use crate::integrate::Scheme;
use crate::simulation::{FailureKind, Simulation};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

/// Gap bins `(r - 2a) / a`: overlap (below 0), 0-0.01, 0.01-0.05, 0.05-0.2, 0.2-0.6, above 0.6.
pub const EDGES: [f64; 5] = [0.0, 0.01, 0.05, 0.2, 0.6];
pub const NB: usize = EDGES.len() + 1;
const A: f64 = 1e-6;
const MU: f64 = 1e-3;

pub fn bin(gap: f64) -> usize {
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
        let w = super::stats::simpson_weight(i, n);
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
    pub fn new(scheme: Scheme, ratio: f64) -> Self {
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
pub fn run(setup: &Setup, seed: u64, steps: usize) -> Result<([f64; NB], f64), FailureKind> {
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
