//! The force-torque-stresslet grand mobility of two spheres at any separation, overlapping included, as
//! spherical means of the Oseen tensor (docs/physics.md §2.4).
//!
//! The RPY-level grand mobility is a Gram matrix: each generalised force of a sphere is a traction on its
//! surface (`F / (4 pi a^2)`, `3 T x n / (8 pi a^3)`, `3 S n / (4 pi a^3)`), each generalised velocity the
//! same weight read against the velocity field (the surface mean of `u`, and by the divergence theorem half
//! the ball mean of `curl u` and the ball mean of `sym grad u`), and the fluid between them is the Oseen
//! tensor `J = (I psi2 + grad grad psi4) / mu`, `psi2 = 1 / (4 pi r)`, `psi4 = -r / (8 pi)`. So every block is
//! a derivative of `Phi = (I Psi2 + grad grad Psi4) / mu`, with `Psi` the mean of `psi` over sphere `i`'s
//! surface or ball and sphere `j`'s. Those means of radial functions are exact piecewise polynomials
//! ([`Piecewise`]), whatever the sizes and the overlap, and the Gram form keeps the grand mobility positive
//! definite for every configuration of distinct spheres (Wajnryb, Mizerski, Zuk & Szymczak 2013 derive the
//! force-torque blocks and shear-disturbance tensors the same way). Outside contact the blocks are the
//! Faxen forms of [`super::stresslet`] and [`super::rpy`] (tested), so [`super::stresslet::strain_blocks`]
//! calls this only for overlapping pairs.

use super::piecewise::Piecewise;
use super::rpy::PairBlocks;
use super::stresslet::{basis, delta, levi, to_vector, Mat3x5, Mat5, StrainBlocks};
use nalgebra::{Matrix3, SMatrix, Vector3};
use std::f64::consts::PI;

/// How a sphere weights the velocity field: surface mean (translation) or ball mean (rotation, strain).
#[derive(Clone, Copy)]
enum Mean {
    Surface,
    Ball,
}

/// A radial function `g(r) = q(r) / r`, carried as the odd piecewise polynomial `q` (the form the means
/// keep: for radial `g` with `h(t) = t g(|t|)` and `H, H1, H2` its first three antiderivatives from 0,
/// the surface mean is `(H(r + a) - H(r - a)) / (2 a r)` and the ball mean
/// `3 [a (H1(r + a) + H1(r - a)) - H2(r + a) + H2(r - a)] / (2 a^3 r)`, both again odd over `r`).
struct Radial(Piecewise);

impl Radial {
    /// `psi2 = 1 / (4 pi r)`: `q = sign(r) / (4 pi)`.
    fn psi2() -> Self {
        let c = 1.0 / (4.0 * PI);
        Radial(Piecewise::new(vec![0.0], vec![vec![-c], vec![c]]))
    }

    /// `psi4 = -r / (8 pi)`: `q = -r |r| / (8 pi)`.
    fn psi4() -> Self {
        let c = 1.0 / (8.0 * PI);
        Radial(Piecewise::new(vec![0.0], vec![vec![0.0, 0.0, c], vec![0.0, 0.0, -c]]))
    }

    /// The mean over a sphere of radius `a` (its surface or its ball) centred at distance `r`.
    fn mean(&self, kind: Mean, a: f64) -> Self {
        let h = self.0.antiderivative();
        Radial(match kind {
            Mean::Surface => {
                let w = 1.0 / (2.0 * a);
                Piecewise::combine(&[(w, &h.shifted(a)), (-w, &h.shifted(-a))])
            }
            Mean::Ball => {
                let h1 = h.antiderivative();
                let h2 = h1.antiderivative();
                let w = 3.0 / (2.0 * a.powi(3));
                Piecewise::combine(&[
                    (w * a, &h1.shifted(a)),
                    (w * a, &h1.shifted(-a)),
                    (-w, &h2.shifted(a)),
                    (w, &h2.shifted(-a)),
                ])
            }
        })
    }

    /// `[g, D g, .., D^4 g]` at `r > 0`, `D = (1/r) d/dr`: the radial factors of the derivative tensors.
    fn derivatives(&self, r: f64) -> [f64; 5] {
        let k = self.0.piece(r);
        let (lo, hi) = self.0.interval(k);
        let mut q = self.0.coefficients(k).to_vec();
        // What rounding leaves of exact zeros, which high D-powers would amplify near r = 0: q is odd, so a
        // piece symmetric about 0 is an odd polynomial; elsewhere the exact zeros (q(0) = 0 where a piece
        // ends at 0, and the powers the means' smoothness forbids) come out 1e-17 of the largest coefficient.
        if lo < 0.0 && hi > 0.0 {
            q.iter_mut().step_by(2).for_each(|c| *c = 0.0);
        }
        let largest = q.iter().fold(0.0f64, |m, c| m.max(c.abs()));
        q.iter_mut().filter(|c| c.abs() < 1e-13 * largest).for_each(|c| *c = 0.0);
        let mut out = [0.0; 5];
        for (n, c) in q.iter().enumerate() {
            // c r^(n - 1), and D^k of r^p is p (p - 2) .. (p - 2k + 2) r^(p - 2k)
            let p = n as f64 - 1.0;
            let mut factor = *c;
            for (k, o) in out.iter_mut().enumerate() {
                *o += factor * r.powf(p - 2.0 * k as f64);
                factor *= p - 2.0 * k as f64;
            }
        }
        out
    }
}

/// Derivatives of one radial function at `x`: up to fourth order, from its `D`-factors.
struct Tensors {
    x: Vector3<f64>,
    f: [f64; 5],
}

impl Tensors {
    fn d0(&self) -> f64 {
        self.f[0]
    }
    fn d1(&self, a: usize) -> f64 {
        self.x[a] * self.f[1]
    }
    fn d2(&self, a: usize, b: usize) -> f64 {
        delta(a, b) * self.f[1] + self.x[a] * self.x[b] * self.f[2]
    }
    fn d3(&self, a: usize, b: usize, c: usize) -> f64 {
        let x = &self.x;
        (delta(a, b) * x[c] + delta(a, c) * x[b] + delta(b, c) * x[a]) * self.f[2] + x[a] * x[b] * x[c] * self.f[3]
    }
    fn d4(&self, a: usize, b: usize, c: usize, d: usize) -> f64 {
        let x = &self.x;
        let dd = delta(a, b) * delta(c, d) + delta(a, c) * delta(b, d) + delta(a, d) * delta(b, c);
        let dxx = delta(a, b) * x[c] * x[d]
            + delta(a, c) * x[b] * x[d]
            + delta(a, d) * x[b] * x[c]
            + delta(b, c) * x[a] * x[d]
            + delta(b, d) * x[a] * x[c]
            + delta(c, d) * x[a] * x[b];
        dd * self.f[2] + dxx * self.f[3] + x[a] * x[b] * x[c] * x[d] * self.f[4]
    }
}

/// `Phi = I Psi2 + grad grad Psi4` (viscosity and length scale 1) of one pair of means, and its derivatives.
struct Phi {
    psi2: Tensors,
    psi4: Tensors,
}

impl Phi {
    fn new(i: Mean, ai: f64, j: Mean, aj: f64, x: &Vector3<f64>) -> Self {
        let r = x.norm();
        let at = |psi: Radial| Tensors { x: *x, f: psi.mean(j, aj).mean(i, ai).derivatives(r) };
        Phi { psi2: at(Radial::psi2()), psi4: at(Radial::psi4()) }
    }
    /// `d_c Phi_ab` for every index, `[a][b][c]`.
    fn grads(&self) -> [[[f64; 3]; 3]; 3] {
        std::array::from_fn(|a| std::array::from_fn(|b| std::array::from_fn(|c| self.grad(a, b, c))))
    }
    /// `d_c d_d Phi_ab` for every index, `[a][b][c][d]`.
    fn hessians(&self) -> [[[[f64; 3]; 3]; 3]; 3] {
        std::array::from_fn(|a| {
            std::array::from_fn(|b| std::array::from_fn(|c| std::array::from_fn(|d| self.hess(a, b, c, d))))
        })
    }
    fn at(&self, a: usize, b: usize) -> f64 {
        delta(a, b) * self.psi2.d0() + self.psi4.d2(a, b)
    }
    /// `d_c Phi_ab`.
    fn grad(&self, a: usize, b: usize, c: usize) -> f64 {
        delta(a, b) * self.psi2.d1(c) + self.psi4.d3(a, b, c)
    }
    /// `d_c d_d Phi_ab`.
    fn hess(&self, a: usize, b: usize, c: usize, d: usize) -> f64 {
        delta(a, b) * self.psi2.d2(c, d) + self.psi4.d4(a, b, c, d)
    }
}

/// Every grand-mobility block by which sphere `j` (radius `aj`) acts on sphere `i` (radius `ai`) at
/// `rij = x_i - x_j`, for any separation: the force-torque blocks and the stresslet blocks.
pub fn grand_blocks(ai: f64, aj: f64, rij: &Vector3<f64>, mu: f64) -> (PairBlocks, StrainBlocks) {
    let p = Pair::new(ai, aj, rij);
    let ss = Phi::new(Mean::Surface, p.ai, Mean::Surface, p.aj, &p.x);
    let bs = Phi::new(Mean::Ball, p.ai, Mean::Surface, p.aj, &p.x).grads();
    let (sb, bb) = p.strain_means();
    let eps = levi;
    // U_a = Phi_ab F_b; U_a = -1/2 eps_bcd d_d Phi_ab T_c; W_a = 1/2 eps_acd d_c Phi_db F_b;
    // W_a = -1/4 eps_aef eps_bcd d_e d_d Phi_fb T_c
    let tt = Matrix3::from_fn(|a, b| ss.at(a, b));
    let tr = Matrix3::from_fn(|a, c| -0.5 * sum3(|b| sum3(|d| eps(b, c, d) * sb[a][b][d])));
    let rt = Matrix3::from_fn(|a, b| 0.5 * sum3(|c| sum3(|d| eps(a, c, d) * bs[d][b][c])));
    let rr = Matrix3::from_fn(|a, c| {
        -0.25 * sum3(|e| sum3(|f| eps(a, e, f) * sum3(|b| sum3(|d| eps(b, c, d) * bb[f][b][e][d]))))
    });
    let (s1, s2, s3) = p.scales(mu);
    (PairBlocks { tt: tt * s1, tr: tr * s2, rt: rt * s2, rr: rr * s3 }, p.strain_blocks(&sb, &bb, mu))
}

/// The stresslet blocks alone (what [`super::stresslet::strain_blocks`] needs for overlapping pairs).
pub fn strain_blocks(ai: f64, aj: f64, rij: &Vector3<f64>, mu: f64) -> StrainBlocks {
    let p = Pair::new(ai, aj, rij);
    let (sb, bb) = p.strain_means();
    p.strain_blocks(&sb, &bb, mu)
}

/// A pair in units of `a_i + a_j`, which keep the monomial coefficients of order one.
struct Pair {
    l: f64,
    ai: f64,
    aj: f64,
    x: Vector3<f64>,
}

type Grads = [[[f64; 3]; 3]; 3];
type Hessians = [[[[f64; 3]; 3]; 3]; 3];

fn sum3(f: impl Fn(usize) -> f64) -> f64 {
    f(0) + f(1) + f(2)
}

impl Pair {
    fn new(ai: f64, aj: f64, rij: &Vector3<f64>) -> Self {
        let l = ai + aj;
        // coincident centres: the limit along an arbitrary line (the blocks are continuous there)
        let x = if rij.norm() > 1e-9 * l { rij / l } else { Vector3::new(0.0, 0.0, 1e-9) };
        Pair { l, ai: ai / l, aj: aj / l, x }
    }

    /// `1/(mu l)`, `1/(mu l^2)`, `1/(mu l^3)`: the units of blocks with 0, 1 and 2 derivatives of `Phi`.
    fn scales(&self, mu: f64) -> (f64, f64, f64) {
        (1.0 / (mu * self.l), 1.0 / (mu * self.l * self.l), 1.0 / (mu * self.l.powi(3)))
    }

    /// Surface-ball gradients and ball-ball Hessians of `Phi`.
    fn strain_means(&self) -> (Grads, Hessians) {
        let sb = Phi::new(Mean::Surface, self.ai, Mean::Ball, self.aj, &self.x).grads();
        let bb = Phi::new(Mean::Ball, self.ai, Mean::Ball, self.aj, &self.x).hessians();
        (sb, bb)
    }

    /// A stresslet `S_bc` drives `u_a = -d_c Phi_ab S_bc`; `U` reads it, `W` as `curl / 2`, `E` as `sym grad`.
    fn strain_blocks(&self, sb: &Grads, bb: &Hessians, mu: f64) -> StrainBlocks {
        let mut us = Mat3x5::zeros();
        let mut ws = Mat3x5::zeros();
        let mut es = Mat5::zeros();
        for (m, s) in basis().iter().enumerate() {
            // d_e u_f of the stresslet flow
            let grad = Matrix3::from_fn(|f, e| -sum3(|b| sum3(|c| bb[f][b][e][c] * s[(b, c)])));
            for a in 0..3 {
                us[(a, m)] = -sum3(|b| sum3(|c| sb[a][b][c] * s[(b, c)]));
                ws[(a, m)] = 0.5 * sum3(|e| sum3(|f| levi(a, e, f) * grad[(f, e)]));
            }
            es.set_column(m, &SMatrix::<f64, 5, 1>::from(to_vector(&(0.5 * (grad + grad.transpose())))));
        }
        let (_, s2, s3) = self.scales(mu);
        StrainBlocks { us: us * s2, ws: ws * s3, es: es * s3 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::rpy::{pair_blocks, self_mobility};
    use crate::hydro::stresslet::{self_strain_mobility, strain_blocks};
    use approx::assert_relative_eq;

    const MU: f64 = 1.3e-3;

    fn direction() -> Vector3<f64> {
        Vector3::new(0.3, -0.8, 0.52).normalize()
    }

    /// Apart, the means are the Faxen forms of `rpy` and `stresslet` (independent derivations); overlapping,
    /// the force-torque blocks are Zuk et al.'s closed forms.
    #[test]
    fn the_means_reproduce_the_faxen_and_overlap_forms() {
        for (ai, aj) in [(1.0f64, 1.0f64), (1.0, 2.3), (2.3, 1.0), (0.2, 1.0)] {
            let scale = |p: i32| 1.0 / (MU * (ai + aj).powi(p));
            for s in [0.05, 0.3, 0.6, 0.95, 1.2, 2.0, 5.0] {
                let rij = direction() * s * (ai + aj);
                let (p, q) = grand_blocks(ai, aj, &rij, MU);
                let want = pair_blocks(ai, aj, &rij, MU);
                let tol = 1e-12;
                assert_relative_eq!(p.tt, want.tt, epsilon = tol * scale(1));
                assert_relative_eq!(p.tr, want.tr, epsilon = tol * scale(2));
                assert_relative_eq!(p.rt, want.rt, epsilon = tol * scale(2));
                assert_relative_eq!(p.rr, want.rr, epsilon = tol * scale(3));
                if s >= 1.0 {
                    let want = strain_blocks(ai, aj, &rij, MU);
                    assert_relative_eq!(q.us, want.us, epsilon = tol * scale(2));
                    assert_relative_eq!(q.ws, want.ws, epsilon = tol * scale(3));
                    assert_relative_eq!(q.es, want.es, epsilon = tol * scale(3));
                }
            }
        }
    }

    /// The stresslet blocks are continuous where spheres touch: the means just inside contact against the
    /// Faxen forms at contact.
    #[test]
    fn stresslet_blocks_are_continuous_at_contact() {
        for (ai, aj) in [(1.0f64, 1.0f64), (1.0, 2.3), (0.2, 1.0)] {
            let e = direction();
            let inside = grand_blocks(ai, aj, &(e * (ai + aj) * (1.0 - 1e-10)), MU).1;
            let at = strain_blocks(ai, aj, &(e * (ai + aj)), MU);
            let tol = 1e-8 / (MU * (ai + aj).powi(3));
            assert_relative_eq!(inside.us, at.us, epsilon = tol * (ai + aj));
            assert_relative_eq!(inside.ws, at.ws, epsilon = tol);
            assert_relative_eq!(inside.es, at.es, epsilon = tol);
        }
    }

    /// Two coincident equal spheres are one sphere: the blocks tend to its self mobilities.
    #[test]
    fn coincident_equal_spheres_tend_to_the_self_mobility() {
        let a = 1.7;
        for s in [1e-3, 1e-6] {
            let (p, q) = grand_blocks(a, a, &(direction() * s * a), MU);
            let (mt, mr) = self_mobility(a, MU);
            let tol = 10.0 * s;
            assert_relative_eq!(p.tt, Matrix3::identity() * mt, epsilon = tol * mt);
            assert_relative_eq!(p.rr, Matrix3::identity() * mr, epsilon = tol * mr);
            assert!(p.tr.norm() < tol * mt / a && q.us.norm() < tol * mt / a && q.ws.norm() < tol * mr);
            assert_relative_eq!(q.es, Mat5::identity() * self_strain_mobility(a, MU), epsilon = tol * mr);
        }
    }

    /// The Gram form: the blocks of `j` on `i` are the transposes of those of `i` on `j`.
    #[test]
    fn blocks_are_symmetric_between_the_pair() {
        let (ai, aj) = (1.0, 2.3);
        let rij = direction() * 1.9;
        let (p, q) = grand_blocks(ai, aj, &rij, MU);
        let (pt, qt) = grand_blocks(aj, ai, &-rij, MU);
        let tol = |m: f64| 1e-12 * m;
        assert_relative_eq!(p.tt, pt.tt.transpose(), epsilon = tol(p.tt.norm()));
        assert_relative_eq!(p.tr, pt.rt.transpose(), epsilon = tol(p.tr.norm()));
        assert_relative_eq!(p.rr, pt.rr.transpose(), epsilon = tol(p.rr.norm()));
        assert_relative_eq!(q.es, qt.es.transpose(), epsilon = tol(q.es.norm()));
    }
}
