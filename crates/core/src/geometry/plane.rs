//! Planes: the walls that contact sees today and that wall-corrected hydrodynamics will see next.

use nalgebra::Vector3;

/// A plane through `point` with unit `normal` pointing into the region where particles live.
#[derive(Clone, Debug, PartialEq)]
pub struct Plane {
    pub point: Vector3<f64>,
    pub normal: Vector3<f64>,
}

impl Plane {
    /// Signed distance of `x` from the plane, positive on the side the normal points to.
    pub fn height(&self, x: &Vector3<f64>) -> f64 {
        (x - self.point).dot(&self.normal)
    }

    /// The point of the plane nearest `x`.
    pub fn foot(&self, x: &Vector3<f64>) -> Vector3<f64> {
        x - self.normal * self.height(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn height_and_foot_of_a_tilted_plane() {
        let n = Vector3::new(1.0, 0.0, 1.0).normalize();
        let p = Plane { point: Vector3::new(0.0, 0.0, 1.0), normal: n };
        let x = Vector3::new(2.0, 5.0, 1.0);
        assert!((p.height(&x) - 2.0 / 2f64.sqrt()).abs() < 1e-15);
        let f = p.foot(&x);
        assert!(p.height(&f).abs() < 1e-15);
        assert!(((x - f).normalize() - n).norm() < 1e-15);
    }
}
