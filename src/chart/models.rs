//! Chart of hydrodynamic models (`free-draining`, `rpy`, `rpy+lubrication`, `lubrication`, `stokesian`,
//! `multiblob`):
//! error in the settling velocity of clusters of free spheres against cost per step (docs/physics.md §2,
//! §2.2, §3).
//!
//! Clusters of equal spheres (radius 10 um, density 2500 kg/m^3 in water, kT = 0) with gaps of 1 % of a
//! radius: a vertical doublet, a horizontal equilateral triplet, and a 13-sphere cuboctahedron (a centre
//! and its 12 close-packed neighbours). The quantity is the mean vertical velocity `M F` over the
//! cluster's spheres. Reference: for the doublet, the exact two-sphere solution (`rpy+lubrication` with
//! two spheres is the exact two-body resistance, validated in `two_spheres`); for the triplet and the
//! 13-cluster, `multiblob` with 162 blobs per sphere (shells within 3e-4 of converged on the `clusters`
//! validation, with the exact near field for close pairs' relative motion).

use crate::plot::{xy_chart, Axes, Series, Style};
use crate::scene::Scene;
use std::path::Path;
use std::time::Instant;

pub const MODELS: [&str; 6] = ["free-draining", "rpy", "rpy+lubrication", "lubrication", "stokesian", "multiblob"];
/// The reference of each cluster: the exact pair for the doublet, fine shells for the others.
fn reference(cluster_size: usize) -> (&'static str, &'static str) {
    if cluster_size == 2 {
        ("rpy+lubrication", "")
    } else {
        ("multiblob", "blobs_per_sphere = 162\n")
    }
}
const A: f64 = 1e-5;

/// Centres of the clusters, in radii (neighbours `2.02` radii apart).
pub fn clusters() -> Vec<(&'static str, Vec<[f64; 3]>)> {
    let d = 2.02;
    let h = d * 3f64.sqrt() / 2.0;
    let mut cubo = vec![[0.0; 3]];
    // cuboctahedron: permutations of (+-1, +-1, 0) / sqrt(2), scaled to the neighbour distance
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        for (si, sj) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            let mut p = [0.0; 3];
            p[i] = si * d / 2f64.sqrt();
            p[j] = sj * d / 2f64.sqrt();
            cubo.push(p);
        }
    }
    vec![
        ("doublet (vertical)", vec![[0.0, 0.0, 0.0], [0.0, 0.0, d]]),
        ("triplet (horizontal triangle)", vec![[0.0, 0.0, 0.0], [d, 0.0, 0.0], [d / 2.0, h, 0.0]]),
        ("13-sphere cuboctahedron", cubo),
    ]
}

/// One model on one cluster.
#[derive(Clone, Debug)]
pub struct ModelPoint {
    pub cluster: &'static str,
    pub model: &'static str,
    /// Mean settling velocity, m/s (positive downwards).
    pub velocity: f64,
    /// |velocity - reference| / reference.
    pub error: f64,
    /// Wall-clock seconds per step (best of 20 after the first).
    pub cost: f64,
}

fn scene(model: &str, extra: &str, centres: &[[f64; 3]]) -> Scene {
    let mut text = format!(
        "[fluid]\nviscosity = 1e-3\ndensity = 1000.0\n[gravity]\nacceleration = [0.0, 0.0, -9.81]\n[hydrodynamics]\nmodel = \"{model}\"\n{extra}\
         [integrator]\nscheme = \"overdamped\"\ndt = 1e-3\nsteps = 1\n"
    );
    for c in centres {
        text.push_str(&format!(
            "[[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {A:e}\ndensity = 2500.0\n",
            c[0] * A,
            c[1] * A,
            c[2] * A
        ));
    }
    Scene::parse(&text, "models chart", &[]).expect("models chart scene")
}

/// Mean settling velocity (one overdamped step at kT = 0: the velocity is `M F`) and the cost of the
/// following steps (best of 20; the first step also fills the lubrication tables).
fn settle(model: &str, extra: &str, centres: &[[f64; 3]]) -> (f64, f64) {
    let mut sim = scene(model, extra, centres).simulation();
    sim.step().expect("models chart step");
    let n = sim.system.len();
    let velocity = -(0..n).map(|i| sim.system.state.velocity[6 * i + 2]).sum::<f64>() / n as f64;
    let mut cost = f64::INFINITY;
    for _ in 0..20 {
        let t = Instant::now();
        sim.step().expect("models chart step");
        cost = cost.min(t.elapsed().as_secs_f64());
    }
    (velocity, cost)
}

pub fn run() -> Vec<ModelPoint> {
    let mut out = Vec::new();
    for (cluster, centres) in clusters() {
        let (model, extra) = reference(centres.len());
        let (reference, _) = settle(model, extra, &centres);
        for model in MODELS {
            let (velocity, cost) = settle(model, "", &centres);
            out.push(ModelPoint { cluster, model, velocity, error: (velocity - reference).abs() / reference, cost });
        }
    }
    out
}

/// Writes `models.csv` and `models_error_vs_cost.png` into `dir`.
pub fn write(points: &[ModelPoint], dir: &Path) -> Result<Vec<String>, String> {
    let mut csv = String::from("cluster,model,settling_velocity_m_per_s,relative_error,cost_s_per_step\n");
    for p in points {
        csv.push_str(&format!("{},{},{:e},{:e},{:e}\n", p.cluster, p.model, p.velocity, p.error, p.cost));
    }
    crate::io::write_text(&dir.join("models.csv"), &csv).map_err(|e| e.to_string())?;
    // the doublet's reference (rpy+lubrication) has no error to plot on a log axis: drawn at 1e-6, and said so
    let floor = 1e-6;
    let series: Vec<Series> = MODELS
        .iter()
        .map(|m| {
            let pts = points.iter().filter(|p| p.model == *m).map(|p| (p.cost, p.error.max(floor))).collect();
            let name = match *m {
                "rpy+lubrication" | "stokesian" => format!("{m} (exact for the doublet: drawn at 1e-6)"),
                "multiblob" => "multiblob, 42 blobs (reference: 162 blobs)".to_string(),
                _ => m.to_string(),
            };
            Series::new(name, pts, Style::Points)
        })
        .collect();
    let axes = Axes {
        title: "Models: settling of a doublet, triplet, 13-cluster (cost grows with N), gaps 1 % of a".into(),
        x_label: "wall-clock s per step".into(),
        y_label: "relative error of the mean settling velocity".into(),
        log_x: true,
        log_y: true,
    };
    xy_chart(&dir.join("models_error_vs_cost.png"), &axes, &series)?;
    Ok(vec!["models.csv".into(), "models_error_vs_cost.png".into()])
}
