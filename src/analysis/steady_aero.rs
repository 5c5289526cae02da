//! Steady strip loads of a trim: the lag states in equilibrium with the instantaneous inputs
//! and the wing's steady downwash on the tail (DESIGN §7), as nodal loads at a state.

use nalgebra::{Vector3, Vector6};

use super::aeroelastic::AeroelasticModel;
use crate::aero::{AeroLoads, AeroState, StripError};
use crate::structure::{DynamicState, Kinematics, NodalLoad};

/// Steady strip loads at a state in the flow `gust` at the strips' leading edges (the wing's
/// downwash on the tail included there), with the lag states in equilibrium with it.
pub(super) fn steady_strip_loads(
    system: &AeroelasticModel,
    state: &DynamicState,
    kinematics: Kinematics,
    controls: &[f64],
    gust: &[Vector3<f64>],
) -> Result<(AeroLoads, Vec<f64>), StripError> {
    let (motions, _) = system.node_motions(state, kinematics);
    let mode = kinematics;
    let zeros = vec![0.0; system.aero.lag_state_count()];
    let probe = AeroState {
        nodes: &motions,
        accelerations: None,
        lag: &zeros,
        gust,
        controls,
        rotation_vectors: None,
    };
    let lag = system.aero.steady_lag_states(mode, &probe)?;
    let loads = system
        .aero
        .evaluate(mode, &AeroState { lag: &lag, ..probe })?;
    Ok((loads, lag))
}

/// Steady strip loads with their lag states.
pub(super) struct SteadyLoads {
    pub dead: Vec<NodalLoad>,
    pub lag: Vec<f64>,
    pub nodal: Vec<Vector6<f64>>,
    /// Largest |α_in| of the strips [rad].
    pub max_incidence: f64,
    /// The wing's effective angle ᾱ_w that sets the downwash at the tail [rad].
    pub wing_angle: Option<f64>,
    /// Flow velocity at each strip's leading edge: the wing's downwash on the tail.
    pub flow: Vec<Vector3<f64>>,
}

/// Steady strip loads (lags in equilibrium) as nodal loads, with the lag states.
pub(super) fn steady_loads(
    system: &AeroelasticModel,
    state: &DynamicState,
    kinematics: Kinematics,
    controls: &[f64],
) -> Result<SteadyLoads, StripError> {
    let mut flow = vec![Vector3::zeros(); system.aero.strips().len()];
    let (mut loads, mut lag) = steady_strip_loads(system, state, kinematics, controls, &flow)?;
    // The wing's steady downwash on the tail: the wing strips do not feel it, so the lags
    // without it give the wing's angle, and the tail's lags are found again with it.
    let mut wing_angle = None;
    if let Some(d) = system.aero.downwash() {
        let angle = d.steady_wing_angle(&lag);
        d.add_velocities(angle, system.aero.flight(), &mut flow);
        (loads, lag) = steady_strip_loads(system, state, kinematics, controls, &flow)?;
        wing_angle = Some(angle);
    }
    let dead = loads
        .nodal
        .iter()
        .enumerate()
        .map(|(node, f)| NodalLoad {
            node,
            force: Vector3::new(f[0], f[1], f[2]),
            moment: Vector3::new(f[3], f[4], f[5]),
        })
        .collect();
    let max_incidence = loads
        .strips
        .iter()
        .map(|l| l.incidence.abs())
        .fold(0.0, f64::max);
    Ok(SteadyLoads {
        dead,
        lag,
        nodal: loads.nodal,
        max_incidence,
        wing_angle,
        flow,
    })
}
