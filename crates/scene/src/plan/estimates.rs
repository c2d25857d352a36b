//! The estimates the planner's decisions rest on (docs/planner.md §2): each is the size of what a simplification
//! drops, relative to the velocities it keeps, computed from the scene before it runs. Every one is an upper
//! bound by construction (a worst case over force directions, or a sum of magnitudes), tested against the real
//! error in `tests/suite/plan.rs`.

use dhd_core::hydro::lubrication::{exact_pair, rpy_pair_mobility, ScalarCache};
use dhd_core::hydro::rpy::pair_blocks;
use dhd_core::hydro::twobody::table::XI_MAX;
use dhd_core::hydro::wall::near::{exact_resistance, far_resistance};
use dhd_core::hydro::wall::table::table as wall_table;
use dhd_core::system::System;
use nalgebra::{DMatrix, Matrix3, Vector3};
use std::f64::consts::PI;

/// What dropping the far field (free-draining in place of `rpy`) changes in the velocities at the start.
#[derive(Clone, Debug, PartialEq)]
pub struct FarField {
    /// `max_i |sum_{j != i} M_ij F_j| / |M_ii F_i|` for the scene's loads `F` (gravity less buoyancy and applied
    /// forces): the coherent sum that makes a dilute cloud settle faster than one sphere. A particle without a
    /// load is measured against the largest loaded one's own velocity.
    pub coherent: f64,
    /// `max_i (sum_{j != i} |M_ij|_F^2)^1/2 / |M_ii|_F`: the part of a particle's velocity that comes from the
    /// others for independent loads of random direction (Brownian forces, contacts).
    pub incoherent: f64,
    /// `max_i max_{j != i} |M_ij|_F / |M_ii|_F`: the nearest neighbour's share alone (what a naive planner looks at).
    pub nearest: f64,
    /// The particle where the larger of `coherent` and `incoherent` is largest.
    pub worst: usize,
    /// The RPY translational velocities of the loads, m/s (the far field's answer at the start).
    pub velocities: Vec<Vector3<f64>>,
}

impl FarField {
    pub fn error(&self) -> f64 {
        self.coherent.max(self.incoherent)
    }
}

/// Gravity less buoyancy plus the applied force on each particle, N.
pub fn loads(system: &System, applied: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let g = system.gravity;
    system
        .particles
        .iter()
        .zip(applied)
        .map(|(p, f)| (p.density - system.fluid.density) * 4.0 / 3.0 * PI * p.radius.powi(3) * g + f)
        .collect()
}

/// The far-field pass: the RPY translational velocities of the loads summed over every pair (`O(N^2)`, no
/// matrix stored), against each particle's own.
pub fn far_field(system: &System, loads: &[Vector3<f64>]) -> FarField {
    far_field_between(system, loads, |_, _| true)
}

/// The far-field pass over the pairs `(i, j)` for which `counts(i, j)` (e.g. spheres of different groups, the
/// coupling that hydrodynamic blocks carry as a flow); `velocities` then hold each particle's own plus those
/// pairs' share.
pub fn far_field_between(system: &System, loads: &[Vector3<f64>], counts: impl Fn(usize, usize) -> bool) -> FarField {
    let (x, n) = (&system.state.positions, system.len());
    let mu = system.fluid.viscosity.max(f64::MIN_POSITIVE);
    let a = |i: usize| system.particles[i].radius;
    let own = |i: usize| loads[i] / (6.0 * PI * mu * a(i));
    let largest_own = (0..n).map(|i| own(i).norm()).fold(0.0, f64::max);
    let mut out =
        FarField { coherent: 0.0, incoherent: 0.0, nearest: 0.0, worst: 0, velocities: Vec::with_capacity(n) };
    for i in 0..n {
        let self_norm = 3f64.sqrt() / (6.0 * PI * mu * a(i));
        let (mut u, mut sq, mut near) = (Vector3::zeros(), 0.0, 0.0f64);
        for j in (0..n).filter(|&j| j != i && counts(i, j)) {
            let tt: Matrix3<f64> = pair_blocks(a(i), a(j), &(x[i] - x[j]), mu).tt;
            u += tt * loads[j];
            let f2 = tt.norm_squared();
            sq += f2;
            near = near.max(f2.sqrt());
        }
        let own_i = own(i).norm();
        let scale = if own_i > 0.0 { own_i } else { largest_own };
        let coherent = if scale > 0.0 { u.norm() / scale } else { 0.0 };
        let incoherent = sq.sqrt() / self_norm;
        if coherent.max(incoherent) > out.error() {
            out.worst = i;
        }
        out.velocities.push(own(i) + u);
        out.coherent = out.coherent.max(coherent);
        out.incoherent = out.incoherent.max(incoherent);
        out.nearest = out.nearest.max(near / self_norm);
    }
    out
}

/// The largest relative error, over all forces and torques on the pair, of its velocities when the pair's
/// near field is dropped: `|D (I - M_rpy R_exact) D^-1|_2` for the isolated pair of radii 1 and `lambda` at gap
/// `xi = 2h / (a_i + a_j)`, `D` scaling rotations by the radius so that `U` and `a W` are compared. For the
/// exact velocities `u = R_exact^-1 F` the RPY ones are `M_rpy F = u - (I - M_rpy R_exact) u`.
pub fn pair_error(cache: &ScalarCache, lambda: f64, xi: f64) -> f64 {
    let (ai, aj) = (1.0, lambda);
    let r = Vector3::new(0.0, 0.0, -(ai + aj) * (1.0 + xi / 2.0));
    let map = nalgebra::SMatrix::<f64, 12, 12>::identity()
        - rpy_pair_mobility(ai, aj, &r, 1.0) * exact_pair(cache, ai, aj, &r, xi, 1.0);
    scaled_norm(DMatrix::from_column_slice(12, 12, map.as_slice()), &[ai, aj])
}

/// The same for a sphere at gap `xi = (h - a) / a` above a wall, the far field being RPY with Blake's image.
pub fn wall_error(xi: f64) -> f64 {
    let s = wall_table().at(xi);
    let m_far = far_resistance(1.0, 1.0 + xi, 1.0).try_inverse().expect("positive definite");
    let map = nalgebra::Matrix6::identity() - m_far * exact_resistance(&s, 1.0, 1.0);
    scaled_norm(DMatrix::from_column_slice(6, 6, map.as_slice()), &[1.0])
}

/// `|D E D^-1|_2` with `D = diag(1, 1, 1, a, a, a)` per sphere.
fn scaled_norm(mut e: DMatrix<f64>, radii: &[f64]) -> f64 {
    let d: Vec<f64> = radii.iter().flat_map(|&a| [1.0, 1.0, 1.0, a, a, a]).collect();
    for r in 0..e.nrows() {
        for c in 0..e.ncols() {
            e[(r, c)] *= d[r] / d[c];
        }
    }
    e.singular_values().max()
}

/// The largest gap in `[floor, XI_MAX]` where `error(xi)` exceeds `tolerance` (found by bisection in `ln xi`;
/// the errors fall monotonically with the gap): `None` if it does not exceed it even at `floor`, `XI_MAX` if it
/// still does there (the tables end at `XI_MAX`).
pub fn gap_where(error: impl Fn(f64) -> f64, tolerance: f64, floor: f64) -> Option<f64> {
    if error(floor) <= tolerance {
        return None;
    }
    if error(XI_MAX) > tolerance {
        return Some(XI_MAX);
    }
    let (mut lo, mut hi) = (floor.ln(), XI_MAX.ln());
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if error(mid.exp()) > tolerance {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(hi.exp())
}

/// The largest of `n` Brownian displacements over their rms, `sqrt(6 D T)`: `|x|^2 / 2DT` is chi-square with 3
/// degrees of freedom, whose largest of `n` is about `2 ln n + 3 + 2 ln(1 + ln n)` (1 for a single particle).
pub fn largest_of(n: usize) -> f64 {
    let l = (n.max(1) as f64).ln();
    ((2.0 * l + 3.0 + 2.0 * (1.0 + l).ln()) / 3.0).sqrt()
}

/// Relative error of the velocities of a sphere in a close cluster of `size` spheres when the pair corrections
/// are added pairwise (`rpy+lubrication`) instead of at the stresslet level (`stokesian`): measured, docs/physics.md
/// §2.3 (touching chains of 3, 5 and 10 are 5, 11 and 19 % too resistant; a fractal aggregate of 150 settles at
/// half its speed), interpolated in `ln size`; zero for single spheres and pairs (exact).
pub fn cluster_overcount(size: usize) -> f64 {
    const MEASURED: [(f64, f64); 4] = [(3.0, 0.05), (5.0, 0.11), (10.0, 0.19), (150.0, 0.5)];
    if size < 3 {
        return 0.0;
    }
    let s = (size as f64).ln();
    let k = MEASURED.iter().rposition(|m| m.0.ln() <= s).unwrap_or(0).min(MEASURED.len() - 2);
    let (p, q) = (MEASURED[k], MEASURED[k + 1]);
    let t = ((s - p.0.ln()) / (q.0.ln() - p.0.ln())).clamp(0.0, 1.0);
    p.1 + t * (q.1 - p.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pair error grows like the squeeze resistance, `1 / xi`, near contact and decays like the stresslet's
    /// reflection, `r^-4`, far away (equal spheres: `r = a (2 + xi)`); both it and a wall's fall with the gap, the
    /// wall's below an equal sphere's at 4 radii.
    #[test]
    fn pair_and_wall_errors_have_their_limits() {
        let cache = ScalarCache::default();
        let e = |xi: f64| pair_error(&cache, 1.0, xi);
        let near = e(1e-3) / e(1e-2);
        assert!((near / 10.0 - 1.0).abs() < 0.03, "1/xi near contact: {near}");
        let far = e(6.0) / e(10.0);
        let r4 = (12.0f64 / 8.0).powi(4);
        assert!((far / r4 - 1.0).abs() < 0.1, "r^-4 far away: {far} against {r4}");
        let (mut last, mut last_wall) = (f64::INFINITY, f64::INFINITY);
        for k in 0..40 {
            let xi = 1e-3 * 1e4f64.powf(k as f64 / 39.0);
            assert!(e(xi) < last && wall_error(xi) < last_wall, "at {xi}");
            (last, last_wall) = (e(xi), wall_error(xi));
        }
        assert!(wall_error(4.0) < e(4.0));
        assert_eq!(gap_where(e, 1e3, 1e-3), None);
        let c = gap_where(e, 0.01, 1e-3).expect("a gap");
        assert!((e(c) / 0.01 - 1.0).abs() < 1e-6, "{c}");
    }

    #[test]
    fn cluster_overcount_interpolates_the_measured_values() {
        assert_eq!(cluster_overcount(2), 0.0);
        assert!((cluster_overcount(5) - 0.11).abs() < 1e-12 && (cluster_overcount(150) - 0.5).abs() < 1e-12);
        assert!(cluster_overcount(7) > 0.11 && cluster_overcount(7) < 0.19 && cluster_overcount(1000) == 0.5);
    }
}
