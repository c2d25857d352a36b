//! `dhd bench`: cost of the dense kernels of an `rpy` step, in seconds and GFLOP/s against a measured
//! matrix-multiply peak (docs/physics.md §4; ENGINEERING.md for this machine's numbers).

use crate::dense;
use crate::forces;
use crate::hydro::{mobility, Model};
use crate::integrate::Scheme;
use crate::simulation::Simulation;
use crate::system::{Fluid, Particle, State, System};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};
use nalgebra::{UnitQuaternion, Vector3};
use std::time::Instant;

mod filtration;
mod plans;
mod solvers;
mod studies;
mod walls;
pub use filtration::*;
pub use plans::*;
pub use solvers::*;
pub use studies::*;
pub use walls::*;

/// A Brownian suspension of `n` unit spheres (radius 1 um) on a cubic lattice of spacing 3 radii.
pub fn lattice_system(n: usize, temperature: f64) -> System {
    let side = (n as f64).cbrt().ceil() as usize;
    let a = 1e-6;
    let positions: Vec<Vector3<f64>> = (0..n)
        .map(|k| Vector3::new((k % side) as f64, ((k / side) % side) as f64, (k / (side * side)) as f64) * 3.0 * a)
        .collect();
    let particles = vec![Particle { radius: a, density: 1050.0, force: Vector3::zeros(), torque: Vector3::zeros() }; n];
    System {
        fluid: Fluid { viscosity: 1e-3, density: 1000.0, temperature },
        flow: crate::flow::still(),
        kinematics: std::sync::Arc::new(crate::kinematics::Kinematics::free(n)),
        gravity: Vector3::new(0.0, 0.0, -9.81),
        walls: Vec::new(),
        collector: None,
        particles,
        state: State {
            positions,
            orientations: vec![UnitQuaternion::identity(); n],
            velocity: vec![0.0; 6 * n],
            step: 0,
            time: 0.0,
        },
    }
}

/// Best of `reps` wall-clock times of `f`, s.
fn best<F: FnMut()>(reps: usize, mut f: F) -> f64 {
    (0..reps)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Measured f64 matrix-multiply rate (GFLOP/s) on all threads, n x n, best of 3.
pub fn gemm_peak(n: usize) -> f64 {
    let a = Mat::<f64>::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 - 5.0);
    let b = a.clone();
    let mut c = Mat::<f64>::zeros(n, n);
    let t = best(3, || matmul(c.as_mut(), Accum::Replace, a.as_ref(), b.as_ref(), 1.0, Par::rayon(0)));
    2.0 * (n as f64).powi(3) / t / 1e9
}

/// Best of `reps` in-place Cholesky factorisations of `m0` (copied into `m` before each, untimed); `m`
/// holds the factor afterwards. `m0` is an RPY matrix, positive definite by construction (§2.1).
pub(crate) fn time_cholesky(m: &mut Mat<f64>, m0: &Mat<f64>, buf: &mut faer::dyn_stack::MemBuffer, reps: usize) -> f64 {
    let mut t_best = f64::INFINITY;
    for _ in 0..reps {
        m.copy_from(m0);
        let t = Instant::now();
        dense::cholesky(m.as_mut(), buf).expect("the RPY matrix is positive definite");
        t_best = t_best.min(t.elapsed().as_secs_f64());
    }
    t_best
}

/// Dense kernels at one size (seconds, best of the repetitions).
#[derive(Clone, Debug)]
pub struct Kernels {
    pub n: usize,
    /// Lower triangle of the RPY grand mobility (rayon over 6-column blocks).
    pub assembly: f64,
    /// Near-field pair corrections of the same lattice (gap 1 radius: 26 neighbours within the cutoff).
    pub lubrication: f64,
    pub cholesky: f64,
    /// SPD inverse from the Cholesky factor.
    pub inverse: f64,
    /// `W^T W` for triangular `W` (forms `S = L_M^T M_m L_M + dt I` in the `rpy` solve).
    pub gram: f64,
    /// 6N normal numbers and `L_M^-T xi`.
    pub noise: f64,
    /// nalgebra's Cholesky and Cholesky-based inverse, where they finish in reasonable time.
    pub nalgebra: Option<(f64, f64)>,
}

/// Largest N at which the nalgebra kernels are timed (n = 1800: about 10 s).
pub const NALGEBRA_MAX_N: usize = 300;
/// Largest N at which the exponential scheme's step (an eigendecomposition) is timed.
pub const EXPONENTIAL_MAX_N: usize = 1000;

fn reps(n: usize) -> usize {
    if n <= 100 {
        10
    } else if n <= 300 {
        3
    } else {
        1
    }
}

/// Times the dense kernels for `n` particles on the lattice of [`lattice_system`].
pub fn kernels(n: usize) -> Kernels {
    let sys = lattice_system(n, 298.15);
    let dim = 6 * n;
    let reps = reps(n);
    let radii = sys.radii();
    let mut m = Mat::<f64>::zeros(dim, dim);
    let mut buf = dense::scratch(dim);
    let assembly = best(reps, || mobility::assemble_rpy_lower(m.as_mut(), &sys.state.positions, &radii, 1e-3));
    let lub =
        crate::hydro::lubrication::Lubrication::new(Default::default(), crate::hydro::lubrication::Baseline::RpyPair);
    let corrections: Vec<Box<dyn crate::hydro::PairCorrection>> = vec![Box::new(lub)];
    let mut r = Mat::<f64>::zeros(dim, dim);
    let mut cells = crate::geometry::CellList::new();
    crate::hydro::add_corrections(&corrections, &mut cells, &mut r, &sys, 1.0); // warm the table cache
    let lubrication = best(reps, || crate::hydro::add_corrections(&corrections, &mut cells, &mut r, &sys, 1.0));
    let m0 = m.clone();
    let cholesky = time_cholesky(&mut m, &m0, &mut buf, reps);
    let inverse = best(reps, || dense::spd_inverse(r.as_mut(), m.as_ref(), &mut buf));
    let gram = best(reps, || dense::lower_gram(r.as_mut(), m.as_ref()));
    let mut noise_src = crate::integrate::Noise::new(1);
    let mut xi = vec![0.0; dim];
    let noise = best(reps, || {
        noise_src.fill_normal(&mut xi);
        dense::lower_t_solve(m.as_ref(), &mut xi);
    });
    drop((r, m));
    let nalgebra = (n <= NALGEBRA_MAX_N).then(|| {
        let a = nalgebra::DMatrix::<f64>::from_fn(dim, dim, |i, j| if i >= j { m0[(i, j)] } else { m0[(j, i)] });
        let reps = reps.min(3);
        let chol = best(reps, || {
            std::hint::black_box(nalgebra::linalg::Cholesky::new(a.clone()).expect("SPD"));
        });
        let c = nalgebra::linalg::Cholesky::new(a.clone()).expect("SPD");
        let inv = best(reps, || {
            std::hint::black_box(c.inverse());
        });
        (chol, inv)
    });
    Kernels { n, assembly, lubrication, cholesky, inverse, gram, noise, nalgebra }
}

/// One whole Brownian step of a scheme and model, and the sum of the dense kernels it cannot avoid.
#[derive(Clone, Debug)]
pub struct StepCost {
    pub n: usize,
    pub label: &'static str,
    pub seconds: f64,
    pub kernels: f64,
}

/// The steps measured at each size: (label, scheme, model).
pub const STEPS: [(&str, Scheme, Model); 5] = [
    ("drag-implicit rpy", Scheme::DragImplicit, Model::Rpy),
    ("drag-implicit rpy+lubrication", Scheme::DragImplicit, Model::RpyLubrication),
    ("explicit rpy", Scheme::Explicit, Model::Rpy),
    ("overdamped rpy", Scheme::Overdamped, Model::Rpy),
    ("exponential rpy", Scheme::Exponential, Model::Rpy),
];

/// Times one step of each entry of [`STEPS`] at `n` particles (the second step: the first sizes buffers).
pub fn steps(k: &Kernels) -> Vec<StepCost> {
    let n = k.n;
    let mut out = Vec::new();
    for (label, scheme, model) in STEPS {
        if scheme == Scheme::Exponential && n > EXPONENTIAL_MAX_N {
            continue;
        }
        let sys = lattice_system(n, 298.15);
        let forces = forces::for_system(&sys);
        let integ = scheme.build();
        // explicit needs dt below its bound; the cost does not depend on dt
        let dt = if scheme == Scheme::Explicit { 1e-8 } else { 1e-6 };
        let mut sim = Simulation::new(sys, model, Default::default(), forces, integ, dt, 1);
        sim.step().expect("benchmark step");
        let seconds = best(reps(n).min(3), || sim.step().expect("benchmark step"));
        let base = k.assembly + k.cholesky;
        let kernels = match (scheme, model) {
            // factor M, form S, factor S
            (Scheme::DragImplicit, Model::Rpy) => base + k.gram + k.cholesky,
            // factor M, invert, corrections, factor R, factor M_m + dt R; the midpoint: assemble, factor M,
            // invert, corrections, factor M_m + dt R again
            (Scheme::DragImplicit, _) => 2.0 * (base + k.inverse + k.lubrication) + 3.0 * k.cholesky,
            (Scheme::Exponential, _) => base + k.inverse,
            _ => base,
        };
        out.push(StepCost { n, label, seconds, kernels });
    }
    out
}

/// Least-squares slope of `log t` against `log N` over the points with `N >= from`.
pub fn exponent(points: &[(f64, f64)], from: f64) -> Option<f64> {
    let p: Vec<(f64, f64)> =
        points.iter().filter(|(n, t)| *n >= from && *t > 0.0).map(|(n, t)| (n.ln(), t.ln())).collect();
    if p.len() < 2 {
        return None;
    }
    let k = p.len() as f64;
    let (mx, my) = (p.iter().map(|q| q.0).sum::<f64>() / k, p.iter().map(|q| q.1).sum::<f64>() / k);
    let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    let sxx: f64 = p.iter().map(|q| (q.0 - mx).powi(2)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// One kernel's series: name, flops as a function of n = 6N, and (n, seconds) points.
pub type Series = (&'static str, Option<fn(f64) -> f64>, Vec<(f64, f64)>);

/// The kernel series of a study, for the table and the chart.
pub fn series(rows: &[Kernels]) -> Vec<Series> {
    let pick =
        |f: fn(&Kernels) -> Option<f64>| rows.iter().filter_map(|r| f(r).map(|t| (r.n as f64, t))).collect::<Vec<_>>();
    vec![
        ("RPY assembly", None, pick(|r| Some(r.assembly))),
        ("lubrication corrections", None, pick(|r| Some(r.lubrication))),
        ("Cholesky", Some(|n: f64| n.powi(3) / 3.0), pick(|r| Some(r.cholesky))),
        ("SPD inverse from factor", Some(|n: f64| 2.0 * n.powi(3) / 3.0), pick(|r| Some(r.inverse))),
        ("triangular W^T W", Some(|n: f64| n.powi(3) / 3.0), pick(|r| Some(r.gram))),
        ("Brownian noise", None, pick(|r| Some(r.noise))),
        ("nalgebra Cholesky", Some(|n: f64| n.powi(3) / 3.0), pick(|r| r.nalgebra.map(|x| x.0))),
        ("nalgebra inverse from factor", Some(|n: f64| 2.0 * n.powi(3) / 3.0), pick(|r| r.nalgebra.map(|x| x.1))),
    ]
}

/// Markdown tables of a study: kernel times with GFLOP/s against `peak`, fitted exponents, and steps.
pub fn report(rows: &[Kernels], steps: &[StepCost], peak: f64) -> String {
    let mut s = format!(
        "Dense kernels on {} threads (faer; nalgebra on one thread, N <= {NALGEBRA_MAX_N}). Particles on a cubic lattice          of spacing 3 radii. GFLOP/s from the classical counts (n = 6N): Cholesky n^3/3, SPD inverse from the factor          2n^3/3, triangular W^T W n^3/3. Measured matmul peak (n = 4000, best of 3): {peak:.1} GFLOP/s{}. Times: best of          10 (N <= 100), 3 (N <= 300) or 1.\n\n",
        rayon::current_num_threads(),
        match theoretical_peak() {
            Some((mhz, g)) => format!("; theoretical {g:.0} GFLOP/s at the reported {mhz:.0} MHz (16 flop/cycle/core)"),
            None => String::new(),
        }
    );
    let ser = series(rows);
    s.push_str("| kernel | fitted exponent (N >= 100) |");
    for r in rows {
        s.push_str(&format!(" N = {} |", r.n));
    }
    s.push_str("\n|---|---|");
    s.push_str(&"---|".repeat(rows.len()));
    s.push('\n');
    for (name, flops, pts) in &ser {
        let e = exponent(pts, 100.0).map_or("-".to_string(), |e| format!("{e:.2}"));
        s.push_str(&format!("| {name} (s) | {e} |"));
        for r in rows {
            match pts.iter().find(|p| p.0 == r.n as f64) {
                Some(&(_, t)) => match flops {
                    Some(f) => {
                        let g = f(6.0 * r.n as f64) / t / 1e9;
                        s.push_str(&format!(" {t:.3e} ({g:.1} GFLOP/s, {:.0} %) |", 100.0 * g / peak))
                    }
                    None => s.push_str(&format!(" {t:.3e} |")),
                },
                None => s.push_str(" - |"),
            }
        }
        s.push('\n');
    }
    s.push_str("\nOne whole Brownian step (s), the sum of the dense kernels it cannot avoid, and their ratio \
                (rpy: assemble and factor M, form and factor S; rpy+lubrication with the midpoint: twice assemble, \
                factor M, invert, add corrections and factor M_m + dt R, once factor R for the noise).\n\n| N | step | seconds | kernels | step / kernels |\n|---|---|---|---|---|\n");
    for c in steps {
        s.push_str(&format!(
            "| {} | {} | {:.3e} | {:.3e} | {:.2} |\n",
            c.n,
            c.label,
            c.seconds,
            c.kernels,
            c.seconds / c.kernels
        ));
    }
    let labels: Vec<&str> = STEPS.iter().map(|x| x.0).collect();
    s.push_str("\nCost per step relative to `drag-implicit` (same model, rpy):\n\n| N |");
    for l in labels.iter().filter(|l| l.ends_with(" rpy")) {
        s.push_str(&format!(" {l} |"));
    }
    s.push_str("\n|---|");
    s.push_str(&"---|".repeat(labels.iter().filter(|l| l.ends_with(" rpy")).count()));
    s.push('\n');
    let mut ns: Vec<usize> = steps.iter().map(|c| c.n).collect();
    ns.dedup();
    for n in ns {
        let base = steps.iter().find(|c| c.n == n && c.label == "drag-implicit rpy").map_or(f64::NAN, |c| c.seconds);
        s.push_str(&format!("| {n} |"));
        for l in labels.iter().filter(|l| l.ends_with(" rpy")) {
            match steps.iter().find(|c| c.n == n && c.label == *l) {
                Some(c) => s.push_str(&format!(" {:.2} |", c.seconds / base)),
                None => s.push_str(" - |"),
            }
        }
        s.push('\n');
    }
    s
}

/// Log-log chart of kernel and step times against N, with fitted exponents in the legend.
pub fn chart(rows: &[Kernels], steps: &[StepCost], path: &std::path::Path) -> Result<(), String> {
    use crate::plot::{xy_chart, Axes, Series, Style};
    let mut all: Vec<Series> = Vec::new();
    for (name, _, pts) in series(rows) {
        if pts.is_empty() {
            continue;
        }
        let e = exponent(&pts, 100.0).map_or(String::new(), |e| format!(" (N^{e:.2})"));
        let style = if name.starts_with("nalgebra") { Style::Dashed } else { Style::Line };
        all.push(Series::new(format!("{name}{e}"), pts, style));
    }
    for (label, _, _) in STEPS {
        let pts: Vec<(f64, f64)> = steps.iter().filter(|c| c.label == label).map(|c| (c.n as f64, c.seconds)).collect();
        if pts.is_empty() {
            continue;
        }
        let e = exponent(&pts, 100.0).map_or(String::new(), |e| format!(" (N^{e:.2})"));
        all.push(Series::new(format!("step: {label}{e}"), pts, Style::Points));
    }
    let axes = Axes {
        title: format!("dhd kernels and steps, {} threads", rayon::current_num_threads()),
        x_label: "particles N (matrix dimension 6N)".into(),
        y_label: "wall-clock time (s)".into(),
        log_x: true,
        log_y: true,
    };
    xy_chart(path, &axes, &all)
}

/// Theoretical f64 peak from /proc/cpuinfo: cores x clock x 16 flop/cycle (two FMA pipes of four
/// doubles, as on this machine's Zen 4, ENGINEERING.md). Returns (MHz, GFLOP/s). The reported clock is
/// the base clock; boost clocks run higher.
pub fn theoretical_peak() -> Option<(f64, f64)> {
    let info = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    let mhz: f64 = info.lines().find(|l| l.starts_with("cpu MHz"))?.split(':').nth(1)?.trim().parse().ok()?;
    let fma = info.lines().any(|l| l.starts_with("flags") && l.split_whitespace().any(|f| f == "fma"));
    let per_cycle = if fma { 16.0 } else { 4.0 };
    let cores = rayon::current_num_threads() as f64;
    Some((mhz, cores * mhz * 1e-3 * per_cycle))
}

/// The targets on this machine: Cholesky and SPD inverse of a 6000 x 6000 SPD matrix (RPY of 1000
/// spheres) against a matmul peak measured just before, best of `reps`. Returns (peak, Cholesky GFLOP/s,
/// inverse GFLOP/s).
pub fn targets(reps: usize) -> (f64, f64, f64) {
    let peak = gemm_peak(6000);
    let sys = lattice_system(1000, 0.0);
    let n = 6000;
    let mut m = Mat::<f64>::zeros(n, n);
    mobility::assemble_rpy_lower(m.as_mut(), &sys.state.positions, &sys.radii(), 1e-3);
    let m0 = m.clone();
    let mut buf = dense::scratch(n);
    let chol = time_cholesky(&mut m, &m0, &mut buf, reps);
    drop(m0);
    let mut r = Mat::<f64>::zeros(n, n);
    let inv = best(reps, || dense::spd_inverse(r.as_mut(), m.as_ref(), &mut buf));
    let nf = n as f64;
    (peak, nf.powi(3) / 3.0 / chol / 1e9, 2.0 * nf.powi(3) / 3.0 / inv / 1e9)
}
