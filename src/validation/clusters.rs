//! Clusters of touching spheres (docs/physics.md §2.2, docs/validation.md, `clusters`): the drag of
//! rigidly translating doublets and straight chains, where the force-torque-level models are known to be off.
//!
//! The multiblob model is checked against the exact two-sphere solution (Stimson & Jeffery's bispherical
//! series along the line of centres; the Jeffrey-Onishi series of §3 across it). For chains, where no closed
//! form exists, the reference is the multiblob model extrapolated in the shell resolution: its error falls as
//! `1/n_b` (the blob spacing squared), so `f_inf = (162 f_162 - 42 f_42) / 120`. The extrapolation is checked on
//! the doublets, where the exact answer is known.

use super::nearfield::{brenner, stimson_jeffery};
use super::{Check, Effort, Report};
use crate::hydro::lubrication::{exact_pair, ScalarCache};
use crate::hydro::multiblob::{Multiblob, Shell};
use crate::hydro::{Hydrodynamics, Model};
use crate::system::{Fluid, Particle, System};
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::path::Path;

const MU: f64 = 1e-3;
const A: f64 = 1e-6;

/// The hydrodynamics of equal spheres (radius `A`) at `positions` with `model`, updated (`factor`: with the
/// Cholesky factor of `R`, for solves).
fn hydrodynamics(model: Model, positions: &[Vector3<f64>], factor: bool) -> Hydrodynamics {
    let fluid = Fluid { viscosity: MU, density: 1000.0, temperature: 0.0 };
    let n = positions.len();
    let system = System::at_rest(fluid, vec![Particle::sphere(A, 1000.0); n], positions.to_vec());
    let mut hydro = Hydrodynamics::new(model, &system, factor, Default::default());
    hydro.update(&system).expect("a cluster's resistance is positive definite");
    hydro
}

/// Drag per sphere, in units of `6 pi mu a U`, of spheres at `positions` translating rigidly (no rotation)
/// along `axis` with `model`: `sum_i (R U)_i . axis / (N 6 pi mu a U)`.
pub fn rigid_drag(model: Model, positions: &[Vector3<f64>], axis: usize) -> f64 {
    let n = positions.len();
    let hydro = hydrodynamics(model, positions, false);
    let mut u = vec![0.0; 6 * n];
    for i in 0..n {
        u[6 * i + axis] = 1.0;
    }
    let mut f = vec![0.0; 6 * n];
    hydro.resistance_mul(&u, &mut f);
    (0..n).map(|i| f[6 * i + axis]).sum::<f64>() / (n as f64 * 6.0 * PI * MU * A)
}

/// Force on sphere 0, in units of `6 pi mu a U`, when two spheres at `positions` approach each other along x
/// with velocities `+U` and `-U` (the squeeze flow), with `model`.
pub fn squeeze_drag(model: Model, positions: &[Vector3<f64>]) -> f64 {
    let hydro = hydrodynamics(model, positions, false);
    let mut u = vec![0.0; 12];
    (u[0], u[6]) = (1.0, -1.0);
    let mut f = vec![0.0; 12];
    hydro.resistance_mul(&u, &mut f);
    f[0] / (6.0 * PI * MU * A)
}

/// Mean settling velocity, in units of the isolated sphere's, of free spheres at `positions` under equal
/// forces along `axis` with `model` (`U = R^-1 F`, rotations free).
pub fn free_settling(model: Model, positions: &[Vector3<f64>], axis: usize) -> f64 {
    let n = positions.len();
    let mut hydro = hydrodynamics(model, positions, true);
    let zeta = 6.0 * PI * MU * A;
    let mut u = vec![0.0; 6 * n];
    for i in 0..n {
        u[6 * i + axis] = zeta; // F = zeta: the isolated sphere's velocity is 1
    }
    hydro.solve_resistance(&mut u);
    (0..n).map(|i| u[6 * i + axis]).sum::<f64>() / n as f64
}

/// `count` spheres placed at random (seeded) in a ball whose volume fraction they fill to `phi`, no two
/// centres closer than `2.1 a` (gaps of at least a tenth of a radius, which the shells resolve). Random
/// sequential addition jams near `phi = 0.3` for 30 spheres: it gives up after 10^7 tries.
pub fn random_cluster(count: usize, phi: f64, seed: u64) -> Vec<Vector3<f64>> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let radius = A * (count as f64 / phi).cbrt();
    let mut x: Vec<Vector3<f64>> = Vec::new();
    for tries in 0.. {
        if x.len() == count {
            break;
        }
        assert!(tries < 10_000_000, "random_cluster: {count} spheres do not fit at volume fraction {phi}");
        let p = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let p = p * (radius - A);
        if p.norm() <= radius - A && x.iter().all(|q| (q - p).norm() >= 2.1 * A) {
            x.push(p);
        }
    }
    x
}

/// Three touching spheres at the corners of an equilateral triangle in the x-y plane.
pub fn triangle() -> Vec<Vector3<f64>> {
    let h = 3f64.sqrt() * A;
    vec![Vector3::zeros(), Vector3::new(2.0 * A, 0.0, 0.0), Vector3::new(A, h, 0.0)]
}

/// Four touching spheres at the corners of a regular tetrahedron (one face in the x-y plane).
pub fn tetrahedron() -> Vec<Vector3<f64>> {
    let mut x = triangle();
    x.push(Vector3::new(A, A / 3f64.sqrt(), 2.0 * A * (2.0f64 / 3.0).sqrt()));
    x
}

/// `count` touching spheres in a line along x.
pub fn chain(count: usize) -> Vec<Vector3<f64>> {
    (0..count).map(|i| Vector3::new(2.0 * A * i as f64, 0.0, 0.0)).collect()
}

/// [`rigid_drag`] of the bare shells of blobs (the multiblob far field without its near-field correction).
pub fn shells_drag(shell: Shell, positions: &[Vector3<f64>], axis: usize) -> f64 {
    use crate::hydro::FarResistance;
    let n = positions.len();
    let mut r = faer::Mat::<f64>::zeros(6 * n, 6 * n);
    Multiblob::new(shell).resistance_lower(r.as_mut(), positions, &vec![A; n], MU).expect("shells are spd");
    let mut u = vec![0.0; 6 * n];
    (0..n).for_each(|i| u[6 * i + axis] = 1.0);
    let mut f = vec![0.0; 6 * n];
    crate::dense::symmetric_lower_mul(r.as_ref(), &u, &mut f);
    (0..n).map(|i| f[6 * i + axis]).sum::<f64>() / (n as f64 * 6.0 * PI * MU * A)
}

/// [`free_settling`] of the bare shells.
pub fn shells_settling(shell: Shell, positions: &[Vector3<f64>], axis: usize) -> f64 {
    use crate::hydro::FarResistance;
    use faer::prelude::Solve;
    let n = positions.len();
    let mut r = faer::Mat::<f64>::zeros(6 * n, 6 * n);
    Multiblob::new(shell).resistance_lower(r.as_mut(), positions, &vec![A; n], MU).expect("shells are spd");
    let llt = crate::dense::symmetrized(r.as_ref()).llt(faer::Side::Lower).expect("shells are spd");
    let mut f = faer::Mat::<f64>::zeros(6 * n, 1);
    (0..n).for_each(|i| f[(6 * i + axis, 0)] = 6.0 * PI * MU * A);
    let u = llt.solve(&f);
    (0..n).map(|i| u[(6 * i + axis, 0)]).sum::<f64>() / n as f64
}

/// The bare shells' drags at 42 and 162 blobs and their extrapolation to an infinitely fine shell.
pub fn shells(positions: &[Vector3<f64>], axis: usize) -> [f64; 3] {
    let f42 = shells_drag(Shell::B42, positions, axis);
    let f162 = shells_drag(Shell::B162, positions, axis);
    [f42, f162, (162.0 * f162 - 42.0 * f42) / 120.0]
}

pub fn clusters(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("clusters");
    let cache = ScalarCache::default();
    // doublets: exact along (two series) and across (Jeffrey-Onishi) the line of centres
    for r in [2.0, 2.05, 2.5, 4.0] {
        let x = [Vector3::zeros(), Vector3::new(r * A, 0.0, 0.0)];
        // the gap floored at the default roughness, as the models do
        let s = exact_pair(&cache, 1.0, 1.0, &Vector3::new(r, 0.0, 0.0), (r - 2.0).max(1e-3), 1.0);
        let norm = 6.0 * PI;
        let exact = [(s[(0, 0)] + s[(0, 6)]) / norm, (s[(1, 1)] + s[(1, 7)]) / norm];
        if r > 2.0 {
            rep.checks.push(Check::new(
                format!("doublet r = {r} a along: Jeffrey-Onishi series against Stimson-Jeffery"),
                stimson_jeffery(r),
                exact[0],
                1e-4,
                "series truncation of the resistance functions (1e-4 near contact, §3)",
            ));
        }
        if r > 2.0 {
            // approaching spheres (x[1] is at +x: sphere 0 moves toward it)
            let toward = [Vector3::zeros(), Vector3::new(r * A, 0.0, 0.0)];
            let model = squeeze_drag(Model::Multiblob(Shell::B42), &toward);
            // within two blob spacings (relative gap 0.97 at 42 blobs) the model is the exact pair
            let (tolerance, basis) = if r - 2.0 < 4.0 * Multiblob::new(Shell::B42).blob_radius() {
                (1e-4, "series truncation (1e-4 near contact, §3): the near field makes the pair exact")
            } else {
                (5e-3, "bare shells beyond the near field's reach: target of 0.5 % at 42 blobs (issue #13)")
            };
            rep.checks.push(Check::new(
                format!("doublet r = {r} a approaching: multiblob 42 against Brenner"),
                brenner(r),
                model,
                tolerance,
                basis,
            ));
        }
        for (axis, name) in [(0, "along"), (1, "across")] {
            let [f42, f162, extrapolated] = shells(&x, axis);
            rep.checks.push(Check::new(
                format!("doublet r = {r} a {name}: bare shells of 42"),
                exact[axis],
                f42,
                5e-3,
                "target of 0.5 % at 42 blobs (issue #13)",
            ));
            rep.checks.push(Check::new(
                format!("doublet r = {r} a {name}: bare shells of 162"),
                exact[axis],
                f162,
                (f42 / exact[axis] - 1.0).abs(),
                "must improve on 42 blobs",
            ));
            rep.checks.push(Check::new(
                format!("doublet r = {r} a {name}: bare shells extrapolated"),
                exact[axis],
                extrapolated,
                (f162 / exact[axis] - 1.0).abs().max(2e-4),
                "must improve on 162 blobs (or be within 2e-4: the series' own accuracy)",
            ));
        }
    }
    // chains: the force-torque-level models against the extrapolated multiblob reference
    let counts: &[usize] = if effort == Effort::Quick { &[3] } else { &[3, 5, 10] };
    let mut table = vec![
        "| chain | direction | rpy | rpy+lubrication | stokesian | multiblob 42 | shells 42 | shells 162 | reference |"
            .to_string(),
        "|---|---|---|---|---|---|---|---|---|".to_string(),
    ];
    for &n in counts {
        let x = chain(n);
        for (axis, name) in [(0, "along"), (1, "across")] {
            let [s42, s162, reference] = shells(&x, axis);
            let rpy = rigid_drag(Model::Rpy, &x, axis);
            let lub = rigid_drag(Model::RpyLubrication, &x, axis);
            let sd = rigid_drag(Model::Stokesian, &x, axis);
            let model = rigid_drag(Model::Multiblob(Shell::B42), &x, axis);
            rep.checks.push(Check::new(
                format!("chain of {n} {name}: stokesian against the extrapolated shells"),
                reference,
                sd,
                2e-2,
                "target of 2 % for stresslet-level Stokesian dynamics (issue #13)",
            ));
            rep.checks.push(Check::new(
                format!("chain of {n} {name}: multiblob 42 against the extrapolated shells"),
                reference,
                model,
                5e-3,
                "target of 0.5 % at 42 blobs (issue #13)",
            ));
            if axis == 0 {
                // the documented defect that stresslet-level Stokesian dynamics removes (issue #13)
                rep.checks.push(Check::at_least(
                    format!("chain of {n} along: rpy+lubrication overshoots the drag (negative case)"),
                    0.03,
                    lub / reference - 1.0,
                    "force-torque-level SD with pairwise corrections overshoots touching chains by 5-20 % \
                     (Durlofsky, Brady & Bossis 1987): must stay visible",
                ));
            }
            let err = |f: f64| format!("{f:.4} ({:+.1} %)", 100.0 * (f / reference - 1.0));
            table.push(format!(
                "| {n} | {name} | {} | {} | {} | {} | {} | {} | {reference:.4} |",
                err(rpy),
                err(lub),
                err(sd),
                err(model),
                err(s42),
                err(s162)
            ));
        }
    }
    // clusters of free spheres settling under equal forces: the aggregate case of issue #13
    let mut settling = vec![
        "| cluster | rpy | rpy+lubrication | stokesian | multiblob 42 | multiblob 162 | bare shells 162 | reference |"
            .to_string(),
        "|---|---|---|---|---|---|---|---|".to_string(),
    ];
    let mut cases = vec![("touching triangle".to_string(), triangle()), ("touching tetrahedron".into(), tetrahedron())];
    let randoms: &[(usize, f64)] = if effort == Effort::Quick { &[(10, 0.15)] } else { &[(20, 0.15), (30, 0.25)] };
    for &(count, phi) in randoms {
        cases.push((format!("random cluster of {count} (phi {phi})"), random_cluster(count, phi, 7)));
    }
    for (name, x) in &cases {
        // free spheres turn and roll against each other: the reference is the whole multiblob model (its near
        // field carries the exact lubrication of touching pairs, which bare shells miss), extrapolated
        let model = free_settling(Model::Multiblob(Shell::B42), x, 2);
        let m162 = free_settling(Model::Multiblob(Shell::B162), x, 2);
        let reference = (162.0 * m162 - 42.0 * model) / 120.0;
        let s162 = shells_settling(Shell::B162, x, 2);
        let rpy = free_settling(Model::Rpy, x, 2);
        let lub = free_settling(Model::RpyLubrication, x, 2);
        let sd = free_settling(Model::Stokesian, x, 2);
        rep.checks.push(Check::new(
            format!("{name} settling: stokesian against the extrapolated multiblob"),
            reference,
            sd,
            2e-2,
            "target of 2 % for stresslet-level Stokesian dynamics (issue #13)",
        ));
        rep.checks.push(Check::new(
            format!("{name} settling: multiblob 42 against the extrapolated multiblob"),
            reference,
            model,
            5e-3,
            "target of 0.5 % at 42 blobs (issue #13)",
        ));
        let pct = |f: f64| format!("{f:.4} ({:+.1} %)", 100.0 * (f / reference - 1.0));
        settling.push(format!(
            "| {name} | {} | {} | {} | {} | {} | {} | {reference:.4} |",
            pct(rpy),
            pct(lub),
            pct(sd),
            pct(model),
            pct(m162),
            pct(s162)
        ));
    }
    rep.notes.push(format!(
        "Clusters of free spheres settling under equal forces (random clusters: gaps >= 0.1 a, seed 7), mean \
         velocity over the isolated sphere's (error against the multiblob model, near field included, extrapolated \
         from 42 and 162 blobs; bare shells have no lubrication between touching spheres):\n\n{}",
        settling.join("\n")
    ));
    rep.notes.push(format!(
        "Drag per sphere of rigidly translating straight chains of touching spheres, in units of 6 pi mu a U \
         (error against the extrapolated multiblob reference):\n\n{}",
        table.join("\n")
    ));
    rep
}
