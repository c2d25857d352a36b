//! Validation cases: each compares `dhd` against an exact or published number computed here
//! (docs/physics.md §8), with a tolerance derived from the method's error. The base scenes live in
//! `validation/*.toml` at the top of the repository and are compiled in.

pub(crate) mod bodies;
mod body_drift;
mod brownian_stress;
pub(crate) mod clusters;
mod collector;
mod collision;
mod contact;
mod coupled;
mod drag;
mod equilibrium;
mod filtration;
mod fractal;
mod joints;
pub mod nearfield;
mod ou;
mod pair;
mod schemes;
mod shear;
mod viscosity;
mod wall_brownian;
mod wall_shear;
mod walls;

pub use crate::problems::scene;
pub use crate::problems::stats::mean_se;

use crate::scene::Scene;
use crate::simulation::Simulation;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::Path;

/// Sample sizes: `Quick` for `cargo test`, `Full` for `dhd validate`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Effort {
    Quick,
    Full,
}

/// One compared quantity.
#[derive(Clone, Debug)]
pub struct Check {
    pub quantity: String,
    pub reference: f64,
    pub result: f64,
    /// |result - reference| / |reference| (or absolute where `reference` is 0).
    pub error: f64,
    /// Accepted error, same measure as `error`.
    pub tolerance: f64,
    /// Where the tolerance comes from (round-off, 3 standard errors of n samples, ...).
    pub basis: String,
}

impl Check {
    pub fn new(
        quantity: impl Into<String>,
        reference: f64,
        result: f64,
        tolerance: f64,
        basis: impl Into<String>,
    ) -> Self {
        let error =
            if reference != 0.0 { (result - reference).abs() / reference.abs() } else { (result - reference).abs() };
        Check { quantity: quantity.into(), reference, result, error, tolerance, basis: basis.into() }
    }
    /// A statistical check: passes within `k` standard errors `se` of the reference.
    pub fn within_se(quantity: impl Into<String>, reference: f64, result: f64, se: f64, k: f64, samples: &str) -> Self {
        let tol = k * se / reference.abs();
        Check::new(quantity, reference, result, tol, format!("{k} SE, SE = {se:.3e}, {samples}"))
    }
    /// Passes when `result >= threshold` (negative cases: an error that must be visible).
    pub fn at_least(quantity: impl Into<String>, threshold: f64, result: f64, basis: impl Into<String>) -> Self {
        let error = ((threshold - result) / threshold).max(0.0);
        Check { quantity: quantity.into(), reference: threshold, result, error, tolerance: 0.0, basis: basis.into() }
    }
    pub fn pass(&self) -> bool {
        self.error <= self.tolerance
    }
}

/// The outcome of one case.
#[derive(Clone, Debug, Default)]
pub struct Report {
    pub name: String,
    pub checks: Vec<Check>,
    pub plots: Vec<String>,
    pub notes: Vec<String>,
}

impl Report {
    pub fn new(name: &str) -> Self {
        Report { name: name.to_string(), ..Default::default() }
    }
    pub fn passed(&self) -> bool {
        !self.checks.is_empty() && self.checks.iter().all(Check::pass)
    }
    /// Draws `series` into `dir/file` and lists it with the report's plots (a failure becomes a note).
    pub fn plot(&mut self, dir: &Path, file: &str, axes: &crate::plot::Axes, series: &[crate::plot::Series]) {
        match crate::plot::xy_chart(&dir.join(file), axes, series) {
            Ok(()) => self.plots.push(file.into()),
            Err(err) => self.notes.push(format!("plot {file} failed: {err}")),
        }
    }
}

type CaseFn = fn(Effort, Option<&Path>) -> Report;

/// Every case: name, what it checks, and the function.
pub const CASES: [(&str, &str, CaseFn); 29] = [
    (
        "stokes_drag",
        "terminal velocity, angular velocity and settling of one sphere; discrete relaxation",
        drag::stokes_drag,
    ),
    ("rpy_pair", "velocities of two unequal spheres, one pushed or twisted, against the RPY tensors", pair::rpy_pair),
    ("rpy_positive_definite", "regularised RPY and its stresslet level stay positive definite with overlaps", pair::positive_definite),
    ("stokes_einstein", "translational and rotational diffusion coefficients", ou::stokes_einstein),
    (
        "ou_process",
        "equipartition, velocity autocorrelation and MSD against the OU process for dt/tau = 0.01..100",
        ou::ou_process,
    ),
    (
        "schemes",
        "explicit, drag-implicit, exponential, overdamped on free spheres: temperature, diffusion, failures",
        schemes::schemes,
    ),
    (
        "deterministic_limit",
        "settling doublet at kT = 0: every inertial scheme converges, order measured",
        schemes::deterministic_limit,
    ),
    (
        "coupled_diffusion",
        "cross-correlated displacements of two spheres against 2 kT M_ij t",
        coupled::coupled_diffusion,
    ),
    (
        "coupled_diffusion_iterative",
        "the same with the matrix-free far field: CG shifted solve, Lanczos Brownian force",
        coupled::coupled_diffusion_iterative,
    ),
    (
        "two_spheres",
        "exact two-sphere hydrodynamics: Stimson-Jeffery, Brenner, JO series, broadside",
        nearfield::two_spheres,
    ),
    (
        "batchelor_mobility",
        "Batchelor's pair mobility functions from the inverted pair resistance",
        nearfield::batchelor,
    ),
    (
        "contact",
        "Hertz impacts, viscoelastic restitution, friction, sub-stepping, Newton's third law",
        contact::impacts,
    ),
    (
        "pair_equilibrium",
        "Brownian pair with lubrication and contact: Boltzmann gap distribution per scheme, drift correction",
        equilibrium::pair_equilibrium,
    ),
    (
        "three_spheres",
        "three settling spheres: symmetry, and rpy vs rpy+lubrication vs lubrication",
        nearfield::three_spheres,
    ),
    (
        "clusters",
        "multiblob doublets against Stimson-Jeffery and Jeffrey-Onishi; touching chains: rpy, rpy+lubrication, multiblob",
        clusters::clusters,
    ),
    (
        "shear_pair",
        "stokesian pair in simple shear: fore-aft symmetry, reversibility and a closed orbit, converging with dt",
        shear::shear_pair,
    ),
    (
        "einstein",
        "stokesian stresslets: an isolated sphere's and dilute random clouds' intrinsic viscosity against Einstein's 5/2",
        viscosity::einstein,
    ),
    (
        "brownian_stress",
        "Brady's Brownian stress of stokesian: random finite difference against central differences, and no stress at equilibrium",
        brownian_stress::brownian_stress,
    ),
    (
        "fractal",
        "fractal aggregates: the law N = k_f (R_g/a)^D_f, contact, connection, and the pair count's slope",
        fractal::fractal,
    ),
    (
        "rigid_bodies",
        "rigid bodies: a doublet against the exact pair projected and Stimson-Jeffery, a free body in vacuum, Brownian equipartition",
        bodies::rigid_bodies,
    ),
    (
        "distance_joints",
        "distance joints: an unequal doublet against the constrained pair's saddle point, the joint over long Brownian runs, equipartition with spins",
        joints::distance_joints,
    ),
    (
        "collector_flow",
        "Happel's sphere-in-cell and Stokes flow past a sphere: boundary conditions, flux, wall shear, tracers on streamlines",
        collector::collector_flow,
    ),
    (
        "sphere_wall",
        "one sphere near a hydrodynamic wall: Brenner's table, reflection series, lubrication limits, Rotne-Prager-Blake",
        walls::sphere_wall,
    ),
    (
        "wall_approach",
        "a sphere settling onto a wall: time to each gap against Brenner's resistance integrated; rpy alone too soon",
        walls::wall_approach,
    ),
    (
        "wall_shear",
        "flows meeting a no-slip surface: the held sphere against Goldman, Cox & Brenner, a free one's lag, the collector's shear and stagnation",
        wall_shear::wall_shear,
    ),
    (
        "wall_diffusion",
        "short-time Brownian diffusion normal and parallel to a wall against kT R(h)^-1 (Brenner, O'Neill, Faxen)",
        wall_brownian::wall_diffusion,
    ),
    (
        "sedimentation_equilibrium",
        "Brownian spheres settled onto a wall reach the barometric distribution with kT div M, pile up without it",
        wall_brownian::sedimentation_equilibrium,
    ),
    (
        "collision_efficiency",
        "dhd study collision against Batchelor's relative trajectory integrated independently, three attraction numbers",
        collision::collision_efficiency,
    ),
    (
        "filtration_limits",
        "dhd study filtration against interception with gravity (exact) and the Levich boundary layer at three Peclet numbers",
        filtration::filtration_limits,
    ),
];

/// A simulation of a validation scene.
pub fn simulation(scene: &Scene) -> Simulation {
    scene.simulation()
}

/// Runs the named cases (all if `names` is empty).
pub fn run_cases(names: &[String], effort: Effort, out: Option<&Path>, progress: bool) -> Result<Vec<Report>, String> {
    for n in names {
        if !CASES.iter().any(|c| c.0 == n) {
            let known: Vec<&str> = CASES.iter().map(|c| c.0).collect();
            return Err(format!("unknown validation case `{n}`; known cases: {}", known.join(", ")));
        }
    }
    if let Some(o) = out {
        crate::io::prepare_dir(o).map_err(|e| e.to_string())?;
    }
    let mut reports = Vec::new();
    let chosen: Vec<_> = CASES.iter().filter(|c| names.is_empty() || names.iter().any(|n| n == c.0)).collect();
    let bar = if progress { ProgressBar::new(chosen.len() as u64) } else { ProgressBar::hidden() };
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} cases  {elapsed} elapsed, ETA {eta}  {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    for (name, _, f) in chosen {
        bar.set_message(name.to_string());
        let t = std::time::Instant::now();
        let mut r = f(effort, out);
        r.notes.push(format!("wall time {:.1} s", t.elapsed().as_secs_f64()));
        bar.println(format!(
            "{name}: {} ({:.1} s)",
            if r.passed() { "pass" } else { "FAIL" },
            t.elapsed().as_secs_f64()
        ));
        bar.inc(1);
        reports.push(r);
    }
    bar.finish_and_clear();
    Ok(reports)
}

/// The validation table as Markdown.
pub fn markdown(reports: &[Report]) -> String {
    let mut s = String::from("| case | quantity | reference | result | error | tolerance | pass | basis |\n|---|---|---|---|---|---|---|---|\n");
    for r in reports {
        for c in &r.checks {
            s.push_str(&format!(
                "| {} | {} | {:.6e} | {:.6e} | {:.2e} | {:.2e} | {} | {} |\n",
                r.name,
                c.quantity.replace('|', "\\|"),
                c.reference,
                c.result,
                c.error,
                c.tolerance,
                if c.pass() { "yes" } else { "**NO**" },
                c.basis
            ));
        }
    }
    for r in reports {
        if !r.plots.is_empty() || !r.notes.is_empty() {
            s.push_str(&format!("\n### {}\n", r.name));
            for n in &r.notes {
                s.push_str(&format!("- {n}\n"));
            }
            for p in &r.plots {
                s.push_str(&format!("\n![{p}]({p})\n"));
            }
        }
    }
    s
}
