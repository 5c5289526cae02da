//! CAERO1 panels and AESURF control surfaces → lifting surfaces along each component's beam:
//! panels assigned to components, the span axis, and the AESURF boxes and hinge lines.

use std::collections::{BTreeMap, BTreeSet};

use super::aero_cards::{AeroCards, Aesurf, Panel};
use super::coord::{add, dot, scale, sub};
use super::error::Warning;
use super::import_error::ImportError;
use super::model::StructuralModel;
use super::panels::{Carrier, Control, ControlBox, Placed, Span, warning};
use super::surfaces::{Context, build};
use crate::model::{ComponentKind, LiftingSurface};

type P3 = [f64; 3];

/// Lifting surfaces per carrier (in carrier order).
pub(crate) fn lifting_surfaces(
    cards: &AeroCards,
    model: &StructuralModel,
    carriers: &[Carrier],
    controls: &BTreeMap<String, String>,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<Vec<LiftingSurface>>, ImportError> {
    let position = |g: i64| model.grid_position(g).unwrap_or_default();
    let owner = assign_panels(cards, carriers, &position)?;
    let labels: BTreeSet<String> = cards
        .surfaces
        .iter()
        .map(|s| s.label.to_uppercase())
        .collect();
    if let Some(label) = controls
        .keys()
        .find(|l| !labels.is_empty() && !labels.contains(&l.to_uppercase()))
    {
        return Err(ImportError::Mapping {
            path: format!("$.controls.{label}"),
            message: "the label of an AESURF of the deck".into(),
        });
    }
    if let Some((label, _)) = controls.iter().find(|(_, v)| v.trim().is_empty()) {
        return Err(ImportError::Mapping {
            path: format!("$.controls.{label}"),
            message: "a non-empty control variable name".into(),
        });
    }
    let mut out = Vec::with_capacity(carriers.len());
    let mut used = BTreeMap::new();
    for (ci, carrier) in carriers.iter().enumerate() {
        let panels: Vec<&Panel> = cards
            .panels
            .iter()
            .zip(&owner)
            .filter(|(_, o)| **o == ci)
            .map(|(p, _)| p)
            .collect();
        if panels.is_empty() {
            out.push(Vec::new());
            continue;
        }
        let (span, beam_nodes) = span_of(carrier, panels[0], &position)?;
        let placed = panels
            .iter()
            .map(|p| place(p, &span, carrier.name))
            .collect::<Result<Vec<_>, _>>()?;
        let node_etas: Vec<f64> = beam_nodes
            .iter()
            .filter_map(|n| node_eta(&placed, *n))
            .collect();
        let on = Context {
            model,
            carrier,
            span: &span,
            index: ci,
        };
        let ctl = controls_of(cards, &placed, &on, controls, &mut used, warnings)?;
        out.push(build(&placed, &ctl, &node_etas, &on, warnings)?);
    }
    trim_variable_note(cards, carriers, &out, &used, warnings);
    Ok(out)
}

/// Panels of the mapping go to their component, the others to the nearest beam.
fn assign_panels(
    cards: &AeroCards,
    carriers: &[Carrier],
    position: &dyn Fn(i64) -> P3,
) -> Result<Vec<usize>, ImportError> {
    let mut owner = vec![usize::MAX; cards.panels.len()];
    let mut paths: Vec<Option<String>> = vec![None; cards.panels.len()];
    let eids: Vec<i64> = cards.panels.iter().map(|p| p.eid).collect();
    for (ci, c) in carriers.iter().enumerate() {
        for (path, item) in &c.mapped {
            let chosen =
                item.select(eids.iter(), "CAERO1")
                    .map_err(|message| ImportError::Mapping {
                        path: path.clone(),
                        message,
                    })?;
            for eid in chosen {
                let k = eids.iter().position(|e| *e == eid).unwrap_or_default();
                if let Some(first) = &paths[k]
                    && owner[k] != ci
                {
                    return Err(ImportError::Mapping {
                        path: path.clone(),
                        message: format!("CAERO1 {eid} is already assigned ({first})"),
                    });
                }
                owner[k] = ci;
                paths[k] = Some(path.clone());
            }
        }
    }
    for (k, p) in cards.panels.iter().enumerate() {
        if owner[k] != usize::MAX {
            continue;
        }
        let centre = scale(
            add(
                add(p.p1, p.p4),
                add(add(p.p1, [p.x12, 0.0, 0.0]), add(p.p4, [p.x43, 0.0, 0.0])),
            ),
            0.25,
        );
        let nearest = carriers
            .iter()
            .enumerate()
            .flat_map(|(ci, c)| {
                c.beams
                    .iter()
                    .map(move |b| (ci, segment_distance(centre, position(b[0]), position(b[1]))))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match nearest {
            Some((ci, _)) => owner[k] = ci,
            None => return Err(p.error("no component has a beam (CBAR) to carry it").into()),
        }
    }
    Ok(owner)
}

fn segment_distance(p: P3, a: P3, b: P3) -> f64 {
    let ab = sub(b, a);
    let l2 = dot(ab, ab);
    let t = if l2 > 0.0 {
        (dot(sub(p, a), ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let d = sub(p, add(a, scale(ab, t)));
    dot(d, d).sqrt()
}

/// The span axis from the root (the beam end nearer the plane of symmetry, else the lower one)
/// to the tip, and the positions of the beam nodes.
fn span_of(
    carrier: &Carrier,
    first: &Panel,
    position: &dyn Fn(i64) -> P3,
) -> Result<(Span, Vec<P3>), ImportError> {
    let mut degree: BTreeMap<i64, usize> = BTreeMap::new();
    for b in &carrier.beams {
        for g in b {
            *degree.entry(*g).or_insert(0) += 1;
        }
    }
    let ends: Vec<i64> = degree
        .iter()
        .filter(|(_, d)| **d == 1)
        .map(|(g, _)| *g)
        .collect();
    let line = ends.len() == 2
        && degree.values().all(|d| *d <= 2)
        && carrier.beams.len() + 1 == degree.len();
    if !line {
        return Err(first
            .error(format!(
                "component \"{}\" carries it, but its CBARs do not form one line from root to tip",
                carrier.name
            ))
            .into());
    }
    let (a, b) = (position(ends[0]), position(ends[1]));
    let extent = dot(sub(b, a), sub(b, a)).sqrt();
    let a_root = if (a[1].abs() - b[1].abs()).abs() > 0.01 * extent {
        a[1].abs() < b[1].abs()
    } else {
        a[2] <= b[2]
    };
    let (root, tip) = if a_root { (a, b) } else { (b, a) };
    let d = [0.0, tip[1] - root[1], tip[2] - root[2]];
    let n = dot(d, d).sqrt();
    if n <= 1e-6 * extent.max(f64::MIN_POSITIVE) {
        return Err(first
            .error(format!(
                "component \"{}\" carries it, but its beam runs along x (no span direction)",
                carrier.name
            ))
            .into());
    }
    let span = Span {
        root,
        axis: scale(d, 1.0 / n),
    };
    Ok((span, degree.keys().map(|g| position(*g)).collect()))
}

/// The span coordinate of a beam node: its projection on the span direction (in the y–z
/// plane) of the panel it lies beside, carried to that panel's span range; `None` beside none.
fn node_eta(placed: &[Placed], p: P3) -> Option<f64> {
    let mut best: Option<(f64, f64)> = None;
    for q in placed {
        let t = q.local(p);
        let outside = (-t).max(t - 1.0).max(0.0);
        if best.is_none_or(|b| outside < b.0) {
            best = Some((outside, q.eta_of_fraction(t.clamp(0.0, 1.0))));
        }
    }
    best.filter(|b| b.0 <= 1e-6).map(|b| b.1)
}

fn place<'a>(p: &'a Panel, span: &Span, name: &str) -> Result<Placed<'a>, ImportError> {
    let (eta1, eta4) = (span.eta(p.p1), span.eta(p.p4));
    let d = sub(p.p4, p.p1);
    let lateral = (d[1] * d[1] + d[2] * d[2]).sqrt();
    if (eta4 - eta1).abs() < 0.5 * lateral || lateral == 0.0 {
        return Err(p
            .error(format!(
                "its span (P1 → P4) does not run along the beam of component \"{name}\""
            ))
            .into());
    }
    Ok(Placed {
        panel: p,
        eta1,
        eta4,
    })
}

fn controls_of<'a>(
    cards: &'a AeroCards,
    placed: &[Placed],
    on: &Context,
    names: &BTreeMap<String, String>,
    used: &mut BTreeMap<String, (usize, i64)>,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<Control<'a>>, ImportError> {
    let mut out = Vec::new();
    for s in &cards.surfaces {
        let (list, at) = cards
            .lists
            .get(&s.alid1)
            .ok_or_else(|| s.error(format!("ALID1 {}: no AELIST with this ID", s.alid1)))?;
        cards.check_list_boxes(s.alid1, list, at)?;
        let mut boxes = Vec::new();
        for (k, p) in placed.iter().enumerate() {
            let (span, chord) = (&p.panel.span_cuts, &p.panel.chord_cuts);
            for id in p.panel.eid..p.panel.eid + p.panel.boxes() {
                let Some((j, i)) = p.panel.box_index(id) else {
                    continue;
                };
                if list.iter().any(|item| item.contains(id)) {
                    let (e0, e1) = (p.eta_of_fraction(span[j]), p.eta_of_fraction(span[j + 1]));
                    boxes.push(ControlBox {
                        panel: k,
                        span: (e0.min(e1), e0.max(e1)),
                        chord: (chord[i], chord[i + 1]),
                    });
                }
            }
        }
        if boxes.is_empty() {
            continue;
        }
        let frame = on.model.frame(s.cid1).ok_or_else(|| {
            s.error(format!(
                "CID1 {}: no rectangular coordinate system with this ID",
                s.cid1
            ))
        })?;
        let variable = match names.iter().find(|(l, _)| l.eq_ignore_ascii_case(&s.label)) {
            Some((_, v)) => v.clone(),
            None => default_variable(on, s, used, placed, warnings),
        };
        used.insert(variable.clone(), (on.index, s.id));
        if !s.unused.is_empty() {
            let m = format!("fields {} are not imported", s.unused.join(", "));
            warnings.push(warning(s, &m));
        }
        out.push(Control {
            surface: s,
            variable,
            hinge: (frame.origin, frame.axes[1]),
            boxes,
        });
    }
    Ok(out)
}

/// `elevator` on a horizontal tail, `rudder` on a vertical one, `right_aileron` or
/// `left_aileron` on a wing (by the side of its panels), else the label in lower case.
fn default_variable(
    on: &Context,
    s: &Aesurf,
    used: &BTreeMap<String, (usize, i64)>,
    placed: &[Placed],
    warnings: &mut Vec<Warning>,
) -> String {
    let y: f64 = placed.iter().map(|p| p.panel.p1[1] + p.panel.p4[1]).sum();
    let side = if y > 0.0 {
        "right_"
    } else if y < 0.0 {
        "left_"
    } else {
        ""
    };
    let base = match on.carrier.kind {
        ComponentKind::Wing => format!("{side}aileron"),
        ComponentKind::HorizontalTail => "elevator".into(),
        ComponentKind::VerticalTail => "rudder".into(),
        _ => s.label.to_lowercase(),
    };
    match used.get(&base) {
        Some((c, other)) if *c == on.index && *other != s.id => {
            let own = s.label.to_lowercase();
            let m = format!(
                "a second control surface on component \"{}\": variable \"{own}\" instead of \"{base}\"",
                on.carrier.name
            );
            warnings.push(warning(s, &m));
            own
        }
        _ => base,
    }
}

/// The trim takes the first control variable by name as the pitch trim: say so if that one
/// drives no horizontal tail.
fn trim_variable_note(
    cards: &AeroCards,
    carriers: &[Carrier],
    surfaces: &[Vec<LiftingSurface>],
    used: &BTreeMap<String, (usize, i64)>,
    warnings: &mut Vec<Warning>,
) {
    let Some((first, (_, id))) = used.iter().next() else {
        return;
    };
    let pitch = carriers.iter().zip(surfaces).any(|(c, list)| {
        c.kind == ComponentKind::HorizontalTail
            && list.iter().any(|s| {
                s.control_surface
                    .as_ref()
                    .is_some_and(|cs| &cs.variable == first)
            })
    });
    if let (false, Some(s)) = (pitch, cards.surfaces.iter().find(|s| s.id == *id)) {
        let m = format!(
            "the trim takes the first control variable by name, \"{first}\", as the pitch trim, \
             and it drives no horizontal tail; rename the variables in the mapping's \"controls\""
        );
        warnings.push(warning(s, &m));
    }
}
