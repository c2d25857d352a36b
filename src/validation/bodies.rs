//! `rigid_doublet` (docs/physics.md §9): two equal spheres glued into one rigid body, driven through the
//! whole program (scene, kinematics, hydrodynamics, drag-implicit step), against the exact two-sphere
//! resistance projected on the rigid motions, `K^T R2B K`, with `K` written out here, and against
//! Stimson & Jeffery (1926) for the end-on fall.
//!
//! One step from rest with `dt = 1e8 tau` gives the overdamped velocities `V = (K^T R K)^-1 K^T q` to
//! `O(tau / dt)`. With two spheres `rpy+lubrication` is the exact pair (docs/methods.md), so the
//! comparison checks the body's kinematics and projection, and the Stimson-Jeffery one the physics.

use super::nearfield::stimson_jeffery;
use super::{Check, Effort, Report};
use crate::hydro::lubrication::{exact_pair, ScalarCache};
use crate::hydro::rpy::cross_matrix;
use crate::scene::Scene;
use nalgebra::{DMatrix, DVector, Vector3};
use std::f64::consts::PI;
use std::path::Path;

const A: f64 = 1e-5;
const MU: f64 = 1e-3;
const RHO: f64 = 2500.0;
const G: f64 = 9.81;
const ROUGHNESS: f64 = 1e-3;

/// The body velocity `(U_b, W_b)` of a settling rigid doublet with centre distance `r` (radii) along
/// `axis`, with torque `torque` (N m) on each member, after one long step: the mean of its members'
/// velocities and their common angular velocity (the step has turned the body, so the members' own
/// velocities are those of its new orientation).
fn program(model: &str, r: f64, axis: Vector3<f64>, torque: Vector3<f64>) -> DVector<f64> {
    let tau = 2.0 * RHO * A * A / (9.0 * MU);
    let x1 = axis.normalize() * r * A;
    let member = |x: Vector3<f64>| {
        format!(
            "[[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {A:e}\ndensity = {RHO}\nbody = \"doublet\"\n\
             torque = [{:e}, {:e}, {:e}]\n",
            x.x, x.y, x.z, torque.x, torque.y, torque.z
        )
    };
    let text = format!(
        "[fluid]\nviscosity = {MU:e}\ndensity = 1000.0\n[gravity]\nacceleration = [0.0, 0.0, -{G}]\n\
         [hydrodynamics]\nmodel = \"{model}\"\nroughness = {ROUGHNESS:e}\n[integrator]\nscheme = \"drag-implicit\"\n\
         dt = {:e}\nsteps = 1\n[bodies.doublet]\njoint = \"rigid\"\n{}{}",
        1e8 * tau,
        member(Vector3::zeros()),
        member(x1)
    );
    let mut sim = Scene::parse(&text, "validation/rigid_doublet", &[]).expect("doublet scene").simulation();
    sim.step().expect("doublet step");
    let s = &sim.system.state;
    let (u, w) = ((s.translational(0) + s.translational(1)) / 2.0, s.angular(0));
    DVector::from_column_slice(&[u.x, u.y, u.z, w.x, w.y, w.z])
}

/// `(K^T R K)^-1 K^T q` with the exact pair resistance at the program's regularised gap.
fn reference(cache: &ScalarCache, r: f64, axis: Vector3<f64>, torque: Vector3<f64>) -> DVector<f64> {
    let e = axis.normalize();
    let xi = (r - 2.0).max(ROUGHNESS);
    let pair = exact_pair(cache, A, A, &(-e * r * A), xi, MU);
    let rpair = DMatrix::from_fn(12, 12, |i, j| pair[(i, j)]);
    // members at -/+ r/2 along the axis from the centre; U_i = U - [r_i]x W, W_i = W
    let mut k = DMatrix::zeros(12, 6);
    for (m, arm) in [-e * r * A / 2.0, e * r * A / 2.0].iter().enumerate() {
        let c = -cross_matrix(arm);
        for p in 0..3 {
            k[(6 * m + p, p)] = 1.0;
            k[(6 * m + 3 + p, 3 + p)] = 1.0;
            for q in 0..3 {
                k[(6 * m + p, 3 + q)] = c[(p, q)];
            }
        }
    }
    let weight = 4.0 / 3.0 * PI * A.powi(3) * (RHO - 1000.0) * G;
    let mut q = DVector::zeros(12);
    for m in 0..2 {
        q[6 * m + 2] = -weight;
        for p in 0..3 {
            q[6 * m + 3 + p] = torque[p];
        }
    }
    let rb = k.transpose() * &rpair * &k;
    rb.cholesky().expect("K^T R K is positive definite").solve(&(k.transpose() * q))
}

pub fn rigid_doublet(_effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("rigid_doublet");
    let cache = ScalarCache::default();
    let rel = |a: &DVector<f64>, b: &DVector<f64>| (a - b).norm() / b.norm();
    let stokes = 2.0 * (RHO - 1000.0) * G * A * A / (9.0 * MU);
    let twist = 1e-16;
    for r in [2.0, 2.05, 2.5, 4.0] {
        for (name, axis, torque) in [
            ("end-on", Vector3::z(), Vector3::zeros()),
            ("tilted 40 deg", Vector3::new(40f64.to_radians().sin(), 0.0, 40f64.to_radians().cos()), Vector3::zeros()),
            ("end-on, twisted across", Vector3::z(), Vector3::new(twist, 0.0, 0.0)),
            ("end-on, twisted about its axis", Vector3::z(), Vector3::new(0.0, 0.0, twist)),
        ] {
            let got = program("rpy+lubrication", r, axis, torque);
            let want = reference(&cache, r, axis, torque);
            rep.checks.push(Check::new(
                format!("r = {r} a, {name}: body velocity against (K^T R2B K)^-1 K^T q, relative"),
                0.0,
                rel(&got, &want),
                1e-7,
                "O(tau/dt) = 1e-8 and round-off",
            ));
        }
        // Stimson & Jeffery's end-on drag factor: F / (2 x 6 pi mu a U) = lambda(r)
        let got = program("rpy+lubrication", r, Vector3::z(), Vector3::zeros());
        let lambda = stokes / -got[2];
        // touching: the program's gap is the roughness, 1e-3 a (lambda changes by 3e-5 between)
        let want = stimson_jeffery(r.max(2.0 + ROUGHNESS));
        rep.checks.push(Check::new(
            format!("r = {r} a, end-on: drag factor against Stimson & Jeffery (1926)"),
            want,
            lambda,
            1e-4 * want,
            "the pair series' error near contact, 5e-5 (docs/methods.md)",
        ));
    }
    // negative case: RPY alone misses the near field of the touching doublet
    let got = program("rpy", 2.0, Vector3::z(), Vector3::zeros());
    let lambda = stokes / -got[2];
    let sj = stimson_jeffery(2.0 + ROUGHNESS);
    rep.notes.push(format!("touching end-on with rpy: drag factor {lambda:.5} against {sj:.5}"));
    rep.checks.push(Check::new(
        "negative case: rpy's touching end-on drag factor off Stimson & Jeffery by more than 3 % (1 = yes)",
        1.0,
        f64::from(u8::from((lambda / sj - 1.0).abs() > 0.03)),
        0.0,
        "RPY is about 4.6 % off for a touching doublet (docs/physics.md §9)",
    ));
    rep
}
