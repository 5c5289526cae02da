//! Beam structure: elements, node rigid bodies, constraints, assembly, statics and modes
//! (DESIGN §4). Depends on `model` only; knows nothing of aerodynamics or the service.

mod assembly;
mod beam;
mod configuration;
mod constraints;
mod corotational;
mod damping;
mod damping_carry;
mod dynamics;
mod frame;
mod inertia;
mod iteration_matrix;
mod lanczos;
mod mirror_subspace;
mod modal_model;
mod mode_shape;
mod modes;
mod nonlinear;
mod rigid_body;
mod rotation;
mod sparse_pattern;
mod statics;
mod symmetry;
mod transient;

pub use assembly::{LinearStructure, MassProperties};
pub use beam::{Matrix12, global_stiffness, local_stiffness, transformation};
pub use configuration::Configuration;
pub use constraints::{DofMap, NodeDofs, rigid_link};
pub use corotational::{CoRotationalBeam, ElementResponse, NodeState};
pub use damping::ModalDamping;
pub use dynamics::TransientSolver;
pub use frame::ElementFrame;
pub use lanczos::LanczosWork;
pub use modal_model::{ModalConvergence, ModalMarch, ModalModel, ModalResponse, modal_convergence};
pub use mode_shape::{Deformation, ModeDescription, describe};
pub use modes::{DENSE_MODES_MAX_DOFS, ModalAnalysis, NormalModes};
pub use nonlinear::{
    FailureReason, LoadCase, NewtonOptions, NonlinearError, NonlinearStructure, Reached,
    StaticEquilibrium, element_local_forces,
};
pub use rigid_body::{NodeBody, element_half_body, node_bodies};
pub use rotation::{exp_map, log_map, orthonormalize, tangent, tangent_inverse};
pub use sparse_pattern::BlockPattern;
pub use statics::{NodalLoad, StaticSolution};
pub use symmetry::{MirrorMap, Symmetry, column};
pub use transient::{
    DynamicState, ExternalLoads, Forcing, GeneralizedAlpha, IterationCoefficients, Kinematics,
    LoadHistory, StepReport, TransientOptions,
};

/// Why a structural computation could not be carried out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StructureError {
    #[error("sparse assembly failed: {0}")]
    Assembly(String),
    #[error(
        "stiffness matrix is singular or not positive definite ({0}); a free model needs supports or inertia relief"
    )]
    SingularStiffness(String),
    #[error(
        "rigid-body mass matrix is singular: the model has no inertia in some rigid-body direction"
    )]
    SingularRigidBodyMass,
    #[error("eigen-solution failed: {0}")]
    Eigen(String),
}
