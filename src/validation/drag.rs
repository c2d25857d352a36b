//! `stokes_drag`: one sphere under a constant force and torque (Stokes 1851; docs/physics.md §1, §5.2).
//!
//! Drag-implicit Euler at fixed `R` is the linear map `u_{n+1} = (m u_n + dt F) / (m + dt zeta)`, whose
//! exact solution from rest is `u_n = (F / zeta) (1 - (1 + dt/tau)^-n)`: the simulation must follow it to
//! round-off, for both `free-draining` and `rpy` (identical for one sphere), and reach `F / (6 pi mu a)`,
//! `T / (8 pi mu a^3)` and the buoyant settling speed `2 (rho_p - rho_f) g a^2 / (9 mu)`.

use super::{scene, simulation, Check, Effort, Report};
use crate::hydro::stokes;
use crate::plot::{Axes, Series, Style};
use std::f64::consts::PI;
use std::path::Path;

const A: f64 = 1e-6;
const RHO: f64 = 1050.0;
const RHO_F: f64 = 1000.0;
const MU: f64 = 1e-3;
const F: f64 = 1e-12;
const T: f64 = 1e-18;

/// Round-off bound for a few hundred steps of a contracting linear recursion.
const ROUNDOFF: f64 = 1e-12;

fn run(model: &str, dt: f64, steps: usize, gravity: bool) -> Vec<(f64, f64, f64)> {
    let mut sets = vec![
        format!("hydrodynamics.model={model:?}"),
        format!("integrator.dt={dt:e}"),
        format!("particles.0.force=[{F:e}, 0.0, 0.0]"),
        format!("particles.0.torque=[0.0, 0.0, {T:e}]"),
    ];
    if gravity {
        sets = vec![
            format!("hydrodynamics.model={model:?}"),
            format!("integrator.dt={dt:e}"),
            "gravity.acceleration=[0.0, 0.0, -9.81]".into(),
        ];
    }
    let sc = scene("single_sphere", &sets);
    let mut sim = simulation(&sc);
    (0..steps)
        .map(|_| {
            sim.step().expect("single sphere step");
            let s = &sim.system.state;
            (s.velocity[0], s.velocity[2], s.velocity[5])
        })
        .collect()
}

pub fn stokes_drag(_effort: Effort, out: Option<&Path>) -> Report {
    let mut rep = Report::new("stokes_drag");
    let m = 4.0 / 3.0 * PI * A.powi(3) * RHO;
    let j = 0.4 * m * A * A;
    let (zeta, zeta_r) = (stokes::drag(MU, A), stokes::rotational_drag(MU, A));
    let (tau, tau_r) = (m / zeta, j / zeta_r);
    let (u_inf, w_inf) = (F / zeta, T / zeta_r);
    for model in ["free-draining", "rpy"] {
        let dt = 0.1 * tau;
        let traj = run(model, dt, 400, false);
        let worst = |f: &dyn Fn(usize) -> f64, g: &dyn Fn(&(f64, f64, f64)) -> f64| {
            traj.iter().take(100).enumerate().map(|(n, s)| (g(s) - f(n + 1)).abs() / f(n + 1).abs()).fold(0.0, f64::max)
        };
        let disc = |n: usize| u_inf * (1.0 - (1.0 + dt / tau).powi(-(n as i32)));
        let disc_r = |n: usize| w_inf * (1.0 - (1.0 + dt / tau_r).powi(-(n as i32)));
        rep.checks.push(Check::new(
            format!("{model}: max rel. dev. of U_n from discrete relaxation, n = 1..100"),
            0.0,
            worst(&disc, &|s| s.0),
            ROUNDOFF,
            "round-off",
        ));
        rep.checks.push(Check::new(
            format!("{model}: max rel. dev. of W_n from discrete relaxation, n = 1..100"),
            0.0,
            worst(&disc_r, &|s| s.2),
            ROUNDOFF,
            "round-off",
        ));
        let last = traj.last().expect("steps");
        rep.checks.push(Check::new(
            format!("{model}: terminal U = F/(6 pi mu a), m/s"),
            u_inf,
            last.0,
            ROUNDOFF,
            "round-off",
        ));
        rep.checks.push(Check::new(
            format!("{model}: terminal W = T/(8 pi mu a^3), rad/s"),
            w_inf,
            last.2,
            ROUNDOFF,
            "round-off",
        ));
        let settle = run(model, 10.0 * tau, 50, true);
        let us = -2.0 * (RHO - RHO_F) * 9.81 * A * A / (9.0 * MU);
        rep.checks.push(Check::new(
            format!("{model}: settling U_z = -2 (rho_p - rho_f) g a^2/(9 mu), m/s"),
            us,
            settle.last().expect("steps").1,
            ROUNDOFF,
            "round-off",
        ));
    }
    if let Some(dir) = out {
        let mut series = Vec::new();
        let cont: Vec<(f64, f64)> = (0..=100).map(|k| k as f64 * 0.05).map(|t| (t, 1.0 - (-t).exp())).collect();
        series.push(Series::new("exact continuous 1 - exp(-t/tau)", cont, Style::Line));
        for (ratio, label) in [(0.1, "dt = 0.1 tau"), (1.0, "dt = tau")] {
            let dt = ratio * tau;
            let n = (5.0 / ratio) as usize;
            let sim: Vec<(f64, f64)> = run("free-draining", dt, n, false)
                .iter()
                .enumerate()
                .map(|(k, s)| ((k + 1) as f64 * ratio, s.0 / u_inf))
                .collect();
            let disc: Vec<(f64, f64)> =
                (0..=n).map(|k| (k as f64 * ratio, 1.0 - (1.0 + ratio).powi(-(k as i32)))).collect();
            series.push(Series::new(format!("drag-implicit, {label}"), sim, Style::Points));
            series.push(Series::new(format!("discrete exact, {label}"), disc, Style::Dashed));
        }
        let axes = Axes {
            title: "Stokes drag: velocity relaxation of one sphere".into(),
            x_label: "t / tau".into(),
            y_label: "U / (F / 6 pi mu a)".into(),
            log_x: false,
            log_y: false,
        };
        let file = "stokes_drag_relaxation.png";
        rep.plot(dir, file, &axes, &series);
    }
    rep
}
