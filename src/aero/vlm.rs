//! Steady vortex-lattice method (VLM) on the undeformed planforms of all lifting surfaces
//! together (DESIGN §5): the 3D lift-curve slopes that correct strip theory's 2π and the wing's
//! downwash gradient at the tail. Horseshoe vortices with the bound leg on the panel quarter
//! chord, collocation at the three-quarter chord, trailing legs to infinity along +x (Katz &
//! Plotkin, *Low-Speed Aerodynamics*, 2nd ed., §12.3).
//!
//! Conventions (aircraft axes: x aft, y right, z up; the air flows in +x):
//! - Linear, camber-free flat plates: twist, camber and zero-lift angle do not enter; α = 0 gives
//!   zero load because every chord is streamwise, so every panel normal is perpendicular to x.
//! - Angle of attack α: the free stream V∞(1, 0, α) (the air comes from below, nose up).
//!   Lateral flow angle β_y: the free stream V∞(1, β_y, 0), i.e. β_y = v/V∞ with v the air's
//!   velocity along +y relative to the aircraft (wind from port). Both are per radian.
//! - Panel normals: n = unit(x̂ × s), s the spanwise direction, oriented per surface so that a
//!   mostly horizontal surface (wing, HTP) has n_z > 0 and a mostly vertical one (VTP) n_y > 0.
//!   The bound leg runs so that x̂ × (B − A) ∥ +n; Γ > 0 then loads the panel along +n.
//! - Boundary condition, per unit α (or β_y) and V∞ = 1: Σ_j A_ij Γ_j = −e·n_i, e = ẑ (or ŷ),
//!   A_ij the normal velocity at collocation point i induced by horseshoe j of unit strength.
//! - Forces: Kutta–Joukowski on the bound legs with the free stream, F_j = ρ V∞ Γ_j x̂ × (B − A).
//! - Interference: total C_Lα and the surface shares come from the coupled system of all
//!   surfaces. Strip slopes and the wing vortex system for dε/dα come from a system in which the
//!   wing group (components of kind wing) and the other surfaces do not influence each other:
//!   strip theory adds the wing's downwash at the tail through dε/dα, so tail slopes taken from
//!   the coupled system would count it twice. Surfaces within a group (HTP–VTP) do interact.
//! - Compressibility (Göthert, [`super::compressibility`]): at Mach M the influence matrix is
//!   that of the lattice stretched by 1/β in x; the Kutta–Joukowski forces of its circulations
//!   on the real bound legs (whose x̂ × (B − A) the stretch leaves alone) are the compressible
//!   loads, and the downwash at a point is the stretched lattice's at the stretched point.

use faer::Mat;
use faer::linalg::solvers::Solve;
use nalgebra::Vector3;

use super::biot_savart::horseshoe;
use super::compressibility::PrandtlGlauert;
use crate::model::{ComponentKind, ValidatedModel};

type V3 = Vector3<f64>;

/// An interval narrower than this fraction of its chord (perpendicular to x) is degenerate.
const MIN_WIDTH: f64 = 1e-9;

/// Lattice density and a memory guard for the dense AIC matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VlmOptions {
    /// Spanwise panels in each interval between consecutive stations (≥ 1).
    pub spanwise_per_interval: usize,
    /// Chordwise panels, uniformly spaced (≥ 1).
    pub chordwise: usize,
    /// Largest admissible panel count; the dense AIC needs 8·N² bytes.
    pub max_panels: usize,
}

impl Default for VlmOptions {
    fn default() -> Self {
        VlmOptions {
            spanwise_per_interval: 4,
            chordwise: 8,
            max_panels: 8000,
        }
    }
}

/// Why a vortex lattice cannot be built or solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VlmError {
    #[error(
        "VLM needs at least one panel per interval in each direction, got {spanwise} × {chordwise}"
    )]
    BadOptions { spanwise: usize, chordwise: usize },
    #[error("no lifting surface to build a vortex lattice from")]
    NoSurfaces,
    #[error("{panels} panels exceed the limit of {limit} (VlmOptions::max_panels)")]
    TooManyPanels { panels: usize, limit: usize },
    #[error("surface \"{surface}\" has {found} station(s); at least two are needed")]
    TooFewStations { surface: String, found: usize },
    #[error(
        "surface \"{surface}\" station {station}: leading edge not finite or chord not positive"
    )]
    BadStation { surface: String, station: usize },
    #[error("surface \"{surface}\" interval {interval} has no span perpendicular to the stream")]
    DegenerateInterval { surface: String, interval: usize },
    #[error("reference area must be positive and finite, got {0}")]
    BadReferenceArea(f64),
    #[error("the model has no wing to take the reference area from; pass one")]
    NoWingArea,
    #[error("the influence matrix is singular (overlapping or coincident panels)")]
    Singular,
}

/// One spanwise station of a planform as the VLM sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanformStation {
    /// Leading-edge point, aircraft axes [m].
    pub leading_edge: V3,
    /// Streamwise chord [m].
    pub chord: f64,
}

/// The undeformed planform of one lifting surface: linear between stations.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfacePlanform {
    pub name: String,
    pub kind: ComponentKind,
    /// Index of the component in the model it came from (free for a hand-built planform).
    pub component: usize,
    /// Index of the lifting surface within that component.
    pub surface: usize,
    pub stations: Vec<PlanformStation>,
}

impl SurfacePlanform {
    /// Every lifting surface of a model, in component then surface order.
    pub fn from_model(model: &ValidatedModel) -> Vec<SurfacePlanform> {
        let mut out = Vec::new();
        for (ci, c) in model.model().components.iter().enumerate() {
            for (si, s) in c.lifting_surfaces.iter().enumerate() {
                out.push(SurfacePlanform {
                    name: s.name.clone(),
                    kind: c.kind,
                    component: ci,
                    surface: si,
                    stations: s
                        .stations
                        .iter()
                        .map(|st| PlanformStation {
                            leading_edge: V3::from(st.leading_edge),
                            chord: st.chord,
                        })
                        .collect(),
                });
            }
        }
        out
    }
}

/// Geometry of one strip (the interval between two consecutive stations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripGeometry {
    /// Index of the interval: between stations `interval` and `interval + 1`.
    pub interval: usize,
    /// Unit surface normal, oriented as described in the module documentation.
    pub normal: V3,
    /// Area-weighted centroid of the strip's quarter-chord line [m].
    pub quarter_chord: V3,
    /// Span of the strip perpendicular to x (in the surface plane) [m].
    pub width: f64,
    /// Strip area, width × mean chord [m²].
    pub area: f64,
    /// Mean chord (c₀ + c₁)/2 [m].
    pub chord: f64,
}

/// Which uniform incidence a strip's lift slope was taken from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Incidence {
    /// Angle of attack α (strips with |n_z| ≥ |n_y|: wing, HTP).
    Alpha,
    /// Lateral flow angle β_y (strips with |n_y| > |n_z|: VTP).
    Lateral,
}

/// The 3D lift slope of one strip, from the decoupled system (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripSlope {
    pub geometry: StripGeometry,
    pub incidence: Incidence,
    /// c_lα,eff = (dN'/dα_n)/(q c): normal force per unit width per unit local normal incidence
    /// α_n = α·n_z (or β_y·n_y), over q and the mean chord [1/rad]. For a planar wing this is
    /// (dL'/dα)/(q c); with dihedral φ it is that divided by cos²φ — the factor a strip code
    /// that evaluates its incidence in the section plane needs (scale 2π by c_lα,eff/2π).
    pub cl_alpha: f64,
}

/// Lift slopes of one surface.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceSlopes {
    pub name: String,
    pub kind: ComponentKind,
    pub component: usize,
    pub surface: usize,
    /// This surface's share of the total (coupled) C_Lα, on the same reference area [1/rad].
    pub lift_slope: f64,
    /// Its share with the wing group and the other surfaces decoupled (no wing downwash on
    /// the tail, no tail upwash on the wing) [1/rad].
    pub decoupled_lift_slope: f64,
    /// Root to tip, one per station interval.
    pub strips: Vec<StripSlope>,
}

/// The solved lattice: total and spanwise lift slopes, and the wing's vortex system.
#[derive(Debug, Clone, PartialEq)]
pub struct VlmSolution {
    /// Reference area of the coefficients [m²].
    pub reference_area: f64,
    pub panels: usize,
    /// Total lift-curve slope dC_L/dα (z force, all surfaces) [1/rad].
    pub cl_alpha: f64,
    /// Side-force slope dC_Y/dβ_y (y force, all surfaces) [1/rad].
    pub side_force_slope: f64,
    pub surfaces: Vec<SurfaceSlopes>,
    /// Mach number of the solution (0: incompressible) [-].
    pub mach: f64,
    /// Bound-leg ends (in the Göthert-stretched lattice) and circulation per unit α (V∞ = 1)
    /// of the wing horseshoes.
    wing_vortices: Vec<(V3, V3, f64)>,
    /// The Göthert stretch 1/β of x (1 when incompressible).
    stretch: f64,
}

impl VlmSolution {
    /// Downwash gradient dε/dα at `point` induced by the wing lattice only: ε = −w/V∞, w the
    /// z velocity the wing horseshoes (decoupled strengths per unit α) induce there.
    pub fn downwash_gradient(&self, point: V3) -> f64 {
        let point = V3::new(point.x * self.stretch, point.y, point.z);
        -self
            .wing_vortices
            .iter()
            .map(|&(a, b, g)| g * horseshoe(point, a, b).z)
            .sum::<f64>()
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Panel {
    /// Bound-leg ends, ordered so that x̂ × (b − a) points along +normal.
    a: V3,
    b: V3,
    collocation: V3,
    normal: V3,
    /// Belongs to a component of kind wing (the group decoupled from the others).
    wing: bool,
}

/// A lattice of horseshoe vortices over all surfaces, ready to solve.
#[derive(Debug, Clone, PartialEq)]
pub struct VortexLattice {
    surfaces: Vec<SurfacePlanform>,
    /// Per surface, per interval: geometry and the range of its panels.
    strips: Vec<Vec<(StripGeometry, std::ops::Range<usize>)>>,
    panels: Vec<Panel>,
}

impl VortexLattice {
    /// Lattice of every lifting surface of a validated model, undeformed.
    pub fn from_model(model: &ValidatedModel, options: &VlmOptions) -> Result<Self, VlmError> {
        Self::new(SurfacePlanform::from_model(model), options)
    }

    /// Lattice of the given planforms: each interval is divided into `spanwise_per_interval`
    /// equal spanwise × `chordwise` equal chordwise panels, leading edge and chord linear.
    pub fn new(surfaces: Vec<SurfacePlanform>, options: &VlmOptions) -> Result<Self, VlmError> {
        let (ns, nc) = (options.spanwise_per_interval, options.chordwise);
        if ns == 0 || nc == 0 {
            return Err(VlmError::BadOptions {
                spanwise: ns,
                chordwise: nc,
            });
        }
        if surfaces.is_empty() {
            return Err(VlmError::NoSurfaces);
        }
        let intervals: usize = surfaces
            .iter()
            .map(|s| s.stations.len().saturating_sub(1))
            .sum();
        let count = intervals.saturating_mul(ns).saturating_mul(nc);
        if count > options.max_panels {
            return Err(VlmError::TooManyPanels {
                panels: count,
                limit: options.max_panels,
            });
        }
        let mut panels = Vec::with_capacity(count);
        let mut strips = Vec::with_capacity(surfaces.len());
        for s in &surfaces {
            check_stations(s)?;
            let span = s.stations[s.stations.len() - 1].leading_edge - s.stations[0].leading_edge;
            let flip = orientation_flip(V3::x().cross(&span));
            let mut surface_strips = Vec::with_capacity(s.stations.len() - 1);
            for (k, w) in s.stations.windows(2).enumerate() {
                let geometry = strip_geometry(k, &w[0], &w[1], flip).ok_or_else(|| {
                    VlmError::DegenerateInterval {
                        surface: s.name.clone(),
                        interval: k,
                    }
                })?;
                let start = panels.len();
                let wing = s.kind == ComponentKind::Wing;
                push_panels(
                    &mut panels,
                    (&w[0], &w[1]),
                    geometry.normal,
                    flip,
                    wing,
                    (ns, nc),
                );
                surface_strips.push((geometry, start..panels.len()));
            }
            strips.push(surface_strips);
        }
        Ok(VortexLattice {
            surfaces,
            strips,
            panels,
        })
    }

    pub fn panel_count(&self) -> usize {
        self.panels.len()
    }

    pub fn surfaces(&self) -> &[SurfacePlanform] {
        &self.surfaces
    }

    /// Strip geometry of surface `surface` (root to tip); empty for an unknown index.
    pub fn strips(&self, surface: usize) -> Vec<StripGeometry> {
        self.strips
            .get(surface)
            .map(|v| v.iter().map(|(g, _)| *g).collect())
            .unwrap_or_default()
    }

    /// The horizontal-tail point of [`tail_point`] for this lattice's surfaces.
    pub fn tail_point(&self) -> Option<V3> {
        tail_point(&self.surfaces)
    }

    /// Solves the α and β_y load cases, coefficients referenced to `reference_area`: once
    /// coupled (all surfaces: totals and shares) and once with the wing group decoupled from
    /// the other surfaces (strip slopes, the wing's vortex system for the downwash).
    pub fn solve(&self, reference_area: f64) -> Result<VlmSolution, VlmError> {
        self.solve_compressible(reference_area, PrandtlGlauert::INCOMPRESSIBLE)
    }

    /// [`VortexLattice::solve`] at the Mach number of `pg`: the influence matrix of the
    /// lattice stretched by 1/β in x (Göthert), forces on the real bound legs.
    pub fn solve_compressible(
        &self,
        reference_area: f64,
        pg: PrandtlGlauert,
    ) -> Result<VlmSolution, VlmError> {
        if !(reference_area.is_finite() && reference_area > 0.0) {
            return Err(VlmError::BadReferenceArea(reference_area));
        }
        let stretch = pg.stretch();
        let stretched: Vec<Panel>;
        let p = if stretch == 1.0 {
            &self.panels
        } else {
            let x = |v: V3| V3::new(v.x * stretch, v.y, v.z);
            stretched = self
                .panels
                .iter()
                .map(|q| Panel {
                    a: x(q.a),
                    b: x(q.b),
                    collocation: x(q.collocation),
                    ..*q
                })
                .collect();
            &stretched
        };
        let n = p.len();
        let all: Vec<usize> = (0..n).collect();
        let coupled = solve_system(p, &all)?;
        let (wing, rest): (Vec<usize>, Vec<usize>) = all.iter().partition(|&&i| p[i].wing);
        let mut decoupled = [vec![0.0; n], vec![0.0; n]];
        for group in [&wing, &rest] {
            let [ga, gl] = solve_system(p, group)?;
            for (k, &i) in group.iter().enumerate() {
                decoupled[0][i] = ga[k];
                decoupled[1][i] = gl[k];
            }
        }
        // Force per unit ρV∞² and unit angle: Γ x̂ × (b − a); coefficient = 2 F / S.
        let force = |i: usize| V3::x().cross(&(p[i].b - p[i].a));
        let to_coefficient = 2.0 / reference_area;
        let lift = |gam: &[f64], r: std::ops::Range<usize>| -> f64 {
            to_coefficient * r.map(|i| gam[i] * force(i).z).sum::<f64>()
        };
        let mut surfaces = Vec::with_capacity(self.surfaces.len());
        for (s, strips) in self.surfaces.iter().zip(&self.strips) {
            let (mut share, mut isolated) = (0.0, 0.0);
            let mut slopes = Vec::with_capacity(strips.len());
            for (g, range) in strips {
                share += lift(&coupled[0], range.clone());
                isolated += lift(&decoupled[0], range.clone());
                let (incidence, gam, excitation) = if g.normal.z.abs() >= g.normal.y.abs() {
                    (Incidence::Alpha, &decoupled[0], g.normal.z)
                } else {
                    (Incidence::Lateral, &decoupled[1], g.normal.y)
                };
                let normal_force: f64 = range.clone().map(|i| gam[i] * force(i).norm()).sum();
                slopes.push(StripSlope {
                    geometry: *g,
                    incidence,
                    cl_alpha: 2.0 * normal_force / (g.area * excitation),
                });
            }
            surfaces.push(SurfaceSlopes {
                name: s.name.clone(),
                kind: s.kind,
                component: s.component,
                surface: s.surface,
                lift_slope: share,
                decoupled_lift_slope: isolated,
                strips: slopes,
            });
        }
        let side: f64 = (0..n).map(|i| coupled[1][i] * force(i).y).sum();
        Ok(VlmSolution {
            reference_area,
            panels: n,
            cl_alpha: lift(&coupled[0], 0..n),
            side_force_slope: to_coefficient * side,
            surfaces,
            mach: pg.mach(),
            wing_vortices: wing
                .iter()
                .map(|&i| (p[i].a, p[i].b, decoupled[0][i]))
                .collect(),
            stretch,
        })
    }
}

/// Γ per unit α (column 0) and per unit β_y (column 1) of the panels `idx` influencing only
/// each other: dense AIC, partial-pivoting LU (faer).
fn solve_system(p: &[Panel], idx: &[usize]) -> Result<[Vec<f64>; 2], VlmError> {
    let n = idx.len();
    let aic = Mat::from_fn(n, n, |i, j| {
        let (pi, pj) = (&p[idx[i]], &p[idx[j]]);
        horseshoe(pi.collocation, pj.a, pj.b).dot(&pi.normal)
    });
    let rhs = Mat::from_fn(n, 2, |i, k| {
        let normal = p[idx[i]].normal;
        if k == 0 { -normal.z } else { -normal.y }
    });
    let gamma = if n == 0 {
        rhs
    } else {
        aic.partial_piv_lu().solve(&rhs)
    };
    let column = |k: usize| -> Vec<f64> { (0..n).map(|i| gamma[(i, k)]).collect() };
    let out = [column(0), column(1)];
    if out.iter().flatten().any(|g| !g.is_finite()) {
        return Err(VlmError::Singular);
    }
    Ok(out)
}

/// Builds and solves the lattice of a model; the reference area defaults to the wing
/// planform area ([`crate::model::StickModel::wing_planform`]).
pub fn solve_model(
    model: &ValidatedModel,
    options: &VlmOptions,
    reference_area: Option<f64>,
) -> Result<VlmSolution, VlmError> {
    let area = match reference_area {
        Some(a) => a,
        None => model
            .model()
            .wing_planform()
            .map(|p| p.area)
            .ok_or(VlmError::NoWingArea)?,
    };
    VortexLattice::from_model(model, options)?.solve(area)
}

/// "The tail point": the area-weighted centroid of the quarter-chord points of all
/// horizontal-tail surfaces (∫ c·P_c/4 over the planform / ∫ c); `None` without a tail.
pub fn tail_point(surfaces: &[SurfacePlanform]) -> Option<V3> {
    let (mut area, mut moment) = (0.0, V3::zeros());
    for s in surfaces
        .iter()
        .filter(|s| s.kind == ComponentKind::HorizontalTail)
    {
        for (k, w) in s.stations.windows(2).enumerate() {
            if let Some(g) = strip_geometry(k, &w[0], &w[1], false) {
                area += g.area;
                moment += g.quarter_chord * g.area;
            }
        }
    }
    (area > 0.0 && moment.iter().all(|m| m.is_finite())).then(|| moment / area)
}

fn check_stations(s: &SurfacePlanform) -> Result<(), VlmError> {
    if s.stations.len() < 2 {
        return Err(VlmError::TooFewStations {
            surface: s.name.clone(),
            found: s.stations.len(),
        });
    }
    match s.stations.iter().position(|st| {
        !(st.leading_edge.iter().all(|v| v.is_finite()) && st.chord.is_finite() && st.chord > 0.0)
    }) {
        Some(station) => Err(VlmError::BadStation {
            surface: s.name.clone(),
            station,
        }),
        None => Ok(()),
    }
}

/// Whether the raw normal x̂ × s of a surface must be reversed: mostly horizontal surfaces get
/// n_z > 0, mostly vertical ones n_y > 0.
fn orientation_flip(raw: V3) -> bool {
    if raw.z.abs() >= raw.y.abs() {
        raw.z < 0.0
    } else {
        raw.y < 0.0
    }
}

/// Strip geometry between two stations, `None` for an interval without span across the stream.
fn strip_geometry(
    interval: usize,
    s0: &PlanformStation,
    s1: &PlanformStation,
    flip: bool,
) -> Option<StripGeometry> {
    let raw = V3::x().cross(&(s1.leading_edge - s0.leading_edge));
    let width = raw.norm();
    if width.is_nan() || width <= MIN_WIDTH * s0.chord.max(s1.chord) {
        return None;
    }
    let normal = if flip { -raw / width } else { raw / width };
    let (c0, c1) = (s0.chord, s1.chord);
    let q0 = s0.leading_edge + V3::x() * (0.25 * c0);
    let q1 = s1.leading_edge + V3::x() * (0.25 * c1);
    // ∫ t·c dt / ∫ c dt over t ∈ [0, 1] for a chord linear in t.
    let t = (c0 + 2.0 * c1) / (3.0 * (c0 + c1));
    let chord = 0.5 * (c0 + c1);
    Some(StripGeometry {
        interval,
        normal,
        quarter_chord: q0 + (q1 - q0) * t,
        width,
        area: width * chord,
        chord,
    })
}

/// Panels of one interval, spanwise outer, chordwise inner.
fn push_panels(
    panels: &mut Vec<Panel>,
    (s0, s1): (&PlanformStation, &PlanformStation),
    normal: V3,
    flip: bool,
    wing: bool,
    (ns, nc): (usize, usize),
) {
    let point = |t: f64, f: f64| {
        let le = s0.leading_edge + (s1.leading_edge - s0.leading_edge) * t;
        le + V3::x() * (f * (s0.chord + (s1.chord - s0.chord) * t))
    };
    for i in 0..ns {
        let (t0, t1) = (i as f64 / ns as f64, (i + 1) as f64 / ns as f64);
        for j in 0..nc {
            let f_bound = (j as f64 + 0.25) / nc as f64;
            let f_colloc = (j as f64 + 0.75) / nc as f64;
            let (p0, p1) = (point(t0, f_bound), point(t1, f_bound));
            let (a, b) = if flip { (p1, p0) } else { (p0, p1) };
            panels.push(Panel {
                a,
                b,
                collocation: point(0.5 * (t0 + t1), f_colloc),
                normal,
                wing,
            });
        }
    }
}
