//! `flexloads export nastran MODEL.json [-o FILE.bdf] [--components MAP.json]`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Subcommand};
use flexloads::model::StickModel;
use flexloads::model::nastran::export_stick_model;

use super::{CliError, read};

/// What to export to.
#[derive(Debug, Subcommand)]
pub enum ExportCommand {
    /// Nastran bulk data (large field, SI) and its components mapping document.
    ///
    /// Standard cards carry what Nastran has cards for: GRID (basic system), CBAR with PBAR
    /// and MAT1 (E·A, G·J, E·I₁, E·I₂ as A, J, I₁, I₂ of a MAT1 with E = 70 GPa, G = 27 GPa, or
    /// the section's box material; K·G·A as K₁, K₂; structural mass as RHO, non-structural as
    /// NSM), CONM2 (CID 0, offset and inertia), RBE2 (123456), SPC1 (123456), one CAERO1 per
    /// strip with PAERO1, AESURF + CORD2R hinge + AELIST (+ AEFACT chord cut) per control
    /// surface, MONPNT1 + AECOMP + SET1 per monitoring station. Reals carry as many digits as
    /// a 16-column field holds (≥ 11 significant, usually 15).
    ///
    /// The mapping document (written beside the deck) holds what no card does: component
    /// names and kinds, node/element/mass names, section CG offsets, torsional inertia and
    /// thin-walled boxes, airfoils (c_lα, α₀, c_m0) and twist, surface, control, connection and
    /// station names. `flexloads import nastran FILE.bdf --components MAP.json` reads the
    /// model back. See docs/nastran.md.
    Nastran(NastranArgs),
}

#[derive(Debug, Args)]
pub struct NastranArgs {
    /// The stick model (flexloads/stick-model/1).
    model: PathBuf,
    /// Where to write the bulk data (default: standard output).
    #[arg(short, long, value_name = "FILE.bdf")]
    output: Option<PathBuf>,
    /// Where to write the mapping document (default: beside -o as FILE.components.json;
    /// without -o it is not written unless named here).
    #[arg(long, value_name = "MAP.json")]
    components: Option<PathBuf>,
}

fn write(path: &Path, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text).map_err(|source| CliError::Io {
        path: path.to_owned(),
        source,
    })
}

pub fn run(command: &ExportCommand) -> Result<ExitCode, CliError> {
    let ExportCommand::Nastran(args) = command;
    let model = match StickModel::from_json_str(&read(&args.model)?) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("flexloads: {}: {e}", args.model.display());
            return Ok(ExitCode::from(1));
        }
    };
    let exported = match export_stick_model(&model) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("flexloads: export refused: {e}");
            if let flexloads::model::nastran::ExportError::Model(m) = &e {
                for i in m.issues() {
                    eprintln!("  {i}");
                }
            }
            return Ok(ExitCode::from(1));
        }
    };
    let mapping_path = args.components.clone().or_else(|| {
        args.output.as_ref().map(|o| {
            let stem = o.file_stem().map(|s| s.to_string_lossy().into_owned());
            o.with_file_name(format!("{}.components.json", stem.unwrap_or_default()))
        })
    });
    match &args.output {
        Some(path) => write(path, &exported.bulk)?,
        None => out!("{}", exported.bulk),
    }
    match &mapping_path {
        Some(path) => {
            let mut text = String::new();
            compact(&serde_json::to_value(&exported.mapping)?, 0, &mut text);
            text.push('\n');
            write(path, &text)?;
            eprintln!(
                "wrote the components mapping to {} (import with --components {})",
                path.display(),
                path.display()
            );
        }
        None => eprintln!(
            "no mapping document written (give -o or --components): without it an import \
             infers components and loses names, airfoils, twist and section offsets"
        ),
    }
    Ok(ExitCode::SUCCESS)
}

/// Pretty JSON with arrays of numbers (ID lists, ranges) on one line.
fn compact(v: &serde_json::Value, depth: usize, out: &mut String) {
    use serde_json::Value;
    let flat = |v: &Value| match v {
        Value::Array(a) => a.iter().all(|x| !x.is_array() && !x.is_object()),
        Value::Object(_) => false,
        _ => true,
    };
    let pad = |d: usize| "  ".repeat(d);
    match v {
        Value::Array(a) if a.iter().all(flat) => {
            let items: Vec<String> = a.iter().map(Value::to_string).collect();
            out.push_str(&format!("[{}]", items.join(", ")));
        }
        Value::Array(a) => {
            out.push_str("[\n");
            for (k, x) in a.iter().enumerate() {
                out.push_str(&pad(depth + 1));
                compact(x, depth + 1, out);
                out.push_str(if k + 1 < a.len() { ",\n" } else { "\n" });
            }
            out.push_str(&format!("{}]", pad(depth)));
        }
        Value::Object(o) if !o.is_empty() => {
            out.push_str("{\n");
            for (k, (key, x)) in o.iter().enumerate() {
                out.push_str(&format!(
                    "{}{}: ",
                    pad(depth + 1),
                    Value::String(key.clone())
                ));
                compact(x, depth + 1, out);
                out.push_str(if k + 1 < o.len() { ",\n" } else { "\n" });
            }
            out.push_str(&format!("{}}}", pad(depth)));
        }
        other => out.push_str(&other.to_string()),
    }
}
