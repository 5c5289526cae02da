//! Generic study parameters (issue 16): deltas whose numeric fields are linear maps of the
//! parameter value, on any component names. The paper's presets and their generic form on a
//! renamed GBJ give the same sensitivities; `move_mass`, `scale_mass` and spanwise
//! `scale_section`; JSON errors with their paths; the VFA paper study plans.

use std::collections::BTreeMap;

use flexloads::jobs::{run_study, study_results};
use flexloads::model::{Boundary, StickModel};
use flexloads::reference::{gbj, vfa};
use flexloads::structure::LinearStructure;
use flexloads::study::{
    DeltaError, DeltaOutcome, DesignDelta, Parameter, ParameterAxis, SectionProperty, SeriesResult,
    StudyDefinition, StudyError, StudyResults, Verdict, apply, plan,
};
use serde_json::{Value, json};

/// GBJ's component names and the names of the renamed copy.
const RENAMED: [(&str, &str); 8] = [
    ("fuselage", "fuselage_main"),
    ("wing_right", "aile_droite"),
    ("wing_left", "aile_gauche"),
    ("vtp", "derive"),
    ("htp_right", "stab_d"),
    ("htp_left", "stab_g"),
    ("engine_right", "moteur_d"),
    ("engine_left", "moteur_g"),
];

/// `model` with every component (and lifting surface of the same name) renamed, and every
/// reference to them: connections, boundary and monitoring stations.
fn renamed(model: &StickModel) -> StickModel {
    let map: BTreeMap<&str, &str> = RENAMED.into_iter().collect();
    let new = |name: &mut String| {
        if let Some(n) = map.get(name.as_str()) {
            *name = n.to_string();
        }
    };
    let mut m = model.clone();
    for c in &mut m.components {
        new(&mut c.name);
        c.lifting_surfaces.iter_mut().for_each(|s| new(&mut s.name));
    }
    for l in &mut m.connections {
        new(&mut l.master.component);
        new(&mut l.slave.component);
    }
    if let Boundary::Clamped { nodes } = &mut m.boundary {
        nodes.iter_mut().for_each(|n| new(&mut n.component));
    }
    m.monitoring_stations
        .iter_mut()
        .for_each(|s| new(&mut s.component));
    m
}

/// A small study on GBJ: one gust, a coarse time step, a short run, and `parameters`.
fn small_study(parameters: Value) -> StudyDefinition {
    let text = json!({
        "schema": "flexloads/study/1",
        "model": "gbj.json",
        "parameters": parameters,
        "flight": { "density": 1.225, "airspeed": 140.0, "load_factor": 1.0 },
        "gusts": [{ "u_ds": 24.05, "gradient": 15.24, "direction": "vertical", "sign": "up",
                    "front_x": -10.0 }],
        "allowable_error": 0.008,
        "options": { "step": 0.005, "duration": 0.8, "spectral_radius": 0.9,
                     "damping_ratio": 0.02, "vlm_correction": true }
    })
    .to_string();
    StudyDefinition::from_json(&text).unwrap_or_else(|e| panic!("{}: {e}", e.path()))
}

fn run(study: &StudyDefinition, model: &StickModel) -> StudyResults {
    let planned = plan(study, model).unwrap_or_else(|e| panic!("plan: {e}"));
    let done = run_study(&planned, 2, |_, _| {});
    study_results(&planned, &done).unwrap_or_else(|e| panic!("study: {e}"))
}

fn x() -> Value {
    json!({ "a": 0, "b": 1 })
}

/// The six presets, three points each.
fn presets() -> Value {
    let range = |p: &str, half: f64| {
        json!({ "parameter": p, "baseline": 0.0, "lower": -half, "upper": half, "step": half,
                "scheme": "central" })
    };
    json!([
        { "parameter": "wing_stiffness", "baseline": 1.0, "lower": 0.85, "upper": 1.0,
          "step": 0.075, "scheme": "backward" },
        range("wing_position", 0.0254),
        range("tail_position", 0.0508),
        range("engine_position_x", 0.0254),
        range("engine_position_y", 0.0254),
        range("engine_mass", 0.01),
    ])
}

/// The presets written as generic parameters on the renamed GBJ.
fn generic_presets() -> Value {
    let range = |name: &str, unit: &str, half: f64, deltas: Value| {
        json!({ "name": name, "unit": unit, "deltas": deltas, "baseline": 0.0, "lower": -half,
                "upper": half, "step": half, "scheme": "central" })
    };
    let translate = |components: &[&str]| json!([{ "kind": "translate", "components": components, "offset": [x(), 0, 0] }]);
    let mass =
        |c: &str| json!({ "kind": "scale_mass", "component": c, "factor": {"a": 1, "b": 1} });
    json!([
        { "name": "wing_stiffness", "unit": "-", "baseline": 1.0, "lower": 0.85, "upper": 1.0,
          "step": 0.075, "scheme": "backward",
          "deltas": [{ "kind": "wing_stiffness", "components": ["aile_droite", "aile_gauche"],
                       "normalised_i11": x() }] },
        range("wing_position", "m", 0.0254, translate(&["aile_droite", "aile_gauche"])),
        range("tail_position", "m", 0.0508, translate(&["derive", "stab_d", "stab_g"])),
        range("engine_position_x", "m", 0.0254, translate(&["moteur_d", "moteur_g"])),
        range("engine_position_y", "m", 0.0254, json!([{ "kind": "translate_symmetric",
            "components": ["moteur_d", "moteur_g"], "offset": [0, x(), 0] }])),
        range("engine_mass", "kg/kg", 0.01, json!([mass("moteur_d"), mass("moteur_g")])),
    ])
}

/// Largest relative difference over two equally long lists.
fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let scale = x.abs().max(y.abs());
            if scale == 0.0 {
                0.0
            } else {
                (x - y).abs() / scale
            }
        })
        .fold(0.0, f64::max)
}

/// Every number of a series the verdict depends on.
fn series_numbers(s: &SeriesResult) -> Vec<f64> {
    let mut v = vec![
        s.zeta.value,
        s.zeta_linear.value,
        s.zeta_nonlinear.value,
        s.normaliser,
        s.check.max_error,
        s.peak_change.nonlinear,
    ];
    v.extend(&s.linear);
    v.extend(&s.nonlinear);
    v.extend(&s.increment);
    v.extend(&s.check.error);
    v
}

#[test]
fn generic_parameters_on_a_renamed_gbj_match_the_presets() {
    let base = gbj(1);
    let preset = run(&small_study(presets()), &base);
    let generic = run(&small_study(generic_presets()), &renamed(&base));
    assert_eq!(preset.parameters.len(), 6);
    let mut largest: f64 = 0.0;
    for (p, g) in preset.parameters.iter().zip(&generic.parameters) {
        assert_eq!(p.parameter, g.parameter);
        assert_eq!(p.values, g.values);
        assert_eq!(p.verdict, g.verdict, "{}", p.parameter);
        assert_eq!(p.adequate_range, g.adequate_range, "{}", p.parameter);
        for (a, b) in [(&p.positive, &g.positive), (&p.negative, &g.negative)] {
            assert_eq!(a.check.verdict, b.check.verdict);
            let d = rel_diff(&series_numbers(a), &series_numbers(b));
            assert!(d <= 1e-9, "{}: relative difference {d:e}", p.parameter);
            largest = largest.max(d);
        }
        let d = rel_diff(&[p.max_error, p.peak_change], &[g.max_error, g.peak_change]);
        assert!(d <= 1e-9, "{}: {d:e}", p.parameter);
        largest = largest.max(d);
    }
    assert!(preset.parameters[0].positive.zeta.value.abs() > 0.0);
    let ranks = |r: &StudyResults| r.ranking.iter().map(|e| e.index).collect::<Vec<_>>();
    assert_eq!(ranks(&preset), ranks(&generic));
    eprintln!("largest relative difference presets vs generic: {largest:e}");
}

#[test]
fn payload_mass_and_position_studies_give_verdicts() {
    let study = small_study(json!([
        { "name": "payload_mass", "unit": "kg/kg", "baseline": 0.0, "lower": -0.05,
          "upper": 0.05, "step": 0.05, "scheme": "central",
          "deltas": [{ "kind": "scale_mass", "component": "fuselage", "mass": "m_x12",
                       "factor": {"a": 1, "b": 1} }] },
        { "name": "payload_position", "unit": "m", "baseline": 0.0, "lower": -0.5,
          "upper": 0.5, "step": 0.5, "scheme": "central",
          "deltas": [{ "kind": "move_mass", "component": "fuselage", "mass": "m_x12",
                       "offset": [x(), 0, 0] }] }
    ]));
    let model = gbj(1);
    let planned = plan(&study, &model).expect("plan");
    assert_eq!(planned.design_points.len(), 5);
    assert_eq!(
        (
            planned.parameters[1].parameter.as_str(),
            planned.parameters[1].unit.as_str()
        ),
        ("payload_position", "m")
    );
    assert!(planned.parameters.iter().all(|p| p.warnings.is_empty()));
    // The moved mass keeps its node; its offset is the parameter value.
    let moved = &planned.models[planned.parameters[1].design_points[2]];
    let m = moved.components[0]
        .masses
        .iter()
        .find(|m| m.id == "m_x12")
        .unwrap();
    assert_eq!((m.node.as_str(), m.offset), ("x12", [0.5, 0.0, 0.0]));
    let r = run(&study, &model);
    for p in &r.parameters {
        assert!(matches!(
            p.verdict,
            Verdict::Adequate | Verdict::ReanalysisRequired
        ));
        assert!(p.max_error.is_finite() && p.positive.zeta.value.is_finite());
        assert!(
            p.positive.zeta_linear.value != 0.0,
            "{} moves the peak",
            p.parameter
        );
    }
    assert_eq!(r.ranking.len(), 2);
    let json = serde_json::to_value(&r).unwrap();
    assert_eq!(json["parameters"][0]["parameter"], "payload_mass");
    assert_eq!(json["parameters"][0]["unit"], "kg/kg");
    assert_eq!(
        json["ranking"][0]["unit"].as_str().map(|u| !u.is_empty()),
        Some(true)
    );
}

#[test]
fn presets_expand_to_their_generic_form_and_the_deltas_they_always_had() {
    let list = |n: &[&str]| n.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    for v in [-0.127, -0.0254, 0.0, 0.0508, 0.85, 1.0] {
        let expected = [
            (
                Parameter::WingStiffness,
                vec![DesignDelta::WingStiffness {
                    components: vec![],
                    normalised_i11: v,
                }],
            ),
            (
                Parameter::WingPosition,
                vec![DesignDelta::Translate {
                    components: list(&["wing_right", "wing_left"]),
                    offset: [v, 0.0, 0.0],
                }],
            ),
            (
                Parameter::TailPosition,
                vec![DesignDelta::Translate {
                    components: list(&["vtp", "htp_right", "htp_left"]),
                    offset: [v, 0.0, 0.0],
                }],
            ),
            (
                Parameter::EnginePositionX,
                vec![DesignDelta::Translate {
                    components: list(&["engine_right", "engine_left"]),
                    offset: [v, 0.0, 0.0],
                }],
            ),
            (
                Parameter::EnginePositionY,
                vec![DesignDelta::TranslateSymmetric {
                    components: ["engine_right".into(), "engine_left".into()],
                    offset: [0.0, v, 0.0],
                }],
            ),
            (
                Parameter::EngineMass,
                ["engine_right", "engine_left"]
                    .map(|c| DesignDelta::ScaleMass {
                        component: c.into(),
                        mass: None,
                        factor: 1.0 + v,
                    })
                    .to_vec(),
            ),
        ];
        for (p, deltas) in expected {
            let got = p.deltas(v);
            assert_eq!(got, deltas, "{p:?} at {v}");
            let bits = |d: &[DesignDelta]| serde_json::to_string(d).unwrap();
            assert_eq!(bits(&got), bits(&deltas));
            assert_eq!(ParameterAxis::Preset(p).generic().deltas(v), deltas);
        }
    }
    // The paper study plans as before: 61 design points, 244 analyses, the baseline shared.
    let paper = StudyDefinition::from_json(include_str!("../examples/gbj-paper-study.json"))
        .expect("paper study");
    let p = plan(&paper, &gbj(2)).expect("plan");
    assert_eq!((p.design_points.len(), p.analyses.len()), (61, 244));
    assert_eq!(p.parameters[5].parameter, "engine_mass");
    assert_eq!(p.parameters[0].unit, "-");
}

#[test]
fn move_mass_shifts_the_cg_and_keeps_the_mass() {
    let base = gbj(1);
    let delta: DesignDelta = serde_json::from_value(json!({
        "kind": "move_mass", "component": "fuselage", "mass": "m_x12", "offset": [0.4, 0, -0.1]
    }))
    .unwrap();
    let out = apply(&base, &[delta]).expect("applies");
    assert!(matches!(out.outcomes[0], DeltaOutcome::MassMoved { mass } if mass == 2010.0));
    let props = |m: &StickModel| {
        LinearStructure::new(&m.clone().validate().unwrap())
            .unwrap()
            .mass_properties()
    };
    let (a, b) = (props(&base), props(&out.model));
    assert!((a.mass - b.mass).abs() < 1e-9 * a.mass);
    let shift = (b.cg - a.cg) * a.mass / 2010.0;
    assert!((shift.x - 0.4).abs() < 1e-9 && (shift.z + 0.1).abs() < 1e-9 && shift.y.abs() < 1e-9);
    let unknown = DesignDelta::MoveMass {
        component: "fuselage".into(),
        mass: "payload".into(),
        offset: [0.1, 0.0, 0.0],
    };
    assert!(matches!(
        apply(&base, &[unknown]),
        Err(DeltaError::UnknownMass { delta: 0, .. })
    ));
}

#[test]
fn scale_section_over_a_span_range_scales_the_elements_inside_it() {
    let base = gbj(1);
    let section = |range: Value| -> DesignDelta {
        serde_json::from_value(json!({
            "kind": "scale_section", "components": ["wing_right"], "property": "ei1",
            "factor": 2.0, "span_range": range
        }))
        .unwrap()
    };
    let out = apply(&base, &[section(json!([0.0, 0.5]))]).expect("applies");
    let ei1 = |m: &StickModel| -> Vec<f64> {
        let c = m
            .components
            .iter()
            .find(|c| c.name == "wing_right")
            .unwrap();
        c.elements.iter().map(|e| e.section.ei1).collect()
    };
    let (before, after) = (ei1(&apply(&base, &[]).unwrap().model), ei1(&out.model));
    let n = before.len();
    let DeltaOutcome::SectionScaled { elements } = out.outcomes[0] else {
        panic!("{:?}", out.outcomes[0]);
    };
    // GBJ's wing elements are equally long in y from the root node: the inner half is doubled.
    assert_eq!(elements, n / 2);
    for (i, (b, a)) in before.iter().zip(&after).enumerate() {
        let factor = if i < n / 2 { 2.0 } else { 1.0 };
        assert_eq!(*a, b * factor, "element {i}");
    }
    let whole = DesignDelta::ScaleSection {
        components: vec!["wing_right".into()],
        property: SectionProperty::Ei1,
        factor: 2.0,
    };
    let full = apply(&base, &[section(json!([0, 1]))]).unwrap();
    assert_eq!(full.model, apply(&base, &[whole]).unwrap().model);
    for (range, field) in [
        (json!([0.5, 0.2]), "span_range"),
        (json!([-0.1, 0.5]), "span_range"),
    ] {
        match apply(&base, &[section(range)]) {
            Err(DeltaError::InvalidValue { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{other:?}"),
        }
    }
    assert!(matches!(
        apply(&base, &[section(json!([0.999, 1.0]))]),
        Err(DeltaError::EmptySelection { .. })
    ));
}

/// A one-parameter study whose entry is `entry`, parsed from JSON.
fn parse_entry(entry: Value) -> Result<StudyDefinition, StudyError> {
    let mut doc = serde_json::to_value(small_study(presets())).unwrap();
    doc["parameters"] = json!([entry]);
    StudyDefinition::from_json(&doc.to_string())
}

fn payload(deltas: Value) -> Value {
    json!({ "name": "payload_position", "unit": "m", "baseline": 0.0, "lower": -0.1,
            "upper": 0.1, "step": 0.1, "scheme": "central", "deltas": deltas })
}

fn parse_error(entry: Value) -> (String, String) {
    match parse_entry(entry) {
        Err(e @ StudyError::Parse { .. }) => (e.path().to_string(), e.to_string()),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

fn plan_error(entry: Value, model: &StickModel) -> StudyError {
    let study = parse_entry(entry).unwrap_or_else(|e| panic!("{e}"));
    plan(&study, model).expect_err("an invalid parameter")
}

#[test]
fn broken_generic_parameters_are_errors_naming_their_json_path() {
    let mv = |offset: Value| {
        json!([{ "kind": "move_mass", "component": "fuselage",
                                      "mass": "m_x12", "offset": offset }])
    };
    // Bad linear maps, down to the array element.
    let (path, message) = parse_error(payload(mv(json!([{ "a": 0, "c": 1 }, 0, 0]))));
    assert_eq!(path, "$.parameters[0].deltas[0].offset[0].c");
    assert!(
        message.contains("expected one of the fields a, b, found a field \"c\"")
            && message.ends_with("[unknown_field]"),
        "{message}"
    );
    let (path, message) = parse_error(payload(mv(json!(["x", 0, 0]))));
    assert_eq!(path, "$.parameters[0].deltas[0].offset[0]");
    assert!(
        message.contains("expected a number or an object with the fields a, b")
            && message.contains("found \"x\" (a string) [wrong_type]"),
        "{message}"
    );
    let (path, message) = parse_error(payload(mv(json!([{ "b": 1 }, 0, 0]))));
    assert_eq!(path, "$.parameters[0].deltas[0].offset[0].a");
    assert!(message.contains("[missing_field]"), "{message}");
    // In any key order (`json!` sorts them: `kind` after `component`).
    let late = r#"{"offset": [{"a": 0}, 0, 0], "component": "fuselage", "kind": "move_mass"}"#;
    let late: Value = serde_json::from_str(late).unwrap();
    let (path, message) = parse_error(payload(json!([late])));
    assert_eq!(path, "$.parameters[0].deltas[0].offset[0].b");
    assert!(message.contains("[missing_field]"), "{message}");
    let (path, message) = parse_error(payload(json!([{ "kind": "scale_mass",
        "components": ["fuselage"], "factor": 1 }])));
    assert_eq!(path, "$.parameters[0].deltas[0].components");
    assert!(
        message.contains("expected one of the fields component, factor, kind, mass"),
        "{message}"
    );
    // Unknown delta kind, missing and unknown fields.
    let (path, message) = parse_error(payload(json!([{ "kind": "move_mas" }])));
    assert_eq!(path, "$.parameters[0].deltas[0].kind");
    assert!(
        message.contains("expected one of \"wing_stiffness\", \"translate\"")
            && message.contains("\"move_mass\"")
            && message.contains("found \"move_mas\" (a string) [unknown_variant]"),
        "{message}"
    );
    let (path, message) = parse_error(payload(json!([{ "kind": "move_mass",
        "component": "fuselage", "offset": [0, 0, 0] }])));
    assert_eq!(path, "$.parameters[0].deltas[0].mass");
    assert!(message.contains("[missing_field]"), "{message}");
    let (path, message) = parse_error(payload(json!([{ "kind": "scale_mass",
        "component": "fuselage", "factor": 1, "offset": [0, 0, 0] }])));
    assert_eq!(path, "$.parameters[0].deltas[0].offset");
    assert!(message.contains("[unknown_field]"), "{message}");
    let mut no_unit = payload(mv(json!([x(), 0, 0])));
    no_unit.as_object_mut().unwrap().remove("unit");
    let (path, message) = parse_error(no_unit);
    assert_eq!(path, "$.parameters[0].unit");
    assert!(message.contains("[missing_field]"), "{message}");
    let mut both = payload(mv(json!([x(), 0, 0])));
    both["parameter"] = json!("engine_mass");
    let (path, message) = parse_error(both);
    assert_eq!(path, "$.parameters[0]");
    assert!(
        message.contains("`parameter` (a preset) together with")
            && message.ends_with("[mixed_parameter_forms]"),
        "{message}"
    );
    let mut typo = payload(mv(json!([x(), 0, 0])));
    typo["nmae"] = json!("x");
    let (path, message) = parse_error(typo);
    assert_eq!(path, "$.parameters[0].nmae");
    assert!(
        message.contains("expected one of the fields") && message.contains("deltas"),
        "{message}"
    );

    // Names the model does not have: the field's path and the names it has.
    let model = gbj(1);
    let unknown = json!([{ "kind": "translate", "components": ["fuselage", "aile"],
                           "offset": [x(), 0, 0] }]);
    let e = plan_error(payload(unknown), &model);
    assert_eq!(e.path(), "$.parameters[0].deltas[0].components[1]");
    let text = e.to_string();
    assert!(
        text.contains("\"aile\"") && text.contains("wing_right, wing_left"),
        "{text}"
    );
    let wrong_mass = json!([{ "kind": "move_mass", "component": "fuselage", "mass": "payload",
                              "offset": [x(), 0, 0] }]);
    let e = plan_error(payload(wrong_mass), &model);
    assert_eq!(e.path(), "$.parameters[0].deltas[0].mass");
    assert!(e.to_string().contains("m_x00, m_x02"), "{e}");
    let preset = json!({ "parameter": "engine_mass", "baseline": 0.0, "lower": -0.01,
                         "upper": 0.01, "step": 0.01, "scheme": "central" });
    let e = plan_error(preset, &renamed(&model));
    assert_eq!(e.path(), "$.parameters[0].parameter");
    assert!(e.to_string().contains("generic parameter"), "{e}");
    // A value that the delta refuses: the delta's path and the value.
    let zero = json!([{ "kind": "scale_mass", "component": "fuselage", "factor": x() }]);
    let e = plan_error(payload(zero), &model);
    assert!(matches!(e, StudyError::Delta { .. }), "{e}");
    assert_eq!(e.path(), "$.parameters[0].deltas[0].factor");
    // A name that cannot name files and axes, no deltas.
    let mut bad_name = payload(mv(json!([x(), 0, 0])));
    bad_name["name"] = json!("../payload");
    assert_eq!(plan_error(bad_name, &model).path(), "$.parameters[0].name");
    assert_eq!(
        plan_error(payload(json!([])), &model).path(),
        "$.parameters[0].deltas"
    );
    // Deltas that change the model at the baseline value are reported.
    let shifted = json!([{ "kind": "move_mass", "component": "fuselage", "mass": "m_x12",
                           "offset": [{ "a": 0.2, "b": 1 }, 0, 0] }]);
    let study = parse_entry(payload(shifted)).unwrap();
    assert_eq!(
        plan(&study, &model).unwrap().parameters[0].warnings.len(),
        1
    );
}

#[test]
fn generic_definitions_round_trip_and_have_a_readable_schema() {
    let study = small_study(generic_presets());
    let back = StudyDefinition::from_json(&serde_json::to_string(&study).unwrap()).unwrap();
    assert_eq!(back, study);
    let text = serde_json::to_string(&study).unwrap();
    assert!(
        text.contains(r#""offset":[{"a":0.0,"b":1.0},0.0,0.0]"#),
        "{text}"
    );
    let schema = StudyDefinition::json_schema();
    let defs = &schema["$defs"];
    let range = &defs["ParameterRange"]["oneOf"];
    assert_eq!(range.as_array().map(Vec::len), Some(2), "{schema:#}");
    let names = [
        "PresetRange",
        "GenericRange",
        "Linear",
        "DesignDelta_Linear",
    ];
    assert!(names.iter().all(|d| defs.get(d).is_some()), "{defs:#}");
    let generic = &defs["GenericRange"];
    assert_eq!(generic["additionalProperties"], json!(false), "{generic:#}");
    for field in ["name", "unit", "deltas", "baseline", "scheme"] {
        assert!(
            generic["required"]
                .as_array()
                .unwrap()
                .contains(&json!(field)),
            "{field}: {generic:#}"
        );
    }
}

#[test]
fn vfa_paper_study_parses_and_plans() {
    let study = StudyDefinition::from_json(include_str!("../examples/vfa-paper-study.json"))
        .unwrap_or_else(|e| panic!("{}: {e}", e.path()));
    assert_eq!(study.gusts.len(), 2);
    assert_eq!(
        (study.flight.airspeed, study.options.duration),
        (10.0, 10.0)
    );
    let p = plan(&study, &vfa(4)).unwrap_or_else(|e| panic!("{}: {e}", e.path()));
    let names: Vec<&str> = p.parameters.iter().map(|q| q.parameter.as_str()).collect();
    assert_eq!(
        names,
        [
            "wing_stiffness",
            "tail_position",
            "payload_mass",
            "payload_position"
        ]
    );
    // Î₁₁ from 1 down to 0.325 (10 points; below it the nonlinear gust run does not converge
    // at the gust's peak yet), the three others 11 points.
    let grids: Vec<usize> = p.parameters.iter().map(|q| q.grid.len()).collect();
    assert_eq!(grids, [10, 11, 11, 11]);
    assert_eq!(p.requested_design_points, 43);
    // The VFA's beams have no thin-walled box: at Î₁₁ = 1 the stiffness preset records the
    // fitted boxes, a model of its own with the baseline's numbers (and no warning).
    assert_eq!(p.design_points.len(), 1 + 9 + 3 * 10 + 1);
    assert_eq!(p.analyses.len(), 41 * 2 * 2);
    assert!(p.parameters.iter().all(|q| q.warnings.is_empty()));
    let position = &p.parameters[3];
    let forward = &p.models[position.design_points[10]];
    let m = forward.components[0]
        .masses
        .iter()
        .find(|m| m.id == "m_root")
        .unwrap();
    assert_eq!((m.node.as_str(), m.mass), ("n000", 50.0));
    assert!((m.offset[0] - 0.127).abs() < 1e-15);
}
