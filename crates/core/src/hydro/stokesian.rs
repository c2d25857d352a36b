//! Stokesian dynamics at the stresslet level, `stokesian` (docs/physics.md §2.3): the far-field friction of
//! rigid spheres from the force-torque-stresslet grand mobility, without the 11N inverse.
//!
//! With `M = [[A, B], [B^T, D]]` (`A` the 6N RPY block of `stresslet`'s generalised velocities against forces
//! and torques, `B` the 6N x 5N stresslet couplings, `D` the 5N strain block), rigid spheres have `E = 0`, so
//! the force-torque block of `M^-1` is their friction: `R_FU = (A - B D^-1 B^T)^-1`, the inverse of a Schur
//! complement. It is formed as `Y = L_D^-1 B^T`, `A - Y^T Y`, a Cholesky factor and an inverse from it; the
//! near field adds `R2B_exact - R2B_inf` with `R2B_inf` the same Schur complement of the isolated pair
//! ([`pair_far_resistance`]), so that two spheres are exact.

use super::mobility::assemble_rpy_lower;
use super::rpy::{pair_blocks, self_mobility};
use super::stresslet::{self_strain_mobility, strain_blocks, Mat5};
use super::{FarResistance, NotPositiveDefinite};
use crate::dense;
use faer::dyn_stack::MemBuffer;
use faer::{Mat, MatMut};
use nalgebra::{Matrix3, SMatrix, Vector3};
use std::sync::Mutex;

type Mat12 = SMatrix<f64, 12, 12>;
pub type Mat22 = SMatrix<f64, 22, 22>;

/// The `stokesian` far field: the Schur complement of the stresslet level, in buffers of its own.
#[derive(Default)]
pub struct Stokesian {
    work: Mutex<Work>,
}

struct Work {
    /// `A`, then `A - Y^T Y` and its factor (6N).
    schur: Mat<f64>,
    /// `B^T` (5N x 6N), then `Y = L_D^-1 B^T`.
    bt: Mat<f64>,
    /// `D` and its factor (5N).
    d: Mat<f64>,
    stack: Option<MemBuffer>,
    /// Scratch for the strain force: `L_D^-1 e` (5N) and `Y^T L_D^-1 e` (6N).
    z: Vec<f64>,
    g: Vec<f64>,
}

impl Default for Work {
    fn default() -> Self {
        Work {
            schur: Mat::zeros(0, 0),
            bt: Mat::zeros(0, 0),
            d: Mat::zeros(0, 0),
            stack: None,
            z: Vec::new(),
            g: Vec::new(),
        }
    }
}

impl Stokesian {
    /// Bytes of the buffers for `n` spheres: `(36 + 30 + 25) n^2` doubles.
    pub fn bytes(n: usize) -> u64 {
        8 * 91 * (n * n) as u64
    }
}

/// Writes `B^T` (5N x 6N: row `5j + m` the stresslet component `m` of sphere `j`, column `6i + k` the velocity
/// component `k` of sphere `i`) and the lower triangle of `D` (5N x 5N).
pub fn assemble_strain(
    mut bt: MatMut<'_, f64>,
    mut d: MatMut<'_, f64>,
    positions: &[Vector3<f64>],
    radii: &[f64],
    mu: f64,
) {
    let n = positions.len();
    for j in 0..n {
        for m in 0..5 {
            for k in 0..6 {
                bt[(5 * j + m, 6 * j + k)] = 0.0;
            }
            for l in 0..5 {
                d[(5 * j + m, 5 * j + l)] = if m == l { self_strain_mobility(radii[j], mu) } else { 0.0 };
            }
        }
        for i in 0..n {
            if i == j {
                continue;
            }
            let b = strain_blocks(radii[i], radii[j], &(positions[i] - positions[j]), mu);
            for m in 0..5 {
                for k in 0..3 {
                    bt[(5 * j + m, 6 * i + k)] = b.us[(k, m)];
                    bt[(5 * j + m, 6 * i + 3 + k)] = b.ws[(k, m)];
                }
                if i > j {
                    for l in 0..5 {
                        d[(5 * i + l, 5 * j + m)] = b.es[(l, m)];
                    }
                }
            }
        }
    }
}

impl FarResistance for Stokesian {
    fn name(&self) -> &'static str {
        "stokesian"
    }

    fn resistance_lower(
        &self,
        r: MatMut<'_, f64>,
        positions: &[Vector3<f64>],
        radii: &[f64],
        mu: f64,
    ) -> Result<(), NotPositiveDefinite> {
        let n = positions.len();
        let mut w = self.work.lock().unwrap_or_else(|e| e.into_inner());
        let w = &mut *w;
        if w.schur.nrows() != 6 * n {
            w.schur = Mat::zeros(6 * n, 6 * n);
            w.bt = Mat::zeros(5 * n, 6 * n);
            w.d = Mat::zeros(5 * n, 5 * n);
            w.stack = Some(dense::scratch(6 * n));
            (w.z, w.g) = (vec![0.0; 5 * n], vec![0.0; 6 * n]);
        }
        let stack = w.stack.as_mut().expect("sized above");
        assemble_rpy_lower(w.schur.as_mut(), positions, radii, mu);
        assemble_strain(w.bt.as_mut(), w.d.as_mut(), positions, radii, mu);
        dense::cholesky(w.d.as_mut(), stack)
            .map_err(|pivot| NotPositiveDefinite { matrix: "M_SS", pivot: pivot / 5 * 6 })?;
        dense::lower_solve_columns(w.d.as_ref(), w.bt.as_mut());
        dense::sub_gram_lower(w.schur.as_mut(), w.bt.as_ref());
        dense::cholesky(w.schur.as_mut(), stack)
            .map_err(|pivot| NotPositiveDefinite { matrix: "M_FU - M_FS M_SS^-1 M_SF", pivot })?;
        dense::spd_inverse(r, w.schur.as_ref(), stack);
        Ok(())
    }

    /// The stresslet blocks vary with the configuration like the RPY ones, but their Schur complement is
    /// not divergence-free.
    fn divergence_free(&self) -> bool {
        false
    }

    /// The far field's `R_FE e = -R_far B D^-1 e`: with `Y = L_D^-1 B^T` and `R_far = (L_S L_S^T)^-1` from the
    /// last update, `-(L_S L_S^T)^-1 Y^T L_D^-1 e` (three triangular solves and one product, no allocation).
    fn add_strain_force(&self, e: &[f64], out: &mut [f64]) -> bool {
        let mut w = self.work.lock().unwrap_or_else(|e| e.into_inner());
        let w = &mut *w;
        w.z.copy_from_slice(e);
        dense::lower_solve(w.d.as_ref(), &mut w.z);
        dense::transpose_mul(w.bt.as_ref(), &w.z, &mut w.g);
        dense::lower_solve(w.schur.as_ref(), &mut w.g);
        dense::lower_t_solve(w.schur.as_ref(), &mut w.g);
        out.iter_mut().zip(&w.g).for_each(|(o, g)| *o -= g);
        true
    }

    /// Rigid spheres (`E = 0`) in `M [F; S] = [v; -e]` (forces and stresslets on the fluid) have
    /// `S_fluid = -D^-1 (e + B^T F)` with `F = R_far (v + B D^-1 e)`. With `z = L_D^-1 e` and `Y = L_D^-1 B^T`:
    /// `F = (L_S L_S^T)^-1 (v + Y^T z)` and the particles' stresslets `-S_fluid = L_D^-T (z + Y F)` (four
    /// triangular solves and two products on the factors of the last update).
    fn stresslets(&self, v: &[f64], e: &[f64], out: &mut [f64]) -> bool {
        let mut w = self.work.lock().unwrap_or_else(|e| e.into_inner());
        let w = &mut *w;
        out.copy_from_slice(e);
        dense::lower_solve(w.d.as_ref(), out);
        dense::transpose_mul(w.bt.as_ref(), out, &mut w.g);
        w.g.iter_mut().zip(v).for_each(|(g, v)| *g += v);
        dense::lower_solve(w.schur.as_ref(), &mut w.g);
        dense::lower_t_solve(w.schur.as_ref(), &mut w.g);
        dense::mul_add(w.bt.as_ref(), &w.g, out);
        dense::lower_t_solve(w.d.as_ref(), out);
        true
    }
}

/// The 22x22 grand mobility of an isolated pair, rows (velocities) `(U_i, W_i, U_j, W_j, E_i, E_j)` against
/// columns (forces on the fluid) `(F_i, T_i, F_j, T_j, S_i, S_j)`, `rij = x_i - x_j`.
pub fn pair_grand_mobility(ai: f64, aj: f64, rij: &Vector3<f64>, mu: f64) -> Mat22 {
    let mut m = Mat22::zeros();
    let (ti, ri) = self_mobility(ai, mu);
    let (tj, rj) = self_mobility(aj, mu);
    let id = Matrix3::identity();
    for (k, v) in [(0, ti), (3, ri), (6, tj), (9, rj)] {
        m.fixed_view_mut::<3, 3>(k, k).copy_from(&(id * v));
    }
    let ij = pair_blocks(ai, aj, rij, mu);
    for (r, c, b) in [(0, 6, ij.tt), (0, 9, ij.tr), (3, 6, ij.rt), (3, 9, ij.rr)] {
        m.fixed_view_mut::<3, 3>(r, c).copy_from(&b);
        m.fixed_view_mut::<3, 3>(c, r).copy_from(&b.transpose());
    }
    let sij = strain_blocks(ai, aj, rij, mu);
    let sji = strain_blocks(aj, ai, &-rij, mu);
    // B: velocities of i against the stresslet of j and vice versa (an isolated sphere's stresslet moves it not)
    for (r, c, b) in [(0, 17, sij.us), (3, 17, sij.ws), (6, 12, sji.us), (9, 12, sji.ws)] {
        m.fixed_view_mut::<3, 5>(r, c).copy_from(&b);
        m.fixed_view_mut::<5, 3>(c, r).copy_from(&b.transpose());
    }
    m.fixed_view_mut::<5, 5>(12, 12).copy_from(&(Mat5::identity() * self_strain_mobility(ai, mu)));
    m.fixed_view_mut::<5, 5>(17, 17).copy_from(&(Mat5::identity() * self_strain_mobility(aj, mu)));
    m.fixed_view_mut::<5, 5>(12, 17).copy_from(&sij.es);
    m.fixed_view_mut::<5, 5>(17, 12).copy_from(&sji.es);
    m
}

/// The far-field resistance of an isolated pair at the stresslet level, `(A - B D^-1 B^T)^-1` of its
/// [`pair_grand_mobility`], rows `(F_i, T_i, F_j, T_j)`, columns `(U_i, W_i, U_j, W_j)`, `rij = x_i - x_j`.
/// `None` if the pair's grand mobility is not positive definite.
pub fn pair_far_resistance(ai: f64, aj: f64, rij: &Vector3<f64>, mu: f64) -> Option<Mat12> {
    let m = pair_grand_mobility(ai, aj, rij, mu);
    let a: Mat12 = m.fixed_view::<12, 12>(0, 0).into_owned();
    let b: SMatrix<f64, 12, 10> = m.fixed_view::<12, 10>(0, 12).into_owned();
    let d: SMatrix<f64, 10, 10> = m.fixed_view::<10, 10>(12, 12).into_owned();
    let schur = a - b * d.cholesky()?.solve(&b.transpose());
    schur.cholesky().map(|c| c.inverse())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::lubrication::{exact_pair, rpy_pair_mobility, ScalarCache};
    use crate::hydro::{Hydrodynamics, Model};
    use crate::system::{Fluid, Particle, System};
    use std::f64::consts::PI;

    fn fluid(temperature: f64) -> Fluid {
        Fluid { viscosity: 1e-3, density: 1000.0, temperature }
    }

    fn full(lower: faer::MatRef<'_, f64>) -> faer::Mat<f64> {
        faer::Mat::from_fn(lower.nrows(), lower.nrows(), |k, l| if k >= l { lower[(k, l)] } else { lower[(l, k)] })
    }

    /// An isolated sphere has its Stokes drag and torque: its stresslet couples to nothing.
    #[test]
    fn an_isolated_sphere_has_stokes_drag() {
        let (a, mu) = (2e-6, 1e-3);
        let mut r = Mat::zeros(6, 6);
        Stokesian::default().resistance_lower(r.as_mut(), &[Vector3::new(1e-6, 0.0, 0.0)], &[a], mu).expect("spd");
        for k in 0..6 {
            let want = if k < 3 { 6.0 * PI * mu * a } else { 8.0 * PI * mu * a.powi(3) };
            assert!((r[(k, k)] / want - 1.0).abs() < 1e-14);
        }
    }

    /// The dense Schur complement of a pair is the 12x12 one, and with the near field two spheres are exact
    /// for every relative motion (squeeze, shear, rolling, counter-rotation); moving as one rigid body they
    /// have the far field's friction, within 0.6 % of exact down to contact (0.57 % measured for a size ratio
    /// of 1.7 at a gap of 1e-3).
    #[test]
    fn two_spheres_are_exact_in_relative_motion() {
        use crate::hydro::lubrication::relative_part;
        let cache = ScalarCache::default();
        let (ai, aj) = (1e-6, 1.7e-6);
        let mut worst = 0.0f64;
        for gap in [1e-3, 0.05, 0.5, 2.0] {
            let d = Vector3::new(0.3, -0.4, 0.5).normalize();
            let rij = d * (ai + aj + gap * 0.5 * (ai + aj));
            let system = System::at_rest(
                fluid(0.0),
                vec![Particle::sphere(ai, 1000.0), Particle::sphere(aj, 1000.0)],
                vec![rij, Vector3::zeros()],
            );
            let mut far = Mat::zeros(12, 12);
            Stokesian::default().resistance_lower(far.as_mut(), &system.state.positions, &[ai, aj], 1e-3).expect("spd");
            let pair = pair_far_resistance(ai, aj, &rij, 1e-3).expect("spd");
            let far = full(far.as_ref());
            let scale = pair.abs().max();
            for k in 0..12 {
                for l in 0..12 {
                    assert!((far[(k, l)] - pair[(k, l)]).abs() < 1e-10 * scale, "gap {gap} ({k}, {l})");
                }
            }
            let mut h = Hydrodynamics::new(Model::Stokesian, &system, false, Default::default());
            h.update(&system).expect("spd");
            let got = full(h.dense_resistance().expect("dense"));
            let got = Mat12::from_fn(|k, l| got[(k, l)]);
            let exact = exact_pair(&cache, ai, aj, &rij, gap.max(1e-3), 1e-3);
            let (g, x) = (relative_part(&got, ai, aj, &rij), relative_part(&exact, ai, aj, &rij));
            assert!((g - x).abs().max() < 1e-9 * x.abs().max(), "gap {gap}: relative motions");
            // rigid translations along and across the line of centres, and rotation of the pair
            let across = d.cross(&Vector3::z()).normalize();
            for u in [d, across] {
                let v = SMatrix::<f64, 12, 1>::from_iterator(
                    u.iter().chain(&[0.0; 3]).chain(u.iter()).chain(&[0.0; 3]).copied(),
                );
                let (fg, fx) = ((v.transpose() * got * v)[(0, 0)], (v.transpose() * exact * v)[(0, 0)]);
                worst = worst.max((fg / fx - 1.0).abs());
            }
        }
        assert!(worst < 7e-3, "rigid pair motion off by {worst:e}");
    }

    /// The stresslet level is what the force-torque RPY misses: far apart, the exact pair resistance is 20
    /// times closer to the stresslet-level far field than to the inverse RPY pair mobility at r = 6a, 60 times
    /// at r = 10a: the FT error falls like r^-4 (measured 3.4e-3 and 4.0e-4 of the Stokes drag), the FTS one
    /// like r^-6 (1.6e-4 and 6.8e-6), the next order of reflections.
    #[test]
    fn the_stresslet_level_is_closer_to_the_exact_pair() {
        let cache = ScalarCache::default();
        let err = |xi: f64| {
            let rij = Vector3::new(2.0 + xi, 0.0, 0.0);
            let exact = exact_pair(&cache, 1.0, 1.0, &rij, xi, 1.0);
            let ft = rpy_pair_mobility(1.0, 1.0, &rij, 1.0).try_inverse().expect("inv");
            let fts = pair_far_resistance(1.0, 1.0, &rij, 1.0).expect("spd");
            ((exact - ft).abs().max() / (6.0 * PI), (exact - fts).abs().max() / (6.0 * PI))
        };
        let (ft4, fts4) = err(4.0);
        let (ft8, fts8) = err(8.0);
        let power = |a: f64, b: f64| (b / a).ln() / (6.0f64 / 10.0).ln();
        let (p_ft, p_fts) = (power(ft4, ft8), power(fts4, fts8));
        assert!((3.5..4.5).contains(&p_ft), "FT error falls like r^-{p_ft}");
        assert!((5.5..6.8).contains(&p_fts), "FTS error falls like r^-{p_fts}");
        assert!(fts4 < 0.1 * ft4, "at r = 6a: FT {ft4:e}, FTS {fts4:e}");
    }

    /// The far field and the corrected resistance stay positive definite for close clusters of unequal
    /// spheres: 200 random configurations of four spheres with gaps from 1e-3 to one radius, and touching.
    #[test]
    fn close_clusters_stay_positive_definite() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for trial in 0..200 {
            let a: Vec<f64> = (0..4).map(|_| rng.random_range(0.5e-6..2.0e-6)).collect();
            let mut x = vec![Vector3::zeros()];
            while x.len() < 4 {
                let k = rng.random_range(0..x.len());
                let dir =
                    Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                let gap = if trial % 4 == 0 { 0.0 } else { 10f64.powf(rng.random_range(-3.0..0.0)) * a[x.len()] };
                let p = x[k] + dir.normalize() * (a[k] + a[x.len()] + gap);
                if x.iter().enumerate().all(|(j, q)| (p - q).norm() >= (a[j] + a[x.len()]) * (1.0 - 1e-12)) {
                    x.push(p);
                }
            }
            let spheres = a.iter().map(|&r| Particle::sphere(r, 1000.0)).collect();
            let system = System::at_rest(fluid(300.0), spheres, x.clone());
            let mut h = Hydrodynamics::new(Model::Stokesian, &system, true, Default::default());
            h.update(&system).unwrap_or_else(|e| panic!("{x:?} {a:?}: {e}"));
        }
    }

    /// Fused and sintered aggregates: the far field (the whole 11N grand mobility, by its two Cholesky
    /// factors) stays positive definite for 40 random aggregates of 20 unequal spheres, each joined to the
    /// previous ones at centre distances of 0.4 to 1 times the sum of the radii. Evaluated at contact
    /// instead of by the means of `overlap`, the stresslet blocks failed for every one of them.
    #[test]
    fn overlapping_aggregates_stay_positive_definite() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let far = Stokesian::default();
        let n = 20;
        for _ in 0..40 {
            let a: Vec<f64> = (0..n).map(|_| rng.random_range(0.5..2.0)).collect();
            let mut x = vec![Vector3::zeros()];
            while x.len() < n {
                let (k, i) = (rng.random_range(0..x.len()), x.len());
                let dir = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
                let p = x[k] + dir * (a[k] + a[i]) * rng.random_range(0.4..1.0);
                // distinct spheres: no centre inside another sphere of the same size
                if x.iter().all(|q| (p - q).norm() > 0.1) {
                    x.push(p);
                }
            }
            let mut r = Mat::zeros(6 * n, 6 * n);
            far.resistance_lower(r.as_mut(), &x, &a, 1.0).unwrap_or_else(|e| panic!("{x:?} {a:?}: {e}"));
        }
    }

    /// A force- and torque-free pair in simple shear: along the extensional axis the spheres separate at
    /// exactly the rate of the exact stresslet-level pair (the squeeze mode is a relative motion, uncoupled
    /// from the rigid ones by the pair's symmetry), near contact and far: the strain force of the far field
    /// (`-R_far B D^-1 e`) and of the pair corrections together.
    #[test]
    fn a_sheared_pair_separates_as_the_exact_pair() {
        use crate::flow::Shear;
        use crate::hydro::strain_pair::exact_pair_fts;
        use crate::hydro::stresslet::to_vector;
        let (a, rate) = (1e-6, 10.0);
        let shear = Shear {
            rate,
            velocity_direction: Vector3::x(),
            gradient_direction: Vector3::y(),
            origin: Vector3::zeros(),
        };
        let d = Vector3::new(1.0, 1.0, 0.0).normalize();
        for gap in [1e-3, 0.1, 1.0] {
            let rij = d * (2.0 + gap) * a;
            let mut system =
                System::at_rest(fluid(0.0), vec![Particle::sphere(a, 1000.0); 2], vec![rij * 0.5, -rij * 0.5]);
            system.flow = std::sync::Arc::new(shear.clone());
            let mut h = Hydrodynamics::new(Model::Stokesian, &system, true, Default::default());
            h.update(&system).expect("spd");
            let mut f = vec![0.0; 12];
            h.add_strain_force(&mut f);
            h.solve_resistance(&mut f); // U - u_inf of the force-free pair
            let radial = d.dot(&(Vector3::from_column_slice(&f[0..3]) - Vector3::from_column_slice(&f[6..9])));
            // the exact pair: U - u_inf = R_FU^-1 R_FE e
            let m = exact_pair_fts(&ScalarCache::default(), a, a, &rij, gap.max(1e-3), 1e-3);
            let e = to_vector(&crate::flow::Flow::strain_rate(&shear, &Vector3::zeros()));
            let e2 = SMatrix::<f64, 10, 1>::from_iterator(e.iter().chain(e.iter()).copied());
            let rfu = m.fixed_view::<12, 12>(0, 0).into_owned();
            let du = rfu.cholesky().expect("spd").solve(&(m.fixed_view::<12, 10>(0, 12) * e2));
            let want = d.dot(&(Vector3::new(du[0], du[1], du[2]) - Vector3::new(du[6], du[7], du[8])));
            // both: the hydrodynamics slows the separation E r by the fraction A (Batchelor & Green)
            let a_bg = -want / (0.5 * rate * (2.0 + gap) * a);
            assert!(a_bg > 0.0 && a_bg < 1.0, "gap {gap}: A = {a_bg}");
            assert!((radial / want - 1.0).abs() < 1e-8, "gap {gap}: separation {radial:e}, exact {want:e}");
        }
    }

    fn sheared(a: &[f64], x: Vec<Vector3<f64>>, rate: f64) -> (System, crate::flow::Shear) {
        let shear = crate::flow::Shear {
            rate,
            velocity_direction: Vector3::x(),
            gradient_direction: Vector3::y(),
            origin: Vector3::zeros(),
        };
        let spheres = a.iter().map(|&r| Particle::sphere(r, 1000.0)).collect();
        let mut system = System::at_rest(fluid(0.0), spheres, x);
        system.flow = std::sync::Arc::new(shear.clone());
        (system, shear)
    }

    /// An isolated rigid sphere in a straining flow, moving with the fluid, has Batchelor's stresslet
    /// `S = (20/3) pi mu a^3 E_inf` (Batchelor 1970), whatever its velocity relative to the fluid.
    #[test]
    fn an_isolated_sphere_has_batchelors_stresslet() {
        use crate::hydro::stresslet::to_vector;
        let (a, rate) = (2e-6, 3.0);
        let (mut system, shear) = sheared(&[a], vec![Vector3::new(0.0, 1e-6, 0.0)], rate);
        system.state.velocity.copy_from_slice(&[1e-6, -2e-6, 0.5e-6, 0.3, 0.0, -0.1]);
        let mut h = Hydrodynamics::new(Model::Stokesian, &system, false, Default::default());
        h.update(&system).expect("spd");
        let mut s = [0.0; 5];
        assert!(h.stresslets(&system, &mut s));
        let e = to_vector(&crate::flow::Flow::strain_rate(&shear, &Vector3::zeros()));
        let c = 20.0 / 3.0 * PI * 1e-3 * a.powi(3);
        for k in 0..5 {
            assert!((s[k] - c * e[k]).abs() < 1e-14 * c * rate, "component {k}: {} against {}", s[k], c * e[k]);
        }
    }

    /// Two spheres moving relative to each other in a straining flow have the exact pair's stresslets,
    /// `-R_SU v + R_SE e` of the stresslet-level grand resistance, near contact and far: the far field's
    /// (`L_D^-T (z + Y F)`) and the pair correction's together. Rigid motions of the pair get the far field's.
    #[test]
    fn a_pair_has_the_exact_pairs_stresslets_in_relative_motion() {
        use crate::hydro::lubrication::relative_velocity;
        use crate::hydro::strain_pair::exact_pair_fts;
        use crate::hydro::stresslet::to_vector;
        let (ai, aj, mu, rate) = (1e-6, 1.6e-6, 1e-3, 5.0);
        let d = Vector3::new(0.3, 1.0, -0.4).normalize();
        for gap in [1e-3, 0.1, 1.0, 3.0] {
            let rij = d * (0.5 * (ai + aj) * (2.0 + gap));
            let xi = Vector3::new(0.2e-6, 0.0, 0.1e-6);
            let (mut system, shear) = sheared(&[ai, aj], vec![xi, xi - rij], rate);
            let mut u = vec![0.0; 12];
            crate::flow::fill(&*system.flow, &system.state.positions, &mut u);
            let raw = SMatrix::<f64, 12, 1>::from_fn(|k, _| {
                [0.3, -1.0, 0.2, 1e5, 0.0, -2e5][k % 6] * if k < 6 { 1e-6 } else { -0.7e-6 }
            });
            let v = relative_velocity(&raw, ai, aj, &rij);
            for k in 0..12 {
                system.state.velocity[k] = u[k] + v[k];
            }
            let mut h = Hydrodynamics::new(Model::Stokesian, &system, false, Default::default());
            h.update(&system).expect("spd");
            let mut s = [0.0; 10];
            assert!(h.stresslets(&system, &mut s));
            let m = exact_pair_fts(&ScalarCache::default(), ai, aj, &rij, gap.max(1e-3), mu);
            let e = to_vector(&crate::flow::Flow::strain_rate(&shear, &Vector3::zeros()));
            let e2 = SMatrix::<f64, 10, 1>::from_iterator(e.iter().chain(e.iter()).copied());
            let want = m.fixed_view::<10, 10>(12, 12) * e2 - m.fixed_view::<10, 12>(12, 0) * v;
            let scale = want.norm();
            for k in 0..10 {
                assert!(
                    (s[k] - want[k]).abs() < 1e-9 * scale,
                    "gap {gap}, component {k}: {} against {}",
                    s[k],
                    want[k]
                );
            }
        }
    }
}
