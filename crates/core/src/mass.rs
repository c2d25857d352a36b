//! The mass matrix `M_m` of the degrees of freedom (docs/physics.md §1, §9).

use crate::system::System;

/// `M_m`, in the order of the degrees of freedom ([`crate::kinematics::Kinematics`]).
///
/// Diagonal: a sphere has `m_i` on its three translations and `J_i = 2/5 m_i a_i^2` on its three
/// rotations, a body its mass and its frame's principal moments (its angular velocity is stepped on its
/// principal axes), and a distance-jointed body's member `J_i` on each spin. The schemes use `M_m` only through the operations below (products, solves and the
/// square root that takes them to mass-weighted coordinates); the dense formations in
/// [`crate::hydro::Hydrodynamics`] read [`diagonal`](Self::diagonal).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mass {
    diagonal: Vec<f64>,
}

impl Mass {
    /// The mass of the degrees of freedom of `system`: free spheres and rigid bodies (on their principal
    /// axes, [`crate::body`]); fixed spheres have none.
    pub fn of(system: &System) -> Mass {
        let kin = &system.kinematics;
        let mut diagonal = vec![0.0; kin.dofs()];
        for (i, o) in kin.free_spheres() {
            let p = &system.particles[i];
            let (m, j) = (p.mass(), p.inertia());
            diagonal[o..o + 6].copy_from_slice(&[m, m, m, j, j, j]);
        }
        for (o, body) in kin.bodies() {
            let (m, j) = (body.mass(), body.moments());
            diagonal[o..o + 3].fill(m);
            diagonal[o + 3..o + body.frame_width()].copy_from_slice(&j.as_slice()[..body.turning()]);
            for (k, &i) in body.members.iter().enumerate().filter(|_| body.width() > body.frame_width()) {
                diagonal[o + body.frame_width() + 3 * k..][..3].fill(system.particles[i].inertia());
            }
        }
        Mass { diagonal }
    }

    /// A diagonal mass matrix (kg and kg m^2, one entry per degree of freedom).
    pub fn from_diagonal(diagonal: Vec<f64>) -> Mass {
        Mass { diagonal }
    }

    /// Number of degrees of freedom.
    pub fn len(&self) -> usize {
        self.diagonal.len()
    }

    pub fn is_empty(&self) -> bool {
        self.diagonal.is_empty()
    }

    /// `v = M_m v` in place.
    pub fn mul_in_place(&self, v: &mut [f64]) {
        v.iter_mut().zip(&self.diagonal).for_each(|(v, m)| *v *= m);
    }

    /// `v = M_m^-1 v` in place.
    pub fn solve_in_place(&self, v: &mut [f64]) {
        v.iter_mut().zip(&self.diagonal).for_each(|(v, m)| *v /= m);
    }

    /// `v = M_m^1/2 v` in place (to mass-weighted coordinates; for a block, its Cholesky factor).
    pub fn sqrt_mul_in_place(&self, v: &mut [f64]) {
        v.iter_mut().zip(&self.diagonal).for_each(|(v, m)| *v *= m.sqrt());
    }

    /// `v = M_m^-1/2 v` in place (from mass-weighted coordinates).
    pub fn sqrt_solve_in_place(&self, v: &mut [f64]) {
        v.iter_mut().zip(&self.diagonal).for_each(|(v, m)| *v /= m.sqrt());
    }

    /// The diagonal entries (every mass is diagonal today).
    pub fn diagonal(&self) -> &[f64] {
        &self.diagonal
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::Kinematics;
    use crate::system::{Fluid, Particle};
    use nalgebra::Vector3;
    use std::sync::Arc;

    /// A sphere of 1 um at 3000 kg/m^3: m = 4/3 pi a^3 rho, J = 2/5 m a^2; a fixed sphere has none, and
    /// the square root and the solve undo the product.
    #[test]
    fn mass_of_free_spheres_and_its_operations() {
        let fluid = Fluid { viscosity: 1e-3, density: 1000.0, temperature: 0.0 };
        let positions = vec![Vector3::zeros(), Vector3::new(3e-6, 0.0, 0.0)];
        let mut system = System::at_rest(fluid, vec![Particle::sphere(1e-6, 3000.0); 2], positions);
        system.kinematics = Arc::new(Kinematics::with_fixed(&[false, true]));
        let mass = Mass::of(&system);
        let m = 4.0 / 3.0 * std::f64::consts::PI * 1e-18 * 3000.0;
        assert_eq!(mass.len(), 6);
        for k in 0..3 {
            assert!((mass.diagonal()[k] / m - 1.0).abs() < 1e-15);
            assert!((mass.diagonal()[3 + k] / (0.4 * m * 1e-12) - 1.0).abs() < 1e-15);
        }
        let v0: Vec<f64> = (0..6).map(|k| 1.0 + k as f64).collect();
        let mut v = v0.clone();
        mass.sqrt_mul_in_place(&mut v);
        mass.sqrt_mul_in_place(&mut v);
        let mut w = v0.clone();
        mass.mul_in_place(&mut w);
        for k in 0..6 {
            assert!((v[k] / w[k] - 1.0).abs() < 1e-15, "M^1/2 M^1/2 = M");
        }
        mass.solve_in_place(&mut v);
        for k in 0..6 {
            assert!((v[k] / v0[k] - 1.0).abs() < 1e-15, "M^-1 M = I");
        }
        mass.sqrt_solve_in_place(&mut w);
        mass.sqrt_solve_in_place(&mut w);
        for k in 0..6 {
            assert!((w[k] / v0[k] - 1.0).abs() < 1e-15, "M^-1/2 M^-1/2 M = I");
        }
    }
}
