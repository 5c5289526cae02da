//! The flow an analysis evaluates the strips in: the flight condition (density, airspeed and
//! the model axes' pitch from the flight path) and the kinematics of the evaluation.

use nalgebra::Vector3;

type V3 = Vector3<f64>;

pub use crate::kinematics::Kinematics;

/// Air density, true airspeed and the pitch attitude of the model axes; the undisturbed air
/// moves at V·ŵ relative to the aircraft, ŵ = (cos θ, 0, sin θ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightCondition {
    /// [kg/m³]
    pub density: f64,
    /// [m/s]
    pub airspeed: f64,
    /// Nose-up pitch θ of the model axes from the flight path [rad]: 0 for models whose axes
    /// are the flight-path axes (nonlinear runs rotate the structure instead); a linear run
    /// expanded about the jig at a trimmed attitude sets it (DESIGN §7).
    pub attitude: f64,
}

impl FlightCondition {
    /// Unit vector of the free stream in model axes, ŵ = Rᵀx̂ with R the pitch rotation.
    pub fn wind(&self) -> V3 {
        V3::new(self.attitude.cos(), 0.0, self.attitude.sin())
    }

    /// A flight-path (earth) vector in model axes, Rᵀ·v.
    pub fn to_model_axes(&self, v: &V3) -> V3 {
        let (s, c) = self.attitude.sin_cos();
        V3::new(c * v.x - s * v.z, v.y, s * v.x + c * v.z)
    }

    /// Flight-path x of a point given in model axes, (R·p)·x̂.
    pub fn flight_path_x(&self, p: &V3) -> f64 {
        let (s, c) = self.attitude.sin_cos();
        c * p.x + s * p.z
    }
}
