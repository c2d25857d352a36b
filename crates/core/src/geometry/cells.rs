//! Neighbour search: the pairs closer than a per-pair range, in O(N log N) for bounded densities, with
//! buffers the caller keeps from one call to the next (no allocation once they have grown).

use nalgebra::Vector3;

/// A cell list over cubic cells of the largest range. Cells are sorted, not hashed, so the pairs come out in
/// the same order on every run and thread count.
#[derive(Default, Debug, Clone)]
pub struct CellList {
    /// `(cell, particle)`, sorted by cell (lexicographic in x, y, z) then particle.
    entries: Vec<([i64; 3], usize)>,
    pairs: Vec<(usize, usize)>,
}

impl CellList {
    pub fn new() -> Self {
        Self::default()
    }

    /// Pairs `(i, j)`, `i > j`, with `|x_i - x_j| < range(i, j)`, sorted; `max_range` must bound every range.
    /// Each particle looks at its 27 neighbouring cells: in the sorted list, three consecutive cells along z
    /// are one contiguous run, so that is 9 binary searches per particle.
    pub fn pairs_within(
        &mut self,
        x: &[Vector3<f64>],
        max_range: f64,
        range: impl Fn(usize, usize) -> f64,
    ) -> &[(usize, usize)] {
        self.pairs.clear();
        if x.len() <= 16 {
            // a few spheres: every pair is cheaper than the cells, and comes out in the same order
            for i in 0..x.len() {
                for j in 0..i {
                    if (x[i] - x[j]).norm() < range(i, j) {
                        self.pairs.push((i, j));
                    }
                }
            }
            return &self.pairs;
        }
        let cell = max_range.max(f64::MIN_POSITIVE);
        // `as` saturates, and neighbours are found with saturating arithmetic: far-out or tiny-cell
        // coordinates only crowd cells, they never lose a pair.
        let key =
            |p: &Vector3<f64>| [(p.x / cell).floor() as i64, (p.y / cell).floor() as i64, (p.z / cell).floor() as i64];
        self.entries.clear();
        self.entries.extend(x.iter().enumerate().map(|(i, p)| (key(p), i)));
        self.entries.sort_unstable();
        let entries = &self.entries;
        for (i, p) in x.iter().enumerate() {
            let c = key(p);
            for dx in -1..=1i64 {
                for dy in -1..=1i64 {
                    let (cx, cy) = (c[0].saturating_add(dx), c[1].saturating_add(dy));
                    // a saturated neighbour cell may repeat the particle's own: visit each cell once
                    if (dx != 0 && cx == c[0]) || (dy != 0 && cy == c[1]) {
                        continue;
                    }
                    let lo = [cx, cy, c[2].saturating_sub(1)];
                    let hi = [cx, cy, c[2].saturating_add(1)];
                    let start = entries.partition_point(|e| e.0 < lo);
                    for &(_, j) in entries[start..].iter().take_while(|e| e.0 <= hi) {
                        if j < i && (x[i] - x[j]).norm() < range(i, j) {
                            self.pairs.push((i, j));
                        }
                    }
                }
            }
        }
        self.pairs.sort_unstable();
        &self.pairs
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn brute_force(x: &[Vector3<f64>], range: impl Fn(usize, usize) -> f64) -> Vec<(usize, usize)> {
        let mut want = Vec::new();
        for i in 0..x.len() {
            for j in 0..i {
                if (x[i] - x[j]).norm() < range(i, j) {
                    want.push((i, j));
                }
            }
        }
        want
    }

    #[test]
    fn same_pairs_as_brute_force_and_reused() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut cells = CellList::new();
        for n in [300, 50, 300, 16, 2, 1] {
            let x: Vec<Vector3<f64>> = (0..n)
                .map(|_| Vector3::new(rng.random(), rng.random(), rng.random()) * 10.0 - Vector3::repeat(5.0))
                .collect();
            let a: Vec<f64> = (0..n).map(|_| rng.random_range(0.1..0.5)).collect();
            let range = |i: usize, j: usize| 2.0 * (a[i] + a[j]);
            assert_eq!(cells.pairs_within(&x, 2.0, range), brute_force(&x, range).as_slice());
        }
    }

    /// Coordinates whose cell index saturates (a particle far out, or a zero range) still give every pair once.
    #[test]
    fn saturated_cells_lose_no_pair_and_count_none_twice() {
        let mut x =
            vec![Vector3::new(1e300, 0.0, 0.0), Vector3::new(1e300, 0.0, 0.0), Vector3::zeros(), Vector3::zeros()];
        // more than a few spheres, so that the cells are used; these pair with none
        x.extend((1..=20).map(|k| Vector3::new(0.0, 1e3 * k as f64, 0.0)));
        let mut cells = CellList::new();
        assert_eq!(cells.pairs_within(&x, 1e-300, |_, _| 1e-300), &[(1, 0), (3, 2)]);
        assert_eq!(cells.pairs_within(&x, 0.0, |_, _| 0.0), &[] as &[(usize, usize)]);
    }
}
