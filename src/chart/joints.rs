//! `dhd chart`, distance joints (docs/physics.md §9): where the seed's HydroRattle (`joint_solver = "seed"`,
//! constraint impulses distributed by the masses) fails and the frame coordinates (the default) do not.
//!
//! Problem: the seed's Figure 4 dimer (radii 15 and 10 um, specific gravity 2.75, gap 0.1 of the mean
//! radius), hanging end-on with the heavier sphere below, settling in water with `rpy` or `free-draining`.
//! Its steady velocity is the overdamped `(K'^T R K')^-1 K'^T q`, the reference (one overdamped step). Each
//! point runs 20 tau of the larger sphere (at least 20 steps) and reports the relative error of the
//! centre-of-mass velocity. Drag makes the free spheres fall at different speeds within a step;
//! distributing the constraint impulse by the masses keeps the momentum of that unconstrained step instead
//! of balancing the drag. The error is the larger the more the free spheres' speeds differ: with `rpy` the
//! close pair drags itself along and the error is small; free-draining shows it whole.

use super::classify;
use crate::plot::{xy_chart, Axes, Series, Style};
use crate::scene::Scene;
use std::path::Path;
use std::time::Instant;

pub(crate) const RADII: [f64; 2] = [1.5e-5, 1.0e-5];
pub(crate) const RHO: f64 = 2750.0;
const MU: f64 = 1e-3;
pub const RATIOS: [f64; 6] = [1e-2, 1e-1, 1.0, 10.0, 100.0, 1e3];

/// One measured point.
#[derive(Clone, Debug)]
pub struct JointPoint {
    pub solver: &'static str,
    pub model: &'static str,
    pub scheme: &'static str,
    /// `dt / tau` of the smaller sphere.
    pub ratio: f64,
    pub error: f64,
    /// Wall-clock seconds per simulated second.
    pub cost: f64,
    pub status: &'static str,
}

pub(crate) fn tau(a: f64) -> f64 {
    2.0 * RHO * a * a / (9.0 * MU)
}

pub(crate) fn scene(solver: &str, model: &str, scheme: &str, dt: f64, steps: u64) -> String {
    let d = (RADII[0] + RADII[1]) * 1.05;
    format!(
        "[fluid]\nviscosity = {MU:e}\ndensity = 1000.0\n[gravity]\nacceleration = [0.0, 0.0, -9.81]\n\
         [hydrodynamics]\nmodel = \"{model}\"\n[integrator]\nscheme = \"{scheme}\"\ndt = {dt:e}\nsteps = {steps}\n\
         [bodies.dimer]\njoint = \"distance\"\njoint_solver = \"{solver}\"\n\
         [[particles]]\nposition = [0.0, 0.0, 0.0]\nradius = {:e}\ndensity = {RHO}\nbody = \"dimer\"\n\
         [[particles]]\nposition = [0.0, 0.0, {d:e}]\nradius = {:e}\ndensity = {RHO}\nbody = \"dimer\"\n",
        RADII[0], RADII[1]
    )
}

/// The centre-of-mass velocity (z) after `steps` steps, and the wall time; `None` if a step failed.
pub(crate) fn settle(text: &str) -> Option<(f64, f64)> {
    let scene = Scene::parse(text, "chart/joint", &[]).ok()?;
    let steps = scene.integrator.steps;
    let mut sim = scene.simulation();
    let start = Instant::now();
    for _ in 0..steps {
        sim.step().ok()?;
    }
    let s = &sim.system;
    let m: Vec<f64> = s.particles.iter().map(|p| p.mass()).collect();
    let v = (s.state.translational(0).z * m[0] + s.state.translational(1).z * m[1]) / (m[0] + m[1]);
    v.is_finite().then_some((v, start.elapsed().as_secs_f64()))
}

pub fn run() -> Vec<JointPoint> {
    let small = tau(RADII[1]);
    let mut out = Vec::new();
    for model in ["rpy", "free-draining"] {
        let reference = settle(&scene("frame", model, "overdamped", 1e3 * small, 1)).map_or(f64::NAN, |r| r.0);
        for (solver, scheme) in
            [("frame", "drag-implicit"), ("seed", "drag-implicit"), ("frame", "explicit"), ("seed", "explicit")]
        {
            for ratio in RATIOS {
                let dt = ratio * small;
                let steps = ((20.0 * tau(RADII[0]) / dt).ceil() as u64).max(20);
                let (error, cost) = match settle(&scene(solver, model, scheme, dt, steps)) {
                    Some((v, wall)) => ((v / reference - 1.0).abs(), wall / (dt * steps as f64)),
                    None => (f64::INFINITY, f64::NAN),
                };
                out.push(JointPoint { solver, model, scheme, ratio, error, cost, status: classify(error, 0.0) });
            }
        }
    }
    out
}

/// `joints.csv` and `joints.png` in `dir`.
pub fn write(points: &[JointPoint], dir: &Path) -> Result<Vec<String>, String> {
    let mut csv = String::from("solver,model,scheme,dt_over_tau,error,cost_s_per_s,status\n");
    for p in points {
        let (s, m, c) = (p.solver, p.model, p.scheme);
        csv.push_str(&format!("{s},{m},{c},{:e},{:e},{:e},{}\n", p.ratio, p.error, p.cost, p.status));
    }
    std::fs::write(dir.join("joints.csv"), csv).map_err(|e| format!("{}: {e}", dir.join("joints.csv").display()))?;
    let mut series = Vec::new();
    // the explicit scheme's points are the same for both solvers and both models until it is unstable
    for (solver, model, scheme) in [
        ("frame", "rpy", "drag-implicit"),
        ("seed", "rpy", "drag-implicit"),
        ("frame", "free-draining", "drag-implicit"),
        ("seed", "free-draining", "drag-implicit"),
        ("seed", "rpy", "explicit"),
    ] {
        let pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.solver == solver && p.model == model && p.scheme == scheme && p.error.is_finite())
            // an exact point is drawn at round-off
            .map(|p| (p.ratio, p.error.max(1e-16)))
            .collect();
        let label = if solver == "frame" { "frame coordinates" } else { "seed's HydroRattle" };
        let style = if solver == "frame" { Style::Line } else { Style::Dashed };
        series.push(Series::new(format!("{label}, {model}, {scheme}"), pts, style));
    }
    let axes = Axes {
        title: "Distance-jointed dimer: steady settling velocity error (missing points: unstable)".into(),
        x_label: "dt / tau (smaller sphere)".into(),
        y_label: "relative error of the settling velocity".into(),
        log_x: true,
        log_y: true,
    };
    xy_chart(&dir.join("joints.png"), &axes, &series)?;
    Ok(vec!["joints.csv".into(), "joints.png".into()])
}
