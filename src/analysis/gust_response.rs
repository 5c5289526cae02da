//! Linear and nonlinear 1-cos gust response of the trimmed free-flying aircraft, with loads
//! recovered at the monitoring stations (DESIGN §2, §7).
//!
//! Root bending moment: the internal out-of-plane bending moment at the station's end of its
//! element, in the element's own frame (co-rotated for nonlinear runs), positive when it bends
//! the tip up; peaks are over time of the total (1-g + gust) moment.

use std::time::Instant;

use nalgebra::{Matrix3, SVector, Vector3};
use serde::Serialize;

use super::aero_forcing::AeroForcing;
use super::aeroelastic::AeroelasticModel;
use super::flight_motion::{MotionRecorder, RigidBodyHistory, TipDeflectionHistory};
use super::result_numbers::{NOISE_FLOOR_RELATIVE, NoiseFloor, on_step_grid};
use super::station_axes::{StationAxesHistory, element_to_station, station_components};
use super::trim::{MAX_TRIM_INCIDENCE_DEG, TrimState};
use crate::aero::GustEncounter;
use crate::model::ValidatedModel;
use crate::structure::{
    DynamicState, GeneralizedAlpha, Kinematics, NonlinearError, TransientOptions, TransientSolver,
    transformation,
};

/// Time-marching settings of a gust run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct GustRunOptions {
    /// Time step [s].
    pub step: f64,
    /// Simulated time [s].
    pub duration: f64,
    /// High-frequency spectral radius of the generalised-α scheme.
    pub spectral_radius: f64,
    /// Solve in the symmetric half of the DOF space while the aircraft, its matrices and the
    /// loads are mirror-symmetric (a vertical gust): exact, half the unknowns.
    pub symmetric_subspace: bool,
}

impl Default for GustRunOptions {
    fn default() -> Self {
        GustRunOptions {
            step: 0.0025,
            duration: 1.5,
            spectral_radius: 0.9,
            symmetric_subspace: true,
        }
    }
}

/// Section loads of one station over time (element end, element frame).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StationHistory {
    pub name: String,
    /// Out-of-plane bending moment, positive tip up [N·m].
    pub bending_moment: Vec<f64>,
    /// In-plane bending moment [N·m].
    pub in_plane_moment: Vec<f64>,
    /// Torsion [N·m].
    pub torsion: Vec<f64>,
    /// Out-of-plane shear [N].
    pub shear: Vec<f64>,
    /// Fx … Mz in the station's own axes, when it has them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axes: Option<StationAxesHistory>,
}

/// Peak of a history: value and time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    pub value: f64,
    pub time: f64,
}

/// 1-g, extreme and incremental values of a station's bending moment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StationPeaks {
    pub name: String,
    pub one_g: f64,
    pub max: Peak,
    pub min: Peak,
    /// max − 1-g and min − 1-g.
    pub increment_up: f64,
    pub increment_down: f64,
}

/// What a run cost and how hard it was.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunDiagnostics {
    pub steps: usize,
    pub newton_iterations: usize,
    pub worst_residual: f64,
    pub wall_time_s: f64,
    /// The whole run solved its Newton corrections in the symmetric half of the DOF space
    /// (mirror-symmetric aircraft and loads; [`GustRunOptions::symmetric_subspace`]).
    pub symmetric_half: bool,
}

/// Time histories and peaks of one gust run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GustResponse {
    pub kinematics: Kinematics,
    pub times: Vec<f64>,
    pub stations: Vec<StationHistory>,
    pub peaks: Vec<StationPeaks>,
    /// Plunge, pitch, roll and yaw of the body since the trimmed state.
    pub rigid_body: RigidBodyHistory,
    /// Elastic tip deflections of the lifting surfaces, from jig, body frame.
    pub tips: Vec<TipDeflectionHistory>,
    /// The wing's downwash ε at the horizontal tail at each time [rad]; empty when the
    /// aircraft has no wing–tail coupling.
    pub tail_downwash: Vec<f64>,
    pub diagnostics: RunDiagnostics,
}

/// Why a gust run stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GustRunError {
    #[error(
        "time integration failed at t = {time:.4} s ({source}); at the last converged instant \
         the largest strip incidence was {incidence_deg:.1}°{validity}"
    )]
    Integration {
        time: f64,
        source: NonlinearError,
        incidence_deg: f64,
        /// What the incidence says of the model's validity there (empty within attached flow).
        validity: &'static str,
    },
    #[error("strip aerodynamics failed at t = {time:.4} s: {message}")]
    Aero { time: f64, message: String },
    #[error(
        "unstable at this flight point: after the gust has left the aircraft the bending moment \
         keeps growing, to {growth:.3e} times its largest change during the gust at t = \
         {time:.3} s (station {station}); the speed is past a flutter or divergence speed of the \
         model, or its trimmed flight is unstable (see `flexloads flutter`)"
    )]
    Unstable {
        time: f64,
        growth: f64,
        station: String,
    },
    #[error("the model has no monitoring stations")]
    NoStations,
    #[error("invalid run options: {0}")]
    Options(&'static str),
}

/// Internal loads at one end of an element, exerted by the outboard part on the inboard part,
/// element axes: [bending out-of-plane (about z, positive tip up), in-plane (about y), torsion
/// (about x), out-of-plane shear (along y)].
pub fn station_loads(
    system: &AeroelasticModel,
    kinematics: Kinematics,
    state: &DynamicState,
    element: usize,
    end: usize,
) -> [f64; 4] {
    let (f, m) = element_end_loads(system, kinematics, state, element, end);
    [m.z, m.y, m.x, f.y]
}

/// Force and moment at one end of an element, exerted by the outboard part on the inboard
/// part, in the element's axes (co-rotated in nonlinear runs) [N, N·m].
pub fn element_end_loads(
    system: &AeroelasticModel,
    kinematics: Kinematics,
    state: &DynamicState,
    element: usize,
    end: usize,
) -> (Vector3<f64>, Vector3<f64>) {
    let s = &system.structure;
    let nodes = s.linear.element_nodes[element];
    let sign = if end == 0 { -1.0 } else { 1.0 };
    match kinematics {
        Kinematics::Nonlinear => {
            let c = &state.configuration;
            let res = s.elements[element].internal_force(&c.nodes[nodes[0]], &c.nodes[nodes[1]]);
            let f = res.frame.transpose()
                * Vector3::new(
                    res.force[6 * end],
                    res.force[6 * end + 1],
                    res.force[6 * end + 2],
                );
            let m = res.frame.transpose()
                * Vector3::new(
                    res.force[6 * end + 3],
                    res.force[6 * end + 4],
                    res.force[6 * end + 5],
                );
            (f * sign, m * sign)
        }
        Kinematics::Linear => {
            let mut u = SVector::<f64, 12>::zeros();
            for (k, &n) in nodes.iter().enumerate() {
                let x = state.configuration.nodes[n].x - s.linear.positions[n];
                let th = state.node_rotation_vector(&s.linear, n);
                u.fixed_rows_mut::<3>(6 * k).copy_from(&x);
                u.fixed_rows_mut::<3>(6 * k + 3).copy_from(&th);
            }
            let f = s.linear.local_stiffness[element]
                * (transformation(&s.linear.frames[element].rotation) * u);
            let o = 6 * end;
            (
                Vector3::new(f[o], f[o + 1], f[o + 2]) * sign,
                Vector3::new(f[o + 3], f[o + 4], f[o + 5]) * sign,
            )
        }
    }
}

impl StationHistory {
    /// The history of station `name` before its first sample (with the components in its
    /// own axes when it has them).
    fn empty(name: &str, with_axes: bool) -> Self {
        StationHistory {
            name: name.to_string(),
            bending_moment: vec![],
            in_plane_moment: vec![],
            torsion: vec![],
            shear: vec![],
            axes: with_axes.then(StationAxesHistory::default),
        }
    }
}

impl GustRunOptions {
    /// The step and the duration, positive and finite.
    fn check(&self) -> Result<(), GustRunError> {
        if !(self.step > 0.0
            && self.step.is_finite()
            && self.duration > 0.0
            && self.duration.is_finite())
        {
            return Err(GustRunError::Options(
                "step and duration must be positive and finite",
            ));
        }
        Ok(())
    }
}

/// The failure of the step from `time`: the aerodynamics' own, or the integration's with the
/// incidence reached (and a note when it is beyond the attached flow).
fn step_failure(forcing: &AeroForcing, time: f64, source: NonlinearError) -> GustRunError {
    match &forcing.failure {
        Some(e) => GustRunError::Aero {
            time,
            message: e.to_string(),
        },
        None => {
            let incidence_deg = forcing.accepted_incidence.to_degrees();
            GustRunError::Integration {
                time,
                source,
                incidence_deg,
                validity: if incidence_deg > MAX_TRIM_INCIDENCE_DEG {
                    ", beyond the attached flow the strips' linear lift curve holds for \
                     (no stall model): the response has left the model's range"
                } else {
                    ""
                },
            }
        }
    }
}

/// Runs the gust from the trimmed state (its kinematics) and recovers the station loads.
pub fn gust_response(
    model: &ValidatedModel,
    system: &AeroelasticModel,
    trim: &TrimState,
    gust: GustEncounter,
    options: &GustRunOptions,
) -> Result<GustResponse, GustRunError> {
    options.check()?;
    let stations = &model.topology().stations;
    if stations.is_empty() {
        return Err(GustRunError::NoStations);
    }
    let kinematics = trim.kinematics;
    let system = trim.system(system);
    let start = Instant::now();
    let mut topts = TransientOptions::new(options.step, kinematics);
    topts.scheme = GeneralizedAlpha::from_spectral_radius(options.spectral_radius);
    topts.mirror_subspace = options.symmetric_subspace;
    let solver = TransientSolver::new(&system.structure, Some(&system.damping), topts);
    let mut forcing = AeroForcing::new(
        system,
        kinematics,
        Some(gust),
        trim.controls.clone(),
        trim.lag.clone(),
    );
    let mut state = solver.with_consistent_acceleration(trim.state.clone(), &mut forcing);
    let mut times = vec![0.0];
    let mut histories: Vec<StationHistory> = stations
        .iter()
        .map(|s| StationHistory::empty(&s.name, s.axes.is_some()))
        .collect();
    let to_station: Vec<Option<Matrix3<f64>>> = stations
        .iter()
        .map(|s| {
            s.axes.as_ref().map(|rows| {
                element_to_station(rows, &system.structure.linear.frames[s.element].rotation)
            })
        })
        .collect();
    let record = |h: &mut Vec<StationHistory>, st: &DynamicState| {
        for ((hist, station), c) in h.iter_mut().zip(stations).zip(&to_station) {
            let (f, m) = element_end_loads(system, kinematics, st, station.element, station.end);
            hist.bending_moment.push(m.z);
            hist.in_plane_moment.push(m.y);
            hist.torsion.push(m.x);
            hist.shear.push(f.y);
            if let (Some(axes), Some(c)) = (&mut hist.axes, c) {
                axes.push(station_components(c, &f, &m));
            }
        }
    };
    record(&mut histories, &state);
    let lin = &system.structure.linear;
    let mut motion = MotionRecorder::new(model, system, kinematics, &state);
    let mut tail_downwash: Vec<f64> = forcing.tail_downwash(state.time).into_iter().collect();
    let steps = (options.duration / options.step).round() as usize;
    let (mut iterations, mut worst) = (0, 0.0_f64);
    let mut growth = GrowthMonitor::new(&gust, system.aero.strips().jig_positions());
    for _ in 0..steps {
        let (next, report) = solver
            .step(&state, &mut forcing)
            .map_err(|source| step_failure(&forcing, state.time, source))?;
        if let Some(e) = &forcing.failure {
            return Err(GustRunError::Aero {
                time: next.time,
                message: e.to_string(),
            });
        }
        iterations += report.iterations;
        // Steps accepted by an exact linear correction report no residual (not evaluated).
        if let Some(norm) = report.residual_norm {
            worst = worst.max(norm);
        }
        state = next;
        times.push(on_step_grid(state.time, options.step));
        record(&mut histories, &state);
        motion.record(lin, &state);
        tail_downwash.extend(forcing.tail_downwash(state.time));
        growth.check(state.time, &histories)?;
    }
    let peaks = histories.iter().map(|h| peaks_of(h, &times)).collect();
    Ok(GustResponse {
        kinematics,
        times,
        stations: histories,
        peaks,
        rigid_body: motion.rigid_body,
        tips: motion.tips_deflection,
        tail_downwash,
        diagnostics: RunDiagnostics {
            steps,
            newton_iterations: iterations,
            worst_residual: worst,
            wall_time_s: start.elapsed().as_secs_f64(),
            symmetric_half: solver.solves_in_symmetric_subspace(),
        },
    })
}

/// A free response larger than this many times the largest change of the gust's forced
/// response is growing without bound: a stable aircraft's free response after a gust decays
/// (its first overshoot stays well below the forced peak), an unstable one grows exponentially.
const UNSTABLE_GROWTH: f64 = 10.0;

/// Watches the bending moments for a response that grows once the gust has left the aircraft.
struct GrowthMonitor {
    /// Time at which the gust's tail passes the aftmost node [s].
    gust_exit: f64,
    /// Largest |M − M_1g| over the stations while the gust acts [N·m].
    forced: f64,
}

impl GrowthMonitor {
    fn new(gust: &GustEncounter, jig: &[Vector3<f64>]) -> Self {
        let aft = jig.iter().map(|x| x.x).fold(f64::NEG_INFINITY, f64::max);
        GrowthMonitor {
            gust_exit: gust.delay(aft) + gust.duration(),
            forced: 0.0,
        }
    }

    fn check(&mut self, time: f64, histories: &[StationHistory]) -> Result<(), GustRunError> {
        let mut largest = (0.0_f64, 0);
        for (i, h) in histories.iter().enumerate() {
            let (Some(first), Some(last)) = (h.bending_moment.first(), h.bending_moment.last())
            else {
                continue;
            };
            let d = (last - first).abs();
            // A NaN deviation is a response that left the numbers: as large as can be.
            let d = if d.is_finite() { d } else { f64::INFINITY };
            if d > largest.0 {
                largest = (d, i);
            }
        }
        if time <= self.gust_exit {
            self.forced = self.forced.max(largest.0);
            return Ok(());
        }
        if self.forced > 0.0 && largest.0 > UNSTABLE_GROWTH * self.forced {
            return Err(GustRunError::Unstable {
                time,
                growth: largest.0 / self.forced,
                station: histories[largest.1].name.clone(),
            });
        }
        Ok(())
    }
}

fn peaks_of(h: &StationHistory, times: &[f64]) -> StationPeaks {
    let (one_g, max, min) = extremes(&h.bending_moment, times);
    StationPeaks {
        name: h.name.clone(),
        one_g,
        max,
        min,
        increment_up: max.value - one_g,
        increment_down: min.value - one_g,
    }
}

/// The first value (the trimmed state) and the largest and smallest values with their times.
pub fn extremes(values: &[f64], times: &[f64]) -> (f64, Peak, Peak) {
    let first = values.first().copied().unwrap_or(0.0);
    let start = Peak {
        value: first,
        time: times.first().copied().unwrap_or(0.0),
    };
    let (mut max, mut min) = (start, start);
    for (&value, &time) in values.iter().zip(times) {
        if value > max.value {
            max = Peak { value, time };
        }
        if value < min.value {
            min = Peak { value, time };
        }
    }
    (first, max, min)
}

impl GustResponse {
    /// The floors of one run: the relative floor times the largest magnitude of each kind.
    pub fn noise_floor(&self) -> NoiseFloor {
        let r = self;
        let moment = largest(
            r.stations
                .iter()
                .flat_map(|s| [&s.bending_moment, &s.in_plane_moment, &s.torsion].into_iter()),
        );
        let shear = largest(r.stations.iter().map(|s| &s.shear));
        let tip = largest(r.tips.iter().map(|t| &t.deflection));
        NoiseFloor {
            relative: NOISE_FLOOR_RELATIVE,
            moment: NOISE_FLOOR_RELATIVE * moment,
            shear: NOISE_FLOOR_RELATIVE * shear,
            tip_deflection: NOISE_FLOOR_RELATIVE * tip,
        }
    }
}

/// The largest finite magnitude of a set of histories.
fn largest<'a>(series: impl Iterator<Item = &'a Vec<f64>>) -> f64 {
    series
        .flat_map(|v| v.iter())
        .map(|x| x.abs())
        .filter(|x| x.is_finite())
        .fold(0.0_f64, f64::max)
}
