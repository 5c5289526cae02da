//! The web dashboard in a real browser (issue 17): `flexloads serve` on a loopback port with
//! keys required, Debian's headless Chromium driven through chromedriver. Enter a key, upload a
//! broken model and see its JSON path, upload the GBJ, submit a small study from a preset, watch
//! its progress to completion, run an analysis from the form, and check that the numbers on the
//! pages — the ranking, one figure's values, the model's mass, the station peaks, the
//! cross-study ranking — equal the API's. Screenshots of every page at 1280×800 (and one at a
//! phone width) go to `target/dashboard-screenshots/`.

mod dashboard_support;
mod service_support;

use std::path::PathBuf;
use std::time::Duration;

use dashboard_support::webdriver::Browser;
use serde_json::{Value, json};
use service_support::{Api, ROOT, create_key, example, fresh_sqlite, serve};

fn screenshots() -> PathBuf {
    let dir = PathBuf::from(ROOT).join("target/dashboard-screenshots");
    std::fs::create_dir_all(&dir).expect("screenshot folder");
    dir
}

fn number(v: &Value) -> f64 {
    match v {
        Value::String(s) => s.parse().unwrap_or_else(|_| panic!("not a number: {s:?}")),
        _ => v.as_f64().unwrap_or_else(|| panic!("not a number: {v}")),
    }
}

/// Opens `hash` and waits until the page's module has rendered it.
fn open(b: &Browser, url: &str, hash: &str) {
    // A hash-only navigation keeps the document: mark the old page so it is not taken as
    // ready (the same hash again is no navigation at all: the page stays as it is).
    let here = b.js(
        "if (location.hash === arguments[0]) return true; \
         const m = document.getElementById('page'); if (m) m.dataset.ready = 'stale'; return false",
        json!([hash]),
    );
    if here != json!(true) {
        b.goto(&format!("{url}/{hash}"));
    }
    b.wait_for(
        hash,
        "const m = document.getElementById('page'); return m && m.dataset.ready === 'true'",
        Duration::from_secs(20),
    );
}

/// The `data-value` numbers of the cells of `selector`, row by row.
fn table_values(b: &Browser, selector: &str) -> Vec<Vec<f64>> {
    let v = b.js(
        "return [...document.querySelectorAll(arguments[0] + ' tbody tr')].map(r => \
         [...r.querySelectorAll('td[data-value]')].map(td => td.dataset.value))",
        json!([selector]),
    );
    v.as_array()
        .expect("rows")
        .iter()
        .map(|r| r.as_array().expect("cells").iter().map(number).collect())
        .collect()
}

fn upload_models(b: &Browser, api: &Api, url: &str, shots: &std::path::Path) -> String {
    open(b, url, "#/models");
    // A broken model: a negative lumped mass, refused with its JSON path.
    let mut broken = example("gbj.json");
    broken["components"][0]["masses"][0]["mass"] = json!(-5.0);
    let dir = std::env::temp_dir().join(format!("flexloads-dashboard-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let broken_file = dir.join("broken.json");
    std::fs::write(&broken_file, broken.to_string()).expect("write broken model");
    b.type_into("#upload-file", &broken_file.display().to_string());
    b.click("#upload-send");
    let path = b.wait_for(
        "the validation error",
        "const p = document.querySelector('#upload-result .error code.path'); return p && p.textContent",
        Duration::from_secs(20),
    );
    assert_eq!(path, "$.components[0].masses[0].mass");
    let expected = b.js(
        "return document.querySelector('#upload-result .issues td:nth-child(3)').textContent",
        json!([]),
    );
    assert_eq!(expected, "a positive mass [kg]");
    b.screenshot(&shots.join("models-validation-error.png"));
    assert_eq!(api.ok("/v1/models")["total"], 0, "nothing stored");

    b.js(
        "document.getElementById('upload-file').value = ''",
        json!([]),
    );
    b.type_into("#upload-file", &format!("{ROOT}/examples/gbj.json"));
    b.click("#upload-send");
    b.wait_for(
        "the upload",
        "return document.getElementById('upload-ok')",
        Duration::from_secs(30),
    );
    let models = api.ok("/v1/models");
    assert_eq!(models["total"], 1);
    let id = models["items"][0]["id"].as_str().expect("id").to_string();

    open(b, url, &format!("#/models/{id}"));
    let model = api.ok(&format!("/v1/models/{id}"));
    let mass = b.js(
        "return document.querySelector('#model-facts [data-value]').dataset.value",
        json!([]),
    );
    assert_eq!(number(&mass), number(&model["summary"]["mass"]));
    let drawn = b.js(
        "return ['planform-top', 'planform-front'].map(i => document.querySelectorAll('#' + i + ' line').length)",
        json!([]),
    );
    assert!(
        drawn
            .as_array()
            .is_some_and(|a| a.iter().all(|n| number(n) > 50.0)),
        "{drawn}"
    );
    assert!(
        number(&b.js(
            "return document.querySelectorAll('#modes tbody tr').length",
            json!([])
        )) >= 5.0
    );
    b.screenshot(&shots.join("model.png"));
    id
}

fn run_study(b: &Browser, api: &Api, url: &str, model: &str, shots: &std::path::Path) -> String {
    open(b, url, "#/studies");
    b.js(
        "const s = document.getElementById('study-preset'); s.value = 'engine_small'; \
         s.dispatchEvent(new Event('change'))",
        json!([]),
    );
    let text = b.js(
        "return document.getElementById('study-json').value",
        json!([]),
    );
    let def: Value = serde_json::from_str(text.as_str().expect("definition")).expect("JSON");
    assert_eq!(def["model"], model);
    b.screenshot(&shots.join("studies.png"));
    b.click("#study-submit");
    let id = b.wait_for(
        "the study page",
        "const m = location.hash.match(/^#\\/studies\\/(s_\\w+)/); return m && m[1]",
        Duration::from_secs(20),
    );
    let id = id.as_str().expect("study id").to_string();
    b.wait_for(
        "progress counts",
        "const c = document.getElementById('study-counts'); return c && c.dataset.total",
        Duration::from_secs(20),
    );
    b.screenshot(&shots.join("study-progress.png"));
    b.wait_for(
        "the study to complete",
        "return document.getElementById('page').dataset.settled === 'true' && document.getElementById('verdicts')",
        Duration::from_secs(600),
    );
    let counts = b.js("const c = document.getElementById('study-counts'); return [c.dataset.done, c.dataset.total]", json!([]));
    let study = api.ok(&format!("/v1/studies/{id}"));
    assert_eq!(study["status"], "completed");
    assert_eq!(number(&counts[0]), number(&study["progress"]["done"]));
    assert_eq!(number(&counts[1]), number(&study["total_runs"]));

    // The ranking on the page is the API's: parameter order, largest error, peak change.
    let sens = api.ok(&format!("/v1/studies/{id}/sensitivities"));
    let order = b.js(
        "return [...document.querySelectorAll('#verdicts tbody tr')].map(r => r.dataset.parameter)",
        json!([]),
    );
    let api_order: Vec<Value> = sens["ranking"]
        .as_array()
        .expect("ranking")
        .iter()
        .map(|r| r["parameter"].clone())
        .collect();
    assert_eq!(order, Value::Array(api_order));
    for (row, r) in table_values(b, "#verdicts")
        .iter()
        .zip(sens["ranking"].as_array().expect("ranking"))
    {
        assert_eq!(
            row,
            &vec![number(&r["max_error"]), number(&r["peak_change"])]
        );
    }
    // One figure's values: the positive peaks against the parameter.
    let results = api.ok(&format!("/v1/studies/{id}/results"));
    let p = &results["results"]["parameters"][0];
    let rows = table_values(b, "#values-0-positive");
    let values = p["values"].as_array().expect("values");
    assert_eq!(rows.len(), values.len());
    for (k, row) in rows.iter().enumerate() {
        let side = &p["positive"];
        let expected = vec![
            number(&values[k]),
            number(&side["linear"][k]),
            number(&side["nonlinear"][k]),
            number(&side["increment"][k]),
            number(&side["check"]["prediction"][k]),
        ];
        assert_eq!(row, &expected, "design value {k}");
    }
    let figures = b.js("return ['fig-ranking', 'fig-peaks-0-positive', 'fig-delta-0-negative'].map(i => !!document.getElementById(i))", json!([]));
    assert_eq!(figures, json!([true, true, true]));
    b.screenshot(&shots.join("study-results.png"));
    b.js(
        "document.getElementById('parameter-0').scrollIntoView()",
        json!([]),
    );
    b.screenshot(&shots.join("study-figures.png"));
    id
}

fn run_analysis(b: &Browser, api: &Api, url: &str, shots: &std::path::Path) {
    open(b, url, "#/analyses");
    b.click("#analysis-form button[type=submit]");
    b.wait_for(
        "the analysis to finish",
        "const s = document.getElementById('analysis-status'); return s && s.textContent === 'done' && document.getElementById('fig-delta')",
        Duration::from_secs(300),
    );
    let id = b.js("return location.hash.split('/')[2]", json!([]));
    let a = api.ok(&format!(
        "/v1/analyses/{}",
        id.as_str().expect("analysis id")
    ));
    assert_eq!(a["request"]["gust"]["u_ds"], 24.05);
    assert_eq!(a["request"]["options"]["step"], 0.0025);
    let first = b.js("return [...document.querySelectorAll('#station-peaks tbody tr:first-child td')].map(t => t.textContent)", json!([]));
    let run = &a["runs"][0];
    let station = &run["result"]["stations"][0];
    assert_eq!(first[0], station["station"]);
    assert_eq!(first[1], run["kinematics"]);
    let shown_max = number(&first[3]);
    let api_max = number(&station["max"]) / 1000.0;
    assert!(
        (shown_max - api_max).abs() <= 1e-4 * api_max.abs(),
        "{shown_max} kN·m shown, {api_max} stored"
    );
    b.screenshot(&shots.join("analysis.png"));
}

#[test]
fn dashboard_in_headless_chromium() {
    let database = fresh_sqlite();
    let key = create_key(&database, "dashboard", None);
    let (_server, url) = serve(&database, &["--workers", "2", "--require-keys"]);
    let api = Api::new(&url, Some(&key));
    let shots = screenshots();
    let b = Browser::start(1280, 800);
    // The screenshots are of the viewport: make it 1280×800 (the window adds its frame).
    let frame = b.js(
        "return [window.outerWidth - window.innerWidth, window.outerHeight - window.innerHeight]",
        json!([]),
    );
    let extra = |i: usize| frame[i].as_u64().unwrap_or(0) as u32;
    b.set_size(1280 + extra(0), 800 + extra(1));

    // Without a key the pages say so; with it the tenant's (empty) lists show.
    open(&b, &url, "#/models");
    let text = b.js(
        "return document.getElementById('page').innerText",
        json!([]),
    );
    assert!(
        text.as_str().is_some_and(|t| t.contains("API key")),
        "{text}"
    );
    b.screenshot(&shots.join("no-key.png"));
    b.type_into("#key-input", &key);
    b.click("#key-use");
    b.wait_for(
        "the models table",
        "return document.getElementById('models-table')",
        Duration::from_secs(20),
    );
    assert_eq!(
        b.js("return sessionStorage.getItem('flexloads.key')", json!([])),
        json!(key)
    );

    let model = upload_models(&b, &api, &url, &shots);
    let study = run_study(&b, &api, &url, &model, &shots);
    run_analysis(&b, &api, &url, &shots);

    open(&b, &url, "#/runs");
    let done = b.js(
        "return document.getElementById('count-done').textContent",
        json!([]),
    );
    assert_eq!(
        number(&done),
        number(&api.ok("/v1/runs?status=done&limit=1")["total"])
    );
    b.screenshot(&shots.join("runs.png"));

    open(&b, &url, "#/ranking");
    let agg = api.ok("/v1/aggregates/ranking");
    for (row, r) in table_values(&b, "#cross-ranking")
        .iter()
        .zip(agg["items"].as_array().expect("items"))
    {
        assert_eq!(
            row,
            &vec![number(&r["max_error"]), number(&r["mean_max_error"])]
        );
    }
    b.screenshot(&shots.join("ranking.png"));

    // A phone's width: the study page reflows without a horizontal scroll of the page.
    b.set_size(390, 844);
    open(&b, &url, &format!("#/studies/{study}"));
    b.wait_for(
        "the verdicts",
        "return document.getElementById('verdicts')",
        Duration::from_secs(20),
    );
    let overflow = b.js(
        "return document.documentElement.scrollWidth - window.innerWidth",
        json!([]),
    );
    assert!(
        number(&overflow) <= 0.0,
        "the page is {overflow} px wider than a phone"
    );
    b.screenshot(&shots.join("study-phone.png"));
    api.check_conformance();
}
