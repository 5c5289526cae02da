//! Aerodynamic strips of the lifting surfaces (DESIGN §3, §5): the geometry of every interval
//! between two stations and its attachment to the beam of its component (the element nearest
//! to the strip's aerodynamic centre and the parameter ξ of its projection).
//!
//! - Planform: flat and streamwise, as in the VLM and the planform area: a chord point at
//!   fraction f lies at LE + f·c·x̂ of the mid-span section. Twist, zero-lift angle and an
//!   all-moving incidence only shift the aerodynamic zero of the section (in a plane, rotating
//!   the chord by θ adds θ to the atan2 angle exactly).
//! - Section axes (jig): chordwise e_c = x̂, normal e_n = ±unit(x̂ × (LE₁ − LE₀)) oriented like the
//!   VLM's panels (n_z > 0 for mostly horizontal surfaces, n_y > 0 for vertical ones, decided per
//!   surface from root to tip), spanwise e_s = e_n × e_c; (e_c, e_s, e_n) is right-handed, so a
//!   positive rotation about e_s is nose up.
//!
//! The motion of a strip and the transfer of its loads are in [`super::motion`].

use std::collections::BTreeSet;

use nalgebra::{Matrix3, Vector3};

use super::node_motion::{NodeAcceleration, NodeMotion};
use super::vlm::VlmSolution;
use crate::model::{ComponentKind, ValidatedModel};

type V3 = Vector3<f64>;

/// An interval narrower (perpendicular to x) than this fraction of its chord has no area and
/// yields no strip (a chord step at a kink, for instance).
const MIN_WIDTH: f64 = 1e-9;

/// Why strips cannot be built or an aerodynamic input is unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StripError {
    #[error("surface \"{surface}\" of component {component} has no beam element to carry it")]
    NoBeam { component: usize, surface: String },
    #[error("{what}: expected {expected} values, got {found}")]
    InputLength {
        what: &'static str,
        expected: usize,
        found: usize,
    },
    #[error("lift-slope factor of strip {strip} must be positive and finite, got {value}")]
    BadFactor { strip: usize, value: f64 },
    #[error(
        "the VLM solution has no slope for component {component}, surface {surface}, interval {interval}"
    )]
    MissingSlope {
        component: usize,
        surface: usize,
        interval: usize,
    },
    #[error("{what} must be positive and finite, got {value}")]
    BadFlight { what: &'static str, value: f64 },
    #[error("{what} must be finite, got {value}")]
    NotFinite { what: &'static str, value: f64 },
    #[error("drag coefficient must be finite and non-negative, got {0}")]
    BadDrag(f64),
}

/// The chordwise points of a strip that the aerodynamics uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum ChordPoint {
    /// Where the gust is sampled (Küssner).
    LeadingEdge,
    /// Aerodynamic centre: reference point of the strip loads.
    QuarterChord,
    /// Where the apparent-mass acceleration acts.
    MidChord,
    /// Collocation point of the circulatory downwash (Wagner).
    ThreeQuarterChord,
}

impl ChordPoint {
    pub const ALL: [ChordPoint; 4] = [
        ChordPoint::LeadingEdge,
        ChordPoint::QuarterChord,
        ChordPoint::MidChord,
        ChordPoint::ThreeQuarterChord,
    ];

    /// Chord fraction aft of the leading edge.
    pub fn fraction(self) -> f64 {
        0.25 * self.index() as f64
    }

    pub(crate) fn index(self) -> usize {
        match self {
            ChordPoint::LeadingEdge => 0,
            ChordPoint::QuarterChord => 1,
            ChordPoint::MidChord => 2,
            ChordPoint::ThreeQuarterChord => 3,
        }
    }
}

/// How a strip follows the beam: element, its end nodes and the projection parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Attachment {
    /// Flat element index (of the strip's component, nearest to the reference point).
    pub element: usize,
    /// Flat node indices of ends A and B.
    pub nodes: [usize; 2],
    /// ξ ∈ [0, 1] of the reference point's projection on the element (0 at A).
    pub xi: f64,
    /// Jig offsets P − X_A, P − X_B of every [`ChordPoint`] (indexed by point, then end).
    offsets: [[V3; 2]; 4],
}

impl Attachment {
    /// Jig offset of `point` from end `end` (0 = A, 1 = B; anything else is B).
    pub fn offset(&self, point: ChordPoint, end: usize) -> V3 {
        self.offsets[point.index()][end.min(1)]
    }

    /// Interpolation weights (1 − ξ, ξ) of ends A and B.
    pub fn weights(&self) -> [f64; 2] {
        [1.0 - self.xi, self.xi]
    }
}

/// A trailing-edge flap, or (chord fraction 1) an all-moving surface, on a strip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripControl {
    /// Index into [`AeroStrips::controls`].
    pub variable: usize,
    /// Moving fraction E of the chord, in (0, 1].
    pub chord_fraction: f64,
    /// Flap effectiveness τ = dα_eff/dδ = 1 − (θ_h − sin θ_h)/π, cos θ_h = 2E − 1 (thin-airfoil
    /// theory of the hinged flap, Glauert, R&M 1095, 1927); 1 for an all-moving surface.
    pub effectiveness: f64,
    /// dc_m,ac/dδ = −½ sin θ_h (1 − cos θ_h) (thin-airfoil theory); 0 for an all-moving surface.
    pub moment_slope: f64,
}

impl StripControl {
    fn new(variable: usize, chord_fraction: f64) -> Self {
        let hinge = (2.0 * chord_fraction - 1.0).clamp(-1.0, 1.0).acos();
        let (s, c) = hinge.sin_cos();
        StripControl {
            variable,
            chord_fraction,
            effectiveness: 1.0 - (hinge - s) / std::f64::consts::PI,
            moment_slope: -0.5 * s * (1.0 - c),
        }
    }
}

/// One strip: the interval between two consecutive stations of a lifting surface.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroStrip {
    pub component: usize,
    pub kind: ComponentKind,
    /// Index of the lifting surface within its component.
    pub surface: usize,
    /// Between stations `interval` and `interval + 1`.
    pub interval: usize,
    /// Span perpendicular to x, in the surface plane [m].
    pub width: f64,
    /// Mean chord (c₀ + c₁)/2, the chord of the mid-span section [m].
    pub chord: f64,
    /// width × chord [m²]; its x–y projection is area·|n_z|.
    pub area: f64,
    /// Leading edge of the mid-span section (jig) [m].
    pub leading_edge: V3,
    pub chordwise: V3,
    pub spanwise: V3,
    pub normal: V3,
    /// Mean of the two stations' twists, nose up [rad].
    pub twist: f64,
    /// Airfoil lift slope, mean of the two stations [1/rad].
    pub cl_alpha: f64,
    /// Zero-lift angle, mean of the two stations [rad].
    pub alpha_zero: f64,
    /// Pitching-moment coefficient about the aerodynamic centre, mean of the two stations.
    pub cm0: f64,
    /// 3D correction of the lift slope (1 unless set from a VLM solution).
    pub lift_slope_factor: f64,
    /// Factor on the Wagner/Küssner lag rates: β² at Mach M (Beddoes's compressible time
    /// scaling), 1 incompressible.
    pub lag_rate_scale: f64,
    pub control: Option<StripControl>,
    pub attachment: Attachment,
}

impl AeroStrip {
    /// Jig position of a chord point of the mid-span section.
    pub fn point(&self, p: ChordPoint) -> V3 {
        self.leading_edge + self.chordwise * (p.fraction() * self.chord)
    }

    /// Aerodynamic centre (quarter chord of the mid-span section), reference of the loads.
    pub fn reference_point(&self) -> V3 {
        self.point(ChordPoint::QuarterChord)
    }

    /// Lift slope used: airfoil c_lα × the 3D factor [1/rad].
    pub fn lift_slope(&self) -> f64 {
        self.cl_alpha * self.lift_slope_factor
    }

    /// Jig section axes as the columns (e_c, e_s, e_n).
    pub fn axes(&self) -> Matrix3<f64> {
        Matrix3::from_columns(&[self.chordwise, self.spanwise, self.normal])
    }
}

/// A lifting surface with a control surface: which variable drives it and its flap theory.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlSurface {
    /// Component and lifting-surface names in the model.
    pub component: String,
    pub surface: String,
    pub control: StripControl,
}

/// Every strip of a model with the names of the control variables that drive them.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroStrips {
    strips: Vec<AeroStrip>,
    controls: Vec<String>,
    surfaces: Vec<ControlSurface>,
    jig: Vec<V3>,
}

impl AeroStrips {
    /// Strips of every lifting surface in component, surface, interval order; intervals without
    /// span across the stream are skipped.
    pub fn from_model(model: &ValidatedModel) -> Result<Self, StripError> {
        let m = model.model();
        let topo = model.topology();
        let controls: Vec<String> = m
            .components
            .iter()
            .flat_map(|c| &c.lifting_surfaces)
            .filter_map(|s| s.control_surface.as_ref().map(|cs| cs.variable.clone()))
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect();
        let jig: Vec<V3> = topo.nodes.iter().map(|n| n.position).collect();
        let mut strips = Vec::new();
        let mut surfaces = Vec::new();
        for (ci, c) in m.components.iter().enumerate() {
            let beam: Vec<usize> = (0..topo.elements.len())
                .filter(|&e| topo.elements[e].component == ci)
                .collect();
            for (si, s) in c.lifting_surfaces.iter().enumerate() {
                let (Some(first), Some(last)) = (s.stations.first(), s.stations.last()) else {
                    continue;
                };
                let root_to_tip = V3::from(last.leading_edge) - V3::from(first.leading_edge);
                let flip = orientation_flip(V3::x().cross(&root_to_tip));
                let control = s.control_surface.as_ref().and_then(|cs| {
                    let k = controls.binary_search(&cs.variable).ok()?;
                    Some(StripControl::new(k, cs.chord_fraction))
                });
                if let Some(control) = control {
                    surfaces.push(ControlSurface {
                        component: c.name.clone(),
                        surface: s.name.clone(),
                        control,
                    });
                }
                for (k, w) in s.stations.windows(2).enumerate() {
                    let (l0, l1) = (V3::from(w[0].leading_edge), V3::from(w[1].leading_edge));
                    let raw = V3::x().cross(&(l1 - l0));
                    let width = raw.norm();
                    if width.is_nan() || width <= MIN_WIDTH * w[0].chord.max(w[1].chord) {
                        continue;
                    }
                    let normal = if flip { -raw / width } else { raw / width };
                    let chord = 0.5 * (w[0].chord + w[1].chord);
                    let leading_edge = 0.5 * (l0 + l1);
                    let mean =
                        |f: fn(&crate::model::AeroStation) -> f64| 0.5 * (f(&w[0]) + f(&w[1]));
                    let quarter = leading_edge + V3::x() * (0.25 * chord);
                    let attachment = attach(topo, &jig, &beam, quarter, leading_edge, chord)
                        .ok_or_else(|| StripError::NoBeam {
                            component: ci,
                            surface: s.name.clone(),
                        })?;
                    strips.push(AeroStrip {
                        component: ci,
                        kind: c.kind,
                        surface: si,
                        interval: k,
                        width,
                        chord,
                        area: width * chord,
                        leading_edge,
                        chordwise: V3::x(),
                        spanwise: normal.cross(&V3::x()),
                        normal,
                        twist: mean(|s| s.twist_deg).to_radians(),
                        cl_alpha: mean(|s| s.airfoil.cl_alpha),
                        alpha_zero: mean(|s| s.airfoil.alpha_zero_deg).to_radians(),
                        cm0: mean(|s| s.airfoil.cm0),
                        lift_slope_factor: 1.0,
                        lag_rate_scale: 1.0,
                        control,
                        attachment,
                    });
                }
            }
        }
        Ok(AeroStrips {
            strips,
            controls,
            surfaces,
            jig,
        })
    }

    pub fn strips(&self) -> &[AeroStrip] {
        &self.strips
    }
    pub fn len(&self) -> usize {
        self.strips.len()
    }
    pub fn is_empty(&self) -> bool {
        self.strips.is_empty()
    }
    /// Control (trim) variables driving control surfaces, sorted by name.
    pub fn controls(&self) -> &[String] {
        &self.controls
    }
    /// The lifting surfaces that carry a control surface, in component and surface order.
    pub fn control_surfaces(&self) -> &[ControlSurface] {
        &self.surfaces
    }
    pub fn control_index(&self, name: &str) -> Option<usize> {
        self.controls.iter().position(|c| c == name)
    }
    /// Number of model nodes (length of every per-node slice).
    pub fn node_count(&self) -> usize {
        self.jig.len()
    }
    /// Jig positions of the model nodes.
    pub fn jig_positions(&self) -> &[V3] {
        &self.jig
    }
    /// Every node at rest in the jig.
    pub fn jig_motion(&self) -> Vec<NodeMotion> {
        self.jig.iter().map(|&x| NodeMotion::at_rest(x)).collect()
    }

    /// Sets the 3D lift-slope factors, one per strip (positive, finite).
    pub fn set_lift_slope_factors(&mut self, factors: &[f64]) -> Result<(), StripError> {
        check_len("lift-slope factors", self.strips.len(), factors.len())?;
        if let Some((strip, &value)) = factors
            .iter()
            .enumerate()
            .find(|(_, f)| !(f.is_finite() && **f > 0.0))
        {
            return Err(StripError::BadFactor { strip, value });
        }
        for (s, &f) in self.strips.iter_mut().zip(factors) {
            s.lift_slope_factor = f;
        }
        Ok(())
    }

    /// Scales every strip's indicial lag rates by β² of `pg` (compressible Wagner and Küssner
    /// functions φ(β²s), ψ(β²s)); the lift slopes are set apart (VLM factors or 1/β).
    pub fn set_compressibility(&mut self, pg: &super::compressibility::PrandtlGlauert) {
        for s in &mut self.strips {
            s.lag_rate_scale = pg.lag_rate_scale();
        }
    }

    /// Factors c_lα,eff/2π of the VLM's decoupled strip slopes (see [`super::vlm::StripSlope`]),
    /// matched by component, surface and interval.
    pub fn vlm_lift_slope_factors(&self, vlm: &VlmSolution) -> Result<Vec<f64>, StripError> {
        self.strips
            .iter()
            .map(|s| {
                vlm.surfaces
                    .iter()
                    .filter(|v| v.component == s.component && v.surface == s.surface)
                    .flat_map(|v| &v.strips)
                    .find(|v| v.geometry.interval == s.interval)
                    .map(|v| v.cl_alpha / (2.0 * std::f64::consts::PI))
                    .ok_or(StripError::MissingSlope {
                        component: s.component,
                        surface: s.surface,
                        interval: s.interval,
                    })
            })
            .collect()
    }

    pub(crate) fn strip(&self, strip: usize) -> Result<&AeroStrip, StripError> {
        self.strips.get(strip).ok_or(StripError::InputLength {
            what: "strip index",
            expected: self.strips.len(),
            found: strip,
        })
    }

    pub(crate) fn check_nodes(
        &self,
        nodes: &[NodeMotion],
        accelerations: Option<&[NodeAcceleration]>,
    ) -> Result<(), StripError> {
        check_len("node motions", self.node_count(), nodes.len())?;
        match accelerations {
            Some(a) => check_len("node accelerations", self.node_count(), a.len()),
            None => Ok(()),
        }
    }
}

pub(crate) fn check_len(
    what: &'static str,
    expected: usize,
    found: usize,
) -> Result<(), StripError> {
    if expected == found {
        Ok(())
    } else {
        Err(StripError::InputLength {
            what,
            expected,
            found,
        })
    }
}

/// Same rule as the VLM: mostly horizontal surfaces get n_z > 0, mostly vertical ones n_y > 0.
fn orientation_flip(raw: V3) -> bool {
    if raw.z.abs() >= raw.y.abs() {
        raw.z < 0.0
    } else {
        raw.y < 0.0
    }
}

/// The element of the component nearest to `reference` (first on ties) and the offsets of the
/// chord points from its ends.
fn attach(
    topo: &crate::model::Topology,
    jig: &[V3],
    beam: &[usize],
    reference: V3,
    leading_edge: V3,
    chord: f64,
) -> Option<Attachment> {
    let mut best: Option<(f64, usize, f64)> = None;
    for &e in beam {
        let [a, b] = topo.elements[e].nodes.map(|n| jig[n]);
        let ab = b - a;
        let l2 = ab.norm_squared();
        let xi = if l2 > 0.0 {
            ((reference - a).dot(&ab) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let d = (reference - (a + ab * xi)).norm();
        if best.is_none_or(|(bd, _, _)| d < bd) {
            best = Some((d, e, xi));
        }
    }
    let (_, element, xi) = best?;
    let nodes = topo.elements[element].nodes;
    let offsets = ChordPoint::ALL.map(|p| {
        let point = leading_edge + V3::x() * (p.fraction() * chord);
        nodes.map(|n| point - jig[n])
    });
    Some(Attachment {
        element,
        nodes,
        xi,
        offsets,
    })
}
