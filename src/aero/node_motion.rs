//! The motion of a structural node as the aerodynamics sees it: position, rotation since the jig,
//! velocity and angular velocity, and the accelerations the apparent-mass terms need.

use nalgebra::{Matrix3, Vector3};

type V3 = Vector3<f64>;

/// Motion of one model node, aircraft axes, relative to the frame in which the undisturbed air
/// moves at +V x̂.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeMotion {
    /// Position [m].
    pub x: V3,
    /// Total rotation since the jig (spatial: a jig vector d is R·d now).
    pub r: Matrix3<f64>,
    /// Velocity [m/s].
    pub v: V3,
    /// Spatial angular velocity, Ṙ = ω̃R [rad/s].
    pub omega: V3,
}

impl NodeMotion {
    /// At rest in the jig configuration at `position`.
    pub fn at_rest(position: V3) -> Self {
        NodeMotion {
            x: position,
            r: Matrix3::identity(),
            v: V3::zeros(),
            omega: V3::zeros(),
        }
    }
}

/// Acceleration of one node: linear and spatial angular (ω̇), for the apparent-mass terms.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NodeAcceleration {
    pub linear: V3,
    pub angular: V3,
}
