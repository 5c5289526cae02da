//! Executes queued runs: trim and gust response of one [`RunSpec`], with the design point's
//! validated model, aeroelastic set-up (structure, strips, modal damping) and trims shared by
//! every run of the same model and flight through a small process-wide cache.

use std::collections::VecDeque;
use std::sync::{Arc, Mutex, OnceLock};

use super::run_failure::RunFailure;
use super::run_spec::{RunSpec, run_provenance};
use crate::analysis::{
    AeroelasticModel, FlightPoint, GustResponse, GustRunOptions, Quantity, RunResult,
    STANDARD_GRAVITY, TrimState, gust_response, trim,
};
use crate::kinematics::Kinematics;
use crate::model::{StickModel, ValidatedModel};
use crate::store::SeriesSet;

/// A completed run: peaks and diagnostics, and the time histories.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    pub result: RunResult,
    pub histories: SeriesSet,
}

/// A design point ready to run gusts on.
struct PreparedPoint {
    model: ValidatedModel,
    system: AeroelasticModel,
    /// Linear and nonlinear trims, computed on first use.
    trims: [OnceLock<Result<TrimState, RunFailure>>; 2],
}

type Slot = Arc<OnceLock<Result<Arc<PreparedPoint>, RunFailure>>>;

/// What a prepared design point is computed from: the model, the flight, the set-up options and
/// the pitch trim variable (the trims are cached with the point). Numbers by their bits.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct DesignPointKey {
    model_hash: String,
    density: u64,
    airspeed: u64,
    load_factor: u64,
    /// The Mach number the compressibility correction uses (0 incompressible; an unusable one
    /// fails the preparation and is keyed as NaN).
    mach: u64,
    damping_ratio: u64,
    vlm_correction: bool,
    pitch_control: Option<String>,
}

impl DesignPointKey {
    pub fn of(model_hash: &str, spec: &RunSpec) -> DesignPointKey {
        DesignPointKey {
            model_hash: model_hash.to_string(),
            density: spec.flight.density.to_bits(),
            airspeed: spec.flight.airspeed.to_bits(),
            load_factor: spec.flight.load_factor.to_bits(),
            mach: spec
                .flight
                .prandtl_glauert()
                .map_or(f64::NAN, |pg| pg.mach())
                .to_bits(),
            damping_ratio: spec.options.damping_ratio.to_bits(),
            vlm_correction: spec.options.vlm_correction,
            pitch_control: spec.trim.pitch_control.clone(),
        }
    }
}

/// The last few prepared design points.
pub struct DesignPointCache {
    capacity: usize,
    slots: Mutex<VecDeque<(DesignPointKey, Slot)>>,
}

impl DesignPointCache {
    pub fn new(capacity: usize) -> DesignPointCache {
        DesignPointCache {
            capacity: capacity.max(1),
            slots: Mutex::new(VecDeque::new()),
        }
    }

    fn slot(&self, key: DesignPointKey) -> Slot {
        let mut slots = match self.slots.lock() {
            Ok(s) => s,
            Err(poisoned) => poisoned.into_inner(),
        };
        if let Some(i) = slots.iter().position(|(k, _)| *k == key)
            && let Some(entry) = slots.remove(i)
        {
            let slot = entry.1.clone();
            slots.push_back(entry);
            return slot;
        }
        let slot: Slot = Arc::new(OnceLock::new());
        slots.push_back((key, slot.clone()));
        while slots.len() > self.capacity {
            slots.pop_front();
        }
        slot
    }
}

fn flight_point(spec: &RunSpec) -> FlightPoint {
    FlightPoint {
        density: spec.flight.density,
        airspeed: spec.flight.airspeed,
        load_factor: spec.flight.load_factor,
        gravity: STANDARD_GRAVITY,
    }
}

fn prepare(document: &str, spec: &RunSpec) -> Result<PreparedPoint, RunFailure> {
    let model = StickModel::from_json_str(document).and_then(StickModel::validate)?;
    let pg = spec.flight.prandtl_glauert()?;
    let system = AeroelasticModel::compressible(
        &model,
        flight_point(spec),
        spec.options.damping_ratio,
        spec.options.vlm_correction,
        pg,
        None,
    )?;
    Ok(PreparedPoint {
        model,
        system,
        trims: [OnceLock::new(), OnceLock::new()],
    })
}

fn slot_index(k: Kinematics) -> usize {
    usize::from(k == Kinematics::Nonlinear)
}

/// Runs `spec` on the model with content hash `model_hash`; `document` loads the canonical
/// model text on a cache miss. A panic is not caught here: the worker confines it to the run.
pub fn execute(
    cache: &DesignPointCache,
    model_hash: &str,
    document: impl FnOnce() -> Result<String, RunFailure>,
    spec: &RunSpec,
) -> Result<RunOutput, RunFailure> {
    let slot = cache.slot(DesignPointKey::of(model_hash, spec));
    let point = slot
        .get_or_init(|| document().and_then(|d| prepare(&d, spec)).map(Arc::new))
        .clone()?;
    let kinematics = spec.kinematics;
    let t = point.trims[slot_index(kinematics)]
        .get_or_init(|| {
            let options = spec.trim.options(point.system.aero.strips().controls())?;
            trim(&point.system, kinematics, &options)
                .map_err(|source| RunFailure::Trim { kinematics, source })
        })
        .as_ref()
        .map_err(Clone::clone)?;
    let encounter = spec.gust.encounter(spec.flight.airspeed)?;
    let options = GustRunOptions {
        step: spec.options.step,
        duration: spec.options.duration,
        spectral_radius: spec.options.spectral_radius,
        ..GustRunOptions::default()
    };
    let response = gust_response(&point.model, &point.system, t, encounter, &options)
        .map_err(|source| RunFailure::Response { kinematics, source })?;
    let mut result = RunResult::new(&t.report, &response);
    result.inputs = Some(run_provenance(model_hash, spec)?);
    Ok(RunOutput {
        result,
        histories: histories(&response),
    })
}

/// The quantities stored per monitoring station; series are named `station/quantity`. A
/// station with its own axes also stores `station/fx` … `station/mz`.
pub const QUANTITIES: [&str; 4] = ["bending_moment", "in_plane_moment", "torsion", "shear"];

/// Series group of the rigid-body states (`rigid_body/plunge`, …); tips store `tip/deflection`.
pub const RIGID_BODY: &str = "rigid_body";

/// Series of the wing's downwash at the tail (`tail_downwash/epsilon`, rad).
pub const TAIL_DOWNWASH: &str = "tail_downwash";

/// A run's series: `time`, the station loads, the rigid-body states, the tip deflections and
/// the downwash at the tail.
fn histories(r: &GustResponse) -> SeriesSet {
    let mut set = SeriesSet::default();
    let mut push = |name: String, values: &[f64]| {
        set.names.push(name);
        set.series.push(values.to_vec());
    };
    push("time".into(), &r.times);
    for s in &r.stations {
        for (q, values) in
            QUANTITIES
                .iter()
                .zip([&s.bending_moment, &s.in_plane_moment, &s.torsion, &s.shear])
        {
            push(format!("{}/{q}", s.name), values);
        }
        if let Some(axes) = &s.axes {
            for (q, values) in Quantity::STATION_AXES.iter().zip(axes.series()) {
                push(format!("{}/{}", s.name, q.name()), values);
            }
        }
    }
    for (q, _, values) in r.rigid_body.series() {
        push(format!("{RIGID_BODY}/{q}"), values);
    }
    for t in &r.tips {
        push(format!("{}/deflection", t.name), &t.deflection);
    }
    if !r.tail_downwash.is_empty() {
        push(format!("{TAIL_DOWNWASH}/epsilon"), &r.tail_downwash);
    }
    set
}
