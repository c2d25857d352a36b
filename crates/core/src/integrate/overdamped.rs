//! Overdamped Brownian / Stokesian dynamics, docs/physics.md §5.4-5.5 (Ermak & McCammon 1978).

use super::drift::{self, RandomFiniteDifference};
use super::{displace_dofs, DriftMethod, Integrator, Noise, Range, Scheme, SchemeError};
use crate::hydro::Hydrodynamics;
use crate::system::System;

/// `x' = x + (u_inf + M Q_p) dt + kT div(M) dt + sqrt(2 kT dt) M^1/2 xi`, with `M = R^-1` applied by the
/// Cholesky factor of `R`, and `M^1/2 xi` as `L^-T xi` (covariance `M`, §4). The drift `kT div M` is zero
/// for free-draining and RPY in unbounded fluid and is skipped there; with near-field hydrodynamics it is
/// computed by random finite differences ([`RandomFiniteDifference`]).
/// The state's velocity is set to the step's mean velocity `dx / dt`.
///
/// Properties: valid only for `dt >> tau`: inertia is absent, so the ballistic regime `MSD ~ (kT/m) t^2`
/// at `t < tau` is missed; long-time diffusion and drift are right; stable for any `dt` at fixed `R`.
#[derive(Default)]
pub struct Overdamped {
    buf: [Vec<f64>; 3],
    /// 6N scratch for spreading the displacement to the spheres (fixed spheres only).
    sphere: Vec<f64>,
    rfd: Option<RandomFiniteDifference>,
    no_drift: bool,
}

impl Integrator for Overdamped {
    fn scheme(&self) -> Scheme {
        Scheme::Overdamped
    }

    fn range(&self) -> Range {
        Range { stable_below: None, valid_above: Some(10.0) }
    }

    fn solves_with_resistance(&self) -> bool {
        true
    }

    fn drift_method(&self) -> Option<DriftMethod> {
        Some(DriftMethod {
            description: "random finite differences: two more updates per step",
            copies: 1,
            copies_factor_r: true,
        })
    }

    fn set_drift_correction(&mut self, on: bool) {
        self.no_drift = !on;
    }

    /// With the drift: a fresh `kT div M` next to a mobility held over contact sub-steps is unbalanced
    /// (the stationary density then follows the held diffusion, not Boltzmann).
    fn fresh_hydrodynamics(&self) -> bool {
        self.rfd.is_some()
    }

    fn setup(&mut self, system: &System, hydro: &mut Hydrodynamics) {
        let n = system.kinematics.dofs();
        self.buf = std::array::from_fn(|_| vec![0.0; n]);
        self.rfd = drift::build(!self.no_drift, system, hydro, || RandomFiniteDifference::new(system, hydro));
    }

    fn integrate(
        &mut self,
        system: &mut System,
        hydro: &mut Hydrodynamics,
        qp: &[f64],
        u_inf: &[f64],
        h: f64,
        noise: &mut Noise,
    ) -> Result<(), SchemeError> {
        let n = qp.len();
        let [dx, xi, w] = &mut self.buf;
        dx.copy_from_slice(qp);
        hydro.solve_resistance(dx);
        for k in 0..n {
            dx[k] = (dx[k] + u_inf[k]) * h;
        }
        let kt = system.fluid.kt();
        if kt > 0.0 {
            // the matrix-free near field takes 12 more normals per pair
            xi.resize(hydro.noise_len(), 0.0);
            noise.fill_normal(xi);
            hydro.noise_displacement(xi);
            let s = (2.0 * kt * h).sqrt();
            for k in 0..n {
                dx[k] += s * xi[k];
            }
            if let Some(rfd) = &mut self.rfd {
                rfd.drift(system, noise, w)?;
                for k in 0..n {
                    dx[k] += w[k] * h;
                }
            }
        }
        // the step's mean velocity dx / h, then the displacement itself
        for k in 0..n {
            xi[k] = dx[k] / h;
        }
        system.kinematics.clone().spread(&xi[..n], &mut system.state.velocity);
        displace_dofs(system, dx, &mut self.sphere);
        Ok(())
    }
}
