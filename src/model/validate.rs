//! Validation of an incoming stick model (DESIGN §3).
//!
//! Every check reports the JSON path of the bad value and what was expected. A model that
//! passes is returned as a [`ValidatedModel`] in SI units with all references resolved, which
//! is the only thing the solvers accept.

use std::collections::{BTreeMap, BTreeSet};

use nalgebra::Vector3;

use super::error::{ModelError, ValidationIssue};
use super::stick::{BeamElement, Component, ComponentKind, STICK_MODEL_SCHEMA, StickModel};
use super::topology::{ElementEntry, MassEntry, NodeEntry, Topology};

mod members;
mod references;
mod stations;
mod whole_model;

/// Relative tolerance under which an orientation vector counts as parallel to its element.
const PARALLEL_SINE: f64 = 1e-6;
/// Largest accepted node coordinate [m]: anything farther is a unit or typing error.
const MAX_COORDINATE: f64 = 1e5;
/// Element length below this fraction of the model's extent counts as zero.
const ZERO_LENGTH_FRACTION: f64 = 1e-9;

/// A stick model that passed validation: SI units, references resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidatedModel {
    model: StickModel,
    topology: Topology,
    warnings: Vec<ValidationIssue>,
}

impl ValidatedModel {
    /// The model, in SI units.
    pub fn model(&self) -> &StickModel {
        &self.model
    }
    /// Flat, index-resolved view of the model.
    pub fn topology(&self) -> &Topology {
        &self.topology
    }
    /// Findings that do not stop an analysis but that the user should know about.
    pub fn warnings(&self) -> &[ValidationIssue] {
        &self.warnings
    }
    /// The element of a flat element index.
    pub fn element(&self, flat: usize) -> &BeamElement {
        let e = self.topology.elements[flat];
        &self.model.components[e.component].elements[e.local]
    }
}

impl StickModel {
    /// Parses a JSON document, naming the path of any malformed, mistyped or unknown field
    /// ([`super::read_document`]).
    pub fn from_json_str(text: &str) -> Result<StickModel, ModelError> {
        super::read_document(text.as_bytes()).map_err(ModelError::Parse)
    }

    /// Converts to SI and validates.
    pub fn validate(self) -> Result<ValidatedModel, ModelError> {
        let model = self.into_si();
        let mut v = Validator::default();
        let topology = v.run(&model);
        if v.errors.is_empty() {
            Ok(ValidatedModel {
                model,
                topology,
                warnings: members::aggregate_lumped_inertia(v.warnings),
            })
        } else {
            Err(ModelError::Invalid(v.errors))
        }
    }
}

/// Parses and validates a JSON document in one step.
pub fn parse_and_validate(text: &str) -> Result<ValidatedModel, ModelError> {
    StickModel::from_json_str(text)?.validate()
}

/// `$.components[1].elements[0]` from a serde path: the JSON path convention of every
/// document the crate parses.
pub fn json_path(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::from("$");
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } => out.push_str(&format!(".{key}")),
            Segment::Enum { variant } => out.push_str(&format!(".{variant}")),
            Segment::Unknown => {}
        }
    }
    out
}

#[derive(Default)]
struct Validator {
    errors: Vec<ValidationIssue>,
    warnings: Vec<ValidationIssue>,
}

fn fmt_vec(v: &[f64; 3]) -> String {
    format!("[{:e}, {:e}, {:e}]", v[0], v[1], v[2])
}

impl Validator {
    fn error(&mut self, path: String, code: &'static str, expected: &str, found: String) {
        self.errors.push(ValidationIssue {
            path,
            code,
            expected: expected.into(),
            found,
        });
    }

    fn warning(&mut self, path: String, code: &'static str, expected: &str, found: String) {
        self.warnings.push(ValidationIssue {
            path,
            code,
            expected: expected.into(),
            found,
        });
    }

    fn finite(&mut self, path: String, value: f64) -> bool {
        if value.is_finite() {
            true
        } else {
            self.error(path, "not_finite", "a finite number", value.to_string());
            false
        }
    }

    fn positive(&mut self, path: String, value: f64, code: &'static str, what: &str) {
        if self.finite(path.clone(), value) && value <= 0.0 {
            self.error(path, code, &format!("a positive {what}"), value.to_string());
        }
    }

    fn non_negative(&mut self, path: String, value: f64, code: &'static str, what: &str) {
        if self.finite(path.clone(), value) && value < 0.0 {
            self.error(
                path,
                code,
                &format!("a non-negative {what}"),
                value.to_string(),
            );
        }
    }

    fn finite_vec(&mut self, path: String, v: &[f64; 3]) -> bool {
        let mut ok = true;
        for (i, x) in v.iter().enumerate() {
            ok &= self.finite(format!("{path}[{i}]"), *x);
        }
        ok
    }

    fn run(&mut self, m: &StickModel) -> Topology {
        self.header(m);
        let names = self.component_names(m);
        let mut topo = Topology::default();
        let node_ids = self.nodes(m, &mut topo);
        let extent = model_extent(&topo);
        for (ci, c) in m.components.iter().enumerate() {
            self.component(ci, c, &node_ids[ci], &mut topo, extent);
        }
        let refs = references::References {
            names: &names,
            node_ids: &node_ids,
            node_start: &topo.component_node_start,
        };
        let clamped = self.boundary(m, &refs);
        let links = self.connections(m, &refs, &clamped);
        topo.clamped = clamped;
        topo.links = links;
        self.link_cycles(&topo);
        self.monitoring_stations(m, &names, &mut topo);
        if self.errors.is_empty() {
            self.connectivity(m, &topo);
            self.rigid_body_inertia(m, &topo);
        }
        topo
    }

    /// The schema identifier and a non-empty component list.
    fn header(&mut self, m: &StickModel) {
        if m.schema != STICK_MODEL_SCHEMA {
            self.error(
                "$.schema".into(),
                "unknown_schema",
                &format!("\"{STICK_MODEL_SCHEMA}\""),
                format!("\"{}\"", m.schema),
            );
        }
        if m.components.is_empty() {
            self.error(
                "$.components".into(),
                "no_components",
                "at least one component",
                "none".into(),
            );
        }
    }

    /// Component index by name; empty and repeated names reported.
    fn component_names<'m>(&mut self, m: &'m StickModel) -> BTreeMap<&'m str, usize> {
        let mut names: BTreeMap<&str, usize> = BTreeMap::new();
        for (ci, c) in m.components.iter().enumerate() {
            let path = format!("$.components[{ci}].name");
            if c.name.is_empty() {
                self.error(
                    path.clone(),
                    "empty_name",
                    "a non-empty component name",
                    "\"\"".into(),
                );
            }
            if names.insert(c.name.as_str(), ci).is_some() {
                self.error(
                    path,
                    "duplicate_component",
                    "a unique component name",
                    format!("\"{}\" again", c.name),
                );
            }
        }
        names
    }

    /// Every node, first, so that every later reference can be resolved: node index by id per
    /// component.
    fn nodes<'m>(
        &mut self,
        m: &'m StickModel,
        topo: &mut Topology,
    ) -> Vec<BTreeMap<&'m str, usize>> {
        let mut node_ids: Vec<BTreeMap<&str, usize>> = Vec::with_capacity(m.components.len());
        for (ci, c) in m.components.iter().enumerate() {
            topo.component_node_start.push(topo.nodes.len());
            let mut ids = BTreeMap::new();
            for (ni, n) in c.nodes.iter().enumerate() {
                let path = format!("$.components[{ci}].nodes[{ni}]");
                if ids.contains_key(n.id.as_str()) {
                    self.error(
                        format!("{path}.id"),
                        "duplicate_node",
                        "a node id unique within the component",
                        format!("\"{}\" again", n.id),
                    );
                } else {
                    ids.insert(n.id.as_str(), ni);
                }
                self.node_position(&path, &n.position);
                topo.nodes.push(NodeEntry {
                    component: ci,
                    local: ni,
                    position: Vector3::from(n.position),
                });
            }
            node_ids.push(ids);
        }
        node_ids
    }

    /// Finite coordinates within ±[`MAX_COORDINATE`] of the origin.
    fn node_position(&mut self, path: &str, position: &[f64; 3]) {
        if self.finite_vec(format!("{path}.position"), position) {
            for (k, x) in position.iter().enumerate() {
                if x.abs() > MAX_COORDINATE {
                    self.error(
                        format!("{path}.position[{k}]"),
                        "position_out_of_range",
                        &format!("a coordinate within ±{MAX_COORDINATE:e} m of the origin"),
                        format!("{x:e}"),
                    );
                }
            }
        }
    }

    fn component(
        &mut self,
        ci: usize,
        c: &Component,
        ids: &BTreeMap<&str, usize>,
        topo: &mut Topology,
        extent: f64,
    ) {
        let base = format!("$.components[{ci}]");
        let mut element_ids = BTreeSet::new();
        for (ei, e) in c.elements.iter().enumerate() {
            let path = format!("{base}.elements[{ei}]");
            if !element_ids.insert(e.id.as_str()) {
                self.error(
                    format!("{path}.id"),
                    "duplicate_element",
                    "an element id unique within the component",
                    format!("\"{}\" again", e.id),
                );
            }
            self.element(ci, ei, c, ids, topo, extent);
        }
        self.lumped_masses(&base, ci, c, ids, topo);
        for (si, ls) in c.lifting_surfaces.iter().enumerate() {
            self.lifting_surface(&format!("{base}.lifting_surfaces[{si}]"), ci, c, ls, topo);
        }
        if c.kind == ComponentKind::Wing
            && c.elements
                .iter()
                .any(|e| e.section.thin_walled_box.is_none())
        {
            self.warning(
                format!("{base}.elements"),
                "no_thin_walled_box",
                "a thin-walled box on every wing element for stiffness deltas",
                "elements without one: an equivalent box will be fitted to (EA, EI1, EI2)".into(),
            );
        }
    }

    /// One beam: its end nodes, section, a non-zero length and an orientation vector off its
    /// axis; entered in the topology when its geometry is sound.
    fn element(
        &mut self,
        ci: usize,
        ei: usize,
        c: &Component,
        ids: &BTreeMap<&str, usize>,
        topo: &mut Topology,
        extent: f64,
    ) {
        let e = &c.elements[ei];
        let path = format!("$.components[{ci}].elements[{ei}]");
        let start = topo.component_node_start[ci];
        let mut ends = [None, None];
        for (k, nid) in e.nodes.iter().enumerate() {
            match ids.get(nid.as_str()) {
                Some(&ni) => ends[k] = Some(start + ni),
                None => self.error(
                    format!("{path}.nodes[{k}]"),
                    "missing_node",
                    &format!("a node id of component \"{}\"", c.name),
                    format!("\"{nid}\""),
                ),
            }
        }
        self.section(&format!("{path}.section"), &e.section);
        let orientation_ok = self.finite_vec(format!("{path}.orientation"), &e.orientation);
        let (Some(a), Some(b)) = (ends[0], ends[1]) else {
            return;
        };
        let axis = topo.nodes[b].position - topo.nodes[a].position;
        let length = axis.norm();
        if !length.is_finite() {
            return; // positions already reported
        }
        if length <= ZERO_LENGTH_FRACTION * extent {
            self.error(
                format!("{path}.nodes"),
                "zero_length_element",
                "two nodes at distinct positions",
                format!("length {length:e} m"),
            );
            return;
        }
        if orientation_ok {
            let raw = Vector3::from(e.orientation);
            let scale = raw.amax();
            let v = if scale > 0.0 { raw / scale } else { raw };
            let vn = v.norm();
            if vn == 0.0 {
                self.error(
                    format!("{path}.orientation"),
                    "zero_orientation",
                    "a non-zero orientation vector",
                    fmt_vec(&e.orientation),
                );
            } else if axis.cross(&v).norm() / (length * vn) < PARALLEL_SINE {
                self.error(
                    format!("{path}.orientation"),
                    "orientation_parallel",
                    "an orientation vector not parallel to the element axis",
                    format!("{} along the element", fmt_vec(&e.orientation)),
                );
            }
        }
        if e.section.cg_offset != 0.0 {
            let x = axis / length;
            if (1.0 - x.x * x.x).max(0.0).sqrt() < PARALLEL_SINE {
                self.error(
                    format!("{path}.section.cg_offset"),
                    "no_chordwise_direction",
                    "0 for an element along the x axis (the chordwise direction is undefined)",
                    e.section.cg_offset.to_string(),
                );
            }
        }
        topo.elements.push(ElementEntry {
            component: ci,
            local: ei,
            nodes: [a, b],
        });
    }

    /// Each lumped mass: a unique id, a positive mass, a finite offset, a sound inertia tensor
    /// and a node of the component.
    fn lumped_masses(
        &mut self,
        base: &str,
        ci: usize,
        c: &Component,
        ids: &BTreeMap<&str, usize>,
        topo: &mut Topology,
    ) {
        let start = topo.component_node_start[ci];
        let mut mass_ids = BTreeSet::new();
        for (mi, lm) in c.masses.iter().enumerate() {
            let path = format!("{base}.masses[{mi}]");
            if !mass_ids.insert(lm.id.as_str()) {
                self.error(
                    format!("{path}.id"),
                    "duplicate_mass",
                    "a mass id unique within the component",
                    format!("\"{}\" again", lm.id),
                );
            }
            self.positive(
                format!("{path}.mass"),
                lm.mass,
                "non_positive_mass",
                "mass [kg]",
            );
            self.finite_vec(format!("{path}.offset"), &lm.offset);
            self.inertia_tensor(&format!("{path}.inertia"), &lm.inertia);
            match ids.get(lm.node.as_str()) {
                Some(&ni) => topo.masses.push(MassEntry {
                    component: ci,
                    local: mi,
                    node: start + ni,
                }),
                None => self.error(
                    format!("{path}.node"),
                    "missing_node",
                    &format!("a node id of component \"{}\"", c.name),
                    format!("\"{}\"", lm.node),
                ),
            }
        }
    }
}

fn model_extent(topo: &Topology) -> f64 {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for n in &topo.nodes {
        if n.position.iter().all(|x| x.is_finite()) {
            lo = lo.inf(&n.position);
            hi = hi.sup(&n.position);
        }
    }
    let d = (hi - lo).norm();
    if d.is_finite() { d } else { 0.0 }
}

fn distance_to_segment(p: Vector3<f64>, a: Vector3<f64>, b: Vector3<f64>) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}
