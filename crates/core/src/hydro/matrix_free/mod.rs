//! The far field without a matrix (`hydrodynamics.solver = "iterative"`, docs/methods.md, "Large N"): RPY
//! mobility products by direct summation over the pairs, the Brownian displacement `M^1/2 xi` by a Lanczos
//! (Krylov) approximation (Ando, Chow, Saad & Skolnick, J. Chem. Phys. 137, 064106, 2012), and the solves with
//! `M` by conjugate gradients preconditioned by the self mobilities. Nothing of size `6N x 6N` is stored: the
//! memory is the positions and a Krylov basis of a few tens of `6N` vectors.
//!
//! Every product sums each sphere's row in the same order on any number of threads, so a step is bit for bit
//! the same on 1 or 2 threads. Each Krylov method stops when its relative change (Lanczos) or residual (CG)
//! falls below `tolerance`, and counts its iterations ([`Iterations`]).

mod near;
mod near_solve;
mod sum;

use super::{rpy, NotPositiveDefinite, PairCorrection};
use crate::system::System;
use nalgebra::{DMatrix, Vector3};
use std::sync::{Arc, Mutex};

/// The most iterations of one Krylov solve before it gives up (and is counted as unconverged).
const MAX_ITERATIONS: usize = 400;

/// Iterations of the Krylov methods since the counts were last taken.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Iterations {
    /// Mobility products.
    pub products: u64,
    /// Krylov solves and square roots, and how many reached `MAX_ITERATIONS` unconverged.
    pub solves: u64,
    pub unconverged: u64,
    /// The most iterations one of them took.
    pub most: u64,
}

/// The spheres of the last update and the Krylov buffers.
pub struct MatrixFree {
    /// Relative residual of the CG solves (the velocities' accuracy).
    tolerance: f64,
    /// Relative change at which Lanczos stops (the Brownian displacements' accuracy).
    noise_tolerance: f64,
    /// The spheres and the product's buffers.
    spheres: Mutex<sum::Spheres>,
    /// Krylov basis and scratch (behind a lock: the products are asked for through `&self`).
    krylov: Mutex<Krylov>,
    /// A copy of the vector of an in-place product.
    copy: Mutex<Vec<f64>>,
    /// Shared with the copies of [`sharing_counts`](Self::sharing_counts) (the drift's displaced buffers),
    /// so that a run's counts include their solves.
    counts: Arc<Mutex<Iterations>>,
    /// The iterations of the last near-field solve, to repeat in the next one ([`pair_solves`](Self::pair_solves)).
    paired: Mutex<Paired>,
    /// `rpy+lubrication`: the pair corrections ([`near`]) and the vectors of their solves ([`near_solve`]).
    near: Option<Mutex<near::NearField>>,
    near_buffers: Mutex<Vec<Vec<f64>>>,
}

/// Whether two solves are paired: the second takes as many iterations as the first.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Paired {
    Off,
    First,
    Second(usize),
}

#[derive(Default)]
struct Krylov {
    basis: Vec<Vec<f64>>,
    w: Vec<f64>,
    y: Vec<f64>,
    last: Vec<f64>,
    r: Vec<f64>,
    p: Vec<f64>,
    z: Vec<f64>,
    ap: Vec<f64>,
}

impl MatrixFree {
    /// Empty buffers (they grow at the first update); the solves stop at relative residual `tolerance`,
    /// the square roots at relative change `noise_tolerance`.
    pub fn new(tolerance: f64, noise_tolerance: f64) -> MatrixFree {
        MatrixFree {
            tolerance,
            noise_tolerance,
            spheres: Mutex::new(sum::Spheres::default()),
            krylov: Mutex::new(Krylov::default()),
            copy: Mutex::new(Vec::new()),
            counts: Arc::new(Mutex::new(Iterations::default())),
            paired: Mutex::new(Paired::Off),
            near: None,
            near_buffers: Mutex::new(Vec::new()),
        }
    }

    /// Empty buffers with the tolerances and near field of `self` whose iteration counts go to `self`'s;
    /// `brownian` as in [`with_near_field`](Self::with_near_field).
    pub fn sharing_counts(&self, brownian: bool) -> MatrixFree {
        let mut copy = MatrixFree::new(self.tolerance, self.noise_tolerance);
        copy.counts = self.counts.clone();
        match &self.near {
            Some(near) => copy.with_near_field(lock(near).correction(), brownian),
            None => copy,
        }
    }

    /// The next two near-field solves take the same number of iterations: the first until it converges, the
    /// second as many. For a difference of solves at two configurations `delta` apart divided by `delta`
    /// (the random finite difference of the drift), the Krylov iterates are smooth functions of the
    /// configuration at a fixed count, so the solver's error cancels to `O(delta)`; with each solve stopped
    /// on its own the counts could differ by one and leave an error of `tolerance / delta` in the quotient.
    pub fn pair_solves(&self) {
        if self.near.is_some() {
            *lock(&self.paired) = Paired::First;
        }
    }

    /// Adds the sparse near field `correction` (`rpy+lubrication`: `R = M^-1 + R_nf`); `brownian`: the
    /// Brownian force's pair factors are needed.
    pub fn with_near_field(mut self, correction: Arc<dyn PairCorrection>, brownian: bool) -> MatrixFree {
        self.near = Some(Mutex::new(near::NearField::new(correction, brownian)));
        self
    }

    /// Takes the configuration of `system` (every sphere a degree of freedom).
    pub fn update(&mut self, system: &System) -> Result<(), NotPositiveDefinite> {
        let radii: Vec<f64> = system.particles.iter().map(|p| p.radius).collect();
        let mu = system.fluid.viscosity;
        self.set(&system.state.positions, radii.iter().copied(), mu);
        match &self.near {
            Some(near) => lock(near).update(&system.state.positions, &radii, mu),
            None => Ok(()),
        }
    }

    /// How many standard normals the Brownian operations take: 6N, and 12 per near-field pair.
    pub fn noise_len(&self) -> usize {
        6 * lock(&self.spheres).len() + self.near.as_ref().map_or(0, |n| lock(n).noise_len())
    }

    /// Near-field pairs of the last update (0 without a near field).
    pub fn near_pairs(&self) -> usize {
        self.near.as_ref().map_or(0, |n| lock(n).len())
    }

    /// `out = R x`: `M^-1 x` by conjugate gradients, plus `R_nf x`.
    pub fn resistance_mul(&self, x: &[f64], out: &mut [f64]) {
        self.solve(x, out);
        if let Some(near) = &self.near {
            lock(near).mul_add(x, out);
        }
    }

    /// `x <- R^-1 x`: `M x`, or with a near field by CG preconditioned with `M` ([`near_solve`]).
    pub fn mobility_mul(&self, x: &mut [f64]) {
        match &self.near {
            None => self.mul_in_place(x),
            Some(_) => self.near_solve(x, None),
        }
    }

    /// `out = B xi` of covariance `R` (`xi`: [`noise_len`](Self::noise_len) normals): `C xi_1`,
    /// `C C^T = M^-1` ([`inv_sqrt_in_place`](Self::inv_sqrt_in_place)), plus `N xi_2` pair by pair.
    pub fn brownian_force(&self, xi: &[f64], out: &mut [f64]) {
        let n = out.len();
        out.copy_from_slice(&xi[..n]);
        self.force_in_place(out, &xi[n..]);
    }

    /// `force <- C force + N pairs`, [`brownian_force`](Self::brownian_force) on its first normals in place.
    fn force_in_place(&self, force: &mut [f64], pairs: &[f64]) {
        self.inv_sqrt_in_place(force);
        if let Some(near) = &self.near {
            lock(near).add_noise(pairs, force);
        }
    }

    /// `xi[..6N] <-` a displacement of covariance `R^-1` from `xi` ([`noise_len`](Self::noise_len)
    /// normals): `B xi` ([`sqrt_mul`](Self::sqrt_mul)), or with a near field `R^-1 (C xi_1 + N xi_2)`
    /// ([`brownian_force`](Self::brownian_force), then a solve: covariance `R^-1 R R^-1`).
    pub fn brownian_displacement(&self, xi: &mut [f64]) {
        let n = 6 * lock(&self.spheres).len();
        if self.near.is_none() {
            return self.sqrt_mul(&mut xi[..n]);
        }
        let (force, pairs) = xi.split_at_mut(n);
        self.force_in_place(force, pairs);
        self.near_solve(force, None);
    }

    /// Takes spheres of `radii` at `positions` in a fluid of `viscosity`.
    pub fn set(&mut self, positions: &[Vector3<f64>], radii: impl IntoIterator<Item = f64>, viscosity: f64) {
        lock(&self.spheres).set(positions, radii, viscosity);
    }

    /// The solves' and the square roots' tolerances.
    pub fn tolerances(&self) -> (f64, f64) {
        (self.tolerance, self.noise_tolerance)
    }

    /// `x <- M x`.
    pub fn mul_in_place(&self, x: &mut [f64]) {
        let mut copy = lock(&self.copy);
        copy.clear();
        copy.extend_from_slice(x);
        self.mul(&copy, x);
    }

    /// The iteration counts since the last call, reset.
    pub fn take_iterations(&self) -> Iterations {
        std::mem::take(&mut *lock(&self.counts))
    }

    /// Bytes held: the configuration and the Krylov basis at its largest so far.
    pub fn bytes(&self) -> u64 {
        let k = lock(&self.krylov);
        let n = lock(&self.spheres).len();
        let near = self.near.as_ref().map_or(0, |near| lock(near).bytes() + 6 * 6 * n as u64 * 8);
        (8 * (11 * n + (k.basis.len() + 7) * 6 * n)) as u64 + near
    }

    /// Bytes held at most for `n` spheres: the configuration and a full Krylov basis.
    pub fn bytes_bound(n: usize) -> u64 {
        (8 * (11 * n + (MAX_ITERATIONS + 8) * 6 * n)) as u64
    }

    /// `out = M x`: the RPY grand mobility (docs/physics.md §2, §2.1) by summation over the pairs
    /// ([`sum`]), in parallel over the spheres.
    pub fn mul(&self, x: &[f64], out: &mut [f64]) {
        lock(&self.counts).products += 1;
        lock(&self.spheres).mul(x, out);
    }

    /// The self mobilities (the diagonal of `M`), 6N.
    fn diagonal(&self, out: &mut Vec<f64>) {
        out.clear();
        let s = lock(&self.spheres);
        for i in 0..s.len() {
            let (t, r) = rpy::self_mobility(s.radius(i), s.viscosity());
            out.extend([t, t, t, r, r, r]);
        }
    }

    /// `xi <- B xi` with `B B^T = M` (for `xi ~ N(0, I)`, covariance `M`): `B = D^-1 (D M D)^1/2`, `D` the
    /// inverse square roots of the self mobilities, so that Lanczos works on the unit-diagonal `D M D` (in SI
    /// units `M`'s rotational entries are `1 / a^2` times its translational ones: a condition number of
    /// 1e13 for micron spheres, against 10 to 100 for `D M D`), to the tolerance.
    pub fn sqrt_mul(&self, xi: &mut [f64]) {
        let d = self.scaling();
        self.lanczos(xi, f64::sqrt, |x, out| self.scaled_mul(&d, x, out));
        xi.iter_mut().zip(&d).for_each(|(x, d)| *x /= d);
    }

    /// `xi <- C xi` with `C C^T = M^-1` (covariance `M^-1`, the far field's `R`): `C = D (D M D)^-1/2`, as
    /// [`sqrt_mul`](Self::sqrt_mul).
    pub fn inv_sqrt_in_place(&self, xi: &mut [f64]) {
        let d = self.scaling();
        self.lanczos(xi, |l| 1.0 / l.sqrt(), |x, o| self.scaled_mul(&d, x, o));
        xi.iter_mut().zip(&d).for_each(|(x, d)| *x *= d);
    }

    /// `D`: the inverse square roots of the self mobilities (6N).
    fn scaling(&self) -> Vec<f64> {
        let mut d = Vec::new();
        self.diagonal(&mut d);
        d.iter_mut().for_each(|x| *x = 1.0 / x.sqrt());
        d
    }

    /// `out = D M D x`.
    fn scaled_mul(&self, d: &[f64], x: &[f64], out: &mut [f64]) {
        let mut dx = lock(&self.copy);
        dx.clear();
        dx.extend(x.iter().zip(d).map(|(x, d)| x * d));
        self.mul(&dx, out);
        out.iter_mut().zip(d).for_each(|(o, d)| *o *= d);
    }

    /// `out = M^-1 x = R x`, by conjugate gradients.
    pub fn solve(&self, x: &[f64], out: &mut [f64]) {
        let mut diag = Vec::new();
        self.diagonal(&mut diag);
        self.cg(x, out, &diag, |v, o| self.mul(v, o));
    }

    /// `rhs <- (M_m + dt R)^-1 rhs` with `R = M^-1` and `M_m = diag(m)` (§5.2): as
    /// `M S G^-1 S^-1 rhs`, `S = M_m^1/2`, `G = S M S + dt I` (symmetric positive definite, conditioned as
    /// `(tau_max + dt) / (tau_min + dt)`), so each CG iteration is one mobility product.
    pub fn solve_shifted(&self, m: &[f64], dt: f64, rhs: &mut [f64]) {
        let n = rhs.len();
        if self.near.is_some() {
            // (M_m + dt R)^-1 rhs = (M^-1 + R_nf + M_m / dt)^-1 rhs / dt
            rhs.iter_mut().for_each(|r| *r /= dt);
            return self.near_solve(rhs, Some((m, dt)));
        }
        let s: Vec<f64> = m.iter().map(|m| m.sqrt()).collect();
        let b: Vec<f64> = rhs.iter().zip(&s).map(|(r, s)| r / s).collect();
        let mut diag = Vec::new();
        self.diagonal(&mut diag);
        diag.iter_mut().zip(m).for_each(|(d, m)| *d = m * *d + dt);
        let mut g = vec![0.0; n];
        let mut scratch = vec![0.0; n];
        self.cg(&b, &mut g, &diag, |v, o| {
            scratch.iter_mut().zip(v.iter().zip(&s)).for_each(|(t, (v, s))| *t = v * s);
            self.mul(&scratch, o);
            o.iter_mut().zip(v.iter().zip(&s)).for_each(|(o, (v, s))| *o = *o * s + dt * v);
        });
        g.iter_mut().zip(&s).for_each(|(g, s)| *g *= s);
        self.mul(&g, rhs);
    }

    /// The largest rate of `M_m^-1 R` (1/s), `1 / lambda_min(S M S)`, from 30 Lanczos steps on `S M S`
    /// (the smallest Ritz value, a slight over-estimate of `lambda_min`), plus a Gershgorin bound of the
    /// near field's (an upper bound of the sum's).
    pub fn max_rate(&self, m: &[f64]) -> f64 {
        let n = m.len();
        let s: Vec<f64> = m.iter().map(|m| m.sqrt()).collect();
        let mut v: Vec<f64> = (0..n).map(|k| 1.0 + (k % 7) as f64 * 0.1).collect();
        let mut scratch = vec![0.0; n];
        let (alpha, beta) = self.tridiagonal(&mut v, 30, &mut |x: &[f64], o: &mut [f64]| {
            scratch.iter_mut().zip(x.iter().zip(&s)).for_each(|(t, (x, s))| *t = x * s);
            self.mul(&scratch, o);
            o.iter_mut().zip(&s).for_each(|(o, s)| *o *= s);
        });
        let t = tridiagonal_matrix(&alpha, &beta);
        let lowest = t.symmetric_eigenvalues().iter().cloned().fold(f64::INFINITY, f64::min);
        1.0 / lowest + self.near.as_ref().map_or(0.0, |near| lock(near).rate_bound(m))
    }

    /// Lanczos steps on `op` from `v` (overwritten), at most `steps`: the tridiagonal's `alpha`, `beta`, with
    /// the basis kept in the Krylov buffers.
    fn tridiagonal(&self, v: &mut [f64], steps: usize, op: &mut dyn FnMut(&[f64], &mut [f64])) -> (Vec<f64>, Vec<f64>) {
        let mut k = lock(&self.krylov);
        let n = v.len();
        let norm = dot(v, v).sqrt();
        v.iter_mut().for_each(|x| *x /= norm);
        let (mut alpha, mut beta) = (Vec::new(), Vec::new());
        ensure(&mut k.basis, 1, n);
        k.basis[0].copy_from_slice(v);
        k.w.resize(n, 0.0);
        for j in 0..steps {
            let Krylov { basis, w, .. } = &mut *k;
            op(&basis[j], w);
            let a = dot(&basis[j], w);
            for (i, wi) in w.iter_mut().enumerate() {
                *wi -= a * basis[j][i] + if j > 0 { beta[j - 1] * basis[j - 1][i] } else { 0.0 };
            }
            alpha.push(a);
            let b = dot(w, w).sqrt();
            if b <= 1e-14 * a.abs() {
                break;
            }
            beta.push(b);
            ensure(basis, j + 2, n);
            let (_, next) = basis.split_at_mut(j + 1);
            next[0].iter_mut().zip(w.iter()).for_each(|(x, w)| *x = w / b);
        }
        beta.truncate(alpha.len().saturating_sub(1));
        (alpha, beta)
    }

    /// `xi <- f(A) xi` for the symmetric positive definite `op` (Ando et al. 2012): `|xi| V_m f(T_m) e_1`
    /// after `m` Lanczos steps, `m` the first at which the result changes by less than the tolerance.
    fn lanczos(&self, xi: &mut [f64], f: fn(f64) -> f64, mut op: impl FnMut(&[f64], &mut [f64])) {
        let n = xi.len();
        let norm = dot(xi, xi).sqrt();
        if norm == 0.0 {
            return;
        }
        let mut k = lock(&self.krylov);
        ensure(&mut k.basis, 1, n);
        let Krylov { basis, w, y, last, .. } = &mut *k;
        basis[0].iter_mut().zip(xi.iter()).for_each(|(b, x)| *b = x / norm);
        for v in [&mut *w, &mut *y, &mut *last] {
            v.clear();
            v.resize(n, 0.0);
        }
        let (mut alpha, mut beta) = (Vec::new(), Vec::<f64>::new());
        let mut converged = false;
        let mut steps = 0;
        for j in 0..MAX_ITERATIONS.min(n) {
            steps = j + 1;
            op(&basis[j], w);
            let a = dot(&basis[j], w);
            for (i, wi) in w.iter_mut().enumerate() {
                *wi -= a * basis[j][i] + if j > 0 { beta[j - 1] * basis[j - 1][i] } else { 0.0 };
            }
            alpha.push(a);
            // y_m = |xi| V_m f(T_m) e_1
            let c = function_first_column(&alpha, &beta, f);
            y.iter_mut().for_each(|v| *v = 0.0);
            for (col, &cj) in basis.iter().zip(&c) {
                y.iter_mut().zip(col).for_each(|(y, v)| *y += norm * cj * v);
            }
            let change = y.iter().zip(last.iter()).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
            let size = dot(y, y).sqrt();
            if j > 0 && change <= self.noise_tolerance * size {
                converged = true;
                break;
            }
            std::mem::swap(y, last);
            let b = dot(w, w).sqrt();
            if b <= 1e-14 * a.abs() {
                // an invariant subspace: the result is exact
                std::mem::swap(y, last);
                converged = true;
                break;
            }
            beta.push(b);
            ensure(basis, j + 2, n);
            let (_, next) = basis.split_at_mut(j + 1);
            next[0].iter_mut().zip(w.iter()).for_each(|(x, w)| *x = w / b);
        }
        if !converged {
            std::mem::swap(y, last);
        }
        xi.copy_from_slice(y);
        drop(k);
        self.count(steps, converged);
    }

    /// `out = A^-1 b` for the symmetric positive definite `op`, by conjugate gradients preconditioned by
    /// `diag` (Jacobi), from `out = 0`, to a relative residual of the tolerance.
    fn cg(&self, b: &[f64], out: &mut [f64], diag: &[f64], mut op: impl FnMut(&[f64], &mut [f64])) {
        let n = b.len();
        let mut k = lock(&self.krylov);
        let Krylov { r, p, z, ap, .. } = &mut *k;
        for v in [&mut *r, &mut *p, &mut *z, &mut *ap] {
            v.clear();
            v.resize(n, 0.0);
        }
        out.iter_mut().for_each(|x| *x = 0.0);
        r.copy_from_slice(b);
        let target = self.tolerance * dot(b, b).sqrt();
        z.iter_mut().zip(r.iter().zip(diag)).for_each(|(z, (r, d))| *z = r / d);
        p.copy_from_slice(z);
        let mut rz = dot(r, z);
        let (mut steps, mut converged) = (0, dot(r, r).sqrt() <= target);
        while !converged && steps < MAX_ITERATIONS {
            steps += 1;
            op(p, ap);
            let step = rz / dot(p, ap);
            for i in 0..n {
                out[i] += step * p[i];
                r[i] -= step * ap[i];
            }
            converged = dot(r, r).sqrt() <= target;
            z.iter_mut().zip(r.iter().zip(diag)).for_each(|(z, (r, d))| *z = r / d);
            let rz_next = dot(r, z);
            let ratio = rz_next / rz;
            rz = rz_next;
            p.iter_mut().zip(z.iter()).for_each(|(p, z)| *p = z + ratio * *p);
        }
        drop(k);
        self.count(steps, converged);
    }

    fn count(&self, steps: usize, converged: bool) {
        let mut c = lock(&self.counts);
        c.solves += 1;
        c.unconverged += u64::from(!converged);
        c.most = c.most.max(steps as u64);
    }
}

/// The lock's data even if a panicking thread held it (the buffers are scratch).
fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

/// At least `count` vectors of length `n` in `basis`.
fn ensure(basis: &mut Vec<Vec<f64>>, count: usize, n: usize) {
    while basis.len() < count {
        basis.push(vec![0.0; n]);
    }
    basis.iter_mut().take(count).for_each(|v| v.resize(n, 0.0));
}

fn tridiagonal_matrix(alpha: &[f64], beta: &[f64]) -> DMatrix<f64> {
    let m = alpha.len();
    let mut t = DMatrix::zeros(m, m);
    for j in 0..m {
        t[(j, j)] = alpha[j];
        if j + 1 < m {
            t[(j, j + 1)] = beta[j];
            t[(j + 1, j)] = beta[j];
        }
    }
    t
}

/// `f(T) e_1` for the symmetric tridiagonal `T` of `alpha` (diagonal) and `beta` (off-diagonal), through its
/// eigen-decomposition (eigenvalues clamped at 0 from below: `T` is positive definite up to round-off).
fn function_first_column(alpha: &[f64], beta: &[f64], f: fn(f64) -> f64) -> Vec<f64> {
    let m = alpha.len();
    let t = tridiagonal_matrix(alpha, &beta[..m - 1]);
    let eig = t.symmetric_eigen();
    let q = &eig.eigenvectors;
    (0..m).map(|i| (0..m).map(|k| q[(i, k)] * f(eig.eigenvalues[k].max(f64::MIN_POSITIVE)) * q[(0, k)]).sum()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// `n` spheres of radii 0.5 .. 1.5 um at random in a box with some pairs overlapping, the matrix-free
    /// operator, and the dense `M` of the same spheres (`mobility::assemble_rpy_lower`, symmetrised).
    fn spheres(n: usize, seed: u64) -> (MatrixFree, DMatrix<f64>) {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let side = 2.2e-6 * (n as f64).cbrt() * 1.6;
        let x: Vec<Vector3<f64>> = (0..n).map(|_| Vector3::from_fn(|_, _| rng.random::<f64>() * side)).collect();
        let a: Vec<f64> = (0..n).map(|_| 0.5e-6 + 1e-6 * rng.random::<f64>()).collect();
        let mu = 1e-3;
        let mut mf = MatrixFree::new(1e-10, 1e-10);
        mf.set(&x, a.iter().copied(), mu);
        let mut m = faer::Mat::<f64>::zeros(6 * n, 6 * n);
        super::super::mobility::assemble_rpy_lower(m.as_mut(), &x, &a, mu);
        let dense = DMatrix::from_fn(6 * n, 6 * n, |i, j| if i >= j { m[(i, j)] } else { m[(j, i)] });
        (mf, dense)
    }

    fn relative(a: &[f64], b: &nalgebra::DVector<f64>) -> f64 {
        let d: f64 = a.iter().zip(b.iter()).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt();
        d / b.norm()
    }

    fn noise(n: usize) -> Vec<f64> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        (0..n).map(|_| rng.sample(rand_distr::StandardNormal)).collect()
    }

    /// Paired near-field solves ([`MatrixFree::pair_solves`]): the second takes exactly the first's iterations
    /// (here fewer than it needs on its own, for a harder right-hand side), then solving is back to normal.
    #[test]
    fn paired_solves_take_the_same_iterations() {
        let n = 30;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        // spheres of 1 um on a loose lattice, a few pushed close: close pairs make the solve take a while
        let x: Vec<Vector3<f64>> = (0..n)
            .map(|k| Vector3::new((k % 5) as f64, ((k / 5) % 3) as f64, (k / 15) as f64) * 2.3e-6)
            .map(|p| p + Vector3::from_fn(|_, _| 0.1e-6 * rng.random::<f64>()))
            .collect();
        let lub = crate::hydro::lubrication::Lubrication::new(
            Default::default(),
            crate::hydro::lubrication::Baseline::RpyPair,
        );
        let mut mf = MatrixFree::new(1e-8, 1e-8).with_near_field(Arc::new(lub), false);
        mf.set(&x, vec![1e-6; n], 1e-3);
        lock(mf.near.as_ref().unwrap()).update(&x, &vec![1e-6; n], 1e-3).unwrap();
        let easy: Vec<f64> = (0..6 * n).map(|k| if k % 6 == 2 { 1.0 } else { 0.0 }).collect();
        let hard = noise(6 * n);
        let solve = |b: &[f64]| {
            let mut y = b.to_vec();
            mf.mobility_mul(&mut y);
            mf.take_iterations().most
        };
        let (alone_easy, alone_hard) = (solve(&easy), solve(&hard));
        assert!(alone_easy < alone_hard, "{alone_easy} {alone_hard}: the test needs different counts");
        mf.pair_solves();
        assert_eq!(solve(&easy), alone_easy);
        assert_eq!(solve(&hard), alone_easy, "the second of a pair repeats the first's count");
        assert_eq!(solve(&hard), alone_hard, "and the next is on its own");
    }

    /// The product is the dense RPY mobility's, overlapping and unequal spheres included, to round-off.
    #[test]
    fn the_product_is_the_dense_mobility() {
        let (mf, m) = spheres(40, 1);
        let x = noise(240);
        let mut y = vec![0.0; 240];
        mf.mul(&x, &mut y);
        let exact = &m * nalgebra::DVector::from_column_slice(&x);
        assert!(relative(&y, &exact) < 1e-13, "{}", relative(&y, &exact));
    }

    /// `M^1/2 xi`, `M^-1/2 xi`, `M^-1 x` and `(M_m + dt R)^-1 b` against the dense symmetric square root,
    /// inverse and solve: the Krylov methods at tolerance 1e-10 agree to 1e-8.
    #[test]
    fn the_krylov_functions_are_the_dense_ones() {
        let (mf, m) = spheres(40, 2);
        let n = 240;
        let xi = noise(n);
        let v = nalgebra::DVector::from_column_slice(&xi);
        // D M D and its functions, D = diag(M)^-1/2
        let d = nalgebra::DVector::from_fn(n, |k, _| 1.0 / m[(k, k)].sqrt());
        let dmd = DMatrix::from_fn(n, n, |i, j| d[i] * m[(i, j)] * d[j]);
        let eig = dmd.symmetric_eigen();
        assert!(eig.eigenvalues.min() > 0.0, "RPY is positive definite");
        let f = |g: fn(f64) -> f64| {
            let gd = DMatrix::from_diagonal(&eig.eigenvalues.map(g));
            &eig.eigenvectors * gd * eig.eigenvectors.transpose() * &v
        };
        let mut y = xi.clone();
        mf.sqrt_mul(&mut y);
        let exact = f(f64::sqrt).component_div(&d);
        assert!(relative(&y, &exact) < 1e-8, "sqrt: {}", relative(&y, &exact));
        y.copy_from_slice(&xi);
        mf.inv_sqrt_in_place(&mut y);
        let exact = f(|l| 1.0 / l.sqrt()).component_mul(&d);
        assert!(relative(&y, &exact) < 1e-8, "inverse sqrt: {}", relative(&y, &exact));
        mf.solve(&xi, &mut y);
        let exact = m.clone().lu().solve(&v).expect("M is invertible");
        assert!(relative(&y, &exact) < 1e-8, "solve: {}", relative(&y, &exact));
        // masses of 1 and 0.5 um spheres of density 1050, dt of the order of their relaxation times
        let mass: Vec<f64> = (0..n).map(|k| if k % 6 < 3 { 4e-15 } else { 1e-27 }).collect();
        let dt = 1e-7;
        let shifted = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&mass))
            + m.clone().try_inverse().expect("M is invertible") * dt;
        let exact = shifted.lu().solve(&v).expect("solvable");
        y.copy_from_slice(&xi);
        mf.solve_shifted(&mass, dt, &mut y);
        assert!(relative(&y, &exact) < 1e-8, "shifted: {}", relative(&y, &exact));
        let counts = mf.take_iterations();
        assert!(counts.solves == 4 && counts.unconverged == 0, "{counts:?}");
    }
}
