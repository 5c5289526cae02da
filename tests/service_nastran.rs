//! Nastran bulk data at `POST /v1/models` against the real server: the DC-3 deck of
//! `examples/dc3/` sent as files (INCLUDEs resolved among them) is the same model as
//! `examples/dc3.json` (same canonical content, so the same stored model), mass case M3 adds its
//! payload, and every bad deck is a 422 naming file, line and card with the JSON path of the
//! file; nothing is read from the server's disk.

mod service_support;

use std::collections::BTreeMap;
use std::path::Path;

use serde_json::{Value, json};
use service_support::{Api, ROOT, example, fresh_sqlite, serve};

/// Every file of `examples/dc3/` by its path below that folder.
fn dc3_files() -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let root = Path::new(ROOT).join("examples/dc3");
    for dir in ["fem", "aero"] {
        let mut stack = vec![root.join(dir)];
        while let Some(d) = stack.pop() {
            for entry in std::fs::read_dir(&d).expect("folder") {
                let p = entry.expect("entry").path();
                if p.is_dir() {
                    stack.push(p);
                } else {
                    let name = p.strip_prefix(&root).expect("below").display().to_string();
                    out.insert(name, std::fs::read_to_string(&p).expect("text file"));
                }
            }
        }
    }
    out
}

/// The upload of the DC-3 as `examples/dc3.json`'s description imports it.
fn dc3_upload() -> Value {
    let files = dc3_files();
    let aero: Vec<&String> = files.keys().filter(|k| k.starts_with("aero/")).collect();
    let mut extra = vec![json!("fem/export_monitoring-stations.csv")];
    extra.extend(aero.iter().map(|k| json!(k)));
    json!({
        "format": "nastran",
        "files": files,
        "main": "fem/structure_only.bdf",
        "extra": extra,
        "components": example("dc3-components.json"),
    })
}

fn error_of(v: &Value) -> (&str, &str, &str) {
    (
        v["error"]["code"].as_str().unwrap_or("<no code>"),
        v["error"]["path"].as_str().unwrap_or("<no path>"),
        v["error"]["message"].as_str().unwrap_or("<no message>"),
    )
}

#[test]
fn nastran_bulk_data_uploads_as_a_stick_model() {
    let (_server, url) = serve(&fresh_sqlite(), &["--workers", "0"]);
    let api = Api::new(&url, None);

    let (status, from_json) = api.post("/v1/models", &example("dc3.json"));
    assert_eq!(status, 201, "{from_json}");
    let (status, from_deck) = api.post("/v1/models", &dc3_upload());
    assert_eq!(status, 200, "the same canonical model: {from_deck}");
    assert_eq!(from_deck["id"], from_json["id"]);
    assert_eq!(from_deck["content_hash"], from_json["content_hash"]);
    let warnings = from_deck["import_warnings"]
        .as_array()
        .expect("import warnings");
    assert!(
        warnings
            .iter()
            .any(|w| w.as_str().unwrap_or("").contains("CONM2 5411001")),
        "{warnings:?}"
    );

    // Mass case M3: the payload deck of CONM2 cards.
    let mut m3 = dc3_upload();
    m3["mass"] = json!(["fem/mass_case_M3_payload.bdf"]);
    m3["name"] = json!("DC-3 M3");
    let (status, model) = api.post("/v1/models", &m3);
    assert_eq!(status, 201, "{model}");
    let mass = model["summary"]["mass"].as_f64().expect("mass");
    assert!((mass - 11883.983).abs() < 5e-4, "{mass}");

    // Element-count refinement and validation without storing.
    let mut split = dc3_upload();
    split["split"] = json!(2);
    let (status, v) = api.post("/v1/models/validate", &split);
    assert_eq!(status, 200, "{v}");
    assert_eq!(v["summary"]["counts"]["elements"], 164);
    assert_eq!(api.ok("/v1/models")["total"], 2);
    api.check_conformance();
}

#[test]
fn bad_decks_answer_422_with_file_line_and_card() {
    let (_server, url) = serve(&fresh_sqlite(), &["--workers", "0"]);
    let api = Api::new(&url, None);
    let refused = |upload: &Value| -> (String, String, String) {
        let (status, v) = api.post("/v1/models", upload);
        assert_eq!(status, 422, "{v}");
        let (c, p, m) = error_of(&v);
        (c.to_string(), p.to_string(), m.to_string())
    };

    // A GRID whose coordinate is no number, in an included file.
    let mut u = dc3_upload();
    let fus = u["files"]["fem/export_FUS.csv"]
        .as_str()
        .expect("file")
        .to_string();
    let line = fus
        .lines()
        .position(|l| l.starts_with("GRID"))
        .expect("a GRID");
    let mut lines: Vec<String> = fus.lines().map(str::to_string).collect();
    lines[line].replace_range(24..32, "  x.y.z ");
    u["files"]["fem/export_FUS.csv"] = json!(lines.join("\n"));
    let (code, path, message) = refused(&u);
    assert_eq!(code, "invalid_nastran");
    assert_eq!(path, "$.files.fem/export_FUS.csv");
    assert!(
        message.contains(&format!("fem/export_FUS.csv:{}", line + 1)) && message.contains("GRID"),
        "{message}"
    );

    // An INCLUDE of a file not sent — also an absolute path: never read from the server's disk.
    for (name, include) in [
        ("missing", "include 'nowhere.bdf'"),
        (
            "absolute",
            &format!("include '{ROOT}/examples/dc3/fem/export_FUS.csv'"),
        ),
    ] {
        let mut u = dc3_upload();
        let main = u["files"]["fem/structure_only.bdf"]
            .as_str()
            .unwrap()
            .to_string();
        u["files"]["fem/structure_only.bdf"] = json!(format!("{include}\n{main}"));
        let (code, path, message) = refused(&u);
        assert_eq!(code, "invalid_nastran", "{name}");
        assert_eq!(path, "$.files.fem/structure_only.bdf", "{name}");
        assert!(
            message.contains("fem/structure_only.bdf:1: INCLUDE")
                && message.contains("no file of this name among the files given"),
            "{name}: {message}"
        );
    }

    // A main deck, an extra deck or a mass deck that is not among the files.
    let mut u = dc3_upload();
    u["main"] = json!("fem/none.bdf");
    assert_eq!(refused(&u).1, "$.main");
    let mut u = dc3_upload();
    u["mass"] = json!(["fem/export_FUS.csv"]);
    let (code, path, message) = refused(&u);
    assert_eq!(
        (code.as_str(), path.as_str()),
        ("invalid_nastran", "$.files.fem/export_FUS.csv")
    );
    assert!(message.contains("CONM2 cards only"), "{message}");

    // The mapping's errors carry their path inside the request.
    let mut u = dc3_upload();
    u["components"]["components"][1]["grids"] = json!([[1, 2]]);
    let (code, path, _) = refused(&u);
    assert_eq!(code, "invalid_nastran");
    assert_eq!(path, "$.components.components[1].grids[0]");
    let mut u = dc3_upload();
    u["components"]["components"][0]["kind"] = json!("zeppelin");
    let (code, path, _) = refused(&u);
    assert_eq!(
        (code.as_str(), path.as_str()),
        ("invalid_document", "$.components.components[0].kind")
    );

    // The upload and its mapping are read as the other documents are (issue 16): one issue
    // with the JSON path, what the schema expects and what the body has, in the project's words.
    let issue_of = |upload: &Value| -> (String, Value) {
        let (status, v) = api.post("/v1/models", upload);
        assert_eq!(status, 422, "{v}");
        let text = v.to_string();
        for serde_words in [
            "expected f64",
            "expected usize",
            "expected i64",
            "untagged enum",
            "unknown variant",
            "invalid type",
            "did not match any variant",
        ] {
            assert!(
                !text.contains(serde_words),
                "serde's wording {serde_words:?} in {text}"
            );
        }
        (
            v["error"]["code"].as_str().unwrap_or_default().to_string(),
            v["error"]["issues"][0].clone(),
        )
    };
    for (what, edit, path, issue) in [
        (
            "kind",
            json!({"components": {"components": [{"name": "w", "kind": "zeppelin"}]}}),
            "$.components.components[0].kind",
            "unknown_variant",
        ),
        (
            "grids",
            json!({"components": {"components": [{"name": "w", "kind": "wing", "grids": ["a"]}]}}),
            "$.components.components[0].grids[0]",
            "wrong_type",
        ),
        (
            "cg_offset",
            json!({"components": {"components": [], "sections": {"3": {"cg_offset": "aft"}}}}),
            "$.components.sections.3.cg_offset",
            "wrong_type",
        ),
        ("split", json!({"split": "two"}), "$.split", "wrong_type"),
        (
            "files",
            json!({"files": {"a.bdf": 7}}),
            "$.files.a.bdf",
            "wrong_type",
        ),
        (
            "format",
            json!({"format": "abaqus"}),
            "$.format",
            "unknown_variant",
        ),
    ] {
        let mut u = dc3_upload();
        for (k, v) in edit.as_object().expect("object") {
            u[k] = v.clone();
        }
        let (code, found) = issue_of(&u);
        assert_eq!(code, "invalid_document", "{what}: {found}");
        assert_eq!(found["path"], path, "{what}: {found}");
        assert_eq!(found["code"], issue, "{what}: {found}");
        assert!(
            !found["expected"].as_str().unwrap_or_default().is_empty(),
            "{what}: {found}"
        );
    }

    // An unknown field of the upload; a split out of range.
    let mut u = dc3_upload();
    u["colour"] = json!("red");
    assert_eq!(refused(&u).1, "$.colour");
    let mut u = dc3_upload();
    u["split"] = json!(1000);
    assert_eq!(refused(&u).1, "$.split");

    assert_eq!(api.ok("/v1/models")["total"], 0);
    api.check_conformance();
}
