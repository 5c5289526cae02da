//! Hostile input against the real server on PostgreSQL (issue 19 F, G, I): NUL and other
//! control characters in ids, query parameters and names; studies too large or repeating
//! their entries; bytes that are not UTF-8 in a path; content types near `application/json`;
//! unknown query parameters; offsets beyond i64; degenerate flight values. Each is a 4xx in the
//! contract's error shape naming what is wrong, nothing is stored (not even a canonical
//! document), and every response conforms to `api/openapi.yaml`.

mod service_support;

use serde_json::{Value, json};
use service_support::{Api, example, fresh_postgres, query_i64, serve};

fn error_of(v: &Value) -> (&str, Option<&str>) {
    (
        v["error"]["code"].as_str().unwrap_or("<no code>"),
        v["error"]["path"].as_str(),
    )
}

fn issue_paths(v: &Value) -> Vec<String> {
    v["error"]["issues"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|i| i["path"].as_str().map(str::to_string))
        .collect()
}

#[test]
fn postgres_refuses_hostile_input_with_paths_and_stores_nothing() {
    let database = fresh_postgres();
    let (_server, url) = serve(&database, &["--workers", "0"]);
    let api = Api::new(&url, None);
    let documents = || query_i64(&database, "SELECT COUNT(*) FROM model_documents")[0][0];

    // F: a NUL in a model's name is refused at validation, before the store sees it.
    let mut gbj = example("gbj.json");
    gbj["name"] = json!("GBJ\u{0}evil");
    let (s, v) = api.post("/v1/models", &gbj);
    assert_eq!(s, 422, "{v}");
    assert_eq!(error_of(&v), ("invalid_document", Some("$.name")));
    assert_eq!(v["error"]["issues"][0]["code"], "control_character");
    assert_eq!(documents(), 0, "a rejected upload stored its document");
    // … and in a node id, a component name or an object key.
    let mut gbj = example("gbj.json");
    gbj["components"][2]["nodes"][1]["id"] = json!("n\u{1b}[31m");
    let (s, v) = api.post("/v1/models/validate", &gbj);
    assert_eq!(s, 422, "{v}");
    assert_eq!(v["error"]["path"], "$.components[2].nodes[1].id");
    // A description may keep its line breaks.
    let mut gbj = example("gbj.json");
    gbj["description"] = json!("line one\nline two\ttabbed");
    let (s, v) = api.post("/v1/models/validate", &gbj);
    assert_eq!(s, 200, "{v}");
    // NUL in an id of the path and in query parameters: 400 naming them, never 503.
    for path in [
        "/v1/models/m_%00",
        "/v1/studies/s%00x",
        "/v1/analyses/a%00/histories?station=wing_root_right",
        "/v1/runs/1%00",
    ] {
        let (s, v) = api.get(path);
        assert_eq!(
            (s, error_of(&v)),
            (400, ("invalid_path", Some("id"))),
            "{path}: {v}"
        );
    }
    for (path, parameter) in [
        ("/v1/runs?status=done%00", "?status"),
        ("/v1/models?limit=1&offset=%000", "?offset"),
        ("/v1/runs/1/histories?station=wing%00root", "?station"),
    ] {
        let (s, v) = api.get(path);
        assert_eq!(s, 400, "{path}: {v}");
        assert_eq!(error_of(&v), ("invalid_query", Some(parameter)), "{path}");
    }

    // I: bytes that are not UTF-8 after percent-decoding: the JSON error shape, not text/plain.
    let (s, text) = api.raw("GET", "/v1/models/%FF", None);
    let v: Value = serde_json::from_str(&text).unwrap_or_else(|_| panic!("not JSON: {text}"));
    assert_eq!((s, error_of(&v).0), (400, "invalid_path"), "{v}");

    // I: the media type is parsed: case-insensitive, parameters allowed, no prefix match.
    let body = serde_json::to_vec(&example("gbj.json")).unwrap();
    for ct in ["APPLICATION/JSON", "application/json; charset=utf-8"] {
        let (s, t) = api.raw("POST", "/v1/models/validate", Some((ct, &body)));
        assert_eq!(s, 200, "{ct}: {t}");
    }
    for ct in ["application/jsonx", "application/json-seq", "text/plain"] {
        let (s, t) = api.raw("POST", "/v1/models/validate", Some((ct, &body)));
        assert_eq!(s, 415, "{ct}: {t}");
    }

    // I: unknown query parameters are refused by the ranking as by every listing.
    let (s, v) = api.get("/v1/aggregates/ranking?limit=5");
    assert_eq!((s, error_of(&v).0), (400, "invalid_query"), "{v}");
    assert_eq!(api.ok("/v1/aggregates/ranking")["items"], json!([]));
    // I: an offset beyond i64 is a 400 the contract now states (maximum 2^63 − 1).
    let (s, v) = api.get("/v1/models?offset=9223372036854775808");
    assert_eq!((s, error_of(&v).0), (400, "invalid_query"), "{v}");
    assert_eq!(
        api.ok("/v1/models?offset=9223372036854775807")["items"],
        json!([])
    );

    // A model to refer to.
    let (s, model) = api.post("/v1/models", &example("gbj.json"));
    assert_eq!(s, 201, "{model}");
    let model_id = model["id"].as_str().unwrap().to_string();
    let stored = documents();

    // I: degenerate flight values, each named.
    let mut request = example("gbj-paper-gust.json");
    request["model"] = json!(model_id);
    request["flight"]["airspeed"] = json!(5e-324);
    request["flight"]["load_factor"] = json!(-1e308);
    let (s, v) = api.post("/v1/analyses", &request);
    assert_eq!((s, error_of(&v).0), (422, "invalid_value"), "{v}");
    let paths = issue_paths(&v);
    assert!(
        paths.contains(&"$.flight.airspeed".to_string()),
        "{paths:?}"
    );
    assert!(
        paths.contains(&"$.flight.load_factor".to_string()),
        "{paths:?}"
    );

    // G: a study repeating one parameter 4000 times is refused at once, naming the repeats.
    let mut study = example("gbj-paper-study.json");
    study["model"] = json!(model_id);
    let first = study["parameters"][0].clone();
    study["parameters"] = Value::Array(vec![first; 4000]);
    study["allowable_error"] = json!(1e308);
    let start = std::time::Instant::now();
    let (s, v) = api.post("/v1/studies", &study);
    let took = start.elapsed();
    assert_eq!((s, error_of(&v).0), (422, "invalid_value"), "{v}");
    let paths = issue_paths(&v);
    assert!(paths.contains(&"$.parameters".to_string()), "{paths:?}");
    assert!(paths.contains(&"$.parameters[1]".to_string()), "{paths:?}");
    assert!(
        paths.contains(&"$.allowable_error".to_string()),
        "{paths:?}"
    );
    // Refused before any planning: was 59 s of CPU; a generous bound, not a benchmark.
    assert!(took.as_secs() < 10, "took {took:?}");
    // 10 000 identical gusts.
    let mut study = example("gbj-paper-study.json");
    study["model"] = json!(model_id);
    let gust = study["gusts"][0].clone();
    study["gusts"] = Value::Array(vec![gust; 10_000]);
    let (s, v) = api.post("/v1/studies", &study);
    assert_eq!((s, error_of(&v).0), (422, "invalid_value"), "{v}");
    let paths = issue_paths(&v);
    assert!(paths.contains(&"$.gusts".to_string()), "{paths:?}");
    assert!(paths.contains(&"$.gusts[1]".to_string()), "{paths:?}");
    assert_eq!(api.ok("/v1/studies")["total"], 0);
    assert_eq!(api.ok("/v1/runs")["total"], 0);
    assert_eq!(documents(), stored);

    // Every answer above (26 requests) is one the contract documents.
    let checked = api.check_conformance();
    assert_eq!(checked, 26, "responses checked");
}
