//! Lifting surfaces the mapping document spells out panel by panel (`lifting_surfaces`, as
//! `flexloads export nastran` writes them): the stations are exactly the span divisions of the
//! listed CAERO1 panels, the control surface is the AESURF whose AELIST boxes cover every strip
//! from a chord cut to the trailing edge, and the chord fraction is the boxes' (QRG, CAERO1,
//! AESURF, AELIST).

use std::collections::{BTreeMap, BTreeSet};

use super::aero_cards::{AeroCards, Aesurf, Panel};
use super::coord::{add, dot, scale, sub};
use super::error::Warning;
use super::import_error::ImportError;
use super::mapping::{ComponentMap, MappedSurface};
use super::model::StructuralModel;
use super::panels::warning;
use crate::model::{AeroStation, Airfoil, ControlSurface, LiftingSurface};

type P3 = [f64; 3];

/// Tolerance, relative to the chord, of one panel's P1/X12 against the last one's P4/X43.
const ABUTMENT_TOL: f64 = 1e-6;

fn mapping(path: String, message: impl Into<String>) -> ImportError {
    ImportError::Mapping {
        path,
        message: message.into(),
    }
}

/// A station's leading edge and chord.
type Section = (P3, f64);

/// One strip of a surface: its panel, span row, width (in the y–z plane) and mean chord.
struct Strip<'a> {
    panel: &'a Panel,
    row: usize,
    area: f64,
}

/// The lifting surfaces of every mapped component, in mapping order.
pub(crate) fn mapped_surfaces(
    cards: &AeroCards,
    model: &StructuralModel,
    map: &ComponentMap,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<Vec<LiftingSurface>>, ImportError> {
    let boxes = control_boxes(cards, model)?;
    check_control_labels(cards, map)?;
    let mut used: BTreeMap<i64, String> = BTreeMap::new();
    let mut driven: BTreeMap<i64, String> = BTreeMap::new();
    let mut out = Vec::with_capacity(map.components.len());
    for (ci, c) in map.components.iter().enumerate() {
        let default_airfoil = c.airfoil.clone().unwrap_or(Airfoil {
            cl_alpha: 2.0 * std::f64::consts::PI,
            alpha_zero_deg: 0.0,
            cm0: 0.0,
        });
        let mut list = Vec::new();
        for (si, surface) in c.lifting_surfaces.iter().enumerate() {
            let path = format!("$.components[{ci}].lifting_surfaces[{si}]");
            let (sections, strips) = chain(cards, surface, &path, &mut used)?;
            let stations = stations(surface, &sections, &default_airfoil, &path)?;
            let control = control(cards, &boxes, &strips, surface, map, &path, &mut driven)?;
            if let Some((s, _)) = &control
                && !s.unused.is_empty()
            {
                let m = format!("fields {} are not imported", s.unused.join(", "));
                warnings.push(warning(s, &m));
            }
            list.push(LiftingSurface {
                name: surface.name.clone(),
                stations,
                control_surface: control.map(|(_, cs)| cs),
            });
        }
        out.push(list);
    }
    if let Some(p) = cards.panels.iter().find(|p| !used.contains_key(&p.eid)) {
        return Err(mapping(
            "$.components".into(),
            format!(
                "CAERO1 {} is in no lifting surface of the mapping (when lifting_surfaces are \
                 given, every panel is in one)",
                p.eid
            ),
        ));
    }
    Ok(out)
}

/// The stations (leading edge, chord) of a chain of panels and its strips.
fn chain<'a>(
    cards: &'a AeroCards,
    surface: &MappedSurface,
    path: &str,
    used: &mut BTreeMap<i64, String>,
) -> Result<(Vec<Section>, Vec<Strip<'a>>), ImportError> {
    if surface.caero.is_empty() {
        return Err(mapping(format!("{path}.caero"), "at least one CAERO1 ID"));
    }
    let mut sections: Vec<Section> = Vec::new();
    let mut strips = Vec::new();
    let mut previous: Option<&Panel> = None;
    for (k, eid) in surface.caero.iter().enumerate() {
        let at = format!("{path}.caero[{k}]");
        let panel = cards
            .panels
            .iter()
            .find(|p| p.eid == *eid)
            .ok_or_else(|| mapping(at.clone(), format!("no CAERO1 {eid} in the deck")))?;
        if let Some(first) = used.insert(*eid, at.clone()) {
            return Err(mapping(at, format!("CAERO1 {eid} is already in {first}")));
        }
        let cuts = &panel.span_cuts;
        let n = cuts.len() - 1;
        for (j, t) in cuts.iter().enumerate() {
            let point = match j {
                0 => (panel.p1, panel.x12),
                _ if j == n => (panel.p4, panel.x43),
                _ => (
                    add(panel.p1, scale(sub(panel.p4, panel.p1), *t)),
                    panel.x12 + t * (panel.x43 - panel.x12),
                ),
            };
            if j == 0
                && let (Some(last), Some(before)) = (sections.last(), previous)
            {
                let d = sub(point.0, last.0);
                let tol = ABUTMENT_TOL * point.1.max(last.1);
                if dot(d, d).sqrt() > tol || (point.1 - last.1).abs() > tol {
                    return Err(panel
                        .error(format!(
                            "its P1/X12 edge is not the P4/X43 edge of CAERO1 {}, the panel \
                             before it in {path}.caero",
                            before.eid
                        ))
                        .into());
                }
                continue;
            }
            sections.push(point);
        }
        for row in 0..n {
            let (a, b) = (
                &sections[sections.len() - 1 - n + row],
                &sections[sections.len() - n + row],
            );
            let d = sub(b.0, a.0);
            let width = (d[1] * d[1] + d[2] * d[2]).sqrt();
            strips.push(Strip {
                panel,
                row,
                area: width * 0.5 * (a.1 + b.1),
            });
        }
        previous = Some(panel);
    }
    Ok((sections, strips))
}

fn stations(
    surface: &MappedSurface,
    sections: &[Section],
    default_airfoil: &Airfoil,
    path: &str,
) -> Result<Vec<AeroStation>, ImportError> {
    if !surface.stations.is_empty() && surface.stations.len() != sections.len() {
        return Err(mapping(
            format!("{path}.stations"),
            format!(
                "one entry per station: {} (the span divisions of its panels), found {}",
                sections.len(),
                surface.stations.len()
            ),
        ));
    }
    Ok(sections
        .iter()
        .enumerate()
        .map(|(k, (le, chord))| {
            let given = surface.stations.get(k);
            AeroStation {
                leading_edge: *le,
                chord: *chord,
                twist_deg: given.map_or(0.0, |s| s.twist_deg),
                airfoil: given
                    .and_then(|s| s.airfoil.clone())
                    .unwrap_or_else(|| default_airfoil.clone()),
            }
        })
        .collect())
}

/// Per AESURF (by ID): the chord rows of its boxes on each (panel, span row).
type Boxes = BTreeMap<i64, BTreeMap<(i64, usize), BTreeSet<usize>>>;

fn control_boxes(cards: &AeroCards, model: &StructuralModel) -> Result<Boxes, ImportError> {
    let mut out = Boxes::new();
    for s in &cards.surfaces {
        let (list, at) = cards
            .lists
            .get(&s.alid1)
            .ok_or_else(|| s.error(format!("ALID1 {}: no AELIST with this ID", s.alid1)))?;
        model.frame(s.cid1).ok_or_else(|| {
            s.error(format!(
                "CID1 {}: no rectangular coordinate system with this ID",
                s.cid1
            ))
        })?;
        cards.check_list_boxes(s.alid1, list, at)?;
        let rows = out.entry(s.id).or_default();
        for p in &cards.panels {
            for id in p.eid..p.eid + p.boxes() {
                if let Some((j, i)) = p.box_index(id)
                    && list.iter().any(|item| item.contains(id))
                {
                    rows.entry((p.eid, j)).or_default().insert(i);
                }
            }
        }
    }
    Ok(out)
}

fn check_control_labels(cards: &AeroCards, map: &ComponentMap) -> Result<(), ImportError> {
    for (label, variable) in &map.controls {
        if !cards
            .surfaces
            .iter()
            .any(|s| s.label.eq_ignore_ascii_case(label))
        {
            return Err(mapping(
                format!("$.controls.{label}"),
                "the label of an AESURF of the deck",
            ));
        }
        if variable.trim().is_empty() {
            return Err(mapping(
                format!("$.controls.{label}"),
                "a non-empty control variable name",
            ));
        }
    }
    Ok(())
}

/// The AESURF on the strips of a surface and its stick-model control, if one has boxes there.
fn control<'a>(
    cards: &'a AeroCards,
    boxes: &Boxes,
    strips: &[Strip],
    surface: &MappedSurface,
    map: &ComponentMap,
    path: &str,
    driven: &mut BTreeMap<i64, String>,
) -> Result<Option<(&'a Aesurf, ControlSurface)>, ImportError> {
    let on = |s: &&Aesurf| {
        boxes[&s.id]
            .keys()
            .any(|(eid, _)| strips.iter().any(|t| t.panel.eid == *eid))
    };
    let here: Vec<&Aesurf> = cards.surfaces.iter().filter(on).collect();
    let Some(&s) = here.first() else {
        return Ok(None);
    };
    let refuse = |m: String| -> ImportError { s.error(m).into() };
    if let Some(other) = here.get(1) {
        return Err(refuse(format!(
            "AESURF {} has boxes on lifting surface \"{}\" too; a lifting surface has one \
             control surface",
            other.label, surface.name
        )));
    }
    if let Some(first) = driven.insert(s.id, path.to_string()) {
        return Err(refuse(format!(
            "its boxes lie on {first} and on {path}; one AESURF drives one mapped lifting surface"
        )));
    }
    let rows = &boxes[&s.id];
    let mut fractions = Vec::with_capacity(strips.len());
    for t in strips {
        let Some(chord_rows) = rows.get(&(t.panel.eid, t.row)) else {
            return Err(refuse(format!(
                "it covers only part of lifting surface \"{}\": no box on span row {} of CAERO1 \
                 {} (the stick model's control spans its whole surface)",
                surface.name,
                t.row + 1,
                t.panel.eid
            )));
        };
        let last = t.panel.chord_cuts.len() - 2;
        let first = chord_rows.first().copied().unwrap_or(last);
        if chord_rows.len() != last + 1 - first || chord_rows.last() != Some(&last) {
            return Err(refuse(format!(
                "its boxes on span row {} of CAERO1 {} do not form one band reaching the \
                 trailing edge",
                t.row + 1,
                t.panel.eid
            )));
        }
        fractions.push((1.0 - t.panel.chord_cuts[first], t.area));
    }
    let chord_fraction = if fractions.iter().all(|f| f.0 == fractions[0].0) {
        fractions[0].0
    } else {
        let area: f64 = fractions.iter().map(|f| f.1).sum();
        fractions.iter().map(|f| f.0 * f.1).sum::<f64>() / area
    };
    let variable = map
        .controls
        .iter()
        .find(|(l, _)| l.eq_ignore_ascii_case(&s.label))
        .map_or_else(|| s.label.to_lowercase(), |(_, v)| v.clone());
    Ok(Some((
        s,
        ControlSurface {
            chord_fraction,
            variable,
        },
    )))
}
