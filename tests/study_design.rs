//! Issue 16, second acceptance point: a study of parameters that are not in the paper — fuel
//! mass in the wing, HTP stiffness, wing sweep — on GBJ (`examples/gbj-design-study.json`),
//! through the CLI (verdicts, CSV and figures naming the parameters and their values) and
//! through the API on the real server (the same verdicts and numbers).

mod service_support;

use std::path::Path;
use std::process::Command;
use std::time::Duration;

use serde_json::{Value, json};
use service_support::{Api, BIN, ROOT, example, fresh_sqlite, serve};

const NAMES: [(&str, &str, [f64; 3]); 3] = [
    ("wing_fuel", "kg/kg", [-0.1, 0.0, 0.1]),
    ("htp_stiffness", "EI/EI0", [0.8, 1.0, 1.2]),
    ("wing_sweep", "deg", [-2.0, 0.0, 2.0]),
];

const VERDICTS: [&str; 2] = [
    "local sensitivity adequate",
    "nonlinear re-analysis required",
];

fn number(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is a number in {v}"))
}

/// x values of the axis ticks of a line chart: the numeric labels centred under the plot area
/// (y-axis labels are right-aligned, legend entries left-aligned).
fn x_ticks(svg: &str) -> Vec<f64> {
    svg.split("<text")
        .skip(1)
        .filter(|t| t.contains("text-anchor=\"middle\"") && t.contains("dy=\"0.76em\""))
        .filter_map(|t| t.split('>').nth(1)?.split('<').next()?.trim().parse().ok())
        .collect()
}

/// Ticks on round numbers: equally spaced by 1, 2 or 5 × 10ᵏ and each a multiple of the step.
fn assert_round(ticks: &[f64], what: &str) {
    assert!(ticks.len() >= 3, "{what}: {ticks:?}");
    let step = ticks[1] - ticks[0];
    let mantissa = step / 10f64.powf(step.log10().floor());
    assert!(
        [1.0, 2.0, 5.0, 10.0]
            .iter()
            .any(|m| (mantissa - m).abs() < 1e-6),
        "{what}: step {step} of {ticks:?}"
    );
    for (i, t) in ticks.iter().enumerate() {
        assert!(
            (t / step - (t / step).round()).abs() < 1e-6,
            "{what}: {ticks:?}"
        );
        assert!(
            (t - ticks[0] - i as f64 * step).abs() < 1e-6 * step,
            "{what}: {ticks:?}"
        );
    }
}

fn cli_study(out: &Path) -> Value {
    let run = Command::new(BIN)
        .args(["study", &format!("{ROOT}/examples/gbj-design-study.json")])
        .arg("--out")
        .arg(out)
        .args(["--threads", "2"])
        .output()
        .expect("flexloads runs");
    let stdout = String::from_utf8_lossy(&run.stdout).to_string();
    assert!(
        run.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    eprintln!("{stdout}");
    for (name, _, _) in NAMES {
        assert!(
            stdout.lines().any(|l| l.trim_start().starts_with(name)),
            "{name} in the table:\n{stdout}"
        );
    }
    let text = std::fs::read_to_string(out.join("results.json")).expect("results.json");
    serde_json::from_str(&text).expect("results.json is JSON")
}

#[test]
fn a_non_paper_study_runs_through_the_cli_and_the_api() {
    let out = std::env::temp_dir().join(format!("flexloads-design-study-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let doc = cli_study(&out);
    assert_eq!(
        doc["design_points"], 7,
        "the baseline is shared by the three parameters"
    );
    assert_eq!(doc["analyses"], 14);
    let params = doc["results"]["parameters"].as_array().expect("parameters");
    assert_eq!(params.len(), 3);
    for (p, (name, unit, values)) in params.iter().zip(NAMES) {
        assert_eq!(
            (p["parameter"].as_str(), p["unit"].as_str()),
            (Some(name), Some(unit))
        );
        assert_eq!(p["values"], json!(values), "{name}");
        let verdict = p["verdict"].as_str().unwrap_or("");
        assert!(VERDICTS.contains(&verdict), "{name}: {verdict}");
        let (error, zeta) = (
            number(p, "max_error"),
            number(&p["positive"]["zeta"], "value"),
        );
        assert!(error.is_finite() && error >= 0.0, "{name}: {error}");
        assert_eq!(
            verdict == VERDICTS[0],
            error <= 0.008,
            "{name}: verdict and error agree"
        );
        assert!(zeta.is_finite() && zeta != 0.0, "{name}: ζ = {zeta}");
        let linear = number(&p["positive"]["zeta_linear"], "value");
        eprintln!(
            "{name}: ζ = {zeta:.6e} (linear {linear:.6e}), max error {:.4} %, peak change {:.4} %, {verdict}",
            100.0 * error,
            100.0 * number(p, "peak_change")
        );
        // Figures: the peaks against the parameter, Δ with its prediction, for both peaks.
        let peaks = std::fs::read_to_string(out.join(format!("peaks-{name}.svg")))
            .unwrap_or_else(|e| panic!("peaks-{name}.svg: {e}"));
        assert!(
            peaks.contains(&format!("vs {name}")) && peaks.contains(&format!("{name} [{unit}]"))
        );
        assert_eq!(
            peaks.matches("<circle").count(),
            2 * values.len(),
            "{name}: one marker per value and linear series"
        );
        // The axis spans the values (4 % padding each side), ticks on round numbers in it.
        let ticks = x_ticks(&peaks);
        assert_round(&ticks, name);
        let pad = 0.05 * (values[2] - values[0]);
        assert!(
            ticks[0] >= values[0] - pad && ticks[ticks.len() - 1] <= values[2] + pad,
            "{name}: {ticks:?}"
        );
        for side in ["positive", "negative"] {
            let inc = std::fs::read_to_string(out.join(format!("increment-{side}-{name}.svg")))
                .unwrap_or_else(|e| panic!("increment-{side}-{name}.svg: {e}"));
            assert!(
                inc.contains(&format!("{name} [{unit}]"))
                    && inc.contains("local-linear prediction")
            );
        }
    }
    let ranking = std::fs::read_to_string(out.join("ranking.svg")).expect("ranking.svg");
    assert!(
        NAMES.iter().all(|(n, _, _)| ranking.contains(n)),
        "{ranking}"
    );
    let csv = std::fs::read_to_string(out.join("parameters.csv")).expect("parameters.csv");
    assert!(
        csv.contains("wing_sweep,deg,-2.0,") && csv.contains("htp_stiffness,EI/EI0,1.2,"),
        "{csv}"
    );

    // The same study through the API on the real server: the same verdicts and numbers.
    let (_server, url) = serve(&fresh_sqlite(), &["--workers", "2"]);
    let api = Api::new(&url, None);
    let (status, model) = api.post("/v1/models", &example("gbj.json"));
    assert_eq!(status, 201, "{model}");
    let mut study = example("gbj-design-study.json");
    study["model"] = model["id"].clone();
    let (status, submitted) = api.post("/v1/studies", &study);
    assert_eq!(status, 202, "{submitted}");
    assert_eq!(submitted["total_runs"], 14);
    let id = submitted["id"].as_str().expect("id").to_string();
    let done = api.wait_study(&id, Duration::from_secs(600));
    assert_eq!(done["status"], "completed", "{done}");
    let sens = api.ok(&format!("/v1/studies/{id}/sensitivities"));
    let served = sens["parameters"].as_array().expect("parameters");
    assert_eq!(served.len(), 3);
    for (a, c) in served.iter().zip(params) {
        assert_eq!(a["parameter"], c["parameter"]);
        assert_eq!(a["verdict"], c["verdict"], "{}", c["parameter"]);
        for (x, y) in [
            (number(a, "max_error"), number(c, "max_error")),
            (
                number(&a["positive"]["zeta"], "value"),
                number(&c["positive"]["zeta"], "value"),
            ),
            (
                number(&a["negative"]["zeta"], "value"),
                number(&c["negative"]["zeta"], "value"),
            ),
        ] {
            assert!(
                (x - y).abs() <= 1e-12 * y.abs().max(1e-300),
                "{}: API {x} vs CLI {y}",
                c["parameter"]
            );
        }
    }
    let ranking = sens["ranking"].as_array().expect("ranking");
    let cli_ranking = doc["results"]["ranking"].as_array().expect("ranking");
    let order = |r: &[Value]| r.iter().map(|e| e["parameter"].clone()).collect::<Vec<_>>();
    assert_eq!(order(ranking), order(cli_ranking));
    assert!(api.check_conformance() > 3);
    let _ = std::fs::remove_dir_all(&out);
}
