//! `collector_flow` (docs/physics.md §10): Happel's sphere-in-cell flow and Stokes flow past a sphere.
//! - The closed forms meet their boundary conditions, checked through the flow's velocity (its gradient by
//!   central differences, its flux by quadrature; on the cell surface the closed-form gradient, which
//!   the flow's unit tests check against differences): no slip on the collector; on Happel's cell
//!   surface the approach stream's radial velocity and no tangential stress; the flux `U pi b^2`; the wall
//!   shear `1.5 A_s U sin(theta) / a_c` with Happel's `A_s` (37.9791 at porosity 0.4).
//! - Tracers carried through the whole program (`[flow] kind = "happel"`, free-draining, `kT = 0`,
//!   drag-implicit at `dt >> tau`, so each step is Euler's on `u_inf`) keep their stream function: its
//!   largest drift along the paths, first order in `dt`.

use super::{Check, Effort, Report};
use crate::flow::{central_gradient, Collector, Flow};
use crate::scene::Scene;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;
use std::path::Path;

const A_C: f64 = 2.5e-4;
const POROSITY: f64 = 0.4;
const U: f64 = 1e-4;

/// A point at `r` collector radii and angle `theta` from the approach direction (the flow runs along -z).
fn at(c: &Collector, r: f64, theta: f64) -> Vector3<f64> {
    let e = c.velocity.normalize();
    let side = e.cross(&Vector3::new(1.0, 0.3, 0.0)).normalize();
    c.centre + (e * theta.cos() + side * theta.sin()) * (r * c.radius)
}

/// The tangential part of `(G + G^T) n`: the shear rate on a surface of normal `n`.
fn shear(g: &Matrix3<f64>, n: &Vector3<f64>) -> f64 {
    let t = (g + g.transpose()) * n;
    (t - n * t.dot(n)).norm()
}

fn closed_forms(rep: &mut Report) {
    let happel = Collector::happel(Vector3::zeros(), A_C, POROSITY, Vector3::new(0.0, 0.0, -U));
    let sphere = Collector::sphere(Vector3::zeros(), A_C, Vector3::new(0.0, 0.0, -U));
    rep.checks.push(Check::new(
        "Happel's A_s = 2 (1 - gamma^5) / w at porosity 0.4",
        37.9791,
        happel.a_s(),
        1e-5,
        "the quoted value's six digits",
    ));
    let thetas: Vec<f64> = (0..=24).map(|k| PI * k as f64 / 24.0).collect();
    for (name, c) in [("happel", &happel), ("sphere", &sphere)] {
        let slip = thetas.iter().map(|&t| c.velocity(&at(c, 1.0 + 1e-12, t)).norm() / U).fold(0.0, f64::max);
        rep.checks.push(Check::new(
            format!("{name}: largest slip on the collector, |u| / U at r = a_c (1 + 1e-12)"),
            0.0,
            slip,
            1e-10,
            "the velocity's slope times 1e-12 a_c",
        ));
        let wall = thetas[1..thetas.len() - 1]
            .iter()
            .map(|&t| {
                let x = at(c, 1.0 + 2e-6, t);
                let n = (x - c.centre).normalize();
                shear(&central_gradient(c, &x, 1e-6 * A_C), &n) / (1.5 * c.a_s() * U * t.sin() / A_C) - 1.0
            })
            .fold(0.0f64, |m, e| m.max(e.abs()));
        rep.checks.push(Check::new(
            format!("{name}: wall shear rate against 1.5 A_s U sin(theta) / a_c, largest relative error over theta"),
            0.0,
            wall,
            2e-5,
            "central differences of the velocity (step 1e-6 a_c) at 2e-6 a_c from the surface, where the shear differs by O(2e-6)",
        ));
    }
    let b = 1.0 / happel.gamma;
    let (mut radial, mut tangential) = (0.0f64, 0.0f64);
    for &t in &thetas {
        let x = at(&happel, b, t);
        let n = (x - happel.centre).normalize();
        radial = radial.max((happel.velocity(&x).dot(&n) - happel.velocity.dot(&n)).abs() / U);
        // the closed-form gradient (checked against central differences inside the cell by the flow's unit
        // tests): differences would straddle the surface, beyond which the flow is the approach stream
        let inside = at(&happel, b * (1.0 - 1e-12), t);
        tangential = tangential.max(shear(&happel.gradient(&inside), &n) * A_C / U);
    }
    rep.checks.push(Check::new(
        "happel: radial velocity on the cell surface against the approach stream's, largest |u_R - U . n| / U",
        0.0,
        radial,
        1e-12,
        "round-off",
    ));
    rep.checks.push(Check::new(
        "happel: tangential stress on the cell surface, largest shear rate a_c / U (Happel's condition)",
        0.0,
        tangential,
        1e-9,
        "evaluated 1e-12 b inside, where the shear rate grows by about 200 U / a_c^2 per unit depth",
    ));
    // the flux through the equatorial annulus a_c < rho < b, by Simpson's rule on the velocity
    let m = 4000;
    let h = (b - 1.0) * A_C / m as f64;
    let e = happel.velocity.normalize();
    let flux: f64 = (0..=m)
        .map(|k| {
            let rho = A_C + k as f64 * h;
            crate::problems::stats::simpson_weight(k, m)
                * happel.velocity(&at(&happel, rho / A_C, PI / 2.0)).dot(&e)
                * 2.0
                * PI
                * rho
        })
        .sum::<f64>()
        * h
        / 3.0;
    let cell = b * A_C;
    rep.checks.push(Check::new(
        "happel: volume flux through the cell's equatorial cross-section against U pi b^2",
        U * PI * cell * cell,
        flux,
        1e-10,
        "Simpson's rule, 4000 intervals",
    ));
}

/// The largest relative drift of the stream function along tracer paths through the cell at `dt`, and
/// the number of steps taken.
fn tracer_drift(dt: f64) -> (f64, u64) {
    let flow = Collector::happel(Vector3::zeros(), A_C, POROSITY, Vector3::new(0.0, 0.0, -U));
    let b = flow.cell_radius();
    // released on the upstream cell surface, 0.2 .. 0.8 of the cell radius off the axis
    let offsets = [0.2, 0.4, 0.6];
    let mut text = format!(
        "[fluid]\nviscosity = 1e-3\ndensity = 1000.0\n[flow]\nkind = \"happel\"\nradius = {A_C:e}\nporosity = {POROSITY}\n\
         velocity = [0.0, 0.0, {:e}]\n[hydrodynamics]\nmodel = \"free-draining\"\n[integrator]\nscheme = \"drag-implicit\"\n\
         dt = {dt:e}\nsteps = 1\n",
        -U
    );
    for s in offsets {
        let (x, z) = (s * b, (1.0 - s * s).sqrt() * b * 0.999);
        text.push_str(&format!("[[particles]]\nposition = [{x:e}, 0.0, {z:e}]\nradius = 1e-7\ndensity = 1000.0\n"));
    }
    let mut sim = Scene::parse(&text, "validation/happel_tracers", &[]).expect("tracer scene").simulation();
    let psi0: Vec<f64> = sim.system.state.positions.iter().map(|x| flow.stream_function(x)).collect();
    let mut worst = 0.0f64;
    let mut steps = 0;
    // until every tracer is below the collector's equator by half the cell radius
    while sim.system.state.positions.iter().any(|x| x.z > -0.5 * b) {
        sim.step().expect("tracer step");
        steps += 1;
        for (x, p0) in sim.system.state.positions.iter().zip(&psi0) {
            if x.z > -0.5 * b {
                worst = worst.max((flow.stream_function(x) / p0 - 1.0).abs());
            }
        }
    }
    (worst, steps)
}

pub fn collector_flow(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("collector_flow");
    closed_forms(&mut rep);
    // the shear time near the collector is a_c / (1.5 A_s U) = 0.044 s
    let dt = if effort == Effort::Quick { 2e-3 } else { 5e-4 };
    let (coarse, n1) = tracer_drift(dt);
    let (fine, n2) = tracer_drift(dt / 2.0);
    rep.checks.push(Check::new(
        format!(
            "happel tracers: largest stream-function drift at dt = {} s over that at dt / 2 ({n1} and {n2} steps)",
            dt
        ),
        2.0,
        coarse / fine,
        0.1,
        "Euler's step on the flow is first order",
    ));
    rep.checks.push(Check::new(
        format!("happel tracers: largest relative stream-function drift along the paths at dt = {} s", dt / 2.0),
        0.0,
        fine,
        if effort == Effort::Quick { 0.05 } else { 0.01 },
        "first order in dt: about U dt / a_c times the paths' curvature",
    ));
    rep
}
