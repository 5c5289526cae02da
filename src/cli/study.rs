//! `flexloads study STUDY.json`: a whole sensitivity study on all cores with progress, written as
//! JSON, CSV and the paper's figures (Figs. 5–19 peaks vs parameter, 20–25 Δ with its
//! local-linear prediction and allowable band, 26 ranking).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use flexloads::jobs::{
    CanonicalModel, default_threads, plan_study, read_study, run_study, study_provenance,
    study_results,
};
use flexloads::study::{MonitorResults, ParameterResult, SeriesResult};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::json;

use super::CliError;
use super::input::{read_bytes, rejected, resolve_model};
use super::plot::{BarChart, LineChart, Series, Style};
use super::table::table as text_table;

#[derive(Debug, Args)]
pub struct StudyArgs {
    /// Study definition (`flexloads/study/1`).
    file: PathBuf,
    /// Output directory (default: out/<study file name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Compute threads (default: the number of cores).
    #[arg(long)]
    threads: Option<usize>,
}

fn name(p: &ParameterResult) -> String {
    p.label.clone().unwrap_or_else(|| p.parameter.clone())
}

pub fn run(args: &StudyArgs) -> Result<ExitCode, CliError> {
    let study = match read_study(&read_bytes(&args.file)?) {
        Ok(s) => s,
        Err(e) => return Ok(rejected("study", &args.file, &e)),
    };
    let model = match resolve_model(&args.file, &study.model)? {
        Ok(m) => m,
        Err((what, e)) => return Ok(rejected(&what, &args.file, &e)),
    };
    let planned = match plan_study(&study, model.model()) {
        Ok(p) => p,
        Err(e) => return Ok(rejected("study", &args.file, &e)),
    };
    let threads = args.threads.unwrap_or_else(default_threads).max(1);
    eprintln!(
        "{}: {} parameters, {} design points ({} requested), {} analyses ({} shared), {} threads",
        model.model().name,
        planned.parameters.len(),
        planned.design_points.len(),
        planned.requested_design_points,
        planned.analyses.len(),
        planned.shared_count,
        threads
    );
    let run = run_study(&planned, threads, progress_bar());
    let mut results = match study_results(&planned, &run) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("study failed: {e}");
            return Ok(ExitCode::from(3));
        }
    };
    results.inputs = Some(study_provenance(
        &study,
        &CanonicalModel::of(model.model())?.hash,
    )?);
    let stem = args
        .file
        .file_stem()
        .map_or_else(|| "study".into(), |s| s.to_string_lossy().to_string());
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(stem));
    std::fs::create_dir_all(&out).map_err(|source| CliError::Io {
        path: out.clone(),
        source,
    })?;
    let document = json!({
        "model": model.model().name,
        "station": run.station,
        "monitors": run.monitors,
        "wall_time_s": run.wall_time_s,
        "threads": run.threads,
        "design_points": planned.design_points.len(),
        "analyses": planned.analyses.len(),
        "shared_analyses": planned.shared_count,
        "plan": planned,
        "results": results,
    });
    write(
        &out.join("results.json"),
        &serde_json::to_string_pretty(&document)?,
    )?;
    let mut text = String::new();
    for i in 0..planned.monitors.len() {
        let Some(m) = results.monitor_results(i) else {
            continue;
        };
        // The headline keeps the names of a one-quantity study; the others carry their label.
        let suffix = if i == 0 {
            String::new()
        } else {
            format!("-{}-{}", m.monitor.location(), m.monitor.quantity.name())
        };
        write(&out.join(format!("parameters{suffix}.csv")), &csv(&m)?)?;
        figures(
            &out,
            &m,
            &suffix,
            results.allowable_error,
            &model.model().name,
        )?;
        text.push_str(&table(&m));
    }
    out!("{text}");
    outln!(
        "\nwall time {:.1} s; results, CSV and figures in {}",
        run.wall_time_s,
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn write(path: &Path, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text).map_err(|source| CliError::Io {
        path: path.to_owned(),
        source,
    })
}

/// A unit as a column-name suffix (`N·m` → `Nm`).
fn unit_suffix(unit: &str) -> String {
    unit.replace('·', "").replace('/', "_")
}

/// One monitored quantity's series per parameter and grid value; the peak columns carry the
/// quantity's unit, the errors are fractions of |M_NL(x₀)|, `value` is in the row's `unit`.
/// Numbers are written in full (shortest round-trip form).
fn csv(r: &MonitorResults) -> Result<String, CliError> {
    let u = unit_suffix(&r.monitor.unit);
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["parameter".to_owned(), "unit".into(), "value".into()];
    for side in ["max", "min"] {
        for q in ["linear", "nonlinear", "delta", "predicted_delta"] {
            header.push(format!("{q}_{side}_{u}"));
        }
        header.push(format!("error_{side}"));
    }
    w.write_record(&header)?;
    for p in &r.parameters {
        let (a, b) = (&p.positive, &p.negative);
        for (k, v) in p.values.iter().enumerate() {
            w.serialize((
                name(p),
                &p.unit,
                v,
                (a.linear[k], a.nonlinear[k], a.increment[k]),
                (a.check.prediction[k], a.check.error[k]),
                (b.linear[k], b.nonlinear[k], b.increment[k]),
                (b.check.prediction[k], b.check.error[k]),
            ))?;
        }
    }
    let bytes = w
        .into_inner()
        .map_err(|e| CliError::Csv(e.into_error().into()))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Progress of the design points on stderr: a live line with the elapsed time and ETA on a
/// terminal, nothing when stderr is a file or a pipe.
fn progress_bar() -> impl FnMut(usize, usize) {
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("  design points {pos}/{len}  elapsed {elapsed}  ETA {eta}")
    {
        bar.set_style(style);
    }
    move |done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        if done == total {
            bar.finish();
        }
    }
}

fn points(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter().copied().zip(y.iter().copied()).collect()
}

fn figures(
    dir: &Path,
    r: &MonitorResults,
    suffix: &str,
    allowable: f64,
    model: &str,
) -> Result<(), CliError> {
    let m = &r.monitor;
    let what = format!("{} {}", m.location(), m.quantity.words());
    for p in &r.parameters {
        let n = name(p);
        let peaks = LineChart {
            title: format!("{model}: peak {what} vs {n}"),
            x_label: format!("{n} [{}]", p.unit),
            y_label: format!("[{}]", m.unit),
            series: vec![
                Series {
                    name: "linear, positive".into(),
                    points: points(&p.values, &p.positive.linear),
                    style: Style::Markers,
                },
                Series {
                    name: "nonlinear, positive".into(),
                    points: points(&p.values, &p.positive.nonlinear),
                    style: Style::Dashed,
                },
                Series {
                    name: "linear, negative".into(),
                    points: points(&p.values, &p.negative.linear),
                    style: Style::Markers,
                },
                Series {
                    name: "nonlinear, negative".into(),
                    points: points(&p.values, &p.negative.nonlinear),
                    style: Style::Dashed,
                },
            ],
            band: Vec::new(),
        };
        write(&dir.join(format!("peaks-{n}{suffix}.svg")), &peaks.svg())?;
        for (side, s) in [("positive", &p.positive), ("negative", &p.negative)] {
            let chart = IncrementChart {
                model,
                what: &what,
                unit: &m.unit,
                parameter: &n,
                parameter_unit: &p.unit,
                side,
            };
            write(
                &dir.join(format!("increment-{side}-{n}{suffix}.svg")),
                &chart.chart(&p.values, s, allowable).svg(),
            )?;
        }
    }
    let ranking = BarChart {
        title: format!("{model}: local-sensitivity error over the design range ({what})"),
        value_label: "max |Δ − Δ̂| / |M_NL(x₀)|".into(),
        bars: r
            .ranking
            .iter()
            .map(|e| {
                (
                    e.label
                        .clone()
                        .unwrap_or_else(|| name(&r.parameters[e.index])),
                    e.max_error,
                )
            })
            .collect(),
        reference: Some((format!("allowable {:.2} %", 100.0 * allowable), allowable)),
    };
    write(&dir.join(format!("ranking{suffix}.svg")), &ranking.svg())
}

/// What an increment figure is about.
struct IncrementChart<'a> {
    model: &'a str,
    what: &'a str,
    unit: &'a str,
    parameter: &'a str,
    parameter_unit: &'a str,
    side: &'a str,
}

impl IncrementChart<'_> {
    /// Δ with its local-linear prediction and the allowable band around the prediction.
    fn chart(&self, x: &[f64], s: &SeriesResult, allowable: f64) -> LineChart {
        let tolerance = allowable * s.normaliser.abs();
        LineChart {
            title: format!(
                "{}: nonlinear increment Δ of the {} ({} peak) vs {}",
                self.model, self.what, self.side, self.parameter
            ),
            x_label: format!("{} [{}]", self.parameter, self.parameter_unit),
            y_label: format!("Δ = NL − L [{}]", self.unit),
            series: vec![
                Series {
                    name: "Δ".into(),
                    points: points(x, &s.increment),
                    style: Style::Markers,
                },
                Series {
                    name: "local-linear prediction".into(),
                    points: points(x, &s.check.prediction),
                    style: Style::Dashed,
                },
            ],
            band: x
                .iter()
                .zip(&s.check.prediction)
                .map(|(x, p)| (*x, p - tolerance, p + tolerance))
                .collect(),
        }
    }
}

fn table(r: &MonitorResults) -> String {
    let m = &r.monitor;
    let mut t = text_table(
        &[
            "parameter",
            "scheme",
            "ζ (+ peak)",
            "ζ (− peak)",
            "max error",
            "peak change",
            "adequate range",
            "verdict",
        ],
        &[2, 3, 4, 5],
    );
    for e in &r.ranking {
        let p = &r.parameters[e.index];
        t.add_row(vec![
            name(p),
            format!("{:?}", p.scheme).to_lowercase(),
            format!("{:.5e}", p.positive.zeta.value),
            format!("{:.5e}", p.negative.zeta.value),
            format!("{:.3} %", 100.0 * p.max_error),
            format!("{:.3} %", 100.0 * p.peak_change),
            format!("{:.4} – {:.4}", p.adequate_range[0], p.adequate_range[1]),
            serde_json::to_value(p.verdict)
                .ok()
                .and_then(|v| v.as_str().map(str::to_owned))
                .unwrap_or_default(),
        ]);
    }
    format!(
        "\n{} {} [{}]; ζ in {}/(parameter unit)\n{t}\n",
        m.location(),
        m.quantity.words(),
        m.unit,
        m.unit
    )
}
