//! `dhd bench --plans` (docs/planner.md §4): every ready and validation scene and the showcase scenes, run with `auto` and
//! with the reference it simplifies for the same steps; the observables compared against the budget, and the
//! time per step of each.

use crate::scene::Scene;
use nalgebra::Vector3;
use std::path::Path;
use std::time::Instant;

/// One scene's comparison.
#[derive(Clone, Debug)]
pub struct PlanRow {
    pub name: String,
    pub particles: usize,
    pub reference: String,
    pub planned: String,
    pub estimated: f64,
    /// The observable's difference between the two runs, and how it was measured.
    pub measured: f64,
    pub measure: &'static str,
    pub steps: u64,
    pub reference_seconds: f64,
    pub planned_seconds: f64,
}

/// The showcase scenes of issue #17, as scene text: name, text.
pub fn showcases() -> Vec<(String, String)> {
    let a = 1e-5;
    let lattice = |side: usize, spacing: f64, offset: Vector3<f64>, jitter: f64| {
        let mut out = Vec::new();
        let mut s = 0x9E37_79B9_7F4A_7C15u64;
        let mut u = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for i in 0..side {
            for j in 0..side {
                for k in 0..side {
                    let d = Vector3::new(u(), u(), u()) * jitter;
                    out.push(offset + Vector3::new(i as f64, j as f64, k as f64) * spacing + d);
                }
            }
        }
        out
    };
    let text = |head: &str, x: &[Vector3<f64>], radius: f64, density: f64| {
        let mut t = format!(
            "[fluid]\nviscosity = 1e-3\ndensity = 1000\n{head}\n[gravity]\nacceleration = [0, 0, -9.81]\n\
             [hydrodynamics]\nmodel = \"auto\"\n[output]\nevery = 10\n"
        );
        for p in x {
            t.push_str(&format!(
                "[[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {radius:e}\ndensity = {density}\n",
                p.x, p.y, p.z
            ));
        }
        t
    };
    let groups: Vec<Vector3<f64>> = [0.0, 1.0, 2.0, 3.0]
        .iter()
        .flat_map(|&g| lattice(3, 3.0 * a, Vector3::new(g * 100.0 * a, 0.0, 0.0), 0.2 * a))
        .collect();
    let loose: Vec<Vector3<f64>> = (0..8)
        .flat_map(|g| {
            let corner = Vector3::new((g % 2) as f64, (g / 2 % 2) as f64, (g / 4) as f64) * 60.0 * a;
            lattice(3, 6.0 * a, corner, 0.2 * a)
        })
        .collect();
    vec![
        (
            "heavy grains (20 um glass) at 300 K".into(),
            text(
                "temperature = 300\n[integrator]\nscheme = \"auto\"\ndt = 1e-3\nsteps = 40",
                &lattice(4, 12.0 * a, Vector3::zeros(), 2.0 * a),
                2.0 * a,
                2500.0,
            ),
        ),
        (
            "dilute Brownian colloids, dt >> tau".into(),
            text(
                "temperature = 300\n[integrator]\nscheme = \"auto\"\ndt = 1e-4\nsteps = 40",
                &lattice(4, 20.0 * 5e-7, Vector3::zeros(), 5e-7),
                5e-7,
                1050.0,
            ),
        ),
        (
            "bed at volume fraction 0.15, few pairs near contact".into(),
            text(
                "temperature = 0\n[plan]\ntolerance = 0.05\n[integrator]\nscheme = \"auto\"\ndt = 1e-5\nsteps = 40",
                &lattice(5, 3.0 * a, Vector3::zeros(), 0.4 * a),
                a,
                2500.0,
            ),
        ),
        (
            "four compact groups 100 radii apart".into(),
            text("temperature = 0\n[integrator]\nscheme = \"auto\"\ndt = 2e-5\nsteps = 40", &groups, a, 2500.0),
        ),
        (
            "four compact groups 100 radii apart, reference rpy".into(),
            text(
                "temperature = 0\n[plan]\nreference = \"rpy\"\n[integrator]\nscheme = \"auto\"\ndt = 2e-5\nsteps = 40",
                &groups,
                a,
                2500.0,
            ),
        ),
        (
            "eight loose groups 60 radii apart (spacing 6 radii), budget 5 %".into(),
            text(
                "temperature = 0\n[plan]\ntolerance = 0.05\n[integrator]\nscheme = \"auto\"\ndt = 2e-5\nsteps = 40",
                &loose,
                a,
                2500.0,
            ),
        ),
    ]
}

/// Runs `scene` for its steps and returns the final positions and the seconds the steps took.
fn run(scene: &Scene) -> Result<(Vec<Vector3<f64>>, f64), String> {
    let mut sim = scene.simulation();
    let start = Instant::now();
    for _ in 0..scene.integrator.steps {
        sim.step().map_err(|e| e.to_string())?;
    }
    Ok((sim.system.state.positions.clone(), start.elapsed().as_secs_f64()))
}

/// Compares `auto` against its reference on the scene `text` (read as `file`) for at most `steps` steps.
pub fn compare(name: &str, text: &str, file: &str, steps: u64) -> Result<PlanRow, String> {
    let read = |sets: &[String]| Scene::parse(text, file, sets).map_err(|e| e.to_string());
    let base = read(&[])?;
    // a dense reference of more than 500 spheres costs minutes per step here (the validation ensemble's 1000
    // free Brownian spheres against rpy+lubrication with exponential modes): two steps
    let steps = base.integrator.steps.min(if base.particles.len() > 500 { steps.min(2) } else { steps });
    let limit = format!("integrator.steps={steps}");
    let auto_sets = ["hydrodynamics.model=\"auto\"".to_string(), "integrator.scheme=\"auto\"".into(), limit.clone()];
    let planned = read(&auto_sets)?;
    let plan = planned.plan.clone().ok_or("no plan")?;
    // the reference is one dense block, whatever grouping the scene names
    let mut reference_sets = vec![
        format!("hydrodynamics.model=\"{}\"", plan.reference),
        format!("integrator.scheme=\"{}\"", plan.reference_scheme),
        "hydrodynamics.block_gap=0".into(),
        limit,
    ];
    if plan.reference.near_field() {
        reference_sets.push(format!("hydrodynamics.lubrication_cutoff={}", dhd_core::hydro::twobody::table::XI_MAX));
    }
    let reference = read(&reference_sets)?;
    let start = reference.system().state.positions;
    let (x_ref, t_ref) = run(&reference)?;
    let (x_auto, t_auto) = run(&planned)?;
    let (measured, measure) = if plan.brownian {
        // both runs are noisy: the mean-square displacements agree to their sampling error only
        let msd = |x: &[Vector3<f64>]| x.iter().zip(&start).map(|(a, b)| (a - b).norm_squared()).sum::<f64>();
        ((msd(&x_auto) / msd(&x_ref) - 1.0).abs(), "MSD ratio - 1 (sampling error sqrt(4/3N))")
    } else {
        let travel = x_ref.iter().zip(&start).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
        let diff = x_auto.iter().zip(&x_ref).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
        (if travel > 0.0 { diff / travel } else { 0.0 }, "largest position difference / largest travel")
    };
    Ok(PlanRow {
        name: name.to_string(),
        particles: base.particles.len(),
        reference: format!("{} {}", plan.reference, plan.reference_scheme),
        planned: format!(
            "{} {}{}{}{}",
            plan.model,
            plan.scheme,
            if plan.brownian {
                ""
            } else if reference.fluid.temperature > 0.0 {
                ", no noise"
            } else {
                ""
            },
            if plan.reuse_distance > 0.0 { format!(", reuse {:.1e}", plan.reuse_distance) } else { String::new() },
            if plan.blocks > 1 { format!(", {} blocks", plan.blocks) } else { String::new() }
        ),
        estimated: plan.error(),
        measured,
        measure,
        steps,
        reference_seconds: t_ref,
        planned_seconds: t_auto,
    })
}

/// Every scene in the folders `dirs` (`configs/`, `validation/`; study and sweep files are left to their commands) and the
/// showcases, at most `steps` steps each.
pub fn measure_plans(dirs: &[&Path], steps: u64) -> Vec<Result<PlanRow, String>> {
    let mut cases: Vec<(String, String, String)> = Vec::new();
    let mut files: Vec<_> = Vec::new();
    for dir in dirs {
        let mut found: Vec<_> =
            std::fs::read_dir(dir).map(|d| d.flatten().map(|e| e.path()).collect()).unwrap_or_default();
        found.sort();
        files.extend(found);
    }
    for path in files.into_iter().filter(|p| p.extension().is_some_and(|e| e == "toml")) {
        let Ok(text) = std::fs::read_to_string(&path) else { continue };
        if text.lines().any(|l| l.trim() == "[study]" || l.trim() == "[[sweep]]") {
            continue;
        }
        let name = path.display().to_string();
        cases.push((name, text, path.display().to_string()));
    }
    for (name, text) in showcases() {
        cases.push((name.clone(), text, name));
    }
    cases
        .into_iter()
        .map(|(name, text, file)| {
            eprintln!("plans: {name}...");
            compare(&name, &text, &file, steps).map_err(|e| format!("{name}: {e}"))
        })
        .collect()
}

/// The comparison as a markdown table.
pub fn plans_table(rows: &[Result<PlanRow, String>]) -> String {
    let mut t = String::from(
        "| scene | N | steps | reference | auto | estimated error | measured | measure | reference s/step | auto s/step | speed-up |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        match r {
            Ok(r) => t.push_str(&format!(
                "| {} | {} | {} | {} | {} | {:.1e} | {:.1e} | {} | {:.2e} | {:.2e} | {:.1} |\n",
                r.name,
                r.particles,
                r.steps,
                r.reference,
                r.planned,
                r.estimated,
                r.measured,
                r.measure,
                r.reference_seconds / r.steps as f64,
                r.planned_seconds / r.steps as f64,
                r.reference_seconds / r.planned_seconds.max(1e-12)
            )),
            Err(e) => t.push_str(&format!("| {e} | | | | | | | | | | |\n")),
        }
    }
    t
}
