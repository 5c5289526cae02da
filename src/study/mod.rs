//! Sensitivity studies (DESIGN §8): design deltas as data and their application to a stick
//! model — wing box stiffness (paper Eq. 2–6), component translation, mass scaling and moving,
//! section scaling, sweep, dihedral, surface size, rigid components — study parameters (Table 1 presets or generic linear maps of the value),
//! the expansion into design points and analyses, and the finite-difference results. No I/O.

mod apply;
mod definition;
mod delta;
mod error;
mod geometry;
mod limits;
mod linear;
mod monitor;
mod parameter;
mod plan;
mod range;
mod results;
mod rigid;
mod sensitivity;
mod wing_box;

pub use apply::{AppliedModel, DeltaOutcome, apply};
pub use definition::{
    Cs25Sweep, DEFAULT_ALLOWABLE_ERROR, ExpandedGust, MAX_POINTS_PER_PARAMETER, STEP_TOLERANCE,
    STUDY_SCHEMA, StudyDefinition, StudyError, check_flight_and_options,
};
pub use delta::{DeltaTemplate, DesignDelta, SectionProperty, SizeExponents, SizeLaw};
pub use error::DeltaError;
pub use geometry::{MAX_ANGLE_DEG, MAX_SCALE};
pub use limits::{MAX_DESIGN_POINTS, MAX_GUSTS, MAX_PARAMETERS, MAX_REQUESTED_ANALYSES};
pub use linear::Linear;
pub use monitor::{Monitor, MonitorSpec, monitor_issues, resolve_monitors, root_station};
pub use parameter::{GenericParameter, Parameter, ParameterAxis, UnknownName, check_names, names};
pub use plan::{
    CODE_VERSION, DesignPoint, KINEMATICS, Member, ParameterPlan, PlannedAnalysis, StudyPlan,
    fnv1a_64, plan,
};
pub use range::{MAX_NAME_LENGTH, ParameterRange};
pub use results::{
    DesignPointResult, GoverningPeak, GustPeaks, MonitorResults, ParameterResult, PeakChange,
    PeakPair, PeaksError, RankEntry, SeriesResult, Side, StudyResults, evaluate,
    evaluate_monitored,
};
pub use sensitivity::{
    Derivative, Grid, PredictionCheck, Richardson, Scheme, Verdict, check_prediction, derivative,
    difference, peak_change, rank,
};
pub use wing_box::{
    ALUMINIUM_SHEAR_MODULUS, ALUMINIUM_YOUNGS_MODULUS, I11_TOLERANCE, MAX_HEIGHT_RATIO,
    MAX_NORMALISED_I11, StiffnessOutcome, fit_equivalent_box,
};
