//! Rotne-Prager-Yamakawa mobility blocks for unequal spheres, overlap-regularised (docs/physics.md §2, §2.1).
//!
//! All blocks map forces/torques on sphere `j` to velocities of sphere `i`, with `r_ij = x_i - x_j` and
//! `e = r_ij / r`. The coupling blocks are written `U_i = c_ij (T_j x e)` and `W_i = c_ji (F_j x e)`, i.e.
//! `M_ij^tr = -c_ij [e]x` and `M_ij^rt = -c_ji [e]x` (§2.1; `c_ij` has `j` carrying the torque).
//! Far apart, every `c = 1/(8 pi mu r^2)`; inside overlap the forms of Zuk, Wajnryb, Mizerski & Szymczak,
//! J. Fluid Mech. 741 (2014) R5 keep the grand mobility positive definite and are continuous at
//! `r = a_i + a_j` and `r = |a_i - a_j|`.

use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// The four 3x3 blocks coupling sphere `j` (cause) to sphere `i` (response).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairBlocks {
    /// `U_i` from `F_j`.
    pub tt: Matrix3<f64>,
    /// `U_i` from `T_j`.
    pub tr: Matrix3<f64>,
    /// `W_i` from `F_j`.
    pub rt: Matrix3<f64>,
    /// `W_i` from `T_j`.
    pub rr: Matrix3<f64>,
}

/// Cross-product matrix `[v]x`, `[v]x w = v x w` (§0).
pub fn cross_matrix(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Self mobilities of an isolated sphere: `1/(6 pi mu a)` and `1/(8 pi mu a^3)` (§2).
pub fn self_mobility(a: f64, mu: f64) -> (f64, f64) {
    (1.0 / super::stokes::drag(mu, a), 1.0 / super::stokes::rotational_drag(mu, a))
}

/// Translation-rotation coupling scalar `c_ij(r)` of §2.1: `U_i = c_ij (T_j x e)`.
pub fn coupling(ai: f64, aj: f64, r: f64, mu: f64) -> f64 {
    if r >= ai + aj {
        1.0 / (8.0 * PI * mu * r * r)
    } else if r > (ai - aj).abs() {
        let s = aj - ai + r;
        s * s * (ai * ai + 2.0 * ai * (aj + r) - 3.0 * (aj - r).powi(2)) / (128.0 * PI * mu * ai * aj.powi(3) * r * r)
    } else if aj > ai {
        r / (8.0 * PI * mu * aj.powi(3))
    } else {
        0.0
    }
}

/// Scalars `(f, g)` of `f I + g e e^T` for the translational block `M_ij^tt` (§2, §2.1).
pub fn translational_scalars(ai: f64, aj: f64, r: f64, mu: f64) -> (f64, f64) {
    if r >= ai + aj {
        let s = (ai * ai + aj * aj) / (r * r);
        let c = 1.0 / (8.0 * PI * mu * r);
        (c * (1.0 + s / 3.0), c * (1.0 - s))
    } else if r > (ai - aj).abs() {
        let d2 = (ai - aj).powi(2);
        let pre = 1.0 / (6.0 * PI * mu * ai * aj);
        let r3 = 32.0 * r.powi(3);
        let f = (16.0 * r.powi(3) * (ai + aj) - (d2 + 3.0 * r * r).powi(2)) / r3;
        let g = 3.0 * (d2 - r * r).powi(2) / r3;
        (pre * f, pre * g)
    } else {
        (1.0 / (6.0 * PI * mu * ai.max(aj)), 0.0)
    }
}

/// Scalars `(f, g)` of `f I + g e e^T` for the rotational block `M_ij^rr` (§2, §2.1).
pub fn rotational_scalars(ai: f64, aj: f64, r: f64, mu: f64) -> (f64, f64) {
    if r >= ai + aj {
        let c = 1.0 / (16.0 * PI * mu * r.powi(3));
        (-c, 3.0 * c)
    } else if r > (ai - aj).abs() {
        let pre = 1.0 / (8.0 * PI * mu * ai.powi(3) * aj.powi(3));
        let den = 64.0 * r.powi(3);
        let (a2, b2) = (ai * ai, aj * aj);
        let q = a2 + 4.0 * ai * aj + b2;
        let f = (5.0 * r.powi(6) - 27.0 * r.powi(4) * (a2 + b2) + 32.0 * r.powi(3) * (ai.powi(3) + aj.powi(3))
            - 9.0 * r * r * (a2 - b2).powi(2)
            - (ai - aj).powi(4) * q)
            / den;
        let g = 3.0 * ((ai - aj).powi(2) - r * r).powi(2) * (q - r * r) / den;
        (pre * f, pre * g)
    } else {
        (1.0 / (8.0 * PI * mu * ai.max(aj).powi(3)), 0.0)
    }
}

/// The RPY blocks coupling sphere `j` to sphere `i` for `r_ij = x_i - x_j != 0` (§2.1).
/// Coincident centres (`r = 0`) are the `r <= |a_i - a_j|` limit: isotropic blocks, no coupling.
pub fn pair_blocks(ai: f64, aj: f64, rij: &Vector3<f64>, mu: f64) -> PairBlocks {
    let r = rij.norm();
    let e = if r > 0.0 { rij / r } else { Vector3::zeros() };
    let eet = e * e.transpose();
    let id = Matrix3::identity();
    let (ft, gt) = translational_scalars(ai, aj, r, mu);
    let (fr, gr) = rotational_scalars(ai, aj, r, mu);
    let ex = cross_matrix(&e);
    PairBlocks {
        tt: id * ft + eet * gt,
        rr: id * fr + eet * gr,
        tr: -ex * coupling(ai, aj, r, mu),
        rt: -ex * coupling(aj, ai, r, mu),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const MU: f64 = 1e-3;

    /// All five scalars are continuous where the branches meet (§2.1): at r = a_i + a_j and r = |a_i - a_j|.
    #[test]
    fn continuous_at_branch_points() {
        for (ai, aj) in [(1.0f64, 1.0f64), (1.0, 2.5), (3.0, 0.7), (0.1, 1.0)] {
            let mut rs = vec![ai + aj];
            if ai != aj {
                rs.push((ai - aj).abs());
            }
            for r in rs {
                let (lo, hi) = (r * (1.0 - 1e-12), r * (1.0 + 1e-12));
                let pairs = [
                    (translational_scalars(ai, aj, lo, MU).0, translational_scalars(ai, aj, hi, MU).0),
                    (translational_scalars(ai, aj, lo, MU).1, translational_scalars(ai, aj, hi, MU).1),
                    (rotational_scalars(ai, aj, lo, MU).0, rotational_scalars(ai, aj, hi, MU).0),
                    (rotational_scalars(ai, aj, lo, MU).1, rotational_scalars(ai, aj, hi, MU).1),
                    (coupling(ai, aj, lo, MU), coupling(ai, aj, hi, MU)),
                    (coupling(aj, ai, lo, MU), coupling(aj, ai, hi, MU)),
                ];
                let scale = 1.0 / (MU * ai.min(aj).powi(3));
                for (k, (a, b)) in pairs.iter().enumerate() {
                    assert!((a - b).abs() <= 1e-9 * scale, "scalar {k} jumps at r = {r} for ({ai}, {aj}): {a} vs {b}");
                }
            }
        }
    }

    /// The general unequal-radius forms reduce to the equal-radius forms of Wajnryb et al. (2013), §2.1.
    #[test]
    fn equal_radii_special_case() {
        let a = 1.3;
        for x in [0.05, 0.5, 1.0, 1.7, 1.99] {
            let r = x * a;
            let c = 1.0 / (6.0 * PI * MU * a);
            let (f, g) = translational_scalars(a, a, r, MU);
            assert_relative_eq!(f, c * (1.0 - 9.0 * r / (32.0 * a)), max_relative = 1e-13);
            assert_relative_eq!(g, c * 3.0 * r / (32.0 * a), max_relative = 1e-13);
            let c = 1.0 / (8.0 * PI * MU * a.powi(3));
            let (f, g) = rotational_scalars(a, a, r, MU);
            let s = r / a;
            assert_relative_eq!(f, c * (1.0 - 27.0 * s / 32.0 + 5.0 * s.powi(3) / 64.0), max_relative = 1e-12);
            assert_relative_eq!(g, c * (9.0 * s / 32.0 - 3.0 * s.powi(3) / 64.0), max_relative = 1e-12);
            let want = r * (1.0 - 3.0 * r / (8.0 * a)) / (16.0 * PI * MU * a.powi(3));
            assert_relative_eq!(coupling(a, a, r, MU), want, max_relative = 1e-12);
        }
    }

    /// The grand matrix is symmetric: block (i, j) is the transpose of block (j, i), including the
    /// translation-rotation coupling with its asymmetric overlap scalars.
    #[test]
    fn blocks_are_transposes() {
        let (ai, aj) = (1.0, 2.2);
        for r in [0.5, 1.5, 2.5, 3.1, 8.0] {
            let d = Vector3::new(0.3, -0.8, 0.52).normalize() * r;
            let ij = pair_blocks(ai, aj, &d, MU);
            let ji = pair_blocks(aj, ai, &-d, MU);
            assert_relative_eq!(ij.tt, ji.tt.transpose(), max_relative = 1e-14);
            assert_relative_eq!(ij.rr, ji.rr.transpose(), max_relative = 1e-14);
            assert_relative_eq!(ij.tr, ji.rt.transpose(), max_relative = 1e-14, epsilon = 1e-300);
            assert_relative_eq!(ij.rt, ji.tr.transpose(), max_relative = 1e-14, epsilon = 1e-300);
        }
    }

    /// docs/physics.md §2 sign check: sphere j at the origin pushed down spins sphere i at +x with W_y < 0.
    #[test]
    fn coupling_sign() {
        let b = pair_blocks(1.0, 1.0, &Vector3::new(3.0, 0.0, 0.0), MU);
        let w = b.rt * Vector3::new(0.0, 0.0, -1.0);
        assert!(w.y < 0.0 && w.x == 0.0 && w.z == 0.0, "{w}");
    }
}
