//! Design deltas as data (DESIGN §8): what a study changes in a stick model, as JSON-ready types.
//!
//! A delta names components, never indices. [`DesignDelta`] (numbers) is what [`super::apply`]
//! applies in order; a generic study parameter's [`DeltaTemplate`] has the same JSON form with
//! every numeric field a [`Linear`] map of the parameter value (issue 16).

mod de;

use schemars::JsonSchema;
use serde::Serialize;

use super::linear::Linear;
#[cfg(test)]
use super::parameter::Parameter;

/// One change of the design. Lengths are in metres: deltas act on the model converted to SI.
/// Numeric fields are numbers, or linear maps of the value in a generic parameter's deltas.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "snake_case")]
#[schemars(rename = "DesignDelta_{N}")]
pub enum DesignDelta<N = f64> {
    /// Wing out-of-plane stiffness by thin-walled box height scaling (paper Eq. 2–6): one height
    /// ratio β for every selected element, solved so that the length-weighted normalised
    /// stiffness Î₁₁ = Σ EI₁,new·L / Σ EI₁,base·L equals `normalised_i11`. EA, EI₁, EI₂, GJ
    /// follow the box ratios new/base, structural mass follows A_new/A_base (Eq. 6).
    WingStiffness {
        /// Components whose elements are scaled; empty means every component of kind `wing`.
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        components: Vec<String>,
        /// Requested Î₁₁ relative to the model the delta is applied to, in (0, 1.5].
        normalised_i11: N,
    },
    /// Rigid translation of components: every node and lifting-surface station moves by
    /// `offset`, lumped masses ride on their nodes. Connections keep their master and slave
    /// nodes, so a link from a fixed component re-attaches the moved one (its offset changes);
    /// links inside the moved group keep their geometry.
    Translate {
        /// Components moved together.
        components: Vec<String>,
        /// Translation in aircraft axes [m].
        offset: [N; 3],
    },
    /// Symmetric translation of a right/left pair: the right component moves by `offset`, the
    /// left one by its mirror image (y negated), e.g. engines outboard by Δy.
    TranslateSymmetric {
        /// Right component, then left component.
        components: [String; 2],
        /// Translation of the right component in aircraft axes [m].
        offset: [N; 3],
    },
    /// Scales a lumped mass (mass and its own inertia: same radius of gyration), or, with no
    /// `mass`, all of the component's mass: every lumped mass and every element's structural
    /// and non-structural mass and torsional inertia, so the component's mass scales by
    /// `factor` and its CG stays put.
    ScaleMass {
        /// The component whose mass is scaled.
        component: String,
        /// Id of one lumped mass of the component; all of the component's mass if absent.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        mass: Option<String>,
        /// Positive multiplier [-].
        factor: N,
    },
    /// Moves one lumped mass relative to its node (e.g. a payload position): its CG offset
    /// changes by `offset`, its node, mass and inertia about its own CG stay as they are.
    MoveMass {
        /// The component of the lumped mass.
        component: String,
        /// Id of the lumped mass.
        mass: String,
        /// Change of its CG offset in aircraft axes [m].
        offset: [N; 3],
    },
    /// Multiplies one section property of every element of the components. The thin-walled box,
    /// if any, is left as it is (stiffness deltas use ratios to the current values).
    ScaleSection {
        /// Components whose elements are scaled.
        components: Vec<String>,
        /// The section property multiplied.
        property: SectionProperty,
        /// Non-negative multiplier (0 is accepted for masses; a zero stiffness fails validation) [-].
        factor: N,
    },
    /// `scale_section` with `span_range`: only the elements whose midpoint lies at
    /// from ≤ η ≤ to of their component. η of a point is its distance from the component's first
    /// node along the line from that node to the component's farthest node, over that line's
    /// length (η = 0 at the first node, e.g. a wing root, 1 at the farthest, e.g. the tip).
    #[serde(rename = "scale_section")]
    ScaleSectionSpan {
        /// Components whose elements in the span range are scaled.
        components: Vec<String>,
        /// The section property multiplied.
        property: SectionProperty,
        /// Non-negative multiplier [-].
        factor: N,
        /// [from, to] with 0 ≤ from < to ≤ 1.
        span_range: [N; 2],
    },
    /// Sweep change: each lifting-surface component turns rigidly about the vertical (z) axis
    /// through its first node (its root) so that its tip moves aft by a positive angle; a left
    /// component (tip at smaller y than its root) turns the other way, so a right/left pair
    /// stays mirror images. Nodes, beam orientations and lumped masses (offset and inertia) turn;
    /// each lifting-surface station moves with the beam point at its spanwise position, its chord
    /// streamwise with its length, twist and airfoil (the root chord stays). `docs/design-deltas.md`.
    Sweep {
        /// Lifting-surface components, each turned about its own root.
        components: Vec<String>,
        /// Change of sweep, tip aft positive, |Δ| ≤ 45 [deg].
        angle_deg: N,
    },
    /// Dihedral change: each lifting-surface component turns rigidly about the streamwise (x)
    /// axis through its first node so that its tip rises by a positive angle (a left component
    /// the other way). Everything turns as in `sweep`; chords, being streamwise, are unchanged.
    Dihedral {
        /// Lifting-surface components, each turned about its own root.
        components: Vec<String>,
        /// Change of dihedral, tip up positive, |Δ| ≤ 45 [deg].
        angle_deg: N,
    },
    /// Size scaling of lifting-surface components (e.g. an HTP or VTP): every length of the
    /// component (node positions, leading edges and chords, mass offsets) scales by `factor`
    /// about its first node, so span and chord scale by s and the planform area by s²; the
    /// section properties and masses follow `section_law`.
    ScaleSurface {
        /// Lifting-surface components, each scaled about its own root.
        components: Vec<String>,
        /// Geometric scale s, 0 < s ≤ 10 [-].
        factor: N,
        /// How section stiffness, mass and inertia scale with s.
        section_law: SizeLaw,
    },
    /// Flexible or rigid components: at `rigid` = 1 every node of each component follows one
    /// master node of it through exact rigid links (the component's beams keep their mass and
    /// lifting surfaces but can no longer deform); at 0 the component is left as it is.
    MakeRigid {
        /// Components made rigid, each on its own master node.
        components: Vec<String>,
        /// 0 (flexible, unchanged) or 1 (rigid) [-].
        rigid: N,
    },
}

/// How a section scales with a surface's geometric scale s (`scale_surface`); the exponents,
/// thin-walled values, are in `docs/design-deltas.md`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SizeLaw {
    /// Every length scales, wall thickness included: EA, GA, mass per length ∝ s²; EI, GJ,
    /// torsional inertia per length ∝ s⁴; lumped masses ∝ s³, their inertia ∝ s⁵.
    GeometricSimilarity,
    /// Box width and height scale, the skin gauge is held (mass ∝ area, as statistical tail
    /// mass laws): EA, GA, mass per length ∝ s; EI, GJ, torsional inertia per length ∝ s³;
    /// lumped masses ∝ s², their inertia ∝ s⁴.
    ConstantGauge,
    /// Sections and lumped masses held: only the geometry (and so the aerodynamics and the
    /// element lengths) changes.
    Held,
}

impl SizeLaw {
    /// The powers of s the law applies.
    pub fn exponents(self) -> SizeExponents {
        match self {
            SizeLaw::GeometricSimilarity => SizeExponents {
                area: 2,
                second_moment: 4,
                lumped_mass: 3,
                lumped_inertia: 5,
                length: 1,
                wall: 1,
            },
            SizeLaw::ConstantGauge => SizeExponents {
                area: 1,
                second_moment: 3,
                lumped_mass: 2,
                lumped_inertia: 4,
                length: 1,
                wall: 0,
            },
            SizeLaw::Held => SizeExponents {
                area: 0,
                second_moment: 0,
                lumped_mass: 0,
                lumped_inertia: 0,
                length: 0,
                wall: 0,
            },
        }
    }
}

/// Powers of s a [`SizeLaw`] applies: `area` to EA, GA and mass per length, `second_moment` to
/// EI, GJ and torsional inertia per length, `length` to the section CG offset and the box width
/// and height, `wall` to the box wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SizeExponents {
    pub area: i32,
    pub second_moment: i32,
    pub lumped_mass: i32,
    pub lumped_inertia: i32,
    pub length: i32,
    pub wall: i32,
}

/// A delta of a generic study parameter: numeric fields are linear maps of its value x.
pub type DeltaTemplate = DesignDelta<Linear>;

/// A scalable property of [`crate::model::Section`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SectionProperty {
    /// Axial stiffness E·A.
    Ea,
    /// Torsional stiffness G·J.
    Gj,
    /// Bending stiffness in plane 1 (out of plane for surfaces).
    Ei1,
    /// Bending stiffness in plane 2 (in plane for surfaces).
    Ei2,
    /// Shear stiffness k·G·A along local y.
    Ga1,
    /// Shear stiffness k·G·A along local z.
    Ga2,
    /// Structural mass per length.
    StructuralMass,
    /// Non-structural mass per length.
    NonstructuralMass,
    /// Torsional mass moment of inertia per length.
    TorsionalInertia,
}

impl SectionProperty {
    /// Field name in the stick-model format.
    pub fn name(self) -> &'static str {
        match self {
            SectionProperty::Ea => "ea",
            SectionProperty::Gj => "gj",
            SectionProperty::Ei1 => "ei1",
            SectionProperty::Ei2 => "ei2",
            SectionProperty::Ga1 => "ga1",
            SectionProperty::Ga2 => "ga2",
            SectionProperty::StructuralMass => "structural_mass",
            SectionProperty::NonstructuralMass => "nonstructural_mass",
            SectionProperty::TorsionalInertia => "torsional_inertia",
        }
    }
}

impl<N> DesignDelta<N> {
    /// The `kind` tag of the delta in JSON.
    pub fn kind(&self) -> &'static str {
        match self {
            DesignDelta::WingStiffness { .. } => "wing_stiffness",
            DesignDelta::Translate { .. } => "translate",
            DesignDelta::TranslateSymmetric { .. } => "translate_symmetric",
            DesignDelta::ScaleMass { .. } => "scale_mass",
            DesignDelta::MoveMass { .. } => "move_mass",
            DesignDelta::ScaleSection { .. } | DesignDelta::ScaleSectionSpan { .. } => {
                "scale_section"
            }
            DesignDelta::Sweep { .. } => "sweep",
            DesignDelta::Dihedral { .. } => "dihedral",
            DesignDelta::ScaleSurface { .. } => "scale_surface",
            DesignDelta::MakeRigid { .. } => "make_rigid",
        }
    }

    /// The same delta with every numeric field mapped by `f`.
    pub fn map<M>(&self, f: impl Fn(&N) -> M) -> DesignDelta<M> {
        let three = |o: &[N; 3]| [f(&o[0]), f(&o[1]), f(&o[2])];
        match self {
            DesignDelta::WingStiffness {
                components,
                normalised_i11,
            } => DesignDelta::WingStiffness {
                components: components.clone(),
                normalised_i11: f(normalised_i11),
            },
            DesignDelta::Translate { components, offset } => DesignDelta::Translate {
                components: components.clone(),
                offset: three(offset),
            },
            DesignDelta::TranslateSymmetric { components, offset } => {
                DesignDelta::TranslateSymmetric {
                    components: components.clone(),
                    offset: three(offset),
                }
            }
            DesignDelta::ScaleMass {
                component,
                mass,
                factor,
            } => DesignDelta::ScaleMass {
                component: component.clone(),
                mass: mass.clone(),
                factor: f(factor),
            },
            DesignDelta::MoveMass {
                component,
                mass,
                offset,
            } => DesignDelta::MoveMass {
                component: component.clone(),
                mass: mass.clone(),
                offset: three(offset),
            },
            DesignDelta::ScaleSection {
                components,
                property,
                factor,
            } => DesignDelta::ScaleSection {
                components: components.clone(),
                property: *property,
                factor: f(factor),
            },
            DesignDelta::ScaleSectionSpan {
                components,
                property,
                factor,
                span_range,
            } => DesignDelta::ScaleSectionSpan {
                components: components.clone(),
                property: *property,
                factor: f(factor),
                span_range: [f(&span_range[0]), f(&span_range[1])],
            },
            DesignDelta::Sweep {
                components,
                angle_deg,
            } => DesignDelta::Sweep {
                components: components.clone(),
                angle_deg: f(angle_deg),
            },
            DesignDelta::Dihedral {
                components,
                angle_deg,
            } => DesignDelta::Dihedral {
                components: components.clone(),
                angle_deg: f(angle_deg),
            },
            DesignDelta::ScaleSurface {
                components,
                factor,
                section_law,
            } => DesignDelta::ScaleSurface {
                components: components.clone(),
                factor: f(factor),
                section_law: *section_law,
            },
            DesignDelta::MakeRigid { components, rigid } => DesignDelta::MakeRigid {
                components: components.clone(),
                rigid: f(rigid),
            },
        }
    }

    /// Every component name of the delta with its JSON path relative to the delta
    /// (`.components[1]`, `.component`).
    pub fn component_names(&self) -> Vec<(String, &str)> {
        fn list(names: &[String]) -> Vec<(String, &str)> {
            names
                .iter()
                .enumerate()
                .map(|(i, n)| (format!(".components[{i}]"), n.as_str()))
                .collect()
        }
        match self {
            DesignDelta::WingStiffness { components, .. }
            | DesignDelta::Translate { components, .. }
            | DesignDelta::ScaleSection { components, .. }
            | DesignDelta::ScaleSectionSpan { components, .. }
            | DesignDelta::Sweep { components, .. }
            | DesignDelta::Dihedral { components, .. }
            | DesignDelta::ScaleSurface { components, .. }
            | DesignDelta::MakeRigid { components, .. } => list(components),
            DesignDelta::TranslateSymmetric { components, .. } => list(components),
            DesignDelta::ScaleMass { component, .. } | DesignDelta::MoveMass { component, .. } => {
                vec![(".component".into(), component.as_str())]
            }
        }
    }

    /// The lumped mass the delta names: (component, mass id).
    pub fn mass_name(&self) -> Option<(&str, &str)> {
        match self {
            DesignDelta::ScaleMass {
                component,
                mass: Some(mass),
                ..
            }
            | DesignDelta::MoveMass {
                component, mass, ..
            } => Some((component, mass)),
            _ => None,
        }
    }
}

impl DeltaTemplate {
    /// The delta at parameter value `x`.
    pub fn at(&self, x: f64) -> DesignDelta {
        self.map(|l| l.at(x))
    }
}

impl<N: JsonSchema> DesignDelta<N> {
    /// The JSON Schema of a delta, for the service contract.
    pub fn json_schema() -> serde_json::Value {
        serde_json::to_value(schemars::schema_for!(DesignDelta<N>)).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deltas_round_trip_as_json() {
        let text = r#"[
            {"kind": "wing_stiffness", "normalised_i11": 0.55},
            {"kind": "translate", "components": ["vtp", "htp_right", "htp_left"],
             "offset": [0.254, 0, 0]},
            {"kind": "translate_symmetric", "components": ["engine_right", "engine_left"],
             "offset": [0, 0.127, 0]},
            {"kind": "scale_mass", "component": "engine_right", "factor": 1.05},
            {"kind": "scale_section", "components": ["fuselage"], "property": "structural_mass",
             "factor": 1.1},
            {"kind": "move_mass", "component": "fuselage", "mass": "m_x14",
             "offset": [0.1, 0, 0]},
            {"kind": "scale_section", "components": ["wing_right"], "property": "ei1",
             "factor": 1.2, "span_range": [0, 0.5]},
            {"components": ["wing_left"], "kind": "translate", "offset": [0, 0, 0.5]},
            {"kind": "sweep", "components": ["wing_right", "wing_left"], "angle_deg": 5},
            {"angle_deg": -2, "kind": "dihedral", "components": ["htp_right"]},
            {"kind": "scale_surface", "components": ["vtp"], "factor": 1.1,
             "section_law": "constant_gauge"},
            {"kind": "make_rigid", "components": ["fuselage"], "rigid": 1}
        ]"#;
        let deltas: Vec<DesignDelta> = serde_json::from_str(text).unwrap();
        assert_eq!(deltas[0], Parameter::WingStiffness.deltas(0.55)[0]);
        assert_eq!(deltas[1], Parameter::TailPosition.deltas(0.254)[0]);
        assert_eq!(deltas[2], Parameter::EnginePositionY.deltas(0.127)[0]);
        assert_eq!(deltas[3], Parameter::EngineMass.deltas(0.05)[0]);
        assert_eq!(deltas[6].kind(), "scale_section");
        assert!(matches!(deltas[6], DesignDelta::ScaleSectionSpan { .. }));
        assert!(matches!(deltas[7], DesignDelta::Translate { .. }));
        let kinds: Vec<&str> = deltas[8..].iter().map(DesignDelta::kind).collect();
        assert_eq!(kinds, ["sweep", "dihedral", "scale_surface", "make_rigid"]);
        assert!(matches!(
            deltas[10],
            DesignDelta::ScaleSurface {
                section_law: SizeLaw::ConstantGauge,
                ..
            }
        ));
        let back: Vec<DesignDelta> =
            serde_json::from_str(&serde_json::to_string(&deltas).unwrap()).unwrap();
        assert_eq!(back, deltas);
        let unknown = r#"{"kind": "scale_mass", "component": "vtp", "factor": 2, "scale": 1}"#;
        assert!(serde_json::from_str::<DesignDelta>(unknown).is_err());
        let schema = DesignDelta::<f64>::json_schema().to_string();
        assert!(schema.contains("wing_stiffness") && schema.contains("torsional_inertia"));
        assert!(schema.contains("move_mass") && schema.contains("span_range"));
    }

    #[test]
    fn templates_evaluate_every_numeric_field() {
        let t: DeltaTemplate = serde_json::from_str(
            r#"{"kind": "move_mass", "component": "fuselage", "mass": "m_root",
                "offset": [{"a": 0, "b": 1}, 0, {"a": 1, "b": -2}]}"#,
        )
        .unwrap();
        assert_eq!(
            t.at(0.25),
            DesignDelta::MoveMass {
                component: "fuselage".into(),
                mass: "m_root".into(),
                offset: [0.25, 0.0, 0.5],
            }
        );
        assert_eq!(t.mass_name(), Some(("fuselage", "m_root")));
    }
}
