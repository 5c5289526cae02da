//! `flexloads import nastran FILE… [--mass FILE…] [--components MAP.json] [--ignore CARD…]`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Subcommand};
use flexloads::model::nastran::stick::{ComponentMap, ImportOptions, import_stick_model};
use flexloads::model::nastran::{BulkDeck, ReadOptions, read_bulk};

use super::{CliError, read};

/// What to import.
#[derive(Debug, Subcommand)]
pub enum ImportCommand {
    /// Nastran bulk data as a stick model: GRID, CORD2R, CORD1R, CBAR, CBEAM, PBAR, PBARL, PBEAM,
    /// MAT1, CONM2, CONM1, RBE2, RBAR, SPC, SPC1, CAERO1, PAERO1, AEFACT, AESURF, AELIST,
    /// MONPNT1, AECOMP, SET1 (docs/nastran.md).
    Nastran(NastranArgs),
}

#[derive(Debug, Args)]
pub struct NastranArgs {
    /// Bulk-data decks, merged in this order: the structure (with its INCLUDEs), then any
    /// aerodynamic (CAERO1, AESURF, AELIST) and monitoring (MONPNT1, AECOMP, SET1) files.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// A deck of CONM2 cards added to the structure's masses (a mass case); repeatable.
    #[arg(long = "mass", value_name = "FILE")]
    mass: Vec<PathBuf>,
    /// Mapping document naming the components (grids, PBARs, CAERO1 panels, controls).
    #[arg(long, value_name = "MAP.json")]
    components: Option<PathBuf>,
    /// Card names to skip knowingly; repeatable or comma-separated.
    #[arg(long = "ignore", value_name = "CARD", value_delimiter = ',')]
    ignore: Vec<String>,
    /// Split every beam into N equal elements (new nodes, same section; lumped masses stay):
    /// for element-count sensitivity.
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1000))]
    split: u32,
    /// Model name (default: the mapping's, else the first file's stem).
    #[arg(long)]
    name: Option<String>,
    /// Where to write the model (default: standard output).
    #[arg(short, long, value_name = "MODEL.json")]
    output: Option<PathBuf>,
}

fn refuse(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("flexloads: import refused: {message}");
    ExitCode::from(1)
}

fn deck(path: &Path, options: &ReadOptions) -> Result<BulkDeck, ExitCode> {
    read_bulk(path, options).map_err(refuse)
}

pub fn run(command: &ImportCommand) -> Result<ExitCode, CliError> {
    let ImportCommand::Nastran(args) = command;
    let options = args
        .ignore
        .iter()
        .fold(ReadOptions::default(), |o, name| o.ignore(name));
    let mut merged = BulkDeck::default();
    for file in &args.files {
        match deck(file, &options) {
            Ok(d) => merged.append(d),
            Err(code) => return Ok(code),
        }
    }
    for file in &args.mass {
        let d = match deck(file, &options) {
            Ok(d) => d,
            Err(code) => return Ok(code),
        };
        if let Some(c) = d.cards.iter().find(|c| c.name != "CONM2") {
            return Ok(refuse(format!(
                "{}: {}: a --mass deck holds CONM2 cards only",
                c.origin,
                c.label()
            )));
        }
        merged.append(d);
    }
    let components = match &args.components {
        Some(path) => match ComponentMap::from_json_str(&read(path)?) {
            Ok(m) => Some(m),
            Err(e) => return Ok(refuse(format!("{}: {e}", path.display()))),
        },
        None => None,
    };
    let stem = args.files[0]
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned());
    let name = args
        .name
        .clone()
        .or_else(|| components.as_ref().and_then(|m| m.name.clone()))
        .or(stem);
    let mut imported = match import_stick_model(&merged, &ImportOptions { name, components }) {
        Ok(i) => i,
        Err(e) => return Ok(refuse(e)),
    };
    if args.split > 1 {
        imported.model = match imported.model.split_beams(args.split as usize) {
            Ok(m) => m,
            Err(e) => return Ok(refuse(format!("--split {}: {e}", args.split))),
        };
    }
    for (card, n) in &merged.ignored {
        eprintln!("skipped (--ignore): {n} {card} card(s)");
    }
    for w in &imported.warnings {
        eprintln!("warning: {w}");
    }
    let text = serde_json::to_string_pretty(&imported.model)? + "\n";
    match &args.output {
        Some(path) => std::fs::write(path, &text).map_err(|source| CliError::Io {
            path: path.clone(),
            source,
        })?,
        None => out!("{text}"),
    }
    let m = &imported.model;
    let count = |f: fn(&flexloads::model::Component) -> usize| -> usize {
        m.components.iter().map(f).sum()
    };
    eprintln!(
        "imported {} components, {} nodes, {} elements, {} masses, {} connections, {} lifting \
         surfaces, {} monitoring stations",
        m.components.len(),
        count(|c| c.nodes.len()),
        count(|c| c.elements.len()),
        count(|c| c.masses.len()),
        m.connections.len(),
        count(|c| c.lifting_surfaces.len()),
        m.monitoring_stations.len()
    );
    match imported.model.validate() {
        Ok(_) => Ok(ExitCode::SUCCESS),
        Err(e) => {
            eprintln!("the imported model does not validate:");
            for i in e.issues() {
                eprintln!("  {i}");
            }
            Ok(ExitCode::from(1))
        }
    }
}
