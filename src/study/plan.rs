//! Expansion of a study into design points and analyses (DESIGN §8): every parameter's grid
//! values become models (deltas applied by [`super::apply`]), identical models are one design
//! point, and each design point × gust × kinematics is one analysis, identical analyses once.
//!
//! **Content keys.** An analysis is identified by FNV-1a-64 over its canonical document
//! `{"code_version":V,"model":M,"flight":F,"gust":G,"options":O,"kinematics":K}` (and
//! `"trim":T` last when the study names a pitch trim variable), each part the compact
//! serde_json text of the crate's types (fixed field order, shortest round-trip floats), M the
//! model *after* deltas in SI. This is a content key for reuse, not a security hash; a
//! key shared by two analyses that differ (checked structurally) is reported as an error.

use std::collections::BTreeMap;
use std::io::Write;

use serde::Serialize;

use super::apply::{AppliedModel, apply};
use super::definition::{ExpandedGust, StudyDefinition, StudyError};
use super::delta::DesignDelta;
use super::monitor::{Monitor, resolve_monitors};
use super::parameter::{ParameterAxis, check_names};
use super::range::ParameterRange;
use super::sensitivity::{Grid, Scheme};
use crate::analysis::{
    ANALYSIS_SCHEMA, AnalysisOptions, AnalysisRequest, FlightSpec, KinematicsChoice, ModelSource,
    TrimSpec, pitch_control_issue, tip_names,
};
use crate::model::StickModel;
use crate::structure::Kinematics;

/// Version of the code that a content key includes.
pub const CODE_VERSION: &str = env!("CARGO_PKG_VERSION");
/// The kinematics of every design point, in mapping order: linear, then nonlinear.
pub const KINEMATICS: [Kinematics; 2] = [Kinematics::Linear, Kinematics::Nonlinear];

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

/// FNV-1a, 64 bit, as a streaming writer (content key, not a cryptographic hash).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(FNV_OFFSET)
    }
    fn feed(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(FNV_PRIME);
        }
    }
    fn json<T: Serialize + ?Sized>(&mut self, value: &T) {
        // Writing into the hash cannot fail, and the crate's types always serialise.
        let _ = serde_json::to_writer(&mut *self, value);
    }
}

impl Write for Fnv {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.feed(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// FNV-1a-64 of `bytes`.
pub fn fnv1a_64(bytes: &[u8]) -> u64 {
    let mut h = Fnv::new();
    h.feed(bytes);
    h.0
}

fn hex(key: u64) -> String {
    format!("{key:016x}")
}

/// One parameter value on its grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Member {
    /// Index of the parameter entry in the study.
    pub parameter: usize,
    pub k: i64,
    pub value: f64,
}

/// A unique model of the study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignPoint {
    /// FNV-1a-64 of the model's canonical JSON (hex).
    pub model_key: String,
    /// Every (parameter, value) that produced this model; the unchanged model has one member
    /// per parameter whose baseline is its natural one.
    pub members: Vec<Member>,
    /// The deltas of the first member: `apply(baseline model, deltas)` reproduces the model.
    pub deltas: Vec<DesignDelta>,
    /// Warnings of applying them.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// A unique analysis: one design point, gust and kinematics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlannedAnalysis {
    /// FNV-1a-64 of the canonical document (hex).
    pub key: String,
    pub design_point: usize,
    /// First index in the expanded gust list with this gust.
    pub gust: usize,
    pub kinematics: Kinematics,
}

/// One parameter entry expanded.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParameterPlan {
    /// The preset's or generic parameter's name.
    pub parameter: String,
    /// Unit of its value.
    pub unit: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    /// JSON path of the entry (`$.parameters[0]`).
    pub path: String,
    pub scheme: Scheme,
    pub grid: Grid,
    /// Design point of every grid point, k ascending.
    pub design_points: Vec<usize>,
    /// Findings about the entry (deltas that change the model at the baseline value).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// A study expanded into unique design points and analyses.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyPlan {
    pub code_version: &'static str,
    pub flight: FlightSpec,
    /// The pitch trim variable of every analysis (absent: the first control variable).
    #[serde(skip_serializing_if = "TrimSpec::is_default")]
    pub trim: TrimSpec,
    /// The monitored quantities, the headline first (the wing-root bending moment by default).
    pub monitors: Vec<Monitor>,
    pub options: AnalysisOptions,
    pub allowable_error: f64,
    pub gusts: Vec<ExpandedGust>,
    pub parameters: Vec<ParameterPlan>,
    pub design_points: Vec<DesignPoint>,
    pub analyses: Vec<PlannedAnalysis>,
    /// `mapping[design_point][gust]` = analysis indices for [`KINEMATICS`] (linear, nonlinear).
    pub mapping: Vec<Vec<[usize; 2]>>,
    /// Σ over parameters of grid points (before sharing).
    pub requested_design_points: usize,
    /// Σ over parameters of grid points × gusts × 2 kinematics (before sharing).
    pub requested_analyses: usize,
    /// requested_analyses − unique analyses: analyses computed once and reused.
    pub shared_count: usize,
    /// The model of every design point (SI, deltas applied, valid); not serialised.
    #[serde(skip)]
    pub models: Vec<StickModel>,
}

impl StudyPlan {
    /// Index of the analysis of `design_point` under `gust` and `kinematics`.
    pub fn analysis(&self, design_point: usize, gust: usize, kinematics: Kinematics) -> usize {
        let [l, n] = self.mapping[design_point][gust];
        match kinematics {
            Kinematics::Linear => l,
            Kinematics::Nonlinear => n,
        }
    }

    /// The canonical document whose FNV-1a-64 is the analysis key.
    pub fn canonical_json(&self, analysis: usize) -> String {
        let a = &self.analyses[analysis];
        canonical_analysis(
            &self.models[a.design_point],
            &self.flight,
            &self.gusts[a.gust].spec,
            &self.options,
            &self.trim,
            a.kinematics,
        )
    }

    /// A self-contained request (inline model) that runs analysis `analysis`.
    pub fn request(&self, analysis: usize) -> AnalysisRequest {
        let a = &self.analyses[analysis];
        AnalysisRequest {
            schema: ANALYSIS_SCHEMA.into(),
            model: ModelSource::Inline(Box::new(self.models[a.design_point].clone())),
            flight: self.flight,
            gust: self.gusts[a.gust].spec,
            trim: self.trim.clone(),
            kinematics: match a.kinematics {
                Kinematics::Linear => KinematicsChoice::Linear,
                Kinematics::Nonlinear => KinematicsChoice::Nonlinear,
            },
            options: self.options,
        }
    }
}

/// The canonical document of one analysis (`model` in SI): the content that identifies it.
fn canonical_analysis(
    model: &StickModel,
    flight: &FlightSpec,
    gust: &crate::analysis::GustSpec,
    options: &AnalysisOptions,
    trim: &TrimSpec,
    kinematics: Kinematics,
) -> String {
    let mut out = Vec::new();
    write_prefix(&mut out, model);
    write_suffix(&mut out, flight, gust, options, trim, kinematics);
    String::from_utf8(out).unwrap_or_default()
}

fn write_prefix<W: Write>(out: &mut W, model: &StickModel) {
    let _ = write!(out, "{{\"code_version\":");
    let _ = serde_json::to_writer(&mut *out, CODE_VERSION);
    let _ = write!(out, ",\"model\":");
    let _ = serde_json::to_writer(&mut *out, model);
}

fn write_suffix<W: Write>(
    out: &mut W,
    flight: &FlightSpec,
    gust: &crate::analysis::GustSpec,
    options: &AnalysisOptions,
    trim: &TrimSpec,
    kinematics: Kinematics,
) {
    let _ = write!(out, ",\"flight\":");
    let _ = serde_json::to_writer(&mut *out, flight);
    let _ = write!(out, ",\"gust\":");
    let _ = serde_json::to_writer(&mut *out, gust);
    let _ = write!(out, ",\"options\":");
    let _ = serde_json::to_writer(&mut *out, options);
    let _ = write!(out, ",\"kinematics\":");
    let _ = serde_json::to_writer(&mut *out, &kinematics);
    // Absent by default, so the keys of studies that name no trim variable are unchanged.
    if !trim.is_default() {
        let _ = write!(out, ",\"trim\":");
        let _ = serde_json::to_writer(&mut *out, trim);
    }
    let _ = write!(out, "}}");
}

/// Expands `study` about `model` (the resolved `study.model`): checks the definition, applies
/// each parameter's deltas at every grid value, shares identical models and analyses.
pub fn plan(study: &StudyDefinition, model: &StickModel) -> Result<StudyPlan, StudyError> {
    study.check()?;
    let monitors = checked_monitors(study, model)?;
    let grids = study.grids()?;
    let gusts = study.expand_gusts()?;
    let mut points = DesignPoints::default();
    let unchanged = apply(model, &[]).ok().map(|a| a.model);
    let parameters = study
        .parameters
        .iter()
        .zip(grids)
        .enumerate()
        .map(|(i, (range, grid))| {
            parameter_plan(i, range, grid, model, unchanged.as_ref(), &mut points)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (analyses, mapping) = plan_analyses(study, &points.prefixes, &gusts)?;
    let requested_design_points: usize = parameters.iter().map(|p| p.grid.len()).sum();
    let requested_analyses = requested_design_points * gusts.len() * KINEMATICS.len();
    Ok(StudyPlan {
        code_version: CODE_VERSION,
        flight: study.flight,
        trim: study.trim.clone(),
        monitors,
        options: study.options,
        allowable_error: study.allowable_error,
        gusts,
        parameters,
        design_points: points.design_points,
        shared_count: requested_analyses - analyses.len(),
        analyses,
        mapping,
        requested_design_points,
        requested_analyses,
        models: points.models,
    })
}

/// The monitored quantities of `study` on `model`, with the pitch trim variable checked too:
/// every issue of both at once.
fn checked_monitors(
    study: &StudyDefinition,
    model: &StickModel,
) -> Result<Vec<Monitor>, StudyError> {
    let mut issues: Vec<crate::model::ValidationIssue> = pitch_control_issue(&study.trim, model)
        .into_iter()
        .collect();
    let monitors = resolve_monitors(study.monitor.as_deref(), model, || {
        model
            .clone()
            .validate()
            .map(|v| tip_names(&v))
            .unwrap_or_default()
    })
    .unwrap_or_else(|e| {
        issues.extend(e);
        Vec::new()
    });
    if !issues.is_empty() {
        return Err(StudyError::Invalid { issues });
    }
    Ok(monitors)
}

/// The unique models of a study as they are found, with their key prefixes.
#[derive(Default)]
struct DesignPoints {
    design_points: Vec<DesignPoint>,
    models: Vec<StickModel>,
    prefixes: Vec<Fnv>,
    by_model: BTreeMap<u64, usize>,
}

impl DesignPoints {
    /// The design point of `applied` (a new one unless an identical model has one), with
    /// `member` added to it; a key shared by different models is an error at `path`.
    fn add(
        &mut self,
        applied: AppliedModel,
        deltas: Vec<DesignDelta>,
        member: Member,
        path: &str,
    ) -> Result<usize, StudyError> {
        let mut model_hash = Fnv::new();
        model_hash.json(&applied.model);
        match self.by_model.get(&model_hash.0) {
            Some(&dp) if self.models[dp] == applied.model => {
                self.design_points[dp].members.push(member);
                Ok(dp)
            }
            Some(_) => Err(StudyError::KeyCollision {
                path: path.to_string(),
                key: hex(model_hash.0),
            }),
            None => {
                let mut prefix = Fnv::new();
                write_prefix(&mut prefix, &applied.model);
                self.by_model.insert(model_hash.0, self.design_points.len());
                self.design_points.push(DesignPoint {
                    model_key: hex(model_hash.0),
                    members: vec![member],
                    deltas,
                    warnings: applied.warnings,
                });
                self.models.push(applied.model);
                self.prefixes.push(prefix);
                Ok(self.design_points.len() - 1)
            }
        }
    }
}

/// Parameter `i` of the study: its deltas applied to `model` at every grid value, each model
/// added to `points`.
fn parameter_plan(
    i: usize,
    range: &ParameterRange,
    grid: Grid,
    model: &StickModel,
    unchanged: Option<&StickModel>,
    points: &mut DesignPoints,
) -> Result<ParameterPlan, StudyError> {
    let path = format!("$.parameters[{i}]");
    check_names(&range.parameter, model).map_err(|u| StudyError::Invalid {
        issues: vec![crate::model::ValidationIssue {
            code: if u.path.ends_with(".mass") {
                "unknown_mass"
            } else {
                "unknown_component"
            },
            path: format!("{path}{}", u.path),
            found: u.found,
            expected: u.expected,
        }],
    })?;
    let axis = range.parameter.generic();
    let mut design_points = Vec::with_capacity(grid.len());
    let mut warnings = Vec::new();
    for k in grid.ks() {
        let value = grid.value(k);
        let deltas = axis.deltas(value);
        let applied = apply(model, &deltas).map_err(|source| StudyError::Delta {
            path: delta_path(&range.parameter, &path, &source),
            value,
            source,
        })?;
        if k == 0 && unchanged.is_some_and(|u| !same_design(u, &applied.model)) {
            warnings.push(format!(
                "{path}: the deltas change the model at the baseline value {value}, so ζ is \
                 about another design than the unchanged model"
            ));
        }
        let member = Member {
            parameter: i,
            k,
            value,
        };
        design_points.push(points.add(applied, deltas, member, &path)?);
    }
    Ok(ParameterPlan {
        parameter: range.parameter.name().into(),
        unit: range.parameter.unit().into(),
        label: range.label.clone(),
        path,
        scheme: range.scheme,
        grid,
        design_points,
        warnings,
    })
}

/// `[design point][gust] → [linear, nonlinear]` analysis index.
type AnalysisMapping = Vec<Vec<[usize; 2]>>;

/// The analyses of every design point × gust × kinematics, identical ones once (by content
/// key), and the mapping `[design point][gust] → [linear, nonlinear]` analysis.
fn plan_analyses(
    study: &StudyDefinition,
    prefixes: &[Fnv],
    gusts: &[ExpandedGust],
) -> Result<(Vec<PlannedAnalysis>, AnalysisMapping), StudyError> {
    let mut analyses: Vec<PlannedAnalysis> = Vec::new();
    let mut by_key: BTreeMap<u64, usize> = BTreeMap::new();
    let mut mapping = Vec::with_capacity(prefixes.len());
    for (dp, prefix) in prefixes.iter().enumerate() {
        let mut row = Vec::with_capacity(gusts.len());
        for (g, gust) in gusts.iter().enumerate() {
            let mut pair = [0; 2];
            for (slot, kinematics) in KINEMATICS.into_iter().enumerate() {
                let mut key = *prefix;
                write_suffix(
                    &mut key,
                    &study.flight,
                    &gust.spec,
                    &study.options,
                    &study.trim,
                    kinematics,
                );
                pair[slot] = match by_key.get(&key.0) {
                    Some(&a) => {
                        let same = &analyses[a];
                        if same.design_point != dp
                            || gusts[same.gust].spec != gust.spec
                            || same.kinematics != kinematics
                        {
                            return Err(StudyError::KeyCollision {
                                path: gust.source.clone(),
                                key: hex(key.0),
                            });
                        }
                        a
                    }
                    None => {
                        by_key.insert(key.0, analyses.len());
                        analyses.push(PlannedAnalysis {
                            key: hex(key.0),
                            design_point: dp,
                            gust: g,
                            kinematics,
                        });
                        analyses.len() - 1
                    }
                };
            }
            row.push(pair);
        }
        mapping.push(row);
    }
    Ok((analyses, mapping))
}

/// Where a delta error points: a generic parameter's delta (`$.parameters[2].deltas[0]`), or the
/// entry of a preset, whose deltas are not in the document.
fn delta_path(axis: &ParameterAxis, entry: &str, e: &super::error::DeltaError) -> String {
    match axis {
        ParameterAxis::Generic(_) => e
            .path(&format!("{entry}.deltas"))
            .unwrap_or_else(|| entry.to_string()),
        ParameterAxis::Preset(_) => entry.to_string(),
    }
}

/// Whether `changed` is `unchanged` up to the thin-walled boxes a stiffness delta fits and
/// records where the model has none (they change no number the analyses use).
fn same_design(unchanged: &StickModel, changed: &StickModel) -> bool {
    let mut c = changed.clone();
    for (cc, uc) in c.components.iter_mut().zip(&unchanged.components) {
        for (ce, ue) in cc.elements.iter_mut().zip(&uc.elements) {
            if ue.section.thin_walled_box.is_none() {
                ce.section.thin_walled_box = None;
            }
        }
    }
    c == *unchanged
}
