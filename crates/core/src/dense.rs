//! Small dense kernels over faer matrices that hold one triangle only. Callers own every buffer.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt;
use faer::{Mat, MatMut, MatRef, Par};

/// Parallelism for an n x n factorisation: on this machine two threads pay off only from n ~ 1200
/// (ENGINEERING.md), below that they cost more than they save.
pub fn par_for(n: usize) -> Par {
    if n >= 1200 && rayon::current_num_threads() > 1 {
        Par::rayon(0)
    } else {
        Par::Seq
    }
}

/// Scratch large enough for a Cholesky, an SPD inverse and a solve of dimension `n`.
pub fn scratch(n: usize) -> MemBuffer {
    let par = par_for(n);
    let req = StackReq::any_of(&[
        llt::factor::cholesky_in_place_scratch::<f64>(n, par, Default::default()),
        llt::inverse::inverse_scratch::<f64>(n, par),
        llt::solve::solve_in_place_scratch::<f64>(n, 1, par),
    ]);
    MemBuffer::new(req)
}

/// Below this dimension the factorisations and solves are plain loops: faer's dispatch costs more than the
/// arithmetic there (a single sphere's 6 x 6 resistance: measured, a third of a filtration step).
const SMALL: usize = 13;

/// In-place Cholesky `A = L L^T` of the lower triangle. On failure returns the index of the first
/// non-positive pivot (docs/physics.md §4: the matrix is not positive definite).
pub fn cholesky(mut a: MatMut<'_, f64>, buf: &mut MemBuffer) -> Result<(), usize> {
    let n = a.nrows();
    if n < SMALL {
        for j in 0..n {
            let d = a[(j, j)] - (0..j).map(|k| a[(j, k)] * a[(j, k)]).sum::<f64>();
            // NaN fails too
            if d.is_nan() || d <= 0.0 {
                return Err(j);
            }
            let d = d.sqrt();
            a[(j, j)] = d;
            for i in j + 1..n {
                a[(i, j)] = (a[(i, j)] - (0..j).map(|k| a[(i, k)] * a[(j, k)]).sum::<f64>()) / d;
            }
        }
        return Ok(());
    }
    let par = par_for(n);
    llt::factor::cholesky_in_place(a, Default::default(), par, MemStack::new(buf), Default::default())
        .map(|_| ())
        .map_err(|e| match e {
            llt::factor::LltError::NonPositivePivot { index } => index,
        })
}

/// Lower triangle of `A^-1` from the Cholesky factor `l` of `A`, written into `out`.
pub fn spd_inverse(mut out: MatMut<'_, f64>, l: MatRef<'_, f64>, buf: &mut MemBuffer) {
    let n = l.nrows();
    if n < SMALL {
        // W = L^-1 (lower), then the lower triangle of A^-1 = W^T W
        let mut w = [[0.0; SMALL]; SMALL];
        for j in 0..n {
            w[j][j] = 1.0 / l[(j, j)];
            for i in j + 1..n {
                w[i][j] = -(j..i).map(|k| l[(i, k)] * w[k][j]).sum::<f64>() / l[(i, i)];
            }
        }
        for j in 0..n {
            for i in j..n {
                out[(i, j)] = (i..n).map(|k| w[k][i] * w[k][j]).sum();
            }
        }
        return;
    }
    llt::inverse::inverse(out, l, par_for(n), MemStack::new(buf));
}

/// Solves `A x = rhs` in place with the Cholesky factor `l` of `A`.
pub fn cholesky_solve(l: MatRef<'_, f64>, rhs: &mut [f64], buf: &mut MemBuffer) {
    let n = rhs.len();
    if n < SMALL {
        lower_solve(l, rhs);
        lower_t_solve(l, rhs);
        return;
    }
    let rhs = MatMut::from_column_major_slice_mut(rhs, n, 1);
    // Few-right-hand-side solves are memory bound: one thread is as fast (ENGINEERING.md).
    llt::solve::solve_in_place(l, rhs, Par::Seq, MemStack::new(buf));
}

/// `out = A x` for symmetric `A` stored in its lower triangle.
pub fn symmetric_lower_mul(a: MatRef<'_, f64>, x: &[f64], out: &mut [f64]) {
    let n = x.len();
    out.fill(0.0);
    for j in 0..n {
        let col = a.col(j);
        let xj = x[j];
        let mut acc = col[j] * xj;
        for i in j + 1..n {
            let aij = col[i];
            out[i] += aij * xj;
            acc += aij * x[i];
        }
        out[j] += acc;
    }
}

/// `out = L x` for lower-triangular `L` (the upper triangle of the storage is ignored).
pub fn lower_mul(l: MatRef<'_, f64>, x: &[f64], out: &mut [f64]) {
    let n = x.len();
    out.fill(0.0);
    for j in 0..n {
        let col = l.col(j);
        let xj = x[j];
        for i in j..n {
            out[i] += col[i] * xj;
        }
    }
}

/// `out = L^T x` for lower-triangular `L` (the upper triangle of the storage is ignored).
pub fn lower_t_mul(l: MatRef<'_, f64>, x: &[f64], out: &mut [f64]) {
    for (j, o) in out.iter_mut().enumerate() {
        let col = l.col(j);
        *o = (j..x.len()).map(|i| col[i] * x[i]).sum();
    }
}

/// `x = L^-1 x` in place (forward substitution; memory bound, one thread).
pub fn lower_solve(l: MatRef<'_, f64>, x: &mut [f64]) {
    let n = x.len();
    if n < SMALL {
        for i in 0..n {
            x[i] = (x[i] - (0..i).map(|k| l[(i, k)] * x[k]).sum::<f64>()) / l[(i, i)];
        }
        return;
    }
    let x = MatMut::from_column_major_slice_mut(x, n, 1);
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, x, Par::Seq);
}

/// `x = L^-T x` in place (back substitution with the transpose of a lower factor).
pub fn lower_t_solve(l: MatRef<'_, f64>, x: &mut [f64]) {
    let n = x.len();
    if n < SMALL {
        for i in (0..n).rev() {
            x[i] = (x[i] - (i + 1..n).map(|k| l[(k, i)] * x[k]).sum::<f64>()) / l[(i, i)];
        }
        return;
    }
    let x = MatMut::from_column_major_slice_mut(x, n, 1);
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(l.transpose(), x, Par::Seq);
}

/// Lower triangle of `W^T W` for lower-triangular `W` (a triangular product, `n^3 / 3` flops).
pub fn lower_gram(out: MatMut<'_, f64>, w: MatRef<'_, f64>) {
    use faer::linalg::matmul::triangular::BlockStructure;
    gram(out, w, BlockStructure::TriangularUpper, BlockStructure::TriangularLower, faer::Accum::Replace, 1.0)
}

/// Lower triangle of `L L^T` for lower-triangular `L` (a factored matrix multiplied back).
pub fn lower_outer(out: MatMut<'_, f64>, l: MatRef<'_, f64>) {
    use faer::linalg::matmul::triangular::BlockStructure;
    gram(
        out,
        l.transpose(),
        BlockStructure::TriangularLower,
        BlockStructure::TriangularUpper,
        faer::Accum::Replace,
        1.0,
    )
}

/// Lower triangle of `Y^T Y`, `Y^T` and `Y` of the given structures.
fn gram(
    out: MatMut<'_, f64>,
    y: MatRef<'_, f64>,
    left: faer::linalg::matmul::triangular::BlockStructure,
    right: faer::linalg::matmul::triangular::BlockStructure,
    accum: faer::Accum,
    alpha: f64,
) {
    use faer::linalg::matmul::triangular::{matmul, BlockStructure};
    let par = par_for(y.nrows());
    matmul(out, BlockStructure::TriangularLower, accum, y.transpose(), left, y, right, alpha, par);
}

/// `out = A^T x` for a rectangular `a`.
pub fn transpose_mul(a: MatRef<'_, f64>, x: &[f64], out: &mut [f64]) {
    let x = MatRef::from_column_major_slice(x, a.nrows(), 1);
    let out = MatMut::from_column_major_slice_mut(out, a.ncols(), 1);
    faer::linalg::matmul::matmul(out, faer::Accum::Replace, a.transpose(), x, 1.0, Par::Seq);
}

/// `out += A x` for a rectangular `a`.
pub fn mul_add(a: MatRef<'_, f64>, x: &[f64], out: &mut [f64]) {
    let x = MatRef::from_column_major_slice(x, a.ncols(), 1);
    let out = MatMut::from_column_major_slice_mut(out, a.nrows(), 1);
    faer::linalg::matmul::matmul(out, faer::Accum::Add, a, x, 1.0, Par::Seq);
}

/// Solves `L X = B` in place for lower-triangular `l` (only its lower triangle is read), `x` holding `B`.
pub fn lower_solve_columns(l: MatRef<'_, f64>, x: MatMut<'_, f64>) {
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, x, par_for(l.nrows()));
}

/// Lower triangle of `Y^T Y` for a rectangular `y` (`out` is `y.ncols()` square).
pub fn gram_lower(out: MatMut<'_, f64>, y: MatRef<'_, f64>) {
    use faer::linalg::matmul::triangular::BlockStructure;
    gram(out, y, BlockStructure::Rectangular, BlockStructure::Rectangular, faer::Accum::Replace, 1.0)
}

/// Subtracts the lower triangle of `Y^T Y` from that of `out` (a Schur complement `A - B D^-1 B^T` with
/// `Y = L_D^-1 B^T`).
pub fn sub_gram_lower(out: MatMut<'_, f64>, y: MatRef<'_, f64>) {
    use faer::linalg::matmul::triangular::BlockStructure;
    gram(out, y, BlockStructure::Rectangular, BlockStructure::Rectangular, faer::Accum::Add, -1.0)
}

/// Copies the lower triangle (with diagonal) of `src` into `dst`.
pub fn copy_lower(mut dst: MatMut<'_, f64>, src: MatRef<'_, f64>) {
    let n = src.nrows();
    for j in 0..n {
        for i in j..n {
            dst[(i, j)] = src[(i, j)];
        }
    }
}

/// A full symmetric copy of a matrix stored in its lower triangle (for tests and small problems).
pub fn symmetrized(a: MatRef<'_, f64>) -> Mat<f64> {
    let n = a.nrows();
    Mat::from_fn(n, n, |i, j| if i >= j { a[(i, j)] } else { a[(j, i)] })
}

/// Eigendecomposition of a symmetric matrix into buffers it owns: after [`new`](Self::new), computing one
/// allocates nothing (faer's `self_adjoint_evd` with a caller-owned scratch).
pub struct SymmetricEigen {
    /// Eigenvalues, non-decreasing.
    pub values: faer::Col<f64>,
    /// Eigenvectors as columns, in the order of `values`.
    pub vectors: Mat<f64>,
    stack: MemBuffer,
}

impl SymmetricEigen {
    pub fn new(n: usize) -> Self {
        let req = faer::linalg::evd::self_adjoint_evd_scratch::<f64>(
            n,
            faer::linalg::evd::ComputeEigenvectors::Yes,
            par_for(n),
            Default::default(),
        );
        SymmetricEigen { values: faer::Col::zeros(n), vectors: Mat::zeros(n, n), stack: MemBuffer::new(req) }
    }

    /// Decomposes the symmetric `a` (both triangles filled).
    pub fn compute(&mut self, a: MatRef<'_, f64>) -> Result<(), String> {
        faer::linalg::evd::self_adjoint_evd(
            a,
            self.values.as_diagonal_mut(),
            Some(self.vectors.as_mut()),
            par_for(a.nrows()),
            MemStack::new(&mut self.stack),
            Default::default(),
        )
        .map_err(|e| format!("eigendecomposition failed: {e:?}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// The plain loops below `SMALL` against nalgebra's Cholesky, inverse and solve, and faer's path just above.
    #[test]
    fn small_factorisations_agree_with_nalgebra() {
        for n in [1, 6, 12, 13, 18] {
            let b = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4);
            let a = &b * b.transpose() + DMatrix::identity(n, n) * 0.5;
            let mut l = Mat::from_fn(n, n, |i, j| a[(i, j)]);
            let mut buf = scratch(n);
            cholesky(l.as_mut(), &mut buf).unwrap();
            let want = a.clone().cholesky().unwrap().l();
            for j in 0..n {
                for i in j..n {
                    assert!((l[(i, j)] - want[(i, j)]).abs() < 1e-13, "n = {n}: L[{i},{j}]");
                }
            }
            let mut inv = Mat::zeros(n, n);
            spd_inverse(inv.as_mut(), l.as_ref(), &mut buf);
            let want = a.clone().try_inverse().unwrap();
            let mut x: Vec<f64> = (0..n).map(|i| i as f64 - 2.0).collect();
            let rhs = nalgebra::DVector::from_vec(x.clone());
            cholesky_solve(l.as_ref(), &mut x, &mut buf);
            let solved = &want * rhs;
            for j in 0..n {
                assert!((x[j] - solved[j]).abs() < 1e-11 * solved.amax(), "n = {n}: x[{j}]");
                for i in j..n {
                    assert!((inv[(i, j)] - want[(i, j)]).abs() < 1e-11 * want.amax(), "n = {n}: inv[{i},{j}]");
                }
            }
            // not positive definite: the first bad pivot is named
            let mut bad =
                Mat::from_fn(n, n, |i, j| if i == j && i == n - 1 { -1.0 } else { a[(i, j)] * (i == j) as u8 as f64 });
            assert_eq!(cholesky(bad.as_mut(), &mut buf), Err(n - 1), "n = {n}");
        }
    }
}
