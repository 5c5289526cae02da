//! The stick model with its segments' sections replaced by those of unit-load cases
//! (paper §II.C, Eq. 7–12), and the report of what was replaced.
//!
//! All quantities stay in the stick model's declared unit system: the unit loads are one force
//! (moment) unit of that system and the displacements are in its lengths and radians.

use std::collections::{BTreeMap, BTreeSet};

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

use super::flexibility::{
    ExtractedStiffness, SegmentFlexibility, relative_deformation, stiffness_from_flexibility,
};
use super::load_path::LoadGraph;
use super::nodes::{Label, NodeTable};
use super::reading::Reading;
use super::{LoadComponent, SegmentIssue, UnitLoadCases, UnitLoadError};
use crate::model::{Boundary, Component, NodeRef, Section, StickModel};

/// What to extract.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ExtractOptions {
    /// Nodes the unit-load runs were clamped at; default: the stick model's clamped nodes.
    pub support: Vec<NodeRef>,
    /// Components whose elements get new sections; default: every component.
    pub components: Vec<String>,
    /// Also the shear stiffnesses of Eq. 8–9 (else the sections become Euler–Bernoulli).
    pub shear: bool,
}

/// The stiffness fields of a section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SectionStiffness {
    pub ea: f64,
    pub gj: f64,
    pub ei1: f64,
    pub ei2: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ga1: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ga2: Option<f64>,
}

impl SectionStiffness {
    fn of(s: &Section) -> SectionStiffness {
        SectionStiffness {
            ea: s.ea,
            gj: s.gj,
            ei1: s.ei1,
            ei2: s.ei2,
            ga1: s.ga1,
            ga2: s.ga2,
        }
    }
}

/// One replaced section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentReport {
    pub component: String,
    pub element: String,
    /// `component/node` of the end toward the support (paper j1).
    pub support_side_node: String,
    /// `component/node` of the loaded end (paper j2).
    pub loaded_node: String,
    pub length: f64,
    /// Case id of each unit load used, fx … mz.
    pub cases: BTreeMap<LoadComponent, String>,
    pub before: SectionStiffness,
    pub after: SectionStiffness,
    /// Relative rounding bound of each new stiffness, from the digits of the data.
    pub resolution: SectionStiffness,
    /// Largest normalised coupling an uncoupled beam leaves out.
    pub coupling: f64,
    /// Largest asymmetry of the flexibility beyond rounding.
    pub asymmetry: f64,
    /// Section fields dropped because the new stiffnesses no longer match them.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub removed: Vec<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// What an extraction replaced and what it left aside.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExtractionReport {
    /// `component/node` of each support node.
    pub support: Vec<String>,
    pub shear: bool,
    pub segments: Vec<SegmentReport>,
    /// Cases whose load no extracted segment uses (e.g. loads at the support).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub unused_cases: Vec<String>,
    /// Node labels of the data that are not stick nodes (a detailed model's other grids).
    pub unmatched_node_labels: usize,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

/// The stick model with new sections and its report.
#[derive(Debug, Clone, PartialEq)]
pub struct Extraction {
    pub model: StickModel,
    pub report: ExtractionReport,
}

/// Unit-load cases indexed by loaded node and component, with displacements by flat node.
struct CaseIndex<'a> {
    by_load: BTreeMap<(usize, LoadComponent), usize>,
    displacements: Vec<BTreeMap<usize, &'a [Reading; 6]>>,
    unmatched: usize,
}

fn index_cases<'a>(
    cases: &'a UnitLoadCases,
    nodes: &NodeTable,
) -> Result<CaseIndex<'a>, UnitLoadError> {
    let mut index = CaseIndex {
        by_load: BTreeMap::new(),
        displacements: Vec::with_capacity(cases.cases.len()),
        unmatched: 0,
    };
    let mut unmatched: BTreeSet<&str> = BTreeSet::new();
    let parse = |at: &crate::model::nastran::SourceLine, message: String| UnitLoadError::Parse {
        at: at.clone(),
        message,
    };
    for (k, case) in cases.cases.iter().enumerate() {
        let loaded = match nodes.resolve(&case.loaded_node) {
            Label::Node(n) => n,
            Label::Unknown => {
                return Err(parse(
                    &case.at,
                    format!(
                        "case {}: loaded node {} is not a node of the stick model",
                        case.id, case.loaded_node
                    ),
                ));
            }
            Label::Ambiguous(names) => {
                return Err(parse(
                    &case.at,
                    format!(
                        "case {}: loaded node {} names {}: write component/node",
                        case.id,
                        case.loaded_node,
                        names.join(" and ")
                    ),
                ));
            }
        };
        if let Some(&first) = index.by_load.get(&(loaded, case.load)) {
            return Err(parse(
                &case.at,
                format!(
                    "cases {} and {} both load node {} in {}",
                    cases.cases[first].id,
                    case.id,
                    nodes.name(loaded),
                    case.load
                ),
            ));
        }
        index.by_load.insert((loaded, case.load), k);
        let mut by_node = BTreeMap::new();
        for (label, d) in &case.displacements {
            match nodes.resolve(label) {
                Label::Node(n) => {
                    if by_node.insert(n, &d.values).is_some() {
                        return Err(parse(
                            &d.at,
                            format!(
                                "case {}: node {} is given twice (as {label} and another label)",
                                case.id,
                                nodes.name(n)
                            ),
                        ));
                    }
                }
                Label::Unknown => {
                    unmatched.insert(label);
                }
                Label::Ambiguous(names) => {
                    return Err(parse(
                        &d.at,
                        format!(
                            "case {}: node label {label} names {}: write component/node",
                            case.id,
                            names.join(" and ")
                        ),
                    ));
                }
            }
        }
        index.displacements.push(by_node);
    }
    index.unmatched = unmatched.len();
    Ok(index)
}

/// Local axes of a segment (rows x, y, z; x from A to B, y in the plane of x and `v`), as
/// `structure::frame` builds them; `None` if degenerate.
fn segment_axes(a: Vector3<f64>, b: Vector3<f64>, v: Vector3<f64>) -> Option<(Matrix3<f64>, f64)> {
    let axis = b - a;
    let length = axis.norm();
    let ex = axis / length;
    let scale = v.amax();
    if !(length > 0.0 && length.is_finite() && scale > 0.0 && scale.is_finite()) {
        return None;
    }
    let ez = ex.cross(&(v / scale));
    if ez.norm() < 1e-9 {
        return None;
    }
    let ez = ez.normalize();
    let ey = ez.cross(&ex);
    Some((
        Matrix3::from_rows(&[ex.transpose(), ey.transpose(), ez.transpose()]),
        length,
    ))
}

/// Replaces the sections of the stick model's segments by those the unit-load cases give
/// (paper Eq. 7–12); every segment that cannot be extracted is named in the error.
pub fn extract_stick(
    model: &StickModel,
    cases: &UnitLoadCases,
    options: &ExtractOptions,
) -> Result<Extraction, UnitLoadError> {
    let nodes = NodeTable::new(model)?;
    let supports = support_nodes(model, options, &nodes)?;
    check_components(model, options)?;
    let index = index_cases(cases, &nodes)?;

    let (edges, element_edge) = load_edges(model, &nodes);
    let graph = LoadGraph::new(nodes.len(), &edges);

    let positions = node_positions(model);
    let mut out = model.clone();
    let mut issues = Vec::new();
    let mut segments = Vec::new();
    let mut used = BTreeSet::new();
    let data = SegmentData {
        index: &index,
        cases,
        nodes: &nodes,
        supports: &supports,
        positions: &positions,
    };
    for (ci, c) in model.components.iter().enumerate() {
        if !options.components.is_empty() && !options.components.contains(&c.name) {
            continue;
        }
        for (ei, e) in c.elements.iter().enumerate() {
            let issue = |message: String| SegmentIssue {
                component: c.name.clone(),
                element: e.id.clone(),
                message,
            };
            let Some(edge) = element_edge[ci][ei] else {
                issues.push(issue(format!(
                    "its nodes {} and {} are not two distinct nodes of component {}",
                    e.nodes[0], e.nodes[1], c.name
                )));
                continue;
            };
            let [a, b] = edges[edge];
            let Some((rotation, length)) =
                segment_axes(positions[a], positions[b], Vector3::from(e.orientation))
            else {
                issues.push(issue(
                    "has no axes: zero length, or an orientation vector that is zero or \
                     parallel to it"
                        .into(),
                ));
                continue;
            };
            let (held, loaded) = match graph.loaded_end(edge, [a, b], &supports) {
                Ok(ends) => ends,
                Err(m) => {
                    issues.push(issue(m));
                    continue;
                }
            };
            match data.segment([held, loaded], &rotation, length, options.shear) {
                Ok((s, case_ids)) => {
                    used.extend(case_ids.values().cloned());
                    let ends = [nodes.name(held), nodes.name(loaded)];
                    let (new, report) = replaced(c, ei, s, case_ids, cases, ends, length);
                    segments.push(report);
                    out.components[ci].elements[ei].section = new;
                }
                Err(messages) => issues.extend(messages.into_iter().map(issue)),
            }
        }
    }
    if !issues.is_empty() {
        return Err(UnitLoadError::Segments(issues));
    }
    if segments.is_empty() {
        return Err(UnitLoadError::Model(
            "no beam elements in the components to extract".into(),
        ));
    }
    let unused_cases = (0..cases.cases.len())
        .filter(|i| !used.contains(i))
        .map(|i| cases.cases[i].id.clone())
        .collect();
    let support: Vec<String> = supports.iter().map(|n| nodes.name(*n)).collect();
    Ok(Extraction {
        model: out,
        report: ExtractionReport {
            support,
            shear: options.shear,
            segments,
            unused_cases,
            unmatched_node_labels: index.unmatched,
            notes: cases.notes.clone(),
        },
    })
}

/// Every node's position, component by component (the order of [`NodeTable`]).
fn node_positions(model: &StickModel) -> Vec<Vector3<f64>> {
    model
        .components
        .iter()
        .flat_map(|c| c.nodes.iter().map(|n| Vector3::from(n.position)))
        .collect()
}

/// The flat indices of the nodes the unit-load runs were clamped at: `options.support`, else
/// the stick model's clamped nodes.
fn support_nodes(
    model: &StickModel,
    options: &ExtractOptions,
    nodes: &NodeTable,
) -> Result<BTreeSet<usize>, UnitLoadError> {
    let support_refs: Vec<NodeRef> = if options.support.is_empty() {
        match &model.boundary {
            Boundary::Clamped { nodes } => nodes.clone(),
            Boundary::Free => Vec::new(),
        }
    } else {
        options.support.clone()
    };
    if support_refs.is_empty() {
        return Err(UnitLoadError::Model(
            "the stick model is free: name the node(s) the unit-load runs were clamped at \
             (--support COMPONENT/NODE)"
                .into(),
        ));
    }
    let mut supports = BTreeSet::new();
    for r in &support_refs {
        let n = nodes.resolve_ref(r).ok_or_else(|| {
            UnitLoadError::Model(format!(
                "support node {}/{} is not a node of the stick model",
                r.component, r.node
            ))
        })?;
        supports.insert(n);
    }
    Ok(supports)
}

/// Every component `options` names is one of the model's.
fn check_components(model: &StickModel, options: &ExtractOptions) -> Result<(), UnitLoadError> {
    for name in &options.components {
        if !model.components.iter().any(|c| c.name == *name) {
            let all: Vec<&str> = model.components.iter().map(|c| c.name.as_str()).collect();
            return Err(UnitLoadError::Model(format!(
                "component {name} is not in the stick model (it has {})",
                all.join(", ")
            )));
        }
    }
    Ok(())
}

/// The load graph's edges: every beam (numbered first, in model order; its edge per component
/// and element, None for an element without two distinct nodes) and every rigid link.
fn load_edges(model: &StickModel, nodes: &NodeTable) -> (Vec<[usize; 2]>, Vec<Vec<Option<usize>>>) {
    let mut edges: Vec<[usize; 2]> = Vec::new();
    let mut element_edge: Vec<Vec<Option<usize>>> = Vec::new();
    for (ci, c) in model.components.iter().enumerate() {
        let mut row = Vec::with_capacity(c.elements.len());
        for e in &c.elements {
            let ends = (nodes.node(ci, &e.nodes[0]), nodes.node(ci, &e.nodes[1]));
            row.push(match ends {
                (Some(a), Some(b)) if a != b => {
                    edges.push([a, b]);
                    Some(edges.len() - 1)
                }
                _ => None,
            });
        }
        element_edge.push(row);
    }
    for c in &model.connections {
        if let (Some(m), Some(s)) = (nodes.resolve_ref(&c.master), nodes.resolve_ref(&c.slave)) {
            edges.push([m, s]);
        }
    }
    (edges, element_edge)
}

/// The section of element `ei` of `c` with the stiffnesses extracted for it (shear
/// stiffnesses only where extracted, the thin-walled box dropped), and its report; `ends`:
/// the support-side and loaded node names.
fn replaced(
    c: &Component,
    ei: usize,
    s: ExtractedStiffness,
    case_ids: BTreeMap<LoadComponent, usize>,
    cases: &UnitLoadCases,
    ends: [String; 2],
    length: f64,
) -> (Section, SegmentReport) {
    let e = &c.elements[ei];
    let [held, loaded] = ends;
    let old = &e.section;
    let mut removed = Vec::new();
    if old.thin_walled_box.is_some() {
        removed.push("thin_walled_box".to_string());
    }
    if old.ga1.is_some() && s.ga1.is_none() {
        removed.push("ga1".to_string());
    }
    if old.ga2.is_some() && s.ga2.is_none() {
        removed.push("ga2".to_string());
    }
    let new = Section {
        ea: s.ea,
        gj: s.gj,
        ei1: s.ei1,
        ei2: s.ei2,
        ga1: s.ga1,
        ga2: s.ga2,
        thin_walled_box: None,
        ..old.clone()
    };
    let report = SegmentReport {
        component: c.name.clone(),
        element: e.id.clone(),
        support_side_node: held,
        loaded_node: loaded,
        length,
        cases: case_ids
            .into_iter()
            .map(|(k, i)| (k, cases.cases[i].id.clone()))
            .collect(),
        before: SectionStiffness::of(old),
        after: SectionStiffness::of(&new),
        resolution: SectionStiffness {
            ea: s.resolution[0],
            gj: s.resolution[1],
            ei1: s.resolution[2],
            ei2: s.resolution[3],
            ga1: s.ga1.map(|_| s.resolution[4]),
            ga2: s.ga2.map(|_| s.resolution[5]),
        },
        coupling: s.coupling,
        asymmetry: s.asymmetry,
        removed,
        warnings: s.warnings,
    };
    (new, report)
}

/// What one segment's extraction reads.
struct SegmentData<'a> {
    index: &'a CaseIndex<'a>,
    cases: &'a UnitLoadCases,
    nodes: &'a NodeTable,
    supports: &'a BTreeSet<usize>,
    positions: &'a [Vector3<f64>],
}

impl SegmentData<'_> {
    /// Eq. 7–12 for one segment: its six cases, their relative deformations, the stiffnesses.
    fn segment(
        &self,
        [held, loaded]: [usize; 2],
        rotation: &Matrix3<f64>,
        length: f64,
        shear: bool,
    ) -> Result<(ExtractedStiffness, BTreeMap<LoadComponent, usize>), Vec<String>> {
        let SegmentData {
            index,
            cases,
            nodes,
            supports,
            positions,
        } = self;
        let mut ids = BTreeMap::new();
        let missing: Vec<&str> = LoadComponent::ALL
            .iter()
            .filter(|k| match index.by_load.get(&(loaded, **k)) {
                Some(&i) => {
                    ids.insert(**k, i);
                    false
                }
                None => true,
            })
            .map(|k| k.name())
            .collect();
        if !missing.is_empty() {
            return Err(vec![format!(
                "no unit-load case {} at its loaded end {} (the six unit loads of Eq. 7–12 are \
                 needed there)",
                missing.join(", "),
                nodes.name(loaded)
            )]);
        }
        let zero = [Reading::exact(0.0); 6];
        let arm = positions[loaded] - positions[held];
        let mut problems = Vec::new();
        let mut columns = [([0.0; 6], [0.0; 6]); 6];
        for (k, &i) in ids.values().enumerate() {
            let d = &index.displacements[i];
            let id = &cases.cases[i].id;
            let at_loaded = d.get(&loaded).copied();
            let at_held = d
                .get(&held)
                .copied()
                .or_else(|| supports.contains(&held).then_some(&zero));
            match (at_loaded, at_held) {
                (Some(f), Some(s)) => columns[k] = relative_deformation(f, s, &arm),
                (None, _) => problems.push(format!(
                    "case {id} has no displacement at the loaded end {}",
                    nodes.name(loaded)
                )),
                (_, None) => problems.push(format!(
                    "case {id} has no displacement at the support-side end {} (only support \
                     nodes may be left out, as zero)",
                    nodes.name(held)
                )),
            }
        }
        if !problems.is_empty() {
            return Err(problems);
        }
        let flex = SegmentFlexibility::from_aircraft_axes(&columns, rotation);
        stiffness_from_flexibility(&flex, length, shear).map(|s| (s, ids))
    }
}
