//! The multiblob model (docs/physics.md §2.2): each sphere a rigid shell of RPY blobs, the spheres'
//! friction from the blob mobility projected on their rigid motions. It converges to the exact Stokes
//! resistance of any cluster as the shells are refined (the rigid multiblob method: Usabiaga, Kallemov,
//! Delmotte, Bhalla, Griffith & Donev, Commun. Appl. Math. Comput. Sci. 11 (2016) 217), at a price: a
//! `3 N n_b` Cholesky per update.

use super::far_field::FarResistance;
use super::rpy::{cross_matrix, translational_scalars};
use super::NotPositiveDefinite;
use crate::dense;
use faer::dyn_stack::MemBuffer;
use faer::{Mat, MatMut};
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;
use std::f64::consts::PI;
use std::sync::Mutex;

/// Refinements of the geodesic shell: `10 4^k + 2` blobs, from the icosahedron subdivided `k` times.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Shell {
    #[default]
    B42,
    B162,
    B642,
}

impl Shell {
    pub const ALL: [Shell; 3] = [Shell::B42, Shell::B162, Shell::B642];

    pub fn blobs(self) -> usize {
        match self {
            Shell::B42 => 42,
            Shell::B162 => 162,
            Shell::B642 => 642,
        }
    }

    pub fn from_blobs(n: usize) -> Option<Shell> {
        Shell::ALL.into_iter().find(|s| s.blobs() == n)
    }

    fn subdivisions(self) -> usize {
        match self {
            Shell::B42 => 1,
            Shell::B162 => 2,
            Shell::B642 => 3,
        }
    }
}

/// Unit vectors of the icosahedron subdivided `k` times (every edge halved and pushed out to the sphere),
/// in a fixed order.
pub fn geodesic(k: usize) -> Vec<Vector3<f64>> {
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<Vector3<f64>> = Vec::new();
    for s1 in [-1.0, 1.0] {
        for s2 in [-phi, phi] {
            v.push(Vector3::new(0.0, s1, s2));
            v.push(Vector3::new(s1, s2, 0.0));
            v.push(Vector3::new(s2, 0.0, s1));
        }
    }
    // faces: the triples of vertices at mutual distance 2 (the icosahedron's edge)
    let edge = |a: &Vector3<f64>, b: &Vector3<f64>| ((a - b).norm() - 2.0).abs() < 1e-9;
    let mut faces = Vec::new();
    for i in 0..12 {
        for j in i + 1..12 {
            for l in j + 1..12 {
                if edge(&v[i], &v[j]) && edge(&v[j], &v[l]) && edge(&v[i], &v[l]) {
                    faces.push([i, j, l]);
                }
            }
        }
    }
    let mut v: Vec<Vector3<f64>> = v.iter().map(|p| p.normalize()).collect();
    for _ in 0..k {
        let mut middle: HashMap<(usize, usize), usize> = HashMap::new();
        let mut mid = |a: usize, b: usize, v: &mut Vec<Vector3<f64>>| {
            *middle.entry((a.min(b), a.max(b))).or_insert_with(|| {
                v.push(((v[a] + v[b]) / 2.0).normalize());
                v.len() - 1
            })
        };
        let mut next = Vec::with_capacity(4 * faces.len());
        for [a, b, c] in faces {
            let (ab, bc, ca) = (mid(a, b, &mut v), mid(b, c, &mut v), mid(c, a, &mut v));
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    v
}

/// The blob radius that tiles a unit shell of `directions`: half the mean distance between neighbouring blobs.
pub fn tiling_radius(directions: &[Vector3<f64>]) -> f64 {
    let nearest = |i: usize| {
        (0..directions.len())
            .filter(|&j| j != i)
            .map(|j| (directions[i] - directions[j]).norm())
            .fold(f64::MAX, f64::min)
    };
    0.5 * (0..directions.len()).map(nearest).sum::<f64>() / directions.len() as f64
}

/// Buffers of one resistance evaluation, grown on first use and kept.
struct Work {
    /// The blob mobility (`3 B x 3 B`, lower triangle), then its Cholesky factor.
    mobility: Mat<f64>,
    /// `K` (`3 B x 6 N`), then `L^-1 K`.
    k: Mat<f64>,
    /// Blob centres and radii.
    blobs: Vec<(Vector3<f64>, f64)>,
    stack: Option<MemBuffer>,
    /// The 12x12 result of [`Multiblob::pair_resistance`].
    pair: Mat<f64>,
}

impl Default for Work {
    fn default() -> Self {
        Work { mobility: Mat::zeros(0, 0), k: Mat::zeros(0, 0), blobs: Vec::new(), stack: None, pair: Mat::zeros(0, 0) }
    }
}

/// Spheres as rigid shells of blobs: `R = K^T M_blob^-1 K`, `K` the rigid motions of each shell
/// (`u_blob = U_i + W_i x (x_blob - x_i)`), `M_blob` the regularised RPY mobility of all blobs. Formed by a
/// Cholesky factorisation of `M_blob` and a triangular solve (`R = Y^T Y`, `L Y = K`), never an inverse.
///
/// Properties: symmetric positive definite for every configuration (the blob mobility is, and `K` has full
/// column rank); exact for an isolated sphere's translation by construction (the shell is rescaled so);
/// the rotational drag of an isolated sphere off by a few per cent at 42 blobs, less with refinement
/// ([`Multiblob::rotational_radius`]); cost `(3 N n_b)^3 / 3` flops per update and `8 (3 N n_b)^2` bytes.
/// The shell has a fixed orientation in the lab frame (the friction depends on positions only).
pub struct Multiblob {
    shell: Shell,
    /// Blob directions of the unit shell.
    directions: Vec<Vector3<f64>>,
    /// Radius of the shell of blob centres, per sphere radius.
    shell_radius: f64,
    /// Blob radius, per sphere radius.
    blob_radius: f64,
    work: Mutex<Work>,
    /// Buffers of [`Multiblob::pair_resistance`] (the near-contact corrections), apart from the cluster's.
    pair_work: Mutex<Work>,
}

impl Multiblob {
    /// The shell of `shell.blobs()` blobs whose radius is half the mean distance between neighbouring blobs
    /// (so that blobs tile the shell), scaled so that an isolated sphere has exactly its Stokes drag.
    pub fn new(shell: Shell) -> Multiblob {
        let directions = geodesic(shell.subdivisions());
        let blob_radius = tiling_radius(&directions);
        let mut m = Multiblob {
            shell,
            directions,
            shell_radius: 1.0,
            blob_radius,
            work: Default::default(),
            pair_work: Default::default(),
        };
        // the drag scales with the length of the shell: rescale it so the hydrodynamic radius is 1
        let r = m.single(1.0);
        let hydrodynamic = r[(0, 0)] / (6.0 * PI);
        m.shell_radius /= hydrodynamic;
        m.blob_radius /= hydrodynamic;
        m
    }

    pub fn shell(&self) -> Shell {
        self.shell
    }

    /// The 6x6 resistance of one isolated sphere of radius 1 in a fluid of viscosity `mu`.
    fn single(&self, mu: f64) -> Mat<f64> {
        let mut r = Mat::zeros(6, 6);
        self.resistance_lower(r.as_mut(), &[Vector3::zeros()], &[1.0], mu).expect("one shell is positive definite");
        r
    }

    /// `(T / (8 pi mu W))^(1/3) / a` of an isolated sphere: its rotational radius over its radius (1 when exact).
    pub fn rotational_radius(&self) -> f64 {
        (self.single(1.0)[(3, 3)] / (8.0 * PI)).cbrt()
    }

    /// Blob radius per sphere radius (after the rescaling).
    pub fn blob_radius(&self) -> f64 {
        self.blob_radius
    }

    /// Bytes of the buffers one evaluation for `n` spheres holds.
    pub fn bytes(shell: Shell, n: usize) -> u64 {
        let b = (3 * n * shell.blobs()) as u64;
        8 * (b * b + b * 6 * n as u64)
    }

    /// The blobs of every sphere into `blobs`, and the lower triangle of their mobility into `m`.
    fn assemble(
        &self,
        m: &mut Mat<f64>,
        blobs: &mut Vec<(Vector3<f64>, f64)>,
        positions: &[Vector3<f64>],
        radii: &[f64],
        mu: f64,
    ) {
        blobs.clear();
        blobs.extend(positions.iter().zip(radii).flat_map(|(x, &a)| {
            self.directions.iter().map(move |d| (x + d * (a * self.shell_radius), a * self.blob_radius))
        }));
        let nb = blobs.len();
        for q in 0..nb {
            let (xq, bq) = blobs[q];
            let s = 1.0 / (6.0 * PI * mu * bq);
            for k in 0..3 {
                for l in 0..3 {
                    m[(3 * q + k, 3 * q + l)] = if k == l { s } else { 0.0 };
                }
            }
            for p in q + 1..nb {
                let (xp, bp) = blobs[p];
                let d = xp - xq;
                let r = d.norm();
                let (f, g) = translational_scalars(bp, bq, r, mu);
                let e = d / r;
                let block = Matrix3::identity() * f + e * e.transpose() * g;
                for k in 0..3 {
                    for l in 0..3 {
                        m[(3 * p + k, 3 * q + l)] = block[(k, l)];
                    }
                }
            }
        }
    }
}

impl Multiblob {
    /// `R = K^T M_blob^-1 K` (lower triangle) in the buffers `w`.
    fn resistance_with(
        &self,
        w: &mut Work,
        mut r: MatMut<'_, f64>,
        positions: &[Vector3<f64>],
        radii: &[f64],
        mu: f64,
    ) -> Result<(), NotPositiveDefinite> {
        let n = positions.len();
        let nb = 3 * n * self.directions.len();
        if w.mobility.nrows() != nb {
            w.mobility = Mat::zeros(nb, nb);
            w.k = Mat::zeros(nb, 6 * n);
            w.stack = Some(dense::scratch(nb));
        }
        self.assemble(&mut w.mobility, &mut w.blobs, positions, radii, mu);
        let stack = w.stack.as_mut().expect("sized above");
        dense::cholesky(w.mobility.as_mut(), stack).map_err(|pivot| NotPositiveDefinite {
            matrix: "M_blob",
            pivot: pivot / (3 * self.directions.len()) * 6,
        })?;
        // K: u_blob = U_i - [r]x W_i, r from the centre of sphere i to the blob
        w.k.fill(0.0);
        for (p, (x, _)) in w.blobs.iter().enumerate() {
            let i = p / self.directions.len();
            let arm = -cross_matrix(&(x - positions[i]));
            for k in 0..3 {
                w.k[(3 * p + k, 6 * i + k)] = 1.0;
                for l in 0..3 {
                    w.k[(3 * p + k, 6 * i + 3 + l)] = arm[(k, l)];
                }
            }
        }
        dense::lower_solve_columns(w.mobility.as_ref(), w.k.as_mut());
        dense::gram_lower(r.as_mut(), w.k.as_ref());
        Ok(())
    }

    /// The 12x12 resistance of spheres `i` (radius `ai`, at `rij` from `j`) and `j` (radius `aj`) alone,
    /// rows `(F_i, T_i, F_j, T_j)`, full (both triangles), in buffers of its own.
    pub fn pair_resistance(&self, ai: f64, aj: f64, rij: &Vector3<f64>, mu: f64) -> [[f64; 12]; 12] {
        let mut w = self.pair_work.lock().unwrap_or_else(|e| e.into_inner());
        let mut r = std::mem::replace(&mut w.pair, Mat::zeros(0, 0));
        if r.nrows() != 12 {
            r = Mat::zeros(12, 12);
        }
        self.resistance_with(&mut w, r.as_mut(), &[*rij, Vector3::zeros()], &[ai, aj], mu)
            .expect("two shells are positive definite");
        let out = std::array::from_fn(|k| std::array::from_fn(|l| if k >= l { r[(k, l)] } else { r[(l, k)] }));
        w.pair = r;
        out
    }
}

impl FarResistance for Multiblob {
    fn name(&self) -> &'static str {
        "multiblob"
    }

    fn resistance_lower(
        &self,
        r: MatMut<'_, f64>,
        positions: &[Vector3<f64>],
        radii: &[f64],
        mu: f64,
    ) -> Result<(), NotPositiveDefinite> {
        let mut w = self.work.lock().unwrap_or_else(|e| e.into_inner());
        self.resistance_with(&mut w, r, positions, radii, mu)
    }

    fn divergence_free(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geodesic_shells_have_their_blob_counts_and_unit_radius() {
        for (k, n) in [(0, 12), (1, 42), (2, 162), (3, 642)] {
            let v = geodesic(k);
            assert_eq!(v.len(), n);
            assert!(v.iter().all(|p| (p.norm() - 1.0).abs() < 1e-14));
            let centroid: Vector3<f64> = v.iter().sum::<Vector3<f64>>() / n as f64;
            assert!(centroid.norm() < 1e-14, "the shell is centred");
        }
    }

    /// An isolated sphere: the translational drag `6 pi mu a` is exact (the calibration), isotropic, and
    /// uncoupled from rotation; the rotational drag approaches `8 pi mu a^3` as the shell is refined.
    #[test]
    fn an_isolated_sphere_has_stokes_drag() {
        let mut previous = f64::INFINITY;
        for shell in [Shell::B42, Shell::B162] {
            let m = Multiblob::new(shell);
            let (a, mu) = (2e-6, 1e-3);
            let mut r = Mat::zeros(6, 6);
            m.resistance_lower(r.as_mut(), &[Vector3::new(1e-6, 0.0, -3e-6)], &[a], mu).expect("spd");
            let zeta = 6.0 * PI * mu * a;
            // the icosahedral shell is centrosymmetric and its symmetry group leaves only isotropic
            // second-rank tensors: R is diagonal and the calibration exact, to round-off
            for k in 0..3 {
                assert!((r[(k, k)] / zeta - 1.0).abs() < 1e-10, "{shell:?}: translation {k}: {:e}", r[(k, k)] / zeta);
            }
            for i in 0..6 {
                for j in 0..i {
                    assert!(r[(i, j)].abs() < 1e-10 * r[(i, i)].abs().min(r[(j, j)].abs()), "{shell:?} ({i}, {j})");
                }
            }
            let rot = (m.rotational_radius() - 1.0).abs();
            assert!(rot < 0.05 && rot < previous, "{shell:?}: rotational radius off by {rot}");
            previous = rot;
        }
    }

    /// Settling velocities of a pair under equal forces along and across the line of centres, from a
    /// 12x12 lower-triangular resistance.
    fn settling(r: &Mat<f64>) -> [f64; 2] {
        use faer::prelude::Solve;
        let full = crate::dense::symmetrized(r.as_ref());
        let llt = full.llt(faer::Side::Lower).expect("spd");
        [0, 1].map(|axis| {
            let mut f = Mat::<f64>::zeros(12, 1);
            f[(axis, 0)] = 1.0;
            f[(6 + axis, 0)] = 1.0;
            let u = llt.solve(&f);
            0.5 * (u[(axis, 0)] + u[(6 + axis, 0)])
        })
    }

    /// Two spheres against the exact two-sphere resistance (Jeffrey & Onishi series, §3): the settling
    /// velocity along and across the line of centres, for equal and unequal spheres at gaps down to a
    /// quarter radius; the error falls as the shell is refined.
    #[test]
    fn a_pair_converges_to_the_exact_two_sphere_resistance() {
        let cache = crate::hydro::lubrication::ScalarCache::default();
        for (ai, aj, gap) in [(1.0, 1.0, 1.0), (1.0, 1.0, 0.25), (1.0, 2.0, 0.5)] {
            let r = ai + aj + gap;
            let rij = Vector3::new(r, 0.0, 0.0);
            let xi = 2.0 * gap / (ai + aj);
            let exact = crate::hydro::lubrication::exact_pair(&cache, ai, aj, &rij, xi, 1.0);
            let mut e = Mat::<f64>::zeros(12, 12);
            for i in 0..12 {
                for j in 0..=i {
                    e[(i, j)] = exact[(i, j)];
                }
            }
            let want = settling(&e);
            let mut errors = Vec::new();
            for shell in [Shell::B42, Shell::B162] {
                let m = Multiblob::new(shell);
                let mut rb = Mat::zeros(12, 12);
                m.resistance_lower(rb.as_mut(), &[rij, Vector3::zeros()], &[ai, aj], 1.0).expect("spd");
                let got = settling(&rb);
                let err = (0..2).map(|k| (got[k] / want[k] - 1.0).abs()).fold(0.0, f64::max);
                errors.push(err);
            }
            // measured: 3.7e-4, 6.5e-4 and 2.7e-3 at 42 blobs, 2.5e-4, 4.0e-4 and 1.7e-3 at 162; the issue's
            // target for 42 blobs is 0.5 %
            assert!(errors[0] < 5e-3, "({ai}, {aj}, gap {gap}): 42 blobs off by {:.2e}", errors[0]);
            assert!(errors[1] < errors[0], "({ai}, {aj}, gap {gap}): errors {errors:?} do not fall with refinement");
        }
    }

    /// Every scheme runs Brownian steps with the model; it is configuration dependent, so the schemes
    /// that step over `tau` build their drift corrections.
    #[test]
    fn every_scheme_steps_with_multiblob() {
        use crate::integrate::Scheme;
        use crate::simulation::Simulation;
        use crate::system::{Fluid, Particle, System};
        let fluid = Fluid { viscosity: 1e-3, density: 1000.0, temperature: 298.15 };
        let x = vec![Vector3::zeros(), Vector3::new(2.2e-6, 0.0, 0.0), Vector3::new(1.1e-6, 2.0e-6, 0.0)];
        for scheme in Scheme::ALL {
            let system = System::at_rest(fluid.clone(), vec![Particle::sphere(1e-6, 1050.0); 3], x.clone());
            let model = crate::hydro::Model::Multiblob(Shell::B42);
            // explicit needs dt below 2 tau_min (7e-8 s); the others take dt > tau
            let dt = if scheme == Scheme::Explicit { 1e-8 } else { 1e-6 };
            let mut sim = Simulation::new(system, model, Default::default(), Vec::new(), scheme.build(), dt, 3);
            assert!(sim.hydro.has_divergence());
            for _ in 0..3 {
                sim.step().unwrap_or_else(|e| panic!("{scheme}: {e}"));
            }
        }
    }
}
