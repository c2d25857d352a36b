//! Balls: fixed spheres that are surfaces of the scene rather than particles (a filter's collector grain).

use nalgebra::Vector3;

/// A fixed sphere of `radius` at `centre`; particles live outside it.
#[derive(Clone, Debug, PartialEq)]
pub struct Ball {
    pub centre: Vector3<f64>,
    pub radius: f64,
}

impl Ball {
    /// Signed distance of `x` from the surface, positive outside.
    pub fn height(&self, x: &Vector3<f64>) -> f64 {
        (x - self.centre).norm() - self.radius
    }

    /// The outward unit normal of the surface point nearest `x` (`+z` at the centre itself).
    pub fn normal(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let d = x - self.centre;
        let r = d.norm();
        if r > 0.0 {
            d / r
        } else {
            Vector3::z()
        }
    }
}

/// A surface that contact sees: a plane wall or a ball.
#[derive(Clone, Debug, PartialEq)]
pub enum Surface {
    Plane(super::Plane),
    Ball(Ball),
}

impl Surface {
    /// Signed distance of `x` from the surface, positive on the particles' side.
    pub fn height(&self, x: &Vector3<f64>) -> f64 {
        match self {
            Surface::Plane(p) => p.height(x),
            Surface::Ball(b) => b.height(x),
        }
    }

    /// The unit normal into the particles' side at the surface point nearest `x`.
    pub fn normal(&self, x: &Vector3<f64>) -> Vector3<f64> {
        match self {
            Surface::Plane(p) => p.normal,
            Surface::Ball(b) => b.normal(x),
        }
    }

    /// The effective radius of contact with a sphere of radius `a`: `a` on a plane, `a b / (a + b)` on a
    /// ball of radius `b` (Hertz, docs/physics.md §6).
    pub fn contact_radius(&self, a: f64) -> f64 {
        match self {
            Surface::Plane(_) => a,
            Surface::Ball(b) => a * b.radius / (a + b.radius),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ball_is_seen_from_outside() {
        let b = Ball { centre: Vector3::new(1.0, 2.0, 3.0), radius: 2.0 };
        let x = Vector3::new(1.0, 2.0 + 3.0, 3.0);
        assert_eq!(b.height(&x), 1.0);
        assert_eq!(b.normal(&x), Vector3::y());
        let s = Surface::Ball(b.clone());
        assert_eq!(s.contact_radius(2.0), 1.0);
        assert_eq!(s.normal(&b.centre), Vector3::z());
    }
}
