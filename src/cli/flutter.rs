//! `flexloads flutter MODEL.json`: flutter and divergence of a clamped model over a speed sweep,
//! and optionally the nonlinear-flutter curve against static tip deflection; with
//! `--support free`, the trimmed free aircraft (flutter, rigid-body flutter, divergence, short
//! period and Dutch roll per speed).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};
use flexloads::analysis::{
    FlutterOptions, FreeFlutterOptions, NonlinearFlutterOptions, flutter_sweep, free_flutter_sweep,
    nonlinear_flutter,
};
use flexloads::model::ValidatedModel;
use flexloads::model::parse_and_validate;
use flexloads::structure::Kinematics;
use serde_json::json;

use super::{CliError, read};

/// How the model is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Support {
    /// Clamped where the model says (a wing in a wind tunnel).
    Clamped,
    /// The free-flying aircraft, trimmed in level flight at every speed.
    Free,
}

#[derive(Debug, Args)]
pub struct FlutterArgs {
    /// A clamped stick model (a wing in a wind tunnel), or a free aircraft with `--support free`.
    model: PathBuf,
    /// Clamped model, or the trimmed free aircraft.
    #[arg(long, value_enum, default_value_t = Support::Clamped)]
    support: Support,
    /// Free aircraft: linearise about the nonlinear (deformed 1-g) trim instead of the jig.
    #[arg(long)]
    nonlinear: bool,
    /// Modal structural damping ratio of the elastic modes.
    #[arg(long, default_value_t = 0.0)]
    damping: f64,
    /// Air density [kg/m³].
    #[arg(long)]
    density: f64,
    /// Lowest sweep speed [m/s].
    #[arg(long, default_value_t = 5.0)]
    from: f64,
    /// Highest sweep speed [m/s].
    #[arg(long)]
    to: f64,
    /// Number of sweep speeds.
    #[arg(long, default_value_t = 60)]
    points: usize,
    /// Structural modes in the basis.
    #[arg(long, default_value_t = 16)]
    modes: usize,
    /// Strip lift slopes with the vortex-lattice 3D correction.
    #[arg(long)]
    vlm: bool,
    /// Static tip deflections [m] for the nonlinear-flutter curve (comma separated).
    #[arg(long, value_delimiter = ',')]
    tip_deflections: Vec<f64>,
}

pub fn run(args: &FlutterArgs) -> Result<ExitCode, CliError> {
    let model = match parse_and_validate(&read(&args.model)?) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("invalid model:");
            e.issues().iter().for_each(|i| eprintln!("  {i}"));
            return Ok(ExitCode::from(1));
        }
    };
    let mut options = FlutterOptions::new(args.density, args.from, args.to, args.points);
    options.modes = args.modes;
    options.vlm = args.vlm;
    options.structural_damping = args.damping;
    if args.support == Support::Free {
        return free(&model, options, args);
    }
    if args.nonlinear {
        eprintln!(
            "--nonlinear applies to --support free (use --tip-deflections for a clamped model)"
        );
        return Ok(ExitCode::from(2));
    }
    let sweep = match flutter_sweep(&model, &options) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("stability analysis failed: {e}");
            return Ok(ExitCode::from(3));
        }
    };
    let curve = if args.tip_deflections.is_empty() {
        None
    } else {
        match nonlinear_flutter(
            &model,
            &args.tip_deflections,
            &NonlinearFlutterOptions::new(options.clone()),
        ) {
            Ok(c) => Some(c),
            Err(e) => {
                eprintln!("nonlinear flutter failed: {e}");
                return Ok(ExitCode::from(3));
            }
        }
    };
    let out = json!({
        "model": model.model().name,
        "flutter_speed": sweep.flutter_speed(),
        "flutter_frequency": sweep.flutter_frequency(),
        "divergence_speed": sweep.divergence_speed(),
        "nonlinear_flutter": curve,
        "sweep": sweep,
    });
    outln!("{}", serde_json::to_string_pretty(&out)?);
    Ok(ExitCode::SUCCESS)
}

/// The free-aircraft sweep as JSON.
fn free(
    model: &ValidatedModel,
    flutter: FlutterOptions,
    args: &FlutterArgs,
) -> Result<ExitCode, CliError> {
    if !args.tip_deflections.is_empty() {
        eprintln!("--tip-deflections applies to clamped models only");
        return Ok(ExitCode::from(2));
    }
    let options = FreeFlutterOptions {
        kinematics: if args.nonlinear {
            Kinematics::Nonlinear
        } else {
            Kinematics::Linear
        },
        ..FreeFlutterOptions::new(flutter)
    };
    let result = match free_flutter_sweep(model, &options) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("stability analysis failed: {e}");
            return Ok(ExitCode::from(3));
        }
    };
    let out = json!({
        "model": model.model().name,
        "support": "free",
        "flutter": result.flutter,
        "rigid_body_flutter": result.rigid_body_flutter,
        "divergence": result.divergence,
        "static_instability": result.static_instability,
        "sweep": result,
    });
    outln!("{}", serde_json::to_string_pretty(&out)?);
    Ok(ExitCode::SUCCESS)
}
