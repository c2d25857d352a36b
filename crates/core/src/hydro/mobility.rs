//! Assembly of the 6N x 6N far-field grand mobility `M_inf` (docs/physics.md §2) into a caller-owned matrix.

use super::rpy::{pair_blocks, self_mobility, PairBlocks};
use faer::reborrow::ReborrowMut;
use faer::MatMut;
use nalgebra::{Matrix6, Vector3, Vector6};
use rayon::prelude::*;

/// Particle number from which the assembly is spread over threads.
const PARALLEL_FROM: usize = 64;

/// Writes the lower triangle (block rows `i >= j`) of the RPY grand mobility into `m` (6N x 6N).
///
/// Only the lower triangle is read by the Cholesky factorisation, so the upper one is left untouched.
pub fn assemble_rpy_lower(m: MatMut<'_, f64>, positions: &[Vector3<f64>], radii: &[f64], mu: f64) {
    assemble_blocks_lower(
        m,
        positions.len(),
        |j| {
            let (ft, fr) = self_mobility(radii[j], mu);
            Matrix6::from_diagonal(&Vector6::new(ft, ft, ft, fr, fr, fr))
        },
        |i, j| pair_blocks(radii[i], radii[j], &(positions[i] - positions[j]), mu),
    );
}

/// Writes the lower triangle of a grand mobility from its blocks: `own(j)`, the 6x6 of sphere `j` (its
/// lower triangle is read), and `pair(i, j)` for `i > j`. Columns are filled in parallel, one 6-column block
/// per task; every entry is computed independently, so the result does not depend on the number of threads.
pub fn assemble_blocks_lower(
    m: MatMut<'_, f64>,
    n: usize,
    own: impl Fn(usize) -> Matrix6<f64> + Sync,
    pair: impl Fn(usize, usize) -> PairBlocks + Sync,
) {
    assert_eq!(m.nrows(), 6 * n);
    let fill = |(j, mut col): (usize, MatMut<'_, f64>)| {
        let d = own(j);
        for k in 0..6 {
            for l in 0..6 {
                col[(6 * j + k, l)] = d[(k, l)];
            }
        }
        for i in j + 1..n {
            let b = pair(i, j);
            for k in 0..3 {
                for l in 0..3 {
                    col[(6 * i + k, l)] = b.tt[(k, l)];
                    col[(6 * i + k, 3 + l)] = b.tr[(k, l)];
                    col[(6 * i + 3 + k, l)] = b.rt[(k, l)];
                    col[(6 * i + 3 + k, 3 + l)] = b.rr[(k, l)];
                }
            }
        }
    };
    // Waking the thread pool costs more than filling a small matrix.
    if n < PARALLEL_FROM {
        let mut m = m;
        for j in 0..n {
            fill((j, m.rb_mut().subcols_mut(6 * j, 6)));
        }
    } else {
        m.par_col_chunks_mut(6).enumerate().for_each(fill);
    }
}
