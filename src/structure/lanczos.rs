//! The lowest normal modes of a large structure by shift-invert Lanczos (Ericsson & Ruhe
//! 1980): the Krylov space of (K + ρM)⁻¹M in the M inner product, fully re-orthogonalised,
//! deflated of the geometric rigid-body modes. One sparse LU of K + ρM and O(n·m²) for m
//! Lanczos vectors, so a stick model's first modes cost about linearly in its size where the
//! dense eigen-solution costs n³ time and n² memory.

use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};

use super::StructureError;
use super::assembly::LinearStructure;

/// The shift ρ [1/s²] of K + ρM: far below any elastic mode of an aircraft (ω = 1 rad/s is a
/// 6 s period), so the lowest modes are the largest θ = 1/(ω² + ρ), and positive, so that
/// K + ρM is regular for a free structure.
const SHIFT: f64 = 1.0;

/// An elastic ω² below this [1/s²] (a period above 100 min) is a zero-energy mechanism.
const MECHANISM_OMEGA_SQUARED: f64 = 1e-6;

/// A Ritz pair has converged when ‖Op·φ − θ·φ‖_M ≤ this × θ_max; its ω² is then good to
/// about the square of it relative to the gap.
const RESIDUAL_TOLERANCE: f64 = 1e-10;

/// Steps of iterative refinement of each solve with K + ρM.
const REFINEMENTS: usize = 2;

/// Lanczos vectors beyond the wanted modes before the first convergence check.
const EXTRA_VECTORS: usize = 20;

/// Most Lanczos vectors (memory n × this); the modes of a stick model converge far earlier.
const MAX_VECTORS: usize = 600;

/// Counts of the work one solution did, for cost bounds in tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LanczosWork {
    /// Operator applications (one sparse LU solve and one product by M each).
    pub solves: usize,
    /// Lanczos vectors kept.
    pub vectors: usize,
}

/// The `count` lowest elastic modes: (ω², M-normalised shapes as columns), ascending, all of
/// them M-orthogonal to the columns of `rigid` (M-orthonormal rigid-body shapes, if free).
pub(super) fn lowest_elastic_modes(
    s: &LinearStructure,
    rigid: Option<&Mat<f64>>,
    count: usize,
) -> Result<(Vec<f64>, Mat<f64>, LanczosWork), StructureError> {
    let n = s.dof_count();
    let mut work = LanczosWork::default();
    if count == 0 || n == 0 {
        return Ok((Vec::new(), Mat::zeros(n, 0), work));
    }
    let shifted = shifted_stiffness(&s.stiffness, &s.mass)?;
    let lu = shifted.sp_lu().map_err(|_| mechanism(rigid.is_some()))?;
    let mass = &s.mass;
    let project = |x: &mut [f64]| {
        if let Some(r) = rigid {
            let mx = mat_vec(mass, x);
            for j in 0..r.ncols() {
                let c: f64 = (0..n).map(|i| r[(i, j)] * mx[i]).sum();
                for (i, xi) in x.iter_mut().enumerate() {
                    *xi -= c * r[(i, j)];
                }
            }
        }
    };
    let operator = |x: &[f64], work: &mut LanczosWork| -> Result<Vec<f64>, StructureError> {
        work.solves += 1;
        let mx = mat_vec(mass, x);
        let mut rhs = Mat::<f64>::from_fn(n, 1, |i, _| mx[i]);
        lu.solve_in_place(rhs.as_mut());
        let mut y: Vec<f64> = (0..n).map(|i| rhs[(i, 0)]).collect();
        // Iterative refinement: short elements make K + ρM ill-conditioned (2 mm beam elements:
        // ~1e13). It did not remove the 1e-3 deficit of the 5000-node beam's first mode.
        for _ in 0..REFINEMENTS {
            let ay = mat_vec(&shifted, &y);
            let mut r = Mat::<f64>::from_fn(n, 1, |i, _| mx[i] - ay[i]);
            lu.solve_in_place(r.as_mut());
            y.iter_mut()
                .enumerate()
                .for_each(|(i, yi)| *yi += r[(i, 0)]);
        }
        if y.iter().any(|v| !v.is_finite()) {
            return Err(mechanism(rigid.is_some()));
        }
        project(&mut y);
        Ok(y)
    };
    // A deterministic start with every DOF excited, mapped into the range of the operator.
    let start: Vec<f64> = (0..n)
        .map(|i| 1.0 + ((i * 7919) % 113) as f64 / 113.0)
        .collect();
    let mut v = operator(&start, &mut work)?;
    let norm = m_norm(mass, &v);
    if norm == 0.0 || !norm.is_finite() {
        return Ok((Vec::new(), Mat::zeros(n, 0), work));
    }
    v.iter_mut().for_each(|x| *x /= norm);
    let mut basis: Vec<Vec<f64>> = vec![v];
    let mut m_basis: Vec<Vec<f64>> = vec![mat_vec(mass, &basis[0])];
    let (mut alpha, mut beta) = (Vec::<f64>::new(), Vec::<f64>::new());
    let cap = MAX_VECTORS.min(n);
    let mut next_check = count + EXTRA_VECTORS;
    loop {
        let j = basis.len() - 1;
        let mut w = operator(&basis[j], &mut work)?;
        alpha.push(dot(&m_basis[j], &w));
        // Two passes of full re-orthogonalisation ("twice is enough").
        for _ in 0..2 {
            for (q, mq) in basis.iter().zip(&m_basis) {
                let c = dot(mq, &w);
                w.iter_mut().zip(q).for_each(|(wi, qi)| *wi -= c * qi);
            }
        }
        let mw = mat_vec(mass, &w);
        let b = dot(&mw, &w).max(0.0).sqrt();
        let exhausted = b <= 1e-12 * alpha.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
        let k = alpha.len();
        if exhausted || k >= cap || k >= next_check {
            let (theta, s_vectors) = tridiagonal_eigen(&alpha, &beta)?;
            let wanted = count.min(k);
            let theta_max = theta.first().copied().unwrap_or(0.0);
            let converged = exhausted
                || (0..wanted)
                    .all(|c| (b * s_vectors[(k - 1, c)]).abs() <= RESIDUAL_TOLERANCE * theta_max);
            if converged || k >= cap {
                work.vectors = k;
                return ritz_pairs(&basis, &theta, &s_vectors, wanted, rigid.is_some(), work);
            }
            next_check = k + 10;
        }
        beta.push(b);
        w.iter_mut().for_each(|x| *x /= b);
        m_basis.push(mw.into_iter().map(|x| x / b).collect());
        basis.push(w);
    }
}

/// ω² = 1/θ − ρ and φ = V·s for the `wanted` largest Ritz values.
fn ritz_pairs(
    basis: &[Vec<f64>],
    theta: &[f64],
    s_vectors: &Mat<f64>,
    wanted: usize,
    free: bool,
    work: LanczosWork,
) -> Result<(Vec<f64>, Mat<f64>, LanczosWork), StructureError> {
    let n = basis[0].len();
    let mut omega2 = Vec::with_capacity(wanted);
    let mut shapes = Mat::<f64>::zeros(n, wanted);
    for c in 0..wanted {
        if theta[c] <= 0.0 {
            break;
        }
        let w2 = 1.0 / theta[c] - SHIFT;
        if w2 < MECHANISM_OMEGA_SQUARED {
            return Err(mechanism(free));
        }
        omega2.push(w2);
        for (r, q) in basis.iter().enumerate() {
            let coefficient = s_vectors[(r, c)];
            for (i, qi) in q.iter().enumerate() {
                shapes[(i, c)] += coefficient * qi;
            }
        }
    }
    let found = omega2.len();
    Ok((omega2, shapes.subcols(0, found).to_owned(), work))
}

fn mechanism(free: bool) -> StructureError {
    StructureError::SingularStiffness(if free {
        "a zero-energy mechanism besides the six rigid-body modes".into()
    } else {
        "the clamped structure has a mechanism".into()
    })
}

/// Eigenvalues (descending) and eigenvectors of the symmetric tridiagonal Lanczos matrix.
fn tridiagonal_eigen(alpha: &[f64], beta: &[f64]) -> Result<(Vec<f64>, Mat<f64>), StructureError> {
    let k = alpha.len();
    let t = Mat::<f64>::from_fn(k, k, |i, j| {
        if i == j {
            alpha[i]
        } else if i == j + 1 {
            beta[j]
        } else if j == i + 1 {
            beta[i]
        } else {
            0.0
        }
    });
    let evd = t
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| StructureError::Eigen(format!("{e:?}")))?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&a, &b| s[b].total_cmp(&s[a]));
    let theta = order.iter().map(|&i| s[i]).collect();
    let vectors = Mat::from_fn(k, k, |r, c| u[(r, order[c])]);
    Ok((theta, vectors))
}

/// K + ρM, both stored in full.
fn shifted_stiffness(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
) -> Result<SparseColMat<usize, f64>, StructureError> {
    let mut triplets = Vec::new();
    for (a, scale) in [(k, 1.0), (m, SHIFT)] {
        let col_ptr = a.symbolic().col_ptr();
        let row_idx = a.symbolic().row_idx();
        let values = a.val();
        for j in 0..a.ncols() {
            for p in col_ptr[j]..col_ptr[j + 1] {
                triplets.push(Triplet::new(row_idx[p], j, scale * values[p]));
            }
        }
    }
    SparseColMat::try_new_from_triplets(k.nrows(), k.ncols(), &triplets)
        .map_err(|e| StructureError::Assembly(format!("{e:?}")))
}

/// y = A·x for a sparse matrix stored in full.
pub(super) fn mat_vec(a: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
    let col_ptr = a.symbolic().col_ptr();
    let row_idx = a.symbolic().row_idx();
    let values = a.val();
    let mut y = vec![0.0; a.nrows()];
    for (j, &xj) in x.iter().enumerate() {
        if xj != 0.0 {
            for p in col_ptr[j]..col_ptr[j + 1] {
                y[row_idx[p]] += values[p] * xj;
            }
        }
    }
    y
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn m_norm(m: &SparseColMat<usize, f64>, x: &[f64]) -> f64 {
    dot(&mat_vec(m, x), x).max(0.0).sqrt()
}
