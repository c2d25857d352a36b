//! Assembly of the 6N x 6N far-field grand mobility `M_inf` (docs/physics.md §2) into a caller-owned matrix.

use super::rpy::{pair_blocks, self_mobility};
use faer::reborrow::ReborrowMut;
use faer::MatMut;
use nalgebra::Vector3;
use rayon::prelude::*;

/// Particle number from which the assembly is spread over threads.
const PARALLEL_FROM: usize = 64;

/// Writes the lower triangle (block rows `i >= j`) of the RPY grand mobility into `m` (6N x 6N).
///
/// Only the lower triangle is read by the Cholesky factorisation, so the upper one is left untouched.
/// Columns are filled in parallel, one 6-column block per task; every entry is computed independently,
/// so the result does not depend on the number of threads.
pub fn assemble_rpy_lower(m: MatMut<'_, f64>, positions: &[Vector3<f64>], radii: &[f64], mu: f64) {
    let n = positions.len();
    assert_eq!(m.nrows(), 6 * n);
    let fill = |(j, mut col): (usize, MatMut<'_, f64>)| {
        let (ft, fr) = self_mobility(radii[j], mu);
        for k in 0..6 {
            for l in 0..6 {
                col[(6 * j + k, l)] = 0.0;
            }
        }
        for k in 0..3 {
            col[(6 * j + k, k)] = ft;
            col[(6 * j + 3 + k, 3 + k)] = fr;
        }
        for i in j + 1..n {
            let b = pair_blocks(radii[i], radii[j], &(positions[i] - positions[j]), mu);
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
