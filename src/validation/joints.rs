//! `distance_joints` (docs/physics.md §9), through the whole program (scene, kinematics, hydrodynamics,
//! step):
//! - a distance-jointed doublet of unequal spheres (radii 1 : 1.5, the seed's Figure 4), settling at
//!   several gaps, end-on, tilted and twisted, against the constrained Stokes problem written out here as a
//!   saddle point: the exact two-sphere resistance `R u = q + G^T lambda` with the constraint force along
//!   the line of centres and `G u = 0` (no relative motion along it). The program never forms `G`: it
//!   steps the frame and the spins (`K'`), so the two are independent derivations of the same velocities;
//! - the joint through long Brownian runs of an L-trimer (the seed's Figure 5a), explicit at `dt = tau / 4`
//!   and drag-implicit at `dt = 20 tau`: every centre distance against its start; free spheres drift apart
//!   (negative case);
//! - Brownian distance-jointed trimers: equipartition of the frame's translation and rotation (orbital
//!   inertia) and of every member's own spin;
//! - the seed's HydroRattle (`joint_solver = "seed"`) on the settling dimer of `dhd chart`: first order in
//!   dt towards the exact velocity, and at `dt >> tau` free-draining exactly the failure its mass weighting
//!   predicts, the mass-weighted mean of the free spheres' Stokes speeds instead of the total weight over the
//!   total drag.

use super::bodies::{doublet_step, equipartition, A, G, MU, RHO, ROUGHNESS};
use super::{Check, Effort, Report};
use crate::hydro::lubrication::{exact_pair, ScalarCache};
use crate::scene::Scene;
use nalgebra::{DMatrix, DVector, Vector3};
use std::f64::consts::PI;
use std::path::Path;

pub fn distance_joints(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("distance_joints");
    doublet(&mut rep);
    held(effort, &mut rep);
    equipartition(effort, &mut rep, "distance");
    seed_solver(&mut rep);
    rep
}

fn seed_solver(rep: &mut Report) {
    use crate::chart::joints::{scene, settle, tau, RADII};
    let small = tau(RADII[1]);
    let velocity = |solver: &str, ratio: f64| {
        let dt = ratio * small;
        let steps = ((20.0 * tau(RADII[0]) / dt).ceil() as u64).max(20);
        settle(&scene(solver, "free-draining", "drag-implicit", dt, steps)).expect("the dimer settles").0
    };
    let exact = settle(&scene("frame", "free-draining", "overdamped", 1e3 * small, 1)).expect("reference").0;
    let (fine, coarse) = ((velocity("seed", 0.01) / exact - 1.0).abs(), (velocity("seed", 0.1) / exact - 1.0).abs());
    rep.checks.push(Check::new(
        "seed's HydroRattle, free-draining dimer: error at dt = 0.01 tau over the error at 0.1 tau",
        0.1,
        fine / coarse,
        0.1,
        format!("first order in dt, to the next order's relative O(dt / tau) = 0.1 (errors {fine:.2e}, {coarse:.2e})"),
    ));
    // mass weighting keeps the momentum of the free step: sum m_i v_i / sum m_i, v_i ~ a_i^2, against the
    // joint's sum F_i / sum 6 pi mu a_i (equal densities: m ~ a^3)
    let [a, b] = RADII;
    let predicted = ((a.powi(5) + b.powi(5)) / (a.powi(3) + b.powi(3))) / ((a.powi(3) + b.powi(3)) / (a + b));
    rep.checks.push(Check::new(
        "seed's HydroRattle, free-draining dimer at dt = 1000 tau: settling velocity over the exact",
        predicted,
        velocity("seed", 1e3) / exact,
        1e-3 * predicted,
        "the mass-weighted mean of the free Stokes speeds (docs/physics.md §9), to O(tau / dt)",
    ));
}

/// The frame velocity, frame angular velocity and both spins `(U_b, W_b, w_1, w_2)` (lab frame, 12
/// numbers) of doublet sphere velocities `u` (12) with masses `m` and second-minus-first centre offset `d`.
fn doublet_motion(u: &[f64], m: [f64; 2], d: &Vector3<f64>) -> DVector<f64> {
    let (u1, u2) = (Vector3::from_column_slice(&u[0..3]), Vector3::from_column_slice(&u[6..9]));
    let centre = (u1 * m[0] + u2 * m[1]) / (m[0] + m[1]);
    // relative motion across the line of centres: u2 - u1 = W x d, W perpendicular to d
    let w = d.cross(&(u2 - u1)) / d.norm_squared();
    let mut out = DVector::zeros(12);
    out.rows_mut(0, 3).copy_from(&centre);
    out.rows_mut(3, 3).copy_from(&w);
    out.rows_mut(6, 3).copy_from(&Vector3::from_column_slice(&u[3..6]));
    out.rows_mut(9, 3).copy_from(&Vector3::from_column_slice(&u[9..12]));
    out
}

/// The saddle point `[[R, -G^T], [G, 0]] [u, lambda] = [q, 0]` of the settling doublet with torque `torque`
/// on each member, `R` the exact pair resistance at the program's regularised gap, `G` the gradient of
/// the centre distance.
fn saddle(cache: &ScalarCache, radii: [f64; 2], d: &Vector3<f64>, torque: &Vector3<f64>) -> (DVector<f64>, f64) {
    let xi = ((d.norm() - radii[0] - radii[1]) * 2.0 / (radii[0] + radii[1])).max(ROUGHNESS);
    let pair = exact_pair(cache, radii[0], radii[1], &-d, xi, MU);
    let mut s = DMatrix::zeros(13, 13);
    for i in 0..12 {
        for j in 0..12 {
            s[(i, j)] = pair[(i, j)];
        }
    }
    let e = d.normalize();
    for c in 0..3 {
        // G u = e . (u_2 - u_1)
        s[(12, c)] = -e[c];
        s[(12, 6 + c)] = e[c];
        s[(c, 12)] = e[c];
        s[(6 + c, 12)] = -e[c];
    }
    let mut q = DVector::zeros(13);
    for (m, a) in radii.iter().enumerate() {
        q[6 * m + 2] = -4.0 / 3.0 * PI * a.powi(3) * (RHO - 1000.0) * G;
        for p in 0..3 {
            q[6 * m + 3 + p] = torque[p];
        }
    }
    let x = s.lu().solve(&q).expect("the constrained pair problem is regular");
    (x.rows(0, 12).into_owned(), x[12])
}

fn doublet(rep: &mut Report) {
    let cache = ScalarCache::default();
    let radii = [A, 1.5 * A];
    let mass = radii.map(|a| 4.0 / 3.0 * PI * a.powi(3) * RHO);
    let twist = 1e-16;
    let tilt = 40f64.to_radians();
    let mut largest: f64 = 0.0;
    for gap in [0.0, 0.05, 0.5, 2.0] {
        let r = (radii[0] + radii[1]) * (1.0 + gap / 2.0);
        for (name, axis, torque) in [
            ("end-on", Vector3::z(), Vector3::zeros()),
            ("tilted 40 deg", Vector3::new(tilt.sin(), 0.0, tilt.cos()), Vector3::zeros()),
            ("horizontal", Vector3::x(), Vector3::zeros()),
            ("tilted, twisted across", Vector3::new(tilt.sin(), 0.0, tilt.cos()), Vector3::new(0.0, twist, 0.0)),
            ("end-on, twisted about its axis", Vector3::z(), Vector3::new(0.0, 0.0, twist)),
        ] {
            let d = axis * r;
            let state = doublet_step("rpy+lubrication", "distance", radii, d, torque);
            // the step turned the frame about W, which is across the line: W, U_b and the spins stay
            let turned = state.positions[1] - state.positions[0];
            let got = doublet_motion(&state.velocity, mass, &turned);
            let (u, lambda) = saddle(&cache, radii, &d, &torque);
            let want = doublet_motion(u.as_slice(), mass, &d);
            largest = largest.max(lambda.abs());
            rep.checks.push(Check::new(
                format!(
                    "gap {gap} (2h / (a1 + a2)), {name}: frame, frame rotation and spins against the saddle point \
                     of R2B and the joint, relative"
                ),
                0.0,
                (&got - &want).norm() / want.norm(),
                1e-7,
                "O(tau/dt) = 1e-8 and round-off",
            ));
        }
    }
    rep.notes.push(format!("largest constraint force of the saddle point: {largest:.3e} N"));
}

/// The largest relative change of any centre distance of an L-trimer of 1 um spheres (Brownian, 300 K,
/// `rpy+lubrication`, gaps 0.1 a) over `steps` steps of `scheme` at `dt`, with `joint` (or free spheres).
fn drift_of_distances(joint: Option<&str>, scheme: &str, dt: f64, steps: u64) -> f64 {
    let a = 1e-6;
    let body = joint.map_or(String::new(), |j| format!("[bodies.l]\njoint = \"{j}\"\n"));
    let member = if joint.is_some() { "body = \"l\"\n" } else { "" };
    let mut text = format!(
        "[fluid]\nviscosity = {MU:e}\ndensity = 1000.0\ntemperature = 300.0\n[hydrodynamics]\n\
         model = \"rpy+lubrication\"\n[integrator]\nscheme = \"{scheme}\"\ndt = {dt:e}\nsteps = {steps}\nseed = 3\n\
         [output]\nevery = {steps}\n{body}"
    );
    for p in [[0.0, 0.0], [2.1, 0.0], [0.0, 2.1]] {
        text.push_str(&format!(
            "[[particles]]\nposition = [{:e}, {:e}, 0.0]\nradius = {a:e}\ndensity = 2750.0\n{member}",
            p[0] * a,
            p[1] * a
        ));
    }
    let mut sim = Scene::parse(&text, "validation/held_trimer", &[]).expect("trimer scene").simulation();
    let distances = |sim: &crate::simulation::Simulation| {
        let x = &sim.system.state.positions;
        [(x[0] - x[1]).norm(), (x[0] - x[2]).norm(), (x[1] - x[2]).norm()]
    };
    let start = distances(&sim);
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        sim.step().expect("trimer step");
        let now = distances(&sim);
        worst = (0..3).map(|k| (now[k] / start[k] - 1.0).abs()).fold(worst, f64::max);
    }
    worst
}

fn held(effort: Effort, rep: &mut Report) {
    let tau = 2.0 * 2750.0 * 1e-12 / (9.0 * MU);
    let steps = if effort == Effort::Quick { 2000 } else { 20000 };
    for (scheme, dt) in [("explicit", tau / 4.0), ("drag-implicit", 20.0 * tau)] {
        let worst = drift_of_distances(Some("distance"), scheme, dt, steps);
        rep.checks.push(Check::new(
            format!("Brownian distance-jointed L-trimer, {scheme} at dt / tau = {}: largest relative change of a centre distance over {steps} steps", dt / tau),
            0.0,
            worst,
            1e-10,
            "the joint holds to 1e-10 over long runs (members are placed from the frame: round-off)",
        ));
    }
    let free = drift_of_distances(None, "drag-implicit", 20.0 * tau, steps / 10);
    rep.checks.push(Check::new(
        "negative case: free spheres of the same trimer change a distance by more than 1e-3 (1 = yes)",
        1.0,
        f64::from(u8::from(free > 1e-3)),
        0.0,
        format!("free spheres diffuse apart: {free:.2e} over {} steps", steps / 10),
    ));
}
