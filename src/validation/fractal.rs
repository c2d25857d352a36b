//! `fractal` (docs/physics.md §9): the aggregate generator (`[[aggregate]]`). Every aggregate obeys
//! `N = k_f (R_g / a)^D_f` to round-off, is connected and has no overlap. The structure is checked too,
//! since `R_g` alone can be matched with the wrong structure: the cumulative pair count `C(r)` of a fractal
//! grows as `r^D_f` between the primary size and `R_g` (the pair correlation as `r^(D_f - 3)`). Its slope is
//! measured between `0.1 R_g` and `0.25 R_g`, pooled over seeds; the finite size bends it down towards
//! `R_g`, which the tolerance allows (measured: 0.05 at 4000 spheres, 0.1 at 2000).
//! The negative case is particle-cluster growth alone, which matches `R_g` with a dense core and a stringy
//! rim: its slope falls by 0.25-0.28 across the same range, against 0.04-0.1 for cluster-cluster.

use super::{Check, Effort, Report};
use crate::geometry::fractal::{radius_of_gyration, tunable_cluster_cluster, tunable_particle_cluster};
use nalgebra::Vector3;
use rand::SeedableRng;
use std::path::Path;

const DF: f64 = 1.8;
const KF: f64 = 1.3;

/// Local slopes of the pooled `ln C(r)` against `ln r` over `[0.1, 0.16]` and `[0.16, 0.25]` in `R_g`.
fn slopes(aggregates: &[Vec<Vector3<f64>>]) -> (f64, f64) {
    let edges = [0.1, 0.1581, 0.25];
    let mut c = [0.0f64; 3];
    for x in aggregates {
        let rg = radius_of_gyration(x);
        for i in 0..x.len() {
            for j in 0..i {
                let r = (x[i] - x[j]).norm() / rg;
                for (k, e) in edges.iter().enumerate() {
                    if r < *e {
                        c[k] += 1.0;
                    }
                }
            }
        }
    }
    let s = |k: usize| (c[k + 1] / c[k]).ln() / (edges[k + 1] / edges[k]).ln();
    (s(0), s(1))
}

/// The worst departures from the law, from contact (overlap: `1 - r/2a`) and whether all are connected.
fn geometry(x: &[Vector3<f64>]) -> (f64, f64, bool) {
    let law = (KF * radius_of_gyration(x).powf(DF) / x.len() as f64 - 1.0).abs();
    let n = x.len();
    let mut overlap: f64 = 0.0;
    let mut seen = vec![false; n];
    let mut stack = vec![0];
    seen[0] = true;
    while let Some(i) = stack.pop() {
        for j in 0..n {
            let r = (x[i] - x[j]).norm() / 2.0;
            if j != i {
                overlap = overlap.max(1.0 - r);
            }
            if !seen[j] && r < 1.0 + 1e-9 {
                seen[j] = true;
                stack.push(j);
            }
        }
    }
    (law, overlap, seen.iter().all(|&s| s))
}

pub fn fractal(effort: Effort, _out: Option<&Path>) -> Report {
    let mut rep = Report::new("fractal");
    let (count, seeds, tol) = if effort == Effort::Quick { (2000, 4, 0.12) } else { (4000, 8, 0.08) };
    let build = |cc: bool| -> Vec<Vec<Vector3<f64>>> {
        (0..seeds)
            .map(|s| {
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(s as u64 + 1);
                let built = if cc {
                    tunable_cluster_cluster(count, 1.0, DF, KF, &mut rng)
                } else {
                    tunable_particle_cluster(count, 1.0, DF, KF, &mut rng)
                };
                built.expect("D_f 1.8, k_f 1.3 aggregates")
            })
            .collect()
    };
    let cc = build(true);
    let (mut law, mut overlap, mut connected) = (0.0f64, 0.0f64, true);
    for x in &cc {
        let (l, o, c) = geometry(x);
        (law, overlap, connected) = (law.max(l), overlap.max(o), connected && c);
    }
    let what = format!("{seeds} cluster-cluster aggregates of {count}, D_f = {DF}, k_f = {KF}");
    rep.checks.push(Check::new(
        format!("{what}: N = k_f (R_g/a)^D_f, worst relative error"),
        0.0,
        law,
        1e-10,
        "exact by construction: round-off",
    ));
    rep.checks.push(Check::new(
        format!("{what}: worst overlap, 1 - r/2a"),
        0.0,
        overlap.max(0.0),
        1e-10,
        "touching, never overlapping: round-off",
    ));
    rep.checks.push(Check::new(
        format!("{what}: connected"),
        1.0,
        f64::from(u8::from(connected)),
        0.0,
        "every merge touches",
    ));
    let (s1, s2) = slopes(&cc);
    rep.checks.push(Check::new(
        format!("{what}: slope of the pair count over 0.1-0.25 R_g"),
        DF,
        (s1 + s2) / 2.0,
        tol / DF,
        format!("D_f within {tol}: the finite size bends the slope down towards R_g"),
    ));
    rep.checks.push(Check::new(
        format!("{what}: change of that slope across the range"),
        0.0,
        (s1 - s2).abs(),
        0.15,
        "a power law has none; the finite size gives up to 0.1 (measured)",
    ));
    let (p1, p2) = slopes(&build(false));
    rep.checks.push(Check::at_least(
        format!("negative case, particle-cluster growth alone ({seeds} x {count}): change of the slope"),
        2.0 * (s1 - s2).abs(),
        (p1 - p2).abs(),
        "at least twice the cluster-cluster change: it matches R_g with a dense core and a stringy rim, and the \
         check must see it",
    ));
    rep.notes.push(format!(
        "Local slopes of the pair count at 0.1-0.16 and 0.16-0.25 R_g ({seeds} aggregates of {count}, D_f = {DF}): \
         cluster-cluster {s1:.3}, {s2:.3}; particle-cluster {p1:.3}, {p2:.3}"
    ));
    rep
}
