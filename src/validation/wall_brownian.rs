//! Brownian motion near a hydrodynamic wall (docs/physics.md §10.3), through the whole program:
//! - `wall_diffusion`: the short-time diffusion normal and parallel to the wall, `kT [R(h)^-1]` with the
//!   exact sphere-plane resistance (Brenner; O'Neill), as Faucheux & Libchaber (1994) measured it; at
//!   `h = 3 a` also against Faxen's series they compared with.
//! - `sedimentation_equilibrium`: a Brownian sphere settling onto the wall reaches the Boltzmann
//!   distribution of its buoyant weight (barometric, `l_g = kT / ((m - rho_f V) g)`) and of a double-layer
//!   repulsion that keeps it off the wall, with the drift `kT div M`; without it, it crowds the wall (a
//!   negative case).

use super::{mean_se, Check, Effort, Report};
use crate::hydro::wall::{near::exact_resistance, sphere_plane, table::table};
use crate::plot::{Axes, Series, Style};
use crate::scene::Scene;
use rayon::prelude::*;
use std::f64::consts::PI;
use std::path::Path;

const MU: f64 = 1e-3;
const A: f64 = 1e-6;
const T: f64 = 300.0;
const KB: f64 = 1.380649e-23;

fn scene_text(h: f64, density: f64, extra: &str) -> String {
    format!(
        "[fluid]\nviscosity = {MU:e}\ndensity = 1000\ntemperature = {T}\n[hydrodynamics]\nmodel = \"rpy+lubrication\"\n\
         [[walls]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nhydrodynamic = true\n\
         [[particles]]\nposition = [0, 0, {h:e}]\nradius = {A:e}\ndensity = {density}\n{extra}"
    )
}

/// Variances per `2 dt` of `n` one-step displacements from height `h` (each step restarts there):
/// normal, and parallel (both in-plane axes pooled), with their standard errors.
fn one_step_diffusion(h: f64, n: usize, seed: u64) -> [(f64, f64); 2] {
    let dt = 1e-4;
    let extra = format!("[integrator]\nscheme = \"overdamped\"\ndt = {dt:e}\nsteps = 1\nseed = {seed}\n");
    let text = scene_text(h, 1000.0, &extra);
    let mut sim = Scene::parse(&text, "validation/wall_diffusion", &[]).expect("wall scene").simulation();
    let start = sim.system.state.positions[0];
    let (mut z, mut xy) = (Vec::with_capacity(n), Vec::with_capacity(2 * n));
    for _ in 0..n {
        sim.step().expect("diffusion step");
        let d = sim.system.state.positions[0] - start;
        z.push(d.z);
        xy.extend([d.x, d.y]);
        sim.system.state.positions[0] = start;
    }
    [&z, &xy].map(|v| {
        let (m, _) = mean_se(v);
        let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() as f64 - 1.0);
        // the variance of a Gaussian sample variance is 2 var^2 / (n - 1)
        (var / (2.0 * dt), var / (2.0 * dt) * (2.0 / (v.len() as f64 - 1.0)).sqrt())
    })
}

pub fn wall_diffusion(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("wall_diffusion");
    let n = if effort == Effort::Quick { 4000 } else { 40000 };
    let kt = KB * T;
    let d0 = kt / (6.0 * PI * MU * A);
    for (k, h) in [1.1, 1.5, 3.0].into_iter().enumerate() {
        let [normal, parallel] = one_step_diffusion(h * A, n, 11 + k as u64);
        // the exact sphere-plane mobility, from the direct series and systems (not the program's table)
        let r = exact_resistance(&sphere_plane::exact(h - 1.0), A, MU);
        let m = r.try_inverse().expect("positive definite");
        let samples = format!("{n} one-step displacements of dt = 1e-4 s");
        rep.checks.push(Check::within_se(
            format!("h = {h} a: normal diffusion kT / (6 pi mu a xa) (Brenner), in D_0"),
            kt * m[(2, 2)] / d0,
            normal.0 / d0,
            normal.1 / d0,
            3.0,
            &samples,
        ));
        rep.checks.push(Check::within_se(
            format!("h = {h} a: parallel diffusion kT [R^-1]_xx (O'Neill, torque-free), in D_0"),
            kt * m[(0, 0)] / d0,
            parallel.0 / d0,
            parallel.1 / d0,
            3.0,
            &format!("{} in-plane displacements", 2 * n),
        ));
        if h == 3.0 {
            let x: f64 = 1.0 / h;
            let faxen = 1.0 - 9.0 / 16.0 * x + x.powi(3) / 8.0 - 45.0 / 256.0 * x.powi(4) - x.powi(5) / 16.0;
            let se = parallel.1 / d0;
            rep.checks.push(Check::new(
                "h = 3 a: parallel diffusion against Faxen's series (Faucheux & Libchaber's comparison), in D_0",
                faxen,
                parallel.0 / d0,
                (3.0 * se + x.powi(6)) / faxen,
                format!("3 SE (SE = {se:.1e}) and the series' O(x^6)"),
            ));
        }
    }
    rep
}

/// The charged sphere and wall: silica-like surfaces at -50 mV in a 1:1 electrolyte of Debye length 10 nm,
/// whose repulsion keeps the sphere 0.06 a or more off the wall (docs/physics.md §10.3: Euler steps with the
/// exact near field cross a bare wall, where the normal mobility vanishes like the gap).
const CHARGE: &str = "[double_layer]\ndebye_length = 1e-8\n\
                      [materials.silica]\nyoung = 7e10\npoisson = 0.17\nsurface_potential = -0.05\n";

/// Gaps (in radii) of a Brownian sphere of density 1100 above the charged wall, every step after a settling
/// time, from one run of `steps` steps.
fn settle(scheme: &str, drift: bool, steps: u64, seed: u64) -> Vec<f64> {
    let extra = format!(
        "material = \"silica\"\n[gravity]\nacceleration = [0, 0, -9.81]\n{CHARGE}\
         [integrator]\nscheme = \"{scheme}\"\ndt = 1e-3\nsteps = 1\nseed = {seed}\ndrift_correction = {drift}\n"
    );
    let text = scene_text(2.0 * A, 1100.0, &extra)
        .replace("hydrodynamic = true\n", "hydrodynamic = true\nmaterial = \"silica\"\n");
    let mut sim = Scene::parse(&text, "validation/sedimentation_equilibrium", &[]).expect("scene").simulation();
    let mut gaps = Vec::with_capacity(steps as usize);
    for k in 0..steps {
        sim.step().expect("sedimentation step");
        // 20 s (four relaxation times l_g^2 / D_0) to forget the start
        if k >= 20_000 {
            gaps.push(sim.system.state.positions[0].z / A - 1.0);
        }
    }
    gaps
}

/// The stationary distribution of the gap (in radii) under buoyant weight and the double layer, and its
/// mean, by quadrature: `exp(-U/kT)` (Boltzmann; the hydrodynamics does not enter, that is the test) or, for
/// Ito noise without the drift, `exp(-U/kT) / M_nn(gap)` with the exact normal mobility `1/xa`.
fn stationary(scene: &Scene, without_drift: bool) -> (Vec<(f64, f64)>, f64) {
    let dl = scene.double_layer().expect("double layer");
    let kt = KB * T;
    let weight = (1100.0 - 1000.0) * 4.0 / 3.0 * PI * A.powi(3) * 9.81;
    let energy = |xi: f64| (weight * A * xi + dl.law(kt, -0.05, -0.05, A, A * xi).0) / kt;
    let (m, top) = (200_000, 30.0 * barometric_length());
    let h = top / m as f64;
    let p: Vec<(f64, f64)> = (0..=m)
        .map(|k| {
            let xi = k as f64 * h;
            let boltzmann = (-energy(xi)).exp();
            (xi, if without_drift && xi > 0.0 { boltzmann * table().at(xi).xa } else { boltzmann })
        })
        .collect();
    let simpson = |f: &dyn Fn(&(f64, f64)) -> f64| -> f64 {
        p.iter().enumerate().map(|(k, q)| f(q) * crate::problems::stats::simpson_weight(k, m)).sum::<f64>() * h / 3.0
    };
    let z = simpson(&|q| q.1);
    let mean = simpson(&|q| q.0 * q.1) / z;
    (p.iter().step_by(m / 300).map(|q| (q.0, q.1 / z)).collect(), mean)
}

/// The barometric length over the radius: `kT / ((m - rho_f V) g a)`.
fn barometric_length() -> f64 {
    let v = 4.0 / 3.0 * PI * A.powi(3);
    KB * T / ((1100.0 - 1000.0) * v * 9.81 * A)
}

pub fn sedimentation_equilibrium(effort: Effort, out: Option<&Path>) -> Report {
    let mut rep = Report::new("sedimentation_equilibrium");
    let l = barometric_length();
    let probe = Scene::parse(
        &scene_text(2.0 * A, 1100.0, &format!("material = \"silica\"\n{CHARGE}[integrator]\ndt = 1e-3\nsteps = 1\n")),
        "validation/sedimentation_equilibrium",
        &[],
    )
    .expect("scene");
    let (density, mean) = stationary(&probe, false);
    let (density_free, mean_free) = stationary(&probe, true);
    // the gap decorrelates in about 15 s (its excursions to 3-5 l_g are slow): 1000 s per run gives an SE of
    // about 10 % of the mean, 10 000 s about 3 %
    let steps: u64 = if effort == Effort::Quick { 1_020_000 } else { 10_020_000 };
    let runs = [
        ("overdamped", true, 1),
        ("overdamped", true, 2),
        ("drag-implicit", true, 3),
        ("drag-implicit", true, 4),
        ("overdamped", false, 5),
    ];
    let gaps: Vec<Vec<f64>> = runs.par_iter().map(|&(s, d, seed)| settle(s, d, steps, seed)).collect();
    // blocks of 100 s, twenty bulk relaxation times l_g^2 / D_0: their means are independent
    let block = 100_000;
    let blocks = |g: &[f64]| -> Vec<f64> {
        g.chunks(block).filter(|c| c.len() == block).map(|c| c.iter().sum::<f64>() / block as f64).collect()
    };
    for (name, k) in [("overdamped", 0), ("drag-implicit (dt = 4000 tau)", 2)] {
        let b: Vec<f64> = blocks(&gaps[k]).into_iter().chain(blocks(&gaps[k + 1])).collect();
        let (m, se) = mean_se(&b);
        rep.checks.push(Check::within_se(
            format!("{name}, with the drift: mean gap / a against the Boltzmann distribution (buoyant weight, l_g = {l:.3} a, and the double layer)"),
            mean,
            m,
            se,
            3.0,
            &format!("{} blocks of 100 s", b.len()),
        ));
    }
    let (m_free, se_free) = mean_se(&blocks(&gaps[4]));
    rep.checks.push(Check::within_se(
        "without the drift: mean gap / a against Ito noise without kT div M, which samples exp(-U/kT) / M_nn(gap)",
        mean_free,
        m_free,
        se_free,
        3.0,
        &format!("{} blocks of 100 s", blocks(&gaps[4]).len()),
    ));
    rep.checks.push(Check::at_least(
        "negative case: without the drift the mean gap is off the Boltzmann one, in standard errors",
        5.0,
        (mean - m_free) / se_free,
        "the drift is what makes the distribution Boltzmann's",
    ));
    if let Some(dir) = out {
        let bins = 30;
        let width = 5.0 * l / bins as f64;
        let hist = |g: &[f64]| -> Vec<(f64, f64)> {
            let mut c = vec![0usize; bins];
            for &x in g {
                let k = (x / width).floor();
                if k >= 0.0 && (k as usize) < bins {
                    c[k as usize] += 1;
                }
            }
            c.iter()
                .enumerate()
                .map(|(k, &n)| ((k as f64 + 0.5) * width, n as f64 / (g.len() as f64 * width)))
                .collect()
        };
        let over: Vec<f64> = gaps[0].iter().chain(&gaps[1]).cloned().collect();
        let drag: Vec<f64> = gaps[2].iter().chain(&gaps[3]).cloned().collect();
        let series = [
            Series::new(
                "Boltzmann: buoyant weight and double layer",
                density.into_iter().filter(|p| p.0 <= 5.0 * l).collect(),
                Style::Line,
            ),
            Series::new("dhd, overdamped with kT div M", hist(&over), Style::Points),
            Series::new("dhd, drag-implicit with kT div M", hist(&drag), Style::Points),
            Series::new(
                "Ito without the drift: exp(-U/kT) / M_nn",
                density_free.into_iter().filter(|p| p.0 <= 5.0 * l).collect(),
                Style::Dashed,
            ),
            Series::new("dhd, overdamped without the drift", hist(&gaps[4]), Style::Points),
        ];
        let axes = Axes {
            title: "Brownian sphere settled onto a hydrodynamic wall".into(),
            x_label: "gap / a".into(),
            y_label: "probability density".into(),
            log_x: false,
            log_y: true,
        };
        rep.plot(dir, "sedimentation_equilibrium.png", &axes, &series);
    }
    rep
}
