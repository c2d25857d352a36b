//! Drag-implicit (semi-implicit) Euler, docs/physics.md §5.2.

use super::drift::{self, Midpoint};
use super::{set_velocity_and_advance, DriftMethod, Integrator, Noise, Scheme, SchemeError};
use crate::hydro::Hydrodynamics;
use crate::mass::Mass;
use crate::system::System;

/// `(M_m + dt R) v' = M_m v + dt Q_p + sqrt(2 kT dt) L xi` for the velocity relative to the flow
/// `v = u - u_inf(x)`, `u' = v' + u_inf(x)`, then `x' = x + U' dt` (the same as
/// `(M_m + dt R) u' = M_m u + dt (Q_p + R u_inf) + ...`, without the product `R u_inf`).
///
/// Properties, for a free sphere at fixed `R` (derivations in `validation::ou`):
/// - unconditionally stable: the velocity map `u' = m/(m + dt zeta) u + ...` contracts for every `dt > 0`;
/// - the terminal velocity under a constant force is exact, reached as `1 - (1 + dt/tau)^-n`;
/// - long-time diffusion `D = kT / zeta` is exact for any `dt`;
/// - the kinetic temperature is biased low, `T / (1 + dt / (2 tau))`;
/// - first order in `dt` for deterministic trajectories.
///
/// - with a near-field model and `kT > 0`, `R` is re-evaluated at the predicted midpoint
///   `x + u* dt / 2` and the step retaken with the same noise (Fixman's midpoint, [`drift`]), so that the
///   drift `kT div M` is kept when `dt >> tau` and the equilibrium of a pair under lubrication is the
///   Boltzmann one (validation case `pair_equilibrium`).
///
/// Cost per step: one Cholesky of `M_m + dt R` (dense models), one solve; the midpoint adds a second
/// hydrodynamic update (without the noise factor), a second Cholesky and solve.
#[derive(Default)]
pub struct DragImplicit {
    mass: Mass,
    /// The generalised velocity at the start of the step.
    u: Vec<f64>,
    rhs: Vec<f64>,
    xi: Vec<f64>,
    work: Vec<f64>,
    /// `M_m u + dt (Q_p + R u_inf) + sqrt(2 kT dt) L xi`, kept for the midpoint corrector.
    force: Vec<f64>,
    midpoint: Option<Midpoint>,
    no_drift: bool,
}

impl Integrator for DragImplicit {
    fn scheme(&self) -> Scheme {
        Scheme::DragImplicit
    }

    fn drift_method(&self) -> Option<DriftMethod> {
        Some(DriftMethod {
            description: "Fixman midpoint: one more hydrodynamic update (no noise factor) and Cholesky per step",
            copies: 1,
            copies_factor_r: false,
        })
    }

    fn set_drift_correction(&mut self, on: bool) {
        self.no_drift = !on;
    }

    fn setup(&mut self, system: &System, hydro: &mut Hydrodynamics) {
        let n = system.kinematics.dofs();
        self.mass = Mass::of(system);
        self.u = vec![0.0; n];
        self.rhs = vec![0.0; n];
        self.xi = vec![0.0; n];
        self.work = vec![0.0; n];
        self.midpoint = drift::build(!self.no_drift, system, hydro, || Midpoint::new(system, hydro));
        self.force = if self.midpoint.is_some() { vec![0.0; n] } else { Vec::new() };
    }

    fn integrate(
        &mut self,
        system: &mut System,
        hydro: &mut Hydrodynamics,
        qp: &[f64],
        u_inf: &[f64],
        dt: f64,
        noise: &mut Noise,
    ) -> Result<(), SchemeError> {
        system.kinematics.velocity_of(&system.state, &mut self.u);
        let u = &self.u;
        // a flow, or the far field of other groups of spheres (hydrodynamic blocks)
        let flow = !system.flow.is_zero() || u_inf.iter().any(|v| *v != 0.0);
        for k in 0..u.len() {
            self.rhs[k] = if flow { u[k] - u_inf[k] } else { u[k] };
        }
        self.mass.mul_in_place(&mut self.rhs);
        self.rhs.iter_mut().zip(qp).for_each(|(r, q)| *r += dt * q);
        let kt = system.fluid.kt();
        if kt > 0.0 {
            self.xi.resize(hydro.noise_len(), 0.0);
            noise.fill_normal(&mut self.xi);
            hydro.noise_mul(&self.xi, &mut self.work);
            let s = (2.0 * kt * dt).sqrt();
            for k in 0..u.len() {
                self.rhs[k] += s * self.work[k];
            }
        }
        if let Some(mid) = &mut self.midpoint {
            self.force.copy_from_slice(&self.rhs);
            hydro.solve_shifted(&self.mass, dt, &mut self.rhs)?;
            self.work.copy_from_slice(&self.rhs);
            if flow {
                self.work.iter_mut().zip(u_inf).for_each(|(w, f)| *w += f);
            }
            self.rhs.copy_from_slice(&self.force);
            // relative to the flow at the midpoint; adds it back
            mid.solve(system, &self.work, &self.mass, dt, &mut self.rhs, flow.then_some(u_inf))?;
        } else {
            hydro.solve_shifted(&self.mass, dt, &mut self.rhs)?;
            if flow {
                self.rhs.iter_mut().zip(u_inf).for_each(|(v, f)| *v += f);
            }
        }
        set_velocity_and_advance(system, &self.rhs, dt);
        Ok(())
    }
}
