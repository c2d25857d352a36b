//! The near field of the multiblob model (docs/physics.md §2.2): a shell of blobs does not resolve the
//! squeeze flow of a thin gap, so every close pair gets `R2B_exact - R2B_shells`, the exact two-sphere
//! resistance (§3) minus the two shells' own resistance as an isolated pair, restricted to the pair's
//! relative motions. The shells are right to 1e-3 for the pair moving as one rigid body, also touching, and
//! that part of their error is screened in a cluster, so a pairwise term for it would overshoot (+0.4 % on
//! a touching chain of 10); the relative motions (squeeze, shear, rolling) are where the shells fail by orders
//! of magnitude near contact, and there the exact pair takes over.

use super::lubrication::{exact_pair, relative_part, Lubrication, LubricationParams, Mat12};
use super::multiblob::Multiblob;
use super::PairCorrection;
use nalgebra::Vector3;
use std::sync::Arc;

/// The relative part of `R2B_exact - R2B_shells` for pairs closer than two blob spacings: relative gap
/// `2 h / (a_i + a_j)` below `cutoff` = four blob radii per sphere radius (0.97 at 42 blobs, 0.53 at 162),
/// gaps floored at `params.roughness` as for `rpy+lubrication`. Within it the bare shells' squeeze drag is
/// off by 0.5 % (gap 0.5 a) to orders of magnitude (contact); farther, by 8e-4 (gap 2 a), and their
/// remaining error is a many-body discretisation error that a pairwise term would not remove. The
/// correction jumps by the shells' pair error for relative motion at the cutoff (about 1e-3 of the drag).
pub struct ShellLubrication {
    shells: Arc<Multiblob>,
    /// The exact pair scalars and the regularised gap.
    exact: Lubrication,
    cutoff: f64,
}

impl ShellLubrication {
    pub fn new(shells: Arc<Multiblob>, params: LubricationParams) -> Self {
        let cutoff = 4.0 * shells.blob_radius();
        ShellLubrication { shells, exact: Lubrication::new(params, super::lubrication::Baseline::RpyPair), cutoff }
    }
}

impl PairCorrection for ShellLubrication {
    fn cutoff(&self, ai: f64, aj: f64) -> f64 {
        0.5 * (ai + aj) * (2.0 + self.cutoff)
    }

    /// Costs one two-sphere multiblob resistance (a `6 n_b` square Cholesky: 0.3 ms at 42 blobs).
    fn correction(&self, ai: f64, aj: f64, rij: &Vector3<f64>, mu: f64) -> Option<[[f64; 12]; 12]> {
        let r = rij.norm();
        let xi = self.exact.gap(ai, aj, r);
        if xi > self.cutoff || r == 0.0 {
            return None;
        }
        let exact = exact_pair(self.exact.cache(), ai, aj, rij, xi, mu);
        let shells = self.shells.pair_resistance(ai, aj, rij, mu);
        let c = Mat12::from_fn(|k, l| exact[(k, l)] - shells[k][l]);
        let c = relative_part(&c, ai, aj, rij);
        Some(std::array::from_fn(|k| std::array::from_fn(|l| c[(k, l)])))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::multiblob::Shell;
    use crate::hydro::{Hydrodynamics, Model};
    use crate::system::{Fluid, Particle, System};
    use nalgebra::SMatrix;

    /// Two spheres closer than two blob spacings: for relative motions (squeeze, counter-rotation) the model is
    /// the exact pair, which the bare shells miss by orders of magnitude near contact; for the pair moving
    /// as one rigid body it is the bare shells (within 1.5e-3 of exact). Farther, no correction.
    #[test]
    fn close_shells_move_relative_to_each_other_as_the_exact_pair() {
        let fluid = Fluid { viscosity: 1e-3, density: 1000.0, temperature: 0.0 };
        let cache = crate::hydro::lubrication::ScalarCache::default();
        let (ai, aj) = (1e-6, 1.5e-6);
        let far = ShellLubrication::new(Arc::new(Multiblob::new(Shell::B42)), Default::default());
        assert!(far.correction(ai, aj, &Vector3::new(ai + aj + 0.6 * (ai + aj), 0.0, 0.0), 1e-3).is_none());
        assert!((Multiblob::new(Shell::B42).blob_radius() * 4.0 - 0.974).abs() < 1e-3);
        for gap in [0.001, 0.01, 0.3, 0.9] {
            let d = Vector3::new(0.3, -0.4, 0.5).normalize();
            let rij = d * (ai + aj + gap * 0.5 * (ai + aj));
            let spheres = vec![Particle::sphere(ai, 1000.0), Particle::sphere(aj, 1000.0)];
            let system = System::at_rest(fluid.clone(), spheres, vec![rij, Vector3::zeros()]);
            let mut h = Hydrodynamics::new(Model::Multiblob(Shell::B42), &system, false, Default::default());
            h.update(&system).expect("spd");
            let lower = h.dense_resistance().expect("dense").to_owned();
            let got = Mat12::from_fn(|k, l| if k >= l { lower[(k, l)] } else { lower[(l, k)] });
            let exact = exact_pair(&cache, ai, aj, &rij, gap.max(1e-3), 1e-3);
            let bare = Mat12::from_fn(|k, l| Multiblob::new(Shell::B42).pair_resistance(ai, aj, &rij, 1e-3)[k][l]);
            let e = Vector3::new(0.0, 0.0, 1.0);
            let mode = |a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>, dd: Vector3<f64>| {
                SMatrix::<f64, 12, 1>::from_iterator(a.iter().chain(&b).chain(&c).chain(&dd).copied())
            };
            let form = |m: &Mat12, v: &SMatrix<f64, 12, 1>| (v.transpose() * m * v)[(0, 0)];
            let z = Vector3::zeros();
            // relative motions: orthogonal to the rigid ones in the projector's size-weighted metric
            let (squeeze, counter) = (mode(d * aj, z, -d * ai, z), mode(z, e * aj.powi(3), z, -e * ai.powi(3)));
            for (name, v) in [("squeeze", squeeze), ("counter-rotation", counter)] {
                let (g, x, b) = (form(&got, &v), form(&exact, &v), form(&bare, &v));
                assert!((g / x - 1.0).abs() < 1e-9, "gap {gap} {name}: model {g:e}, exact {x:e}, bare shells {b:e}");
            }
            let rigid = mode(e, z, e, z);
            let (g, b) = (form(&got, &rigid), form(&bare, &rigid));
            assert!((g / b - 1.0).abs() < 1e-9, "gap {gap}: rigid translation is the bare shells'");
            assert!((g / form(&exact, &rigid) - 1.0).abs() < 1.5e-3, "gap {gap}: bare shells near the exact pair");
        }
    }

    /// The corrected resistance stays positive definite for close clusters: 200 random configurations of
    /// three unequal spheres with gaps from 1e-3 to one radius (the Cholesky of `R` would report a pivot).
    #[test]
    fn close_clusters_stay_positive_definite() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let fluid = Fluid { viscosity: 1e-3, density: 1000.0, temperature: 300.0 };
        for _ in 0..200 {
            let a: Vec<f64> = (0..3).map(|_| rng.random_range(0.5e-6..2.0e-6)).collect();
            let mut x = vec![Vector3::zeros()];
            while x.len() < 3 {
                let k = rng.random_range(0..x.len());
                let dir =
                    Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                let gap = 10f64.powf(rng.random_range(-3.0..0.0)) * a[x.len()];
                let p = x[k] + dir.normalize() * (a[k] + a[x.len()] + gap);
                if x.iter().enumerate().all(|(j, q)| (p - q).norm() > a[j] + a[x.len()]) {
                    x.push(p);
                }
            }
            let spheres = a.iter().map(|&r| Particle::sphere(r, 1000.0)).collect();
            let system = System::at_rest(fluid.clone(), spheres, x.clone());
            let mut h = Hydrodynamics::new(Model::Multiblob(Shell::B42), &system, true, Default::default());
            h.update(&system).unwrap_or_else(|e| panic!("{x:?} {a:?}: {e}"));
        }
    }
}
