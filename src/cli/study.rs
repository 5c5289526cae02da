//! `flexloads study STUDY.json`: a whole sensitivity study on all cores with progress, written as
//! JSON, CSV and the paper's figures (Figs. 5–19 peaks vs parameter, 20–25 Δ with its
//! local-linear prediction and allowable band, 26 ranking).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;
use flexloads::jobs::{
    CanonicalModel, default_threads, plan_study, read_study, run_study, study_provenance,
    study_results,
};
use flexloads::study::{MonitorResults, ParameterResult, SeriesResult};
use serde_json::json;

use super::CliError;
use super::input::{read_bytes, rejected, resolve_model};
use super::plot::{BarChart, LineChart, Series, Style};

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
    let start = Instant::now();
    let progress = |done: usize, total: usize| {
        let elapsed = start.elapsed().as_secs_f64();
        let eta = elapsed / done as f64 * (total - done) as f64;
        eprint!("\r  design points {done}/{total}  elapsed {elapsed:5.1} s  ETA {eta:5.1} s ");
    };
    let run = run_study(&planned, threads, progress);
    eprintln!();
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
        write(&out.join(format!("parameters{suffix}.csv")), &csv(&m))?;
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
fn csv(r: &MonitorResults) -> String {
    let u = unit_suffix(&r.monitor.unit);
    let mut out = format!(
        "parameter,unit,value,linear_max_{u},nonlinear_max_{u},delta_max_{u},predicted_delta_max_{u},error_max,linear_min_{u},nonlinear_min_{u},delta_min_{u},predicted_delta_min_{u},error_min\n"
    );
    for p in &r.parameters {
        let (a, b) = (&p.positive, &p.negative);
        for (k, v) in p.values.iter().enumerate() {
            let _ = writeln!(
                out,
                "{},{},{v},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}",
                name(p),
                p.unit,
                a.linear[k],
                a.nonlinear[k],
                a.increment[k],
                a.check.prediction[k],
                a.check.error[k],
                b.linear[k],
                b.nonlinear[k],
                b.increment[k],
                b.check.prediction[k],
                b.check.error[k]
            );
        }
    }
    out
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
    let mut out = String::new();
    let _ = writeln!(
        out,
        "\n{} {} [{}]; ζ in {}/(parameter unit)",
        m.location(),
        m.quantity.words(),
        m.unit,
        m.unit
    );
    let _ = writeln!(
        out,
        "{:>18} {:>8} {:>13} {:>13} {:>11} {:>11} {:>24}  verdict",
        "parameter",
        "scheme",
        "ζ (+ peak)",
        "ζ (− peak)",
        "max error",
        "peak change",
        "adequate range"
    );
    for e in &r.ranking {
        let p = &r.parameters[e.index];
        let _ = writeln!(
            out,
            "{:>18} {:>8} {:>13.5e} {:>13.5e} {:>10.3}% {:>10.3}% {:>11.4} – {:<11.4}  {}",
            name(p),
            format!("{:?}", p.scheme).to_lowercase(),
            p.positive.zeta.value,
            p.negative.zeta.value,
            100.0 * p.max_error,
            100.0 * p.peak_change,
            p.adequate_range[0],
            p.adequate_range[1],
            serde_json::to_value(p.verdict)
                .ok()
                .and_then(|v| v.as_str().map(str::to_owned))
                .unwrap_or_default()
        );
    }
    out
}
