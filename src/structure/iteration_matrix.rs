//! The factorised Newton iteration matrix of the time integration (DESIGN §4).
//!
//! Nonlinear kinematics factor the sparse tangent A = K_T + β′·M_T + (load tangent) with the
//! symbolic LU reused; modal damping (dense, rank M) stays out of it. Linear kinematics factor
//! their constant matrix once per run, so there the damping enters exactly, S = A + γ′·C with
//! C = Lᵀ·G·L the modal damping matrix, and the affine equations converge in one correction.
//! S is solved by the Woodbury identity: the sparse LU of A and an r × r dense operator
//! H = (I + γ′·G·L·A⁻¹·Lᵀ)⁻¹·γ′·G (r = rank M), so that S·δ = b ⇔ δ = A⁻¹(b − Lᵀ·z),
//! z = H·L·A⁻¹·b, and γ′·C·δ = Lᵀ·z comes with it.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Lu;
use faer::{Accum, Mat, MatRef, Par};

use std::sync::Arc;

use super::damping::{MassFactor, ModalDamping, RestrictedDamping};
use super::mirror_subspace::SymmetricSubspace;
use super::nonlinear::NonlinearStructure;

/// A Newton correction δ = S⁻¹·b.
pub struct Correction {
    pub delta: Vec<f64>,
    /// C·δ, from the Woodbury form of a damped matrix.
    pub c_delta: Option<Vec<f64>>,
    /// For a factor in the symmetric subspace, the norm of the part of b it cannot represent
    /// (zero for a full factor); a symmetric problem leaves only round-off there.
    pub outside: f64,
}

/// The damped iteration matrix S = A + γ′·Lᵀ·G·L in Woodbury form.
pub struct DampedFactor {
    lu: Lu<usize, f64>,
    mass: MassFactor,
    /// H = (I + γ′·G·W)⁻¹·γ′·G with W = L·A⁻¹·Lᵀ (r × r).
    capacitance: Mat<f64>,
    gamma_p: f64,
}

/// A factorised iteration matrix.
pub enum IterationFactor {
    /// Sparse LU of the tangent (symbolic analysis shared with the structure).
    Sparse(Box<Lu<usize, f64>>),
    /// The tangent plus γ′·C (linear kinematics with damping).
    Damped(Box<DampedFactor>),
    /// A factor of Qᵀ·S·Q in the symmetric subspace Q of a mirror-symmetric problem.
    Mirrored {
        subspace: Arc<SymmetricSubspace>,
        inner: Box<IterationFactor>,
    },
}

impl DampedFactor {
    /// W = L·A⁻¹·Lᵀ by r sparse solves with the LU of A, then H = (I + γ′·G·W)⁻¹·γ′·G.
    fn new(
        lu: Lu<usize, f64>,
        mass: MassFactor,
        core: MatRef<'_, f64>,
        gamma_p: f64,
    ) -> Option<Self> {
        let r = mass.rank();
        let mut a_inv_lt = mass.transpose_dense();
        lu.solve_in_place(a_inv_lt.as_mut());
        let mut w = Mat::<f64>::zeros(r, r);
        for j in 0..r {
            let col: Vec<f64> = (0..a_inv_lt.nrows()).map(|i| a_inv_lt[(i, j)]).collect();
            for (i, v) in mass.apply(&col).into_iter().enumerate() {
                w[(i, j)] = v;
            }
        }
        let g = core * gamma_p;
        let mut capacitance = &g * &w;
        for i in 0..r {
            capacitance[(i, i)] += 1.0;
        }
        let h = capacitance.partial_piv_lu().solve(&g);
        let finite = (0..r).all(|j| (0..r).all(|i| h[(i, j)].is_finite()));
        finite.then_some(DampedFactor {
            lu,
            mass,
            capacitance: h,
            gamma_p,
        })
    }
}

impl IterationFactor {
    /// Sparse LU of the tangent values of the structure's pattern.
    pub fn sparse(structure: &NonlinearStructure, values: Vec<f64>) -> Option<Self> {
        structure
            .factorize(values)
            .map(|lu| IterationFactor::Sparse(Box::new(lu)))
    }

    /// The tangent values plus `gamma_p`·C (the exact iteration matrix of a damped structure):
    /// sparse LU of the tangent A, then W = L·A⁻¹·Lᵀ by r sparse solves and the dense LU of
    /// the capacitance I + γ′·G·W, which is close to I (γ′·C is small beside A).
    pub fn with_damping(
        structure: &NonlinearStructure,
        values: Vec<f64>,
        damping: &ModalDamping,
        gamma_p: f64,
    ) -> Option<Self> {
        let lu = structure.factorize(values)?;
        DampedFactor::new(lu, damping.mass_factor().clone(), damping.core(), gamma_p)
            .map(|f| IterationFactor::Damped(Box::new(f)))
    }

    /// The factor of a mirror-symmetric iteration matrix in its symmetric subspace
    /// (x = Q·S_s⁻¹·Qᵀ·b), with the restricted damping `(L_s, G_s)` when it is exact (linear
    /// kinematics); `None` if the values are not mirror-symmetric or S_s is singular.
    pub fn mirrored(
        subspace: Arc<SymmetricSubspace>,
        values: &[f64],
        damping: Option<(&RestrictedDamping, f64)>,
    ) -> Option<Self> {
        if !subspace.is_symmetric(values) {
            return None;
        }
        let lu = subspace.factorize(values)?;
        let inner = match damping {
            Some((d, gamma_p)) => IterationFactor::Damped(Box::new(DampedFactor::new(
                lu,
                d.mass.clone(),
                d.core.as_ref(),
                gamma_p,
            )?)),
            None => IterationFactor::Sparse(Box::new(lu)),
        };
        Some(IterationFactor::Mirrored {
            subspace,
            inner: Box::new(inner),
        })
    }

    /// Whether this factor works in the symmetric subspace.
    pub fn is_mirrored(&self) -> bool {
        matches!(self, IterationFactor::Mirrored { .. })
    }

    /// Solves S·x = b and returns, for the damped matrix, also C·x (from the Woodbury
    /// correction, without a product by C); `None` if the solution is not finite.
    pub fn solve_with_damping(&self, b: &[f64]) -> Option<Correction> {
        let full = |(delta, c_delta)| Correction {
            delta,
            c_delta,
            outside: 0.0,
        };
        match self {
            IterationFactor::Sparse(lu) => {
                NonlinearStructure::solve(lu, b).map(|x| full((x, None)))
            }
            IterationFactor::Mirrored { subspace, inner } => {
                let (reduced, outside) = subspace.restrict(b);
                let c = inner.solve_with_damping(&reduced)?;
                Some(Correction {
                    delta: subspace.expand(&c.delta),
                    c_delta: c.c_delta.map(|x| subspace.expand(&x)),
                    outside,
                })
            }
            IterationFactor::Damped(f) => {
                let x0 = NonlinearStructure::solve(&f.lu, b)?;
                let y = f.mass.apply(&x0);
                let r = y.len();
                let mut z = Mat::<f64>::zeros(r, 1);
                let y = MatRef::from_column_major_slice(&y, r, 1);
                let h = f.capacitance.as_ref();
                faer::linalg::matmul::matmul(z.as_mut(), Accum::Replace, h, y, 1.0, Par::Seq);
                let z: Vec<f64> = (0..r).map(|i| z[(i, 0)]).collect();
                let mut rhs = b.to_vec();
                f.mass.add_transpose(&z, -1.0, &mut rhs);
                let x = NonlinearStructure::solve(&f.lu, &rhs)?;
                let mut cx = vec![0.0; b.len()];
                f.mass.add_transpose(&z, 1.0 / f.gamma_p, &mut cx);
                Some(full((x, Some(cx))))
            }
        }
    }
}
