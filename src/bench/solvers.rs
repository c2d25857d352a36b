//! `dhd bench --solvers`: dense against matrix-free (iterative) `rpy` (docs/performance.md, "Dense against
//! iterative"): time per Brownian step, the memory the hydrodynamics hold and the Krylov iterations, against
//! N, and the crossover.

use crate::plot::{Axes, Series, Style};
use crate::scene::Scene;
use std::time::Instant;

/// One measurement.
#[derive(Clone, Debug)]
pub struct SolverRow {
    pub n: usize,
    pub solver: &'static str,
    pub scheme: &'static str,
    pub seconds_per_step: f64,
    /// Bytes of the hydrodynamics' matrices (dense) or Krylov vectors and columns (iterative).
    pub bytes: u64,
    /// Mobility products per step and the most iterations of one Krylov method (iterative only).
    pub products_per_step: f64,
    pub most_iterations: u64,
}

/// `n` Brownian spheres of radius 1 um at random at volume fraction 0.05 in water at 298 K, `rpy`.
pub fn brownian_suspension(n: usize, solver: &str, scheme: &str) -> Scene {
    let side = (n as f64 * 4.0 / 3.0 * std::f64::consts::PI * 1e-18 / 0.05).cbrt();
    let text = format!(
        "[fluid]\nviscosity = 1e-3\ndensity = 1000\ntemperature = 298.15\n\
         [hydrodynamics]\nmodel = \"rpy\"\nsolver = \"{solver}\"\n\
         [integrator]\nscheme = \"{scheme}\"\ndt = 1e-6\nsteps = 10\nseed = 1\n\
         [[random]]\ncount = {n}\nradius = 1e-6\ndensity = 1050\nbox_min = [0, 0, 0]\n\
         box_max = [{side:e}, {side:e}, {side:e}]\n"
    );
    Scene::parse(&text, "bench-solvers", &[]).expect("the bench scene is valid")
}

/// Times `steps` steps (after one untimed) of [`brownian_suspension`] for each size, with the dense solver up to
/// `dense_up_to` spheres and the iterative one at every size, both with `scheme`.
pub fn measure_solvers(sizes: &[usize], dense_up_to: usize, scheme: &'static str, steps: usize) -> Vec<SolverRow> {
    let mut rows = Vec::new();
    for &n in sizes {
        for solver in ["dense", "iterative"] {
            if solver == "dense" && n > dense_up_to {
                continue;
            }
            eprintln!("solvers: N = {n}, {solver}, {scheme} ...");
            let mut sim = brownian_suspension(n, solver, scheme).simulation();
            if sim.step().is_err() {
                continue;
            }
            if let Some(mf) = sim.hydro.matrix_free_state() {
                mf.take_iterations();
            }
            let start = Instant::now();
            let done = (0..steps).take_while(|_| sim.step().is_ok()).count().max(1);
            let seconds_per_step = start.elapsed().as_secs_f64() / done as f64;
            let (bytes, products_per_step, most_iterations) = match sim.hydro.matrix_free_state() {
                Some(mf) => {
                    let it = mf.take_iterations();
                    (mf.bytes(), it.products as f64 / done as f64, it.most)
                }
                None => (sim.hydro.dense_bytes(), 0.0, 0),
            };
            rows.push(SolverRow { n, solver, scheme, seconds_per_step, bytes, products_per_step, most_iterations });
        }
    }
    rows
}

/// Where the iterative step becomes the faster one, among the sizes where both ran.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Crossover {
    /// At this N, interpolated on log axes between the measured sizes around it.
    At(f64),
    /// Iterative already at the smallest size, or dense still at the largest.
    Below(usize),
    Above(usize),
    /// Fewer than two sizes with both.
    Unknown,
}

/// The crossover of the `rows` of one scheme.
pub fn crossover(rows: &[SolverRow]) -> Crossover {
    let time = |n: usize, s: &str| rows.iter().find(|r| r.n == n && r.solver == s).map(|r| r.seconds_per_step);
    let mut both: Vec<(usize, f64)> =
        rows.iter().filter_map(|r| Some((r.n, (time(r.n, "dense")? / time(r.n, "iterative")?).ln()))).collect();
    both.sort_by_key(|b| b.0);
    both.dedup_by_key(|b| b.0);
    // ln(dense / iterative) crosses 0 upwards
    let at = both.windows(2).find(|w| w[0].1 < 0.0 && w[1].1 >= 0.0).map(|w| {
        let (x0, x1) = ((w[0].0 as f64).ln(), (w[1].0 as f64).ln());
        (x0 + (x1 - x0) * (-w[0].1) / (w[1].1 - w[0].1)).exp()
    });
    match (at, both.first(), both.last()) {
        (Some(n), _, _) => Crossover::At(n),
        (None, Some(first), Some(_)) if both.len() >= 2 && first.1 >= 0.0 => Crossover::Below(first.0),
        (None, Some(_), Some(last)) if both.len() >= 2 && last.1 < 0.0 => Crossover::Above(last.0),
        _ => Crossover::Unknown,
    }
}

/// The table of `rows` (Markdown) with the crossover and the peak memory of the process.
pub fn solvers_report(rows: &[SolverRow]) -> String {
    let mut t = String::from(
        "| N | solver | scheme | s per step | memory held (MB) | products per step | most iterations |\n|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let krylov = |v: String| if r.solver == "iterative" { v } else { "-".into() };
        t.push_str(&format!(
            "| {} | {} | {} | {:.3e} | {:.1} | {} | {} |\n",
            r.n,
            r.solver,
            r.scheme,
            r.seconds_per_step,
            r.bytes as f64 / 1e6,
            krylov(format!("{:.1}", r.products_per_step)),
            krylov(r.most_iterations.to_string())
        ));
    }
    let overdamped: Vec<SolverRow> = rows.iter().filter(|r| r.scheme == "overdamped").cloned().collect();
    t.push_str(&match crossover(&overdamped) {
        Crossover::At(n) => format!("\nCrossover (overdamped): the iterative step is the faster from N = {n:.0} on.\n"),
        Crossover::Below(n) => format!("\nThe iterative step is the faster at every size measured, from N = {n}.\n"),
        Crossover::Above(n) => format!("\nThe dense step is the faster at every size measured, up to N = {n}.\n"),
        Crossover::Unknown => "\nFewer than two sizes ran both solvers: no crossover.\n".into(),
    });
    if let Some(kb) = peak_rss_kb() {
        t.push_str(&format!("Peak memory of the process over the whole bench: {:.0} MB.\n", kb as f64 / 1e3));
    }
    t
}

/// Time per step against N, one line per solver (log axes).
pub fn solvers_chart(rows: &[SolverRow], path: &std::path::Path) -> Result<(), String> {
    let line = |solver: &str| {
        let points = rows.iter().filter(|r| r.solver == solver).map(|r| (r.n as f64, r.seconds_per_step)).collect();
        Series::new(format!("{solver} ({})", rows.first().map_or("", |r| r.scheme)), points, Style::Line)
    };
    let axes = Axes {
        title: "Brownian rpy step: dense against matrix-free".into(),
        x_label: "N (spheres)".into(),
        y_label: "seconds per step".into(),
        log_x: true,
        log_y: true,
    };
    crate::plot::xy_chart(path, &axes, &[line("dense"), line("iterative")])
}

/// The process's peak resident memory (Linux `VmHWM`), kB.
fn peak_rss_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    status.lines().find(|l| l.starts_with("VmHWM:"))?.split_whitespace().nth(1)?.parse().ok()
}
