//! Simple shear (`[flow] kind = "shear"`).

use super::Flow;
use nalgebra::{Matrix3, Vector3};

/// `u_inf(x) = rate ((x - origin) . g) v`, with `v` the velocity direction and `g` the gradient direction
/// (orthogonal unit vectors). Velocity gradient `rate v g^T`, so
/// - vorticity `curl u_inf = rate (g x v)`: the fluid turns at `Omega_inf = rate (g x v) / 2`, the rate a
///   free sphere spins at (Jeffery 1922, for a sphere);
/// - rate of strain `E_inf = rate (v g^T + g v^T) / 2`.
///
/// For `v = x`, `g = y`: `u_x = rate y`, `Omega_inf = -rate / 2 z`.
#[derive(Clone, Debug, PartialEq)]
pub struct Shear {
    /// Shear rate, 1/s.
    pub rate: f64,
    /// Unit velocity direction `v`.
    pub velocity_direction: Vector3<f64>,
    /// Unit gradient direction `g`, orthogonal to `v`.
    pub gradient_direction: Vector3<f64>,
    /// A point on the plane of zero velocity, m.
    pub origin: Vector3<f64>,
}

impl Flow for Shear {
    fn name(&self) -> &'static str {
        "shear"
    }
    fn velocity(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.velocity_direction * (self.rate * (x - self.origin).dot(&self.gradient_direction))
    }
    fn angular_velocity(&self, _x: &Vector3<f64>) -> Vector3<f64> {
        self.gradient_direction.cross(&self.velocity_direction) * (0.5 * self.rate)
    }
    fn strain_rate(&self, _x: &Vector3<f64>) -> Matrix3<f64> {
        let (v, g) = (&self.velocity_direction, &self.gradient_direction);
        (v * g.transpose() + g * v.transpose()) * (0.5 * self.rate)
    }
    fn is_zero(&self) -> bool {
        self.rate == 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Omega_inf and E_inf are the antisymmetric and symmetric parts of the velocity gradient, measured by
    /// central differences of `velocity` (exact for a linear flow, to round-off).
    #[test]
    fn rotation_and_strain_are_the_parts_of_the_gradient() {
        let s = Shear {
            rate: 3.0,
            velocity_direction: Vector3::new(1.0, 2.0, 0.0).normalize(),
            gradient_direction: Vector3::new(-2.0, 1.0, 1.0).normalize(),
            origin: Vector3::new(0.1, -0.2, 0.3),
        };
        let x = Vector3::new(0.4, 0.5, -0.6);
        let grad = crate::flow::central_gradient(&s, &x, 1e-3); // grad[(i, j)] = d u_i / d x_j
        let strain = (grad + grad.transpose()) * 0.5;
        let curl = Vector3::new(grad[(2, 1)] - grad[(1, 2)], grad[(0, 2)] - grad[(2, 0)], grad[(1, 0)] - grad[(0, 1)]);
        assert!((strain - s.strain_rate(&x)).norm() < 1e-12);
        assert!((curl * 0.5 - s.angular_velocity(&x)).norm() < 1e-12);
        assert!(s.strain_rate(&x).trace().abs() < 1e-12);
    }
}
