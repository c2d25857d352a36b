//! Overdamped Brownian / Stokesian dynamics, PHYSICS.md §5.4-5.5 (Ermak & McCammon 1978).

use super::{background_velocity, displace, Integrator, Noise, SchemeError};
use crate::hydro::Hydrodynamics;
use crate::system::System;

/// `x' = x + (u_inf + M Q_p) dt + kT div(M) dt + sqrt(2 kT dt) M^1/2 xi`, with `M = R^-1` applied by the
/// Cholesky factor of `R`, and `M^1/2 xi` as `L^-T xi` (covariance `M`, §4). The drift `kT div M` is zero
/// for free-draining and RPY in unbounded fluid and is skipped there; with near-field hydrodynamics it is
/// computed by random finite differences (Delong, Balboa Usabiaga & Donev 2014):
/// `kT div M ~ (kT / delta) [M(x + delta W/2) - M(x - delta W/2)] W`, `W ~ N(0, I)`, `delta = 1e-4 a_min`.
/// The state's velocity is set to the step's mean velocity `dx / dt`.
///
/// Properties: valid only for `dt >> tau`: inertia is absent, so the ballistic regime `MSD ~ (kT/m) t^2`
/// at `t < tau` is missed; long-time diffusion and drift are right; stable for any `dt` at fixed `R`.
#[derive(Default)]
pub struct Overdamped {
    u_inf: Vec<f64>,
    buf: [Vec<f64>; 3],
    rfd: Option<(Box<Hydrodynamics>, System)>,
}

impl Integrator for Overdamped {
    fn name(&self) -> &'static str {
        "overdamped"
    }

    fn setup(&mut self, system: &System, hydro: &mut Hydrodynamics) {
        let n = 6 * system.len();
        hydro.require_resistance_factor(system);
        self.u_inf = background_velocity(system);
        self.buf = std::array::from_fn(|_| vec![0.0; n]);
        if hydro.model().near_field() && system.fluid.kt() > 0.0 {
            self.rfd = Some((Box::new(hydro.fresh(system)), system.clone()));
        }
    }

    fn integrate(&mut self, system: &mut System, hydro: &mut Hydrodynamics, qp: &[f64], h: f64, noise: &mut Noise) -> Result<(), SchemeError> {
        let n = qp.len();
        let [dx, xi, w] = &mut self.buf;
        dx.copy_from_slice(qp);
        hydro.solve_resistance(dx);
        for k in 0..n {
            dx[k] = (dx[k] + self.u_inf[k]) * h;
        }
        let kt = system.fluid.kt();
        if kt > 0.0 {
            noise.fill_normal(xi);
            hydro.noise_displacement(xi);
            let s = (2.0 * kt * h).sqrt();
            for k in 0..n {
                dx[k] += s * xi[k];
            }
            if let Some((aux, shifted)) = &mut self.rfd {
                let amin = system.particles.iter().map(|p| p.radius).fold(f64::INFINITY, f64::min);
                let delta = 1e-4 * amin;
                noise.fill_normal(w);
                let mut drift = vec![0.0; n];
                for (sign, scale) in [(1.0, 0.5), (-1.0, -0.5)] {
                    shifted.state.clone_from(&system.state);
                    for i in 0..system.len() {
                        for c in 0..3 {
                            shifted.state.positions[i][c] += scale * delta * w[6 * i + c];
                        }
                    }
                    aux.update(shifted)?;
                    let mut mw = w.clone();
                    aux.solve_resistance(&mut mw);
                    for k in 0..n {
                        drift[k] += sign * mw[k];
                    }
                }
                for k in 0..n {
                    dx[k] += kt / delta * drift[k] * h;
                }
            }
        }
        for k in 0..n {
            system.state.velocity[k] = dx[k] / h;
        }
        displace(system, dx);
        Ok(())
    }
}
