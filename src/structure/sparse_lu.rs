//! Sparse LU of the structure's matrices (faer): the symbolic analysis — fill-reducing column
//! ordering and elimination structure — once per sparsity pattern, numeric factors with partial
//! pivoting per matrix, solves without reallocating the factor.

use std::sync::Arc;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::lu::{self, LuRef, LuSymbolicParams, NumericLu};
use faer::sparse::linalg::{LuError, SupernodalThreshold};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par};

/// The symbolic LU of one sparsity pattern, shared by every factor of a matrix with it.
#[derive(Debug, Clone)]
pub struct SymbolicFactor(Arc<lu::SymbolicLu<usize>>);

/// A numeric sparse LU: P·A·Q = L·U.
#[derive(Debug)]
pub struct SparseLu {
    symbolic: Arc<lu::SymbolicLu<usize>>,
    numeric: NumericLu<usize, f64>,
}

impl SymbolicFactor {
    /// The symbolic analysis of a square pattern. The supernodal variant is chosen when the
    /// pattern's fill gives dense blocks worth the BLAS-like kernels (faer's flop-ratio rule).
    pub fn new(pattern: SymbolicSparseColMatRef<'_, usize>) -> Option<Self> {
        let params = LuSymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::AUTO,
            ..Default::default()
        };
        lu::factorize_symbolic_lu(pattern, params)
            .ok()
            .map(|s| SymbolicFactor(Arc::new(s)))
    }

    /// The numeric LU of a matrix with this pattern; `None` if it is singular.
    pub fn factorize(&self, matrix: SparseColMatRef<'_, usize, f64>) -> Option<SparseLu> {
        let symbolic = self.0.clone();
        let mut numeric = NumericLu::new();
        let par = Par::Seq;
        let mut scratch = MemBuffer::try_new(
            symbolic.factorize_numeric_lu_scratch::<f64>(par, Default::default()),
        )
        .ok()?;
        let factored: Result<LuRef<'_, usize, f64>, LuError> = symbolic.factorize_numeric_lu(
            &mut numeric,
            matrix,
            par,
            MemStack::new(&mut scratch),
            Default::default(),
        );
        factored.ok()?;
        Some(SparseLu { symbolic, numeric })
    }
}

impl SparseLu {
    /// Solves A·X = B in place for the columns of `rhs`.
    pub fn solve_in_place(&self, rhs: MatMut<'_, f64>) {
        let par = Par::Seq;
        let req = self
            .symbolic
            .solve_in_place_scratch::<f64>(rhs.ncols(), par);
        let mut scratch = MemBuffer::new(req);
        LuRef::new_unchecked(&self.symbolic, &self.numeric).solve_in_place_with_conj(
            Conj::No,
            rhs,
            par,
            MemStack::new(&mut scratch),
        );
    }

    /// x = A⁻¹·b; `None` if x is not finite.
    pub fn solve(&self, b: &[f64]) -> Option<Vec<f64>> {
        let mut x = b.to_vec();
        let n = x.len();
        self.solve_in_place(MatMut::from_column_major_slice_mut(&mut x, n, 1));
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}
