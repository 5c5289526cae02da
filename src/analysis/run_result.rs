//! The result of one gust run as the CLI and the API report it: per monitoring station the 1-g
//! value and the peaks over time of every section load, per lifting-surface tip the elastic
//! deflection; times on the step grid, values below the run's noise floor as zero
//! ([`super::result_numbers`]), the units of every number and, when the caller knows them, the
//! hashes of the inputs and the code version.
//!
//! Sign conventions (those of [`super::station_loads`] and [`super::MotionRecorder`]): section
//! loads are exerted by the outboard part on the inboard part at the station's end of its
//! element, in the element's own axes (co-rotated in nonlinear runs; x along the element, y the
//! element's orientation axis, z = x × y): out-of-plane bending about z (positive bending the tip
//! up), in-plane bending about y, torsion about x, out-of-plane shear along y. A tip deflection
//! is the displacement from the jig along the body z axis (up), 1-g shape included.

use std::collections::BTreeMap;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::gust_response::{GustResponse, RunDiagnostics, extremes};
use super::result_numbers::{NoiseFloor, Provenance, TIME_UNIT};
use super::trim::TrimReport;
use crate::structure::Kinematics;

/// A section load or deflection that a result reports and a study can monitor.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize, JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Out-of-plane bending moment at a monitoring station: about the element's z axis,
    /// positive bending the tip up [N·m].
    BendingMoment,
    /// In-plane bending moment at a monitoring station, about the element's y axis [N·m].
    InPlaneMoment,
    /// Torsion at a monitoring station, about the element's x axis [N·m].
    Torsion,
    /// Out-of-plane shear force at a monitoring station, along the element's y axis [N].
    Shear,
    /// Elastic deflection of a lifting-surface tip from the jig along the body z axis, positive
    /// up, 1-g shape included [m].
    TipDeflection,
    /// Section force along the station's own x axis (a station with `axes`) [N].
    Fx,
    /// Section force along the station's own y axis [N].
    Fy,
    /// Section force along the station's own z axis [N].
    Fz,
    /// Section moment about the station's own x axis [N·m].
    Mx,
    /// Section moment about the station's own y axis [N·m].
    My,
    /// Section moment about the station's own z axis [N·m].
    Mz,
}

impl Quantity {
    /// Every quantity, in the order above.
    pub const ALL: [Quantity; 11] = [
        Quantity::BendingMoment,
        Quantity::InPlaneMoment,
        Quantity::Torsion,
        Quantity::Shear,
        Quantity::TipDeflection,
        Quantity::Fx,
        Quantity::Fy,
        Quantity::Fz,
        Quantity::Mx,
        Quantity::My,
        Quantity::Mz,
    ];

    /// The six loads in a station's own axes, in the order Fx, Fy, Fz, Mx, My, Mz.
    pub const STATION_AXES: [Quantity; 6] = [
        Quantity::Fx,
        Quantity::Fy,
        Quantity::Fz,
        Quantity::Mx,
        Quantity::My,
        Quantity::Mz,
    ];

    /// The JSON name (`bending_moment`, …).
    pub fn name(self) -> &'static str {
        match self {
            Quantity::BendingMoment => "bending_moment",
            Quantity::InPlaneMoment => "in_plane_moment",
            Quantity::Torsion => "torsion",
            Quantity::Shear => "shear",
            Quantity::TipDeflection => "tip_deflection",
            Quantity::Fx => "fx",
            Quantity::Fy => "fy",
            Quantity::Fz => "fz",
            Quantity::Mx => "mx",
            Quantity::My => "my",
            Quantity::Mz => "mz",
        }
    }

    /// SI unit of its values.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::BendingMoment
            | Quantity::InPlaneMoment
            | Quantity::Torsion
            | Quantity::Mx
            | Quantity::My
            | Quantity::Mz => "N·m",
            Quantity::Shear | Quantity::Fx | Quantity::Fy | Quantity::Fz => "N",
            Quantity::TipDeflection => "m",
        }
    }

    /// Words for a figure's title.
    pub fn words(self) -> &'static str {
        match self {
            Quantity::BendingMoment => "out-of-plane bending moment",
            Quantity::InPlaneMoment => "in-plane bending moment",
            Quantity::Torsion => "torsion",
            Quantity::Shear => "out-of-plane shear",
            Quantity::TipDeflection => "tip deflection",
            Quantity::Fx => "force along the station's x axis",
            Quantity::Fy => "force along the station's y axis",
            Quantity::Fz => "force along the station's z axis",
            Quantity::Mx => "moment about the station's x axis",
            Quantity::My => "moment about the station's y axis",
            Quantity::Mz => "moment about the station's z axis",
        }
    }

    /// True for the six loads in a station's own axes (only stations with `axes` have them).
    pub fn in_station_axes(self) -> bool {
        Quantity::STATION_AXES.contains(&self)
    }

    /// True for the loads of a monitoring station, false for the deflection of a tip.
    pub fn at_station(self) -> bool {
        self != Quantity::TipDeflection
    }
}

/// The trimmed (1-g) value and the extremes over time of one history.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LoadPeaks {
    pub one_g: f64,
    pub max: f64,
    pub max_time: f64,
    pub min: f64,
    pub min_time: f64,
}

impl LoadPeaks {
    /// Extremes of `values` at `times`, values below `floor` in magnitude as zero.
    fn of(values: &[f64], times: &[f64], floor: f64) -> LoadPeaks {
        let (one_g, max, min) = extremes(values, times);
        let zero = |v: f64| if v.abs() < floor { 0.0 } else { v };
        LoadPeaks {
            one_g: zero(one_g),
            max: zero(max.value),
            max_time: max.time,
            min: zero(min.value),
            min_time: min.time,
        }
    }
}

/// Peaks of one station in one run: the out-of-plane bending moment at the top level (the
/// fields of results stored before the other loads were reported), the other loads beside.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StationResult {
    pub station: String,
    pub one_g: f64,
    pub max: f64,
    pub max_time: f64,
    pub min: f64,
    pub min_time: f64,
    /// Absent in results stored before this field existed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub in_plane_moment: Option<LoadPeaks>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torsion: Option<LoadPeaks>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear: Option<LoadPeaks>,
    /// Fx … Mz in the station's own axes; only for a station with `axes`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fx: Option<LoadPeaks>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fy: Option<LoadPeaks>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fz: Option<LoadPeaks>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mx: Option<LoadPeaks>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub my: Option<LoadPeaks>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mz: Option<LoadPeaks>,
}

impl StationResult {
    /// The peaks of `quantity` (a station load), None when the result does not hold them.
    pub fn peaks(&self, quantity: Quantity) -> Option<LoadPeaks> {
        match quantity {
            Quantity::BendingMoment => Some(LoadPeaks {
                one_g: self.one_g,
                max: self.max,
                max_time: self.max_time,
                min: self.min,
                min_time: self.min_time,
            }),
            Quantity::InPlaneMoment => self.in_plane_moment,
            Quantity::Torsion => self.torsion,
            Quantity::Shear => self.shear,
            Quantity::TipDeflection => None,
            Quantity::Fx => self.fx,
            Quantity::Fy => self.fy,
            Quantity::Fz => self.fz,
            Quantity::Mx => self.mx,
            Quantity::My => self.my,
            Quantity::Mz => self.mz,
        }
    }
}

/// Trimmed, largest and smallest elastic deflection of a lifting-surface tip [m].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TipResult {
    pub tip: String,
    pub one_g: f64,
    pub max: f64,
    pub max_time: f64,
    pub min: f64,
    pub min_time: f64,
}

/// The station and tip peaks of a run: the part of a stored run result a study reads.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct RunPeaks {
    pub stations: Vec<StationResult>,
    #[serde(default)]
    pub tips: Vec<TipResult>,
}

/// Why a run's result holds no peaks of a monitored quantity.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MissingPeaks {
    #[error("no monitoring station {0:?}")]
    Station(String),
    #[error("no lifting-surface tip {0:?}")]
    Tip(String),
    #[error(
        "station {station:?} holds no {quantity} peaks (a result stored by an earlier version)"
    )]
    Quantity { station: String, quantity: String },
}

/// The peaks of `quantity` at the station or tip `name` among a run's results.
pub fn peaks_of(
    stations: &[StationResult],
    tips: &[TipResult],
    name: &str,
    quantity: Quantity,
) -> Result<LoadPeaks, MissingPeaks> {
    if quantity.at_station() {
        let s = stations
            .iter()
            .find(|s| s.station == name)
            .ok_or_else(|| MissingPeaks::Station(name.into()))?;
        s.peaks(quantity).ok_or_else(|| MissingPeaks::Quantity {
            station: name.into(),
            quantity: quantity.name().into(),
        })
    } else {
        let t = tips
            .iter()
            .find(|t| t.tip == name)
            .ok_or_else(|| MissingPeaks::Tip(name.into()))?;
        Ok(LoadPeaks {
            one_g: t.one_g,
            max: t.max,
            max_time: t.max_time,
            min: t.min,
            min_time: t.min_time,
        })
    }
}

/// One kinematics' trim and gust response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    pub kinematics: Kinematics,
    pub trim: TrimReport,
    pub stations: Vec<StationResult>,
    /// Tip deflections (body frame, from the jig, positive up).
    pub tips: Vec<TipResult>,
    pub diagnostics: RunDiagnostics,
    /// The magnitudes below which this run's values are reported as zero.
    pub noise_floor: NoiseFloor,
    /// Unit of every numeric field with one, keyed by its path in the result (`[]`: each
    /// element of an array).
    pub units: BTreeMap<String, &'static str>,
    /// The inputs' hashes and the code version, when the caller knows them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inputs: Option<Provenance>,
}

impl RunResult {
    /// The peaks and diagnostics of a completed gust run from its trim.
    pub fn new(trim: &TrimReport, response: &GustResponse) -> RunResult {
        let floor = response.noise_floor();
        let times = &response.times;
        RunResult {
            kinematics: response.kinematics,
            trim: trim.clone(),
            stations: response
                .stations
                .iter()
                .map(|s| {
                    let bending = LoadPeaks::of(&s.bending_moment, times, floor.moment);
                    let own = s.axes.as_ref().map(|a| {
                        let series = a.series();
                        std::array::from_fn::<LoadPeaks, 6, _>(|k| {
                            let floor = if k < 3 { floor.shear } else { floor.moment };
                            LoadPeaks::of(series[k], times, floor)
                        })
                    });
                    let own_peak = |k: usize| own.map(|o| o[k]);
                    StationResult {
                        station: s.name.clone(),
                        one_g: bending.one_g,
                        max: bending.max,
                        max_time: bending.max_time,
                        min: bending.min,
                        min_time: bending.min_time,
                        in_plane_moment: Some(LoadPeaks::of(
                            &s.in_plane_moment,
                            times,
                            floor.moment,
                        )),
                        torsion: Some(LoadPeaks::of(&s.torsion, times, floor.moment)),
                        shear: Some(LoadPeaks::of(&s.shear, times, floor.shear)),
                        fx: own_peak(0),
                        fy: own_peak(1),
                        fz: own_peak(2),
                        mx: own_peak(3),
                        my: own_peak(4),
                        mz: own_peak(5),
                    }
                })
                .collect(),
            tips: response
                .tips
                .iter()
                .map(|t| {
                    let p = LoadPeaks::of(&t.deflection, times, floor.tip_deflection);
                    TipResult {
                        tip: t.name.clone(),
                        one_g: p.one_g,
                        max: p.max,
                        max_time: p.max_time,
                        min: p.min,
                        min_time: p.min_time,
                    }
                })
                .collect(),
            diagnostics: response.diagnostics,
            noise_floor: floor,
            units: if response.stations.iter().any(|s| s.axes.is_some()) {
                run_units_with_station_axes()
            } else {
                run_units()
            },
            inputs: None,
        }
    }

    /// The peaks of `quantity` at the station or tip `name`.
    pub fn peaks_of(&self, name: &str, quantity: Quantity) -> Result<LoadPeaks, MissingPeaks> {
        peaks_of(&self.stations, &self.tips, name, quantity)
    }
}

/// [`run_units`] and those of the loads in stations' own axes (`stations[].fx.max`, …).
pub fn run_units_with_station_axes() -> BTreeMap<String, &'static str> {
    let mut u = run_units();
    for q in Quantity::STATION_AXES {
        for (field, unit) in [
            ("one_g", q.unit()),
            ("max", q.unit()),
            ("min", q.unit()),
            ("max_time", TIME_UNIT),
            ("min_time", TIME_UNIT),
        ] {
            u.insert(format!("stations[].{}.{field}", q.name()), unit);
        }
    }
    u
}

/// Units of a [`RunResult`]'s fields (the trim report's angles carry theirs in the name, `_deg`).
pub fn run_units() -> BTreeMap<String, &'static str> {
    let mut u = BTreeMap::new();
    for (prefix, unit) in [
        ("stations[].", "N·m"),
        ("stations[].in_plane_moment.", "N·m"),
        ("stations[].torsion.", "N·m"),
        ("stations[].shear.", "N"),
        ("tips[].", "m"),
    ] {
        for (field, f_unit) in [
            ("one_g", unit),
            ("max", unit),
            ("min", unit),
            ("max_time", TIME_UNIT),
            ("min_time", TIME_UNIT),
        ] {
            u.insert(format!("{prefix}{field}"), f_unit);
        }
    }
    u.insert("noise_floor.moment".into(), "N·m");
    u.insert("noise_floor.shear".into(), "N");
    u.insert("noise_floor.tip_deflection".into(), "m");
    u.insert("noise_floor.relative".into(), "-");
    u.insert("diagnostics.wall_time_s".into(), TIME_UNIT);
    for (field, unit) in [
        ("weight", "N"),
        ("lift", "N"),
        ("pitching_moment_about_cg", "N·m"),
        ("residual_reactions", "N"),
        ("residual_roll_moment", "N·m"),
        ("control_surfaces[].moment_slope", "1/rad"),
    ] {
        u.insert(format!("trim.{field}"), unit);
    }
    u
}
