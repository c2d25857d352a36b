//! Hydrodynamic walls (docs/physics.md §10), every number through the whole program (a scene with
//! `[[walls]] hydrodynamic = true`):
//! - `sphere_wall`: one sphere's velocities under forces and torques against the published sphere-plane
//!   results: Brenner's (1961) table, the reflection series far from the wall (Faxen), the lubrication
//!   limits near it, the coupling's sense, and the Rotne-Prager-Blake mobility of `rpy`.
//! - `wall_approach`: a sphere settling onto a wall from 3 radii, the time to each gap against the integral
//!   of Brenner's resistance; `rpy` alone (no squeeze film) arrives too soon.

use super::{Check, Effort, Report};
use crate::hydro::wall::sphere_plane;
use crate::plot::{Axes, Series, Style};
use crate::scene::Scene;
use nalgebra::{Vector3, Vector6};
use std::f64::consts::PI;
use std::path::Path;

const MU: f64 = 1e-3;

/// One sphere of radius `a` and density `rho` at height `h` above a hydrodynamic floor, in water;
/// `extra` is appended to the scene (its particle keys first). The near field reaches 10 radii (beyond the
/// default 4, where the far field misses the `x^4` terms: 4.5e-4 of the normal drag at `h = 6 a`).
fn one_sphere(model: &str, a: f64, rho: f64, h: f64, extra: &str) -> String {
    format!(
        "[fluid]\nviscosity = {MU:e}\ndensity = 1000\n[hydrodynamics]\nmodel = \"{model}\"\nroughness = 1e-6\nlubrication_cutoff = 10.0\n\
         [[walls]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nhydrodynamic = true\n\
         [[particles]]\nposition = [0, 0, {h:e}]\nradius = {a:e}\ndensity = {rho}\n{extra}"
    )
}

/// Velocity and spin of the sphere under force `f` and torque `t`: one drag-implicit step from rest with
/// `dt = 1e10 tau`, so `R^-1 Q` to 1e-10.
fn response(model: &str, h_over_a: f64, f: Vector3<f64>, t: Vector3<f64>) -> Vector6<f64> {
    let a = 1e-6;
    let tau = 2.0 * 1000.0 * a * a / (9.0 * MU);
    let extra = format!(
        "force = [{:e}, {:e}, {:e}]\ntorque = [{:e}, {:e}, {:e}]\n[integrator]\nscheme = \"drag-implicit\"\ndt = {:e}\nsteps = 1\n",
        f.x,
        f.y,
        f.z,
        t.x,
        t.y,
        t.z,
        1e10 * tau
    );
    let text = one_sphere(model, a, 1000.0, h_over_a * a, &extra);
    let mut sim = Scene::parse(&text, "validation/sphere_wall", &[]).expect("sphere-wall scene").simulation();
    sim.step().expect("sphere-wall step");
    Vector6::from_column_slice(&sim.system.state.velocity[0..6])
}

/// Mobilities normalised by the bulk ones: normal and parallel translation (force along z, x), rotation
/// about a parallel axis and about the normal (torque along y, z), and the spin per force `a W_y / U_x` bulk.
fn mobilities(model: &str, h_over_a: f64) -> [f64; 5] {
    let (a, f, t) = (1e-6, 1e-12, 1e-18);
    let (ut, ur) = (f / (6.0 * PI * MU * a), t / (8.0 * PI * MU * a.powi(3)));
    let push_z = response(model, h_over_a, Vector3::new(0.0, 0.0, f), Vector3::zeros());
    let push_x = response(model, h_over_a, Vector3::new(f, 0.0, 0.0), Vector3::zeros());
    let twist_y = response(model, h_over_a, Vector3::zeros(), Vector3::new(0.0, t, 0.0));
    let twist_z = response(model, h_over_a, Vector3::zeros(), Vector3::new(0.0, 0.0, t));
    [push_z[2] / ut, push_x[0] / ut, twist_y[4] / ur, twist_z[5] / ur, a * push_x[4] / ut]
}

pub fn sphere_wall(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("sphere_wall");
    let lub = "rpy+lubrication";
    // Brenner (1961) Table 1, five digits
    let table: &[(f64, f64)] = if effort == Effort::Quick {
        &[(0.5, 9.2518), (2.0, 1.4129)]
    } else {
        &[(0.5, 9.2518), (1.0, 3.0361), (1.5, 1.8375), (2.0, 1.4129), (2.5, 1.2220), (3.0, 1.1252)]
    };
    for &(alpha, lambda) in table {
        let m = mobilities(lub, f64::cosh(alpha));
        rep.checks.push(Check::new(
            format!("normal drag factor at h/a = cosh({alpha}) = {:.4} against Brenner's table", f64::cosh(alpha)),
            lambda,
            1.0 / m[0],
            6e-5,
            "the table's five digits",
        ));
    }
    // far from the wall: the reflection series, error the next order with coefficient 1
    for h in [5.0, 10.0] {
        let x: f64 = 1.0 / h;
        let m = mobilities(lub, h);
        let parallel = 1.0 - 9.0 / 16.0 * x + x.powi(3) / 8.0 - 45.0 / 256.0 * x.powi(4) - x.powi(5) / 16.0;
        for (name, got, want, tol, basis) in [
            (
                "parallel translation, Faxen's 1 - 9/16 x + 1/8 x^3 - 45/256 x^4 - 1/16 x^5",
                m[1],
                parallel,
                x.powi(6),
                "O(x^6)",
            ),
            (
                "normal translation, 1 - 9/8 x + 1/2 x^3",
                m[0],
                1.0 - 9.0 / 8.0 * x + x.powi(3) / 2.0,
                x.powi(4),
                "O(x^4)",
            ),
            ("rotation about a parallel axis, 1 - 5/16 x^3", m[2], 1.0 - 5.0 / 16.0 * x.powi(3), x.powi(6), "O(x^6)"),
            ("rotation about the normal, 1 - 1/8 x^3", m[3], 1.0 - x.powi(3) / 8.0, x.powi(6), "O(x^6)"),
        ] {
            rep.checks.push(Check::new(format!("h = {h} a: {name}"), want, got, tol / want, basis));
        }
    }
    // near contact: the lubrication limits, resistance = inverse mobility of the torque-free or force-free
    // sphere; the parallel ones are checked on the resistance scalars the program's matrix inverts to
    for xi in [1e-4, 1e-3] {
        let m = mobilities(lub, 1.0 + xi);
        let l: f64 = xi.ln();
        rep.checks.push(Check::new(
            format!("gap {xi:e} a: normal resistance against Cox & Brenner's 1/xi - ln(xi)/5 + 0.9713"),
            1.0 / xi - l / 5.0 + 0.9713,
            1.0 / m[0],
            2.0 * xi * xi * l.abs() + 1e-4 * xi,
            "O(ln xi) of the next order, relative to 1/xi",
        ));
        rep.checks.push(Check::new(
            format!("gap {xi:e} a: rotation about the normal against Jeffery's contact value zeta(3)"),
            1.202_056_903_159_594,
            1.0 / m[3],
            xi * l.abs(),
            "O(xi ln(1/xi))",
        ));
        let s = sphere_plane::exact(xi);
        for (name, got, want) in [
            ("parallel drag -(8/15) ln xi + 0.9543", s.ya, -8.0 / 15.0 * l + 0.9543),
            ("coupling (2/15) ln xi + 0.2573", s.yb, 2.0 / 15.0 * l + 0.2573),
            ("parallel-axis rotation -(2/5) ln xi + 0.3709", s.yc, -0.4 * l + 0.3709),
        ] {
            rep.checks.push(Check::new(
                format!("gap {xi:e} a: {name} (O'Neill & Stewartson's form, constants of the exact solution)"),
                want,
                got,
                (2.0 * xi * l.abs() + 1e-4) / want.abs(),
                "O(xi ln(1/xi)) and the constants' four digits",
            ));
        }
    }
    // the coupling's sense: a push along x near the floor spins the sphere about +y, as rolling would
    let m = mobilities(lub, 1.5);
    rep.checks.push(Check::at_least(
        "h = 1.5 a: a push along +x spins the sphere about +y (rolling sense), a W_y / U_bulk",
        1e-6,
        m[4],
        "sign",
    ));
    // rpy alone: the Rotne-Prager-Blake self mobility (Swan & Brady 2007)
    for h in [1.2, 3.0] {
        let x: f64 = 1.0 / h;
        let m = mobilities("rpy", h);
        rep.checks.push(Check::new(
            format!("rpy, h = {h} a: normal mobility 1 - 9/8 x + 1/2 x^3 - 1/8 x^5 (Rotne-Prager-Blake)"),
            1.0 - 9.0 / 8.0 * x + x.powi(3) / 2.0 - x.powi(5) / 8.0,
            m[0],
            1e-9,
            "the step's O(tau/dt)",
        ));
    }
    rep
}

/// Settling sphere of radius 10 um, density 2500 in water: the times to reach each gap.
const SETTLE_A: f64 = 1e-5;
const SETTLE_RHO: f64 = 2500.0;
const GAPS: [f64; 4] = [0.3, 0.1, 0.03, 0.01];
const START_GAP: f64 = 2.0;

fn settling_force() -> f64 {
    4.0 / 3.0 * PI * SETTLE_A.powi(3) * (SETTLE_RHO - 1000.0) * 9.81
}

/// `T0 = 6 pi mu a^2 / F`, the time to settle one radius at the bulk Stokes velocity.
fn t0() -> f64 {
    6.0 * PI * MU * SETTLE_A * SETTLE_A / settling_force()
}

/// Times (in `T0`) at which the settling sphere first reaches each of [`GAPS`], and its path (gap, t/T0).
fn approach(model: &str, dt_over_t0: f64) -> (Vec<f64>, Vec<(f64, f64)>) {
    let extra = format!(
        "[gravity]\nacceleration = [0, 0, -9.81]\n[integrator]\nscheme = \"overdamped\"\ndt = {:e}\nsteps = 1\n",
        dt_over_t0 * t0()
    );
    let text = one_sphere(model, SETTLE_A, SETTLE_RHO, (1.0 + START_GAP) * SETTLE_A, &extra);
    let mut sim = Scene::parse(&text, "validation/wall_approach", &[]).expect("approach scene").simulation();
    let gap = |s: &crate::simulation::Simulation| s.system.state.positions[0].z / SETTLE_A - 1.0;
    let (mut times, mut path) = (Vec::new(), vec![(START_GAP, 0.0)]);
    let mut prev = (START_GAP, 0.0);
    while times.len() < GAPS.len() {
        sim.step().expect("approach step");
        let now = (gap(&sim), sim.system.state.time / t0());
        while times.len() < GAPS.len() && now.0 <= GAPS[times.len()] {
            // linear interpolation in ln(gap) between the two steps
            let g = GAPS[times.len()];
            let w = (prev.0.ln() - g.ln()) / (prev.0.ln() - now.0.ln());
            times.push(prev.1 + w * (now.1 - prev.1));
        }
        path.push(now);
        prev = now;
        if sim.system.state.step > 1_000_000 {
            break;
        }
    }
    (times, path)
}

/// `int_{gap}^{START_GAP} xa(xi) dxi` by Simpson's rule in `u = ln xi`, Brenner's series summed directly.
fn brenner_time(gap: f64) -> f64 {
    let m = 2000;
    let (u0, u1) = (gap.ln(), START_GAP.ln());
    let h = (u1 - u0) / m as f64;
    let f = |u: f64| {
        let xi = u.exp();
        sphere_plane::normal_translation((1.0 + xi).acosh()) * xi
    };
    let s: f64 = (0..=m).map(|k| crate::problems::stats::simpson_weight(k, m) * f(u0 + k as f64 * h)).sum();
    s * h / 3.0
}

pub fn wall_approach(effort: Effort, out: Option<&Path>) -> Report {
    let mut rep = Report::new("wall_approach");
    // the gap halves in about 0.7 gap/(dgap/dt) ~ 0.7 T0 gap near contact; dt = T0/200 resolves 0.01
    let dt = if effort == Effort::Quick { 1.0 / 100.0 } else { 1.0 / 400.0 };
    let (coarse, _) = approach("rpy+lubrication", dt);
    let (fine, path) = approach("rpy+lubrication", dt / 2.0);
    let (rpy, rpy_path) = approach("rpy", dt / 2.0);
    for (k, &g) in GAPS.iter().enumerate() {
        let want = brenner_time(g);
        // Euler's error is first order: the fine run's error is about the difference of the two
        let err = (coarse[k] - fine[k]).abs() / want;
        rep.checks.push(Check::new(
            format!("time to settle from gap {START_GAP} a to {g} a, in T0 = 6 pi mu a^2 / F, against Brenner's resistance integrated"),
            want,
            fine[k],
            2.0 * err + 1e-6,
            format!("twice Euler's first-order error, |T(dt) - T(dt/2)| = {err:.1e} of T (dt = T0/{:.0})", 2.0 / dt),
        ));
    }
    let last = GAPS.len() - 1;
    rep.checks.push(Check::at_least(
        format!("negative case: rpy alone (no squeeze film) reaches gap {} a sooner; time ratio", GAPS[last]),
        1.3,
        fine[last] / rpy[last],
        "the lubrication resistance 1/xi slows the last approach",
    ));
    rep.notes.push(format!(
        "lubrication theory near contact: the time from gap 0.1 a to 0.01 a is ln 10 = {:.4} T0 plus O(xi ln xi); \
         measured {:.4} T0",
        10f64.ln(),
        fine[3] - fine[1]
    ));
    if let Some(dir) = out {
        let exact: Vec<(f64, f64)> = (0..=60)
            .map(|k| {
                let g = (START_GAP.ln() + (1e-2f64.ln() - START_GAP.ln()) * k as f64 / 60.0).exp();
                (brenner_time(g), g)
            })
            .collect();
        let stride = (path.len() / 60).max(1);
        let series = [
            Series::new("Brenner's resistance, integrated", exact, Style::Line),
            Series::new(
                "dhd rpy+lubrication",
                path.iter().step_by(stride).map(|p| (p.1, p.0)).collect(),
                Style::Points,
            ),
            Series::new(
                "dhd rpy (no near field)",
                rpy_path.iter().step_by(stride).map(|p| (p.1, p.0)).collect(),
                Style::Dashed,
            ),
        ];
        let axes = Axes {
            title: "A sphere settling onto a wall".into(),
            x_label: "time / (6 pi mu a^2 / F)".into(),
            y_label: "gap / a".into(),
            log_x: false,
            log_y: true,
        };
        rep.plot(dir, "wall_approach.png", &axes, &series);
    }
    rep
}
