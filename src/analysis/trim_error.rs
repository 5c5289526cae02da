//! Why a trim failed, in the terms of its solution (DESIGN §7); the divergence analysis adds
//! the physics where the flight point is past it ([`super::flutter::divergence_behind`]).

/// Why a trim failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrimError {
    #[error("the model has no pitch trim variable (a control surface driving the pitching moment)")]
    NoTrimVariable,
    #[error("pitch trim variable {index} asked for, but the model has {count} control variable(s)")]
    PitchControlOutOfRange { index: usize, count: usize },
    #[error(
        "trim did not converge in {iterations} iterations (largest residual {residual:e} N; last \
         change of the wing angle that sets the tail downwash {wing_angle_change:e} rad)"
    )]
    NotConverged {
        iterations: usize,
        residual: f64,
        wing_angle_change: f64,
    },
    #[error("trim Newton system is singular: {0}")]
    Singular(&'static str),
    #[error(
        "no trimmed equilibrium beyond n = {reached:.3} of the {requested} g asked for \
         (continuation in the load factor, {stages} stages, each from the last equilibrium): \
         past it the equilibrium is lost (a wing too flexible for the load folds up) or not \
         found; the last stage ended with: {last}"
    )]
    NoEquilibrium {
        reached: f64,
        requested: f64,
        stages: usize,
        last: Box<TrimError>,
    },
    #[error("strip aerodynamics: {0}")]
    Aero(String),
    #[error(
        "the linear trim's attitude did not settle in {passes} re-linearisations (last change \
         {rotation_deg:e}°)"
    )]
    AttitudeNotSettled { passes: usize, rotation_deg: f64 },
    #[error(
        "the trim needs a strip incidence of {incidence_deg:.1}°, beyond the {limit_deg:.0}° of \
         attached flow the strip theory (no stall model) is valid for: the speed is too low or \
         the load factor too high to trim"
    )]
    BeyondAttachedFlow { incidence_deg: f64, limit_deg: f64 },
}
