//! Near-field pair corrections (docs/physics.md §3): `R2B_exact - R2B_inf` for `rpy+lubrication` (Stokesian
//! dynamics), and the singular lubrication terms only for the pairwise `lubrication` model.

use super::rpy::{cross_matrix, pair_blocks, self_mobility};
use super::twobody::table::{PairTable, XI_MIN};
use super::twobody::Scalars;
use super::PairCorrection;
use nalgebra::{Matrix3, SMatrix, Vector3};
use std::collections::HashMap;
use std::f64::consts::PI;
use std::sync::{Arc, RwLock};

pub type Mat12 = SMatrix<f64, 12, 12>;

/// Which pair correction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Baseline {
    /// `R2B_exact - R2B_inf`, the inverse of the pair's RPY mobility subtracted so that no far-field
    /// part is counted twice (`rpy+lubrication`).
    RpyPair,
    /// The relative part ([`relative_part`]) of `R2B_exact - R2B_inf` with `R2B_inf` the force-torque friction
    /// of the pair's stresslet-level grand mobility ([`super::stokesian::pair_far_resistance`]), for
    /// `stokesian`: the pair's relative motions are exact, its rigid motions are the far field's (docs/physics.md
    /// §2.3: added pairwise, their correction overshoots compact clusters by 5-11 %).
    FtsPair,
    /// Only the singular near-contact terms (`1/xi` squeeze, `log(1/xi)` shear and rotation), added to the
    /// isolated spheres' Stokes drag, as in Ball & Melrose (1997) and LF-DEM (Mari et al. 2014): the
    /// `lubrication` model, an approximation for dense non-Brownian packings. Each pair's matrix is positive
    /// semi-definite (the log-term coefficients form a PSD matrix for every size ratio, checked in the
    /// tests), so `R` is positive definite for any packing. The full pairwise `R2B_exact - R_self` is not:
    /// its far-field parts are negative for co-moving spheres, and a 4 x 4 x 3 lattice with gaps of 1e-4 a
    /// already makes it indefinite. To be continuous at the cutoff `xi_c` the terms use `1/xi - 1/xi_c` and
    /// `ln(xi_c / xi)`.
    SelfOnly,
}

/// Parameters of the near-field model (scene keys `hydrodynamics.roughness`, `hydrodynamics.lubrication_cutoff`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LubricationParams {
    /// Smallest gap seen by the resistance functions, in units of the mean radius: `xi_eff = max(xi, roughness)`
    /// with `xi = 2 h / (a_i + a_j)`; also used for overlapping spheres (docs/physics.md §3).
    pub roughness: f64,
    /// Largest gap `xi` at which a pair is corrected; beyond it the correction is dropped. The dropped
    /// correction decays like `r^-4`: at the default `xi = 4` (`r = 6 a` for equal spheres) it is 3.4e-3 of
    /// the Stokes drag in the translational self term, at `xi = 2` it is 2e-2.
    pub cutoff: f64,
}

impl Default for LubricationParams {
    fn default() -> Self {
        LubricationParams { roughness: 1e-3, cutoff: 4.0 }
    }
}

/// Scalars for size ratio `lambda`, from tables built on first use (one per distinct ratio).
pub struct ScalarCache {
    tables: RwLock<HashMap<u64, Arc<PairTable>>>,
}

impl Default for ScalarCache {
    fn default() -> Self {
        ScalarCache { tables: RwLock::new(HashMap::new()) }
    }
}

impl ScalarCache {
    pub fn table(&self, lambda: f64) -> Arc<PairTable> {
        let key = lambda.to_bits();
        if let Some(t) = self.tables.read().unwrap_or_else(|e| e.into_inner()).get(&key) {
            return t.clone();
        }
        let t = Arc::new(PairTable::new(lambda));
        self.tables.write().unwrap_or_else(|e| e.into_inner()).insert(key, t.clone());
        t
    }
    pub fn scalars(&self, lambda: f64, xi: f64) -> Scalars {
        self.table(lambda).at(xi)
    }
}

fn axial(x: f64, y: f64, ddt: &Matrix3<f64>) -> Matrix3<f64> {
    ddt * x + (Matrix3::identity() - ddt) * y
}

fn put(m: &mut Mat12, r: usize, c: usize, b: &Matrix3<f64>) {
    m.fixed_view_mut::<3, 3>(r, c).copy_from(b);
}

/// The 11 and 12 blocks `(A11, A12, B11, B12, C11, C12)` of sphere 1 (radius `a1`) next to sphere 2,
/// `d` the unit vector from 1 to 2 (docs/physics.md §3.1, Kim & Karrila scaling).
fn blocks(a1: f64, d: &Vector3<f64>, s: &Scalars, mu: f64) -> [Matrix3<f64>; 6] {
    let ddt = d * d.transpose();
    let eps_d = -cross_matrix(d); // (eps . d) w = w x d
    let (ka, kb, kc) = (6.0 * PI * mu * a1, 4.0 * PI * mu * a1 * a1, 8.0 * PI * mu * a1.powi(3));
    [
        axial(s.xa11, s.ya11, &ddt) * ka,
        axial(s.xa12, s.ya12, &ddt) * ka,
        eps_d * (kb * s.yb11),
        eps_d * (kb * s.yb12),
        axial(s.xc11, s.yc11, &ddt) * kc,
        axial(s.xc12, s.yc12, &ddt) * kc,
    ]
}

/// The exact 12x12 resistance of an isolated pair, rows `(F_i, T_i, F_j, T_j)` (forces on the fluid),
/// columns `(U_i, W_i, U_j, W_j)`, `rij = x_i - x_j`, at regularised gap `xi` (docs/physics.md §3).
pub fn exact_pair(cache: &ScalarCache, ai: f64, aj: f64, rij: &Vector3<f64>, xi: f64, mu: f64) -> Mat12 {
    assemble(ai, aj, rij, &cache.scalars(aj / ai, xi), &cache.scalars(ai / aj, xi), mu)
}

/// The 12x12 pair resistance from the scalars of sphere i (`si`, ratio `a_j/a_i`) and of sphere j
/// (`sj`, ratio `a_i/a_j`), ordering of [`exact_pair`].
pub fn assemble(ai: f64, aj: f64, rij: &Vector3<f64>, si: &Scalars, sj: &Scalars, mu: f64) -> Mat12 {
    let d = -rij.normalize();
    let [a11, a12, b11, b12, c11, c12] = blocks(ai, &d, si, mu);
    let [a22, a21, b22, b21, c22, c21] = blocks(aj, &-d, sj, mu);
    let mut m = Mat12::zeros();
    put(&mut m, 0, 0, &a11);
    put(&mut m, 0, 3, &b11.transpose());
    put(&mut m, 0, 6, &a12);
    put(&mut m, 0, 9, &b21.transpose());
    put(&mut m, 3, 0, &b11);
    put(&mut m, 3, 3, &c11);
    put(&mut m, 3, 6, &b12);
    put(&mut m, 3, 9, &c12);
    put(&mut m, 6, 0, &a21);
    put(&mut m, 6, 3, &b12.transpose());
    put(&mut m, 6, 6, &a22);
    put(&mut m, 6, 9, &b22.transpose());
    put(&mut m, 9, 0, &b21);
    put(&mut m, 9, 3, &c21);
    put(&mut m, 9, 6, &b22);
    put(&mut m, 9, 9, &c22);
    m
}

/// The 12x12 RPY mobility of the isolated pair (§2), same ordering.
pub fn rpy_pair_mobility(ai: f64, aj: f64, rij: &Vector3<f64>, mu: f64) -> Mat12 {
    let (ti, ri) = self_mobility(ai, mu);
    let (tj, rj) = self_mobility(aj, mu);
    let id = Matrix3::identity();
    let ij = pair_blocks(ai, aj, rij, mu);
    let ji = pair_blocks(aj, ai, &-rij, mu);
    let mut m = Mat12::zeros();
    put(&mut m, 0, 0, &(id * ti));
    put(&mut m, 3, 3, &(id * ri));
    put(&mut m, 6, 6, &(id * tj));
    put(&mut m, 9, 9, &(id * rj));
    put(&mut m, 0, 6, &ij.tt);
    put(&mut m, 0, 9, &ij.tr);
    put(&mut m, 3, 6, &ij.rt);
    put(&mut m, 3, 9, &ij.rr);
    put(&mut m, 6, 0, &ji.tt);
    put(&mut m, 6, 3, &ji.tr);
    put(&mut m, 9, 0, &ji.rt);
    put(&mut m, 9, 3, &ji.rr);
    m
}

/// The singular near-contact parts of the scalars for ratio `lambda`, with `p1` in place of `1/xi` and
/// `p2` in place of `ln(1/xi)` (docs/physics.md §3.1; the `xi log(1/xi)` and O(1) terms dropped).
pub fn singular_terms(lambda: f64, p1: f64, p2: f64) -> Scalars {
    let g = crate::hydro::twobody::functions::singular(lambda);
    Scalars {
        xa11: g[0][0] * p1 + g[0][1] * p2,
        xa12: g[1][0] * p1 + g[1][1] * p2,
        ya11: g[2][1] * p2,
        ya12: g[3][1] * p2,
        yb11: g[4][1] * p2,
        yb12: g[5][1] * p2,
        xc11: 0.0,
        xc12: 0.0,
        yc11: g[8][1] * p2,
        yc12: g[9][1] * p2,
    }
}

/// The resistance scalars of the inverted RPY pair mobility, for sphere i and for sphere j (ratios
/// `a_j/a_i` and `a_i/a_j`), so that `assemble(.., &si, &sj, ..)` is `R2B_inf`. In the frame of the line
/// of centres the 12x12 inverse splits into 2x2 (axial translation, axial rotation) and 4x4 (transverse
/// translation with rotation) blocks, which are inverted here instead of the whole matrix.
pub fn rpy_pair_scalars(ai: f64, aj: f64, r: f64, mu: f64) -> Option<(Scalars, Scalars)> {
    // canonical frame: sphere j at +x from sphere i, so d = +x
    let m = rpy_pair_mobility(ai, aj, &Vector3::new(-r, 0.0, 0.0), mu);
    let sub2 = |a: usize, b: usize| nalgebra::Matrix2::new(m[(a, a)], m[(a, b)], m[(b, a)], m[(b, b)]).try_inverse();
    let ax = sub2(0, 6)?;
    let rot = sub2(3, 9)?;
    let idx = [1, 7, 5, 11]; // U_iy, U_jy, W_iz, W_jz
    let tr = nalgebra::Matrix4::from_fn(|k, l| m[(idx[k], idx[l])]).try_inverse()?;
    let k = |a: f64| (6.0 * PI * mu * a, 4.0 * PI * mu * a * a, 8.0 * PI * mu * a.powi(3));
    let ((kai, kbi, kci), (kaj, kbj, kcj)) = (k(ai), k(aj));
    // (eps . d) w = w x d: with d = +x the (z, y) entry of B is -Y^B for sphere i, +Y^B for sphere j (d = -x)
    let si = Scalars {
        xa11: ax[(0, 0)] / kai,
        xa12: ax[(0, 1)] / kai,
        ya11: tr[(0, 0)] / kai,
        ya12: tr[(0, 1)] / kai,
        yb11: -tr[(2, 0)] / kbi,
        yb12: -tr[(2, 1)] / kbi,
        xc11: rot[(0, 0)] / kci,
        xc12: rot[(0, 1)] / kci,
        yc11: tr[(2, 2)] / kci,
        yc12: tr[(2, 3)] / kci,
    };
    let sj = Scalars {
        xa11: ax[(1, 1)] / kaj,
        xa12: ax[(1, 0)] / kaj,
        ya11: tr[(1, 1)] / kaj,
        ya12: tr[(1, 0)] / kaj,
        yb11: tr[(3, 1)] / kbj,
        yb12: tr[(3, 0)] / kbj,
        xc11: rot[(1, 1)] / kcj,
        xc12: rot[(1, 0)] / kcj,
        yc11: tr[(3, 3)] / kcj,
        yc12: tr[(3, 2)] / kcj,
    };
    Some((si, sj))
}

fn minus(a: &Scalars, b: &Scalars) -> Scalars {
    let (x, y) = (a.to_array(), b.to_array());
    Scalars::from_array(std::array::from_fn(|k| x[k] - y[k]))
}

/// The projector `P` off the six rigid motions of the pair (translations, and rotations about the midpoint
/// of the centres), orthogonal in the metric that weighs each sphere by its size (`a_i` per velocity component,
/// `a_i^3` per angular velocity component, as its Stokes friction scales), and the scaling `s_k` of each of the
/// 12 coordinates that makes that metric Euclidean (`v_s = v / s`). Weighting by size makes a small sphere
/// moving past a large one a relative motion, as it is hydrodynamically (with equal weights half of it would
/// count as rigid: its spin near a sphere ten times larger came out 4x too fast); for equal spheres it is the
/// metric `|U|^2 + a^2 |W|^2`.
fn rigid_projector(ai: f64, aj: f64, rij: &Vector3<f64>) -> (Mat12, [f64; 12]) {
    let weight = |k: usize| {
        let a = if k < 6 { ai } else { aj };
        if k % 6 < 3 {
            a
        } else {
            a.powi(3)
        }
    };
    let s: [f64; 12] = std::array::from_fn(|k| 1.0 / weight(k).sqrt());
    // rigid modes, unscaled: translation e_m; rotation w_m about the midpoint; then scaled
    let mut q = SMatrix::<f64, 12, 6>::zeros();
    let (xi, xj) = (0.5 * rij, -0.5 * rij);
    for m in 0..3 {
        q[(m, m)] = 1.0;
        q[(6 + m, m)] = 1.0;
        let w = Vector3::ith(m, 1.0);
        let (ui, uj) = (w.cross(&xi), w.cross(&xj));
        for k in 0..3 {
            q[(k, 3 + m)] = ui[k];
            q[(6 + k, 3 + m)] = uj[k];
        }
        q[(3 + m, 3 + m)] = 1.0;
        q[(9 + m, 3 + m)] = 1.0;
    }
    for k in 0..12 {
        for m in 0..6 {
            q[(k, m)] /= s[k];
        }
    }
    let basis = q.qr().q();
    (Mat12::identity() - basis * basis.transpose(), s)
}

/// `P C P` with [`rigid_projector`]'s `P`, in unscaled coordinates. For every relative motion `v`,
/// `v^T (P C P) v = v^T C v`; for every rigid motion it is zero. Symmetric if `C` is.
pub fn relative_part(c: &Mat12, ai: f64, aj: f64, rij: &Vector3<f64>) -> Mat12 {
    let (p, s) = rigid_projector(ai, aj, rij);
    let scaled = Mat12::from_fn(|k, l| s[k] * c[(k, l)] * s[l]);
    let projected = p * scaled * p;
    Mat12::from_fn(|k, l| projected[(k, l)] / (s[k] * s[l]))
}

/// The generalised velocity `v` (12: `U_i, W_i, U_j, W_j`) without its rigid part: the columns of
/// [`relative_part`] act on it, so `relative_part(C) v = relative_force(C relative_velocity(v))`.
pub fn relative_velocity(v: &SMatrix<f64, 12, 1>, ai: f64, aj: f64, rij: &Vector3<f64>) -> SMatrix<f64, 12, 1> {
    let (p, s) = rigid_projector(ai, aj, rij);
    let scaled = SMatrix::<f64, 12, 1>::from_fn(|k, _| v[k] / s[k]);
    let projected = p * scaled;
    SMatrix::from_fn(|k, _| projected[k] * s[k])
}

/// The generalised force `f` (12: `F_i, T_i, F_j, T_j`) without its rigid part, as [`relative_part`] leaves
/// a matrix's rows: it does no work on any rigid motion of the pair.
pub fn relative_force(f: &SMatrix<f64, 12, 1>, ai: f64, aj: f64, rij: &Vector3<f64>) -> SMatrix<f64, 12, 1> {
    let (p, s) = rigid_projector(ai, aj, rij);
    let scaled = SMatrix::<f64, 12, 1>::from_fn(|k, _| s[k] * f[k]);
    let projected = p * scaled;
    SMatrix::from_fn(|k, _| projected[k] / s[k])
}

/// The lubrication pair correction, registered as a [`PairCorrection`].
pub struct Lubrication {
    pub params: LubricationParams,
    pub baseline: Baseline,
    cache: ScalarCache,
}

impl Lubrication {
    pub fn new(params: LubricationParams, baseline: Baseline) -> Self {
        Lubrication { params, baseline, cache: ScalarCache::default() }
    }

    /// Regularised gap `xi_eff = max(2 h / (a_i + a_j), roughness)`.
    pub fn gap(&self, ai: f64, aj: f64, r: f64) -> f64 {
        (2.0 * (r - ai - aj) / (ai + aj)).max(self.params.roughness).max(XI_MIN)
    }

    /// `stokesian` (`FtsPair`) only: the whole stresslet-level correction `R2B_exact - R2B_far` (22x22, layout
    /// of [`super::strain_pair`]) of a pair within the cutoff; its strain rows and columns give the strain force
    /// and the stresslets.
    fn stresslet_level(&self, ai: f64, aj: f64, rij: &Vector3<f64>, mu: f64) -> Option<super::stokesian::Mat22> {
        let r = rij.norm();
        let xi = self.gap(ai, aj, r);
        if self.baseline != Baseline::FtsPair || xi > self.params.cutoff || r == 0.0 {
            return None;
        }
        let exact = super::strain_pair::exact_pair_fts(&self.cache, ai, aj, rij, xi, mu);
        Some(exact - super::stokesian::pair_grand_mobility(ai, aj, rij, mu).cholesky()?.inverse())
    }

    pub fn cache(&self) -> &ScalarCache {
        &self.cache
    }
}

impl PairCorrection for Lubrication {
    fn cutoff(&self, ai: f64, aj: f64) -> f64 {
        0.5 * (ai + aj) * (2.0 + self.params.cutoff)
    }

    /// `stokesian` only: the relative part of `(R2B_exact - R2B_far)_FE [e_i; e_j]`, the stresslet-level
    /// correction's force from the ambient strains, consistent with the relative-motion near field.
    fn strain_force(
        &self,
        ai: f64,
        aj: f64,
        rij: &Vector3<f64>,
        mu: f64,
        ei: &[f64; 5],
        ej: &[f64; 5],
    ) -> Option<[f64; 12]> {
        let d = self.stresslet_level(ai, aj, rij, mu)?;
        let e = SMatrix::<f64, 10, 1>::from_iterator(ei.iter().chain(ej).copied());
        let f = relative_force(&(d.fixed_view::<12, 10>(0, 12) * e), ai, aj, rij);
        Some(std::array::from_fn(|k| f[k]))
    }

    /// `stokesian` only: `-(R2B_exact - R2B_far)_SU P v + (R2B_exact - R2B_far)_SE [e_i; e_j]`, the particle
    /// sign of the grand resistance's stresslet row, with the velocity side projected off the pair's rigid
    /// motions as the force-velocity correction is (so the corrected grand resistance stays symmetric).
    fn stresslet(
        &self,
        ai: f64,
        aj: f64,
        rij: &Vector3<f64>,
        mu: f64,
        v: &[f64; 12],
        ei: &[f64; 5],
        ej: &[f64; 5],
    ) -> Option<[f64; 10]> {
        let d = self.stresslet_level(ai, aj, rij, mu)?;
        let v = relative_velocity(&SMatrix::<f64, 12, 1>::from_column_slice(v), ai, aj, rij);
        let e = SMatrix::<f64, 10, 1>::from_iterator(ei.iter().chain(ej).copied());
        let s = d.fixed_view::<10, 10>(12, 12) * e - d.fixed_view::<10, 12>(12, 0) * v;
        Some(std::array::from_fn(|k| s[k]))
    }

    fn correction(&self, ai: f64, aj: f64, rij: &Vector3<f64>, mu: f64) -> Option<[[f64; 12]; 12]> {
        let r = rij.norm();
        let xi = self.gap(ai, aj, r);
        if xi > self.params.cutoff || r == 0.0 {
            return None;
        }
        let d = match self.baseline {
            Baseline::RpyPair => {
                let (ri, rj) = rpy_pair_scalars(ai, aj, r, mu)?;
                let (ei, ej) = (self.cache.scalars(aj / ai, xi), self.cache.scalars(ai / aj, xi));
                assemble(ai, aj, rij, &minus(&ei, &ri), &minus(&ej, &rj), mu)
            }
            Baseline::FtsPair => {
                let far = super::stokesian::pair_far_resistance(ai, aj, rij, mu)?;
                relative_part(&(exact_pair(&self.cache, ai, aj, rij, xi, mu) - far), ai, aj, rij)
            }
            Baseline::SelfOnly => {
                let c = self.params.cutoff;
                let (p1, p2) = (1.0 / xi - 1.0 / c, (c / xi).ln());
                assemble(ai, aj, rij, &singular_terms(aj / ai, p1, p2), &singular_terms(ai / aj, p1, p2), mu)
            }
        };
        Some(std::array::from_fn(|k| std::array::from_fn(|l| d[(k, l)])))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_pair_is_symmetric_positive_definite() {
        let cache = ScalarCache::default();
        for (ai, aj) in [(1.0, 1.0), (1.0, 2.0), (3.0, 0.7)] {
            for xi in [1e-4, 0.05, 0.5, 1.5] {
                let r = 0.5 * (ai + aj) * (2.0 + xi);
                let rij = Vector3::new(0.3, -0.5, 0.8).normalize() * r;
                let m = exact_pair(&cache, ai, aj, &rij, xi, 1.0);
                let asym = (m - m.transpose()).abs().max() / m.abs().max();
                assert!(asym < 1e-7, "asymmetry {asym:e} for ({ai}, {aj}) at xi = {xi}");
                assert!(m.symmetric_eigenvalues().min() > 0.0);
            }
        }
    }

    /// The block-wise scalar inversion reproduces the full 12x12 inverse of the RPY pair mobility.
    #[test]
    fn rpy_pair_scalars_invert_the_pair_mobility() {
        for (ai, aj, r) in [(1.0, 1.0, 2.05), (1.0, 2.5, 4.0), (3.0, 0.7, 3.5), (1.0, 1.0, 1.5)] {
            let rij = Vector3::new(0.3, -0.5, 0.8).normalize() * r;
            let (si, sj) = rpy_pair_scalars(ai, aj, r, 1.0).expect("invertible");
            let blockwise = assemble(ai, aj, &rij, &si, &sj, 1.0);
            let full = rpy_pair_mobility(ai, aj, &rij, 1.0).try_inverse().expect("inv");
            let err = (blockwise - full).abs().max() / full.abs().max();
            assert!(err < 1e-12, "({ai}, {aj}, {r}): {err:e}");
        }
    }

    /// The singular terms of every pair are positive semi-definite, whatever the size ratio.
    #[test]
    fn singular_terms_are_positive_semidefinite() {
        for lambda in [0.1, 0.3, 1.0, 2.5, 10.0] {
            let rij = Vector3::new(0.2, -0.9, 0.4).normalize() * (1.0 + lambda) * 1.01;
            let m = assemble(
                1.0,
                lambda,
                &rij,
                &singular_terms(lambda, 10.0, 3.0),
                &singular_terms(1.0 / lambda, 10.0, 3.0),
                1.0,
            );
            let min = m.symmetric_eigenvalues().min();
            assert!(min > -1e-12 * m.abs().max(), "lambda {lambda}: eigenvalue {min:e}");
        }
    }

    /// Far apart the exact pair resistance tends to the inverse RPY pair mobility: the correction decays like
    /// r^-4, and at the default cutoff (xi = 4, r = 6a for equal spheres) it is 3.4e-3 of the Stokes drag.
    #[test]
    fn correction_decays_like_r4() {
        let cache = ScalarCache::default();
        let size = |xi: f64| {
            let r = 2.0 + xi;
            let rij = Vector3::new(r, 0.0, 0.0);
            let d = exact_pair(&cache, 1.0, 1.0, &rij, xi, 1.0)
                - rpy_pair_mobility(1.0, 1.0, &rij, 1.0).try_inverse().expect("inv");
            d.abs().max() / (6.0 * PI)
        };
        let (n4, n8) = (size(4.0), size(8.0));
        assert!((3.0e-3..4.0e-3).contains(&n4), "correction at the default cutoff: {n4:e}");
        let ratio = n8 / n4;
        let r4 = (6.0f64 / 10.0).powi(4);
        assert!(ratio > 0.5 * r4 && ratio < 2.0 * r4, "decay from r = 6a to 10a: {ratio} (r^-4: {r4})");
    }
}
