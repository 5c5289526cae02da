//! Rigid-body motion of the free aircraft and elastic lifting-surface tip deflections over a
//! gust run (issue 5, deliverable 3).
//!
//! The body frame is carried by the reference node, the independent node nearest the CG. Its
//! motion since the trimmed state gives plunge, pitch, roll and yaw (aircraft axes, x aft, y
//! right, z up: pitch > 0 nose up, roll > 0 right wing up, yaw > 0 nose to the left). A tip
//! deflection is the tip's displacement from the jig shape seen in the body frame,
//! d = Rᵀ(x_tip − x_ref) − (X_tip − X_ref), so it includes the 1-g shape and excludes the
//! rigid-body motion; linear runs use the first-order R = I + θ̃.

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

use super::aeroelastic::AeroelasticModel;
use crate::model::{ComponentKind, ValidatedModel};
use crate::structure::{DynamicState, Kinematics, LinearStructure, log_map};

/// Rigid-body states of the aircraft since the trimmed state, one sample per time.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct RigidBodyHistory {
    /// Displacement of the reference node along the flight-path vertical, positive up [m].
    pub plunge: Vec<f64>,
    /// Vertical velocity of the reference node, positive up [m/s].
    pub plunge_rate: Vec<f64>,
    /// Rotation about y, positive nose up [rad].
    pub pitch: Vec<f64>,
    /// Angular velocity about y [rad/s].
    pub pitch_rate: Vec<f64>,
    /// Rotation about x (aft), positive right wing up [rad].
    pub roll: Vec<f64>,
    /// Rotation about z (up), positive nose left [rad].
    pub yaw: Vec<f64>,
}

impl RigidBodyHistory {
    /// Every series with its name and SI unit (`m`, `m_s`, `rad`, `rad_s`).
    pub fn series(&self) -> [(&'static str, &'static str, &[f64]); 6] {
        [
            ("plunge", "m", &self.plunge),
            ("plunge_rate", "m_s", &self.plunge_rate),
            ("pitch", "rad", &self.pitch),
            ("pitch_rate", "rad_s", &self.pitch_rate),
            ("roll", "rad", &self.roll),
            ("yaw", "rad", &self.yaw),
        ]
    }
}

/// Elastic out-of-plane deflection of a lifting-surface tip in the body frame [m], from jig.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TipDeflectionHistory {
    /// `{component}_tip`, with `_right`/`_left` when one component spans both sides.
    pub name: String,
    pub deflection: Vec<f64>,
}

/// A lifting-surface tip node and what it is called.
#[derive(Debug, Clone)]
struct Tip {
    name: String,
    node: usize,
}

/// Samples the rigid-body states and tip deflections of successive states of one run.
#[derive(Debug, Clone)]
pub struct MotionRecorder {
    kinematics: Kinematics,
    reference: usize,
    reference_block: Option<usize>,
    tips: Vec<Tip>,
    start_position: Vector3<f64>,
    start_rotation: Matrix3<f64>,
    start_rotation_vector: Vector3<f64>,
    /// The flight-path vertical in model axes.
    vertical: Vector3<f64>,
    pub rigid_body: RigidBodyHistory,
    pub tips_deflection: Vec<TipDeflectionHistory>,
}

impl MotionRecorder {
    /// Picks the reference node and the tips (the outermost node in y of each wing and tail
    /// component, per side) and takes `start` as the trimmed state motion is measured from.
    pub fn new(
        model: &ValidatedModel,
        system: &AeroelasticModel,
        kinematics: Kinematics,
        start: &DynamicState,
    ) -> MotionRecorder {
        let lin = &system.structure.linear;
        let reference_block = lin.cg_reference_block();
        let reference = reference_block.map_or(0, |b| lin.dofs.owners[b]);
        let tips = tips(model);
        let mut recorder = MotionRecorder {
            kinematics,
            reference,
            reference_block,
            tips_deflection: tips
                .iter()
                .map(|t| TipDeflectionHistory {
                    name: t.name.clone(),
                    deflection: vec![],
                })
                .collect(),
            tips,
            start_position: start.configuration.nodes[reference].x,
            start_rotation: Matrix3::identity(),
            start_rotation_vector: Vector3::zeros(),
            vertical: system.vertical(),
            rigid_body: RigidBodyHistory::default(),
        };
        recorder.start_rotation = recorder.body_rotation(start);
        recorder.start_rotation_vector = recorder.rotation_vector(start);
        recorder.record(lin, start);
        recorder
    }

    /// Appends one sample of every history.
    pub fn record(&mut self, lin: &LinearStructure, state: &DynamicState) {
        let nodes = &state.configuration.nodes;
        let x_ref = nodes[self.reference].x;
        let rotation = self.body_rotation(state);
        let turned = self.rotation_vector(state);
        let (velocity, spin) = match self.reference_block {
            Some(b) if state.velocity.len() >= 6 * b + 6 => (
                self.vertical.dot(&Vector3::new(
                    state.velocity[6 * b],
                    state.velocity[6 * b + 1],
                    state.velocity[6 * b + 2],
                )),
                Vector3::new(
                    state.velocity[6 * b + 3],
                    state.velocity[6 * b + 4],
                    state.velocity[6 * b + 5],
                ),
            ),
            _ => (0.0, Vector3::zeros()),
        };
        let rb = &mut self.rigid_body;
        rb.plunge
            .push((x_ref - self.start_position).dot(&self.vertical));
        rb.plunge_rate.push(velocity);
        rb.pitch.push(turned.y);
        rb.pitch_rate.push(spin.y);
        rb.roll.push(turned.x);
        rb.yaw.push(turned.z);
        let jig_ref = lin.positions[self.reference];
        for (tip, history) in self.tips.iter().zip(&mut self.tips_deflection) {
            let relative = nodes[tip.node].x - x_ref;
            let body = match self.kinematics {
                Kinematics::Nonlinear => rotation.transpose() * relative,
                // First order: Rᵀ·r ≈ r − θ × r, consistent with the linear kinematics.
                Kinematics::Linear => relative - (rotation - Matrix3::identity()) * relative,
            };
            history
                .deflection
                .push((body - (lin.positions[tip.node] - jig_ref)).z);
        }
    }

    /// Rotation of the body frame from the jig: R of the reference node, or I + θ̃ (linear).
    fn body_rotation(&self, state: &DynamicState) -> Matrix3<f64> {
        match self.kinematics {
            Kinematics::Nonlinear => state.configuration.nodes[self.reference].r,
            Kinematics::Linear => Matrix3::identity() + self.linear_rotation(state).cross_matrix(),
        }
    }

    /// Rotation vector of the body since the start state.
    fn rotation_vector(&self, state: &DynamicState) -> Vector3<f64> {
        match self.kinematics {
            Kinematics::Nonlinear => log_map(
                &(state.configuration.nodes[self.reference].r * self.start_rotation.transpose()),
            ),
            Kinematics::Linear => self.linear_rotation(state) - self.start_rotation_vector,
        }
    }

    fn linear_rotation(&self, state: &DynamicState) -> Vector3<f64> {
        self.reference_block
            .and_then(|b| state.rotations.get(b).copied())
            .unwrap_or_else(Vector3::zeros)
    }
}

/// The names of a model's lifting-surface tips, as its runs report them (`{component}_tip`,
/// `_right`/`_left` when a component spans both sides).
pub fn tip_names(model: &ValidatedModel) -> Vec<String> {
    tips(model).into_iter().map(|t| t.name).collect()
}

/// Outermost node in y, per side, of every wing and horizontal-tail component.
fn tips(model: &ValidatedModel) -> Vec<Tip> {
    let topo = model.topology();
    let mut out = Vec::new();
    for (c, component) in model.model().components.iter().enumerate() {
        if !matches!(
            component.kind,
            ComponentKind::Wing | ComponentKind::HorizontalTail
        ) {
            continue;
        }
        let nodes = || {
            topo.nodes
                .iter()
                .enumerate()
                .filter(|(_, n)| n.component == c)
        };
        let right = nodes()
            .filter(|(_, n)| n.position.y > 0.0)
            .max_by(|a, b| a.1.position.y.total_cmp(&b.1.position.y))
            .map(|(i, _)| i);
        let left = nodes()
            .filter(|(_, n)| n.position.y < 0.0)
            .min_by(|a, b| a.1.position.y.total_cmp(&b.1.position.y))
            .map(|(i, _)| i);
        let both = right.is_some() && left.is_some();
        for (node, side) in [(right, "_right"), (left, "_left")] {
            if let Some(node) = node {
                let suffix = if both { side } else { "" };
                out.push(Tip {
                    name: format!("{}_tip{suffix}", component.name),
                    node,
                });
            }
        }
    }
    out
}
