//! Explicit Euler-Maruyama on the inertial equation, docs/physics.md §5.1.

use super::{set_velocity_and_advance, Integrator, Noise, Range, Scheme, SchemeError};
use crate::hydro::Hydrodynamics;
use crate::mass::Mass;
use crate::system::System;

/// `u' = u + M_m^-1 [(Q_p - R (u - u_inf)) dt + sqrt(2 kT dt) L xi]`, `x' = x + U' dt`.
///
/// Properties (free sphere, `r = dt / tau`): the velocity map `u' = (1 - r) u + ...` is stable only for
/// `r < 2`, generally `dt lambda_max(M_m^-1 R) < 2`: checked every step, and the step is refused beyond it;
/// kinetic temperature `T / (1 - r/2)` (too hot); long-time diffusion `kT/zeta` exact; first order.
/// Cheapest per step (no factorisation beyond the noise factor), and the scheme that fails.
#[derive(Default)]
pub struct Explicit {
    mass: Mass,
    u: Vec<f64>,
    rel: Vec<f64>,
    xi: Vec<f64>,
    work: Vec<f64>,
    du: Vec<f64>,
}

impl Integrator for Explicit {
    fn scheme(&self) -> Scheme {
        Scheme::Explicit
    }

    fn range(&self) -> Range {
        Range { stable_below: Some(2.0), valid_above: None }
    }

    fn setup(&mut self, system: &System, _hydro: &mut Hydrodynamics) {
        let n = system.kinematics.dofs();
        self.mass = Mass::of(system);
        self.u = vec![0.0; n];
        self.rel = vec![0.0; n];
        self.xi = vec![0.0; n];
        self.work = vec![0.0; n];
        self.du = vec![0.0; n];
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
        let rate = hydro.max_rate(&self.mass);
        if rate * dt > 2.0 {
            return Err(SchemeError::Unstable {
                scheme: Scheme::Explicit.name(),
                quantity: "dt * lambda_max(M_m^-1 R) (about 2 dt / tau_min)",
                value: rate * dt,
                limit: 2.0,
                advice: "reduce integrator.dt below 2 tau_min, or use scheme \"drag-implicit\" or \"exponential\" (stable for any dt)",
            });
        }
        system.kinematics.velocity_of(&system.state, &mut self.u);
        let u = &self.u;
        for k in 0..u.len() {
            self.rel[k] = u[k] - u_inf[k];
        }
        hydro.resistance_mul(&self.rel, &mut self.work);
        for k in 0..u.len() {
            self.du[k] = (qp[k] - self.work[k]) * dt;
        }
        let kt = system.fluid.kt();
        if kt > 0.0 {
            self.xi.resize(hydro.noise_len(), 0.0);
            noise.fill_normal(&mut self.xi);
            hydro.noise_mul(&self.xi, &mut self.work);
            let s = (2.0 * kt * dt).sqrt();
            self.du.iter_mut().zip(&self.work).for_each(|(d, w)| *d += s * w);
        }
        self.mass.solve_in_place(&mut self.du);
        self.u.iter_mut().zip(&self.du).for_each(|(u, du)| *u += du);
        set_velocity_and_advance(system, &self.u, dt);
        Ok(())
    }
}
