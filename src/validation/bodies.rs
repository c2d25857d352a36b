//! `rigid_bodies` (docs/physics.md §9), through the whole program (scene, kinematics, hydrodynamics, step):
//! - a rigid doublet against the exact two-sphere resistance projected on the rigid motions, `K^T R2B K`,
//!   with `K` written out here, and against Stimson & Jeffery (1926) for the end-on fall. One step from rest
//!   with `dt = 1e8 tau` gives the overdamped velocities `V = (K^T R K)^-1 K^T q` to `O(tau / dt)`; with two
//!   spheres `rpy+lubrication` is the exact pair (docs/methods.md);
//! - a free asymmetric body in vacuum (`model = "none"`): its angular momentum is kept to round-off while
//!   it tumbles, its kinetic energy to the rotation step's second-order error;
//! - Brownian rigid bodies: equipartition of the body's translational and rotational kinetic energy, each
//!   `3 kT / 2` with its full inertia tensor (the noise `K^T B dW` has covariance `2 kT K^T R K`); and a
//!   touching Brownian doublet's translational and rotational diffusion against `kT (K^T R2B K)^-1`;
//! - the drift of a body tracked away from its centre of mobility (`body_drift`).

use super::nearfield::stimson_jeffery;
use super::{Check, Effort, Report};
use crate::hydro::lubrication::{exact_pair, ScalarCache};
use crate::hydro::rpy::cross_matrix;
use crate::problems::stats::mean_se;
use crate::scene::Scene;
use crate::system::K_B;
use nalgebra::{DMatrix, DVector, Vector3};
use std::f64::consts::PI;
use std::path::Path;

pub(super) const A: f64 = 1e-5;
pub(super) const MU: f64 = 1e-3;
pub(super) const RHO: f64 = 2500.0;
pub(super) const G: f64 = 9.81;
pub(super) const ROUGHNESS: f64 = 1e-3;

/// The body velocity `(U_b, W_b)` of a settling rigid doublet with centre distance `r` (radii) along
/// `axis`, with torque `torque` (N m) on each member, after one long step: the mean of its members'
/// velocities and their common angular velocity (the step has turned the body, so the members' own
/// velocities are those of its new orientation).
fn program(model: &str, r: f64, axis: Vector3<f64>, torque: Vector3<f64>) -> DVector<f64> {
    let s = doublet_step(model, "rigid", [A, A], axis.normalize() * r * A, torque);
    let (u, w) = ((s.translational(0) + s.translational(1)) / 2.0, s.angular(0));
    DVector::from_column_slice(&[u.x, u.y, u.z, w.x, w.y, w.z])
}

/// The state after one drag-implicit step of `1e8 tau` from rest (the overdamped velocities to
/// `O(tau / dt)`) of a doublet body with `joint` of spheres of `radii` (density `RHO`, settling), the
/// second at `offset` from the first, with torque `torque` (N m) on each member.
pub(super) fn doublet_step(
    model: &str,
    joint: &str,
    radii: [f64; 2],
    offset: Vector3<f64>,
    torque: Vector3<f64>,
) -> crate::system::State {
    let tau = 2.0 * RHO * radii[0] * radii[0] / (9.0 * MU);
    let member = |x: Vector3<f64>, a: f64| {
        format!(
            "[[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {a:e}\ndensity = {RHO}\nbody = \"doublet\"\n\
             torque = [{:e}, {:e}, {:e}]\n",
            x.x, x.y, x.z, torque.x, torque.y, torque.z
        )
    };
    let text = format!(
        "[fluid]\nviscosity = {MU:e}\ndensity = 1000.0\n[gravity]\nacceleration = [0.0, 0.0, -{G}]\n\
         [hydrodynamics]\nmodel = \"{model}\"\nroughness = {ROUGHNESS:e}\n[integrator]\nscheme = \"drag-implicit\"\n\
         dt = {:e}\nsteps = 1\n[bodies.doublet]\njoint = \"{joint}\"\n{}{}",
        1e8 * tau,
        member(Vector3::zeros(), radii[0]),
        member(offset, radii[1])
    );
    let mut sim = Scene::parse(&text, "validation/doublet", &[]).expect("doublet scene").simulation();
    sim.step().expect("doublet step");
    sim.system.state
}

/// `(K^T R K)^-1 K^T q` with the exact pair resistance at the program's regularised gap.
fn reference(cache: &ScalarCache, r: f64, axis: Vector3<f64>, torque: Vector3<f64>) -> DVector<f64> {
    let (k, rpair) = projection(cache, A, r, axis);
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

/// `K` (12 x 6, lab-frame angular velocity) of a doublet of spheres of radius `a` at centre distance `r`
/// (radii) along `axis`, and the exact pair resistance at the program's regularised gap.
fn projection(cache: &ScalarCache, a: f64, r: f64, axis: Vector3<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
    let e = axis.normalize();
    let xi = (r - 2.0).max(ROUGHNESS);
    let pair = exact_pair(cache, a, a, &(-e * r * a), xi, MU);
    let rpair = DMatrix::from_fn(12, 12, |i, j| pair[(i, j)]);
    // members at -/+ r/2 along the axis from the centre; U_i = U - [r_i]x W, W_i = W
    let mut k = DMatrix::zeros(12, 6);
    for (m, arm) in [-e * r * a / 2.0, e * r * a / 2.0].iter().enumerate() {
        let c = -cross_matrix(arm);
        for p in 0..3 {
            k[(6 * m + p, p)] = 1.0;
            k[(6 * m + 3 + p, 3 + p)] = 1.0;
            for q in 0..3 {
                k[(6 * m + p, 3 + q)] = c[(p, q)];
            }
        }
    }
    (k, rpair)
}

/// A touching Brownian doublet (1 um spheres, `rpy+lubrication`, overdamped with its drift correction,
/// `dt = 0.005 / D_r`): the mean-square displacement of its centre and the correlation of its axis at a lag
/// of `1 / (2 D_r)`, against `D = kT (K^T R2B K)^-1` (translation: `tr D_t / 3`; rotation: `D_r` across the
/// axis, `<e(t) . e(0)> = exp(-2 D_r t)`). Standard errors from the spread of independent runs, each
/// averaged over every time origin.
fn diffusion(effort: Effort, rep: &mut Report) {
    let (a, temperature) = (1e-6, 300.0);
    let kt = K_B * temperature;
    let (k, rpair) = projection(&ScalarCache::default(), a, 2.0, Vector3::z());
    let d = (k.transpose() * &rpair * &k).try_inverse().expect("K^T R K is invertible") * kt;
    let dt_trans = (d[(0, 0)] + d[(1, 1)] + d[(2, 2)]) / 3.0;
    let d_rot = d[(3, 3)];
    let dt = 0.005 / d_rot;
    let lag = 100usize; // 1 / (2 D_r)
    let (runs, steps) = if effort == Effort::Quick { (6, 3000) } else { (24, 8000) };
    let (mut trans, mut corr) = (Vec::new(), Vec::new());
    for run in 0..runs {
        let text = format!(
            "[fluid]\nviscosity = {MU:e}\ndensity = 1000.0\ntemperature = {temperature}\n[hydrodynamics]\n\
             model = \"rpy+lubrication\"\nroughness = {ROUGHNESS:e}\n[integrator]\nscheme = \"overdamped\"\ndt = {dt:e}\n\
             steps = {steps}\nseed = {}\n[bodies.doublet]\njoint = \"rigid\"\n\
             [[particles]]\nposition = [0.0, 0.0, 0.0]\nradius = {a:e}\ndensity = 1050.0\nbody = \"doublet\"\n\
             [[particles]]\nposition = [0.0, 0.0, {:e}]\nradius = {a:e}\ndensity = 1050.0\nbody = \"doublet\"\n",
            run + 1,
            2.0 * a
        );
        let mut sim = Scene::parse(&text, "validation/brownian_doublet", &[]).expect("doublet scene").simulation();
        let mut path = Vec::with_capacity(steps + 1);
        let frame = |s: &crate::simulation::Simulation| {
            let x = &s.system.state.positions;
            ((x[0] + x[1]) / 2.0, (x[1] - x[0]).normalize())
        };
        path.push(frame(&sim));
        for _ in 0..steps {
            sim.step().expect("brownian doublet step");
            path.push(frame(&sim));
        }
        let origins = path.len() - lag;
        let msd: f64 = (0..origins).map(|t| (path[t + lag].0 - path[t].0).norm_squared()).sum::<f64>() / origins as f64;
        trans.push(msd / (6.0 * lag as f64 * dt) / dt_trans);
        corr.push((0..origins).map(|t| path[t + lag].1.dot(&path[t].1)).sum::<f64>() / origins as f64);
    }
    let (mt, st) = mean_se(&trans);
    rep.checks.push(Check::new(
        format!("Brownian touching doublet: translational diffusion / (kT tr (K^T R2B K)^-1_tt / 3) ({runs} runs x {steps} steps)"),
        1.0,
        mt,
        3.5 * st,
        format!("3.5 SE (SE {st:.1e})"),
    ));
    let want = (-2.0 * d_rot * lag as f64 * dt).exp();
    let (mc, sc) = mean_se(&corr);
    rep.checks.push(Check::new(
        format!("Brownian touching doublet: axis correlation at 1 / (2 D_r) against exp(-1), D_r = {d_rot:.4e} /s from K^T R2B K"),
        want,
        mc,
        3.5 * sc / want,
        format!("3.5 SE (SE {sc:.1e})"),
    ));
}

pub fn rigid_bodies(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("rigid_bodies");
    doublet(&mut rep);
    free_body(&mut rep);
    equipartition(effort, &mut rep, "rigid");
    diffusion(effort, &mut rep);
    super::body_drift::centre_of_mobility(effort, &mut rep);
    own_friction(effort, &mut rep);
    rep
}

/// A rigid body of equal 1 um spheres (`clusters`' radius) at `positions`, settling along `axis` under
/// `model` with its own friction from `friction` (`"model"` or `"converged"`), stepped drag-implicitly with
/// `dt = 1e8 tau` (one step from rest gives the overdamped velocity to `O(tau / dt)`), `kT = 0`.
pub(crate) fn settling_cluster(
    model: &str,
    friction: &str,
    positions: &[Vector3<f64>],
    axis: usize,
) -> crate::simulation::Simulation {
    let a = 1e-6;
    let tau = 2.0 * RHO * a * a / (9.0 * MU);
    let mut gravity = [0.0; 3];
    gravity[axis] = -G;
    let mut text = format!(
        "[fluid]\nviscosity = {MU:e}\ndensity = 1000.0\n[gravity]\nacceleration = [{:e}, {:e}, {:e}]\n\
         [hydrodynamics]\nmodel = \"{model}\"\n[integrator]\nscheme = \"drag-implicit\"\ndt = {:e}\nsteps = 1\n\
         [bodies.c]\njoint = \"rigid\"\nfriction = \"{friction}\"\n",
        gravity[0],
        gravity[1],
        gravity[2],
        1e8 * tau
    );
    for x in positions {
        text.push_str(&format!(
            "[[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {a:e}\ndensity = {RHO}\nbody = \"c\"\n",
            x.x, x.y, x.z
        ));
    }
    Scene::parse(&text, "validation/own_friction", &[]).expect("cluster scene").simulation()
}

/// The drag per sphere (units of `6 pi mu a U`) of a [`settling_cluster`] after its step: its weight over
/// its settling speed (the clusters are symmetric: no translation-rotation coupling).
pub(crate) fn drag_per_sphere(sim: &crate::simulation::Simulation, axis: usize) -> f64 {
    let a: f64 = 1e-6;
    let (_, body) = sim.system.kinematics.bodies().next().expect("one body");
    let u = body.velocity(&sim.system.state).0[axis];
    let weight = 4.0 / 3.0 * PI * a.powi(3) * (RHO - 1000.0) * G;
    weight / (6.0 * PI * MU * a * -u)
}

/// [`drag_per_sphere`] of a [`settling_cluster`] after one step.
fn body_drag(model: &str, friction: &str, positions: &[Vector3<f64>], axis: usize) -> f64 {
    let mut sim = settling_cluster(model, friction, positions, axis);
    sim.step().expect("cluster step");
    drag_per_sphere(&sim, axis)
}

/// Rigid touching clusters with `friction = "converged"`: the drag per sphere of `rpy+lubrication` and
/// `stokesian` bodies against the bare shells extrapolated to an infinitely fine shell (the `clusters`
/// case's reference), and the table of every model with and without it.
fn own_friction(effort: Effort, rep: &mut Report) {
    use super::clusters::{chain, shells, tetrahedron, triangle};
    let mut cases = vec![("chain of 3", chain(3), 0, "along"), ("chain of 3", chain(3), 1, "across")];
    if effort == Effort::Full {
        for n in [5, 10] {
            cases.push((if n == 5 { "chain of 5" } else { "chain of 10" }, chain(n), 0, "along"));
            cases.push((if n == 5 { "chain of 5" } else { "chain of 10" }, chain(n), 1, "across"));
        }
        cases.push(("triangle", triangle(), 0, "in plane"));
        cases.push(("tetrahedron", tetrahedron(), 0, "along x"));
    }
    let mut table = vec![
        "| cluster | direction | rpy+lubrication | with converged own friction | stokesian | with converged own friction | extrapolated shells |".to_string(),
        "|---|---|---|---|---|---|---|".to_string(),
    ];
    for (name, x, axis, direction) in cases {
        let reference = shells(&x, axis)[2];
        let mut row = format!("| {name} | {direction} |");
        for model in ["rpy+lubrication", "stokesian"] {
            let plain = body_drag(model, "model", &x, axis);
            let converged = body_drag(model, "converged", &x, axis);
            row.push_str(&format!(
                " {:+.2} % | {:+.3} % |",
                100.0 * (plain / reference - 1.0),
                100.0 * (converged / reference - 1.0)
            ));
            rep.checks.push(Check::new(
                format!("rigid {name} {direction}, {model} with a converged own friction: drag per sphere against the extrapolated shells"),
                reference,
                converged,
                5e-3,
                "multiblob's target of 0.5 % (issue #13); 162 blobs per sphere",
            ));
        }
        row.push_str(&format!(" {reference:.5} |"));
        table.push(row);
    }
    rep.notes.push(format!(
        "rigid touching clusters, drag per sphere (error against the bare shells extrapolated from 42 and 162 blobs):\n\n{}",
        table.join("\n")
    ));
}

fn doublet(rep: &mut Report) {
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
}

/// Three unequal spheres, one body, spinning in vacuum off its principal axes: `L = J W` after
/// `steps` steps of `dt` over 2 s, relative to the start, and the largest relative change of `W . J W / 2`
/// along the way (the change at one instant oscillates through zero).
fn tumble(steps: u64) -> (f64, f64) {
    let dt = 2.0 / steps as f64;
    let text = format!(
        "[hydrodynamics]\nmodel = \"none\"\n[integrator]\nscheme = \"explicit\"\ndt = {dt:e}\nsteps = {steps}\n\
         [output]\nevery = {steps}\n[bodies.top]\nangular_velocity = [3.0, -1.0, 2.0]\nvelocity = [1e-3, 0.0, 0.0]\n\
         [[particles]]\nposition = [0.0, 0.0, 0.0]\nradius = 1e-3\ndensity = 2500.0\nbody = \"top\"\n\
         [[particles]]\nposition = [2.5e-3, 0.0, 0.0]\nradius = 1.5e-3\ndensity = 2500.0\nbody = \"top\"\n\
         [[particles]]\nposition = [0.3e-3, 1.8e-3, 0.7e-3]\nradius = 0.8e-3\ndensity = 2500.0\nbody = \"top\"\n"
    );
    let mut sim = Scene::parse(&text, "validation/free_body", &[]).expect("free body scene").simulation();
    let momentum = |sim: &crate::simulation::Simulation| {
        let (_, body) = sim.system.kinematics.bodies().next().expect("one body");
        let w = sim.system.state.angular(body.members[0]);
        let l = body.inertia() * w;
        (l, 0.5 * w.dot(&l))
    };
    let (l0, e0) = momentum(&sim);
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        sim.step().expect("free body step");
        worst = worst.max((momentum(&sim).1 - e0).abs() / e0);
    }
    ((momentum(&sim).0 - l0).norm() / l0.norm(), worst)
}

fn free_body(rep: &mut Report) {
    let (l1, e1) = tumble(2000);
    let (l2, e2) = tumble(4000);
    rep.notes.push(format!(
        "free body in vacuum over 2 s (about 1 turn per second): |L - L0| / |L0| = {l1:.1e}, {l2:.1e}; kinetic energy \
         change at most {e1:.2e}, {e2:.2e} at 2000 and 4000 steps"
    ));
    rep.checks.push(Check::new(
        "free asymmetric body in vacuum: angular momentum kept, |L - L0| / |L0| after 4000 steps",
        0.0,
        l2,
        4000.0 * 8.0 * f64::EPSILON,
        "round-off, 8 eps per step: L is held exactly while the body turns (docs/physics.md §9)",
    ));
    rep.checks.push(Check::new(
        "free asymmetric body: largest kinetic energy error at dt / 2 over that at dt",
        0.25,
        e2 / e1,
        0.02,
        "the explicit midpoint on the rotation group is second order (measured 0.247, 0.248, 0.249, 0.2498 from 500 to 8000 steps)",
    ));
}

/// Sixteen Brownian trimers of unequal spheres held by `joint` (free-draining: the bodies are independent,
/// each with the friction `K^T R K` of its members' Stokes drags), exponential scheme (exact for a constant
/// friction) at dt = tau / 10: body kinetic energies against `3 kT / 2` (and, for a distance joint, the
/// members' spins each), standard errors from the spread of block averages (ten per body).
pub(super) fn equipartition(effort: Effort, rep: &mut Report, joint: &str) {
    let a = 1e-6;
    let bodies = 16;
    let steps: u64 = if effort == Effort::Quick { 4000 } else { 40000 };
    let mut text = format!(
        "[fluid]\nviscosity = {MU:e}\ndensity = 1000.0\ntemperature = 300.0\n[hydrodynamics]\nmodel = \"free-draining\"\n\
         [integrator]\nscheme = \"exponential\"\ndt = 2e-8\nsteps = {steps}\nseed = 5\n[output]\nevery = {steps}\n"
    );
    for b in 0..bodies {
        let x = Vector3::new((b % 4) as f64, (b / 4) as f64, 0.0) * 20.0 * a;
        text.push_str(&format!("[bodies.b{b:02}]\njoint = \"{joint}\"\n"));
        for (d, r) in [(Vector3::zeros(), 1.0), (Vector3::new(2.6, 0.0, 0.0), 1.5), (Vector3::new(0.2, 2.1, 0.4), 0.8)]
        {
            let p = x + d * a;
            text.push_str(&format!(
                "[[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {:e}\ndensity = 1050.0\nbody = \"b{b:02}\"\n",
                p.x,
                p.y,
                p.z,
                r * a
            ));
        }
    }
    let mut sim = Scene::parse(&text, "validation/brownian_bodies", &[]).expect("brownian bodies").simulation();
    let kt = K_B * 300.0;
    // per body and per block of a tenth of the sampled steps (each 36 or 360 tau, far longer than the
    // energies' correlation times): 160 nearly independent averages, whose spread gives a standard error
    // steadier than the 16 bodies' alone
    let (blocks, burn) = (10, steps / 10);
    let per_block = (steps - burn) / blocks;
    let (mut trans, mut rot, mut spin) =
        (vec![0.0; bodies * blocks as usize], vec![0.0; bodies * blocks as usize], vec![0.0; bodies * blocks as usize]);
    for step in 0..steps {
        sim.step().expect("brownian body step");
        if step < burn {
            continue;
        }
        let block = (((step - burn) / per_block).min(blocks - 1) * bodies as u64) as usize;
        let s = &sim.system.state;
        for (k, (_, body)) in sim.system.kinematics.bodies().enumerate() {
            let (u, w) = body.velocity(s);
            trans[block + k] += 0.5 * body.mass() * u.norm_squared() / (1.5 * kt);
            rot[block + k] += 0.5 * w.dot(&(body.inertia() * w)) / (1.5 * kt);
            if body.joint() == crate::body::Joint::Distance {
                let p = &sim.system.particles;
                let e: f64 = body.members.iter().map(|&i| 0.5 * p[i].inertia() * s.angular(i).norm_squared()).sum();
                spin[block + k] += e / (1.5 * kt * body.members.len() as f64);
            }
        }
    }
    let n = per_block as f64;
    let mut parts = vec![("translational", &mut trans), ("rotational", &mut rot)];
    if joint == "distance" {
        parts.push(("member spin (mean of the members')", &mut spin));
    }
    for (name, v) in parts {
        v.iter_mut().for_each(|x| *x /= n);
        let (mean, se) = mean_se(v);
        rep.checks.push(Check::new(
            format!(
                "Brownian {joint} trimers: {name} kinetic energy / (3 kT / 2) ({bodies} bodies x {} steps)",
                steps - burn
            ),
            1.0,
            mean,
            3.5 * se,
            format!("3.5 SE (SE {se:.1e} from {} block averages)", v.len()),
        ));
    }
}
