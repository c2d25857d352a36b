//! Background flows `u_inf(x)` (docs/physics.md §1, §10): the undisturbed fluid velocity the particles'
//! drag is measured against. One struct per flow behind the [`Flow`] trait; the simulation evaluates the
//! flow at the current positions on every sub-step ([`fill`]), so a position-dependent flow is never held.
//!
//! At the force-torque level the resistance couples forces and torques to `u - u_inf` and `w - Omega_inf`
//! only: a sphere is carried by the flow and spins with the fluid's angular velocity (half the vorticity),
//! but the rate of strain `E_inf` exerts nothing on it (no stresslet coupling). Strain enters with walls
//! (a one-body term) and the stresslet-level model; [`Flow::strain_rate`] is there for them.

mod collector;
mod shear;
mod uniform;

pub use collector::Collector;
pub use shear::Shear;
pub use uniform::Uniform;

use nalgebra::{Matrix3, Vector3};

/// An undisturbed (ambient) flow of the fluid, a function of position only (steady).
pub trait Flow: Send + Sync + std::fmt::Debug {
    fn name(&self) -> &'static str;
    /// Fluid velocity `u_inf(x)`, m/s.
    fn velocity(&self, x: &Vector3<f64>) -> Vector3<f64>;
    /// Angular velocity of the fluid `Omega_inf(x) = curl u_inf / 2`, rad/s.
    fn angular_velocity(&self, x: &Vector3<f64>) -> Vector3<f64>;
    /// Rate of strain `E_inf(x) = (grad u_inf + grad u_inf^T) / 2`, 1/s (symmetric, traceless).
    fn strain_rate(&self, x: &Vector3<f64>) -> Matrix3<f64>;
    /// Whether the flow is zero everywhere: schemes then skip every flow term (and their arithmetic is
    /// that of a scene without flow, to the bit).
    fn is_zero(&self) -> bool {
        false
    }
}

/// The velocity gradient `G_ij = d u_i / d x_j` of `flow` at `x` by central differences of step `h`: the
/// independent check of a flow's closed-form rotation and strain (second-order accurate).
pub fn central_gradient(flow: &dyn Flow, x: &Vector3<f64>, h: f64) -> Matrix3<f64> {
    let mut g = Matrix3::zeros();
    for j in 0..3 {
        let e = Vector3::ith(j, h);
        g.set_column(j, &((flow.velocity(&(x + e)) - flow.velocity(&(x - e))) / (2.0 * h)));
    }
    g
}

/// No flow: the fluid at rest.
pub fn still() -> std::sync::Arc<dyn Flow> {
    std::sync::Arc::new(Uniform { velocity: Vector3::zeros() })
}

/// Fills the generalised background velocity `(U_inf(x_1), Omega_inf(x_1), U_inf(x_2), ...)` (6N) at
/// `positions`, without allocating.
pub fn fill(flow: &dyn Flow, positions: &[Vector3<f64>], out: &mut [f64]) {
    if flow.is_zero() {
        out.fill(0.0);
        return;
    }
    for (i, x) in positions.iter().enumerate() {
        out[6 * i..6 * i + 3].copy_from_slice(flow.velocity(x).as_slice());
        out[6 * i + 3..6 * i + 6].copy_from_slice(flow.angular_velocity(x).as_slice());
    }
}
