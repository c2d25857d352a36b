//! What the hydrodynamics adds to `R = M_inf^-1` (docs/physics.md §3, §9, §10): pair corrections (the
//! exact two-sphere near field), one-body corrections (a sphere near a wall) and excluded pairs (members of
//! one rigid body), and how they are added into the lower triangle of `R`.

use crate::flow::Flow;
use crate::geometry::CellList;
use crate::system::System;
use faer::Mat;
use nalgebra::Vector3;
use std::sync::Arc;

/// A pairwise near-field correction `R2B_exact - R2B_inf` (docs/physics.md §3), added into `R` after the
/// inversion of `M_inf`. This is the hook where lubrication enters; `rpy` alone registers none.
pub trait PairCorrection: Send + Sync {
    /// Largest centre distance at which the correction of spheres of radii `ai`, `aj` is not negligible, m.
    fn cutoff(&self, ai: f64, aj: f64) -> f64;
    /// The 12x12 correction for the pair, rows and columns ordered `(F_i, T_i, F_j, T_j)`,
    /// with `rij = x_i - x_j`; `None` where it is negligible.
    fn correction(&self, ai: f64, aj: f64, rij: &Vector3<f64>, mu: f64) -> Option<[[f64; 12]; 12]>;
    /// The force (12: `F_i, T_i, F_j, T_j`) the correction adds when the ambient flow strains at rates `ei`, `ej`
    /// at the two spheres (5-vectors of `stresslet`); `None` for a force-torque-level correction or where it
    /// is negligible.
    fn strain_force(
        &self,
        _ai: f64,
        _aj: f64,
        _rij: &Vector3<f64>,
        _mu: f64,
        _ei: &[f64; 5],
        _ej: &[f64; 5],
    ) -> Option<[f64; 12]> {
        None
    }
    /// The particles' stresslets (10: `S_i, S_j`, 5-vectors of `stresslet`) the correction adds when the pair
    /// moves at `v = (U - U_inf, W - Omega_inf)` (12: `i`, then `j`) in ambient strains `ei`, `ej`; `None` for
    /// a force-torque-level correction or where it is negligible.
    #[allow(clippy::too_many_arguments)]
    fn stresslet(
        &self,
        _ai: f64,
        _aj: f64,
        _rij: &Vector3<f64>,
        _mu: f64,
        _v: &[f64; 12],
        _ei: &[f64; 5],
        _ej: &[f64; 5],
    ) -> Option<[f64; 10]> {
        None
    }
}

/// A one-body correction (docs/physics.md §10: a sphere near a wall), added into the sphere's own 6x6 block of
/// `R` after the inversion of `M_inf`.
pub trait OneBodyCorrection: Send + Sync {
    /// The 6x6 correction of sphere `i` (radius `a`, centre `x`), rows and columns `(F, T)`; `None` where
    /// it is negligible.
    fn correction(&self, i: usize, a: f64, x: &Vector3<f64>, mu: f64) -> Option<[[f64; 6]; 6]>;
    /// Whether [`flow_force`](Self::flow_force) can be nonzero (the hydrodynamics then evaluates it at every
    /// update).
    fn couples_flow(&self) -> bool {
        false
    }
    /// The force and torque (6, on the sphere) that the ambient `flow` exerts on sphere `i` beyond what the
    /// resistance gives for the flow's motion at its centre (a surface's near field: the wall's
    /// `R_FE : E_inf`, docs/physics.md §10.2); `None` where it is negligible.
    fn flow_force(&self, _i: usize, _a: f64, _x: &Vector3<f64>, _mu: f64, _flow: &dyn Flow) -> Option<[f64; 6]> {
        None
    }
}

/// What the hydrodynamics adds to `R = M_inf^-1` (§3): pair terms, one-body terms, and the pairs that get
/// no pair term (members of one rigid body, whose relative motion is zero). Shared by every copy of the
/// hydrodynamics ([`Hydrodynamics::fresh`]: the midpoint, random finite differences), so none loses a term.
#[derive(Clone, Default)]
pub struct Corrections {
    pub pairs: Vec<Arc<dyn PairCorrection>>,
    pub one_body: Vec<Arc<dyn OneBodyCorrection>>,
    /// Sorted `(i, j)` with `i < j`.
    pub excluded: Vec<(usize, usize)>,
}

impl Corrections {
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty() && self.one_body.is_empty()
    }
    /// Whether any one-body term couples the ambient flow to force (a wall's or a collector's near field).
    pub fn couple_flow(&self) -> bool {
        self.one_body.iter().any(|c| c.couples_flow())
    }
    pub(super) fn excludes(&self, i: usize, j: usize) -> bool {
        !self.excluded.is_empty() && self.excluded.binary_search(&(i.min(j), i.max(j))).is_ok()
    }
}

/// Adds the pair corrections (except excluded pairs) and the one-body corrections into the lower
/// triangle of `r`.
pub(super) fn apply_corrections(c: &Corrections, cells: &mut CellList, r: &mut Mat<f64>, system: &System) {
    pair_corrections(&c.pairs, |i, j| c.excludes(i, j), cells, r, system, 1.0);
    let mu = system.fluid.viscosity;
    for one in &c.one_body {
        for (i, (p, x)) in system.particles.iter().zip(&system.state.positions).enumerate() {
            let Some(d) = one.correction(i, p.radius, x, mu) else { continue };
            for (k, row) in d.iter().enumerate() {
                for (l, v) in row.iter().enumerate().take(k + 1) {
                    r[(6 * i + k, 6 * i + l)] += v;
                }
            }
        }
    }
}

/// Adds `scale` times pair corrections into the lower triangle of `r` (§3); pairs from `cells`.
pub fn add_corrections<C: std::ops::Deref<Target = dyn PairCorrection>>(
    corrections: &[C],
    cells: &mut CellList,
    r: &mut Mat<f64>,
    system: &System,
    scale: f64,
) {
    pair_corrections(corrections, |_, _| false, cells, r, system, scale)
}

fn pair_corrections<C: std::ops::Deref<Target = dyn PairCorrection>>(
    corrections: &[C],
    excluded: impl Fn(usize, usize) -> bool,
    cells: &mut CellList,
    r: &mut Mat<f64>,
    system: &System,
    scale: f64,
) {
    if corrections.is_empty() {
        return;
    }
    let mu = system.fluid.viscosity;
    let x = &system.state.positions;
    let a = |i: usize| system.particles[i].radius;
    let amax = system.particles.iter().map(|p| p.radius).fold(0.0, f64::max);
    for c in corrections {
        for &(i, j) in cells.pairs_within(x, c.cutoff(amax, amax), |i, j| c.cutoff(a(i), a(j))) {
            if excluded(i, j) {
                continue;
            }
            let Some(d) = c.correction(a(i), a(j), &(x[i] - x[j]), mu) else { continue };
            let idx = |k: usize| if k < 6 { 6 * i + k } else { 6 * j + k - 6 };
            for (k, row) in d.iter().enumerate() {
                for (l, v) in row.iter().enumerate() {
                    let (gi, gj) = (idx(k), idx(l));
                    if gi >= gj {
                        r[(gi, gj)] += scale * v;
                    }
                }
            }
        }
    }
}

/// The one-body flow forces and, with `pair_strains` (the stresslet level), `R_FE e` of the far field and the
/// pair corrections into `force` (6N), with the ambient strains of the system's flow at the spheres written
/// into `strain` (5N).
pub(super) fn strain_force(
    c: &Corrections,
    far: Option<&super::Far>,
    cells: &mut CellList,
    strain: &mut [f64],
    force: &mut [f64],
    system: &System,
    pair_strains: bool,
) {
    force.fill(0.0);
    let x = &system.state.positions;
    let mu = system.fluid.viscosity;
    for one in c.one_body.iter().filter(|c| c.couples_flow()) {
        for (i, (p, xi)) in system.particles.iter().zip(x).enumerate() {
            if let Some(f) = one.flow_force(i, p.radius, xi, mu, &*system.flow) {
                force[6 * i..6 * i + 6].iter_mut().zip(f).for_each(|(o, v)| *o += v);
            }
        }
    }
    if !pair_strains {
        return;
    }
    for (i, xi) in x.iter().enumerate() {
        strain[5 * i..5 * i + 5].copy_from_slice(&super::stresslet::to_vector(&system.flow.strain_rate(xi)));
    }
    if strain.iter().all(|e| *e == 0.0) {
        return;
    }
    if let Some(super::Far::Resistance(f)) = far {
        f.add_strain_force(strain, force);
    }
    let e = |i: usize| -> [f64; 5] { std::array::from_fn(|k| strain[5 * i + k]) };
    each_pair(c, cells, system, |p, i, j, ai, aj, mu| {
        if let Some(f) = p.strain_force(ai, aj, &(x[i] - x[j]), mu, &e(i), &e(j)) {
            for k in 0..6 {
                force[6 * i + k] += f[k];
                force[6 * j + k] += f[6 + k];
            }
        }
    });
}

/// Calls `f(correction, i, j, a_i, a_j, mu)` for every pair correction and every pair within its cutoff that
/// is not excluded.
fn each_pair(
    c: &Corrections,
    cells: &mut CellList,
    system: &System,
    mut f: impl FnMut(&dyn PairCorrection, usize, usize, f64, f64, f64),
) {
    let x = &system.state.positions;
    let mu = system.fluid.viscosity;
    let a = |i: usize| system.particles[i].radius;
    let amax = system.particles.iter().map(|p| p.radius).fold(0.0, f64::max);
    for p in &c.pairs {
        for &(i, j) in cells.pairs_within(x, p.cutoff(amax, amax), |i, j| p.cutoff(a(i), a(j))) {
            if !c.excludes(i, j) {
                f(&**p, i, j, a(i), a(j), mu);
            }
        }
    }
}

/// The particles' stresslets (5N) of the far field and the pair corrections, for spheres moving at `v`
/// (6N: `U - U_inf`, `W - Omega_inf`) in ambient strains `e` (5N); `false` (and `out` untouched) if the far
/// field has no stresslets (a force-torque-level model).
pub(super) fn stresslets(
    c: &Corrections,
    far: Option<&super::Far>,
    cells: &mut CellList,
    v: &[f64],
    e: &[f64],
    out: &mut [f64],
    system: &System,
) -> bool {
    let Some(super::Far::Resistance(f)) = far else { return false };
    if !f.stresslets(v, e, out) {
        return false;
    }
    let x = &system.state.positions;
    let five = |i: usize| -> [f64; 5] { std::array::from_fn(|k| e[5 * i + k]) };
    each_pair(c, cells, system, |p, i, j, ai, aj, mu| {
        let vij: [f64; 12] = std::array::from_fn(|k| if k < 6 { v[6 * i + k] } else { v[6 * j + k - 6] });
        if let Some(s) = p.stresslet(ai, aj, &(x[i] - x[j]), mu, &vij, &five(i), &five(j)) {
            for k in 0..5 {
                out[5 * i + k] += s[k];
                out[5 * j + k] += s[5 + k];
            }
        }
    });
    true
}
