//! Stability of the trimmed free-flying aircraft over a speed sweep (DESIGN §7): at every speed
//! the aircraft is trimmed in n = 1 level flight and the free aeroelastic system is linearised
//! about that trim — elastic modes plus the rigid-body freedoms, Wagner lag states, gravity.
//!
//! Method:
//! - **Basis.** The lowest elastic normal modes of the free structure (mass-normalised, in the
//!   M-orthogonal complement of the rigid-body motions) followed by five geometric rigid-body
//!   motions: lateral and vertical translation, roll, pitch and yaw about the CG (earth axes;
//!   the free stream is +x). Surge is not a freedom: as in the trim, thrust balances drag (no
//!   strip drag is modelled), so the airspeed is held and the phugoid, a speed–height exchange,
//!   is excluded. What remains of the longitudinal rigid dynamics is the short period (and the
//!   neutral flight-path angle), as in the classical constant-speed approximation.
//! - **Linear** (`Kinematics::Linear`): linear trim on the jig; the system is the jig's — the
//!   exact linear strip operator ([`crate::aero::LinearAero`], the one the linear gust run uses)
//!   projected on the basis. In small-disturbance theory it does not depend on the trim state;
//!   the trim is computed (and reported) to show that the aircraft trims at that speed. Gravity
//!   is a dead load balanced by the trim and drops out of the perturbation equations.
//! - **Nonlinear** (`Kinematics::Nonlinear`): nonlinear trim (the deformed 1-g shape, pitched by
//!   α); the structure there is the co-rotational tangent with the gravity load stiffness of
//!   offset bodies and the mass of the rotated node bodies, the aerodynamics the central
//!   differences of the nonlinear strips at the trim controls and lags (`deformed.rs`, as for
//!   the clamped nonlinear flutter); the rigid motions are placed on the deformed geometry, so
//!   the load rotation terms (lift tilting with bank, gravity on offset bodies) are included.
//! - **States.** x = [η, η̇, z] as for the clamped wing (`system.rs`), less the two translation
//!   displacements: no load depends on where the aircraft is, so their columns of the state
//!   matrix vanish and each only adds a zero root (altitude, lateral position).
//! - **Roots** are classified by the rigid-body share of their kinetic energy (modal part of the
//!   eigenvector): **neutral** roots (|λ| below 10⁻⁶ V/c̄: flight-path angle, heading and bank
//!   angle, neutral in constant-speed flight without lift tilt) are excluded from every verdict;
//!   **flutter** is the first oscillatory elastic-dominated root (rigid share ≤ ½) with
//!   Re/|λ| above the damping tolerance, refined by bisection (the clamped sweep's code);
//!   **rigid-body flutter** the same for rigid-dominated roots (body-freedom flutter when
//!   longitudinal, roll-coupled antisymmetric flutter or Dutch roll when lateral); **divergence** (or static
//!   instability when rigid-dominated) a non-neutral real root with Re > 0. The short period and
//!   the Dutch roll are the oscillatory roots with the largest longitudinal (heave + pitch) and
//!   lateral (sideslip + roll + yaw) energy share, when that share exceeds ½.

use std::cell::RefCell;
use std::collections::BTreeMap;

use nalgebra::DMatrix;
use serde::Serialize;

use super::free_basis::{FreeBasis, RIGID_MOTIONS, RigidMotion, deformed_basis, jig_basis};
use super::free_roots::{FreeSpeedPoint, SpeedAnalysis, classify};
use super::system::{AeroModal, ModalSystem, eigen_roots};
use super::{FlutterError, FlutterOptions, StabilityResult, bisect, deformed, sweep};
use crate::aero::AeroStrips;
use crate::analysis::aeroelastic::{AeroelasticModel, FlightPoint, STANDARD_GRAVITY};
use crate::analysis::trim::{TrimOptions, TrimState, trim};
use crate::model::ValidatedModel;
use crate::structure::Kinematics;

/// Roots with |λ| below this fraction of V/c̄ are neutral rigid-body roots.
const NEUTRAL: f64 = 1e-6;

/// Settings of the free-aircraft stability sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeFlutterOptions {
    /// Density, speeds, elastic modes in the basis, structural damping of the elastic modes,
    /// 3D lift-slope correction (of the whole aircraft, no reflection plane) and tolerances.
    pub flutter: FlutterOptions,
    /// Linear: trim and linearisation on the jig; nonlinear: about the deformed 1-g trim.
    pub kinematics: Kinematics,
    /// Gravitational acceleration [m/s²] (level flight, n = 1).
    pub gravity: f64,
    pub trim: TrimOptions,
}

impl FreeFlutterOptions {
    /// Linear, standard gravity, default trim settings.
    pub fn new(flutter: FlutterOptions) -> Self {
        FreeFlutterOptions {
            flutter,
            kinematics: Kinematics::Linear,
            gravity: STANDARD_GRAVITY,
            trim: TrimOptions::default(),
        }
    }
}

/// An instability of the free aircraft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FreeInstability {
    /// [m/s]
    pub speed: f64,
    /// [rad/s] (0 for a real root).
    pub frequency: f64,
    /// Rigid-body share of the critical root's kinetic energy at the onset.
    pub rigid_fraction: f64,
    /// The part of it in heave and pitch (the rest is sideslip, roll and yaw).
    pub longitudinal_fraction: f64,
    /// True when already unstable at the first sweep speed.
    pub below_sweep: bool,
}

/// Result of the free-aircraft sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FreeStabilityResult {
    pub kinematics: Kinematics,
    /// Rigid-body freedoms of the basis, after the elastic modes.
    pub rigid_body_freedoms: Vec<RigidMotion>,
    /// Elastic modes tracked over the sweep (V–g, V–ω data); its `flutter` and `divergence`
    /// are the elastic-dominated onsets.
    pub sweep: StabilityResult,
    pub points: Vec<FreeSpeedPoint>,
    /// First elastic-dominated oscillatory root unstable.
    pub flutter: Option<FreeInstability>,
    /// First rigid-dominated oscillatory root unstable: body-freedom flutter when longitudinal
    /// (short period coupled with symmetric wing bending), roll-coupled antisymmetric flutter or
    /// Dutch roll when lateral (see `longitudinal_fraction`).
    pub rigid_body_flutter: Option<FreeInstability>,
    /// First elastic-dominated real root with Re > 0 (divergence).
    pub divergence: Option<FreeInstability>,
    /// First non-neutral rigid-dominated real root with Re > 0 (spiral, heading or pitch
    /// divergence of the flight mechanics).
    pub static_instability: Option<FreeInstability>,
    pub assumptions: Vec<&'static str>,
}

/// The state matrix without the translation displacements (their columns vanish), and the
/// indices of the modal velocities η̇ in the reduced state.
pub(super) fn reduced_state_matrix(
    system: &ModalSystem,
    elastic: usize,
    speed: f64,
) -> Result<(DMatrix<f64>, Vec<usize>), FlutterError> {
    let a = system.state_matrix(speed)?;
    let m = system.structure.mass.nrows();
    let dropped: Vec<usize> = RIGID_MOTIONS
        .iter()
        .enumerate()
        .filter(|(_, r)| r.translation())
        .map(|(c, _)| elastic + c)
        .collect();
    let keep: Vec<usize> = (0..a.nrows()).filter(|i| !dropped.contains(i)).collect();
    let reduced = DMatrix::from_fn(keep.len(), keep.len(), |i, j| a[(keep[i], keep[j])]);
    let velocities = (m..2 * m)
        .filter_map(|i| keep.iter().position(|&k| k == i))
        .collect();
    Ok((reduced, velocities))
}

/// The aircraft set up for the sweep.
struct FreeAircraft<'a> {
    system: RefCell<AeroelasticModel>,
    strips: AeroStrips,
    jig: FreeBasis,
    /// Area-weighted mean strip chord [m] (the time scale c̄/V of the neutral test).
    chord: f64,
    options: &'a FreeFlutterOptions,
    /// Analyses by speed (bit pattern), for the free-aircraft data of the sweep points.
    cache: RefCell<BTreeMap<u64, SpeedAnalysis>>,
}

impl<'a> FreeAircraft<'a> {
    /// The aircraft at the sweep's first speed with its jig basis, the options checked.
    fn new(model: &ValidatedModel, options: &'a FreeFlutterOptions) -> Result<Self, FlutterError> {
        let o = &options.flutter;
        o.check()?;
        if !(options.gravity.is_finite() && options.gravity > 0.0) {
            return Err(FlutterError::BadOption {
                what: "gravity",
                reason: format!("must be positive, got {}", options.gravity),
            });
        }
        let flight = FlightPoint {
            density: o.density,
            airspeed: o.speeds[0],
            load_factor: 1.0,
            gravity: options.gravity,
        };
        let system = AeroelasticModel::new(model, flight, o.structural_damping, o.vlm)?;
        let jig = jig_basis(&system.structure.linear, o.modes, o.structural_damping)?;
        let strips = system.aero.strips().clone();
        let area: f64 = strips.strips().iter().map(|s| s.area).sum();
        let chord = strips
            .strips()
            .iter()
            .map(|s| s.chord * s.area)
            .sum::<f64>()
            / area;
        Ok(FreeAircraft {
            system: RefCell::new(system),
            strips,
            jig,
            chord,
            options,
            cache: RefCell::new(BTreeMap::new()),
        })
    }
}

impl FreeAircraft<'_> {
    fn trimmed(&self, speed: f64) -> Result<TrimState, FlutterError> {
        let o = &self.options.flutter;
        {
            let mut system = self.system.borrow_mut();
            system.aero = super::aero_at(&self.strips, o.density, speed)?;
            system.flight.airspeed = speed;
        }
        let system = self.system.borrow();
        let t = trim(&system, self.options.kinematics, &self.options.trim).map_err(|source| {
            FlutterError::Trim {
                speed,
                divergence: super::divergence_behind(&system, &source),
                source,
            }
        })?;
        let r = &t.report;
        if !(r.lift.is_finite()
            && r.pitching_moment_about_cg.is_finite()
            && r.angle_of_attack_deg.is_finite())
        {
            return Err(FlutterError::NotFinite {
                what: "trim report",
                speed,
            });
        }
        Ok(t)
    }

    fn analyse(&self, speed: f64) -> Result<SpeedAnalysis, FlutterError> {
        if let Some(a) = self.cache.borrow().get(&speed.to_bits()) {
            return Ok(a.clone());
        }
        let trimmed = self.trimmed(speed)?;
        let o = &self.options.flutter;
        let system = self.system.borrow();
        let at_trim;
        let (basis, modal) = match self.options.kinematics {
            Kinematics::Linear => (
                &self.jig,
                ModalSystem {
                    structure: self.jig.structural.clone(),
                    aero: AeroModal::from_blocks(
                        trimmed.system(&system).aero.linear().blocks(),
                        &self.jig.psi,
                    ),
                },
            ),
            Kinematics::Nonlinear => {
                let config = &trimmed.state.configuration;
                at_trim = deformed_basis(
                    &system.structure,
                    config,
                    &system.gravity(),
                    o.modes,
                    o.structural_damping,
                )?;
                let eq = deformed::Equilibrium {
                    configuration: config.clone(),
                    lag: trimmed.lag.clone(),
                    controls: trimmed.controls.clone(),
                };
                let aero = deformed::aero_at(
                    &system.structure.linear,
                    &system.aero,
                    &eq,
                    &at_trim.phi,
                    speed,
                )?;
                (
                    &at_trim,
                    ModalSystem {
                        structure: at_trim.structural.clone(),
                        aero,
                    },
                )
            }
        };
        let (a, velocities) = reduced_state_matrix(&modal, basis.elastic(), speed)?;
        let roots = eigen_roots(&a, &velocities, speed)?;
        let result = classify(
            roots,
            basis,
            speed,
            NEUTRAL * speed / self.chord,
            o.damping_tolerance,
            trimmed.report,
        );
        self.cache
            .borrow_mut()
            .insert(speed.to_bits(), result.clone());
        Ok(result)
    }
}

/// First speed of the sweep at which `unstable` holds, refined by bisection.
fn onset(
    aircraft: &FreeAircraft,
    options: &FlutterOptions,
    unstable: &dyn Fn(&SpeedAnalysis) -> bool,
) -> Result<Option<(f64, bool)>, FlutterError> {
    let mut previous: Option<f64> = None;
    for &v in &options.speeds {
        if unstable(&aircraft.analyse(v)?) {
            let Some(lo) = previous else {
                return Ok(Some((v, true)));
            };
            let (lo, hi) = bisect(lo, v, options.tolerance, &mut |s| {
                Ok(unstable(&aircraft.analyse(s)?))
            })?;
            return Ok(Some((0.5 * (lo + hi), false)));
        }
        previous = Some(v);
    }
    Ok(None)
}

/// Flutter, body-freedom flutter, divergence and the flight-mechanics roots of the trimmed
/// free aircraft over the speeds of `options` (level flight, n = 1, at constant density).
pub fn free_flutter_sweep(
    model: &ValidatedModel,
    options: &FreeFlutterOptions,
) -> Result<FreeStabilityResult, FlutterError> {
    let o = &options.flutter;
    let aircraft = FreeAircraft::new(model, options)?;
    let analyse = |v: f64| aircraft.analyse(v).map(|a| a.analysis);
    let mut result = sweep(&analyse, &aircraft.jig.omega, o)?;
    result.vlm_corrected = o.vlm;
    // The onset classified by the critical root at the onset speed.
    let describe = |speed: f64,
                    frequency: f64,
                    below_sweep: bool,
                    pick: &dyn Fn(&SpeedAnalysis) -> Option<usize>|
     -> Result<FreeInstability, FlutterError> {
        let a = aircraft.analyse(speed)?;
        let (rigid, lon, _) = pick(&a).map_or((0.0, 0.0, 0.0), |c| a.shares[c]);
        Ok(FreeInstability {
            speed,
            frequency,
            rigid_fraction: rigid,
            longitudinal_fraction: lon,
            below_sweep,
        })
    };
    // The real root with the largest real part (rigid or elastic as asked).
    let real_root = |rigid: bool| {
        move |a: &SpeedAnalysis| {
            a.analysis
                .roots
                .iter()
                .enumerate()
                .filter(|(c, r)| r.im == 0.0 && (a.shares[*c].0 > 0.5) == rigid)
                .max_by(|x, y| x.1.re.total_cmp(&y.1.re))
                .map(|(c, _)| c)
        }
    };
    let flutter = result
        .flutter
        .map(|i| {
            describe(i.speed, i.frequency, i.below_sweep, &|a| {
                a.analysis.critical
            })
        })
        .transpose()?;
    let divergence = result
        .divergence
        .map(|i| describe(i.speed, 0.0, i.below_sweep, &real_root(false)))
        .transpose()?;
    let tolerance = o.damping_tolerance;
    let rigid_body_flutter = onset(&aircraft, o, &|a| a.body_margin > tolerance)?
        .map(|(speed, below)| {
            let a = aircraft.analyse(speed)?;
            let frequency = a.body_root.map_or(0.0, |c| a.analysis.roots[c].im);
            describe(speed, frequency, below, &|a| a.body_root)
        })
        .transpose()?;
    let static_instability = onset(&aircraft, o, &|a| a.rigid_static > 0.0)?
        .map(|(speed, below)| describe(speed, 0.0, below, &real_root(true)))
        .transpose()?;
    let points = o
        .speeds
        .iter()
        .map(|&v| aircraft.analyse(v).map(|a| a.point))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(FreeStabilityResult {
        kinematics: options.kinematics,
        rigid_body_freedoms: RIGID_MOTIONS.to_vec(),
        sweep: result,
        points,
        flutter,
        rigid_body_flutter,
        divergence,
        static_instability,
        assumptions: vec![
            "level flight, n = 1, constant density; stick fixed (trim variable held)",
            "surge held: thrust equals drag (no strip drag), so the airspeed is constant and the phugoid is excluded",
            "altitude and lateral position are not states (no load depends on them)",
            "neutral roots (|λ| < 1e-6 V/c̄: flight-path angle, heading, bank) are excluded from every verdict",
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The translation displacements load nothing: their columns of the GBJ's state matrix
    /// vanish, so dropping them removes exactly one zero root each.
    #[test]
    fn translation_columns_vanish() {
        let model = crate::reference::gbj(1).validate().expect("GBJ");
        let flight = FlightPoint {
            density: 1.225,
            airspeed: 140.0,
            load_factor: 1.0,
            gravity: STANDARD_GRAVITY,
        };
        let system = AeroelasticModel::new(&model, flight, 0.02, true).expect("model");
        let basis = jig_basis(&system.structure.linear, 12, 0.02).expect("basis");
        let modal = ModalSystem {
            structure: basis.structural.clone(),
            aero: AeroModal::from_blocks(system.aero.linear().blocks(), &basis.psi),
        };
        let a = modal.state_matrix(140.0).expect("state matrix");
        let scale = a.amax();
        for (c, motion) in RIGID_MOTIONS.iter().enumerate() {
            let column = a.column(basis.elastic() + c).amax() / scale;
            if motion.translation() {
                assert!(column < 1e-12, "{motion:?}: {column:e}");
            } else {
                assert!(
                    column > 1e-9,
                    "{motion:?} must load the aircraft: {column:e}"
                );
            }
        }
    }
}
