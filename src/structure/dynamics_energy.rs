//! Energies of a dynamic state and the round-off floor of the linear internal forces.

use nalgebra::{Matrix3, Matrix6, Vector6};

use super::super::nonlinear::NonlinearStructure;
use super::super::rigid_body::NodeBody;
use super::super::transient::{DynamicState, Kinematics};
use super::TransientSolver;

impl TransientSolver<'_> {
    /// Kinetic energy ½Σ(m|u̇|² + 2u̇·R(Ω×s) + ΩᵀJΩ) of the node bodies.
    pub fn kinetic_energy(&self, state: &DynamicState) -> f64 {
        self.bodies
            .iter()
            .enumerate()
            .map(|(b, body)| {
                let v = Vector6::from_column_slice(&state.velocity[6 * b..6 * b + 6]);
                0.5 * (v.transpose() * self.material_mass(b, body, state) * v)[0]
            })
            .sum()
    }

    /// Symmetric mass of a block in (u̇, Ω): [[m I, −R s̃], [s̃ Rᵀ, J]].
    pub(super) fn material_mass(
        &self,
        b: usize,
        body: &NodeBody,
        state: &DynamicState,
    ) -> Matrix6<f64> {
        let r = self.node_rotation(b, state);
        let s0 = body.first_moment.cross_matrix();
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * body.mass));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-r * s0));
        m.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(s0 * r.transpose()));
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&body.inertia);
        m
    }

    /// Elastic strain energy of the configuration.
    pub fn strain_energy(&self, state: &DynamicState) -> f64 {
        let s = self.structure;
        match self.options.kinematics {
            Kinematics::Nonlinear => s
                .linear
                .element_nodes
                .iter()
                .zip(&s.elements)
                .map(|(n, e)| {
                    e.strain_energy(
                        &state.configuration.nodes[n[0]],
                        &state.configuration.nodes[n[1]],
                    )
                })
                .sum(),
            Kinematics::Linear => {
                let q = self.linear_displacement(state);
                let kq = s.linear.stiffness.as_ref() * faer::Mat::from_fn(q.len(), 1, |i, _| q[i]);
                0.5 * (0..q.len()).map(|i| q[i] * kq[(i, 0)]).sum::<f64>()
            }
        }
    }
}

/// Round-off floor of K·q with q taken from absolute positions: 64·ε·max|K|·max|x|.
pub(super) fn linear_floor(s: &NonlinearStructure) -> f64 {
    let k_max = s
        .linear
        .stiffness
        .val()
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let x_max = s
        .linear
        .positions
        .iter()
        .fold(1.0_f64, |m, x| m.max(x.amax()));
    64.0 * f64::EPSILON * k_max * x_max
}
