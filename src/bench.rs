//! `dhd bench`: cost of the dense kernels of an `rpy` step, in seconds and GFLOP/s against a measured
//! matrix-multiply peak (PHYSICS.md §4; ENGINEERING.md for this machine's numbers).

use crate::dense;
use crate::forces;
use crate::hydro::{mobility, Model};
use crate::integrate::DragImplicit;
use crate::simulation::Simulation;
use crate::system::{Fluid, Particle, State, System};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};
use nalgebra::{UnitQuaternion, Vector3};
use std::time::Instant;

/// A Brownian suspension of `n` unit spheres (radius 1 um) on a cubic lattice of spacing 3 radii.
pub fn lattice_system(n: usize, temperature: f64) -> System {
    let side = (n as f64).cbrt().ceil() as usize;
    let a = 1e-6;
    let positions: Vec<Vector3<f64>> = (0..n)
        .map(|k| Vector3::new((k % side) as f64, ((k / side) % side) as f64, (k / (side * side)) as f64) * 3.0 * a)
        .collect();
    let particles = vec![Particle { radius: a, density: 1050.0, force: Vector3::zeros(), torque: Vector3::zeros() }; n];
    System {
        fluid: Fluid { viscosity: 1e-3, density: 1000.0, temperature, velocity: Vector3::zeros() },
        gravity: Vector3::new(0.0, 0.0, -9.81),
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

/// One row of the benchmark table.
#[derive(Clone, Debug)]
pub struct Row {
    pub n: usize,
    pub assembly: f64,
    pub cholesky: f64,
    pub inverse: f64,
    pub noise_factor: f64,
    pub step: f64,
}

/// Times the kernels of a Brownian `rpy` drag-implicit step for `n` particles.
pub fn measure(n: usize) -> Row {
    let sys = lattice_system(n, 298.15);
    let dim = 6 * n;
    let reps = if n <= 100 { 20 } else if n <= 500 { 3 } else { 2 };
    let radii = sys.radii();
    let mut m = Mat::<f64>::zeros(dim, dim);
    let mut r = Mat::<f64>::zeros(dim, dim);
    let mut buf = dense::scratch(dim);
    let assembly = best(reps, || {
        mobility::assemble_rpy_lower(m.as_mut(), &sys.state.positions, &radii, 1e-3);
    });
    let m0 = m.clone();
    let mut cholesky = f64::INFINITY;
    for _ in 0..reps {
        m.copy_from(&m0);
        let t = Instant::now();
        dense::cholesky(m.as_mut(), &mut buf).expect("RPY on a lattice is positive definite");
        cholesky = cholesky.min(t.elapsed().as_secs_f64());
    }
    let inverse = best(reps, || dense::spd_inverse(r.as_mut(), m.as_ref(), &mut buf));
    let r0 = r.clone();
    let mut noise_factor = f64::INFINITY;
    for _ in 0..reps {
        r.copy_from(&r0);
        let t = Instant::now();
        dense::cholesky(r.as_mut(), &mut buf).expect("R is positive definite");
        noise_factor = noise_factor.min(t.elapsed().as_secs_f64());
    }
    drop((m, r, m0, r0));
    let forces = forces::for_system(&sys);
    let mut sim = Simulation::new(sys, Model::Rpy, Default::default(), forces, Box::new(DragImplicit::default()), 1e-6, 1);
    sim.step().expect("benchmark step");
    let step = best(reps, || sim.step().expect("benchmark step"));
    Row { n, assembly, cholesky, inverse, noise_factor, step }
}

/// Markdown table of `rows` with GFLOP/s and the fraction of `peak`.
pub fn table(rows: &[Row], peak: f64) -> String {
    let mut s = format!(
        "Dense kernels of one Brownian `rpy` drag-implicit step (faer, {} threads). GFLOP/s use the \
         classical counts: Cholesky n^3/3, SPD inverse from the factor 2n^3/3 (n = 6N). \
         Measured matmul peak (n = 4000, best of 3): {peak:.1} GFLOP/s{}. Times are the best of 20 (N <= 100), \
         3 (N = 500) or 2 repetitions.\n\n",
        rayon::current_num_threads(),
        match theoretical_peak() {
            Some((mhz, g)) => format!("; theoretical {g:.0} GFLOP/s at the reported {mhz:.0} MHz (16 flop/cycle/core)"),
            None => String::new(),
        }
    );
    s.push_str("| N | n = 6N | assembly (s) | Cholesky M (s) | GFLOP/s (% peak) | inverse (s) | GFLOP/s (% peak) | Cholesky R (s) | whole step (s) | step / kernels |\n");
    s.push_str("|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        let n = 6.0 * r.n as f64;
        let gc = n.powi(3) / 3.0 / r.cholesky / 1e9;
        let gi = 2.0 * n.powi(3) / 3.0 / r.inverse / 1e9;
        // the step factors M, inverts, factors R (noise) and factors M_m + dt R
        let kernels = r.assembly + 2.0 * r.cholesky + r.inverse + r.noise_factor;
        s.push_str(&format!(
            "| {} | {} | {:.3e} | {:.3e} | {:.1} ({:.0} %) | {:.3e} | {:.1} ({:.0} %) | {:.3e} | {:.3e} | {:.2} |\n",
            r.n, 6 * r.n, r.assembly, r.cholesky, gc, 100.0 * gc / peak, r.inverse, gi, 100.0 * gi / peak,
            r.noise_factor, r.step, r.step / kernels
        ));
    }
    s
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

/// A random non-overlapping suspension of `n` spheres (radius 1 um) at volume fraction `phi`.
pub fn suspension(n: usize, phi: f64, model: &str) -> crate::scene::Scene {
    let a: f64 = 1e-6;
    let side = (n as f64 * 4.0 / 3.0 * std::f64::consts::PI * a.powi(3) / phi).cbrt();
    let text = format!(
        "[fluid]\nviscosity = 1e-3\ntemperature = 298.15\n[hydrodynamics]\nmodel = \"{model}\"\n[integrator]\ndt = 1e-6\nsteps = 1\n\
         [[random]]\ncount = {n}\nbox_min = [0.0, 0.0, 0.0]\nbox_max = [{side:e}, {side:e}, {side:e}]\nradius = {a:e}\ndensity = 1050.0\nseed = 4\n"
    );
    crate::scene::Scene::parse(&text, "bench", &[]).expect("bench suspension")
}

/// Cost of the near-field pair corrections against the whole Brownian `rpy+lubrication` step.
#[derive(Clone, Debug)]
pub struct LubricationRow {
    pub n: usize,
    pub pairs: usize,
    pub corrections: f64,
    pub step: f64,
}

pub fn measure_lubrication(n: usize, phi: f64) -> LubricationRow {
    let scene = suspension(n, phi, "rpy+lubrication");
    let mut sim = scene.simulation();
    sim.step().expect("lubrication benchmark step");
    let lub = crate::hydro::lubrication::Lubrication::new(scene.lubrication(), crate::hydro::lubrication::Baseline::RpyPair);
    let x = &sim.system.state.positions;
    let radii = sim.system.radii();
    let reach = crate::hydro::PairCorrection::cutoff(&lub, radii[0], radii[0]);
    let pairs = crate::hydro::neighbors::pairs_within(x, &radii, reach, |_, _| reach).len();
    let corrections: Vec<Box<dyn crate::hydro::PairCorrection>> = vec![Box::new(lub)];
    let mut r = Mat::<f64>::zeros(6 * n, 6 * n);
    crate::hydro::add_corrections(&corrections, &mut r, &sim.system); // warm the table cache
    let reps = if n <= 100 { 10 } else { 2 };
    let corr = best(reps, || crate::hydro::add_corrections(&corrections, &mut r, &sim.system));
    let step = best(reps.min(2), || sim.step().expect("step"));
    LubricationRow { n, pairs, corrections: corr, step }
}

pub fn lubrication_table(rows: &[LubricationRow], phi: f64) -> String {
    let mut s = format!(
        "Near-field pair corrections (`rpy+lubrication`, random suspension at volume fraction {phi}, cutoff gap 4 \
         mean radii, cell list) against one whole Brownian drag-implicit step.\n\n\
         | N | corrected pairs | corrections (s) | whole step (s) | share of step |\n|---|---|---|---|---|\n"
    );
    for r in rows {
        s.push_str(&format!("| {} | {} | {:.3e} | {:.3e} | {:.1} % |\n", r.n, r.pairs, r.corrections, r.step, 100.0 * r.corrections / r.step));
    }
    s
}

/// Wall time of one Brownian `rpy` step of each scheme at `n` particles, relative to drag-implicit.
pub fn scheme_costs(n: usize) -> Vec<(&'static str, f64)> {
    let mut out = Vec::new();
    for scheme in crate::integrate::SCHEMES {
        let sys = lattice_system(n, 298.15);
        let forces = forces::for_system(&sys);
        let integ = crate::integrate::by_name(scheme).expect("scheme");
        // explicit needs dt below its bound; the cost does not depend on dt
        let dt = if scheme == "explicit" { 1e-8 } else { 1e-6 };
        let mut sim = Simulation::new(sys, Model::Rpy, Default::default(), forces, integ, dt, 1);
        let _ = sim.step();
        let reps = if n <= 100 { 5 } else { 1 };
        out.push((scheme, best(reps, || {
            let _ = sim.step();
        })));
    }
    out
}

pub fn scheme_table(rows: &[(usize, Vec<(&'static str, f64)>)]) -> String {
    let mut s = String::from("Cost of one Brownian `rpy` step per scheme (s, and relative to drag-implicit).\n\n| N |");
    let names: Vec<&str> = rows.first().map(|r| r.1.iter().map(|x| x.0).collect()).unwrap_or_default();
    for n in &names {
        s.push_str(&format!(" {n} |"));
    }
    s.push_str("\n|---|");
    s.push_str(&"---|".repeat(names.len()));
    s.push('\n');
    for (n, costs) in rows {
        let base = costs.iter().find(|c| c.0 == "drag-implicit").map_or(1.0, |c| c.1);
        s.push_str(&format!("| {n} |"));
        for (_, t) in costs {
            s.push_str(&format!(" {t:.3e} ({:.2}) |", t / base));
        }
        s.push('\n');
    }
    s
}
