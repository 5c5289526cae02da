//! Subcommands and their dispatch. Each subcommand reads its input, calls the library and
//! prints; no physics here.

/// `print!` to stdout that ends the process quietly when the reader has gone (`| head`).
macro_rules! out {
    ($($t:tt)*) => { $crate::cli::write_stdout(format_args!($($t)*)) };
}

/// `println!` to stdout that ends the process quietly when the reader has gone (`| head`).
macro_rules! outln {
    ($($t:tt)*) => { $crate::cli::write_stdout(format_args!("{}\n", format_args!($($t)*))) };
}

mod bench;
mod export;
mod extract;
mod flutter;
mod generate;
mod import;
mod input;
mod model;
mod plot;
mod run;
mod service;
mod study;
mod table;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

/// Gust loads of flexible aircraft: linear against geometrically nonlinear.
#[derive(Debug, Parser)]
#[command(name = "flexloads", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Inspect a stick model.
    Model {
        #[command(subcommand)]
        command: ModelCommand,
    },
    /// Write a reference model (GBJ aircraft, Goland or HALE wing) as JSON.
    Generate(generate::GenerateArgs),
    /// Convert another format (Nastran bulk data) into a stick model.
    Import {
        #[command(subcommand)]
        command: import::ImportCommand,
    },
    /// Section stiffnesses of a stick model from unit-load cases of a detailed model (paper
    /// Eq. 7–12): a CSV, or Nastran punch output with a case map.
    ExtractStick(extract::ExtractArgs),
    /// Write a stick model in another format (Nastran bulk data with a components mapping).
    Export {
        #[command(subcommand)]
        command: export::ExportCommand,
    },
    /// Trim and run a gust analysis (linear, nonlinear or both) from a request file.
    Run(run::RunArgs),
    /// Flutter and divergence of a clamped model over a speed sweep (and nonlinear flutter).
    Flutter(flutter::FlutterArgs),
    /// Run a sensitivity study on all cores: results, CSV and figures.
    Study(study::StudyArgs),
    /// Measure solver cost (run with --release).
    Bench(bench::BenchArgs),
    /// Serve the REST API (and compute runs on this machine's cores).
    Serve(service::ServeArgs),
    /// Join the database queue as a compute-only process.
    Worker {
        #[command(flatten)]
        database: service::DatabaseArgs,
        #[command(flatten)]
        worker: service::WorkerArgs,
    },
    /// Bring the database to the latest schema.
    Migrate {
        #[command(flatten)]
        database: service::DatabaseArgs,
    },
    /// Manage API keys.
    Keys {
        #[command(flatten)]
        database: service::DatabaseArgs,
        #[command(subcommand)]
        command: service::KeysCommand,
    },
    /// Print a JSON Schema of an exchange format.
    Schema {
        #[arg(value_enum)]
        format: SchemaFormat,
    },
}

#[derive(Debug, Subcommand)]
enum ModelCommand {
    /// Validate a stick model; prints every error with its JSON path.
    Validate { file: PathBuf },
    /// Mass, CG, inertia, wing planform, counts and the first natural modes.
    Summary {
        file: PathBuf,
        #[arg(long, value_enum, default_value_t = OutputFormat::Json)]
        format: OutputFormat,
        /// Number of modes to list (rigid-body modes included).
        #[arg(long, default_value_t = flexloads::analysis::SUMMARY_MODES)]
        modes: usize,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum OutputFormat {
    Json,
    Table,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum SchemaFormat {
    /// `flexloads/analysis/1` (api/analysis.schema.json).
    Analysis,
    /// `flexloads/study/1` (api/study.schema.json).
    Study,
    /// `flexloads/stick-model/1` (api/stick-model.schema.json).
    StickModel,
}

/// Writes to stdout; a closed pipe (the reader took what it wanted) exits with status 0 and no
/// message, any other write error with status 2.
pub fn write_stdout(args: std::fmt::Arguments) {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    if let Err(e) = stdout.write_fmt(args).and_then(|()| stdout.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("flexloads: standard output: {e}");
        std::process::exit(2);
    }
}

/// Errors the CLI reports before exiting with status 2.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    #[error("writing CSV: {0}")]
    Csv(#[from] csv::Error),
    #[error(transparent)]
    Encode(#[from] flexloads::jobs::EncodeError),
    #[error(transparent)]
    Summary(#[from] flexloads::analysis::SummaryError),
    #[error("benchmark failed: {0}")]
    Bench(String),
    #[error("{0}")]
    Service(String),
}

/// Runs one command; `Ok` carries the exit status (1 for an invalid model).
pub fn run(cli: Cli) -> Result<ExitCode, CliError> {
    match cli.command {
        Command::Model {
            command: ModelCommand::Validate { file },
        } => model::validate(&file),
        Command::Model {
            command:
                ModelCommand::Summary {
                    file,
                    format,
                    modes,
                },
        } => model::summary(&file, format == OutputFormat::Table, modes),
        Command::Generate(args) => generate::run(&args),
        Command::Import { command } => import::run(&command),
        Command::ExtractStick(args) => extract::run(&args),
        Command::Export { command } => export::run(&command),
        Command::Bench(args) => bench::run(&args),
        Command::Run(args) => run::run(&args),
        Command::Study(args) => study::run(&args),
        Command::Flutter(args) => flutter::run(&args),
        Command::Serve(args) => service::serve_command(&args),
        Command::Worker { database, worker } => service::worker_command(&database, &worker),
        Command::Migrate { database } => service::migrate_command(&database),
        Command::Keys { database, command } => service::keys_command(&database, &command),
        Command::Schema { format } => {
            let schema = match format {
                SchemaFormat::Analysis => flexloads::analysis::AnalysisRequest::json_schema(),
                SchemaFormat::Study => flexloads::study::StudyDefinition::json_schema(),
                SchemaFormat::StickModel => flexloads::model::StickModel::json_schema(),
            };
            outln!("{}", serde_json::to_string_pretty(&schema)?);
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn read(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|source| CliError::Io {
        path: path.to_owned(),
        source,
    })
}
