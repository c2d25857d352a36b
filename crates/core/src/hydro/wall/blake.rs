//! The Rotne-Prager-Blake far field (docs/physics.md §10.1): free-space RPY plus, for each wall, the image
//! system of Blake (1971) with the Faxen operators of both spheres, `(1 + a_i^2/6 lap_x)(1 + a_j^2/6 lap_y) G`,
//! its curl for rotation, and the translation-rotation coupling (Swan & Brady 2007; the unequal-radius form
//! of the translational part as in Usabiaga et al.'s RigidMultiblobsWall source-target kernel). The rotation
//! of a sphere is half the curl of the flow at its centre with no Faxen term, so the rotational blocks carry
//! only the radius of the sphere the force acts on. Checked against finite differences of Blake's tensor.
//!
//! A sphere whose centre is closer to a wall than its radius (soft contact) is seen by the image terms as
//! touching it (`h = a`): the self mobility stays positive there (parallel `1/2`, normal `1/4` of the
//! bulk value) and the matrix positive definite (tested on random packings). With several walls each pair
//! takes the images of the wall nearest it and each sphere's own block superposes the walls' resistances
//! ([`RpyWalls::self_correction`]): an approximation (the images of images are dropped; adding every wall's
//! images is not positive definite), whose error at the centre of a channel is in docs/physics.md §10.1.

use super::super::far_field::FarField;
use super::super::mobility::assemble_blocks_lower;
use super::super::rpy::{pair_blocks, self_mobility, PairBlocks};
use crate::geometry::Plane;
use faer::MatMut;
use nalgebra::{Matrix3, Matrix6, Vector3};
use std::f64::consts::PI;

/// Free-space RPY corrected for no-slip walls. Positive definite, not divergence-free: the mobility
/// depends on each sphere's height, so Brownian schemes add `kT div M`.
#[derive(Clone, Debug)]
pub struct RpyWalls {
    walls: Vec<WallFrame>,
}

/// A wall's plane and an orthonormal right-handed frame `(t1, t2, n)`.
#[derive(Clone, Debug)]
struct WallFrame {
    plane: Plane,
    q: Matrix3<f64>,
}

impl RpyWalls {
    pub fn new(walls: &[Plane]) -> Self {
        RpyWalls { walls: walls.iter().map(|p| WallFrame { plane: p.clone(), q: frame(&p.normal) }).collect() }
    }
    pub fn walls(&self) -> impl Iterator<Item = &Plane> {
        self.walls.iter().map(|w| &w.plane)
    }

    /// What the walls add to the self mobility of a sphere of radius `a` at `x`. One wall: its image term.
    /// Several: the resistances superpose, `R = sum_w R_w - (W - 1) R_0` with `R_w` the self resistance near wall `w` alone and `R_0` the bulk one
    /// (the "linear superposition approximation" of channel experiments): positive definite however close
    /// the walls, where adding the walls' mobility corrections is not (a sphere touching one wall with a
    /// second 4 radii away would get a negative normal mobility).
    fn self_correction(&self, a: f64, x: &Vector3<f64>, mu: f64) -> Matrix6<f64> {
        let one = |w: &WallFrame, x: &Vector3<f64>| blocks6(&w.global(image_blocks(a, a, x, x, mu)));
        if self.walls.len() == 1 {
            return one(&self.walls[0], &self.walls[0].local(x, a));
        }
        let m0 = bulk_self(a, mu);
        let r0 = m0.try_inverse().expect("diagonal");
        let mut r = -r0 * (self.walls.len() as f64 - 1.0);
        for w in &self.walls {
            r += (m0 + one(w, &w.local(x, a))).try_inverse().expect("one wall's self mobility is positive definite");
        }
        r.try_inverse().expect("superposed resistances are positive definite") - m0
    }
}

impl WallFrame {
    /// A position in the wall's frame, the height at least the radius `a`.
    fn local(&self, x: &Vector3<f64>, a: f64) -> Vector3<f64> {
        let l = self.q.transpose() * (x - self.plane.point);
        Vector3::new(l.x, l.y, l.z.max(a))
    }
    /// Blocks in the wall's frame turned to the global one.
    fn global(&self, b: PairBlocks) -> PairBlocks {
        if self.q == Matrix3::identity() {
            return b;
        }
        let rot = |m: &Matrix3<f64>| self.q * m * self.q.transpose();
        PairBlocks { tt: rot(&b.tt), tr: rot(&b.tr), rt: rot(&b.rt), rr: rot(&b.rr) }
    }
}

/// The free-space self mobility of a sphere, 6x6.
pub(super) fn bulk_self(a: f64, mu: f64) -> Matrix6<f64> {
    let (ft, fr) = self_mobility(a, mu);
    Matrix6::from_diagonal(&nalgebra::Vector6::new(ft, ft, ft, fr, fr, fr))
}

/// The 6x6 `[[tt, tr], [rt, rr]]`.
pub(super) fn blocks6(b: &PairBlocks) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&b.tt);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&b.tr);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&b.rt);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&b.rr);
    m
}

/// Columns `(t1, t2, n)`, right-handed, for a unit `n`; the identity for `n = +z` (the common floor), whose
/// blocks then need no turning.
pub fn frame(n: &Vector3<f64>) -> Matrix3<f64> {
    let helper = if n.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let t1 = (helper - n * n.dot(&helper)).normalize();
    let t2 = n.cross(&t1);
    Matrix3::from_columns(&[t1, t2, *n])
}

impl FarField for RpyWalls {
    fn name(&self) -> &'static str {
        "rpy+walls"
    }
    fn assemble_lower(&self, m: MatMut<'_, f64>, positions: &[Vector3<f64>], radii: &[f64], mu: f64) {
        let own = |j: usize| bulk_self(radii[j], mu) + self.self_correction(radii[j], &positions[j], mu);
        let pair = |i: usize, j: usize| self.pair(radii[i], radii[j], &positions[i], &positions[j], mu);
        assemble_blocks_lower(m, positions.len(), own, pair);
    }
    fn divergence_free(&self) -> bool {
        false
    }
    fn pair(&self, ai: f64, aj: f64, xi: &Vector3<f64>, xj: &Vector3<f64>, mu: f64) -> PairBlocks {
        let free = pair_blocks(ai, aj, &(xi - xj), mu);
        // the wall nearest the pair (the sum of the two heights)
        let w = self
            .walls
            .iter()
            .min_by(|v, w| {
                let h = |w: &WallFrame| w.plane.height(xi) + w.plane.height(xj);
                h(v).total_cmp(&h(w))
            })
            .expect("at least one wall");
        let b = w.global(image_blocks(ai, aj, &w.local(xi, ai), &w.local(xj, aj), mu));
        PairBlocks { tt: free.tt + b.tt, tr: free.tr + b.tr, rt: free.rt + b.rt, rr: free.rr + b.rr }
    }
}

/// The wall's image correction to the mobility blocks coupling sphere `j` (radius `aj`, at `xj`) to sphere
/// `i` (radius `ai`, at `xi`), in the wall's frame (wall `z = 0`, fluid `z > 0`); `i = j` gives the self
/// correction.
pub fn image_blocks(ai: f64, aj: f64, xi: &Vector3<f64>, xj: &Vector3<f64>, mu: f64) -> PairBlocks {
    let c = 1.0 / (8.0 * PI * mu);
    PairBlocks {
        tt: translation(ai, aj, xi, xj) * c,
        rt: rotation_from_force(aj, xi, xj) * c,
        tr: rotation_from_force(ai, xj, xi).transpose() * c,
        rr: rotation_from_torque(xi, xj) * c,
    }
}

/// Image part of `(1 + a^2/6 lap_x)(1 + b^2/6 lap_y) G(x, y)` times `8 pi mu`: target radius `a` at `x`,
/// source radius `b` at `y`.
pub(crate) fn translation(a: f64, b: f64, x: &Vector3<f64>, y: &Vector3<f64>) -> Matrix3<f64> {
    let (x3, y3) = (x.z, y.z);
    let r = Vector3::new(x.x - y.x, x.y - y.y, x3 + y3);
    let r2 = r.norm_squared();
    let rn = r2.sqrt();
    let (r3, r5) = (r2 * rn, r2 * r2 * rn);
    let (r7, r9) = (r5 * r2, r5 * r2 * r2);
    let rz = r.z;
    let (fa, fb) = (2.0 * a * a / 3.0, 2.0 * b * b / 3.0);
    let fab = fa * b * b;
    let s2 = a * a + b * b;
    // Each term of the image system is a combination of five tensors: I, R R, R e, e R, e e (e the normal):
    // the image Stokeslet with its Faxen terms, twice the Stokes doublet and source dipole of Blake's
    // system, the target's (fa) and the source's (fb) Faxen Laplacians of them, and both (fab).
    let c_i = (1.0 + s2 / (3.0 * r2)) / rn + 2.0 * x3 * y3 / r3 - fa * 3.0 * rz * y3 / r5 - fb * 3.0 * rz * x3 / r5
        + fab * (-1.0 / r5 + 5.0 * rz * rz / r7);
    let c_rr = (1.0 - s2 / r2) / r3 - 6.0 * x3 * y3 / r5
        + fa * 15.0 * rz * y3 / r7
        + fb * 15.0 * rz * x3 / r7
        + fab * (5.0 / r7 - 35.0 * rz * rz / r9);
    let c_re = -2.0 * x3 / r3 + fa * 3.0 * (rz - y3) / r5 - fb * 3.0 * x3 / r5 + fab * 10.0 * rz / r7;
    let c_er = -2.0 * y3 / r3 - fa * 3.0 * y3 / r5 + fb * 3.0 * (rz - x3) / r5 + fab * 10.0 * rz / r7;
    let c_ee = -2.0 / rn - (fa + fb) / r3 - fab * 2.0 / r5;
    let e = |k: usize| if k == 2 { 1.0 } else { 0.0 };
    // the image reflects the source's normal component: -sum diag(1, 1, -1)
    Matrix3::from_fn(|l, m| {
        let v = if l == m { c_i } else { 0.0 }
            + c_rr * r[l] * r[m]
            + c_re * r[l] * e(m)
            + c_er * e(l) * r[m]
            + c_ee * e(l) * e(m);
        if m == 2 {
            v
        } else {
            -v
        }
    })
}

/// Image part of the rotation of a sphere at `x` per unit force on a sphere of radius `b` at `y`, times
/// `8 pi mu`: half the curl in `x` of `(1 + b^2/6 lap_y) G`.
fn rotation_from_force(b: f64, x: &Vector3<f64>, y: &Vector3<f64>) -> Matrix3<f64> {
    let r = Vector3::new(x.x - y.x, x.y - y.y, x.z + y.z);
    let inv = 1.0 / r.norm();
    let (inv2, b2) = (inv * inv, b * b);
    let inv4 = inv2 * inv2 * b2;
    let (ex, ey, ez) = (r.x * inv, r.y * inv, r.z * inv);
    let hh = y.z / r.z;
    let f1 = inv2;
    let f2 = 2.0 * (6.0 * hh * ez * ez * inv2 + (1.0 - 10.0 * ez * ez) * inv4);
    let f3 = -2.0 * ez * (3.0 * hh * inv2 - 5.0 * inv4);
    let f4 = -2.0 * ez * (hh * inv2 - inv4);
    -Matrix3::new(
        -f3 * ex * ey,
        f1 * ez - f3 * ey * ey + f4,
        -f1 * ey - f2 * ey - f3 * ey * ez,
        -f1 * ez + f3 * ex * ex - f4,
        f3 * ex * ey,
        f1 * ex + f2 * ex + f3 * ex * ez,
        f1 * ey,
        -f1 * ex,
        0.0,
    )
}

/// Image part of the rotation of a sphere at `x` per unit torque on a sphere at `y`, times `8 pi mu`.
fn rotation_from_torque(x: &Vector3<f64>, y: &Vector3<f64>) -> Matrix3<f64> {
    let r = Vector3::new(x.x - y.x, x.y - y.y, x.z + y.z);
    let inv = 1.0 / r.norm();
    let inv3 = inv * inv * inv;
    let (ex, ey, ez) = (r.x * inv, r.y * inv, r.z * inv);
    let f1 = 0.5 * (1.0 - 6.0 * ez * ez) * inv3;
    let f2 = -1.5 * inv3;
    let f3 = 3.0 * inv3 * ez;
    let f4 = 3.0 * inv3;
    Matrix3::new(
        f1 + f2 * ex * ex + f4 * ey * ey,
        (f2 - f4) * ex * ey,
        f2 * ex * ez,
        (f2 - f4) * ex * ey,
        f1 + f2 * ey * ey + f4 * ex * ex,
        f2 * ey * ez,
        f2 * ez * ex + f3 * ex,
        f2 * ez * ey + f3 * ey,
        f1 + f2 * ez * ez + f3 * ez,
    )
}

#[cfg(test)]
mod tests;
