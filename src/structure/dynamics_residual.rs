//! The residual of the equations of motion of the transient solver, with its tangent, and
//! the consistent initial accelerations M·v̇ = −r.

use nalgebra::{Matrix3, Vector3, Vector6};

use super::super::inertia::{nonlinear_inertia, solve_massive};
use super::super::nonlinear::LoadCase;
use super::super::transient::{
    DynamicState, ExternalLoads, Forcing, IterationCoefficients, Kinematics,
};
use super::{DynamicResidual, TransientSolver};

impl TransientSolver<'_> {
    /// The state with accelerations from the equations of motion, M·v̇ = −r (the pseudo-inverse
    /// on each node block leaves massless directions at zero).
    pub fn with_consistent_acceleration(
        &self,
        mut state: DynamicState,
        forcing: &mut dyn Forcing,
    ) -> DynamicState {
        let at_rest = IterationCoefficients {
            step: 0.0,
            beta_p: 0.0,
            gamma_p: 0.0,
            tangent: false,
            mirror_symmetric: self.active_mirror().is_some(),
        };
        let loads = forcing.loads(&state, &state, at_rest);
        let DynamicResidual {
            r, scale, floor, ..
        } = self.residual(&state, &loads, None, None);
        for (b, body) in self.bodies.iter().enumerate() {
            // Spatial block mass = diag(I, R)·(symmetric material form).
            let m = self.material_mass(b, body, &state);
            let rot = self.node_rotation(b, &state);
            let f = -Vector6::from_column_slice(&r[6 * b..6 * b + 6]);
            let mo = rot.transpose() * Vector3::new(f[3], f[4], f[5]);
            let rb = Vector6::new(f[0], f[1], f[2], mo.x, mo.y, mo.z);
            let a = solve_massive(&m, &rb);
            state.acceleration[6 * b..6 * b + 6].copy_from_slice(a.as_slice());
        }
        // In the symmetric subspace the run starts from the symmetric part of the accelerations:
        // the rest is the round-off of r on near-massless directions, which the subspace would
        // never correct; a residual outside the subspace beyond the tolerance leaves it.
        if let Some(m) = self.active_mirror() {
            let target = (self.options.force_tolerance * scale).max(floor);
            if m.subspace.restrict(&r).1 > target {
                self.mirror_left.set(true);
            } else {
                m.subspace.project(&mut state.acceleration);
            }
        }
        state
            .algorithmic_acceleration
            .clone_from(&state.acceleration);
        state
    }

    /// Residual r = f_int − f_ext + f_inertia + f_damping, and tangent values when
    /// `coefficients` = (β′, γ′, Λ per block) are given; `damping_force` is f_damping when
    /// already known (carried through a linear step).
    pub(super) fn residual(
        &self,
        state: &DynamicState,
        loads: &ExternalLoads,
        coefficients: Option<(f64, f64, &[Matrix3<f64>])>,
        damping_force: Option<&[f64]>,
    ) -> DynamicResidual {
        let s = &self.structure;
        let lambda = loads.lambda;
        let with_tangent = coefficients.is_some();
        let (mut r, mut tangent, load_norm, floor) = match self.options.kinematics {
            Kinematics::Nonlinear => {
                let lin = s.linearise(&state.configuration, &loads.case, lambda, with_tangent);
                (lin.residual, lin.tangent, lin.load_norm, lin.roundoff_floor)
            }
            Kinematics::Linear => {
                self.linear_static_residual(state, &loads.case, lambda, with_tangent)
            }
        };
        let mut inertia_sq = 0.0;
        let pattern = s.pattern();
        if let Some(t) = tangent.as_mut() {
            let links = match self.options.kinematics {
                Kinematics::Nonlinear => &state.configuration,
                Kinematics::Linear => &self.reference,
            };
            for (a, b, k) in &loads.tangent {
                if let (Some((ra, ba, _)), Some((rb, bb, _))) =
                    (links.link(&s.linear, *a), links.link(&s.linear, *b))
                {
                    pattern.add(t, ra, rb, &(ba.transpose() * k * bb));
                }
            }
        }
        for (b, body) in self.bodies.iter().enumerate() {
            let node = s.linear.dofs.owners[b];
            let acc = Vector6::from_column_slice(&state.acceleration[6 * b..6 * b + 6]);
            let vel = Vector6::from_column_slice(&state.velocity[6 * b..6 * b + 6]);
            let (f, k) = match self.options.kinematics {
                Kinematics::Linear => {
                    let m = &self.linear_masses[b];
                    (m * acc, coefficients.map(|(bp, _, _)| m * bp))
                }
                Kinematics::Nonlinear => {
                    let rot = state.configuration.nodes[node].r;
                    nonlinear_inertia(
                        body,
                        &rot,
                        &vel,
                        &acc,
                        coefficients.map(|(bp, gp, l)| (bp, gp, l[b])),
                    )
                }
            };
            inertia_sq += f.norm_squared();
            for i in 0..6 {
                r[6 * b + i] += f[i];
            }
            if let (Some(t), Some(k)) = (tangent.as_mut(), k) {
                pattern.add(t, 6 * b, 6 * b, &k);
            }
        }
        if let Some(fd) = damping_force {
            for (ri, f) in r.iter_mut().zip(fd) {
                *ri += f;
            }
        } else if let Some(d) = self.damping {
            let fd = match self.options.kinematics {
                Kinematics::Linear => self.linear_damping_force(d, &state.velocity),
                Kinematics::Nonlinear => {
                    let (positions, spatial) = self.spatial_velocity(state);
                    d.force(&positions, &spatial, true)
                }
            };
            for (ri, f) in r.iter_mut().zip(fd) {
                *ri += f;
            }
        }
        DynamicResidual {
            r,
            tangent,
            scale: load_norm.max(inertia_sq.sqrt()).max(f64::MIN_POSITIVE),
            floor,
        }
    }

    /// K·q − λ·f_ext at the reference configuration (linear kinematics).
    fn linear_static_residual(
        &self,
        state: &DynamicState,
        case: &LoadCase,
        lambda: f64,
        with_tangent: bool,
    ) -> (Vec<f64>, Option<Vec<f64>>, f64, f64) {
        let s = &self.structure.linear;
        let q = self.linear_displacement(state);
        let lin = self.structure.external_loads(&self.reference, case, lambda);
        let kq = s.stiffness.as_ref() * faer::Mat::from_fn(q.len(), 1, |i, _| q[i]);
        let r: Vec<f64> = (0..q.len()).map(|i| kq[(i, 0)] + lin.residual[i]).collect();
        let tangent = with_tangent.then(|| self.structure.stiffness_values());
        (r, tangent, lin.load_norm, self.linear_floor)
    }

    /// Reduced displacement vector of the linear kinematics.
    pub(super) fn linear_displacement(&self, state: &DynamicState) -> Vec<f64> {
        let s = &self.structure.linear;
        let mut q = vec![0.0; s.dof_count()];
        for (b, &node) in s.dofs.owners.iter().enumerate() {
            let u = state.configuration.nodes[node].x - s.positions[node];
            let th = state.rotations[b];
            q[6 * b..6 * b + 6].copy_from_slice(&[u.x, u.y, u.z, th.x, th.y, th.z]);
        }
        q
    }

    /// Independent node positions and spatial velocities [u̇; ω].
    fn spatial_velocity(&self, state: &DynamicState) -> (Vec<Vector3<f64>>, Vec<f64>) {
        let s = &self.structure.linear;
        let mut positions = Vec::with_capacity(s.dofs.owners.len());
        let mut v = state.velocity.clone();
        for (b, &node) in s.dofs.owners.iter().enumerate() {
            positions.push(state.configuration.nodes[node].x);
            if self.options.kinematics == Kinematics::Nonlinear {
                let w = state.configuration.nodes[node].r
                    * Vector3::new(v[6 * b + 3], v[6 * b + 4], v[6 * b + 5]);
                v[6 * b + 3..6 * b + 6].copy_from_slice(w.as_slice());
            }
        }
        (positions, v)
    }
}
