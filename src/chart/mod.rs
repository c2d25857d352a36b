//! `dhd chart`: speed against accuracy of every scheme over dt/tau = 1e-3 .. 1e3 on fixed reference
//! problems (docs/physics.md §1, §5), as CSV and PNG charts.
//!
//! Reference problems: (1) 64 free Brownian spheres (free-draining): kinetic temperature, velocity
//! autocorrelation at t = tau and long-time diffusion against the exact OU values; (2) a settling unequal
//! doublet (RPY, kT = 0): position after 1000 tau against a Richardson reference from dt = tau/128, tau/256;
//! (3) a Brownian pair with lubrication and contact in a trap ([`pair`]): time near contact against
//! Boltzmann. Each run covers a fixed simulated time; the cost is wall-clock seconds per simulated second. A point is "unstable" if the
//! scheme refused the step or the state blew up, "biased" if its error exceeds both 3 standard errors and
//! 1 %, else "accurate".

pub mod bodies;
pub mod joints;
pub mod models;
pub mod pair;

use crate::hydro::stokes;
use crate::integrate::Scheme;
use crate::plot::{xy_chart, Axes, Series, Style};
use crate::problems::doublet::doublet_scene;
use crate::scene::Scene;
use crate::system::K_B;
use std::path::Path;
use std::time::Instant;

pub const SCHEMES: [Scheme; 4] = [Scheme::Explicit, Scheme::DragImplicit, Scheme::Exponential, Scheme::Overdamped];
pub const RATIOS: [f64; 7] = [1e-3, 1e-2, 1e-1, 1.0, 10.0, 100.0, 1e3];

/// One measured point.
#[derive(Clone, Debug)]
pub struct Point {
    pub scheme: &'static str,
    pub ratio: f64,
    pub quantity: &'static str,
    pub error: f64,
    pub se: f64,
    pub cost: f64,
    pub status: &'static str,
}

const A: f64 = 1e-6;
/// Simulated time of the doublet problem, in units of the larger sphere's tau.
const DOUBLET_TAUS: f64 = 1000.0;
const RHO: f64 = 1050.0;
const MU: f64 = 1e-3;

pub(crate) fn classify(error: f64, se: f64) -> &'static str {
    if !error.is_finite() {
        "unstable"
    } else if error > 3.0 * se && error > 0.01 {
        "biased"
    } else {
        "accurate"
    }
}

fn free_spheres(scheme: Scheme, ratio: f64, out: &mut Vec<Point>) {
    let tau = 2.0 * RHO * A * A / (9.0 * MU);
    let dt = ratio * tau;
    let text = format!(
        "[fluid]\nviscosity = {MU:e}\ntemperature = 298.15\n[hydrodynamics]\nmodel = \"free-draining\"\n[integrator]\nscheme = \"{scheme}\"\ndt = {dt:e}\nsteps = 1\nseed = 5\n\
         [[lattice]]\ncount = [4, 4, 4]\nspacing = 1e-5\nradius = {A:e}\ndensity = {RHO}\n"
    );
    let mut sim = Scene::parse(&text, "chart", &[]).expect("chart scene").simulation();
    let n = sim.system.len();
    let m = sim.system.particles[0].mass();
    let kt = K_B * 298.15;
    let steps = ((200.0 / ratio) as usize).clamp(400, 200_000);
    let burn = ((20.0 / ratio) as usize).clamp(20, 20_000);
    let lag_v = ((1.0 / ratio).round() as usize).max(1);
    let lag_x = ((50.0 / ratio).round() as usize).max(10);
    let t0 = Instant::now();
    let mut ok = true;
    let (mut temp, mut vacf, mut msd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut nv, mut nx) = (0usize, 0usize);
    let mut hist_v: Vec<Vec<f64>> = Vec::new();
    let mut last_x: Option<Vec<nalgebra::Vector3<f64>>> = None;
    for step in 0..burn + steps {
        if sim.step().is_err() {
            ok = false;
            break;
        }
        if step < burn {
            continue;
        }
        let s = &sim.system.state;
        let vx: Vec<f64> = (0..n).map(|i| s.velocity[6 * i]).collect();
        for i in 0..n {
            temp[i] += m * s.translational(i).norm_squared() / (3.0 * kt);
        }
        hist_v.push(vx);
        if hist_v.len() > lag_v {
            let old = hist_v.remove(0);
            let new = hist_v.last().expect("new");
            for i in 0..n {
                vacf[i] += m * old[i] * new[i] / kt;
            }
            nv += 1;
        }
        if (step - burn).is_multiple_of(lag_x) {
            if let Some(old) = &last_x {
                for i in 0..n {
                    msd[i] += (s.positions[i] - old[i]).norm_squared() / 3.0;
                }
                nx += 1;
            }
            last_x = Some(s.positions.clone());
        }
    }
    let cost = t0.elapsed().as_secs_f64() / ((burn + steps) as f64 * dt);
    let stats = |v: &[f64], c: usize| {
        crate::problems::stats::mean_se(&v.iter().map(|x| x / c.max(1) as f64).collect::<Vec<_>>())
    };
    let d = kt / stokes::drag(MU, A);
    let t = lag_x as f64 * dt;
    let mut push = |quantity, value: f64, se: f64, exact: f64| {
        let (error, se) =
            if ok && value.is_finite() { ((value - exact).abs() / exact, se / exact) } else { (f64::INFINITY, 0.0) };
        out.push(Point { scheme: scheme.name(), ratio, quantity, error, se, cost, status: classify(error, se) });
    };
    if scheme != Scheme::Overdamped {
        let (mt, st) = stats(&temp, steps);
        push("kinetic temperature", mt, st, 1.0);
        if ratio <= 1.0 {
            let (mv, sv) = stats(&vacf, nv);
            push("velocity autocorrelation at t = tau", mv, sv, (-(lag_v as f64 * ratio)).exp());
        }
    }
    let (mx, sx) = stats(&msd, nx);
    push(
        "long-time diffusion coefficient",
        mx / (2.0 * t),
        sx / (2.0 * t),
        d * (1.0 - (1.0 - (-t / tau).exp()) * tau / t),
    );
}

fn doublet(scheme: Scheme, per_tau: f64) -> Option<(nalgebra::Vector3<f64>, f64)> {
    let (scene, steps, dt) = doublet_scene(scheme, per_tau, DOUBLET_TAUS);
    let mut sim = scene.simulation();
    let t0 = Instant::now();
    for _ in 0..steps {
        sim.step().ok()?;
    }
    let x = sim.system.state.positions[1];
    x.iter().all(|v| v.is_finite()).then(|| (x, t0.elapsed().as_secs_f64() / (steps as f64 * dt)))
}

/// Runs every scheme on every reference problem; `progress` prints a line per scheme; `quick` takes
/// fewer samples of the pair (wider error bars) and skips its smallest `dt / tau`.
pub fn run(progress: bool, quick: bool) -> Vec<Point> {
    let mut out = Vec::new();
    let (a, rho) = (1e-5, 2500.0);
    let tau_d = 2.0 * rho * a * a / (9.0 * MU);
    let us = 2.0 * (rho - 1000.0) * 9.81 * (0.6 * a).powi(2) / (9.0 * MU);
    let reference = doublet(Scheme::DragImplicit, 256.0).expect("reference").0 * 2.0
        - doublet(Scheme::DragImplicit, 128.0).expect("reference").0;
    for scheme in SCHEMES {
        if progress {
            eprintln!("chart: {scheme} ...");
        }
        for ratio in RATIOS {
            free_spheres(scheme, ratio, &mut out);
            if ratio < 1e-2 {
                continue; // 1e6 steps: nothing to learn that 1e-2 does not show
            }
            let (error, cost) = match doublet(scheme, 1.0 / ratio) {
                Some((x, c)) => ((x - reference).norm() / (us * DOUBLET_TAUS * tau_d), c),
                None => (f64::INFINITY, f64::NAN),
            };
            out.push(Point {
                scheme: scheme.name(),
                ratio,
                quantity: "settling doublet position",
                error,
                se: 0.0,
                cost,
                status: classify(error, 0.0),
            });
        }
        pair::points(scheme.name(), scheme, true, quick, &mut out);
    }
    if progress {
        eprintln!("chart: {} ...", pair::UNCORRECTED);
    }
    pair::points(pair::UNCORRECTED, Scheme::DragImplicit, false, quick, &mut out);
    out
}

/// `1e-3`, `0.1`, `1`, `10`, `1e3`.
fn fmt_ratio(r: f64) -> String {
    if (0.1..=100.0).contains(&r) {
        format!("{r}")
    } else {
        format!("{r:.0e}")
    }
}

/// A file-name form of a quantity: letters and digits, runs of anything else as one `_`.
fn slug(q: &str) -> String {
    let s: String = q.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    s.split('_').filter(|w| !w.is_empty()).collect::<Vec<_>>().join("_")
}

/// Writes `chart.csv`, `stability_map.png` and one `error_vs_cost_*.png` per quantity into `dir`.
pub fn write(points: &[Point], dir: &Path) -> Result<Vec<String>, String> {
    let mut csv =
        String::from("scheme,dt_over_tau,quantity,relative_error,standard_error,cost_s_per_simulated_s,status\n");
    for p in points {
        csv.push_str(&format!(
            "{},{:e},{},{:e},{:e},{:e},{}\n",
            p.scheme, p.ratio, p.quantity, p.error, p.se, p.cost, p.status
        ));
    }
    crate::io::write_text(&dir.join("chart.csv"), &csv).map_err(|e| e.to_string())?;
    let mut files = vec!["chart.csv".to_string()];
    // stability map: one row per scheme (y = index), worst status over the quantities at each dt/tau
    let rank = |s: &str| match s {
        "accurate" => 0,
        "biased" => 1,
        _ => 2,
    };
    let mut series: Vec<Series> =
        ["accurate", "biased", "unstable"].iter().map(|s| Series::new(*s, Vec::new(), Style::Points)).collect();
    for (k, scheme) in SCHEMES.iter().enumerate() {
        for ratio in RATIOS {
            let worst = points
                .iter()
                .filter(|p| p.scheme == scheme.name() && p.ratio == ratio)
                .map(|p| rank(p.status))
                .max()
                .unwrap_or(2);
            series[worst].points.push((ratio, k as f64 + 1.0));
        }
    }
    let axes = Axes {
        title: "Stability map: 1 explicit, 2 drag-implicit, 3 exponential, 4 overdamped (worst over quantities)".into(),
        x_label: "dt / tau".into(),
        y_label: "scheme".into(),
        log_x: true,
        log_y: false,
    };
    xy_chart(&dir.join("stability_map.png"), &axes, &series)?;
    files.push("stability_map.png".into());
    let mut quantities: Vec<&str> = points.iter().map(|p| p.quantity).collect();
    quantities.sort();
    quantities.dedup();
    for q in quantities {
        // series in the order the schemes were run
        let mut names: Vec<&str> = Vec::new();
        for p in points.iter().filter(|p| p.quantity == q) {
            if !names.contains(&p.scheme) {
                names.push(p.scheme);
            }
        }
        let series: Vec<Series> = names
            .iter()
            .map(|s| {
                let ps: Vec<&Point> =
                    points.iter().filter(|p| p.scheme == *s && p.quantity == q && p.error.is_finite()).collect();
                let pts = ps.iter().map(|p| (p.cost, p.error.max(1e-12))).collect();
                let labels = ps.iter().map(|p| fmt_ratio(p.ratio)).collect();
                // statistical quantities: bars of 3 standard errors, the level below which an error is noise
                let bars = ps.iter().map(|p| 3.0 * p.se).collect();
                Series::new(format!("{s} (labels: dt/tau)"), pts, Style::Line)
                    .with_point_labels(labels)
                    .with_y_errors(bars)
            })
            .filter(|s| !s.points.is_empty())
            .collect();
        let axes = Axes {
            title: format!("Error against cost: {q}"),
            x_label: "wall-clock s per simulated s".into(),
            y_label: "relative error".into(),
            log_x: true,
            log_y: true,
        };
        let file = format!("error_vs_cost_{}.png", slug(q));
        xy_chart(&dir.join(&file), &axes, &series)?;
        files.push(file);
    }
    Ok(files)
}
