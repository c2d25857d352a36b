//! The near field of a sphere and a wall (docs/physics.md §10.2): the exact sphere-plane resistance minus the
//! far field's own for the sphere alone, `R_exact(h) - [M_0 + M_image(h)]^-1`, added to the sphere's block of
//! `R` after the inversion, exactly as the two-sphere corrections are for pairs. With several walls each adds
//! its own, so a sphere alone between them has the superposed exact resistances (the far field's
//! [`super::blake::RpyWalls`] superposes resistances the same way).

use super::super::corrections::OneBodyCorrection;
use super::super::lubrication::LubricationParams;
use super::blake::{blocks6, bulk_self, frame, image_blocks};
use super::shear;
use super::sphere_plane::WallScalars;
use super::table::table;
use crate::flow::Flow;
use crate::geometry::Plane;
use nalgebra::{Matrix3, Matrix6, Vector3};
use std::f64::consts::PI;

/// `R_exact - R_far` of every sphere within the cutoff of a wall.
pub struct WallLubrication {
    walls: Vec<(Plane, Matrix3<f64>)>,
    params: LubricationParams,
}

impl WallLubrication {
    /// Corrections for `walls`: gaps `xi = (h - a)/a` below `params.cutoff`, seen as at least
    /// `params.roughness` (the regularisation of pairs).
    pub fn new(walls: &[Plane], params: LubricationParams) -> Self {
        WallLubrication { walls: walls.iter().map(|p| (p.clone(), frame(&p.normal))).collect(), params }
    }
}

/// The exact resistance of a sphere above a wall with normal `+z` (rows `F, T`, columns `U, W`).
pub fn exact_resistance(s: &WallScalars, a: f64, mu: f64) -> Matrix6<f64> {
    let (t, c, r) = (6.0 * PI * mu * a, 6.0 * PI * mu * a * a, 8.0 * PI * mu * a.powi(3));
    let mut m = Matrix6::zeros();
    m[(0, 0)] = t * s.ya;
    m[(1, 1)] = t * s.ya;
    m[(2, 2)] = t * s.xa;
    m[(3, 3)] = r * s.yc;
    m[(4, 4)] = r * s.yc;
    m[(5, 5)] = r * s.xc;
    // T = -R_TU U with R_TU = 6 pi mu a^2 yb [n]x, and R_FU's partner R_FW = R_TU^T
    m[(4, 0)] = c * s.yb;
    m[(3, 1)] = -c * s.yb;
    m[(0, 4)] = c * s.yb;
    m[(1, 3)] = -c * s.yb;
    m
}

/// The far field's resistance of a sphere alone at height `h` (at least `a`) above a wall with normal `+z`.
pub fn far_resistance(a: f64, h: f64, mu: f64) -> Matrix6<f64> {
    let x = Vector3::new(0.0, 0.0, h.max(a));
    let m = bulk_self(a, mu) + blocks6(&image_blocks(a, a, &x, &x, mu));
    m.try_inverse().expect("the self mobility near a wall is positive definite")
}

impl OneBodyCorrection for WallLubrication {
    fn correction(&self, _i: usize, a: f64, x: &Vector3<f64>, mu: f64) -> Option<[[f64; 6]; 6]> {
        let mut total: Option<Matrix6<f64>> = None;
        for (plane, q) in &self.walls {
            let h = plane.height(x);
            let xi = (h - a) / a;
            if xi > self.params.cutoff {
                continue;
            }
            let s = table().at(xi.max(self.params.roughness));
            let d = exact_resistance(&s, a, mu) - far_resistance(a, h, mu);
            let mut q6 = Matrix6::zeros();
            q6.fixed_view_mut::<3, 3>(0, 0).copy_from(q);
            q6.fixed_view_mut::<3, 3>(3, 3).copy_from(q);
            let g = q6 * d * q6.transpose();
            *total.get_or_insert_with(Matrix6::zeros) += g;
        }
        total.map(|m| std::array::from_fn(|k| std::array::from_fn(|l| m[(k, l)])))
    }

    fn couples_flow(&self) -> bool {
        true
    }

    /// Each wall's held-sphere loads (`super::shear`) beyond the resistance the dynamics uses there: the exact
    /// one within the cutoff, the far field's beyond it, so that a sphere alone above the wall feels Goldman,
    /// Cox & Brenner's load out to the table's end (`shear::XI_MAX`).
    fn flow_force(&self, _i: usize, a: f64, x: &Vector3<f64>, mu: f64, flow: &dyn Flow) -> Option<[f64; 6]> {
        let mut total: Option<[f64; 6]> = None;
        for (plane, q) in &self.walls {
            let h = plane.height(x);
            let xi = (h - a) / a;
            let seen = xi.max(self.params.roughness);
            if seen > shear::XI_MAX {
                continue;
            }
            let r = if xi > self.params.cutoff {
                far_resistance(a, h, mu)
            } else {
                exact_resistance(&table().at(seen), a, mu)
            };
            if let Some(f) = shear::surface_flow_force(q, flow, x, seen, a, mu, &r) {
                let t = total.get_or_insert([0.0; 6]);
                t.iter_mut().zip(f).for_each(|(t, f)| *t += f);
            }
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Beyond a few radii the exact and far-field resistances differ by the far field's missing `x^4`
    /// terms (Faxen's `45/256 x^4` in the parallel mobility): the correction is small where it is cut off,
    /// and it is the exact resistance that the sum reproduces near contact.
    #[test]
    fn correction_is_small_far_and_exact_near() {
        let (a, mu) = (1e-6, 1e-3);
        for xi in [2.0, 4.0, 9.0] {
            let h = a * (1.0 + xi);
            let s = table().at(xi);
            let d = exact_resistance(&s, a, mu) - far_resistance(a, h, mu);
            let x = 1.0 / (1.0 + xi);
            let scale = 6.0 * PI * mu * a;
            assert!(d[(0, 0)].abs() < 0.3 * x.powi(4) * scale, "xi {xi}: {:e}", d[(0, 0)] / scale);
            assert!(d[(2, 2)].abs() < 1.5 * x.powi(4) * scale, "xi {xi}: {:e}", d[(2, 2)] / scale);
        }
        // the sum over a tilted wall is the exact resistance turned into the wall's frame
        let n = Vector3::new(0.3, -0.4, 0.8).normalize();
        let wall = Plane { point: Vector3::new(1e-6, 2e-6, -3e-6), normal: n };
        let params = LubricationParams::default();
        let c = WallLubrication::new(std::slice::from_ref(&wall), params);
        let x = wall.point + n * (a * 1.01) + frame(&n).column(0) * 5e-6;
        let d = c.correction(0, a, &x, mu).expect("within the cutoff");
        let q = frame(&n);
        let mut q6 = Matrix6::zeros();
        q6.fixed_view_mut::<3, 3>(0, 0).copy_from(&q);
        q6.fixed_view_mut::<3, 3>(3, 3).copy_from(&q);
        let r = Matrix6::from_fn(|k, l| d[k][l]) + q6 * far_resistance(a, 1.01 * a, mu) * q6.transpose();
        let want = q6 * exact_resistance(&exact_at(0.01), a, mu) * q6.transpose();
        assert!((r - want).abs().max() < 1e-8 * want.abs().max());
        // the normal force is along n, and the coupling turns a push along t1 about n x t1
        let f = r.fixed_view::<3, 3>(0, 0) * n;
        assert!((f.normalize() - n).norm() < 1e-12);
    }

    fn exact_at(xi: f64) -> WallScalars {
        super::super::sphere_plane::exact(xi)
    }
}
