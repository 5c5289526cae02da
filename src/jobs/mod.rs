//! Jobs: running analyses (DESIGN §9). A local pool of compute threads for batch studies from
//! the CLI; the service's worker pool that claims runs from the database queue with leases;
//! the translation of submissions into runs and of finished runs into study results.
//!
//! Must not: do numerics itself (it calls `analysis`/`study`), parse HTTP, or run CPU-heavy
//! work on async runtime threads.

mod executor;
mod heartbeat;
mod local_pool;
mod run_failure;
mod run_spec;
mod study_finish;
mod study_runner;
mod submission;
mod worker;

pub use executor::{DesignPointCache, DesignPointKey, QUANTITIES, RIGID_BODY, RunOutput, execute};
pub use local_pool::{default_threads, run_parallel};
pub use run_failure::{RunFailure, panic_message};
pub use run_spec::{
    CanonicalModel, EncodeError, RunSpec, analysis_provenance, kinematics_name, new_run,
    run_provenance, study_provenance,
};
pub use study_finish::{StudyOutcome, finish_study};
pub use study_runner::{AnalysisFailure, StudyRun, StudyRunError, run_study, study_results};
pub use submission::{
    PlannedStudy, SubmissionError, SubmissionLimits, UploadedModel, analysis_runs,
    check_pitch_control, plan_study, prepare_upload, read_analysis, read_study, study_runs,
    validate_inline, validate_upload,
};
pub use worker::{StopClaiming, WorkerConfig, WorkerPool, WorkerStats};
