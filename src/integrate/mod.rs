//! Time integration schemes for the DHD equation (PHYSICS.md §1, §5). One struct per scheme behind the
//! [`Integrator`] trait; forces and hydrodynamics arrive already evaluated at the start of the step.

mod drag_implicit;
pub mod drift;
mod explicit;
mod exponential;
mod overdamped;

pub use drag_implicit::DragImplicit;
pub use explicit::Explicit;
pub use exponential::Exponential;
pub use overdamped::Overdamped;

use crate::hydro::{Hydrodynamics, NotPositiveDefinite};
use crate::system::System;
use nalgebra::{UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Seeded, portable source of Wiener increments: ChaCha8 gives the same stream on every platform and
/// thread count, so a seed fixes the trajectory.
pub struct Noise {
    rng: ChaCha8Rng,
}

impl Noise {
    pub fn new(seed: u64) -> Self {
        Noise { rng: ChaCha8Rng::seed_from_u64(seed) }
    }
    /// Position in the random stream (with the seed, the generator's whole state).
    pub fn position(&self) -> u128 {
        self.rng.get_word_pos()
    }
    /// Moves to a position previously read with [`position`](Self::position).
    pub fn seek(&mut self, pos: u128) {
        self.rng.set_word_pos(pos);
    }
    /// Fills `out` with independent standard normal numbers.
    pub fn fill_normal(&mut self, out: &mut [f64]) {
        for v in out.iter_mut() {
            *v = StandardNormal.sample(&mut self.rng);
        }
    }
}

/// Names accepted by `integrator.scheme`.
pub const SCHEMES: [&str; 4] = ["drag-implicit", "explicit", "exponential", "overdamped"];

/// Builds the scheme named in a scene (names from [`SCHEMES`]).
pub fn by_name(name: &str) -> Option<Box<dyn Integrator>> {
    match name {
        "drag-implicit" => Some(Box::new(DragImplicit::default())),
        "explicit" => Some(Box::new(Explicit::default())),
        "exponential" => Some(Box::new(Exponential::default())),
        "overdamped" => Some(Box::new(Overdamped::default())),
        _ => None,
    }
}

/// Why a scheme could not take a step.
#[derive(Debug, Clone, PartialEq)]
pub enum SchemeError {
    NotPositiveDefinite(NotPositiveDefinite),
    /// The scheme is outside its stable range: `value` (e.g. `dt lambda_max`) exceeds `limit`.
    Unstable {
        scheme: &'static str,
        quantity: &'static str,
        value: f64,
        limit: f64,
        advice: &'static str,
    },
    Other(String),
}

impl From<NotPositiveDefinite> for SchemeError {
    fn from(e: NotPositiveDefinite) -> Self {
        SchemeError::NotPositiveDefinite(e)
    }
}

/// One time-integration scheme for `M_m du = [Q_p - R (u - u_inf)] dt + B dW` (§1).
pub trait Integrator: Send {
    fn name(&self) -> &'static str;
    /// Turns off (`false`) the correction that keeps `kT div M` when `dt >> tau` ([`drift`]); it is on by
    /// default in the schemes that need one (`drag-implicit`, `exponential`, `overdamped`). Call before
    /// [`setup`](Self::setup). Off only to show what the correction does.
    fn set_drift_correction(&mut self, _on: bool) {}
    /// Whether the scheme needs `R` at the current configuration on every sub-step, instead of held over
    /// sub-steps until particles have moved `hydro_refresh` radii (§5.6).
    fn fresh_hydrodynamics(&self) -> bool {
        false
    }
    /// Sizes buffers for `system` and tells `hydro` what it must provide; called once before the first step.
    fn setup(&mut self, system: &System, hydro: &mut Hydrodynamics);
    /// Advances positions, orientations and velocities by `dt` (the simulation keeps step and time),
    /// with `hydro` already updated and `qp` the non-hydrodynamic forces and torques at the start.
    fn integrate(
        &mut self,
        system: &mut System,
        hydro: &mut Hydrodynamics,
        qp: &[f64],
        dt: f64,
        noise: &mut Noise,
    ) -> Result<(), SchemeError>;
}

/// `x' = x + U dt`, `q' = exp(W dt / 2) q` with the new velocities (§1): the orientation update is the
/// exact rotation by `W dt` about the space-fixed axis, so `q` stays a unit quaternion.
pub fn advance_configuration(system: &mut System, dt: f64) {
    let s = &mut system.state;
    for i in 0..s.positions.len() {
        let u = Vector3::from_column_slice(&s.velocity[6 * i..6 * i + 3]);
        let w = Vector3::from_column_slice(&s.velocity[6 * i + 3..6 * i + 6]);
        s.positions[i] += u * dt;
        s.orientations[i] = UnitQuaternion::from_scaled_axis(w * dt) * s.orientations[i];
    }
}

/// Rotates each orientation by the rotation vector `theta` (3 per particle, from the 6N vector's
/// rotational part) and moves positions by the translational part: `x' = x + d`, `q' = exp(theta/2) q`.
pub fn displace(system: &mut System, d: &[f64]) {
    let s = &mut system.state;
    for i in 0..s.positions.len() {
        s.positions[i] += Vector3::from_column_slice(&d[6 * i..6 * i + 3]);
        let th = Vector3::from_column_slice(&d[6 * i + 3..6 * i + 6]);
        s.orientations[i] = UnitQuaternion::from_scaled_axis(th) * s.orientations[i];
    }
}

/// The background velocity as a 6N generalised vector, `u_inf = (U_f, 0, U_f, 0, ...)`.
pub fn background_velocity(system: &System) -> Vec<f64> {
    let mut v = vec![0.0; 6 * system.len()];
    for i in 0..system.len() {
        for k in 0..3 {
            v[6 * i + k] = system.fluid.velocity[k];
        }
    }
    v
}
