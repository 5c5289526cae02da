//! The aerodynamic tangent of a nonlinear trim at the deformed configuration: central
//! differences of the steady strip loads (lags in equilibrium, the tail's downwash held).
//!
//! A strip loads only its two end nodes and reads only their motion, so the columns of the
//! independent blocks whose strips share no row block are differenced together (distance-2
//! colouring of the strip graph; Curtis, Powell & Reid 1974): a handful of load evaluations per
//! DOF direction, whatever the model's size. The jig operator the linear trim uses misses the
//! turning of the lift with a large deformation (follower stiffness), which a very flexible wing
//! cannot do without.

use std::collections::{BTreeMap, BTreeSet};

use nalgebra::{Matrix6, Vector3, Vector6};

use super::aeroelastic::AeroelasticModel;
use super::steady_aero::steady_strip_loads;
use crate::aero::StripError;
use crate::structure::{Configuration, DynamicState, Kinematics, LinearStructure};

/// Step of the differences: radians for rotations and controls, times the model's length scale
/// for translations (central differences: error O(h²), round-off O(ε/h)).
const STEP: f64 = 1e-6;

/// Independent blocks differenced together, and the block each of their strips' rows belongs
/// to mapped to the one block of the group that moves it.
#[derive(Debug, Clone)]
struct Colour {
    blocks: Vec<usize>,
    column_of_row: BTreeMap<usize, usize>,
}

/// The column groups of the difference tangent of a model's strips.
#[derive(Debug, Clone)]
pub(super) struct StripColouring {
    colours: Vec<Colour>,
    /// Largest jig coordinate (≥ 1 m): the length scale of the translation steps.
    length_scale: f64,
}

impl StripColouring {
    pub fn new(system: &AeroelasticModel) -> Self {
        let lin = &system.structure.linear;
        let block_of = |node: usize| lin.dofs.node_map(node).map(|(first, _)| first / 6);
        // Row blocks each independent block's strips load.
        let mut rows: BTreeMap<usize, BTreeSet<usize>> = BTreeMap::new();
        for strip in system.aero.linear().blocks() {
            let owners: Vec<usize> = strip.nodes.iter().filter_map(|&n| block_of(n)).collect();
            for &b in &owners {
                rows.entry(b).or_default().extend(owners.iter().copied());
            }
        }
        let mut colours: Vec<Colour> = Vec::new();
        for (block, rows) in rows {
            let free = colours
                .iter_mut()
                .find(|c| rows.iter().all(|r| !c.column_of_row.contains_key(r)));
            let colour = match free {
                Some(c) => c,
                None => {
                    colours.push(Colour {
                        blocks: Vec::new(),
                        column_of_row: BTreeMap::new(),
                    });
                    let last = colours.len() - 1;
                    &mut colours[last]
                }
            };
            colour.blocks.push(block);
            colour
                .column_of_row
                .extend(rows.into_iter().map(|r| (r, block)));
        }
        let length_scale = lin.positions.iter().map(|x| x.amax()).fold(1.0, f64::max);
        StripColouring {
            colours,
            length_scale,
        }
    }

    /// −∂f/∂q of the steady strip loads reduced to the independent DOFs, as blocks
    /// (row block start, column block start, 6×6), at the nonlinear `state`.
    pub fn tangent(
        &self,
        system: &AeroelasticModel,
        state: &DynamicState,
        controls: &[f64],
        gust: &[Vector3<f64>],
    ) -> Result<Vec<(usize, usize, Matrix6<f64>)>, StripError> {
        let lin = &system.structure.linear;
        let mut blocks: BTreeMap<(usize, usize), Matrix6<f64>> = BTreeMap::new();
        let mut moved = state.clone();
        for colour in &self.colours {
            for dof in 0..6 {
                let h = if dof < 3 {
                    STEP * self.length_scale
                } else {
                    STEP
                };
                let mut nodal = [Vec::new(), Vec::new()];
                for (side, sign) in [1.0, -1.0].into_iter().enumerate() {
                    let mut dq = vec![0.0; lin.dof_count()];
                    for &b in &colour.blocks {
                        dq[6 * b + dof] = sign * h;
                    }
                    moved.configuration = state.configuration.clone();
                    moved.configuration.update(lin, &dq);
                    let (loads, _) =
                        steady_strip_loads(system, &moved, Kinematics::Nonlinear, controls, gust)?;
                    nodal[side] = loads.nodal;
                }
                for (node, (fp, fm)) in nodal[0].iter().zip(&nodal[1]).enumerate() {
                    let Some((first, b, _)) = state.configuration.link(lin, node) else {
                        continue;
                    };
                    let Some(&column) = colour.column_of_row.get(&(first / 6)) else {
                        continue;
                    };
                    let d = b.transpose() * ((fp - fm) / (2.0 * h));
                    let block = blocks
                        .entry((first, 6 * column))
                        .or_insert_with(Matrix6::zeros);
                    for i in 0..6 {
                        block[(i, dof)] -= d[i];
                    }
                }
            }
        }
        Ok(blocks.into_iter().map(|((r, c), k)| (r, c, k)).collect())
    }

    /// −∂f/∂u_c of the steady strip loads for control `control`, reduced to the independent
    /// DOFs, at the nonlinear `state`.
    pub fn control_column(
        system: &AeroelasticModel,
        state: &DynamicState,
        controls: &[f64],
        control: usize,
        gust: &[Vector3<f64>],
    ) -> Result<Vec<f64>, StripError> {
        let lin = &system.structure.linear;
        let mut nodal = [Vec::new(), Vec::new()];
        for (side, sign) in [1.0, -1.0].into_iter().enumerate() {
            let mut moved = controls.to_vec();
            moved[control] += sign * STEP;
            let (loads, _) =
                steady_strip_loads(system, state, Kinematics::Nonlinear, &moved, gust)?;
            nodal[side] = loads.nodal;
        }
        Ok(reduce(
            lin,
            &state.configuration,
            nodal[0]
                .iter()
                .zip(&nodal[1])
                .map(|(fp, fm)| -(fp - fm) / (2.0 * STEP)),
        ))
    }
}

/// Nodal 6-vectors reduced to the independent DOFs through the current rigid links.
fn reduce(
    lin: &LinearStructure,
    config: &Configuration,
    nodal: impl Iterator<Item = Vector6<f64>>,
) -> Vec<f64> {
    let mut out = vec![0.0; lin.dof_count()];
    for (node, f) in nodal.enumerate() {
        if let Some((first, b, _)) = config.link(lin, node) {
            let r = b.transpose() * f;
            for i in 0..6 {
                out[first + i] += r[i];
            }
        }
    }
    out
}
