//! `flexloads generate`: reference models from their published tables.

use std::process::ExitCode;

use clap::{Args, ValueEnum};
use flexloads::reference;

use super::CliError;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ReferenceModel {
    /// The generic business jet of reference-aircraft.md (free flying).
    Gbj,
    /// The Goland wing (VALIDATION S3), clamped.
    Goland,
    /// The Patil–Hodges–Cesnik HALE wing (VALIDATION S4), clamped.
    Hale,
    /// The very flexible aircraft of docs/reference-vfa.md (free flying).
    Vfa,
}

#[derive(Debug, Args)]
pub struct GenerateArgs {
    #[arg(value_enum)]
    model: ReferenceModel,
    /// GBJ: beam elements per station-table interval (2 gives the 20 strips per wing side that
    /// reference-aircraft.md asks for loads).
    #[arg(long, default_value_t = 2)]
    elements_per_interval: usize,
    /// Goland/HALE: number of beam elements along the span.
    #[arg(long, default_value_t = 20)]
    elements: usize,
    /// VFA: beam elements per 4 m of wing (4 gives 16 per wing side, 2 the source's 8).
    #[arg(long = "elements-per-4m", default_value_t = 4)]
    elements_per_4m: usize,
}

pub fn run(args: &GenerateArgs) -> Result<ExitCode, CliError> {
    let model = match args.model {
        ReferenceModel::Gbj => reference::gbj(args.elements_per_interval),
        ReferenceModel::Goland => reference::goland(args.elements),
        ReferenceModel::Hale => reference::hale(args.elements),
        ReferenceModel::Vfa => reference::vfa(args.elements_per_4m),
    };
    outln!("{}", serde_json::to_string_pretty(&model)?);
    Ok(ExitCode::SUCCESS)
}
