//! The factorised Newton iteration matrix of the time integration (DESIGN §4).
//!
//! Nonlinear kinematics factor the sparse tangent K_T + β′·M_T + (load tangent) with the
//! symbolic LU reused; modal damping (dense, rank M) stays out of it. Linear kinematics factor
//! their constant matrix once per run, so there the damping enters exactly, S = A + γ′·C with C
//! the modal damping matrix, and the affine equations converge in one correction.

use faer::linalg::solvers::DenseSolveCore;
use faer::sparse::linalg::solvers::Lu;
use faer::{Accum, Mat, Par};

use super::damping::ModalDamping;
use super::nonlinear::NonlinearStructure;

/// A factorised iteration matrix.
pub enum IterationFactor {
    /// Sparse LU of the tangent (symbolic analysis shared with the structure).
    Sparse(Box<Lu<usize, f64>>),
    /// Explicit inverse of the tangent plus γ′·C (from its dense LU): one matrix-vector
    /// product per solve, as the matrix is factorised once and solved with at every iteration.
    Dense(Mat<f64>),
}

impl IterationFactor {
    /// Sparse LU of the tangent values of the structure's pattern.
    pub fn sparse(structure: &NonlinearStructure, values: Vec<f64>) -> Option<Self> {
        structure
            .factorize(values)
            .map(|lu| IterationFactor::Sparse(Box::new(lu)))
    }

    /// Dense LU of the tangent values plus `gamma_p`·C (the exact iteration matrix of a damped
    /// structure).
    pub fn with_damping(
        structure: &NonlinearStructure,
        values: Vec<f64>,
        damping: &ModalDamping,
        gamma_p: f64,
    ) -> Option<Self> {
        let n = structure.dof_count();
        let sparse = structure.pattern().matrix(values);
        let mut dense = vec![0.0; n * n];
        let col_ptr = sparse.symbolic().col_ptr();
        let row_idx = sparse.symbolic().row_idx();
        for c in 0..n {
            for p in col_ptr[c]..col_ptr[c + 1] {
                dense[row_idx[p] + n * c] += sparse.val()[p];
            }
        }
        damping.add_to_dense(&mut dense, gamma_p);
        if !dense.iter().all(|v| v.is_finite()) {
            return None;
        }
        let inverse = Mat::from_fn(n, n, |i, j| dense[i + n * j])
            .partial_piv_lu()
            .inverse();
        let finite = (0..n).all(|j| (0..n).all(|i| inverse[(i, j)].is_finite()));
        finite.then_some(IterationFactor::Dense(inverse))
    }

    /// Solves S·x = b; `None` if the solution is not finite.
    pub fn solve(&self, b: &[f64]) -> Option<Vec<f64>> {
        match self {
            IterationFactor::Sparse(lu) => NonlinearStructure::solve(lu, b),
            IterationFactor::Dense(inverse) => {
                let rhs = Mat::<f64>::from_fn(b.len(), 1, |i, _| b[i]);
                let mut out = Mat::<f64>::zeros(b.len(), 1);
                let (out_mut, a, r) = (out.as_mut(), inverse.as_ref(), rhs.as_ref());
                faer::linalg::matmul::matmul(out_mut, Accum::Replace, a, r, 1.0, Par::Seq);
                let x: Vec<f64> = (0..b.len()).map(|i| out[(i, 0)]).collect();
                x.iter().all(|v| v.is_finite()).then_some(x)
            }
        }
    }
}
