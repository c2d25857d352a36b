//! Each scheme's update for one free-draining sphere at kT = 0, against the closed form of its defining
//! equation (docs/physics.md §5.1-5.4): the schemes differ only here, so this pins what each one is.

use super::{Noise, Scheme};
use crate::flow::Uniform;
use crate::hydro::{Hydrodynamics, Model};
use crate::system::{Fluid, Particle, System};
use nalgebra::Vector3;
use std::f64::consts::PI;

const MU: f64 = 1e-3;
const A: f64 = 1e-6;

/// One sphere of radius `A` and density 2500 at the origin in a uniform flow `flow`, with the hydrodynamics
/// and the scheme set up as [`crate::simulation::Simulation::new`] does.
fn sphere(scheme: Scheme, flow: Vector3<f64>) -> (System, Hydrodynamics, Box<dyn super::Integrator>) {
    let fluid = Fluid { viscosity: MU, density: 1000.0, temperature: 0.0 };
    let mut system = System::at_rest(fluid, vec![Particle::sphere(A, 2500.0)], vec![Vector3::zeros()]);
    system.flow = std::sync::Arc::new(Uniform { velocity: flow });
    let mut integrator = scheme.build();
    let mut hydro =
        Hydrodynamics::new(Model::FreeDraining, &system, integrator.solves_with_resistance(), Default::default());
    integrator.setup(&system, &mut hydro);
    hydro.update(&system).expect("free-draining");
    (system, hydro, integrator)
}

/// One step `h` of `scheme` from velocity `u0` under force `F` and torque `T` in a uniform flow `v`:
/// the new translational and angular velocity and the displacement.
fn one_step(scheme: Scheme, h: f64, u0: [f64; 6], qp: [f64; 6], flow: [f64; 3]) -> ([f64; 6], Vector3<f64>) {
    let (mut system, mut hydro, mut integrator) = sphere(scheme, Vector3::from(flow));
    system.state.velocity.copy_from_slice(&u0);
    let u_inf = [flow[0], flow[1], flow[2], 0.0, 0.0, 0.0];
    integrator.integrate(&mut system, &mut hydro, &qp, &u_inf, h, &mut Noise::new(1)).expect("step");
    let mut u = [0.0; 6];
    u.copy_from_slice(&system.state.velocity);
    (u, system.state.positions[0])
}

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-12 * b.abs().max(1e-30), "{what}: {a:e}, expected {b:e}");
}

#[test]
fn each_scheme_is_its_defining_update() {
    let m = 2500.0 * 4.0 / 3.0 * PI * A.powi(3);
    let (zeta, j, zeta_r) = (6.0 * PI * MU * A, 0.4 * m * A * A, 8.0 * PI * MU * A.powi(3));
    let tau = m / zeta;
    // inside the explicit scheme's stable range: the spin relaxes 10/3 times faster than the velocity
    let h = 0.5 * tau;
    let (u0, w0, f, t, v) = (2e-6, -3.0, 4e-12, 1e-22, 5e-7);
    let (ur, vr) = (u0 - v, f / zeta); // relative velocity and its terminal value
    for scheme in Scheme::ALL {
        let (u, x) = one_step(scheme, h, [u0, 0.0, 0.0, 0.0, 0.0, w0], [f, 0.0, 0.0, 0.0, 0.0, t], [v, 0.0, 0.0]);
        // translational velocity, angular velocity, displacement
        let (ue, we, xe) = match scheme {
            Scheme::Explicit => {
                let u1 = u0 + h / m * (f - zeta * ur);
                (u1, w0 + h / j * (t - zeta_r * w0), u1 * h)
            }
            Scheme::DragImplicit => {
                let u1 = v + (m * ur + h * f) / (m + h * zeta);
                (u1, (j * w0 + h * t) / (j + h * zeta_r), u1 * h)
            }
            Scheme::Exponential => {
                let (e, er) = ((-h / tau).exp(), (-h * zeta_r / j).exp());
                let u1 = v + vr + (ur - vr) * e;
                let wt = t / zeta_r;
                (u1, wt + (w0 - wt) * er, (v + vr) * h + (ur - vr) * tau * (1.0 - e))
            }
            Scheme::Overdamped => (v + vr, t / zeta_r, (v + vr) * h),
        };
        close(u[0], ue, &format!("{scheme}: velocity"));
        close(u[5], we, &format!("{scheme}: angular velocity"));
        close(x.x, xe, &format!("{scheme}: displacement"));
        assert_eq!((u[1], u[2], x.y, x.z), (0.0, 0.0, 0.0, 0.0), "{scheme}: no motion across the force");
    }
}

/// Beyond its bound `h lambda_max(M_m^-1 R) = 2` the explicit scheme is refused; the others take any step.
/// For a sphere `lambda_max` is the spin's rate `zeta_r / J = (10/3) / tau`.
#[test]
fn explicit_refuses_steps_beyond_its_bound() {
    let tau = 2500.0 * 4.0 / 3.0 * PI * A.powi(3) / (6.0 * PI * MU * A);
    for (scheme, ok) in [
        (Scheme::Explicit, false),
        (Scheme::DragImplicit, true),
        (Scheme::Exponential, true),
        (Scheme::Overdamped, true),
    ] {
        let (mut system, mut hydro, mut integrator) = sphere(scheme, Vector3::zeros());
        let r = integrator.integrate(&mut system, &mut hydro, &[0.0; 6], &[0.0; 6], 0.7 * tau, &mut Noise::new(1));
        assert_eq!(r.is_ok(), ok, "{scheme} at dt = 0.7 tau: {r:?}");
        if let Err(super::SchemeError::Unstable { value, limit, .. }) = r {
            close(value, 0.7 * 10.0 / 3.0, "dt lambda_max");
            assert_eq!(limit, 2.0);
        }
    }
}
