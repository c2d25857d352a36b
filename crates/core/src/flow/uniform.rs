//! A uniform stream (`fluid.velocity`, or `[flow] kind = "uniform"`).

use super::Flow;
use nalgebra::{Matrix3, Vector3};

/// `u_inf = U` everywhere: no vorticity, no strain. In Stokes flow it only shifts every velocity by `U`
/// (Galilean invariance; tested for every model and scheme).
#[derive(Clone, Debug, PartialEq)]
pub struct Uniform {
    /// m/s.
    pub velocity: Vector3<f64>,
}

impl Flow for Uniform {
    fn name(&self) -> &'static str {
        "uniform"
    }
    fn velocity(&self, _x: &Vector3<f64>) -> Vector3<f64> {
        self.velocity
    }
    fn angular_velocity(&self, _x: &Vector3<f64>) -> Vector3<f64> {
        Vector3::zeros()
    }
    fn strain_rate(&self, _x: &Vector3<f64>) -> Matrix3<f64> {
        Matrix3::zeros()
    }
    fn is_zero(&self) -> bool {
        self.velocity == Vector3::zeros()
    }
}
