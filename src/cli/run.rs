//! `flexloads run ANALYSIS.json`: one trimmed gust analysis, linear and/or nonlinear; JSON result
//! on stdout, optional CSV time histories and an SVG of the root bending moment histories.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use flexloads::analysis::{GustResponse, run_analysis, step_convergence};
use flexloads::jobs::{
    CanonicalModel, RunSpec, analysis_provenance, read_analysis, run_provenance,
};
use flexloads::model::StickModel;

use super::CliError;
use super::input::{read_bytes, rejected, resolve_model};
use super::plot::{LineChart, Series, Style};

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Analysis request (`flexloads/analysis/1`).
    file: PathBuf,
    /// Write the station time histories as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write an SVG plot of the bending-moment history at this station, linear against nonlinear.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Station plotted by --plot.
    #[arg(long, default_value = "wing_root_right")]
    station: String,
    /// Also run at half the time step and report how every peak and Δ move
    /// (`step_convergence`; converged when no peak moves by 0.1 %, VALIDATION W4).
    #[arg(long)]
    step_check: bool,
}

pub fn run(args: &RunArgs) -> Result<ExitCode, CliError> {
    let request = match read_analysis(&read_bytes(&args.file)?) {
        Ok(r) => r,
        Err(e) => return Ok(rejected("analysis request", &args.file, &e)),
    };
    let model = match resolve_model(&args.file, &request.model)? {
        Ok(m) => m,
        Err((what, e)) => return Ok(rejected(&what, &args.file, &e)),
    };
    let stations: Vec<&str> = model
        .topology()
        .stations
        .iter()
        .map(|s| s.name.as_str())
        .collect();
    if args.plot.is_some() && !stations.contains(&args.station.as_str()) {
        eprintln!(
            "flexloads: --station {:?} is not a monitoring station of the model; it has: {}",
            args.station,
            if stations.is_empty() {
                "none".to_string()
            } else {
                stations.join(", ")
            }
        );
        return Ok(ExitCode::from(2));
    }
    let (mut result, histories) = match run_analysis(&request, &model) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("analysis failed: {e}");
            return Ok(ExitCode::from(3));
        }
    };
    // The hashes the service would give the same request and its runs.
    let model_hash = CanonicalModel::of(model.model())?.hash;
    result.inputs = Some(analysis_provenance(&request, &model_hash)?);
    for run in &mut result.runs {
        let spec = RunSpec {
            flight: request.flight,
            gust: request.gust,
            trim: request.trim.clone(),
            options: request.options,
            kinematics: run.kinematics,
        };
        run.inputs = Some(run_provenance(&model_hash, &spec)?);
    }
    let mut out = serde_json::to_value(&result)?;
    if args.step_check {
        match step_convergence(&request, &model, &result) {
            Ok(check) => out["step_convergence"] = serde_json::to_value(&check)?,
            Err(e) => {
                eprintln!("step check (half step) failed: {e}");
                return Ok(ExitCode::from(3));
            }
        }
    }
    outln!("{}", serde_json::to_string_pretty(&out)?);
    if let Some(path) = &args.csv {
        write(path, &csv(&histories)?)?;
    }
    if let Some(path) = &args.plot {
        write(path, &svg(&histories, &args.station, model.model()))?;
    }
    Ok(ExitCode::SUCCESS)
}

fn write(path: &Path, text: &str) -> Result<(), CliError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| CliError::Io {
            path: dir.to_owned(),
            source,
        })?;
    }
    std::fs::write(path, text).map_err(|source| CliError::Io {
        path: path.to_owned(),
        source,
    })
}

/// Columns: time, then per run the out-of-plane bending moment, torsion and shear of every
/// station, the rigid-body states, the tip deflections and the downwash at the tail; numbers in
/// full (shortest round-trip form).
fn csv(histories: &[GustResponse]) -> Result<String, CliError> {
    let mut header = vec!["time_s".to_owned()];
    let mut columns: Vec<&[f64]> = Vec::new();
    for h in histories {
        let k = format!("{:?}", h.kinematics).to_lowercase();
        for s in &h.stations {
            for (q, unit, values) in [
                ("bending", "Nm", &s.bending_moment),
                ("torsion", "Nm", &s.torsion),
                ("shear", "N", &s.shear),
            ] {
                header.push(format!("{k}_{}_{q}_{unit}", s.name));
                columns.push(values);
            }
        }
        for (q, unit, values) in h.rigid_body.series() {
            header.push(format!("{k}_{q}_{unit}"));
            columns.push(values);
        }
        for t in &h.tips {
            header.push(format!("{k}_{}_deflection_m", t.name));
            columns.push(&t.deflection);
        }
        if !h.tail_downwash.is_empty() {
            header.push(format!("{k}_tail_downwash_rad"));
            columns.push(&h.tail_downwash);
        }
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&header)?;
    let n = histories.iter().map(|h| h.times.len()).min().unwrap_or(0);
    for i in 0..n {
        let row: Vec<f64> = std::iter::once(histories[0].times[i])
            .chain(columns.iter().map(|c| c[i]))
            .collect();
        w.serialize(row)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| CliError::Csv(e.into_error().into()))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Bending-moment history at one station, one line per run (the paper's Fig. 4).
fn svg(histories: &[GustResponse], station: &str, model: &StickModel) -> String {
    let series = histories
        .iter()
        .enumerate()
        .filter_map(|(i, r)| {
            r.stations
                .iter()
                .find(|s| s.name == station)
                .map(|s| Series {
                    name: format!("{:?}", r.kinematics),
                    points: r
                        .times
                        .iter()
                        .copied()
                        .zip(s.bending_moment.iter().map(|m| 1e-3 * m))
                        .collect(),
                    style: if i == 0 { Style::Solid } else { Style::Dashed },
                })
        })
        .collect();
    LineChart {
        title: format!("{} — {station}: out-of-plane bending moment", model.name),
        x_label: "time [s]".into(),
        y_label: "bending moment [kN·m]".into(),
        series,
        band: Vec::new(),
    }
    .svg()
}
