//! The vocabulary of time integration: kinematics, generalised-α coefficients, options, the
//! dynamic state, and what loads a structure in time (the `Forcing` a step evaluates).

use nalgebra::{Matrix6, Vector3};

use super::assembly::LinearStructure;
use super::configuration::Configuration;
use super::constraints::NodeDofs;
use super::nonlinear::LoadCase;

pub use crate::kinematics::Kinematics;

/// Generalised-α coefficients (Chung & Hulbert 1993).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneralizedAlpha {
    pub alpha_m: f64,
    pub alpha_f: f64,
    pub beta: f64,
    pub gamma: f64,
}

impl GeneralizedAlpha {
    /// Second-order accurate scheme with high-frequency spectral radius ρ∞ ∈ [0, 1]; ρ∞ = 1 is
    /// the non-dissipative trapezoidal rule.
    pub fn from_spectral_radius(rho: f64) -> Self {
        let rho = rho.clamp(0.0, 1.0);
        let alpha_m = (2.0 * rho - 1.0) / (rho + 1.0);
        let alpha_f = rho / (rho + 1.0);
        let gamma = 0.5 + alpha_f - alpha_m;
        GeneralizedAlpha {
            alpha_m,
            alpha_f,
            beta: 0.25 * (gamma + 0.5).powi(2),
            gamma,
        }
    }
}

impl GeneralizedAlpha {
    /// Constant-acceleration predictor of one component: Θ = h·v + h²((½ − β)·a_alg + β·â)
    /// with â = (a − α_m·a_alg)/(1 − α_m).
    pub fn predicted_increment(&self, h: f64, v: f64, a_alg: f64, a: f64) -> f64 {
        let a_hat = (a - self.alpha_m * a_alg) / (1.0 - self.alpha_m);
        h * v + h * h * ((0.5 - self.beta) * a_alg + self.beta * a_hat)
    }

    /// Newmark/α relations of one component: (v, a_alg, a) at n+1 from the increment Θ and
    /// the values (v, a_alg, a) at n. Linear, so it maps C·(…) to C·(…) as well.
    pub fn advance(&self, h: f64, theta: f64, v: f64, a_alg: f64, a: f64) -> (f64, f64, f64) {
        let next_alg = (theta - h * v - h * h * (0.5 - self.beta) * a_alg) / (h * h * self.beta);
        let next_v = v + h * ((1.0 - self.gamma) * a_alg + self.gamma * next_alg);
        let next_a = ((1.0 - self.alpha_m) * next_alg + self.alpha_m * a_alg - self.alpha_f * a)
            / (1.0 - self.alpha_f);
        (next_v, next_alg, next_a)
    }

    /// [`GeneralizedAlpha::advance`] of every component: `from` = (v, a_alg, a) at n, `to` the
    /// same at n+1.
    pub fn advance_all(&self, h: f64, theta: &[f64], from: [&[f64]; 3], to: [&mut [f64]; 3]) {
        let [v, a_alg, a] = from;
        let [next_v, next_alg, next_a] = to;
        for (i, th) in theta.iter().enumerate() {
            (next_v[i], next_alg[i], next_a[i]) = self.advance(h, *th, v[i], a_alg[i], a[i]);
        }
    }
}

/// Time-integration settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransientOptions {
    pub step: f64,
    pub scheme: GeneralizedAlpha,
    pub kinematics: Kinematics,
    pub max_iterations: usize,
    /// Converged when ‖r‖ ≤ this × the force scale (or the round-off floor) …
    pub force_tolerance: f64,
    /// … and ‖δ‖ ≤ this × (1 + ‖Θ‖).
    pub displacement_tolerance: f64,
    /// Solve the Newton corrections in the symmetric subspace of a mirror-symmetric structure
    /// while the iteration matrix and the residuals stay symmetric (the exact symmetric half
    /// model of a symmetric gust; an asymmetric residual returns the run to full solves).
    pub mirror_subspace: bool,
}

impl TransientOptions {
    /// Defaults: ρ∞ = 0.9, tolerances 1e-8 / 1e-10, 20 iterations, symmetric subspace on.
    pub fn new(step: f64, kinematics: Kinematics) -> Self {
        TransientOptions {
            step,
            scheme: GeneralizedAlpha::from_spectral_radius(0.9),
            kinematics,
            max_iterations: 20,
            force_tolerance: 1e-8,
            displacement_tolerance: 1e-10,
            mirror_subspace: true,
        }
    }
}

/// The state at one instant. Per independent node block: velocity [u̇; Ω] (Ω in the node frame
/// for nonlinear runs, θ̇ for linear ones), true accelerations and the algorithmic accelerations.
#[derive(Debug, Clone)]
pub struct DynamicState {
    pub time: f64,
    pub configuration: Configuration,
    /// Additive rotation vectors of the linear kinematics (zero in nonlinear runs).
    pub rotations: Vec<Vector3<f64>>,
    pub velocity: Vec<f64>,
    pub acceleration: Vec<f64>,
    pub algorithmic_acceleration: Vec<f64>,
}

impl DynamicState {
    /// Linear kinematics: the rotation vector since the jig of model node `node` (a slave
    /// turns with its master, a fixed node not at all).
    pub fn node_rotation_vector(&self, s: &LinearStructure, node: usize) -> Vector3<f64> {
        match &s.dofs.nodes[node] {
            NodeDofs::Independent(first) | NodeDofs::Slave { first, .. } => {
                self.rotations[first / 6]
            }
            NodeDofs::Fixed => Vector3::zeros(),
        }
    }
}

/// Diagnostics of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    pub iterations: usize,
    /// ‖r‖ at the accepted iterate; `None` when the step was accepted without evaluating it (an
    /// exact linear correction, see [`Forcing::affine`]).
    pub residual_norm: Option<f64>,
}

/// External loads of one Newton iterate: a load case at a load factor, and the tangent of the
/// negated loads, −∂f_ext/∂(δu, δw), as 6×6 blocks between model nodes (velocity and
/// acceleration dependence already scaled by γ′ and β′).
#[derive(Debug, Clone, Default)]
pub struct ExternalLoads {
    pub case: LoadCase,
    pub lambda: f64,
    pub tangent: Vec<(usize, usize, Matrix6<f64>)>,
}

/// Coefficients linking a Newton correction δ to the velocity (γ′·δ) and acceleration (β′·δ)
/// of the end of a step of size `step`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IterationCoefficients {
    pub step: f64,
    pub beta_p: f64,
    pub gamma_p: f64,
    /// Whether the iteration matrix is being rebuilt (the tangent is wanted).
    pub tangent: bool,
    /// The state is mirror-symmetric about the x–z plane (the solver works in the symmetric
    /// subspace): a forcing whose loads are symmetric for symmetric inputs may evaluate one
    /// side and mirror it.
    pub mirror_symmetric: bool,
}

/// What loads a structure in time: evaluated at every Newton iterate of a step, told when the
/// step is accepted (so that it can advance internal states such as aerodynamic lags).
pub trait Forcing {
    fn loads(
        &mut self,
        previous: &DynamicState,
        state: &DynamicState,
        c: IterationCoefficients,
    ) -> ExternalLoads;
    /// The step ends at `state`; `evaluated` tells whether it is the state of the last
    /// [`Forcing::loads`] call (a converged iterate) or a correction accepted unevaluated.
    fn accept(&mut self, _state: &DynamicState, _evaluated: bool) {}
    /// Whether the loads are affine in the motion (positions, rotations, velocities and
    /// accelerations) with the load tangent as their exact derivative. With linear kinematics the
    /// residual is then affine in Θ with the iteration matrix as its Jacobian, so one Newton
    /// correction solves a step up to round-off and the corrected state may be accepted without
    /// evaluating it again (`accept` is then called on a state `loads` has not seen).
    fn affine(&self) -> bool {
        false
    }
}

/// A load case scaled by an amplitude that varies in time.
pub struct LoadHistory<'a> {
    pub case: &'a LoadCase,
    pub amplitude: &'a dyn Fn(f64) -> f64,
}

impl Forcing for LoadHistory<'_> {
    fn loads(
        &mut self,
        _previous: &DynamicState,
        state: &DynamicState,
        _c: IterationCoefficients,
    ) -> ExternalLoads {
        ExternalLoads {
            case: self.case.clone(),
            lambda: (self.amplitude)(state.time),
            tangent: Vec::new(),
        }
    }

    /// The loads do not depend on the motion at all.
    fn affine(&self) -> bool {
        true
    }
}
