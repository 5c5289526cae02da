//! The one word the structure and the aerodynamics share: which kinematics an analysis uses.

/// Linear: small displacements about the jig (the structure's K·q, the strips' first-order
/// expansion). Nonlinear: geometrically exact (co-rotational beams, follower strip loads on the
/// current geometry, relative wind from the actual motion).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Kinematics {
    Linear,
    Nonlinear,
}
