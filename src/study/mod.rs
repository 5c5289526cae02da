//! Sensitivity studies (DESIGN §8). Today: design deltas as data and their application to a
//! stick model — wing box stiffness (paper Eq. 2–6), component translation, mass and section
//! scaling — composed in order and validated after each one. No I/O.

mod apply;
mod definition;
mod delta;
mod error;
mod plan;
mod results;
mod sensitivity;
mod wing_box;

pub use apply::{AppliedModel, DeltaOutcome, apply};
pub use definition::{
    Cs25Sweep, DEFAULT_ALLOWABLE_ERROR, ExpandedGust, MAX_POINTS_PER_PARAMETER, ParameterRange,
    STEP_TOLERANCE, STUDY_SCHEMA, StudyDefinition, StudyError, check_flight_and_options,
};
pub use delta::{DesignDelta, Parameter, SectionProperty, names};
pub use error::DeltaError;
pub use plan::{
    CODE_VERSION, DesignPoint, KINEMATICS, Member, ParameterPlan, PlannedAnalysis, StudyPlan,
    fnv1a_64, plan,
};
pub use results::{
    DesignPointResult, GoverningPeak, GustPeaks, ParameterResult, PeakChange, PeakPair, PeaksError,
    RankEntry, SeriesResult, Side, StudyResults, evaluate,
};
pub use sensitivity::{
    Derivative, Grid, PredictionCheck, Richardson, Scheme, Verdict, check_prediction, derivative,
    difference, peak_change, rank,
};
pub use wing_box::{
    ALUMINIUM_SHEAR_MODULUS, ALUMINIUM_YOUNGS_MODULUS, I11_TOLERANCE, MAX_HEIGHT_RATIO,
    MAX_NORMALISED_I11, StiffnessOutcome, fit_equivalent_box,
};
