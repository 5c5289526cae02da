//! The checks of an analysis request that need no model — schema, flight, gust, options — all
//! reported at once with their JSON paths, and the request's JSON Schema
//! (`flexloads schema analysis`). The bounds here are the `minimum`/`exclusiveMinimum` of the
//! schema (`tests/contracts.rs` checks that both agree).

use super::flight_spec::{AltitudeFlight, Compressibility};
use super::request::{ANALYSIS_SCHEMA, AnalysisOptions, AnalysisRequest, FlightSpec, GustSpec};
use crate::aero::{Airspeed, Atmosphere, MACH_LIMIT};
use crate::model::ValidationIssue;

/// Issue code of a number outside its admissible range.
pub const OUT_OF_RANGE: &str = "out_of_range";

/// Collects issues with a common path prefix.
pub(crate) struct Issues<'a> {
    prefix: &'a str,
    pub(crate) list: Vec<ValidationIssue>,
}

impl<'a> Issues<'a> {
    pub(crate) fn new(prefix: &'a str) -> Self {
        Issues {
            prefix,
            list: Vec::new(),
        }
    }

    pub(crate) fn push(&mut self, field: &str, code: &'static str, expected: &str, found: String) {
        self.list.push(ValidationIssue {
            path: format!("{}{field}", self.prefix),
            code,
            expected: expected.into(),
            found,
        });
    }

    /// `value` must be finite and satisfy `ok`; `expected` words the bound.
    pub(crate) fn number(&mut self, field: &str, value: f64, ok: bool, expected: &str) {
        if !value.is_finite() {
            self.push(field, "not_finite", expected, value.to_string());
        } else if !ok {
            self.push(field, OUT_OF_RANGE, expected, value.to_string());
        }
    }
}

/// Slowest true airspeed [m/s]: below it no aircraft flies and the reduced frequencies of the
/// strip theory's lags (ωc/2V) and the gust's penetration time grow without bound.
pub const MIN_AIRSPEED: f64 = 1.0;
/// Fastest true airspeed [m/s]: about Mach 3 at sea level; the strip theory is
/// incompressible, so this only keeps the numbers finite, it does not make them valid.
pub const MAX_AIRSPEED: f64 = 1000.0;
/// Slowest Mach number of a flight given by altitude [-] (about 3 m/s).
pub const MIN_MACH: f64 = 0.01;
/// Densest air [kg/m³]: sea-level ISA is 1.225, the coldest surface air about 1.5.
pub const MAX_DENSITY: f64 = 2.0;
/// Largest |load factor| of a trim [-]: beyond any aircraft's envelope (CS-25 limit loads −1 to
/// 2.5; aerobatic categories ±6 to 9).
pub const MAX_LOAD_FACTOR: f64 = 10.0;

/// The flight condition at `prefix` (`$.flight`): 0 < ρ ≤ 2 kg/m³, 1 ≤ V ≤ 1000 m/s, |n| ≤ 10;
/// or an altitude in the ISA model's range and a subsonic airspeed of Mach ≤ 0.85.
pub fn flight_issues(f: &FlightSpec, prefix: &str) -> Vec<ValidationIssue> {
    let mut i = Issues::new(prefix);
    match &f.altitude {
        None => density_form_issues(f, &mut i),
        Some(a) => altitude_form_issues(a, &mut i),
    }
    i.number(
        ".load_factor",
        f.load_factor,
        f.load_factor.abs() <= MAX_LOAD_FACTOR,
        "a load factor ≥ -10 and ≤ 10 [-]",
    );
    i.list
}

fn density_form_issues(f: &FlightSpec, i: &mut Issues) {
    if f.compressibility == Some(Compressibility::PrandtlGlauert) {
        i.push(
            ".compressibility",
            "needs_mach_number",
            "`none` with `density` and `airspeed` (no temperature, so no Mach number); for              Prandtl–Glauert give `altitude` and one of `eas`, `tas`, `cas`, `mach`",
            "\"prandtl_glauert\"".into(),
        );
    }
    i.number(
        ".density",
        f.density,
        f.density > 0.0 && f.density <= MAX_DENSITY,
        "a density > 0 and ≤ 2 [kg/m³]",
    );
    i.number(
        ".airspeed",
        f.airspeed,
        (MIN_AIRSPEED..=MAX_AIRSPEED).contains(&f.airspeed),
        "a true airspeed ≥ 1 and ≤ 1000 [m/s]",
    );
}

fn altitude_form_issues(a: &AltitudeFlight, i: &mut Issues) {
    let atmosphere = Atmosphere::at(a.altitude);
    i.number(
        ".altitude",
        a.altitude,
        atmosphere.is_ok(),
        "an ISA pressure altitude ≥ -5000 and ≤ 20000 [m] (troposphere and lower stratosphere)",
    );
    let field = format!(".{}", a.speed_field());
    let (value, least, expected) = match a.speed {
        Airspeed::Mach(m) => (m, MIN_MACH, "a Mach number ≥ 0.01 and ≤ 0.85 [-]"),
        Airspeed::Eas(v) | Airspeed::Tas(v) | Airspeed::Cas(v) => (
            v,
            MIN_AIRSPEED,
            "an airspeed ≥ 1 [m/s] of Mach ≤ 0.85 at the altitude (the limit of the linear \
             subsonic aerodynamics)",
        ),
    };
    if !(value.is_finite() && value >= least) {
        i.number(&field, value, false, expected);
        return;
    }
    let Ok(atmosphere) = atmosphere else {
        return;
    };
    match atmosphere.airspeeds(a.speed) {
        Ok(s) if s.mach <= MACH_LIMIT => {}
        Ok(s) => i.push(
            &field,
            OUT_OF_RANGE,
            expected,
            format!("{value} (Mach {:.3}, TAS {:.2} m/s)", s.mach, s.tas),
        ),
        Err(e) => i.push(&field, OUT_OF_RANGE, expected, format!("{value} ({e})")),
    }
}

/// Solver options at `prefix` (`$.options`): h > 0, duration > 0, ρ∞ ∈ [0, 1], ζ ≥ 0.
pub fn options_issues(o: &AnalysisOptions, prefix: &str) -> Vec<ValidationIssue> {
    let mut i = Issues::new(prefix);
    i.number(".step", o.step, o.step > 0.0, "a time step > 0 [s]");
    i.number(
        ".duration",
        o.duration,
        o.duration > 0.0,
        "a duration > 0 [s]",
    );
    i.number(
        ".spectral_radius",
        o.spectral_radius,
        (0.0..=1.0).contains(&o.spectral_radius),
        "a spectral radius in [0, 1]",
    );
    i.number(
        ".damping_ratio",
        o.damping_ratio,
        o.damping_ratio >= 0.0,
        "a damping ratio ≥ 0",
    );
    i.list
}

/// A 1-cos gust at `prefix` (`$.gust`, `$.gusts[2]`): U_ds ≥ 0, H > 0, front x finite — the
/// conditions of [`crate::aero::GustProfile::new`], named by field.
pub fn gust_issues(g: &GustSpec, prefix: &str) -> Vec<ValidationIssue> {
    let mut i = Issues::new(prefix);
    i.number(
        ".u_ds",
        g.u_ds,
        g.u_ds >= 0.0,
        "a design gust velocity ≥ 0 [m/s TAS]",
    );
    i.number(
        ".gradient",
        g.gradient,
        g.gradient > 0.0,
        "a gust gradient > 0 [m]",
    );
    i.number(".front_x", g.front_x, true, "a finite position [m]");
    i.list
}

/// The `schema` field at `path` must be `expected`.
pub fn schema_issue(found: &str, expected: &str, path: &str) -> Option<ValidationIssue> {
    (found != expected).then(|| ValidationIssue {
        path: path.into(),
        code: "unknown_schema",
        expected: format!("\"{expected}\""),
        found: format!("\"{found}\""),
    })
}

impl AnalysisRequest {
    /// Every problem of the request that needs no model, all at once (the model is checked
    /// when it is resolved).
    pub fn issues(&self) -> Vec<ValidationIssue> {
        let mut out: Vec<ValidationIssue> = schema_issue(&self.schema, ANALYSIS_SCHEMA, "$.schema")
            .into_iter()
            .collect();
        out.extend(flight_issues(&self.flight, "$.flight"));
        out.extend(gust_issues(&self.gust, "$.gust"));
        out.extend(options_issues(&self.options, "$.options"));
        out
    }

    /// The JSON Schema of an analysis request (`api/analysis.schema.json`).
    pub fn json_schema() -> serde_json::Value {
        with_id(
            serde_json::to_value(schemars::schema_for!(AnalysisRequest)).unwrap_or_default(),
            ANALYSIS_SCHEMA,
        )
    }
}

/// `schema` with the `$id` of format `name`.
pub fn with_id(mut schema: serde_json::Value, name: &str) -> serde_json::Value {
    if let Some(obj) = schema.as_object_mut() {
        obj.insert(
            "$id".into(),
            serde_json::Value::String(format!("https://flexloads.invalid/schema/{name}")),
        );
    }
    schema
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::GustAxis;

    #[test]
    fn every_bad_value_is_reported_at_once() {
        let f = FlightSpec {
            density: 0.0,
            airspeed: -1.0,
            load_factor: f64::NAN,
            altitude: None,
            compressibility: None,
        };
        let paths: Vec<String> = flight_issues(&f, "$.flight")
            .into_iter()
            .map(|i| i.path)
            .collect();
        assert_eq!(
            paths,
            [
                "$.flight.density",
                "$.flight.airspeed",
                "$.flight.load_factor"
            ]
        );
        let o = AnalysisOptions {
            spectral_radius: 2.0,
            ..AnalysisOptions::default()
        };
        let i = options_issues(&o, "$.options");
        assert_eq!(i.len(), 1);
        assert_eq!(
            (i[0].path.as_str(), i[0].code, i[0].found.as_str()),
            ("$.options.spectral_radius", OUT_OF_RANGE, "2")
        );
    }

    #[test]
    fn a_gust_without_issues_is_one_the_aerodynamics_accepts() {
        for (u_ds, gradient) in [(0.0, 1e-9), (24.05, 15.24), (-1e-9, 1.0), (1.0, 0.0)] {
            let g = GustSpec {
                u_ds,
                gradient,
                direction: GustAxis::Vertical,
                sign: crate::analysis::GustSense::Up,
                front_x: 0.0,
            };
            assert_eq!(
                gust_issues(&g, "$.gust").is_empty(),
                g.encounter(100.0).is_ok(),
                "U_ds {u_ds}, H {gradient}"
            );
        }
    }
}
