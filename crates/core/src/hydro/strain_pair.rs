//! The exact two-sphere resistance at the stresslet level (docs/physics.md §3.2): the force-torque blocks of
//! §3 and the strain blocks `G, H, M` from the twelve strain scalars, in Kim & Karrila's form (ch. 11):
//!
//! - `G_ijk = 4 pi mu a_1^2 [X^G (d_i d_j - delta_ij/3) d_k + Y^G (d_i delta_jk + d_j delta_ik - 2 d_i d_j d_k)]`
//!   (the stresslet `S_ij` of a sphere moving at `U_k`);
//! - `H_ijk = 8 pi mu a_1^3 Y^H (eps_ikl d_l d_j + eps_jkl d_l d_i)` (the stresslet of a rotating sphere);
//! - `M_ijkl = (20/3) pi mu a_1^3 [X^M d0 + Y^M d1 + Z^M d2]` (the stresslet in a straining flow), with the
//!   three orthogonal tensors `d0, d1, d2` of the line of centres `d` (sphere 1 to 2).
//!
//! Stresslets and strains are 5-vectors in [`super::stresslet::basis`]. Rows are generalised forces on the fluid
//! `(F_i, T_i, F_j, T_j, S_i, S_j)`, columns generalised velocities `(U_i, W_i, U_j, W_j, E_i, E_j)` relative to
//! the ambient flow (`E` the sphere's own rate of strain), the layout of
//! [`super::stokesian::pair_grand_mobility`]'s inverse.

use super::lubrication::{exact_pair, ScalarCache};
use super::stokesian::Mat22;
use super::stresslet::{basis, delta, levi};
use super::twobody::StrainScalars;
use nalgebra::{SMatrix, Vector3};
use std::f64::consts::PI;

type Mat5x3 = SMatrix<f64, 5, 3>;
type Mat5 = SMatrix<f64, 5, 5>;

/// The `G, H, M` blocks of sphere 1 (radius `a1`) with itself (`11`) and with sphere 2 (`12`), `d` the unit
/// vector from 1 to 2, `s` the scalars of ratio `a2 / a1`: `(G11, G12, H11, H12, M11, M12)`.
fn blocks(a1: f64, d: &Vector3<f64>, s: &StrainScalars, mu: f64) -> (Mat5x3, Mat5x3, Mat5x3, Mat5x3, Mat5, Mat5) {
    let b = basis();
    let (kg, kh, km) = (4.0 * PI * mu * a1 * a1, 8.0 * PI * mu * a1.powi(3), 20.0 / 3.0 * PI * mu * a1.powi(3));
    let g = |x: f64, y: f64| {
        Mat5x3::from_fn(|m, k| {
            let mut v = 0.0;
            for i in 0..3 {
                for j in 0..3 {
                    let t = x * (d[i] * d[j] - delta(i, j) / 3.0) * d[k]
                        + y * (d[i] * delta(j, k) + d[j] * delta(i, k) - 2.0 * d[i] * d[j] * d[k]);
                    v += b[m][(i, j)] * t;
                }
            }
            kg * v
        })
    };
    let h = |y: f64| {
        Mat5x3::from_fn(|m, k| {
            let mut v = 0.0;
            for i in 0..3 {
                for j in 0..3 {
                    let t: f64 = (0..3).map(|l| levi(i, k, l) * d[l] * d[j] + levi(j, k, l) * d[l] * d[i]).sum();
                    v += b[m][(i, j)] * t;
                }
            }
            kh * y * v
        })
    };
    let mm = |x: f64, y: f64, z: f64| {
        Mat5::from_fn(|m, n| {
            let mut v = 0.0;
            for i in 0..3 {
                for j in 0..3 {
                    if b[m][(i, j)] == 0.0 {
                        continue;
                    }
                    for k in 0..3 {
                        for l in 0..3 {
                            if b[n][(k, l)] == 0.0 {
                                continue;
                            }
                            let (di, dj, dk, dl) = (d[i], d[j], d[k], d[l]);
                            let d0 = 1.5 * (di * dj - delta(i, j) / 3.0) * (dk * dl - delta(k, l) / 3.0);
                            let d1 = 0.5
                                * (di * delta(j, l) * dk
                                    + dj * delta(i, l) * dk
                                    + di * delta(j, k) * dl
                                    + dj * delta(i, k) * dl
                                    - 4.0 * di * dj * dk * dl);
                            let d2 = 0.5
                                * (delta(i, k) * delta(j, l) + delta(j, k) * delta(i, l) - delta(i, j) * delta(k, l)
                                    + di * dj * delta(k, l)
                                    + delta(i, j) * dk * dl
                                    - di * delta(j, l) * dk
                                    - dj * delta(i, l) * dk
                                    - di * delta(j, k) * dl
                                    - dj * delta(i, k) * dl
                                    + di * dj * dk * dl);
                            v += b[m][(i, j)] * (x * d0 + y * d1 + z * d2) * b[n][(k, l)];
                        }
                    }
                }
            }
            km * v
        })
    };
    (g(s.xg11, s.yg11), g(s.xg12, s.yg12), h(s.yh11), h(s.yh12), mm(s.xm11, s.ym11, s.zm11), mm(s.xm12, s.ym12, s.zm12))
}

/// The exact 22x22 resistance of an isolated pair at regularised gap `xi` (layout of the module docs),
/// `rij = x_i - x_j`.
pub fn exact_pair_fts(cache: &ScalarCache, ai: f64, aj: f64, rij: &Vector3<f64>, xi: f64, mu: f64) -> Mat22 {
    let mut r = Mat22::zeros();
    r.fixed_view_mut::<12, 12>(0, 0).copy_from(&exact_pair(cache, ai, aj, rij, xi, mu));
    let d = -rij.normalize();
    let (si, sj) = (cache.table(aj / ai).strain_at(xi), cache.table(ai / aj).strain_at(xi));
    let (g11, g12, h11, h12, m11, m12) = blocks(ai, &d, &si, mu);
    let (g22, g21, h22, h21, m22, m21) = blocks(aj, &-d, &sj, mu);
    // stresslets against velocities, and their transposes (forces against strains)
    for (row, col, blk) in
        [(12, 0, g11), (12, 3, h11), (12, 6, g12), (12, 9, h12), (17, 0, g21), (17, 3, h21), (17, 6, g22), (17, 9, h22)]
    {
        r.fixed_view_mut::<5, 3>(row, col).copy_from(&blk);
        r.fixed_view_mut::<3, 5>(col, row).copy_from(&blk.transpose());
    }
    for (row, col, blk) in [(12, 12, m11), (12, 17, m12), (17, 12, m21), (17, 17, m22)] {
        r.fixed_view_mut::<5, 5>(row, col).copy_from(&blk);
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::stokesian::pair_grand_mobility;

    /// Far apart, the exact pair resistance at the stresslet level tends to the inverse of the pair's RPY grand
    /// mobility in every block (the two agree to the order the RPY level resolves): this checks the strain
    /// scalars' series, their scaling and signs, and the tensor forms, against the independently derived
    /// stresslet blocks of `stresslet`.
    #[test]
    fn far_apart_the_exact_pair_is_the_inverse_grand_mobility() {
        let cache = ScalarCache::default();
        for (ai, aj) in [(1.0, 1.0), (1.0, 2.0), (1.5, 0.6), (1.0, 0.1), (0.1, 1.0), (1.0, 5.0)] {
            let mut errors = Vec::new();
            for s in [6.0, 12.0] {
                let r = 0.5 * (ai + aj) * s;
                let rij = Vector3::new(0.3, -0.5, 0.8).normalize() * r;
                let exact = exact_pair_fts(&cache, ai, aj, &rij, s - 2.0, 1.0);
                let far = pair_grand_mobility(ai, aj, &rij, 1.0).try_inverse().expect("invertible");
                let asym = (exact - exact.transpose()).abs().max() / exact.abs().max();
                assert!(asym < 1e-9, "({ai}, {aj}): exact pair not symmetric ({asym:e})");
                // scale each entry by its diagonal: sqrt(R_kk R_ll)
                let err = (0..22)
                    .flat_map(|k| (0..22).map(move |l| (k, l)))
                    .map(|(k, l)| (exact[(k, l)] - far[(k, l)]).abs() / (far[(k, k)] * far[(l, l)]).sqrt())
                    .fold(0.0, f64::max);
                errors.push(err);
            }
            // measured: 1.1e-4 .. 3.5e-4 at s = 6, 1.6e-6 .. 5.3e-6 at s = 12, the r^-6 of the next reflection
            let power = (errors[0] / errors[1]).log2();
            assert!(errors[0] < 1e-3 && (5.5..7.0).contains(&power), "({ai}, {aj}): {errors:?}, r^-{power}");
        }
    }
}

#[cfg(test)]
mod pair_in_strain {
    use super::*;
    use crate::hydro::stresslet::to_vector;
    use nalgebra::{Matrix3, SVector};

    /// Relative velocity `V` of two equal force- and torque-free spheres at `r` (radii) along x in the straining
    /// flow `e_inf`: `U - u_inf = R_FU^-1 R_FE e_inf` from the exact pair, `V = E r + (U_2 - U_1) - (u_2 - u_1)`.
    fn relative_velocity(r: f64, e_inf: &Matrix3<f64>) -> Vector3<f64> {
        let cache = ScalarCache::default();
        // sphere i = 2 at +x, sphere j = 1 at the origin: rij = x_2 - x_1
        let rij = Vector3::new(r, 0.0, 0.0);
        let m = exact_pair_fts(&cache, 1.0, 1.0, &rij, (r - 2.0).max(1e-6), 1.0);
        let rfu = m.fixed_view::<12, 12>(0, 0).into_owned();
        let rfe = m.fixed_view::<12, 10>(0, 12).into_owned();
        let e = SVector::<f64, 5>::from(to_vector(e_inf));
        let e2 = SVector::<f64, 10>::from_iterator(e.iter().chain(e.iter()).copied());
        let du = rfu.cholesky().expect("spd").solve(&(rfe * e2));
        let (u2, u1) = (Vector3::new(du[0], du[1], du[2]), Vector3::new(du[6], du[7], du[8]));
        e_inf * rij + u2 - u1
    }

    /// Batchelor & Green's (1972) relative velocity of two equal spheres in a straining flow,
    /// `V = E r - [A e e + B (I - e e)] E r`: far apart `A = 5/r^3 - 8/r^5 + 25/r^6 - 35/r^8 + ...` and
    /// `B = (16/r^5 + 10/r^8 - 36/r^10 ...)/3` (r in radii; their far-field series, truncated after r^-12), and at
    /// contact `1 - A = 4.077 xi` (the spheres cannot approach). This checks `X^G, Y^G` against `X^A, Y^A, Y^B`
    /// near and far, through the whole stresslet-level pair.
    #[test]
    fn batchelor_green_relative_velocity() {
        let axial = Matrix3::new(1.0, 0.0, 0.0, 0.0, -0.5, 0.0, 0.0, 0.0, -0.5);
        let shear = Matrix3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for r in [6.0f64, 10.0] {
            let a = 5.0 / r.powi(3) - 8.0 / r.powi(5) + 25.0 / r.powi(6) - 35.0 / r.powi(8) + 125.0 / r.powi(9)
                - 102.0 / r.powi(10)
                + 12.5 / r.powi(11)
                + 430.0 / r.powi(12);
            let b =
                (16.0 / r.powi(5) + 10.0 / r.powi(8) - 36.0 / r.powi(10) - 25.0 / r.powi(11) - 36.0 / r.powi(12)) / 3.0;
            let got_a = 1.0 - relative_velocity(r, &axial).x / r;
            let got_b = 1.0 - relative_velocity(r, &shear).y / r;
            // measured: A within 7.5e-7 (r = 6) and 9e-9 (r = 10) of the series, B within 8e-6 and 2e-7; the
            // series' first omitted terms are O(r^-13) for A, O(r^-13) for B (2e-6 of B at r = 6)
            assert!((got_a / a - 1.0).abs() < 2e-6, "A({r}) = {got_a:e}, series {a:e}");
            assert!((got_b / b - 1.0).abs() < 2e-5, "B({r}) = {got_b:e}, series {b:e}");
        }
        // near contact 1 - A = 4.077 xi (Batchelor & Green 1972): the ratio of the 1/xi terms of X^G and X^A
        let xi = 1e-5;
        let a = 1.0 - relative_velocity(2.0 + xi, &axial).x / (2.0 + xi);
        assert!(((1.0 - a) / xi / 4.077 - 1.0).abs() < 1e-3, "1 - A = {:e} at gap {xi}", 1.0 - a);
    }
}
