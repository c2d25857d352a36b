//! `rpy_pair` and `rpy_positive_definite` (docs/physics.md §2, §2.1).
//!
//! `rpy_pair` drives two unequal spheres through the full program (scene, hydrodynamics, drag-implicit
//! step) and compares their velocities with the RPY tensors written out here independently of
//! `hydro::rpy`. One step from rest with `dt >> tau` gives `u = (M_m / dt + R)^-1 Q = M Q - O(tau / dt)`,
//! so with `dt = 1e10 tau` the velocities equal `M Q` to ~1e-9 relative.

use super::{scene, simulation, Check, Effort, Report};
use crate::dense::symmetrized;
use crate::hydro::mobility::assemble_rpy_lower;
use crate::hydro::stokes;
use crate::hydro::stresslet::{faxen_strain_blocks, self_strain_mobility, strain_blocks, StrainBlocks};
use faer::Mat;
use nalgebra::{DMatrix, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;
use std::path::Path;

const MU: f64 = 1e-3;

/// Far-field RPY velocities `(U_i, W_i)` of sphere `i` due to `(F_j, T_j)` on sphere `j` (§2), written out
/// as vector formulas; `rij = x_i - x_j`.
pub fn rpy_far(ai: f64, aj: f64, rij: Vector3<f64>, f: Vector3<f64>, t: Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let r = rij.norm();
    let e = rij / r;
    let s = (ai * ai + aj * aj) / (r * r);
    let u =
        ((1.0 + s / 3.0) * f + (1.0 - s) * e.dot(&f) * e) / (8.0 * PI * MU * r) + t.cross(&e) / (8.0 * PI * MU * r * r);
    let w = f.cross(&e) / (8.0 * PI * MU * r * r) + (3.0 * e.dot(&t) * e - t) / (16.0 * PI * MU * r.powi(3));
    (u, w)
}

fn rel(a: Vector3<f64>, b: Vector3<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

fn v3s(v: Vector3<f64>) -> String {
    format!("[{:e}, {:e}, {:e}]", v.x, v.y, v.z)
}

/// Velocities of both spheres after one long step from rest.
fn one_step(x1: Vector3<f64>, f0: Vector3<f64>, t1: Vector3<f64>) -> [Vector3<f64>; 4] {
    let tau = 2.0 * 1050.0 * (2e-6f64).powi(2) / (9.0 * MU);
    let sets = vec![
        format!("integrator.dt={:e}", 1e10 * tau),
        format!("particles.1.position={}", v3s(x1)),
        format!("particles.0.force={}", v3s(f0)),
        format!("particles.1.torque={}", v3s(t1)),
    ];
    let mut sim = simulation(&scene("pair", &sets));
    sim.step().expect("pair step");
    let s = &sim.system.state;
    [s.translational(0), s.angular(0), s.translational(1), s.angular(1)]
}

pub fn rpy_pair(_effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("rpy_pair");
    let (a0, a1) = (2e-6, 1e-6);
    let tol = 1e-7;
    let basis = "O(tau/dt) = 1e-10 + round-off";
    let d = Vector3::new(1.0, 0.7, -0.4).normalize();
    for ratio in [1.01, 1.5, 3.0, 10.0] {
        let r = ratio * (a0 + a1);
        let x1 = d * r;
        // sphere 0 pushed
        let f = Vector3::new(0.3, -1.0, 0.5) * 1e-12;
        let got = one_step(x1, f, Vector3::zeros());
        let (u1, w1) = rpy_far(a1, a0, x1, f, Vector3::zeros());
        let u0 = f / stokes::drag(MU, a0);
        rep.checks.push(Check::new(
            format!("r = {ratio} (a0+a1), F on 0: |U_0 - F/(6 pi mu a0)| / |U_0|"),
            0.0,
            rel(got[0], u0),
            tol,
            basis,
        ));
        rep.checks.push(Check::new(
            format!("r = {ratio} (a0+a1), F on 0: rel. error of U_1"),
            0.0,
            rel(got[2], u1),
            tol,
            basis,
        ));
        rep.checks.push(Check::new(
            format!("r = {ratio} (a0+a1), F on 0: rel. error of W_1"),
            0.0,
            rel(got[3], w1),
            tol,
            basis,
        ));
        rep.checks.push(Check::new(
            format!("r = {ratio} (a0+a1), F on 0: |W_0|, rad/s"),
            0.0,
            got[1].norm(),
            1e-9 * w1.norm(),
            basis,
        ));
        // sphere 1 twisted
        let t = Vector3::new(1.0, 0.2, -0.7) * 1e-18;
        let got = one_step(x1, Vector3::zeros(), t);
        let (u0, w0) = rpy_far(a0, a1, -x1, Vector3::zeros(), t);
        let w1 = t / stokes::rotational_drag(MU, a1);
        rep.checks.push(Check::new(
            format!("r = {ratio} (a0+a1), T on 1: rel. error of U_0"),
            0.0,
            rel(got[0], u0),
            tol,
            basis,
        ));
        rep.checks.push(Check::new(
            format!("r = {ratio} (a0+a1), T on 1: rel. error of W_0"),
            0.0,
            rel(got[1], w0),
            tol,
            basis,
        ));
        rep.checks.push(Check::new(
            format!("r = {ratio} (a0+a1), T on 1: rel. error of W_1"),
            0.0,
            rel(got[3], w1),
            tol,
            basis,
        ));
    }
    // docs/physics.md §2 sign check: sphere j at the origin pushed down makes sphere i at +x spin with W_y < 0.
    let r = 6e-6;
    let got = one_step(Vector3::new(r, 0.0, 0.0), Vector3::new(0.0, 0.0, -1e-12), Vector3::zeros());
    rep.checks.push(Check::new(
        "sign: F_0 = -z, sphere 1 at +x: W_1y = -F/(8 pi mu r^2), rad/s",
        -1e-12 / (8.0 * PI * MU * r * r),
        got[3].y,
        tol,
        basis,
    ));
    rep
}

/// Eigenvalues of the symmetric matrix stored in the lower triangle of `m`.
fn eigenvalues(m: &Mat<f64>) -> Vec<f64> {
    let s = symmetrized(m.as_ref());
    let n = s.nrows();
    let d = DMatrix::from_fn(n, n, |i, j| s[(i, j)]);
    d.symmetric_eigenvalues().iter().cloned().collect()
}

/// The force-torque-stresslet grand mobility (11N, lower triangle) from a force-torque one `ft` (6N, lower
/// triangle) and the stresslet blocks `strain` (§2.3, §2.4).
fn grand_mobility(
    ft: &Mat<f64>,
    x: &[Vector3<f64>],
    a: &[f64],
    strain: fn(f64, f64, &Vector3<f64>, f64) -> StrainBlocks,
) -> Mat<f64> {
    let n = x.len();
    let mut m = Mat::zeros(11 * n, 11 * n);
    for i in 0..6 * n {
        for j in 0..=i {
            m[(i, j)] = ft[(i, j)];
        }
    }
    for j in 0..n {
        for l in 0..5 {
            m[(6 * n + 5 * j + l, 6 * n + 5 * j + l)] = self_strain_mobility(a[j], MU);
        }
        for i in (0..n).filter(|&i| i != j) {
            let b = strain(a[i], a[j], &(x[i] - x[j]), MU);
            for l in 0..5 {
                for k in 0..3 {
                    m[(6 * n + 5 * j + l, 6 * i + k)] = b.us[(k, l)];
                    m[(6 * n + 5 * j + l, 6 * i + 3 + k)] = b.ws[(k, l)];
                }
                if i > j {
                    for c in 0..5 {
                        m[(6 * n + 5 * i + c, 6 * n + 5 * j + l)] = b.es[(c, l)];
                    }
                }
            }
        }
    }
    m
}

/// Grand mobility with the far-field form used at every distance (wrong inside overlap, §2).
fn naive_mobility(x: &[Vector3<f64>], a: &[f64]) -> Mat<f64> {
    let n = x.len();
    let mut m = Mat::zeros(6 * n, 6 * n);
    for j in 0..n {
        for c in 0..6 {
            let mut q = [Vector3::zeros(), Vector3::zeros()];
            q[c / 3][c % 3] = 1.0;
            for i in 0..n {
                let (u, w) = if i == j {
                    (q[0] / stokes::drag(MU, a[i]), q[1] / stokes::rotational_drag(MU, a[i]))
                } else {
                    rpy_far(a[i], a[j], x[i] - x[j], q[0], q[1])
                };
                for k in 0..3 {
                    m[(6 * i + k, 6 * j + c)] = u[k];
                    m[(6 * i + 3 + k, 6 * j + c)] = w[k];
                }
            }
        }
    }
    m
}

pub fn positive_definite(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("rpy_positive_definite");
    let configs = if effort == Effort::Quick { 300 } else { 3000 };
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut worst = f64::INFINITY;
    let mut indefinite = 0usize;
    let mut overlapping_pairs = 0usize;
    type Blocks = fn(f64, f64, &Vector3<f64>, f64) -> StrainBlocks;
    let (mut fts_indefinite, mut faxen_indefinite) = (0usize, 0usize);
    let (mut fts_worst, mut faxen_worst) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..configs {
        let n = rng.random_range(2..=8usize);
        let a: Vec<f64> = (0..n).map(|_| rng.random_range(0.5e-6..2.0e-6)).collect();
        let side = 2e-6 * (n as f64).cbrt();
        let x: Vec<Vector3<f64>> = (0..n)
            .map(|_| {
                Vector3::new(rng.random_range(0.0..side), rng.random_range(0.0..side), rng.random_range(0.0..side))
            })
            .collect();
        for i in 0..n {
            for j in 0..i {
                overlapping_pairs += usize::from((x[i] - x[j]).norm() < a[i] + a[j]);
            }
        }
        let mut m = Mat::zeros(6 * n, 6 * n);
        assemble_rpy_lower(m.as_mut(), &x, &a, MU);
        let ev = eigenvalues(&m);
        let (lo, hi) = ev.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
        worst = worst.min(lo / hi);
        // A symmetric eigensolver is accurate to ~ n eps |M|: below that a sign is round-off. Two equal
        // spheres with coincident centres are one body and make M exactly singular, so near-coincident
        // random pairs legitimately reach that level.
        indefinite += usize::from(lo < -((6 * n) as f64) * f64::EPSILON * hi);
        // the stresslet level (§2.4) on the same configuration, and its Faxen forms inside overlap
        for (blocks, count, worst) in [
            (strain_blocks as Blocks, &mut fts_indefinite, &mut fts_worst),
            (faxen_strain_blocks, &mut faxen_indefinite, &mut faxen_worst),
        ] {
            let ev = eigenvalues(&grand_mobility(&m, &x, &a, blocks));
            let (lo, hi) = ev.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
            *worst = worst.min(lo / hi);
            *count += usize::from(lo < -((11 * n) as f64) * f64::EPSILON * hi);
        }
    }
    rep.checks.push(Check::new(
        format!("regularised RPY: configurations not positive definite (of {configs}, N = 2..8, radii 0.5-2 um, {overlapping_pairs} overlapping pairs)"),
        0.0,
        indefinite as f64,
        0.0,
        "exact, eigenvalues to round-off (6N eps lambda_max)",
    ));
    rep.notes.push(format!("smallest lambda_min / lambda_max over the random configurations: {worst:.3e}"));
    rep.checks.push(Check::new(
        format!("regularised force-torque-stresslet grand mobility (11N): configurations not positive definite (of {configs})"),
        0.0,
        fts_indefinite as f64,
        0.0,
        "exact, eigenvalues to round-off (11N eps lambda_max)",
    ));
    rep.notes.push(format!(
        "11N grand mobility: smallest lambda_min / lambda_max {fts_worst:.3e}; with the Faxen stresslet forms \
         inside overlap {faxen_indefinite} of {configs} indefinite (smallest ratio {faxen_worst:.3e})"
    ));
    rep.checks.push(Check::new(
        "negative control: Faxen stresslet forms inside overlap, configurations indefinite (at least 1 = yes)",
        1.0,
        f64::from(u8::from(faxen_indefinite > 0)),
        0.0,
        "exact: the unregularised forms must fail (docs/physics.md §2.4)",
    ));
    // Negative control: the far-field form inside overlap is indefinite (docs/physics.md §2.1).
    let a = 1e-6;
    let mut neg = 0;
    let edges = [0.3, 0.35, 0.4, 0.46];
    for e in edges {
        let s = e * a;
        let x = vec![
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(s, 0.0, 0.0),
            Vector3::new(0.5 * s, 0.75f64.sqrt() * s, 0.0),
            Vector3::new(0.5 * s, s / (2.0 * 3f64.sqrt()), (2.0f64 / 3.0).sqrt() * s),
        ];
        let ev = eigenvalues(&naive_mobility(&x, &[a; 4]));
        let (lo, hi) = ev.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
        rep.notes.push(format!(
            "far-field RPY inside overlap, tetrahedron edge {e} a: lambda_min / lambda_max = {:.3}",
            lo / hi
        ));
        neg += usize::from(lo < 0.0);
        let mut m = Mat::zeros(24, 24);
        assemble_rpy_lower(m.as_mut(), &x, &[a; 4], MU);
        let lo = eigenvalues(&m).iter().cloned().fold(f64::INFINITY, f64::min);
        rep.checks.push(Check::new(
            format!("regularised RPY, tetrahedron of edge {e} a: lambda_min > 0 (1 = yes)"),
            1.0,
            f64::from(u8::from(lo > 0.0)),
            0.0,
            "exact",
        ));
    }
    rep.checks.push(Check::new(
        "negative control: far-field RPY inside overlap, tetrahedra of edge 0.3-0.46 a, indefinite count",
        edges.len() as f64,
        neg as f64,
        0.0,
        "exact: the unregularised form must fail (docs/physics.md §2.1)",
    ));
    rep
}
