//! The flight condition of a request (`$.flight`): air density and true airspeed, or an ISA
//! pressure altitude and one of EAS, TAS, CAS or Mach (issue 18); the compressibility the
//! aerodynamics is evaluated with, and the report of every speed of the point.

use std::borrow::Cow;

use schemars::{JsonSchema, Schema, SchemaGenerator};
use serde::{Deserialize, Serialize};

use crate::aero::atmosphere::sea_level_density;
use crate::aero::{
    Airspeed, Airspeeds, Atmosphere, AtmosphereError, CompressibilityError, PrandtlGlauert,
};
use crate::model::coded;

/// How the aerodynamics treats compressibility.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Compressibility {
    /// Prandtl–Glauert: Göthert's stretch on the vortex lattice, 2π/β on uncorrected strips,
    /// Wagner/Küssner lags on the time scale β²s (needs the Mach number: an altitude).
    PrandtlGlauert,
    /// Incompressible aerodynamics.
    None,
}

/// A flight point given by ISA altitude and one airspeed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AltitudeFlight {
    /// Geopotential (pressure) altitude [m].
    pub altitude: f64,
    pub speed: Airspeed,
}

/// Flight condition of a request. `density` and `airspeed` are those of the flight however it
/// was given (NaN only for an altitude form [`FlightSpec::issues`] refuses).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "FlightFields", into = "FlightFields")]
pub struct FlightSpec {
    /// Air density ρ [kg/m³].
    pub density: f64,
    /// True airspeed V [m/s].
    pub airspeed: f64,
    /// Load factor n of the trimmed flight (lift = n·weight) [-].
    pub load_factor: f64,
    /// The altitude and airspeed the flight was given by (`None`: density and TAS).
    pub altitude: Option<AltitudeFlight>,
    /// As given; `None`: Prandtl–Glauert when the Mach number is known (altitude form),
    /// incompressible otherwise.
    pub compressibility: Option<Compressibility>,
}

/// Flight condition: `density` and `airspeed` (TAS), or `altitude` and exactly one of `eas`,
/// `tas`, `cas`, `mach`; `load_factor` and `compressibility` with either.
#[derive(Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "FlightSpec")]
struct FlightFields {
    /// Air density ρ [kg/m³] (sea-level ISA 1.225; at most 2), with `airspeed`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 2.0))]
    density: Option<f64>,
    /// True airspeed V [m/s] (1 to 1000: flight, and about Mach 3 at sea level), with `density`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 1.0, max = 1000.0))]
    airspeed: Option<f64>,
    /// Load factor n of the trimmed flight (lift = n·weight) [-] (|n| ≤ 10, beyond any
    /// aircraft's envelope).
    #[serde(default = "one")]
    #[schemars(range(min = -10.0, max = 10.0))]
    load_factor: f64,
    /// ISA pressure (geopotential) altitude [m], −5 000 to 20 000 (troposphere and lower
    /// stratosphere of the 1976 standard), with one of `eas`, `tas`, `cas`, `mach`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = -5000.0, max = 20000.0))]
    altitude: Option<f64>,
    /// Equivalent airspeed [m/s EAS] (≥ 1, and of Mach ≤ 0.85 at the altitude), with
    /// `altitude`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 1.0))]
    eas: Option<f64>,
    /// True airspeed [m/s TAS] (≥ 1, and of Mach ≤ 0.85 at the altitude), with `altitude`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 1.0))]
    tas: Option<f64>,
    /// Calibrated airspeed [m/s CAS] (compressible pitot relation, subsonic; ≥ 1, and of
    /// Mach ≤ 0.85 at the altitude), with `altitude`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 1.0))]
    cas: Option<f64>,
    /// Mach number [-] (0.01 to 0.85, the limit of the linear subsonic aerodynamics), with
    /// `altitude`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 0.01, max = 0.85))]
    mach: Option<f64>,
    /// Compressibility of the aerodynamics; default `prandtl_glauert` with `altitude` (the
    /// Mach number is known), `none` with `density` (it is not).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    compressibility: Option<Compressibility>,
}

fn one() -> f64 {
    1.0
}

const FORMS: &str = "`density` and `airspeed` (TAS), or `altitude` and exactly one of `eas`, \
                     `tas`, `cas`, `mach`";

impl TryFrom<FlightFields> for FlightSpec {
    type Error = String;

    fn try_from(f: FlightFields) -> Result<Self, String> {
        let speeds: Vec<Airspeed> = [
            f.eas.map(Airspeed::Eas),
            f.tas.map(Airspeed::Tas),
            f.cas.map(Airspeed::Cas),
            f.mach.map(Airspeed::Mach),
        ]
        .into_iter()
        .flatten()
        .collect();
        let direct = f.density.is_some() || f.airspeed.is_some();
        if direct && (f.altitude.is_some() || !speeds.is_empty()) {
            return Err(coded(
                "mixed_flight_forms",
                format!("fields of both flight forms: {FORMS}"),
            ));
        }
        if direct {
            let density = f.density.ok_or("missing field `density`")?;
            let airspeed = f.airspeed.ok_or("missing field `airspeed`")?;
            return Ok(FlightSpec {
                density,
                airspeed,
                load_factor: f.load_factor,
                altitude: None,
                compressibility: f.compressibility,
            });
        }
        let (Some(altitude), [speed]) = (f.altitude, speeds.as_slice()) else {
            let found = match (f.altitude, speeds.len()) {
                (None, 0) => "neither form".to_string(),
                (None, _) => "an airspeed without `altitude`".to_string(),
                (Some(_), 0) => "`altitude` without an airspeed".to_string(),
                (Some(_), n) => format!("`altitude` with {n} airspeeds"),
            };
            return Err(coded(
                "missing_flight_form",
                format!("{found}; expected {FORMS}"),
            ));
        };
        let given = AltitudeFlight {
            altitude,
            speed: *speed,
        };
        let (density, airspeed) = match given.resolve() {
            Ok((atmosphere, speeds)) => (atmosphere.density, speeds.tas),
            Err(_) => (f64::NAN, f64::NAN),
        };
        Ok(FlightSpec {
            density,
            airspeed,
            load_factor: f.load_factor,
            altitude: Some(given),
            compressibility: f.compressibility,
        })
    }
}

impl From<FlightSpec> for FlightFields {
    fn from(s: FlightSpec) -> Self {
        let mut f = FlightFields {
            density: None,
            airspeed: None,
            load_factor: s.load_factor,
            altitude: None,
            eas: None,
            tas: None,
            cas: None,
            mach: None,
            compressibility: s.compressibility,
        };
        match s.altitude {
            None => {
                f.density = Some(s.density);
                f.airspeed = Some(s.airspeed);
            }
            Some(a) => {
                f.altitude = Some(a.altitude);
                match a.speed {
                    Airspeed::Eas(v) => f.eas = Some(v),
                    Airspeed::Tas(v) => f.tas = Some(v),
                    Airspeed::Cas(v) => f.cas = Some(v),
                    Airspeed::Mach(v) => f.mach = Some(v),
                }
            }
        }
        f
    }
}

impl JsonSchema for FlightSpec {
    fn schema_name() -> Cow<'static, str> {
        "FlightSpec".into()
    }

    fn json_schema(g: &mut SchemaGenerator) -> Schema {
        FlightFields::json_schema(g)
    }
}

impl AltitudeFlight {
    /// The atmosphere at the altitude and every airspeed of the point.
    pub fn resolve(&self) -> Result<(Atmosphere, Airspeeds), AtmosphereError> {
        let atmosphere = Atmosphere::at(self.altitude)?;
        Ok((atmosphere, atmosphere.airspeeds(self.speed)?))
    }

    /// The JSON field of the airspeed (`mach`, …).
    pub fn speed_field(&self) -> &'static str {
        match self.speed {
            Airspeed::Eas(_) => "eas",
            Airspeed::Tas(_) => "tas",
            Airspeed::Cas(_) => "cas",
            Airspeed::Mach(_) => "mach",
        }
    }
}

/// Units of the numeric fields of a [`FlightReport`].
pub const FLIGHT_UNITS: [(&str, &str); 7] = [
    ("altitude", "m"),
    ("density", "kg/m³"),
    ("tas", "m/s"),
    ("eas", "m/s"),
    ("cas", "m/s"),
    ("mach", "-"),
    ("dynamic_pressure", "Pa"),
];

/// Every quantity of a flight point, as a result states it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlightReport {
    /// ISA pressure altitude [m]; `None` for a flight given by density.
    pub altitude: Option<f64>,
    /// [kg/m³]
    pub density: f64,
    /// [m/s]
    pub tas: f64,
    /// V_TAS √(ρ/ρ₀) [m/s]
    pub eas: f64,
    /// [m/s]; `None` without an altitude (no pressure known).
    pub cas: Option<f64>,
    /// [-]; `None` without an altitude (no temperature known).
    pub mach: Option<f64>,
    /// ½ρV² [Pa]
    pub dynamic_pressure: f64,
    /// The compressibility the aerodynamics used.
    pub compressibility: Compressibility,
}

impl FlightSpec {
    /// The compressibility in force: as given, or the default of the form.
    pub fn compressibility_used(&self) -> Compressibility {
        self.compressibility.unwrap_or(match self.altitude {
            Some(_) => Compressibility::PrandtlGlauert,
            None => Compressibility::None,
        })
    }

    /// The Prandtl–Glauert correction of the point (incompressible unless it is used).
    pub fn prandtl_glauert(&self) -> Result<PrandtlGlauert, CompressibilityError> {
        match (self.compressibility_used(), self.report().mach) {
            (Compressibility::PrandtlGlauert, Some(m)) => PrandtlGlauert::new(m),
            _ => Ok(PrandtlGlauert::INCOMPRESSIBLE),
        }
    }

    /// The point's altitude, speeds and dynamic pressure (of a flight without issues).
    pub fn report(&self) -> FlightReport {
        let resolved = self.altitude.and_then(|a| a.resolve().ok());
        FlightReport {
            altitude: self.altitude.map(|a| a.altitude),
            density: self.density,
            tas: self.airspeed,
            eas: self.airspeed * (self.density / sea_level_density()).sqrt(),
            cas: resolved.map(|(_, s)| s.cas),
            mach: resolved.map(|(_, s)| s.mach),
            dynamic_pressure: 0.5 * self.density * self.airspeed * self.airspeed,
            compressibility: self.compressibility_used(),
        }
    }
}
