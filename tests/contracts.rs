//! The input contracts (issue 16, deliverable 3): the JSON Schemas `flexloads schema
//! analysis|study|stick-model` prints are the committed `api/*.schema.json`; every example
//! document validates against the schema its `schema` field names; every field has a
//! description and every number its unit; and every bound a schema states (minimum,
//! exclusiveMinimum, maximum, minItems, minLength, maxLength) is the validator's: a value just
//! outside it is rejected by both at that JSON path, the value on it (or just inside) by
//! neither.

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

use flexloads::analysis::ModelSource;
use flexloads::jobs::{SubmissionError, read_analysis, read_study, validate_inline};
use flexloads::model::{Step, StickModel, ValidationIssue, path_text, read_document, schema_at};
use serde_json::{Value, json};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The three formats: name of `flexloads schema`, `schema` field of a document.
const FORMATS: [(&str, &str); 3] = [
    ("analysis", "flexloads/analysis/1"),
    ("study", "flexloads/study/1"),
    ("stick-model", "flexloads/stick-model/1"),
];

fn committed(format: &str) -> Value {
    let text = std::fs::read_to_string(format!("{ROOT}/api/{format}.schema.json")).expect("file");
    serde_json::from_str(&text).expect("schema JSON")
}

fn printed(format: &str) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_flexloads"))
        .args(["schema", format])
        .output()
        .expect("runs flexloads");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

#[test]
fn printed_schemas_are_the_committed_files() {
    for (format, _) in FORMATS {
        let file = std::fs::read_to_string(format!("{ROOT}/api/{format}.schema.json"))
            .expect("committed schema");
        assert!(
            printed(format) == file,
            "api/{format}.schema.json differs from the types; regenerate: \
             cargo run -- schema {format} > api/{format}.schema.json"
        );
    }
}

/// The contract refers to the committed files, which the server also serves beside it.
#[test]
fn the_openapi_document_refers_to_the_schemas() {
    let text = std::fs::read_to_string(format!("{ROOT}/api/openapi.yaml")).expect("openapi");
    let doc: Value = serde_norway::from_str(&text).expect("YAML");
    let schemas = &doc["components"]["schemas"];
    for (name, file) in [
        ("AnalysisRequest", "analysis.schema.json"),
        ("StudyDefinition", "study.schema.json"),
        ("StickModelDocument", "stick-model.schema.json"),
    ] {
        assert_eq!(schemas[name]["$ref"], file, "{name}");
        assert!(
            doc["paths"][format!("/v1/{file}")]["get"].is_object(),
            "{file} served"
        );
    }
    let servers = doc["servers"].as_array().expect("servers");
    assert!(
        servers.iter().all(|s| {
            let url = s["url"].as_str().unwrap_or("");
            url.starts_with('/') || url.contains("{port}")
        }),
        "no server hard-wired to one port: {servers:?}"
    );
}

fn example_documents() -> Vec<(String, Value)> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(format!("{ROOT}/examples")).expect("examples") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "json") {
            let text = std::fs::read_to_string(&path).expect("read");
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            out.push((name, serde_json::from_str(&text).expect("example JSON")));
        }
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

/// The import mapping of `flexloads import nastran` is not one of the three formats.
const NOT_A_FORMAT: [&str; 1] = ["dc3-components.json"];

#[test]
fn every_example_validates_against_its_printed_schema() {
    let mut seen = BTreeSet::new();
    for (name, doc) in example_documents() {
        let Some((format, _)) = FORMATS.iter().find(|(_, id)| doc["schema"] == *id) else {
            assert!(
                NOT_A_FORMAT.contains(&name.as_str()),
                "{name}: no known `schema`"
            );
            continue;
        };
        let schema: Value = serde_json::from_str(&printed(format)).expect("schema JSON");
        let validator = jsonschema::validator_for(&schema).expect("schema compiles");
        let errors: Vec<String> = validator
            .iter_errors(&doc)
            .map(|e| format!("{e} at {}", e.instance_path))
            .take(5)
            .collect();
        assert!(errors.is_empty(), "{name} against {format}: {errors:?}");
        let issues = issues_of(format, &doc);
        assert!(issues.is_empty(), "{name}: {issues:?}");
        seen.insert(*format);
    }
    assert_eq!(seen.len(), 3, "an example of every format: {seen:?}");
}

/// Every property of every object has a description; every number states its unit in
/// brackets (`[-]` for a ratio) or is in the unit of its study parameter.
#[test]
fn every_field_is_described_and_every_number_has_a_unit() {
    fn walk(v: &Value, at: &str, missing: &mut Vec<String>) {
        match v {
            Value::Object(o) => {
                if let Some(Value::Object(props)) = o.get("properties") {
                    for (name, p) in props {
                        if p.get("const").is_some() {
                            continue; // the tag of an enum variant, described by the variant
                        }
                        let d = p.get("description").and_then(Value::as_str).unwrap_or("");
                        if d.trim().is_empty() {
                            missing.push(format!("{at}.{name}: no description"));
                        }
                        let number = p.get("type").is_some_and(|t| {
                            t == "number"
                                || t.as_array().is_some_and(|a| a.contains(&json!("number")))
                        });
                        let array_of_numbers =
                            p.get("items").and_then(|i| i.get("type")) == Some(&json!("number"));
                        if (number || array_of_numbers) && !(d.contains('[') || d.contains("unit"))
                        {
                            missing.push(format!("{at}.{name}: no unit in {d:?}"));
                        }
                    }
                }
                for (k, child) in o {
                    walk(child, &format!("{at}/{k}"), missing);
                }
            }
            Value::Array(a) => {
                for (i, child) in a.iter().enumerate() {
                    walk(child, &format!("{at}/{i}"), missing);
                }
            }
            _ => {}
        }
    }
    for (format, _) in FORMATS {
        let schema = committed(format);
        let mut missing = Vec::new();
        walk(&schema, format, &mut missing);
        assert!(missing.is_empty(), "{}", missing.join("\n"));
    }
}

/// Every issue the crate reports for `doc` of `format`, as the CLI and the API find them:
/// reading and the checks that need no model, then an inline model's validation.
fn issues_of(format: &str, doc: &Value) -> Vec<ValidationIssue> {
    let bytes = serde_json::to_vec(doc).expect("JSON");
    let inline = |source: &ModelSource| match source {
        ModelSource::Inline(m) => validate_inline(m.as_ref().clone()).err(),
        ModelSource::Path(_) => None,
    };
    let error: Option<SubmissionError> = match format {
        "analysis" => read_analysis(&bytes).map_or_else(Some, |r| inline(&r.model)),
        "study" => read_study(&bytes).map_or_else(Some, |s| inline(&s.model)),
        _ => {
            return match read_document::<StickModel>(&bytes) {
                Err(issue) => vec![issue],
                Ok(m) => m.validate().err().map(|e| e.issues()).unwrap_or_default(),
            };
        }
    };
    error.map(|e| e.issues()).unwrap_or_default()
}

const BOUNDS: [&str; 8] = [
    "minimum",
    "exclusiveMinimum",
    "maximum",
    "exclusiveMaximum",
    "minItems",
    "maxItems",
    "minLength",
    "maxLength",
];

/// Every field's subschema (a value of `properties`) that states a bound: its address and
/// where it is in the schema.
fn bounded_subschemas(v: &Value, at: &str, out: &mut BTreeMap<usize, String>) {
    match v {
        Value::Object(o) => {
            if let Some(Value::Object(props)) = o.get("properties") {
                for (name, p) in props {
                    if BOUNDS.iter().any(|b| p.get(*b).is_some()) {
                        out.insert(p as *const Value as usize, format!("{at}.{name}"));
                    }
                }
            }
            for (k, c) in o {
                bounded_subschemas(c, &format!("{at}/{k}"), out);
            }
        }
        Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                bounded_subschemas(c, &format!("{at}/{i}"), out);
            }
        }
        _ => {}
    }
}

/// Every place of `doc` whose schema states a bound, the first one per subschema not in
/// `seen`.
fn bounded_places<'a>(
    root: &'a Value,
    doc: &Value,
    here: &Value,
    steps: &mut Vec<Step>,
    seen: &mut BTreeSet<usize>,
    out: &mut Vec<(Vec<Step>, &'a Value)>,
) {
    if let Some(s) = schema_at(root, doc, steps)
        && BOUNDS.iter().any(|b| s.get(*b).is_some())
        && seen.insert(s as *const Value as usize)
    {
        out.push((steps.clone(), s));
    }
    match here {
        Value::Object(o) => {
            for (k, v) in o {
                steps.push(Step::Key(k.clone()));
                bounded_places(root, doc, v, steps, seen, out);
                steps.pop();
            }
        }
        Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                steps.push(Step::Index(i));
                bounded_places(root, doc, v, steps, seen, out);
                steps.pop();
            }
        }
        _ => {}
    }
}

fn pointer(steps: &[Step]) -> String {
    steps
        .iter()
        .map(|s| match s {
            Step::Key(k) => format!("/{k}"),
            Step::Index(i) => format!("/{i}"),
        })
        .collect()
}

/// Values just outside and on (or just inside) the schema's bounds at one place.
fn probes(s: &Value, current: &Value) -> Vec<(Value, Value, String)> {
    let mut out = Vec::new();
    let num = |k: &str| s.get(k).and_then(Value::as_f64);
    let integer = s.get("type") == Some(&json!("integer"));
    let nudge = |x: f64| {
        if integer {
            1.0
        } else {
            1e-6 * x.abs().max(1.0)
        }
    };
    let v = |x: f64| if integer { json!(x as i64) } else { json!(x) };
    if let Some(a) = num("exclusiveMinimum") {
        out.push((v(a), v(a + nudge(a)), format!("> {a}")));
    }
    if let Some(m) = num("minimum") {
        out.push((v(m - nudge(m)), v(m), format!("≥ {m}")));
    }
    if let Some(m) = num("maximum") {
        out.push((v(m + nudge(m)), v(m), format!("≤ {m}")));
    }
    if let Some(m) = num("exclusiveMaximum") {
        out.push((v(m), v(m - nudge(m)), format!("< {m}")));
    }
    if let (Some(n), Some(a)) = (
        s.get("minItems").and_then(Value::as_u64),
        current.as_array(),
    ) {
        let n = n as usize;
        assert!(a.len() >= n, "an example below minItems");
        let take = |k: usize| Value::Array(a.iter().take(k).cloned().collect());
        out.push((take(n - 1), take(n), format!("minItems {n}")));
    }
    if let (Some(n), Some(a)) = (
        s.get("maxItems").and_then(Value::as_u64),
        current.as_array(),
    ) {
        let n = n as usize;
        let mut long: Vec<Value> = a.iter().take(n).cloned().collect();
        long.push(a.last().cloned().unwrap_or(Value::Null));
        while long.len() <= n {
            long.push(long[0].clone());
        }
        let fits = Value::Array(a.iter().take(n).cloned().collect());
        out.push((Value::Array(long), fits, format!("maxItems {n}")));
    }
    if let Some(n) = s.get("minLength").and_then(Value::as_u64) {
        let n = n as usize;
        out.push((
            json!("a".repeat(n - 1)),
            json!("a".repeat(n)),
            format!("minLength {n}"),
        ));
    }
    if let Some(n) = s.get("maxLength").and_then(Value::as_u64) {
        let n = n as usize;
        out.push((
            json!("a".repeat(n + 1)),
            json!("a".repeat(n)),
            format!("maxLength {n}"),
        ));
    }
    out
}

fn set(doc: &mut Value, steps: &[Step], v: Value) {
    *doc.pointer_mut(&pointer(steps)).expect("place exists") = v;
}

fn examples_of(format: &str) -> Vec<Value> {
    example_documents()
        .into_iter()
        .filter(|(_, d)| {
            FORMATS
                .iter()
                .any(|(f, id)| *f == format && d["schema"] == *id)
        })
        .map(|(_, d)| d)
        .collect()
}

/// Documents with every bounded field present: the examples, a study with a CS-25 sweep, and
/// an analysis and a study with each example model inline.
fn documents(format: &str) -> Vec<Value> {
    let mut out = examples_of(format);
    if format == "stick-model" {
        return out;
    }
    let first = out.first().expect("an example").clone();
    if format == "study" {
        let mut more = first.clone();
        more["cs25_sweep"] = json!({ "gradients": 3, "altitude": 0.0, "alleviation_factor": 1.0 });
        more["monitor"] = json!([
            { "station": "wing_root_right", "quantity": "torsion" },
            { "tip": "wing_right_tip", "quantity": "tip_deflection" }
        ]);
        more["trim"] = json!({ "pitch_control": "htp_incidence" });
        let x = json!({ "a": 0, "b": 1 });
        more["parameters"]
            .as_array_mut()
            .expect("parameters")
            .push(json!({
                "name": "tail_and_engines", "unit": "m", "baseline": 0.0, "lower": -0.1,
                "upper": 0.1, "step": 0.1, "scheme": "central",
                "deltas": [
                    { "kind": "translate", "components": ["vtp"], "offset": [x, 0, 0] },
                    { "kind": "translate_symmetric", "components": ["engine_right", "engine_left"],
                      "offset": [0, x, 0] },
                    { "kind": "scale_section", "components": ["wing_right"], "property": "ei1",
                      "factor": 1.1, "span_range": [0.0, 0.5] }
                ]
            }));
        out.push(more);
    }
    // The flight by ISA altitude and each of its airspeeds (issue 18).
    for (field, value) in [
        ("eas", 120.0),
        ("tas", 150.0),
        ("cas", 130.0),
        ("mach", 0.5),
    ] {
        let mut altitude = first.clone();
        altitude["flight"] = json!({ "altitude": 3000.0, field: value, "load_factor": 1.0 });
        out.push(altitude);
    }
    for model in examples_of("stick-model") {
        let mut inline = first.clone();
        inline["model"] = model;
        out.push(inline);
    }
    out
}

#[test]
fn another_schema_identifier_is_refused_at_its_path() {
    for (format, id) in FORMATS {
        let mut doc = examples_of(format).remove(0);
        doc["schema"] = json!(format!("{id}x"));
        let issues = issues_of(format, &doc);
        assert!(
            issues
                .iter()
                .any(|i| i.path == "$.schema" && i.code == "unknown_schema"),
            "{format}: {issues:?}"
        );
    }
}

#[test]
fn schema_bounds_are_the_validators() {
    let mut report = Vec::new();
    for (format, _) in FORMATS {
        let schema = committed(format);
        let validator = jsonschema::validator_for(&schema).expect("schema compiles");
        let mut all = BTreeMap::new();
        bounded_subschemas(&schema, format, &mut all);
        let mut exercised = BTreeSet::new();
        for doc in documents(format) {
            assert!(
                validator.is_valid(&doc),
                "{format}: a base document is invalid"
            );
            let mut places = Vec::new();
            bounded_places(
                &schema,
                &doc,
                &doc,
                &mut Vec::new(),
                &mut exercised,
                &mut places,
            );
            for (steps, s) in places {
                let path = path_text(&steps);
                let current = doc.pointer(&pointer(&steps)).expect("place").clone();
                for (bad, good, bound) in probes(s, &current) {
                    let mut d = doc.clone();
                    set(&mut d, &steps, bad.clone());
                    let at_path = |issues: &[ValidationIssue]| -> BTreeSet<&'static str> {
                        issues
                            .iter()
                            .filter(|i| i.path == path)
                            .map(|i| i.code)
                            .collect()
                    };
                    let bad_issues = issues_of(format, &d);
                    let bad_codes = at_path(&bad_issues);
                    // The document is valid but for this one value, so the whole verdict is
                    // the verdict on it (errors inside `anyOf` are reported at its root).
                    let schema_rejects = !validator.is_valid(&d);
                    set(&mut d, &steps, good.clone());
                    let good_issues = issues_of(format, &d);
                    let good_codes = at_path(&good_issues);
                    let schema_accepts = validator.is_valid(&d);
                    let line = format!(
                        "{format} {path} ({bound}): {bad} → {bad_codes:?}, {good} → {good_codes:?}"
                    );
                    assert!(schema_rejects && schema_accepts, "schema: {line}");
                    assert!(
                        !bad_codes.is_empty(),
                        "validator accepts what the schema refuses: {line}"
                    );
                    assert!(
                        bad_codes.is_disjoint(&good_codes),
                        "validator refuses what the schema accepts: {line}"
                    );
                    report.push(line);
                }
            }
        }
        let unexercised: Vec<&String> = all
            .iter()
            .filter(|(a, _)| !exercised.contains(a))
            .map(|(_, at)| at)
            .collect();
        assert!(
            unexercised.is_empty(),
            "bounded fields in no document: {unexercised:?}"
        );
    }
    println!("{}", report.join("\n"));
    assert!(report.len() >= 30, "{} bounds checked", report.len());
}
