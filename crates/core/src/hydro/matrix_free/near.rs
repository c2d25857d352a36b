//! The near field of `rpy+lubrication` without a dense matrix (docs/methods.md, "Large N"): the pair
//! corrections `R2B_exact - R2B_inf` (docs/physics.md §3) kept as a list of 12 x 12 blocks, a sparse
//! `R_nf = sum over pairs`, as in Fast Stokesian Dynamics (Fiore & Swan, J. Fluid Mech. 878, 544, 2019).
//!
//! It gives the products `R_nf x` (in the solves of [`super::near_solve`]) and the Brownian force `N xi`
//! with `N N^T = R_nf` pair by pair: each pair's block is positive definite within the cutoff (checked at
//! every update; smallest eigenvalues measured from 1e-6 to 0.1 of `6 pi mu a` for size ratios 0.3-2 and
//! gaps 1e-3-3.9), so it has a Cholesky factor of its own and 12 normals of its own.

use super::super::{NotPositiveDefinite, PairCorrection};
use crate::geometry::CellList;
use nalgebra::{SMatrix, Vector3};
use rayon::prelude::*;
use std::sync::Arc;

type Mat12 = SMatrix<f64, 12, 12>;

/// The pair corrections of one configuration and the preconditioner's factor.
pub struct NearField {
    correction: Arc<dyn PairCorrection>,
    /// Whether the pairs' Cholesky factors are needed (the Brownian force).
    brownian: bool,
    cells: CellList,
    /// `(i, j)`, `i > j`, in the cell list's order, and their blocks (rows `F_i, T_i, F_j, T_j`).
    pairs: Vec<(usize, usize)>,
    blocks: Vec<Mat12>,
}

impl NearField {
    pub fn new(correction: Arc<dyn PairCorrection>, brownian: bool) -> Self {
        NearField { correction, brownian, cells: CellList::new(), pairs: Vec::new(), blocks: Vec::new() }
    }

    /// The correction (for a second set of buffers at a displaced configuration).
    pub fn correction(&self) -> Arc<dyn PairCorrection> {
        self.correction.clone()
    }

    /// Finds the pairs within the cutoff and their corrections. With the Brownian force, each block must
    /// be positive definite: the first that is not is reported at its first sphere.
    pub fn update(&mut self, x: &[Vector3<f64>], a: &[f64], mu: f64) -> Result<(), NotPositiveDefinite> {
        let c = &self.correction;
        let amax = a.iter().cloned().fold(0.0, f64::max);
        self.pairs.clear();
        self.blocks.clear();
        let candidates = self.cells.pairs_within(x, c.cutoff(amax, amax), |i, j| c.cutoff(a[i], a[j]));
        // each pair's block on its own (in parallel), kept in the cell list's order
        let blocks: Vec<Option<Mat12>> = candidates
            .par_iter()
            .map(|&(i, j)| c.correction(a[i], a[j], &(x[i] - x[j]), mu).map(|d| Mat12::from_fn(|k, l| d[k][l])))
            .collect();
        for (&(i, j), block) in candidates.iter().zip(blocks) {
            let Some(block) = block else { continue };
            self.pairs.push((i, j));
            self.blocks.push(block);
        }
        if self.brownian {
            if let Some(p) = self.blocks.par_iter().position_first(|b| b.cholesky().is_none()) {
                let pivot = 6 * self.pairs[p].0;
                return Err(NotPositiveDefinite { matrix: "a pair's lubrication correction", pivot });
            }
        }
        Ok(())
    }

    /// Pairs within the cutoff.
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// Normals [`add_noise`](Self::add_noise) takes: 12 per pair.
    pub fn noise_len(&self) -> usize {
        12 * self.pairs.len()
    }

    /// Bytes held by the blocks.
    pub fn bytes(&self) -> u64 {
        (self.blocks.len() * (std::mem::size_of::<Mat12>() + 16)) as u64
    }

    /// `out += R_nf x`.
    pub fn mul_add(&self, x: &[f64], out: &mut [f64]) {
        for (&(i, j), b) in self.pairs.iter().zip(&self.blocks) {
            let v = SMatrix::<f64, 12, 1>::from_fn(|k, _| x[index(i, j, k)]);
            let y = b * v;
            for k in 0..12 {
                out[index(i, j, k)] += y[k];
            }
        }
    }

    /// A bound on the largest eigenvalue of `M_m^-1/2 R_nf M_m^-1/2` (`m`: the diagonal mass, 6N): the
    /// largest Gershgorin row sum.
    pub fn rate_bound(&self, m: &[f64]) -> f64 {
        let mut rows = vec![0.0; m.len()];
        for (&(i, j), b) in self.pairs.iter().zip(&self.blocks) {
            for k in 0..12 {
                for l in 0..12 {
                    let (r, c) = (index(i, j, k), index(i, j, l));
                    rows[r] += b[(k, l)].abs() / (m[r] * m[c]).sqrt();
                }
            }
        }
        rows.into_iter().fold(0.0, f64::max)
    }

    /// `out += N xi`, `N N^T = R_nf`: each pair's Cholesky factor times its 12 of `xi` (`noise_len` long).
    pub fn add_noise(&self, xi: &[f64], out: &mut [f64]) {
        for (p, (&(i, j), b)) in self.pairs.iter().zip(&self.blocks).enumerate() {
            // positive definite: checked in `update`
            let Some(l) = b.cholesky() else { continue };
            let y = l.l() * SMatrix::<f64, 12, 1>::from_column_slice(&xi[12 * p..12 * p + 12]);
            for k in 0..12 {
                out[index(i, j, k)] += y[k];
            }
        }
    }
}

/// The row of 6N of entry `k` of a pair's 12.
fn index(i: usize, j: usize, k: usize) -> usize {
    if k < 6 {
        6 * i + k
    } else {
        6 * j + k - 6
    }
}
