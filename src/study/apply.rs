//! Applying design deltas in order, validating the model after each one (DESIGN §8).

use std::collections::BTreeSet;

use serde::Serialize;

use super::delta::{DesignDelta, SectionProperty};
use super::error::DeltaError;
use super::geometry::{Turn, rotate, scale};
use super::rigid::make_rigid;
use super::wing_box::{StiffnessOutcome, apply_wing_stiffness, element_lengths};
use crate::model::{Component, ComponentKind, Section, StickModel};

/// A model with deltas applied, in SI units, valid; with what each delta did.
#[derive(Debug, Clone, PartialEq)]
pub struct AppliedModel {
    pub model: StickModel,
    /// Findings the user should know about (fitted boxes, deltas without effect), each naming
    /// its delta as `delta {index}: …`.
    pub warnings: Vec<String>,
    /// One outcome per delta, in order.
    pub outcomes: Vec<DeltaOutcome>,
}

/// What one delta changed.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DeltaOutcome {
    /// Solved box height ratio and the resulting property ratios and mass change.
    WingStiffness(StiffnessOutcome),
    /// Mass carried along by a translation [kg].
    Translated { moved_mass: f64 },
    /// Change of the model's mass [kg].
    MassScaled { mass_change: f64 },
    /// Number of element sections changed.
    SectionScaled { elements: usize },
    /// The lumped mass moved [kg].
    MassMoved { mass: f64 },
    /// Components turned by a sweep or dihedral change, with the lumped mass they carry [kg].
    Rotated { components: usize, lumped_mass: f64 },
    /// Components scaled, and the change of the model's mass [kg].
    SurfaceScaled { components: usize, mass_change: f64 },
    /// Rigid links added and each component's master node (none added at `rigid` = 0).
    MadeRigid { links: usize, masters: Vec<String> },
}

/// Applies `deltas` to `model` in order. The model is converted to SI first (offsets are in
/// metres) and must validate; after every delta the result is validated again, and a delta that
/// makes it invalid is reported by its index with the validation issues. Never panics.
pub fn apply(model: &StickModel, deltas: &[DesignDelta]) -> Result<AppliedModel, DeltaError> {
    let mut m = model.clone().into_si();
    if let Err(e) = m.clone().validate() {
        return Err(DeltaError::BaselineInvalid { issues: e.issues() });
    }
    let mut warnings = Vec::new();
    let mut outcomes = Vec::with_capacity(deltas.len());
    for (i, d) in deltas.iter().enumerate() {
        outcomes.push(apply_one(&mut m, i, d, &mut warnings)?);
        if let Err(e) = m.clone().validate() {
            return Err(DeltaError::MakesModelInvalid {
                delta: i,
                issues: e.issues(),
            });
        }
    }
    Ok(AppliedModel {
        model: m,
        warnings,
        outcomes,
    })
}

fn apply_one(
    m: &mut StickModel,
    delta: usize,
    d: &DesignDelta,
    warnings: &mut Vec<String>,
) -> Result<DeltaOutcome, DeltaError> {
    match d {
        DesignDelta::WingStiffness {
            components,
            normalised_i11,
        } => wing_stiffness(m, delta, components, *normalised_i11, warnings),
        DesignDelta::Translate { components, offset } => {
            translate_components(m, delta, components, offset)
        }
        DesignDelta::TranslateSymmetric { components, offset } => {
            translate_symmetric(m, delta, components, offset)
        }
        DesignDelta::ScaleMass {
            component,
            mass,
            factor,
        } => scale_mass(m, delta, component, mass.as_ref(), *factor, warnings),
        DesignDelta::MoveMass {
            component,
            mass,
            offset,
        } => move_mass(m, delta, component, mass, offset),
        DesignDelta::ScaleSection {
            components,
            property,
            factor,
        } => scale_section(m, delta, components, *property, *factor, None, warnings),
        DesignDelta::ScaleSectionSpan {
            components,
            property,
            factor,
            span_range,
        } => scale_section(
            m,
            delta,
            components,
            *property,
            *factor,
            Some(*span_range),
            warnings,
        ),
        DesignDelta::Sweep {
            components,
            angle_deg,
        } => rotate_components(m, delta, components, *angle_deg, Turn::Sweep, warnings),
        DesignDelta::Dihedral {
            components,
            angle_deg,
        } => rotate_components(m, delta, components, *angle_deg, Turn::Dihedral, warnings),
        DesignDelta::ScaleSurface {
            components,
            factor,
            section_law,
        } => {
            let selected = resolve(m, delta, components)?;
            let before: f64 = m.components.iter().map(component_mass).sum();
            scale(m, delta, &selected, *factor, *section_law, warnings)?;
            let after: f64 = m.components.iter().map(component_mass).sum();
            Ok(DeltaOutcome::SurfaceScaled {
                components: selected.len(),
                mass_change: after - before,
            })
        }
        DesignDelta::MakeRigid { components, rigid } => {
            let selected = resolve(m, delta, components)?;
            let (links, masters) = make_rigid(m, delta, &selected, *rigid, warnings)?;
            Ok(DeltaOutcome::MadeRigid { links, masters })
        }
    }
}

/// The wing box stiffness delta on the named components, or on every wing if none is named.
fn wing_stiffness(
    m: &mut StickModel,
    delta: usize,
    components: &[String],
    normalised_i11: f64,
    warnings: &mut Vec<String>,
) -> Result<DeltaOutcome, DeltaError> {
    let selected = if components.is_empty() {
        let wings: Vec<usize> = (0..m.components.len())
            .filter(|&c| m.components[c].kind == ComponentKind::Wing)
            .collect();
        if wings.is_empty() {
            return Err(DeltaError::EmptySelection {
                delta,
                what: "no components named and none of kind \"wing\"".into(),
            });
        }
        wings
    } else {
        resolve(m, delta, components)?
    };
    apply_wing_stiffness(m, delta, &selected, normalised_i11, warnings)
        .map(DeltaOutcome::WingStiffness)
}

/// Every selected component moved by `offset`, with the mass it carries.
fn translate_components(
    m: &mut StickModel,
    delta: usize,
    components: &[String],
    offset: &[f64; 3],
) -> Result<DeltaOutcome, DeltaError> {
    check_offset(delta, offset)?;
    let selected = resolve(m, delta, components)?;
    Ok(DeltaOutcome::Translated {
        moved_mass: selected
            .iter()
            .map(|&c| translate(&mut m.components[c], offset))
            .sum(),
    })
}

/// The first component moved by `offset`, the second by its mirror image about y = 0.
fn translate_symmetric(
    m: &mut StickModel,
    delta: usize,
    components: &[String],
    offset: &[f64; 3],
) -> Result<DeltaOutcome, DeltaError> {
    check_offset(delta, offset)?;
    let selected = resolve(m, delta, components)?;
    let mirrored = [offset[0], -offset[1], offset[2]];
    let right = translate(&mut m.components[selected[0]], offset);
    let left = translate(&mut m.components[selected[1]], &mirrored);
    Ok(DeltaOutcome::Translated {
        moved_mass: right + left,
    })
}

/// One lumped mass (with its inertia) scaled, or all of a component's mass: lumped masses,
/// element masses and torsional inertias.
fn scale_mass(
    m: &mut StickModel,
    delta: usize,
    component: &String,
    mass: Option<&String>,
    factor: f64,
    warnings: &mut Vec<String>,
) -> Result<DeltaOutcome, DeltaError> {
    if !(factor.is_finite() && factor > 0.0) {
        return Err(DeltaError::InvalidValue {
            delta,
            field: "factor",
            value: factor,
            expected: "a finite positive mass factor",
        });
    }
    let ci = resolve(m, delta, std::slice::from_ref(component))?[0];
    let c = &mut m.components[ci];
    let before = component_mass(c);
    match mass {
        Some(id) => {
            let lm = c.masses.iter_mut().find(|lm| &lm.id == id).ok_or_else(|| {
                DeltaError::UnknownMass {
                    delta,
                    component: component.clone(),
                    mass: id.clone(),
                }
            })?;
            lm.mass *= factor;
            lm.inertia = lm.inertia.map(|row| row.map(|x| x * factor));
        }
        None => {
            for lm in &mut c.masses {
                lm.mass *= factor;
                lm.inertia = lm.inertia.map(|row| row.map(|x| x * factor));
            }
            for e in &mut c.elements {
                let s = &mut e.section;
                s.structural_mass *= factor;
                s.nonstructural_mass *= factor;
                s.torsional_inertia *= factor;
            }
        }
    }
    let change = component_mass(c) - before;
    if before == 0.0 {
        warnings.push(format!(
            "delta {delta}: component \"{component}\" has no mass; scaling it has no effect"
        ));
    }
    Ok(DeltaOutcome::MassScaled {
        mass_change: change,
    })
}

/// A lumped mass's offset from its node moved by `offset`.
fn move_mass(
    m: &mut StickModel,
    delta: usize,
    component: &String,
    mass: &String,
    offset: &[f64; 3],
) -> Result<DeltaOutcome, DeltaError> {
    check_offset(delta, offset)?;
    let ci = resolve(m, delta, std::slice::from_ref(component))?[0];
    let lm = m.components[ci]
        .masses
        .iter_mut()
        .find(|lm| &lm.id == mass)
        .ok_or_else(|| DeltaError::UnknownMass {
            delta,
            component: component.clone(),
            mass: mass.clone(),
        })?;
    for (x, o) in lm.offset.iter_mut().zip(offset) {
        if *o != 0.0 {
            *x += o;
        }
    }
    Ok(DeltaOutcome::MassMoved { mass: lm.mass })
}

/// The selected components turned by a sweep or dihedral change of `angle_deg`.
fn rotate_components(
    m: &mut StickModel,
    delta: usize,
    components: &[String],
    angle_deg: f64,
    turn: Turn,
    warnings: &mut Vec<String>,
) -> Result<DeltaOutcome, DeltaError> {
    let selected = resolve(m, delta, components)?;
    let lumped_mass = rotate(m, delta, &selected, angle_deg, turn, warnings)?;
    Ok(DeltaOutcome::Rotated {
        components: selected.len(),
        lumped_mass,
    })
}

/// Multiplies `property` of the selected components' elements (within `span` of η if given).
fn scale_section(
    m: &mut StickModel,
    delta: usize,
    components: &[String],
    property: SectionProperty,
    factor: f64,
    span: Option<[f64; 2]>,
    warnings: &mut Vec<String>,
) -> Result<DeltaOutcome, DeltaError> {
    if !(factor.is_finite() && factor >= 0.0) {
        return Err(DeltaError::InvalidValue {
            delta,
            field: "factor",
            value: factor,
            expected: "a finite non-negative section-property factor",
        });
    }
    if let Some([from, to]) = span {
        for (value, ok) in [
            (from, from.is_finite() && from >= 0.0),
            (to, to.is_finite() && to <= 1.0 && to > from),
        ] {
            if !ok {
                return Err(DeltaError::InvalidValue {
                    delta,
                    field: "span_range",
                    value,
                    expected: "[from, to] with 0 ≤ from < to ≤ 1",
                });
            }
        }
    }
    let selected = resolve(m, delta, components)?;
    let (mut changed, mut absent, mut outside) = (0, 0, 0);
    for &ci in &selected {
        let inside = match span {
            Some(range) => span_selection(&m.components[ci], range),
            None => vec![true; m.components[ci].elements.len()],
        };
        for (e, inside) in m.components[ci].elements.iter_mut().zip(inside) {
            if !inside {
                outside += 1;
                continue;
            }
            match property_mut(&mut e.section, property) {
                Some(v) => {
                    *v *= factor;
                    changed += 1;
                }
                None => absent += 1,
            }
        }
    }
    if changed + absent == 0 {
        return Err(DeltaError::EmptySelection {
            delta,
            what: if outside > 0 {
                "no element of the selected components has its midpoint within span_range".into()
            } else {
                "the selected components have no beam elements".into()
            },
        });
    }
    if changed == 0 {
        return Err(DeltaError::PropertyAbsent {
            delta,
            property: property.name(),
        });
    }
    if absent > 0 {
        warnings.push(format!(
            "delta {delta}: {absent} selected element(s) have no {} and were left as they are",
            property.name()
        ));
    }
    Ok(DeltaOutcome::SectionScaled { elements: changed })
}

/// Whether each element's midpoint lies at from ≤ η ≤ to, η the distance from the component's
/// first node along the line to its farthest node over that line's length.
fn span_selection(c: &Component, [from, to]: [f64; 2]) -> Vec<bool> {
    let Some(root) = c.nodes.first().map(|n| n.position) else {
        return vec![false; c.elements.len()];
    };
    let rel = |p: [f64; 3]| [p[0] - root[0], p[1] - root[1], p[2] - root[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let axis = c
        .nodes
        .iter()
        .map(|n| rel(n.position))
        .max_by(|a, b| dot(*a, *a).total_cmp(&dot(*b, *b)))
        .unwrap_or([0.0; 3]);
    let length2 = dot(axis, axis);
    let at = |id: &str| c.nodes.iter().find(|n| n.id == id).map(|n| rel(n.position));
    c.elements
        .iter()
        .map(
            |e| match (at(&e.nodes[0]), at(&e.nodes[1]), length2 > 0.0) {
                (Some(a), Some(b), true) => {
                    let mid = [
                        0.5 * (a[0] + b[0]),
                        0.5 * (a[1] + b[1]),
                        0.5 * (a[2] + b[2]),
                    ];
                    let eta = dot(mid, axis) / length2;
                    (from..=to).contains(&eta)
                }
                _ => false,
            },
        )
        .collect()
}

/// Component indices of `names`, each known and named once, at least one.
fn resolve(m: &StickModel, delta: usize, names: &[String]) -> Result<Vec<usize>, DeltaError> {
    if names.is_empty() {
        return Err(DeltaError::EmptySelection {
            delta,
            what: "no components named".into(),
        });
    }
    let mut seen = BTreeSet::new();
    names
        .iter()
        .map(|name| {
            let ci = m
                .components
                .iter()
                .position(|c| &c.name == name)
                .ok_or_else(|| DeltaError::UnknownComponent {
                    delta,
                    name: name.clone(),
                })?;
            if !seen.insert(ci) {
                return Err(DeltaError::DuplicateComponent {
                    delta,
                    name: name.clone(),
                });
            }
            Ok(ci)
        })
        .collect()
}

fn check_offset(delta: usize, offset: &[f64; 3]) -> Result<(), DeltaError> {
    match offset.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(DeltaError::InvalidValue {
            delta,
            field: "offset",
            value,
            expected: "finite translation components [m]",
        }),
        None => Ok(()),
    }
}

/// Moves every node and lifting-surface station of `c`; returns the component's mass. A zero
/// offset component is not added, so a zero translation leaves every bit (also −0.0) as it is.
fn translate(c: &mut Component, offset: &[f64; 3]) -> f64 {
    let shift = |p: &mut [f64; 3]| {
        for (x, o) in p.iter_mut().zip(offset) {
            if *o != 0.0 {
                *x += o;
            }
        }
    };
    c.nodes.iter_mut().for_each(|n| shift(&mut n.position));
    for ls in &mut c.lifting_surfaces {
        ls.stations
            .iter_mut()
            .for_each(|st| shift(&mut st.leading_edge));
    }
    component_mass(c)
}

/// Distributed (structural + non-structural) plus lumped mass of a component [kg].
fn component_mass(c: &Component) -> f64 {
    let distributed: f64 = c
        .elements
        .iter()
        .zip(element_lengths(c))
        .map(|(e, l)| (e.section.structural_mass + e.section.nonstructural_mass) * l.unwrap_or(0.0))
        .sum();
    distributed + c.masses.iter().map(|m| m.mass).sum::<f64>()
}

/// The scalable value of a section, None for an absent optional shear stiffness.
fn property_mut(s: &mut Section, p: SectionProperty) -> Option<&mut f64> {
    match p {
        SectionProperty::Ea => Some(&mut s.ea),
        SectionProperty::Gj => Some(&mut s.gj),
        SectionProperty::Ei1 => Some(&mut s.ei1),
        SectionProperty::Ei2 => Some(&mut s.ei2),
        SectionProperty::Ga1 => s.ga1.as_mut(),
        SectionProperty::Ga2 => s.ga2.as_mut(),
        SectionProperty::StructuralMass => Some(&mut s.structural_mass),
        SectionProperty::NonstructuralMass => Some(&mut s.nonstructural_mass),
        SectionProperty::TorsionalInertia => Some(&mut s.torsional_inertia),
    }
}
