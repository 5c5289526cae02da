//! One Newton iteration of the trim (DESIGN §7): the equations at an iterate — the structure's
//! residual under gravity and the steady strip loads, its tangent with the aerodynamic
//! stiffness, the column of the pitch trim variable — and their bordered solve, the support's
//! vertical reaction (the lift equation) closed by the trim variable.

use nalgebra::Vector3;

use super::aeroelastic::AeroelasticModel;
use super::trim_error::TrimError;
use super::trim_tangent::StripColouring;
use crate::structure::{
    Configuration, DynamicState, IterationCoefficients, Kinematics, LoadCase, NonlinearStructure,
};

/// Largest node rotation of one nonlinear trim iteration [rad].
const MAX_ROTATION_STEP: f64 = 0.25;

/// The held DOFs of a trim: the translations and the roll of the independent node nearest to
/// the CG (in the plane of symmetry).
#[derive(Debug, Clone, Copy)]
pub(super) struct TrimSupport {
    pub block: usize,
    pub translations: [usize; 3],
    pub roll: usize,
}

impl TrimSupport {
    pub fn of(system: &AeroelasticModel) -> Result<Self, TrimError> {
        let block = system
            .structure
            .linear
            .cg_reference_block()
            .ok_or(TrimError::Singular("no independent node"))?;
        Ok(TrimSupport {
            block,
            translations: [6 * block, 6 * block + 1, 6 * block + 2],
            roll: 6 * block + 3,
        })
    }

    pub fn held(&self) -> [usize; 4] {
        let [x, y, z] = self.translations;
        [x, y, z, self.roll]
    }
}

/// The equations of one iterate on the independent DOFs.
pub(super) struct TrimEquations {
    pub residual: Vec<f64>,
    /// Values on the structure's pattern.
    pub tangent: Vec<f64>,
    /// ∂residual/∂(pitch trim variable).
    pub control_column: Vec<f64>,
    /// Round-off floor of the residual [N, N·m].
    pub floor: f64,
}

/// The equations at `state`: nonlinear kinematics linearise the structure and difference the
/// strips at the current shape (`colouring`); linear kinematics take K·q and the exact jig
/// operator.
#[allow(clippy::too_many_arguments)]
pub(super) fn equations(
    system: &AeroelasticModel,
    state: &DynamicState,
    controls: &[f64],
    pitch: usize,
    kinematics: Kinematics,
    case: &LoadCase,
    flow: &[Vector3<f64>],
    colouring: Option<&StripColouring>,
    reference: &Configuration,
) -> Result<TrimEquations, TrimError> {
    let s: &NonlinearStructure = &system.structure;
    let lin = &s.linear;
    let static_c = IterationCoefficients {
        step: f64::INFINITY,
        beta_p: 0.0,
        gamma_p: 0.0,
        tangent: true,
        mirror_symmetric: false,
    };
    let (residual, mut t, floor) = match kinematics {
        Kinematics::Nonlinear => {
            let l = s.residual_and_tangent(&state.configuration, case, 1.0);
            (
                l.residual,
                l.tangent.ok_or(TrimError::Singular("no tangent"))?,
                l.roundoff_floor,
            )
        }
        Kinematics::Linear => {
            let q = linear_q(s, state);
            let kq = lin.stiffness.as_ref() * faer::Mat::from_fn(q.len(), 1, |i, _| q[i]);
            let ext = s.external_loads(reference, case, 1.0);
            let values = s.stiffness_values();
            let k_max = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let q_max = lin.positions.iter().fold(1.0_f64, |m, x| m.max(x.amax()));
            let floor = 64.0 * f64::EPSILON * k_max * q_max;
            (
                (0..q.len()).map(|i| kq[(i, 0)] + ext.residual[i]).collect(),
                values,
                floor,
            )
        }
    };
    let mut g = vec![0.0; s.dof_count()];
    if let Some(colouring) = colouring {
        // The tangent and the control column at the deformed state (follower lift).
        let aero_error = |e: crate::aero::StripError| TrimError::Aero(e.to_string());
        for (ra, rb, k) in colouring
            .tangent(system, state, controls, flow)
            .map_err(aero_error)?
        {
            s.pattern().add(&mut t, ra, rb, &k);
        }
        g = StripColouring::control_column(system, state, controls, pitch, flow)
            .map_err(aero_error)?;
    } else {
        for (a, b, k) in system.aero_tangent(static_c, &|_, _| 1.0) {
            if let (Some((ra, ba, _)), Some((rb, bb, _))) =
                (reference.link(lin, a), reference.link(lin, b))
            {
                s.pattern().add(&mut t, ra, rb, &(ba.transpose() * k * bb));
            }
        }
        for (node, f) in system.control_derivative(pitch) {
            if let Some((first, b, _)) = reference.link(lin, node) {
                let fr = b.transpose() * f;
                for i in 0..6 {
                    g[first + i] += fr[i];
                }
            }
        }
    }
    Ok(TrimEquations {
        residual,
        tangent: t,
        control_column: g,
        floor,
    })
}

/// The Newton step (Δq, Δ control) of the bordered system: the structure with the support
/// held, and the support's reaction along the flight-path `vertical` zeroed by the trim
/// variable. A nonlinear step is shortened along its direction so that no node turns by more
/// than [`MAX_ROTATION_STEP`] (the linear prediction of a soft wing's first step can turn its
/// tip by more than a radian).
pub(super) fn bordered_step(
    s: &NonlinearStructure,
    equations: TrimEquations,
    support: &TrimSupport,
    vertical: Vector3<f64>,
    kinematics: Kinematics,
) -> Result<(Vec<f64>, f64), TrimError> {
    let TrimEquations {
        residual: mut r,
        tangent: mut t,
        control_column: mut g,
        ..
    } = equations;
    // The lift equation: the support reaction along the flight-path vertical.
    let (vx, vz) = (vertical.x, vertical.z);
    let k_row: Vec<f64> = s
        .pattern()
        .row(&t, support.translations[0])
        .iter()
        .zip(s.pattern().row(&t, support.translations[2]))
        .map(|(a, b)| vx * a + vz * b)
        .collect();
    let (rz, gz) = (
        vx * r[support.translations[0]] + vz * r[support.translations[2]],
        vx * g[support.translations[0]] + vz * g[support.translations[2]],
    );
    s.pattern().constrain(&mut t, &support.held());
    for &d in &support.held() {
        r[d] = 0.0;
        g[d] = 0.0;
    }
    let lu = s.factorize(t).ok_or(TrimError::Singular("tangent"))?;
    let neg_r: Vec<f64> = r.iter().map(|x| -x).collect();
    let neg_g: Vec<f64> = g.iter().map(|x| -x).collect();
    let x1 = NonlinearStructure::solve(&lu, &neg_r).ok_or(TrimError::Singular("solve"))?;
    let x2 = NonlinearStructure::solve(&lu, &neg_g).ok_or(TrimError::Singular("solve"))?;
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let denominator = dot(&k_row, &x2) + gz;
    if denominator == 0.0 || !denominator.is_finite() {
        return Err(TrimError::Singular(
            "the trim variable does not change the lift balance",
        ));
    }
    let d_control = (-rz - dot(&k_row, &x1)) / denominator;
    let mut dq: Vec<f64> = x1.iter().zip(&x2).map(|(a, b)| a + b * d_control).collect();
    let mut d_control = d_control;
    if kinematics == Kinematics::Nonlinear {
        // Damped Newton: the linear prediction of a soft wing's first step can turn its
        // tip by more than a radian; the step is shortened along the Newton direction so
        // that no node turns by more than MAX_ROTATION_STEP (convergence is still tested
        // on the full residual).
        let largest = dq
            .iter()
            .enumerate()
            .filter(|(i, _)| i % 6 >= 3)
            .fold(0.0_f64, |m, (_, x)| m.max(x.abs()));
        if largest > MAX_ROTATION_STEP {
            let scale = MAX_ROTATION_STEP / largest;
            dq.iter_mut().for_each(|x| *x *= scale);
            d_control *= scale;
        }
    }
    Ok((dq, d_control))
}

/// Reduced displacement of a linear-kinematics state.
fn linear_q(s: &NonlinearStructure, state: &DynamicState) -> Vec<f64> {
    let lin = &s.linear;
    let mut q = vec![0.0; s.dof_count()];
    for (b, &node) in lin.dofs.owners.iter().enumerate() {
        let u = state.configuration.nodes[node].x - lin.positions[node];
        let th = state.rotations[b];
        q[6 * b..6 * b + 6].copy_from_slice(&[u.x, u.y, u.z, th.x, th.y, th.z]);
    }
    q
}

pub(super) fn apply(
    s: &NonlinearStructure,
    state: &mut DynamicState,
    dq: &[f64],
    kinematics: Kinematics,
) {
    match kinematics {
        Kinematics::Nonlinear => state.configuration.update(&s.linear, dq),
        Kinematics::Linear => {
            for (b, &node) in s.linear.dofs.owners.iter().enumerate() {
                state.configuration.nodes[node].x +=
                    Vector3::new(dq[6 * b], dq[6 * b + 1], dq[6 * b + 2]);
                state.rotations[b] += Vector3::new(dq[6 * b + 3], dq[6 * b + 4], dq[6 * b + 5]);
            }
            // Slaves follow by the linear link, as in the gust run.
            state
                .configuration
                .follow_masters_linear(&s.linear, &state.rotations);
        }
    }
}
