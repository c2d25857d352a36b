//! `shear_pair` (docs/physics.md §2.3): two free spheres passing each other in simple shear with `stokesian`,
//! the model whose strain force acts between spheres. Stokes flow is reversible and fore-aft symmetric: a
//! pair without contact and without Brownian motion that passes on an open trajectory leaves at the offset
//! it came in with (Batchelor & Green 1972), and reversing the shear brings it back to its start. Both hold to
//! the integrator's error, which the case measures by halving the step.

use super::{Check, Effort, Report};
use crate::flow::Shear;
use crate::scene::Scene;
use nalgebra::Vector3;
use std::path::Path;
use std::sync::Arc;

const A: f64 = 1e-6;
const RATE: f64 = 1.0;

/// The pair's simulation with sphere 2 at `start` (radii) from sphere 1.
fn pair(dt: f64, steps: u64, start: Vector3<f64>) -> crate::simulation::Simulation {
    let text = format!(
        "[fluid]\nviscosity = 1e-3\ndensity = 1000.0\ntemperature = 0.0\n[hydrodynamics]\nmodel = \"stokesian\"\n\
         [flow]\nkind = \"shear\"\nrate = {RATE}\n[integrator]\nscheme = \"drag-implicit\"\ndt = {dt:e}\nsteps = {steps}\n\
         [[particles]]\nposition = [0.0, 0.0, 0.0]\nradius = {A:e}\ndensity = 1000.0\n\
         [[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {A:e}\ndensity = 1000.0\n",
        start.x * A,
        start.y * A,
        start.z * A
    );
    Scene::parse(&text, "shear_pair", &[]).expect("shear pair scene").simulation()
}

fn relative(s: &crate::simulation::Simulation) -> Vector3<f64> {
    (s.system.state.positions[1] - s.system.state.positions[0]) / A
}

/// The relative position `x_2 - x_1` (radii) after passing (`steps` of `dt`), and after coming back.
fn pass(dt: f64, steps: u64, start: Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let mut sim = pair(dt, steps, start);
    for _ in 0..steps {
        sim.step().expect("shear pair step");
    }
    let passed = relative(&sim);
    sim.system.flow = Arc::new(Shear {
        rate: -RATE,
        velocity_direction: Vector3::x(),
        gradient_direction: Vector3::y(),
        origin: Vector3::zeros(),
    });
    for _ in 0..steps {
        sim.step().expect("shear pair step");
    }
    (passed, relative(&sim))
}

/// One revolution of a closed orbit from `start` in the flow-vorticity plane (`y = 0`, `x > 0`): the
/// relative position and the time when it next crosses that half-plane from above (linear interpolation
/// between steps).
fn revolution(dt: f64, start: Vector3<f64>) -> (Vector3<f64>, f64) {
    let limit = (200.0 / (RATE * dt)) as u64;
    let mut sim = pair(dt, limit, start);
    let mut before = start;
    for step in 1..=limit {
        sim.step().expect("closed orbit step");
        let now = relative(&sim);
        if before.y > 0.0 && now.y <= 0.0 && now.x > 0.0 {
            let f = before.y / (before.y - now.y);
            return (before + (now - before) * f, (step as f64 - 1.0 + f) * dt);
        }
        before = now;
    }
    panic!("the orbit from {start:?} did not close within {limit} steps");
}

pub fn shear_pair(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("shear_pair");
    // sphere 2 behind and above sphere 1; it overtakes it in 2 * 10 a / (rate * 1 a) = 20 s
    let start = Vector3::new(-10.0, 1.0, 0.5);
    let time = 2.0 * 10.0 / (RATE * start.y);
    let base = if effort == Effort::Quick { 8000 } else { 32000 };
    let mut errors = Vec::new();
    for steps in [base, 2 * base] {
        let (passed, back) = pass(time / steps as f64, steps, start);
        // fore-aft symmetry: (x, y, z) -> (-x, y, z) of the incoming relative position
        let symmetry = ((passed.y - start.y).powi(2) + (passed.z - start.z).powi(2)).sqrt();
        let reversal = (back - start).norm();
        errors.push((steps, passed, symmetry, reversal));
    }
    for &(steps, passed, symmetry, reversal) in &errors {
        rep.notes.push(format!(
            "{steps} steps: passed to ({:.4}, {:.4}, {:.4}) a; offset change {symmetry:.2e} a; back at {reversal:.2e} a from the start",
            passed.x, passed.y, passed.z
        ));
    }
    let (e1, e2) = (errors[0], errors[1]);
    for (name, coarse, fine) in [("fore-aft symmetry", e1.2, e2.2), ("reversal", e1.3, e2.3)] {
        // measured (quick, 8000 and 16000 steps): 0.504 and 0.518
        rep.checks.push(Check::new(
            format!("{name}: error at dt / 2 over the error at dt"),
            0.5,
            fine / coarse,
            0.1,
            "drag-implicit Euler is first order in dt at dt >> tau: a symmetric, reversible model's error halves \
             with the step (and vanishes with it)",
        ));
        rep.notes.push(format!(
            "{name}: Richardson-extrapolated error 2 e(dt/2) - e(dt) = {:.1e} a (e(dt) = {coarse:.1e} a)",
            2.0 * fine - coarse
        ));
    }
    closed_orbit(effort, &mut rep);
    rep
}

/// Closed orbits (Batchelor & Green 1972): a pair whose relative position starts off the plane of shear,
/// near the vorticity axis, circles it and comes back to its start, to the integrator's error. (Orbits in
/// the plane of shear come within 2e-4 a of contact, where the same error moves them onto an open
/// trajectory: docs/physics.md §2.3.)
fn closed_orbit(effort: Effort, rep: &mut Report) {
    let start = Vector3::new(0.6, 0.0, 2.1);
    let dt = if effort == Effort::Quick { 0.02 } else { 0.005 } / RATE;
    let (coarse, period) = revolution(dt, start);
    let (fine, _) = revolution(dt / 2.0, start);
    let (e1, e2) = ((coarse - start).norm(), (fine - start).norm());
    rep.notes.push(format!(
        "closed orbit from ({}, {}, {}) a: period {period:.3} / rate; back within {e1:.2e} a at dt = {dt} / rate, \
         {e2:.2e} a at dt / 2; Richardson-extrapolated {:.1e} a",
        start.x,
        start.y,
        start.z,
        (2.0 * fine - coarse - start).norm()
    ));
    // measured: 0.500 (dt = 0.005 / rate) and 0.50 (quick, 0.02)
    rep.checks.push(Check::new(
        "closed orbit: distance from the start after one revolution, error at dt / 2 over the error at dt",
        0.5,
        e2 / e1,
        0.1,
        "a closed orbit returns exactly; drag-implicit Euler's first-order error halves with the step",
    ));
}
