//! Stokes's laws for one sphere alone in unbounded fluid (docs/physics.md §2), and the relaxation times
//! they give a sphere with inertia. Every use of the one-sphere drag goes through here.

use crate::system::{Particle, System};
use std::f64::consts::PI;

/// Translational drag coefficient `zeta = 6 pi mu a`, N s/m.
pub fn drag(mu: f64, a: f64) -> f64 {
    6.0 * PI * mu * a
}

/// Rotational drag coefficient `zeta_r = 8 pi mu a^3`, N m s.
pub fn rotational_drag(mu: f64, a: f64) -> f64 {
    8.0 * PI * mu * a.powi(3)
}

/// Translational and rotational relaxation times `(m / zeta, J / zeta_r)`, s. For a uniform sphere the
/// rotational one is `0.3` times the translational one (`J = 2/5 m a^2`).
pub fn relaxation_times(p: &Particle, mu: f64) -> (f64, f64) {
    (p.mass() / drag(mu, p.radius), p.inertia() / rotational_drag(mu, p.radius))
}

/// The shortest translational relaxation time `tau` of any sphere alone, s: the `tau` of `dt / tau` in the
/// schemes' documentation and validation cases. Infinite without fluid.
pub fn tau(system: &System) -> f64 {
    let mu = system.fluid.viscosity;
    system.particles.iter().map(|p| relaxation_times(p, mu).0).fold(f64::INFINITY, f64::min)
}

/// The shortest relaxation time of any sphere alone, translational or rotational, s: `1 / tau_min` is the
/// fastest free-sphere rate, which bounds explicit schemes (`dt < 2 tau_min`). Near-field hydrodynamics
/// is stiffer still (the schemes measure `lambda_max` themselves).
pub fn tau_min(system: &System) -> f64 {
    let mu = system.fluid.viscosity;
    system
        .particles
        .iter()
        .map(|p| {
            let (t, r) = relaxation_times(p, mu);
            t.min(r)
        })
        .fold(f64::INFINITY, f64::min)
}
