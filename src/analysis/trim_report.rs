//! A trimmed equilibrium and what it reports (DESIGN §7): attitude, trim variables and the
//! control surfaces the pitch trim deflects, lift and pitching moment of the converged loads,
//! residual reactions.

use std::sync::Arc;

use nalgebra::Vector3;
use serde::Serialize;

use super::aeroelastic::AeroelasticModel;
use super::steady_aero::SteadyLoads;
use crate::structure::{DynamicState, Kinematics, log_map};

/// A trimmed equilibrium.
#[derive(Debug, Clone)]
pub struct TrimState {
    pub kinematics: Kinematics,
    /// Structural state at rest (the dynamic state a gust run starts from).
    pub state: DynamicState,
    /// Control (trim variable) values, e.g. the HTP incidence [rad].
    pub controls: Vec<f64>,
    /// Quasi-steady lag states of the trimmed strips.
    pub lag: Vec<f64>,
    pub report: TrimReport,
    /// Linear trims: the aircraft in model axes at the trimmed attitude with its strips expanded
    /// there — the system a linear gust run from this trim integrates ([`TrimState::system`]).
    pub linearisation: Option<Arc<AeroelasticModel>>,
}

impl TrimState {
    /// The aeroelastic system this trim is an equilibrium of: its linearisation, or `base`.
    pub fn system<'a>(&'a self, base: &'a AeroelasticModel) -> &'a AeroelasticModel {
        self.linearisation.as_deref().unwrap_or(base)
    }
}

/// What a loads engineer checks on a trim.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrimReport {
    /// Angle of attack = rigid pitch of the reference node [deg].
    pub angle_of_attack_deg: f64,
    /// Trim variable values [deg].
    pub controls_deg: Vec<(String, f64)>,
    /// The control variable that trimmed the pitching moment.
    pub pitch_control: String,
    /// The control surfaces it deflects, with their thin-aerofoil flap theory.
    pub control_surfaces: Vec<ControlSurfaceReport>,
    /// Aircraft weight times the load factor [N].
    pub weight: f64,
    /// Total aerodynamic lift (force along the flight-path vertical) [N].
    pub lift: f64,
    /// Pitching moment of aerodynamic and gravity loads about the CG [N·m].
    pub pitching_moment_about_cg: f64,
    /// Support reactions left by the solution [N] (x, y, z).
    pub residual_reactions: [f64; 3],
    /// Roll moment reaction of the support (about the model x axis) left by the solution
    /// [N·m]: the trim holds roll; it vanishes for a mirror-symmetric aircraft.
    pub residual_roll_moment: f64,
    /// Largest residual force or moment of the equilibrium at any DOF but the held roll
    /// [N, N·m]: below the tolerance, or below the round-off floor of a very stiff model.
    pub largest_residual: f64,
    /// The wing's downwash ε at the horizontal tail [deg], when the model has one and the
    /// vortex lattice gave its gradient.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tail_downwash_deg: Option<f64>,
    pub iterations: usize,
    /// Load-factor stages K of a nonlinear trim that Newton did not reach in one go (n·k/K for
    /// k = 1 … K, each from the last equilibrium); absent when it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub continuation_stages: Option<usize>,
    pub assumption: &'static str,
}

/// A control surface the trim deflected: chord fraction E, flap effectiveness τ = dα_eff/dδ and
/// dc_m,ac/dδ of thin-aerofoil theory (Glauert, R&M 1095), and the trimmed deflection.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControlSurfaceReport {
    pub component: String,
    pub surface: String,
    pub variable: String,
    /// Moving fraction of the chord (1: an all-moving surface).
    pub chord_fraction: f64,
    /// τ = dα_eff/dδ.
    pub flap_effectiveness: f64,
    /// dc_m,ac/dδ [1/rad].
    pub moment_slope: f64,
    pub deflection_deg: f64,
}

/// The trim state and report of a converged iterate.
#[allow(clippy::too_many_arguments)]
pub(super) fn finish(
    system: &AeroelasticModel,
    kinematics: Kinematics,
    state: DynamicState,
    controls: Vec<f64>,
    steady: SteadyLoads,
    weight: f64,
    reactions: [f64; 4],
    largest_residual: f64,
    iterations: usize,
    support_block: usize,
    pitch: usize,
) -> TrimState {
    let lin = &system.structure.linear;
    let node = lin.dofs.owners[support_block];
    let alpha = match kinematics {
        Kinematics::Nonlinear => log_map(&state.configuration.nodes[node].r).y,
        Kinematics::Linear => system.attitude() + state.rotations[support_block].y,
    };
    let SteadyLoads {
        lag,
        nodal,
        wing_angle,
        ..
    } = steady;
    let downwash = system
        .aero
        .downwash()
        .zip(wing_angle)
        .map(|(d, a)| (d.gradient * a).to_degrees());
    // The loads of the converged iterate: equilibrium is about the current geometry for
    // nonlinear kinematics and about the jig for linear kinematics (small-displacement theory).
    let (lift, moment) = {
        let positions: Vec<Vector3<f64>> = match kinematics {
            Kinematics::Nonlinear => state.configuration.nodes.iter().map(|n| n.x).collect(),
            Kinematics::Linear => lin.positions.clone(),
        };
        let mut mass = 0.0;
        let mut first = Vector3::zeros();
        for (i, b) in lin.bodies.iter().enumerate() {
            let c = match kinematics {
                Kinematics::Nonlinear => state.configuration.nodes[i].r * b.first_moment,
                Kinematics::Linear => b.first_moment,
            };
            mass += b.mass;
            first += positions[i] * b.mass + c;
        }
        let cg = first / mass;
        let vertical = system.vertical();
        let lift: f64 = nodal
            .iter()
            .map(|f| vertical.dot(&Vector3::new(f[0], f[1], f[2])))
            .sum();
        let moment: f64 = nodal
            .iter()
            .zip(&positions)
            .map(|(f, x)| {
                ((x - cg).cross(&Vector3::new(f[0], f[1], f[2])) + Vector3::new(f[3], f[4], f[5])).y
            })
            .sum();
        (lift, moment)
    };
    let strips = system.aero.strips();
    let names = strips.controls();
    let control_surfaces = strips
        .control_surfaces()
        .iter()
        .filter(|c| c.control.variable == pitch)
        .map(|c| ControlSurfaceReport {
            component: c.component.clone(),
            surface: c.surface.clone(),
            variable: names[pitch].clone(),
            chord_fraction: c.control.chord_fraction,
            flap_effectiveness: c.control.effectiveness,
            moment_slope: c.control.moment_slope,
            deflection_deg: controls[pitch].to_degrees(),
        })
        .collect();
    TrimState {
        kinematics,
        report: TrimReport {
            angle_of_attack_deg: alpha.to_degrees(),
            controls_deg: names
                .iter()
                .cloned()
                .zip(controls.iter().map(|c| c.to_degrees()))
                .collect(),
            pitch_control: names[pitch].clone(),
            control_surfaces,
            weight,
            lift,
            pitching_moment_about_cg: moment,
            residual_reactions: [reactions[0], reactions[1], reactions[2]],
            residual_roll_moment: reactions[3],
            largest_residual,
            tail_downwash_deg: downwash,
            iterations,
            continuation_stages: None,
            assumption: "thrust equals drag (surge held); no drag is modelled on the strips",
        },
        state,
        controls,
        lag,
        linearisation: None,
    }
}
