//! Stations and surfaces of one component's CAERO1 panels: stations at the beam nodes' span
//! positions, at every panel edge and at the span ends of each control surface; a new lifting
//! surface wherever the planform jumps, the panels leave a gap, the control changes or its
//! chord fraction varies.

use super::coord::{dot, sub};
use super::error::Warning;
use super::import_error::ImportError;
use super::model::StructuralModel;
use super::panels::{Carrier, Control, Placed, Span, warning};
use crate::model::{AeroStation, Airfoil, ControlSurface, LiftingSurface};

type P3 = [f64; 3];

/// Widest spread of chord fractions one lifting surface takes; a wider one is split.
const FRACTION_SPREAD: f64 = 0.05;
/// A node station closer to a panel or box edge than this share of its element is dropped.
const NODE_SNAP: f64 = 0.25;
/// Tolerance, relative to the chord, of planform continuity, panel abutment and box extents.
const GEOMETRY_TOL: f64 = 1e-3;
/// Largest accepted distance (relative to the chord) of the hinge line from the boxes' front.
const HINGE_TOL: f64 = 0.02;

/// The component being built: the model, the carrier, its span axis and its index.
pub(crate) struct Context<'a> {
    pub model: &'a StructuralModel,
    pub carrier: &'a Carrier<'a>,
    pub span: &'a Span,
    pub index: usize,
}

/// A section: the foremost panel's leading-edge point and the chord to the aftmost edge.
#[derive(Debug, Clone, Copy)]
struct Section {
    le: P3,
    chord: f64,
}

impl Section {
    fn same(&self, o: &Section) -> bool {
        let tol = GEOMETRY_TOL * self.chord.max(o.chord);
        (0..3).all(|k| (self.le[k] - o.le[k]).abs() <= tol) && (self.chord - o.chord).abs() <= tol
    }
}

struct Interval {
    from: Section,
    to: Section,
    /// Area (width × mid chord), the weight of its chord fraction.
    area: f64,
    control: Option<(String, f64)>,
}

/// The lifting surfaces of one component.
pub(crate) fn build(
    placed: &[Placed],
    controls: &[Control],
    node_etas: &[f64],
    on: &Context,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<LiftingSurface>, ImportError> {
    let etas = stations(placed, controls, node_etas);
    let mut intervals: Vec<Option<Interval>> = Vec::new();
    let mut deviation = vec![0.0f64; controls.len()];
    let mut abutment = None;
    for w in etas.windows(2) {
        let m = 0.5 * (w[0] + w[1]);
        let set: Vec<&Placed> = placed
            .iter()
            .filter(|p| p.range().0 < m && m < p.range().1)
            .collect();
        if set.is_empty() {
            intervals.push(None);
            continue;
        }
        let mid = section(&set, m);
        if abutment.is_none() {
            abutment = gap(&set, m, mid.chord);
        }
        let mut control = None;
        for (k, c) in controls.iter().enumerate() {
            if let Some((f, d)) = fraction(c, placed, m, mid, on)? {
                if control.is_some() {
                    return Err(c
                        .surface
                        .error(format!(
                            "a second control surface on the same span of component \"{}\" \
                             (the stick model has one per lifting surface)",
                            on.carrier.name
                        ))
                        .into());
                }
                deviation[k] = deviation[k].max(d);
                control = Some((c.variable.clone(), f));
            }
        }
        intervals.push(Some(Interval {
            from: section(&set, w[0]),
            to: section(&set, w[1]),
            area: (w[1] - w[0]) * mid.chord,
            control,
        }));
    }
    if let Some((a, b)) = abutment {
        warnings.push(Warning {
            at: a.origin.clone(),
            card: a.label(),
            message: format!(
                "it and CAERO1 {} do not abut chordwise; the strips run from the foremost \
                 leading edge to the aftmost trailing edge",
                b.eid
            ),
        });
    }
    for (c, d) in controls.iter().zip(deviation) {
        if d > HINGE_TOL {
            let m = format!(
                "the hinge line (y axis of CID1 {}) lies up to {:.1} % of the chord away from \
                 the front of its AELIST boxes; the chord fraction follows the hinge line",
                c.surface.cid1,
                100.0 * d
            );
            warnings.push(warning(c.surface, &m));
        }
        sign_note(c, on, warnings);
    }
    Ok(group(intervals, on.carrier))
}

/// Edges of panels and control boxes, and the beam nodes' span positions inside the panels
/// unless within [`NODE_SNAP`] of an element length of an edge.
fn stations(placed: &[Placed], controls: &[Control], node_etas: &[f64]) -> Vec<f64> {
    let lo = placed
        .iter()
        .map(|p| p.range().0)
        .fold(f64::INFINITY, f64::min);
    let hi = placed
        .iter()
        .map(|p| p.range().1)
        .fold(f64::NEG_INFINITY, f64::max);
    let tol = 1e-6 * (hi - lo);
    let mut edges: Vec<f64> = placed.iter().flat_map(|p| [p.eta1, p.eta4]).collect();
    for c in controls {
        let mut spans: Vec<(f64, f64)> = c.boxes.iter().map(|b| b.span).collect();
        spans.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut run: Option<(f64, f64)> = None;
        for (a, b) in spans {
            match run {
                Some((lo, hi)) if a <= hi + tol => run = Some((lo, hi.max(b))),
                _ => {
                    edges.extend(run.map(|r| [r.0, r.1]).into_iter().flatten());
                    run = Some((a, b));
                }
            }
        }
        edges.extend(run.map(|r| [r.0, r.1]).into_iter().flatten());
    }
    let mut nodes = node_etas.to_vec();
    nodes.sort_by(f64::total_cmp);
    let covered = |e: f64| {
        placed
            .iter()
            .any(|p| e > p.range().0 - tol && e < p.range().1 + tol)
    };
    let mut out = edges.clone();
    for (i, &n) in nodes.iter().enumerate() {
        let prev = i.checked_sub(1).map(|k| n - nodes[k]);
        let next = nodes.get(i + 1).map(|m| m - n);
        let near_edge = edges.iter().any(|&b| {
            let d = (b - n).abs();
            let spacing = if b < n { prev.or(next) } else { next.or(prev) };
            d <= tol || spacing.is_some_and(|s| d < s && d < NODE_SNAP * s)
        });
        if covered(n) && !near_edge {
            out.push(n);
        }
    }
    out.sort_by(f64::total_cmp);
    out.dedup_by(|a, b| (*a - *b).abs() <= tol);
    out
}

/// The section of the panels `set` at span coordinate `eta`.
fn section(set: &[&Placed], eta: f64) -> Section {
    let cuts: Vec<(P3, f64)> = set.iter().map(|p| p.at(eta)).collect();
    let front = cuts
        .iter()
        .min_by(|a, b| a.0[0].total_cmp(&b.0[0]))
        .map_or([0.0; 3], |c| c.0);
    let aft = cuts
        .iter()
        .map(|c| c.0[0] + c.1)
        .fold(f64::NEG_INFINITY, f64::max);
    Section {
        le: front,
        chord: aft - front[0],
    }
}

/// Two panels of `set` that neither abut nor overlap only slightly at `eta`, if any.
fn gap<'a>(
    set: &[&'a Placed],
    eta: f64,
    chord: f64,
) -> Option<(&'a super::aero_cards::Panel, &'a super::aero_cards::Panel)> {
    let mut cuts: Vec<(f64, f64, &Placed)> = set
        .iter()
        .map(|p| {
            let (le, c) = p.at(eta);
            (le[0], le[0] + c, *p)
        })
        .collect();
    cuts.sort_by(|a, b| a.0.total_cmp(&b.0));
    cuts.windows(2)
        .find(|w| (w[1].0 - w[0].1).abs() > GEOMETRY_TOL * chord)
        .map(|w| (w[0].2.panel, w[1].2.panel))
}

/// Chord fraction of control `c` at `eta` (from its hinge line) and the hinge's distance from
/// the front of the boxes (relative to the chord); `None` where it has no box.
fn fraction(
    c: &Control,
    placed: &[Placed],
    eta: f64,
    mid: Section,
    on: &Context,
) -> Result<Option<(f64, f64)>, ImportError> {
    let here: Vec<&super::panels::ControlBox> = c
        .boxes
        .iter()
        .filter(|b| b.span.0 < eta && eta < b.span.1)
        .collect();
    let bands: Vec<(f64, f64)> = here
        .iter()
        .map(|b| {
            let (le, chord) = placed[b.panel].at(eta);
            (le[0] + b.chord.0 * chord, le[0] + b.chord.1 * chord)
        })
        .collect();
    let Some(first) = here.first() else {
        return Ok(None);
    };
    let front = bands.iter().map(|b| b.0).fold(f64::INFINITY, f64::min);
    let aft = bands.iter().map(|b| b.1).fold(f64::NEG_INFINITY, f64::max);
    let covered: f64 = bands.iter().map(|b| b.1 - b.0).sum();
    let (te, tol) = (mid.le[0] + mid.chord, GEOMETRY_TOL * mid.chord);
    let at = |m: &str| {
        c.surface.error(format!(
            "{m} at span position {eta:.4} m of component \"{}\"",
            on.carrier.name
        ))
    };
    if aft < te - tol {
        return Err(
            at("its boxes end ahead of the trailing edge (not a trailing-edge control)").into(),
        );
    }
    if covered < aft - front - tol {
        return Err(at("its boxes do not form one chordwise band").into());
    }
    // The hinge line meets the streamwise section through the leading edge: the plane through
    // it normal to the box panel's span direction.
    let (origin, axis) = c.hinge;
    let normal = placed[first.panel].lateral();
    let along = dot(axis, normal) / dot(normal, normal).sqrt();
    if along.abs() < 0.1 {
        return Err(at("the hinge line (y axis of CID1) does not run along the span").into());
    }
    let u = dot(sub(mid.le, origin), normal) / dot(normal, normal).sqrt() / along;
    let hinge_x = origin[0] + u * axis[0];
    let f = (te - hinge_x) / mid.chord;
    if !(f > tol / mid.chord && f <= 1.0 + HINGE_TOL) {
        return Err(at(&format!(
            "the hinge line lies outside the chord (chord fraction {f:.3})"
        ))
        .into());
    }
    Ok(Some((f.min(1.0), (hinge_x - front).abs() / mid.chord)))
}

/// Positive AESURF deflection turns the aft part about +y of CID1; the stick model's positive
/// deflection raises the load along the surface normal. Say so where they differ.
fn sign_note(c: &Control, on: &Context, warnings: &mut Vec<Warning>) {
    let s = on.span.axis;
    let raw = [0.0, -s[2], s[1]];
    let flip = if raw[2].abs() >= raw[1].abs() {
        raw[2] < 0.0
    } else {
        raw[1] < 0.0
    };
    let normal = if flip { [0.0, s[2], -s[1]] } else { raw };
    let y = c.hinge.1;
    let trailing_edge = [0.0, y[2], -y[1]];
    if dot(trailing_edge, normal) > 0.0 {
        let m = format!(
            "its positive deflection moves the trailing edge along the surface normal, so it is \
             the negative of the stick model's \"{}\" (positive: more load along the normal)",
            c.variable
        );
        warnings.push(warning(c.surface, &m));
    }
}

/// Consecutive intervals as lifting surfaces: split at gaps, planform jumps, control changes
/// and chord-fraction spreads over [`FRACTION_SPREAD`]; the fraction is area-weighted.
fn group(intervals: Vec<Option<Interval>>, carrier: &Carrier) -> Vec<LiftingSurface> {
    let mut groups: Vec<Vec<Interval>> = Vec::new();
    for i in intervals {
        let Some(i) = i else {
            groups.push(Vec::new());
            continue;
        };
        let joins = groups.last().and_then(|g| g.last()).is_some_and(|last| {
            let same_variable =
                last.control.as_ref().map(|c| &c.0) == i.control.as_ref().map(|c| &c.0);
            let fractions = groups
                .last()
                .into_iter()
                .flatten()
                .chain([&i])
                .filter_map(|x| x.control.as_ref().map(|c| c.1));
            let (lo, hi) = fractions.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| {
                (a.min(f), b.max(f))
            });
            last.to.same(&i.from) && same_variable && (hi - lo <= FRACTION_SPREAD || lo > hi)
        });
        match groups.last_mut() {
            Some(g) if joins => g.push(i),
            _ => groups.push(vec![i]),
        }
    }
    groups.retain(|g| !g.is_empty());
    let airfoil = carrier.airfoil.clone().unwrap_or(Airfoil {
        cl_alpha: 2.0 * std::f64::consts::PI,
        alpha_zero_deg: 0.0,
        cm0: 0.0,
    });
    let count = groups.len();
    groups
        .into_iter()
        .enumerate()
        .map(|(k, g)| {
            let station = |s: &Section| AeroStation {
                leading_edge: s.le,
                chord: s.chord,
                twist_deg: 0.0,
                airfoil: airfoil.clone(),
            };
            let mut stations = vec![station(&g[0].from)];
            stations.extend(g.iter().map(|i| station(&i.to)));
            let control_surface = g[0].control.as_ref().map(|(variable, _)| {
                let area: f64 = g.iter().map(|i| i.area).sum();
                let moving: f64 = g
                    .iter()
                    .filter_map(|i| i.control.as_ref().map(|c| c.1 * i.area))
                    .sum();
                ControlSurface {
                    chord_fraction: (moving / area).min(1.0),
                    variable: variable.clone(),
                }
            });
            LiftingSurface {
                name: if count == 1 {
                    carrier.name.to_string()
                } else {
                    format!("{}_{}", carrier.name, k + 1)
                },
                stations,
                control_surface,
            }
        })
        .collect()
}
