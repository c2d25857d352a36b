//! `dhd bench --solvers`: dense against matrix-free (iterative) `rpy` and `rpy+lubrication`
//! (docs/performance.md, "Dense against iterative"): time per Brownian step, the memory the hydrodynamics hold
//! and the Krylov iterations, against N, and the crossovers.

use crate::plot::{Axes, Series, Style};
use crate::scene::Scene;
use std::time::Instant;

/// What is stepped: Brownian spheres of radius 1 um at random at volume fraction `phi` in water at 298 K.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Suspension {
    pub model: &'static str,
    pub phi: f64,
    pub scheme: &'static str,
}

impl Suspension {
    /// The dilute `rpy` suspension of the far-field measurements.
    pub fn dilute(scheme: &'static str) -> Suspension {
        Suspension { model: "rpy", phi: 0.05, scheme }
    }

    /// `n` spheres of this suspension with `solver`.
    pub fn scene(&self, n: usize, solver: &str) -> Scene {
        let side = (n as f64 * 4.0 / 3.0 * std::f64::consts::PI * 1e-18 / self.phi).cbrt();
        let text = format!(
            "[fluid]\nviscosity = 1e-3\ndensity = 1000\ntemperature = 298.15\n\
             [hydrodynamics]\nmodel = \"{}\"\nsolver = \"{solver}\"\n\
             [integrator]\nscheme = \"{}\"\ndt = 1e-6\nsteps = 10\nseed = 1\n\
             [[random]]\ncount = {n}\nradius = 1e-6\ndensity = 1050\nbox_min = [0, 0, 0]\n\
             box_max = [{side:e}, {side:e}, {side:e}]\n",
            self.model, self.scheme
        );
        Scene::parse(&text, "bench-solvers", &[]).expect("the bench scene is valid")
    }
}

/// One measurement.
#[derive(Clone, Debug)]
pub struct SolverRow {
    pub n: usize,
    pub solver: &'static str,
    pub case: Suspension,
    pub seconds_per_step: f64,
    /// Bytes of the hydrodynamics' matrices (dense) or Krylov vectors and columns (iterative).
    pub bytes: u64,
    /// The process's peak resident memory over this measurement (Linux; 0 where unknown), bytes.
    pub peak_bytes: u64,
    /// Mobility products per step and the most iterations of one Krylov method (iterative only).
    pub products_per_step: f64,
    pub most_iterations: u64,
    /// Near-field pairs (iterative `rpy+lubrication` only).
    pub pairs: usize,
}

/// Times `steps` steps (after one untimed) of `case` for each size, with the dense solver up to
/// `dense_up_to` spheres and the iterative one at every size.
pub fn measure_solvers(sizes: &[usize], dense_up_to: usize, case: Suspension, steps: usize) -> Vec<SolverRow> {
    let mut rows = Vec::new();
    for &n in sizes {
        for solver in ["dense", "iterative"] {
            if solver == "dense" && n > dense_up_to {
                continue;
            }
            eprintln!(
                "solvers: N = {n}, {solver}, {} at volume fraction {}, {} ...",
                case.model, case.phi, case.scheme
            );
            reset_peak_rss();
            let mut sim = case.scene(n, solver).simulation();
            if sim.step().is_err() {
                continue;
            }
            if let Some(mf) = sim.hydro.matrix_free_state() {
                mf.take_iterations();
            }
            let start = Instant::now();
            let done = (0..steps).take_while(|_| sim.step().is_ok()).count().max(1);
            let seconds_per_step = start.elapsed().as_secs_f64() / done as f64;
            let (bytes, products_per_step, most_iterations, pairs) = match sim.hydro.matrix_free_state() {
                Some(mf) => {
                    let it = mf.take_iterations();
                    (mf.bytes(), it.products as f64 / done as f64, it.most, mf.near_pairs())
                }
                None => (sim.hydro.dense_bytes(), 0.0, 0, 0),
            };
            let peak_bytes = 1000 * peak_rss_kb().unwrap_or(0);
            rows.push(SolverRow {
                n,
                solver,
                case,
                seconds_per_step,
                bytes,
                peak_bytes,
                products_per_step,
                most_iterations,
                pairs,
            });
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

/// The crossover of the `rows` of one case.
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

/// The cases of `rows`, in their order.
fn cases(rows: &[SolverRow]) -> Vec<Suspension> {
    let mut cases: Vec<Suspension> = Vec::new();
    for r in rows {
        if !cases.contains(&r.case) {
            cases.push(r.case);
        }
    }
    cases
}

/// The table of `rows` (Markdown) with each case's crossover.
pub fn solvers_report(rows: &[SolverRow]) -> String {
    let mut t = String::from(
        "| N | solver | model | volume fraction | scheme | s per step | memory held (MB) | peak memory (MB) | products per step | most iterations | near-field pairs |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let krylov = |v: String| if r.solver == "iterative" { v } else { "-".into() };
        let pairs = if r.solver == "iterative" && r.case.model != "rpy" { r.pairs.to_string() } else { "-".into() };
        t.push_str(&format!(
            "| {} | {} | {} | {} | {} | {:.3e} | {:.1} | {} | {} | {} | {pairs} |\n",
            r.n,
            r.solver,
            r.case.model,
            r.case.phi,
            r.case.scheme,
            r.seconds_per_step,
            r.bytes as f64 / 1e6,
            if r.peak_bytes > 0 { format!("{:.0}", r.peak_bytes as f64 / 1e6) } else { "-".into() },
            krylov(format!("{:.1}", r.products_per_step)),
            krylov(r.most_iterations.to_string())
        ));
    }
    t.push('\n');
    for case in cases(rows) {
        let of: Vec<SolverRow> = rows.iter().filter(|r| r.case == case).cloned().collect();
        let name = format!("{} at volume fraction {}, {}", case.model, case.phi, case.scheme);
        t.push_str(&match crossover(&of) {
            Crossover::At(n) => format!("Crossover ({name}): the iterative step is the faster from N = {n:.0} on.\n"),
            Crossover::Below(n) => {
                format!("{name}: the iterative step is the faster at every size measured, from N = {n}.\n")
            }
            Crossover::Above(n) => {
                format!("{name}: the dense step is the faster at every size measured, up to N = {n}.\n")
            }
            Crossover::Unknown => format!("{name}: fewer than two sizes ran both solvers, no crossover.\n"),
        });
    }
    t.push_str(
        "\nPeak memory: the process's resident peak from the scene's set-up to the last timed step (the peak \
         is reset before each row), so it includes the program itself (a few MB).\n",
    );
    t
}

/// Time per step against N, one line per solver and case (log axes).
pub fn solvers_chart(rows: &[SolverRow], path: &std::path::Path) -> Result<(), String> {
    let mut lines = Vec::new();
    for case in cases(rows) {
        for solver in ["dense", "iterative"] {
            let points: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.solver == solver && r.case == case)
                .map(|r| (r.n as f64, r.seconds_per_step))
                .collect();
            if !points.is_empty() {
                let name = format!("{solver}, {} phi = {} ({})", case.model, case.phi, case.scheme);
                lines.push(Series::new(name, points, Style::Line));
            }
        }
    }
    let axes = Axes {
        title: "Brownian step: dense against matrix-free".into(),
        x_label: "N (spheres)".into(),
        y_label: "seconds per step".into(),
        log_x: true,
        log_y: true,
    };
    crate::plot::xy_chart(path, &axes, &lines)
}

/// Starts a new peak of the process's resident memory (Linux: `5` to `/proc/self/clear_refs` resets
/// `VmHWM` to the current resident size); elsewhere nothing.
fn reset_peak_rss() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// The process's peak resident memory (Linux `VmHWM`), kB.
fn peak_rss_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    status.lines().find(|l| l.starts_with("VmHWM:"))?.split_whitespace().nth(1)?.parse().ok()
}
