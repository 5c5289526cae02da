//! `flexloads extract-stick --model STICK.json --unit-loads CASES.csv|RESULTS.pch [--cases MAP]`:
//! section stiffnesses from unit-load cases (paper Eq. 7–12, docs/unit-loads.md).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use flexloads::model::unit_loads::{
    ExtractOptions, ExtractionReport, UnitLoadCases, UnitLoadError, cases_from_punch,
    extract_stick, parse_case_map, parse_punch, parse_unit_load_csv,
};
use flexloads::model::{NodeRef, StickModel};

use super::{CliError, read};

#[derive(Debug, Args)]
pub struct ExtractArgs {
    /// The stick model whose node line and elements receive the sections.
    #[arg(long, value_name = "STICK.json")]
    model: PathBuf,
    /// Displacements of the unit-load cases: the CSV of docs/unit-loads.md (`.csv`) or Nastran
    /// punch DISPLACEMENT output (`.pch`, `.punch`).
    #[arg(long = "unit-loads", value_name = "CASES.csv|RESULTS.pch")]
    unit_loads: PathBuf,
    /// For punch input: the case map `case,loaded_node,load` naming each subcase's unit load.
    #[arg(long, value_name = "MAP.csv")]
    cases: Option<PathBuf>,
    /// Node the unit-load runs were clamped at, `COMPONENT/NODE` (default: the model's clamps);
    /// repeatable.
    #[arg(long = "support", value_name = "COMPONENT/NODE")]
    support: Vec<String>,
    /// Only these components' elements get new sections; repeatable or comma-separated.
    #[arg(long = "component", value_name = "NAME", value_delimiter = ',')]
    components: Vec<String>,
    /// Also the shear stiffnesses GA₁, GA₂ of Eq. 8–9 (uniform segments only).
    #[arg(long)]
    shear: bool,
    /// Where to write the model (default: standard output).
    #[arg(short, long, value_name = "OUT.json")]
    output: Option<PathBuf>,
    /// Where to write the report of what was replaced as JSON.
    #[arg(long, value_name = "REPORT.json")]
    report: Option<PathBuf>,
}

fn refuse(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("flexloads: extraction refused: {message}");
    ExitCode::from(1)
}

fn write(path: &Path, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text).map_err(|source| CliError::Io {
        path: path.to_owned(),
        source,
    })
}

enum Input {
    Csv,
    Punch,
}

fn input_kind(path: &Path) -> Option<Input> {
    let ext = path.extension()?.to_string_lossy().to_ascii_lowercase();
    match ext.as_str() {
        "csv" => Some(Input::Csv),
        "pch" | "punch" => Some(Input::Punch),
        _ => None,
    }
}

fn load_cases(args: &ExtractArgs) -> Result<Result<UnitLoadCases, String>, CliError> {
    let name = args.unit_loads.display().to_string();
    let Some(kind) = input_kind(&args.unit_loads) else {
        return Ok(Err(format!(
            "{name}: expected a .csv (docs/unit-loads.md) or a Nastran punch file (.pch)"
        )));
    };
    let text = read(&args.unit_loads)?;
    let cases: Result<UnitLoadCases, UnitLoadError> = match (kind, &args.cases) {
        (Input::Csv, Some(_)) => {
            return Ok(Err(
                "--cases is for punch input; the CSV names each case's load itself".into(),
            ));
        }
        (Input::Punch, None) => {
            return Ok(Err(format!(
                "{name}: a punch file does not record the loads: give --cases MAP.csv \
                 (`case,loaded_node,load`)"
            )));
        }
        (Input::Csv, None) => parse_unit_load_csv(&name, &text),
        (Input::Punch, Some(map)) => {
            let map_text = read(map)?;
            parse_case_map(&map.display().to_string(), &map_text)
                .and_then(|m| parse_punch(&name, &text).and_then(|p| cases_from_punch(&p, &m)))
        }
    };
    Ok(cases.map_err(|e| e.to_string()))
}

fn node_ref(text: &str) -> Option<NodeRef> {
    let (component, node) = text.split_once('/')?;
    (!component.is_empty() && !node.is_empty()).then(|| NodeRef {
        component: component.into(),
        node: node.into(),
    })
}

pub fn run(args: &ExtractArgs) -> Result<ExitCode, CliError> {
    let model_name = args.model.display().to_string();
    let model = match StickModel::from_json_str(&read(&args.model)?) {
        Ok(m) => m,
        Err(e) => return Ok(refuse(format!("{model_name}: {e}"))),
    };
    let mut support = Vec::new();
    for s in &args.support {
        match node_ref(s) {
            Some(r) => support.push(r),
            None => return Ok(refuse(format!("--support {s}: expected COMPONENT/NODE"))),
        }
    }
    let cases = match load_cases(args)? {
        Ok(c) => c,
        Err(m) => return Ok(refuse(m)),
    };
    let options = ExtractOptions {
        support,
        components: args.components.clone(),
        shear: args.shear,
    };
    let extraction = match extract_stick(&model, &cases, &options) {
        Ok(x) => x,
        Err(e) => return Ok(refuse(e)),
    };
    let text = serde_json::to_string_pretty(&extraction.model)? + "\n";
    match &args.output {
        Some(path) => write(path, &text)?,
        None => out!("{text}"),
    }
    if let Some(path) = &args.report {
        write(
            path,
            &(serde_json::to_string_pretty(&extraction.report)? + "\n"),
        )?;
    }
    eprint!("{}", render_report(&extraction.report));
    match extraction.model.validate() {
        Ok(_) => Ok(ExitCode::SUCCESS),
        Err(e) => {
            eprintln!("the extracted model does not validate:");
            for i in e.issues() {
                eprintln!("  {i}");
            }
            Ok(ExitCode::from(1))
        }
    }
}

fn render_report(r: &ExtractionReport) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "replaced the sections of {} segment(s) from unit loads (paper Eq. 7–12{}), support {}",
        r.segments.len(),
        if r.shear { ", shear Eq. 8–9" } else { "" },
        r.support.join(", ")
    );
    let _ = writeln!(
        out,
        "{:<28} {:>12} {:>12} {:>12} {:>12}  loaded end",
        "segment", "EA", "GJ", "EI1", "EI2"
    );
    for s in &r.segments {
        let _ = writeln!(
            out,
            "{:<28} {:>12.5e} {:>12.5e} {:>12.5e} {:>12.5e}  {}",
            format!("{}/{}", s.component, s.element),
            s.after.ea,
            s.after.gj,
            s.after.ei1,
            s.after.ei2,
            s.loaded_node
        );
        let _ = writeln!(
            out,
            "{:<28} {:>12.5e} {:>12.5e} {:>12.5e} {:>12.5e}  (before)",
            "", s.before.ea, s.before.gj, s.before.ei1, s.before.ei2
        );
        if let (Some(g1), Some(g2)) = (s.after.ga1, s.after.ga2) {
            let _ = writeln!(out, "{:<28} GA1 {g1:.5e}  GA2 {g2:.5e}", "");
        }
        if !s.removed.is_empty() {
            let _ = writeln!(out, "{:<28} removed: {}", "", s.removed.join(", "));
        }
        for w in &s.warnings {
            let _ = writeln!(out, "{:<28} warning: {w}", "");
        }
    }
    if !r.unused_cases.is_empty() {
        let _ = writeln!(out, "cases not used: {}", r.unused_cases.join(", "));
    }
    if r.unmatched_node_labels > 0 {
        let _ = writeln!(
            out,
            "{} node label(s) of the data are not stick nodes (ignored)",
            r.unmatched_node_labels
        );
    }
    for n in &r.notes {
        let _ = writeln!(out, "{n}");
    }
    out
}
