//! Cell list: the pairs closer than a per-pair range, in O(N) for bounded densities.

use nalgebra::Vector3;
use std::collections::HashMap;

/// Pairs `(i, j)`, `i > j`, with `|x_i - x_j| < range(a_i, a_j)`; `max_range` bounds every range.
/// Pairs come out sorted, so the order of later sums does not depend on hashing.
pub fn pairs_within(
    x: &[Vector3<f64>],
    radii: &[f64],
    max_range: f64,
    range: impl Fn(f64, f64) -> f64,
) -> Vec<(usize, usize)> {
    let cell = max_range.max(f64::MIN_POSITIVE);
    let key =
        |p: &Vector3<f64>| [(p.x / cell).floor() as i64, (p.y / cell).floor() as i64, (p.z / cell).floor() as i64];
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for (i, p) in x.iter().enumerate() {
        grid.entry(key(p)).or_default().push(i);
    }
    let mut out = Vec::new();
    for (i, p) in x.iter().enumerate() {
        let c = key(p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(list) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) else { continue };
                    for &j in list.iter().filter(|&&j| j < i) {
                        if (x[i] - x[j]).norm() < range(radii[i], radii[j]) {
                            out.push((i, j));
                        }
                    }
                }
            }
        }
    }
    out.sort_unstable();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn same_pairs_as_brute_force() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let n = 300;
        let x: Vec<Vector3<f64>> =
            (0..n).map(|_| Vector3::new(rng.random(), rng.random(), rng.random()) * 10.0).collect();
        let a: Vec<f64> = (0..n).map(|_| rng.random_range(0.1..0.5)).collect();
        let range = |ai: f64, aj: f64| 2.0 * (ai + aj);
        let got = pairs_within(&x, &a, 2.0, range);
        let mut want = Vec::new();
        for i in 0..n {
            for j in 0..i {
                if (x[i] - x[j]).norm() < range(a[i], a[j]) {
                    want.push((i, j));
                }
            }
        }
        assert_eq!(got, want);
    }
}
