//! The stresslet level of the RPY grand mobility (docs/physics.md §2.3): how a sphere's stresslet moves,
//! spins and strains its neighbours, and how it strains itself.
//!
//! Generalised forces are exerted by the spheres on the fluid, `(F, T, S)`, generalised velocities are
//! relative to the ambient flow, `(U - u_inf, W - w_inf, E - E_inf)`, with `E` the sphere's own rate of strain
//! (zero for a rigid sphere). Symmetric traceless tensors are stored as 5-vectors in the orthonormal basis
//! [`BASIS`], so `S : E = s . e` and the grand mobility stays symmetric.
//!
//! The blocks come from the Faxen laws applied to the regularised singularities: a sphere of radius `a`
//! carrying a stresslet drives the flow `-(1 + a^2/10 lap) dJ : S / (8 pi mu)` outside itself, and a sphere
//! reads the flow through its Faxen operators `1 + a^2/6 lap` (translation), `curl / 2` (rotation) and
//! `1 + a^2/10 lap` acting on the rate of strain; products of the two operators are exact because
//! `lap^2` annihilates the Oseen tensor away from its pole. Overlapping pairs take the spherical means of
//! [`super::overlap`], which these forms are outside contact (§2.4).

use nalgebra::{Matrix3, SMatrix, Vector3};
use std::f64::consts::PI;

pub type Mat3x5 = SMatrix<f64, 3, 5>;
pub type Mat5 = SMatrix<f64, 5, 5>;

const R2: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// Orthonormal basis of the symmetric traceless 3x3 tensors (`B_m : B_n = delta_mn`):
/// `(xx - yy)/sqrt2, (xy + yx)/sqrt2, (2zz - xx - yy)/sqrt6, (xz + zx)/sqrt2, (yz + zy)/sqrt2`.
pub fn basis() -> [Matrix3<f64>; 5] {
    let r6 = 1.0 / 6f64.sqrt();
    [
        Matrix3::new(R2, 0.0, 0.0, 0.0, -R2, 0.0, 0.0, 0.0, 0.0),
        Matrix3::new(0.0, R2, 0.0, R2, 0.0, 0.0, 0.0, 0.0, 0.0),
        Matrix3::new(-r6, 0.0, 0.0, 0.0, -r6, 0.0, 0.0, 0.0, 2.0 * r6),
        Matrix3::new(0.0, 0.0, R2, 0.0, 0.0, 0.0, R2, 0.0, 0.0),
        Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, R2, 0.0, R2, 0.0),
    ]
}

/// The 5-vector of the symmetric traceless part of `t`.
pub fn to_vector(t: &Matrix3<f64>) -> [f64; 5] {
    let b = basis();
    std::array::from_fn(|m| b[m].component_mul(t).sum())
}

/// The tensor of a 5-vector.
pub fn to_tensor(v: &[f64]) -> Matrix3<f64> {
    basis().iter().zip(v).map(|(b, c)| b * *c).sum()
}

/// `E - E_inf = S / ((20/3) pi mu a^3)` of an isolated sphere (its stresslet against a straining flow:
/// `S = -(20/3) pi mu a^3 E_inf` exerted on the fluid when it is rigid).
pub fn self_strain_mobility(a: f64, mu: f64) -> f64 {
    1.0 / (20.0 / 3.0 * PI * mu * a.powi(3))
}

/// Kronecker delta.
pub(super) fn delta(a: usize, b: usize) -> f64 {
    (a == b) as u8 as f64
}

/// Levi-Civita symbol.
pub(super) fn levi(a: usize, b: usize, c: usize) -> f64 {
    ((a as i64 - b as i64) * (b as i64 - c as i64) * (c as i64 - a as i64)) as f64 / 2.0
}

/// The blocks by which sphere `j`'s stresslet acts on sphere `i` (`rij = x_i - x_j`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrainBlocks {
    /// `U_i` from `S_j` (3x5).
    pub us: Mat3x5,
    /// `W_i` from `S_j` (3x5).
    pub ws: Mat3x5,
    /// `E_i` from `S_j` (5x5).
    pub es: Mat5,
}

/// The stresslet blocks of sphere `j` (radius `aj`) acting on sphere `i` (radius `ai`), `rij = x_i - x_j != 0`.
///
/// With `e = rij / r`, `c = 1/(8 pi mu)` and `q = e.S.e`, the Faxen laws on the stresslet flow give
/// `U_i = c [3 q e / r^2 + s_u (12 S e - 30 q e) / r^4]`, `s_u = a_i^2/6 + a_j^2/10`;
/// `W_i = 3 c (S e) x e / r^3`; and `E_i` the traceless part of
/// `c/r^3 [3 (e (Se)^T + (Se) e^T) - 15 q e e^T + s_e/r^2 (12 S - 60 (e (Se)^T + (Se) e^T) + 210 q e e^T)]`,
/// `s_e = (a_i^2 + a_j^2)/10`. Overlapping pairs take [`super::overlap::strain_blocks`].
pub fn strain_blocks(ai: f64, aj: f64, rij: &Vector3<f64>, mu: f64) -> StrainBlocks {
    if rij.norm() < ai + aj {
        super::overlap::strain_blocks(ai, aj, rij, mu)
    } else {
        faxen_strain_blocks(ai, aj, rij, mu)
    }
}

/// The Faxen forms of [`strain_blocks`] at any `rij != 0`: exact apart, not a mobility inside overlap
/// (the negative control of the validation case `rpy_positive_definite`).
pub fn faxen_strain_blocks(ai: f64, aj: f64, rij: &Vector3<f64>, mu: f64) -> StrainBlocks {
    let r = rij.norm();
    let e = rij / r;
    let c = 1.0 / (8.0 * PI * mu);
    let (su, se) = ((ai * ai / 6.0 + aj * aj / 10.0) / (r * r), (ai * ai + aj * aj) / (10.0 * r * r));
    let (c2, c3) = (c / (r * r), c / r.powi(3));
    let b = basis();
    let eet = e * e.transpose();
    let mut us = Mat3x5::zeros();
    let mut ws = Mat3x5::zeros();
    let mut es = Mat5::zeros();
    for (m, s) in b.iter().enumerate() {
        let se_v = s * e;
        let q = e.dot(&se_v);
        us.set_column(m, &((e * (3.0 * q) + (se_v * 12.0 - e * (30.0 * q)) * su) * c2));
        ws.set_column(m, &(se_v.cross(&e) * (3.0 * c3)));
        let sym = e * se_v.transpose() + se_v * e.transpose();
        let strain = (sym * 3.0 - eet * (15.0 * q) + (s * 12.0 - sym * 60.0 + eet * (210.0 * q)) * se) * c3;
        es.set_column(m, &SMatrix::<f64, 5, 1>::from(to_vector(&strain)));
    }
    StrainBlocks { us, ws, es }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_basis_is_orthonormal_symmetric_and_traceless() {
        let b = basis();
        for m in 0..5 {
            assert_relative_eq!(b[m], b[m].transpose());
            assert!(b[m].trace().abs() < 1e-15);
            for n in 0..5 {
                assert_relative_eq!(b[m].component_mul(&b[n]).sum(), delta(m, n), epsilon = 1e-15);
            }
        }
        let t = Matrix3::new(1.0, 2.0, 3.0, 2.0, -4.0, 5.0, 3.0, 5.0, 3.0);
        assert_relative_eq!(to_tensor(&to_vector(&t)), t, epsilon = 1e-14);
    }

    /// `d_c J_ab` of `J = I/r + x x^T / r^3`.
    fn dj(x: &Vector3<f64>, a: usize, b: usize, c: usize) -> f64 {
        let r = x.norm();
        (delta(a, c) * x[b] + delta(b, c) * x[a] - delta(a, b) * x[c]) / r.powi(3)
            - 3.0 * x[a] * x[b] * x[c] / r.powi(5)
    }

    /// `d_c lap J_ab`.
    fn dlap_j(x: &Vector3<f64>, a: usize, b: usize, c: usize) -> f64 {
        let r = x.norm();
        -6.0 * (delta(a, b) * x[c] + delta(a, c) * x[b] + delta(b, c) * x[a]) / r.powi(5)
            + 30.0 * x[a] * x[b] * x[c] / r.powi(7)
    }

    /// Strain (5-vector) at `x` of the flow `c (1 + s lap) J F` of a force `F` at the origin, by derivatives.
    fn strain_of_force(x: &Vector3<f64>, f: &Vector3<f64>, s: f64) -> SMatrix<f64, 5, 1> {
        let grad = Matrix3::from_fn(|a, b| (0..3).map(|c| (dj(x, a, c, b) + s * dlap_j(x, a, c, b)) * f[c]).sum());
        SMatrix::from(to_vector(&(grad / (8.0 * PI))))
    }

    /// Strain at `x` of the rotlet `u = T x x / (8 pi mu r^3)`, by central differences of the velocity.
    fn strain_of_torque(x: &Vector3<f64>, t: &Vector3<f64>) -> SMatrix<f64, 5, 1> {
        let u = |y: Vector3<f64>| t.cross(&y) / (8.0 * PI * y.norm().powi(3));
        let h = 1e-4 * x.norm();
        let grad = Matrix3::from_fn(|a, b| {
            let d = Vector3::ith(b, h);
            (u(x + d)[a] - u(x - d)[a]) / (2.0 * h)
        });
        SMatrix::from(to_vector(&grad))
    }

    /// The grand mobility is symmetric, and the stresslet blocks follow from the flows of a force and a
    /// torque: `U_i` from `S_j` is the transpose of `E_j` from `F_i` (the Faxen-read strain of the RPY force
    /// flow), `W_i` from `S_j` the transpose of `E_j` from `T_i`, `E_j` from `S_i` that of `E_i` from `S_j`.
    #[test]
    fn blocks_are_the_transposes_of_the_force_and_torque_flows() {
        let (ai, aj) = (1.0, 2.3);
        let d = Vector3::new(0.3, -0.8, 0.52).normalize() * 4.1;
        let ij = strain_blocks(ai, aj, &d, 1.0);
        let ji = strain_blocks(aj, ai, &-d, 1.0);
        assert_relative_eq!(ij.es, ji.es.transpose(), max_relative = 1e-12);
        // E_j from F_i: the flow of F_i at x_j - x_i = -d, read with (1 + a_j^2/10 lap)
        let s = ai * ai / 6.0 + aj * aj / 10.0;
        for k in 0..3 {
            let f = Vector3::ith(k, 1.0);
            let e = strain_of_force(&-d, &f, s);
            assert_relative_eq!(ij.us.row(k).transpose(), e, max_relative = 1e-12, epsilon = 1e-14);
            let e = strain_of_torque(&-d, &f);
            assert_relative_eq!(ij.ws.row(k).transpose(), e, max_relative = 1e-6, epsilon = 1e-9);
        }
    }

    /// `E_i` from `S_j` is the rate of strain of the flow that carries a point probe (`a_i = 0`, whose Faxen
    /// laws are the identity): central differences of `U_i` from `S_j` over the probe's position.
    #[test]
    fn the_strain_block_is_the_gradient_of_the_stresslet_flow() {
        let aj = 1.7;
        let x = Vector3::new(0.3, -0.8, 0.52).normalize() * 4.1;
        let h = 1e-4;
        for m in 0..5 {
            let grad = Matrix3::from_fn(|a, b| {
                let d = Vector3::ith(b, h);
                (strain_blocks(0.0, aj, &(x + d), 1.0).us[(a, m)] - strain_blocks(0.0, aj, &(x - d), 1.0).us[(a, m)])
                    / (2.0 * h)
            });
            let want = SMatrix::<f64, 5, 1>::from(to_vector(&grad));
            assert_relative_eq!(
                strain_blocks(0.0, aj, &x, 1.0).es.column(m).into_owned(),
                want,
                max_relative = 1e-6,
                epsilon = 1e-10
            );
        }
    }

    /// Far from its source the stresslet flow is `u = 3 x (x.S.x) / (8 pi mu r^5)`: sphere i carried by it
    /// moves at that velocity (plus its `a^2` Faxen terms, which fall off two powers faster).
    #[test]
    fn a_distant_stresslet_carries_a_sphere_with_its_flow() {
        let s = Matrix3::new(1.0, 0.4, -0.2, 0.4, -0.3, 0.7, -0.2, 0.7, -0.7);
        let x = Vector3::new(0.6, -0.3, 0.74).normalize() * 1e4;
        let blocks = strain_blocks(1.0, 1.0, &x, 1.0);
        let u = blocks.us * SMatrix::<f64, 5, 1>::from_column_slice(&to_vector(&s));
        let want = x * (3.0 * x.dot(&(s * x)) / (8.0 * PI * x.norm().powi(5)));
        assert_relative_eq!(u, want, max_relative = 1e-7);
    }
}
