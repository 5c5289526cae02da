//! Trim of the free-flying aircraft in n-g level flight (DESIGN §7): the structure in static
//! equilibrium under gravity and the steady strip loads, with total lift n·W and zero pitching
//! moment, unknowns the deformation (its rigid pitch is the angle of attack) and the pitch trim
//! variable. Solved on a support: the translations of the independent node nearest to the CG
//! are held; the support's vertical reaction is the lift equation, closed by the trim variable
//! through a bordered Newton system (the support's other reactions vanish by symmetry and the
//! absence of drag, and are reported). Surge is held by assuming thrust = drag.

use std::sync::Arc;

use nalgebra::Vector3;
use serde::Serialize;

use super::aeroelastic::{AeroelasticModel, state_at_rest};
use super::steady_aero::{SteadyLoads, steady_loads};
use super::trim_tangent::StripColouring;
use crate::structure::{
    Configuration, DynamicState, IterationCoefficients, Kinematics, NonlinearStructure, exp_map,
    log_map,
};

/// Settings of the trim solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimOptions {
    pub max_iterations: usize,
    /// Converged when every residual is below this × the weight (or 1e-3·q·S without weight).
    pub tolerance: f64,
}

impl Default for TrimOptions {
    fn default() -> Self {
        TrimOptions {
            max_iterations: 40,
            tolerance: 1e-10,
        }
    }
}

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
    /// Aircraft weight times the load factor [N].
    pub weight: f64,
    /// Total aerodynamic lift (force along the flight-path vertical) [N].
    pub lift: f64,
    /// Pitching moment of aerodynamic and gravity loads about the CG [N·m].
    pub pitching_moment_about_cg: f64,
    /// Support reactions left by the solution [N] (x, y, z).
    pub residual_reactions: [f64; 3],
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

/// Why a trim failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrimError {
    #[error("the model has no pitch trim variable (a control surface driving the pitching moment)")]
    NoTrimVariable,
    #[error("trim did not converge in {iterations} iterations (largest residual {residual:e} N)")]
    NotConverged { iterations: usize, residual: f64 },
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

/// Largest strip incidence a trim may need: strip theory has a linear lift curve and no stall.
pub const MAX_TRIM_INCIDENCE_DEG: f64 = 20.0;

/// A trim with the wing's downwash on the tail is converged once the wing angle ᾱ_w that sets
/// it changes by less than this between iterations [rad] (ε to a few 1e-10 rad; the round-off
/// of the angle of a very stiff aircraft's floor-limited state is about 1e-11).
const WING_ANGLE_TOLERANCE: f64 = 1e-9;

/// Re-linearisations of a linear trim at its own attitude before it is given up as not
/// converging (each one moves the expansion point by a second-order amount).
const LINEARISATION_PASSES: usize = 8;

/// A linear trim's reference attitude is settled when its support rotates by less than this
/// [rad] from it.
const ATTITUDE_TOLERANCE: f64 = 1e-10;

/// Trims the aircraft with `kinematics`; the first control variable is the pitch trim.
///
/// The linear trim is the nonlinear one linearised at the reference state (DESIGN §1, §7):
/// the jig at the trimmed attitude and trim-variable setting. It is found by trimming about the
/// jig, re-expanding the strips at the attitude and controls found, and repeating until the
/// support no longer rotates from the expansion attitude; the re-expanded aircraft is kept in
/// [`TrimState::linearisation`] for the gust run. A rigid aircraft so has identical linear and
/// nonlinear trims, and Δ = M_NL − M_L is purely the effect of the structure's deformation.
pub fn trim(
    system: &AeroelasticModel,
    kinematics: Kinematics,
    options: &TrimOptions,
) -> Result<TrimState, TrimError> {
    let n = system.flight.load_factor;
    if kinematics == Kinematics::Nonlinear {
        let start = rigid_start(system, options, n);
        return match trim_about(system, kinematics, options, n, start.as_ref()) {
            Err(TrimError::NotConverged { .. } | TrimError::Singular(_)) if n != 0.0 => {
                continued_trim(system, options)
            }
            done => done,
        };
    }
    let mut t = trim_about(system, kinematics, options, n, None)?;
    let mut iterations = t.report.iterations;
    let mut last_rotation = f64::INFINITY;
    let mut attitude = t.report.angle_of_attack_deg.to_radians();
    // The previous expansion attitude and its misfit g(a) = α(a) − a, for the secant.
    let mut previous: Option<(f64, f64)> = None;
    for _ in 0..LINEARISATION_PASSES {
        let reference = system
            .linearised_at(attitude, &t.controls)
            .map_err(|e| TrimError::Aero(e.to_string()))?;
        let mut next = trim_about(&reference, kinematics, options, n, None)?;
        iterations += next.report.iterations;
        next.report.iterations = iterations;
        let rotation = next.report.angle_of_attack_deg.to_radians() - attitude;
        last_rotation = rotation;
        next.linearisation = Some(Arc::new(reference));
        t = next;
        if rotation.abs() <= ATTITUDE_TOLERANCE {
            return Ok(t);
        }
        // Fixed point a = α(a): the plain update a + g contracts by the ratio of successive
        // misfits (0.05 for GBJ, 0.12 for a soft VFA wing); the secant on g converges
        // superlinearly and falls back to the plain update when the slope is degenerate.
        let step = match previous {
            Some((a, g)) if rotation != g => {
                let slope = (rotation - g) / (attitude - a);
                let secant = -rotation / slope;
                if secant.is_finite() { secant } else { rotation }
            }
            _ => rotation,
        };
        previous = Some((attitude, rotation));
        attitude += step;
    }
    Err(TrimError::AttitudeNotSettled {
        passes: LINEARISATION_PASSES,
        rotation_deg: last_rotation.to_degrees(),
    })
}

/// Largest node rotation of one nonlinear trim iteration [rad].
const MAX_ROTATION_STEP: f64 = 0.25;

/// Load-factor stages of a nonlinear trim that did not converge from the jig in one go.
const CONTINUATION_STAGES: [usize; 2] = [4, 16];

/// A nonlinear trim reached by continuation in the load factor, n·k/K for k = 1 … K, each
/// stage from the previous equilibrium (a very flexible wing whose 1-g shape is too far from
/// the jig for Newton to reach at once); the first stage count that gets through wins.
fn continued_trim(
    system: &AeroelasticModel,
    options: &TrimOptions,
) -> Result<TrimState, TrimError> {
    let n = system.flight.load_factor;
    let mut failure = None;
    // The largest load factor any stage reached, for the failure's statement.
    let mut reached_factor = 0.0_f64;
    'stages: for stages in CONTINUATION_STAGES {
        let mut reached: Option<TrimState> = None;
        let mut iterations = 0;
        for k in 1..=stages {
            let factor = n * k as f64 / stages as f64;
            if reached.is_none() {
                reached = rigid_start(system, options, factor);
            }
            match trim_about(
                system,
                Kinematics::Nonlinear,
                options,
                factor,
                reached.as_ref(),
            ) {
                Ok(t) => {
                    iterations += t.report.iterations;
                    reached_factor = reached_factor.max(factor);
                    reached = Some(t);
                }
                Err(e @ TrimError::BeyondAttachedFlow { .. }) => return Err(e),
                Err(e) => {
                    failure = Some(e);
                    continue 'stages;
                }
            }
        }
        if let Some(mut t) = reached {
            t.report.iterations = iterations;
            t.report.continuation_stages = Some(stages);
            return Ok(t);
        }
    }
    let last = failure.unwrap_or(TrimError::Singular("no continuation stage"));
    Err(TrimError::NoEquilibrium {
        reached: reached_factor,
        requested: n,
        stages: CONTINUATION_STAGES[CONTINUATION_STAGES.len() - 1],
        last: Box::new(last),
    })
}

/// The start of a nonlinear trim: the jig turned rigidly (exactly, about the support node) to
/// the attitude and control setting of the linear trim about the jig. Newton turning the jig
/// itself adds the translations of that rotation linearly, which stretches the stiff fuselage
/// and tail by the square of the attitude (1e5 N on VFA at 4°); `None` when the linear trim
/// does not exist, and Newton starts from the jig.
fn rigid_start(
    system: &AeroelasticModel,
    options: &TrimOptions,
    load_factor: f64,
) -> Option<TrimState> {
    let linear = trim_about(system, Kinematics::Linear, options, load_factor, None).ok()?;
    let s = &system.structure;
    let lin = &s.linear;
    let block = lin.cg_reference_block()?;
    let pivot = lin.positions[lin.dofs.owners[block]];
    let turn = exp_map(&linear.state.rotations[block]);
    let mut configuration = Configuration::reference(lin);
    for (node, x) in configuration.nodes.iter_mut().zip(&lin.positions) {
        node.x = pivot + turn * (x - pivot);
        node.r = turn;
    }
    let blocks = lin.dofs.owners.len();
    Some(TrimState {
        kinematics: Kinematics::Nonlinear,
        state: state_at_rest(s, configuration, vec![Vector3::zeros(); blocks]),
        ..linear
    })
}

/// Trims at load factor `load_factor` about the expansion point of `system` (its attitude and
/// reference controls), from `start` (an equilibrium) or from the jig at rest.
fn trim_about(
    system: &AeroelasticModel,
    kinematics: Kinematics,
    options: &TrimOptions,
    load_factor: f64,
    start: Option<&TrimState>,
) -> Result<TrimState, TrimError> {
    let s: &NonlinearStructure = &system.structure;
    let lin = &s.linear;
    if system.control_count() == 0 {
        return Err(TrimError::NoTrimVariable);
    }
    let mp = lin.mass_properties();
    let weight = mp.mass * system.flight.gravity * load_factor;
    // Force scale of the convergence test: the weight, or (for n·g = 0) 1e-3 of q·S.
    let area: f64 = system.aero.strips().strips().iter().map(|s| s.area).sum();
    let force_scale =
        weight.max(1e-3 * 0.5 * system.flight.density * system.flight.airspeed.powi(2) * area);
    // Support: the independent node nearest to the CG.
    let support_block = lin
        .cg_reference_block()
        .ok_or(TrimError::Singular("no independent node"))?;
    let support = [
        6 * support_block,
        6 * support_block + 1,
        6 * support_block + 2,
    ];
    let vertical = system.vertical();
    let blocks = lin.dofs.owners.len();
    let (mut state, mut controls) = match start {
        Some(t) => (t.state.clone(), t.controls.clone()),
        None => (
            state_at_rest(
                s,
                Configuration::reference(lin),
                vec![Vector3::zeros(); blocks],
            ),
            vec![0.0; system.control_count()],
        ),
    };
    let static_c = IterationCoefficients {
        step: f64::INFINITY,
        beta_p: 0.0,
        gamma_p: 0.0,
        tangent: true,
        mirror_symmetric: false,
    };
    let reference = Configuration::reference(lin);
    // Linear trims take the exact jig operator, nonlinear ones differences at the current shape.
    let colouring = (kinematics == Kinematics::Nonlinear).then(|| StripColouring::new(system));
    let mut worst = f64::INFINITY;
    let mut last_wing_angle: Option<f64> = None;
    for it in 1..=options.max_iterations {
        let mut steady = steady_loads(system, &state, kinematics, &controls)
            .map_err(|e| TrimError::Aero(e.to_string()))?;
        let (max_incidence, wing_angle) = (steady.max_incidence, steady.wing_angle);
        // The tangent leaves out the downwash's dependence on the wing, so the iterations also
        // run until the wing angle that sets it has settled.
        let downwash_settled = match (wing_angle, last_wing_angle) {
            (None, _) => true,
            (Some(a), Some(b)) => (a - b).abs() <= WING_ANGLE_TOLERANCE,
            (Some(_), None) => false,
        };
        last_wing_angle = wing_angle;
        let mut case = system.gravity_at(load_factor);
        case.dead = std::mem::take(&mut steady.dead);
        let (mut r, mut t, floor) = match kinematics {
            Kinematics::Nonlinear => {
                let l = s.linearise(&state.configuration, &case, 1.0, true);
                (
                    l.residual,
                    l.tangent.ok_or(TrimError::Singular("no tangent"))?,
                    l.roundoff_floor,
                )
            }
            Kinematics::Linear => {
                let q = linear_q(s, &state);
                let kq = lin.stiffness.as_ref() * faer::Mat::from_fn(q.len(), 1, |i, _| q[i]);
                let ext = s.external_loads(&reference, &case, 1.0, false);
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
        if let Some(colouring) = &colouring {
            // The tangent and the control column at the deformed state (follower lift).
            let aero_error = |e: crate::aero::StripError| TrimError::Aero(e.to_string());
            let flow = &steady.flow;
            for (ra, rb, k) in colouring
                .tangent(system, &state, &controls, flow)
                .map_err(aero_error)?
            {
                s.pattern().add(&mut t, ra, rb, &k);
            }
            g = StripColouring::control_column(system, &state, &controls, 0, flow)
                .map_err(aero_error)?;
        } else {
            for (a, b, k) in system.aero_tangent(static_c, &|_, _| 1.0) {
                if let (Some((ra, ba, _)), Some((rb, bb, _))) =
                    (reference.link(lin, a), reference.link(lin, b))
                {
                    s.pattern().add(&mut t, ra, rb, &(ba.transpose() * k * bb));
                }
            }
            for (node, f) in system.control_derivative(0) {
                if let Some((first, b, _)) = reference.link(lin, node) {
                    let fr = b.transpose() * f;
                    for i in 0..6 {
                        g[first + i] += fr[i];
                    }
                }
            }
        }
        worst = r.iter().map(|x| x.abs()).fold(0.0, f64::max);
        if worst <= (options.tolerance * force_scale).max(floor) && downwash_settled {
            if max_incidence.to_degrees() > MAX_TRIM_INCIDENCE_DEG {
                return Err(TrimError::BeyondAttachedFlow {
                    incidence_deg: max_incidence.to_degrees(),
                    limit_deg: MAX_TRIM_INCIDENCE_DEG,
                });
            }
            let reactions = [r[support[0]], r[support[1]], r[support[2]]];
            return Ok(finish(
                system,
                kinematics,
                state,
                controls,
                steady,
                weight,
                reactions,
                it,
                support_block,
            ));
        }
        // The lift equation: the support reaction along the flight-path vertical.
        let (vx, vz) = (vertical.x, vertical.z);
        let k_row: Vec<f64> = s
            .pattern()
            .row(&t, support[0])
            .iter()
            .zip(s.pattern().row(&t, support[2]))
            .map(|(a, b)| vx * a + vz * b)
            .collect();
        let (rz, gz) = (
            vx * r[support[0]] + vz * r[support[2]],
            vx * g[support[0]] + vz * g[support[2]],
        );
        s.pattern().constrain(&mut t, &support);
        for &d in &support {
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
        controls[0] += d_control;
        apply(s, &mut state, &dq, kinematics);
    }
    Err(TrimError::NotConverged {
        iterations: options.max_iterations,
        residual: worst,
    })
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

fn apply(s: &NonlinearStructure, state: &mut DynamicState, dq: &[f64], kinematics: Kinematics) {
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

#[allow(clippy::too_many_arguments)]
fn finish(
    system: &AeroelasticModel,
    kinematics: Kinematics,
    state: DynamicState,
    controls: Vec<f64>,
    steady: SteadyLoads,
    weight: f64,
    reactions: [f64; 3],
    iterations: usize,
    support_block: usize,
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
    let names = system.aero.strips().controls();
    TrimState {
        kinematics,
        report: TrimReport {
            angle_of_attack_deg: alpha.to_degrees(),
            controls_deg: names
                .iter()
                .cloned()
                .zip(controls.iter().map(|c| c.to_degrees()))
                .collect(),
            weight,
            lift,
            pitching_moment_about_cg: moment,
            residual_reactions: reactions,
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
