//! Analyses of a validated model (DESIGN §7): the model summary, the aeroelastic model with
//! its time-domain coupling, trim of the free-flying aircraft, gust response.

mod aero_forcing;
mod aeroelastic;
mod flight_motion;
mod flight_spec;
mod flutter;
mod gust_response;
mod model_summary;
mod request;
mod request_check;
mod result_numbers;
mod run_result;
mod station_axes;
mod steady_aero;
mod step_check;
mod trim;
mod trim_error;
mod trim_report;
mod trim_step;
mod trim_tangent;

/// The lower layers' failures a run can end with, for the service to classify.
pub use crate::aero::{CompressibilityError, GustError};
pub use crate::structure::{FailureReason, NonlinearError, Reached};
pub use aero_forcing::AeroForcing;
pub use aeroelastic::{
    AeroelasticError, AeroelasticModel, FlightPoint, STANDARD_GRAVITY, VlmCache, state_at_rest,
};
pub use flight_motion::{MotionRecorder, RigidBodyHistory, TipDeflectionHistory, tip_names};
pub use flutter::{
    BodyRoot, DIVERGENCE_MODES, FlutterError, FlutterOptions, FreeFlutterOptions, FreeInstability,
    FreeSpeedPoint, FreeStabilityResult, Instability, NonlinearFlutterOptions,
    NonlinearFlutterPoint, RIGID_MOTIONS, RigidMotion, Root, SpeedPoint, StabilityResult,
    StaticDeflection, StaticDivergence, divergence_behind, flutter_sweep, free_flutter_sweep,
    nonlinear_flutter, static_divergence,
};
pub use gust_response::{
    GustResponse, GustRunError, GustRunOptions, Peak, RunDiagnostics, StationHistory, StationPeaks,
    element_end_loads, gust_response, station_loads,
};
pub use model_summary::{
    AeroSummary, Counts, ModeSummary, ModelSummary, SUMMARY_MODES, SpanwiseLiftSlope, SummaryError,
};
pub use request::{
    ANALYSIS_SCHEMA, AnalysisError, AnalysisOptions, AnalysisRequest, AnalysisResult,
    Compressibility, FlightReport, FlightSpec, GustAxis, GustSense, GustSpec, Increment,
    KinematicsChoice, ModelSource, TrimSpec, control_variables, pitch_control_issue, run_analysis,
};
pub(crate) use request_check::Issues;
pub use request_check::{
    OUT_OF_RANGE, flight_issues, gust_issues, options_issues, schema_issue, with_id,
};
pub use result_numbers::{
    NOISE_FLOOR_RELATIVE, NoiseFloor, Provenance, TIME_UNIT, code_version, on_step_grid,
};
pub use run_result::{
    LoadPeaks, MissingPeaks, Quantity, RunPeaks, RunResult, StationResult, TipResult, peaks_of,
    run_units,
};
pub use station_axes::{StationAxesHistory, element_to_station, station_components};
pub use step_check::{
    INCREMENT_STEP_TOLERANCE, IncrementStepChange, NEGLIGIBLE_INCREMENT, NEGLIGIBLE_LOAD,
    RunStepChange, STEP_TOLERANCE, StationStepChange, StepConvergence, step_convergence,
};
pub use trim::{ControlSurfaceReport, TrimError, TrimOptions, TrimReport, TrimState, trim};
