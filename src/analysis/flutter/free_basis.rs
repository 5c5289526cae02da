//! The modal basis of the free aircraft: elastic normal modes of the free structure followed by
//! the geometric rigid-body motions of [`RIGID_MOTIONS`] (surge excluded), on the jig or on a
//! deformed trim, with the structural modal matrices of the aeroelastic system.

use nalgebra::{DMatrix, Vector3};
use serde::Serialize;

use super::system::StructuralModal;
use super::{FlutterError, deformed, system::node_shapes};
use crate::structure::{
    Configuration, LinearStructure, LoadCase, ModalAnalysis, NonlinearStructure,
};

/// The rigid-body freedoms of the basis (surge is held by thrust = drag).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RigidMotion {
    /// Translation along y.
    Sideslip,
    /// Translation along z.
    Heave,
    /// Rotation about x through the CG.
    Roll,
    /// Rotation about y through the CG.
    Pitch,
    /// Rotation about z through the CG.
    Yaw,
}

/// Basis order of the rigid-body columns (after the elastic modes).
pub const RIGID_MOTIONS: [RigidMotion; 5] = [
    RigidMotion::Sideslip,
    RigidMotion::Heave,
    RigidMotion::Roll,
    RigidMotion::Pitch,
    RigidMotion::Yaw,
];

impl RigidMotion {
    pub(super) fn longitudinal(self) -> bool {
        matches!(self, RigidMotion::Heave | RigidMotion::Pitch)
    }
    pub(super) fn translation(self) -> bool {
        matches!(self, RigidMotion::Sideslip | RigidMotion::Heave)
    }
}

/// A basis of elastic modes and rigid-body motions with the structural modal matrices.
pub(super) struct FreeBasis {
    /// In-vacuo frequencies of the elastic modes (the first columns).
    pub omega: Vec<f64>,
    pub phi: DMatrix<f64>,
    /// Node-level shapes B·Φ.
    pub psi: DMatrix<f64>,
    pub structural: StructuralModal,
}

impl FreeBasis {
    pub fn elastic(&self) -> usize {
        self.omega.len()
    }
}

/// The five rigid-body motions of [`RIGID_MOTIONS`] about `cg` with the nodes at `positions`.
fn rigid_vectors(
    linear: &LinearStructure,
    positions: &[Vector3<f64>],
    cg: &Vector3<f64>,
) -> DMatrix<f64> {
    let mut r = DMatrix::zeros(linear.dof_count(), RIGID_MOTIONS.len());
    for (block, &node) in linear.dofs.owners.iter().enumerate() {
        let first = 6 * block;
        let d = positions[node] - cg;
        for (c, motion) in RIGID_MOTIONS.iter().enumerate() {
            match motion {
                RigidMotion::Sideslip => r[(first + 1, c)] = 1.0,
                RigidMotion::Heave => r[(first + 2, c)] = 1.0,
                _ => {
                    let axis = c - 2;
                    let u = Vector3::ith(axis, 1.0).cross(&d);
                    for i in 0..3 {
                        r[(first + i, c)] = u[i];
                    }
                    r[(first + 3 + axis, c)] = 1.0;
                }
            }
        }
    }
    r
}

/// Elastic modes of a free structure (the six rigid-body modes of the solver dropped).
pub(super) fn elastic_modes(
    linear: &LinearStructure,
    modes: usize,
) -> Result<(Vec<f64>, DMatrix<f64>), FlutterError> {
    let nm = ModalAnalysis {
        max_modes: Some(modes + 6),
    }
    .solve(linear)?;
    if nm.rigid_body_count != 6 {
        return Err(FlutterError::NotFree {
            rigid_body_modes: nm.rigid_body_count,
        });
    }
    let m = nm.omega.len() - 6;
    let phi = DMatrix::from_fn(linear.dof_count(), m, |i, j| nm.shapes[(i, j + 6)]);
    Ok((nm.omega[6..].to_vec(), phi))
}

fn dense(m: &faer::sparse::SparseColMat<usize, f64>) -> DMatrix<f64> {
    let d = m.to_dense();
    DMatrix::from_fn(d.nrows(), d.ncols(), |i, j| d[(i, j)])
}

/// Modal damping 2ζω on the elastic modes, none on the rigid-body motions.
fn damping(omega: &[f64], total: usize, zeta: f64) -> DMatrix<f64> {
    DMatrix::from_fn(total, total, |i, j| {
        if i == j && i < omega.len() {
            2.0 * zeta * omega[i]
        } else {
            0.0
        }
    })
}

/// The jig basis: mass-normalised elastic modes (ΦᵀMΦ = I, ω²) and the rigid motions about
/// the CG (modal mass RᵀMR: m and the inertia tensor about the CG; no stiffness), M-orthogonal
/// to each other by construction.
pub(super) fn jig_basis(
    linear: &LinearStructure,
    modes: usize,
    zeta: f64,
) -> Result<FreeBasis, FlutterError> {
    let (omega, elastic) = elastic_modes(linear, modes)?;
    let rigid = rigid_vectors(linear, &linear.positions, &linear.mass_properties().cg);
    let (me, nr) = (omega.len(), rigid.ncols());
    let phi = DMatrix::from_fn(linear.dof_count(), me + nr, |i, j| {
        if j < me {
            elastic[(i, j)]
        } else {
            rigid[(i, j - me)]
        }
    });
    let rigid_mass = rigid.transpose() * dense(&linear.mass) * &rigid;
    let total = me + nr;
    let mut mass = DMatrix::zeros(total, total);
    for i in 0..me {
        mass[(i, i)] = 1.0;
    }
    mass.view_mut((me, me), (nr, nr)).copy_from(&rigid_mass);
    let stiffness = DMatrix::from_fn(total, total, |i, j| {
        if i == j && i < me {
            omega[i] * omega[i]
        } else {
            0.0
        }
    });
    Ok(FreeBasis {
        psi: node_shapes(linear, &phi),
        structural: StructuralModal {
            mass,
            damping: damping(&omega, total, zeta),
            stiffness,
        },
        omega,
        phi,
    })
}

/// The basis at a deformed trim: elastic modes of (sym K_T, M(x)) in the M(x)-orthogonal
/// complement of the rigid motions on the deformed geometry, and the exact projections
/// Φᵀ K_T Φ, Φᵀ M(x) Φ (K_T with the gravity load stiffness).
pub(super) fn deformed_basis(
    s: &NonlinearStructure,
    config: &Configuration,
    loads: &LoadCase,
    modes: usize,
    zeta: f64,
) -> Result<FreeBasis, FlutterError> {
    let (_, k, _) = deformed::internal_tangent(s, config, loads);
    let mass = deformed::mass_at(&s.linear, config);
    let positions: Vec<Vector3<f64>> = config.nodes.iter().map(|n| n.x).collect();
    let mut at = s.linear.clone();
    at.stiffness = deformed::sparse(&((&k + k.transpose()) * 0.5))?;
    at.mass = deformed::sparse(&mass)?;
    // The solver's rigid span (translations and rotations, about any point) on the deformed
    // geometry.
    at.positions.clone_from(&positions);
    let (omega, elastic) = elastic_modes(&at, modes)?;
    let (mut total_mass, mut first) = (0.0, Vector3::zeros());
    for (i, b) in s.linear.bodies.iter().enumerate() {
        total_mass += b.mass;
        first += positions[i] * b.mass + config.nodes[i].r * b.first_moment;
    }
    let cg = first / total_mass;
    let rigid = rigid_vectors(&s.linear, &positions, &cg);
    let (me, nr) = (omega.len(), rigid.ncols());
    let phi = DMatrix::from_fn(s.linear.dof_count(), me + nr, |i, j| {
        if j < me {
            elastic[(i, j)]
        } else {
            rigid[(i, j - me)]
        }
    });
    let pt = phi.transpose();
    Ok(FreeBasis {
        psi: node_shapes(&s.linear, &phi),
        structural: StructuralModal {
            mass: &pt * &mass * &phi,
            damping: damping(&omega, me + nr, zeta),
            stiffness: &pt * &k * &phi,
        },
        omega,
        phi,
    })
}
