//! Chart of a rigid body's own friction (docs/physics.md §9): the error in the settling velocity of rigid
//! touching clusters of 1 um spheres against cost per step, for each model's per-step `K^T R K` and for the
//! converged own friction (`friction = "converged"`: `multiblob` with 162 blobs per sphere once, turned
//! with the body).
//!
//! Reference: the bare shells extrapolated to an infinitely fine shell from 42 and 162 blobs (the
//! `clusters` validation's reference, checked on doublets against Stimson-Jeffery). The converged
//! friction's one-off cost is written beside its cost per step.

use crate::plot::{xy_chart, Axes, Series, Style};
use crate::validation::bodies::{drag_per_sphere, settling_cluster};
use crate::validation::clusters::{chain, shells, tetrahedron};
use nalgebra::Vector3;
use std::path::Path;
use std::time::Instant;

/// The alternatives: a label, the model, the body's friction.
const ALTERNATIVES: [(&str, &str, &str); 6] = [
    ("free-draining", "free-draining", "model"),
    ("rpy", "rpy", "model"),
    ("rpy+lubrication", "rpy+lubrication", "model"),
    ("stokesian", "stokesian", "model"),
    ("multiblob (42 blobs every step)", "multiblob", "model"),
    ("converged own friction", "rpy", "converged"),
];

/// One alternative on one rigid cluster.
#[derive(Clone, Debug)]
pub struct BodyPoint {
    pub cluster: &'static str,
    pub alternative: &'static str,
    /// Drag per sphere, units of `6 pi mu a U`.
    pub drag: f64,
    /// Relative error of the settling velocity, `|f_ref / f - 1|`.
    pub error: f64,
    /// Wall-clock seconds per step (best of 5 after the first).
    pub cost: f64,
    /// Wall-clock seconds to build the simulation (the converged friction's multiblob solve).
    pub setup: f64,
}

fn clusters() -> Vec<(&'static str, Vec<Vector3<f64>>, usize)> {
    vec![
        ("chain of 3, along", chain(3), 0),
        ("chain of 10, along", chain(10), 0),
        ("chain of 10, across", chain(10), 1),
        ("tetrahedron", tetrahedron(), 0),
    ]
}

pub fn run() -> Vec<BodyPoint> {
    let mut out = Vec::new();
    for (cluster, x, axis) in clusters() {
        let reference = shells(&x, axis)[2];
        for (alternative, model, friction) in ALTERNATIVES {
            let start = Instant::now();
            let mut sim = settling_cluster(model, friction, &x, axis);
            let setup = start.elapsed().as_secs_f64();
            sim.step().expect("rigid cluster step");
            let drag = drag_per_sphere(&sim, axis);
            let mut cost = f64::INFINITY;
            for _ in 0..5 {
                let t = Instant::now();
                sim.step().expect("rigid cluster step");
                cost = cost.min(t.elapsed().as_secs_f64());
            }
            out.push(BodyPoint { cluster, alternative, drag, error: (reference / drag - 1.0).abs(), cost, setup });
        }
    }
    out
}

/// Writes `bodies.csv` and `bodies_error_vs_cost.png` into `dir`.
pub fn write(points: &[BodyPoint], dir: &Path) -> Result<Vec<String>, String> {
    let mut csv = String::from("cluster,alternative,drag_per_sphere,relative_error,cost_s_per_step,setup_s\n");
    for p in points {
        csv.push_str(&format!(
            "{},{},{:e},{:e},{:e},{:e}\n",
            p.cluster, p.alternative, p.drag, p.error, p.cost, p.setup
        ));
    }
    crate::io::write_text(&dir.join("bodies.csv"), &csv).map_err(|e| e.to_string())?;
    let series: Vec<Series> = ALTERNATIVES
        .iter()
        .map(|(name, _, friction)| {
            let mine: Vec<&BodyPoint> = points.iter().filter(|p| p.alternative == *name).collect();
            let name = if *friction == "converged" {
                let setup = mine.iter().fold(0.0f64, |m, p| m.max(p.setup));
                format!("{name} (once: up to {setup:.1} s)")
            } else {
                name.to_string()
            };
            let labels = mine.iter().map(|p| p.cluster.to_string()).collect();
            Series::new(name, mine.iter().map(|p| (p.cost, p.error)).collect(), Style::Points).with_point_labels(labels)
        })
        .collect();
    let axes = Axes {
        title: "Rigid touching clusters settling: per-step models against the converged own friction".into(),
        x_label: "wall-clock s per step".into(),
        y_label: "relative error of the settling velocity (reference: extrapolated shells)".into(),
        log_x: true,
        log_y: true,
    };
    xy_chart(&dir.join("bodies_error_vs_cost.png"), &axes, &series)?;
    Ok(vec!["bodies.csv".into(), "bodies_error_vs_cost.png".into()])
}
