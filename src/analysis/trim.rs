//! Trim of the free-flying aircraft in n-g level flight (DESIGN §7): the structure in static
//! equilibrium under gravity and the steady strip loads, with total lift n·W and zero pitching
//! moment, unknowns the deformation (its rigid pitch is the angle of attack) and the pitch trim
//! variable. Solved on a support: the translations and the roll of the independent node
//! nearest to the CG (in the plane of symmetry) are held; the support's vertical reaction is the
//! lift equation, closed by the trim variable through a bordered Newton system (the support's
//! other reactions vanish by symmetry and the absence of drag, and are reported). Roll is held
//! because steady strip loads do not resist it: turning the aircraft about the flight direction
//! changes no strip's incidence, so without lift at the expansion point (an uncambered,
//! untwisted wing at α = 0) the tangent is singular in roll. Surge is held by assuming
//! thrust = drag.

use std::sync::Arc;

use nalgebra::Vector3;

use super::aeroelastic::{AeroelasticModel, state_at_rest};
use super::steady_aero::steady_loads;
pub use super::trim_error::TrimError;
use super::trim_report::finish;
pub use super::trim_report::{ControlSurfaceReport, TrimReport, TrimState};
use super::trim_step::{TrimSupport, apply, bordered_step, equations};
use super::trim_tangent::StripColouring;
use crate::structure::{Configuration, DynamicState, Kinematics, NonlinearStructure, exp_map};

/// Settings of the trim solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimOptions {
    pub max_iterations: usize,
    /// Converged when every residual is below this × the weight (or 1e-3·q·S without weight).
    pub tolerance: f64,
    /// The pitch trim variable: an index into the control variables in name order
    /// ([`crate::aero::AeroStrips::controls`]); 0, the first, unless the request names one.
    pub pitch_control: usize,
}

impl Default for TrimOptions {
    fn default() -> Self {
        TrimOptions {
            max_iterations: 40,
            tolerance: 1e-10,
            pitch_control: 0,
        }
    }
}

/// Largest strip incidence a trim may need: strip theory has a linear lift curve and no stall.
pub const MAX_TRIM_INCIDENCE_DEG: f64 = 20.0;

/// A trim with the wing's downwash on the tail is converged once the wing angle ᾱ_w that sets
/// it changes by less than this between iterations [rad] (ε to a few 1e-10 rad), or stops
/// contracting at a change whose tail lift is within the residual already accepted: on a very
/// stiff aircraft the floor-limited state's ᾱ_w wanders by 1e-8 rad (DC-3, beams 1000×).
const WING_ANGLE_TOLERANCE: f64 = 1e-9;

/// Re-linearisations of a linear trim at its own attitude before it is given up as not
/// converging (each one moves the expansion point by a second-order amount).
const LINEARISATION_PASSES: usize = 8;

/// A linear trim's reference attitude is settled when its support rotates by less than this
/// [rad] from it, or by less than the angle whose lift is within the residual accepted.
const ATTITUDE_TOLERANCE: f64 = 1e-10;

/// Trims the aircraft with `kinematics` and the pitch trim variable `options.pitch_control`.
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
    // q·Σ c_lα·S: the lift of a unit rotation of the whole aircraft (an upper bound) [N/rad].
    let lift_per_angle = 0.5
        * system.flight.density
        * system.flight.airspeed.powi(2)
        * system
            .aero
            .strips()
            .strips()
            .iter()
            .map(|s| (s.lift_slope() * s.area).abs())
            .sum::<f64>();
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
        // Settled, or no longer contracting at a rotation whose lift change is within the
        // residual already accepted (a very stiff model's floor-limited attitude wanders by
        // 1e-8 rad; the secant otherwise contracts by orders of magnitude per pass).
        let stagnant = previous.is_some_and(|(_, g): (f64, f64)| rotation.abs() >= 0.5 * g.abs());
        let noise = stagnant && rotation.abs() * lift_per_angle <= t.report.largest_residual;
        if rotation.abs() <= ATTITUDE_TOLERANCE || noise {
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
    let pitch = pitch_variable(system, options)?;
    let scales = TrimScales::of(system, load_factor);
    let support = TrimSupport::of(system)?;
    let vertical = system.vertical();
    let (mut state, mut controls) = starting_point(system, start);
    // The jig, the linear equations' expansion point (built once per trim).
    let reference = Configuration::reference(lin);
    // Linear trims take the exact jig operator, nonlinear ones differences at the current shape.
    let colouring = (kinematics == Kinematics::Nonlinear).then(|| StripColouring::new(system));
    let mut worst = f64::INFINITY;
    let mut wing_angle = WingAngleChanges::default();
    for it in 1..=options.max_iterations {
        let mut steady = steady_loads(system, &state, kinematics, &controls)
            .map_err(|e| TrimError::Aero(e.to_string()))?;
        let max_incidence = steady.max_incidence;
        let (wing_angle_change, previous_change) = wing_angle.update(steady.wing_angle);
        let mut case = system.gravity_at(load_factor);
        case.dead = std::mem::take(&mut steady.dead);
        let eq = equations(
            system,
            &state,
            &controls,
            pitch,
            kinematics,
            &case,
            &steady.flow,
            colouring.as_ref(),
            &reference,
        )?;
        worst = largest_residual(&eq.residual, &support);
        let equilibrium = worst <= (options.tolerance * scales.force).max(eq.floor);
        let downwash_settled = wing_angle_change.is_some_and(|change| {
            downwash_settled(system, &scales, change, previous_change, worst)
        });
        if equilibrium && downwash_settled {
            if max_incidence.to_degrees() > MAX_TRIM_INCIDENCE_DEG {
                return Err(TrimError::BeyondAttachedFlow {
                    incidence_deg: max_incidence.to_degrees(),
                    limit_deg: MAX_TRIM_INCIDENCE_DEG,
                });
            }
            let r = &eq.residual;
            let [x, y, z] = support.translations;
            let reactions = [r[x], r[y], r[z], r[support.roll]];
            return Ok(finish(
                system,
                kinematics,
                state,
                controls,
                steady,
                scales.weight,
                reactions,
                worst,
                it,
                support.block,
                pitch,
            ));
        }
        let (dq, d_control) = bordered_step(s, eq, &support, vertical, kinematics)?;
        controls[pitch] += d_control;
        apply(s, &mut state, &dq, kinematics);
    }
    Err(TrimError::NotConverged {
        iterations: options.max_iterations,
        residual: worst,
        wing_angle_change: wing_angle.last_change,
    })
}

/// The pitch trim variable of `options`, checked against the model's control variables.
fn pitch_variable(system: &AeroelasticModel, options: &TrimOptions) -> Result<usize, TrimError> {
    if system.control_count() == 0 {
        return Err(TrimError::NoTrimVariable);
    }
    let pitch = options.pitch_control;
    if pitch >= system.control_count() {
        return Err(TrimError::PitchControlOutOfRange {
            index: pitch,
            count: system.control_count(),
        });
    }
    Ok(pitch)
}

/// The weight n·m·g, the dynamic pressure and the force scale of the convergence test: the
/// weight, or (for n·g = 0) 1e-3 of q·S.
struct TrimScales {
    weight: f64,
    dynamic_pressure: f64,
    force: f64,
}

impl TrimScales {
    fn of(system: &AeroelasticModel, load_factor: f64) -> Self {
        let mp = system.structure.linear.mass_properties();
        let weight = mp.mass * system.flight.gravity * load_factor;
        let area: f64 = system.aero.strips().strips().iter().map(|s| s.area).sum();
        let dynamic_pressure = 0.5 * system.flight.density * system.flight.airspeed.powi(2);
        TrimScales {
            weight,
            dynamic_pressure,
            force: weight.max(1e-3 * dynamic_pressure * area),
        }
    }
}

/// The state and controls Newton starts from: `start`, or the jig at rest with zero controls.
fn starting_point(
    system: &AeroelasticModel,
    start: Option<&TrimState>,
) -> (DynamicState, Vec<f64>) {
    let s = &system.structure;
    let lin = &s.linear;
    let blocks = lin.dofs.owners.len();
    match start {
        Some(t) => (t.state.clone(), t.controls.clone()),
        None => (
            state_at_rest(
                s,
                Configuration::reference(lin),
                vec![Vector3::zeros(); blocks],
            ),
            vec![0.0; system.control_count()],
        ),
    }
}

/// The largest residual but the roll reaction's, which is reported, not enforced (it vanishes
/// for a symmetric aircraft).
fn largest_residual(r: &[f64], support: &TrimSupport) -> f64 {
    r.iter()
        .enumerate()
        .filter(|(i, _)| *i != support.roll)
        .map(|(_, x)| x.abs())
        .fold(0.0, f64::max)
}

/// The wing angle that sets the tail's downwash from one iteration to the next: the tangent
/// leaves out the downwash's dependence on the wing, so the iterations also run until it has
/// settled.
struct WingAngleChanges {
    last_wing_angle: Option<f64>,
    last_change: f64,
}

impl Default for WingAngleChanges {
    fn default() -> Self {
        WingAngleChanges {
            last_wing_angle: None,
            last_change: f64::INFINITY,
        }
    }
}

impl WingAngleChanges {
    /// This iteration's change (zero without a downwash, `None` on its first evaluation) and
    /// the previous iteration's.
    fn update(&mut self, wing_angle: Option<f64>) -> (Option<f64>, f64) {
        let change = match (wing_angle, self.last_wing_angle) {
            (None, _) => Some(0.0),
            (Some(a), Some(b)) => Some((a - b).abs()),
            (Some(_), None) => None,
        };
        self.last_wing_angle = wing_angle;
        let previous_change = self.last_change;
        self.last_change = change.unwrap_or(f64::INFINITY);
        (change, previous_change)
    }
}

/// Whether the downwash has settled: the wing angle's change is below the tolerance, or it
/// stagnates with a tail-lift change below the largest residual.
fn downwash_settled(
    system: &AeroelasticModel,
    scales: &TrimScales,
    change: f64,
    previous_change: f64,
    worst: f64,
) -> bool {
    let tail_lift = system
        .aero
        .downwash()
        .map_or(0.0, |d| d.tail_lift_per_wing_angle(scales.dynamic_pressure));
    // The lagged downwash contracts by ~1e-3 per iteration; a change that does not halve is
    // the floor-limited state's wander.
    let stagnant = change >= 0.5 * previous_change;
    change <= WING_ANGLE_TOLERANCE || (stagnant && change * tail_lift <= worst)
}
