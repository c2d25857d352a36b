//! Time integration schemes for the DHD equation (docs/physics.md §1, §5). One struct per scheme behind the
//! [`Integrator`] trait; forces and hydrodynamics arrive already evaluated at the start of the step.

mod drag_implicit;
pub mod drift;
mod explicit;
mod exponential;
mod overdamped;
#[cfg(test)]
mod tests;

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

/// The time-integration schemes a scene can name (`integrator.scheme`): the one place their names live.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Scheme {
    DragImplicit,
    Explicit,
    Exponential,
    Overdamped,
}

impl Scheme {
    pub const ALL: [Scheme; 4] = [Scheme::DragImplicit, Scheme::Explicit, Scheme::Exponential, Scheme::Overdamped];

    /// The name used in scenes and reports.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::DragImplicit => "drag-implicit",
            Scheme::Explicit => "explicit",
            Scheme::Exponential => "exponential",
            Scheme::Overdamped => "overdamped",
        }
    }

    pub fn parse(name: &str) -> Option<Scheme> {
        Scheme::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The names, for error messages.
    pub fn names() -> String {
        Scheme::ALL.map(Scheme::name).join(", ")
    }

    /// A fresh integrator of this scheme.
    pub fn build(self) -> Box<dyn Integrator> {
        match self {
            Scheme::DragImplicit => Box::new(DragImplicit::default()),
            Scheme::Explicit => Box::new(Explicit::default()),
            Scheme::Exponential => Box::new(Exponential::default()),
            Scheme::Overdamped => Box::new(Overdamped::default()),
        }
    }
}

impl std::fmt::Display for Scheme {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl serde::Serialize for Scheme {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// Where a scheme works, in `dt / tau_min` ([`crate::hydro::stokes::tau_min`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Range {
    /// Unstable beyond this `dt / tau_min` (the step is refused).
    pub stable_below: Option<f64>,
    /// Below this `dt / tau_min` the scheme's physics is wrong (inertia missed).
    pub valid_above: Option<f64>,
}

/// How a scheme keeps `kT div M` when it steps over `tau` with a configuration-dependent mobility
/// ([`drift`]), and what that costs in hydrodynamic copies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriftMethod {
    /// What the scheme does, for `dhd check`.
    pub description: &'static str,
    /// Second sets of hydrodynamic buffers it keeps (at displaced configurations).
    pub copies: usize,
    /// Whether those copies factor `R` (random finite differences solve with it; the midpoint does not).
    pub copies_factor_r: bool,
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

impl std::fmt::Display for SchemeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SchemeError::NotPositiveDefinite(e) => write!(
                f,
                "{e}; check for overlapping or coincident particles near particle {}, or a NaN in the scene",
                e.particle()
            ),
            SchemeError::Unstable { scheme, quantity, value, limit, advice } => write!(
                f,
                "scheme `{scheme}` is unstable here: {quantity} = {value:.4} exceeds its bound {limit}; {advice}"
            ),
            SchemeError::Other(m) => write!(f, "{m}"),
        }
    }
}

impl From<NotPositiveDefinite> for SchemeError {
    fn from(e: NotPositiveDefinite) -> Self {
        SchemeError::NotPositiveDefinite(e)
    }
}

/// One time-integration scheme for `M_m du = [Q_p - R (u - u_inf)] dt + B dW` (§1).
pub trait Integrator: Send + Sync {
    fn scheme(&self) -> Scheme;
    fn name(&self) -> &'static str {
        self.scheme().name()
    }
    /// Where the scheme is stable and valid, in `dt / tau_min`.
    fn range(&self) -> Range {
        Range::default()
    }
    /// How the scheme keeps `kT div M` when the system needs it; `None` if it needs no correction
    /// (`explicit` resolves `tau`, so the drift emerges from the inertial dynamics).
    fn drift_method(&self) -> Option<DriftMethod> {
        None
    }
    /// Whether the scheme solves with `R` (so `R` is factored even without noise).
    fn solves_with_resistance(&self) -> bool {
        false
    }
    /// Dense `n x n` matrices the scheme keeps of its own (beyond the hydrodynamics and drift copies).
    fn own_matrices(&self) -> usize {
        0
    }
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
    /// with `hydro` already updated, `qp` the non-hydrodynamic forces and torques and `u_inf` the
    /// background flow ([`crate::flow::fill`]) at the start. Schemes step the velocity relative to the flow,
    /// `u - u_inf`, and skip every flow term when `system.flow` is zero.
    fn integrate(
        &mut self,
        system: &mut System,
        hydro: &mut Hydrodynamics,
        qp: &[f64],
        u_inf: &[f64],
        dt: f64,
        noise: &mut Noise,
    ) -> Result<(), SchemeError>;
}

/// Sets the sphere velocities from the generalised velocities `u` (`K u`; fixed spheres at rest) and
/// advances the configuration by `dt` with them ([`advance_configuration`]).
pub fn set_velocity_and_advance(system: &mut System, u: &[f64], dt: f64) {
    if system.kinematics.has_bodies() {
        return std::sync::Arc::make_mut(&mut system.kinematics).advance(&mut system.state, u, dt);
    }
    system.kinematics.clone().spread(u, &mut system.state.velocity);
    advance_configuration(system, dt);
}

/// Moves the configuration by the generalised displacement `d` ([`displace`] of `K d`); `sphere` is a
/// caller-owned 6N buffer, unused when every sphere is free.
pub fn displace_dofs(system: &mut System, d: &[f64], sphere: &mut Vec<f64>) {
    if system.kinematics.has_bodies() {
        return std::sync::Arc::make_mut(&mut system.kinematics).displace(&mut system.state, d);
    }
    let kin = system.kinematics.clone();
    if kin.is_identity() {
        displace(system, d);
    } else {
        sphere.resize(6 * system.len(), 0.0);
        kin.spread(d, sphere);
        displace(system, sphere);
    }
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
