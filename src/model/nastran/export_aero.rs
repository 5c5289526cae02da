//! Lifting surfaces as CAERO1 panels, one per strip (P1/X12 at the root-side station, P4/X43
//! at the next), PAERO1, and each control surface as AESURF with its hinge CORD2R (y axis along
//! the hinge line, positive rotation = the stick model's positive deflection), AELIST of the
//! boxes aft of the hinge and the AEFACT chord division there (QRG, CAERO1, AESURF).

use std::collections::BTreeSet;

use super::bulk_writer::{Entry, Value, as_written, is_name};
use super::export_ids::{ExportError, comment, unsupported};
use super::mapping::{ComponentMap, MappedStation, MappedSurface};
use crate::model::{Airfoil, LiftingSurface, ValidatedModel};

type P3 = [f64; 3];

/// Interference group and property of every panel.
const IGID: i64 = 1;
const PAERO: i64 = 1;

fn sub(a: P3, b: P3) -> P3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: P3, b: P3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn unit(a: P3) -> Option<P3> {
    let n = dot(a, a).sqrt();
    (n > 0.0 && n.is_finite()).then(|| a.map(|x| x / n))
}

fn cross(a: P3, b: P3) -> P3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn default_airfoil() -> Airfoil {
    Airfoil {
        cl_alpha: 2.0 * std::f64::consts::PI,
        alpha_zero_deg: 0.0,
        cm0: 0.0,
    }
}

/// Writes the aerodynamic cards with box IDs from `above` on (rounded up to a thousand).
pub(crate) fn write(
    v: &ValidatedModel,
    above: i64,
    cards: &mut Vec<Entry>,
    mapping: &mut ComponentMap,
) -> Result<(), ExportError> {
    let m = v.model();
    if m.components.iter().all(|c| c.lifting_surfaces.is_empty()) {
        return Ok(());
    }
    cards.push(comment(
        "lifting surfaces: one CAERO1 per strip (P1/X12 root side), flat, streamwise chords",
    ));
    cards.push(Entry::new("PAERO1", [Value::Int(PAERO)]));
    let mut eid = (above + 999) / 1000 * 1000;
    let mut labels = BTreeSet::new();
    let mut control_id = 0;
    for (ci, c) in m.components.iter().enumerate() {
        let airfoil = common_airfoil(&c.lifting_surfaces);
        let mc = &mut mapping.components[ci];
        if airfoil != default_airfoil() {
            mc.airfoil = Some(airfoil.clone());
        }
        for (si, s) in c.lifting_surfaces.iter().enumerate() {
            let path = format!("$.components[{ci}].lifting_surfaces[{si}]");
            cards.push(comment(&format!(
                "lifting surface {} of {}",
                s.name, c.name
            )));
            let fraction = s
                .control_surface
                .as_ref()
                .map(|cs| cs.chord_fraction)
                .filter(|f| *f < 1.0);
            if let Some(f) = fraction {
                control_id += 1;
                cards.push(Entry::new(
                    "AEFACT",
                    [
                        Value::Int(control_id),
                        0.0.into(),
                        (1.0 - f).into(),
                        1.0.into(),
                    ],
                ));
            }
            let (nchord, lchord) = match fraction {
                Some(_) => (0, Value::Int(control_id)),
                None => (1, Value::Blank),
            };
            let boxes = if fraction.is_some() { 2 } else { 1 };
            let mut panels = Vec::new();
            let mut moving = Vec::new();
            for w in s.stations.windows(2) {
                panels.push(eid);
                moving.push(eid + boxes - 1);
                let mut f: Vec<Value> = vec![
                    eid.into(),
                    PAERO.into(),
                    Value::Blank,
                    Value::Int(1),
                    Value::Int(nchord),
                    Value::Blank,
                    lchord.clone(),
                    IGID.into(),
                ];
                for st in w {
                    f.extend(st.leading_edge.map(Value::Real));
                    f.push(st.chord.into());
                }
                cards.push(Entry::new("CAERO1", f));
                eid += boxes;
            }
            if let Some(cs) = &s.control_surface {
                if fraction.is_none() {
                    control_id += 1;
                }
                let mut label = cs.variable.to_uppercase();
                let mut k = control_id;
                while !is_name(&label) || labels.contains(&label) {
                    label = format!("CS{k}");
                    k += 1;
                }
                labels.insert(label.clone());
                if label.to_lowercase() != cs.variable {
                    mapping.controls.insert(label.clone(), cs.variable.clone());
                }
                cards.push(hinge(control_id, s, cs.chord_fraction, &path)?);
                cards.push(Entry::new(
                    "AESURF",
                    [
                        Value::Int(control_id),
                        Value::Text(label),
                        Value::Int(control_id),
                        Value::Int(control_id),
                    ],
                ));
                let mut f = vec![Value::Int(control_id)];
                f.extend(moving.iter().map(|b| Value::Int(*b)));
                cards.push(Entry::new("AELIST", f));
            }
            let stations = if s
                .stations
                .iter()
                .all(|st| st.twist_deg == 0.0 && st.airfoil == airfoil)
            {
                Vec::new()
            } else {
                s.stations
                    .iter()
                    .map(|st| MappedStation {
                        twist_deg: st.twist_deg,
                        airfoil: (st.airfoil != airfoil).then(|| st.airfoil.clone()),
                    })
                    .collect()
            };
            mc.lifting_surfaces.push(MappedSurface {
                name: s.name.clone(),
                caero: panels,
                stations,
            });
        }
    }
    if eid > super::export_ids::MAX_ID {
        return Err(unsupported(
            "$.components".into(),
            format!("aerodynamic box IDs reach {eid}, beyond Nastran's 10⁸"),
        ));
    }
    Ok(())
}

/// The airfoil most stations of a component's surfaces have (the first station's on a tie).
fn common_airfoil(surfaces: &[LiftingSurface]) -> Airfoil {
    let all: Vec<&Airfoil> = surfaces
        .iter()
        .flat_map(|s| s.stations.iter().map(|st| &st.airfoil))
        .collect();
    let mut best: Option<(&Airfoil, usize)> = None;
    for a in &all {
        let n = all.iter().filter(|b| **b == *a).count();
        if best.is_none_or(|b| n > b.1) {
            best = Some((a, n));
        }
    }
    best.map_or_else(default_airfoil, |b| b.0.clone())
}

/// The hinge CORD2R: origin at the root station's hinge point (chord fraction from the
/// trailing edge), y towards the tip station's, x streamwise in the plane normal to y; y
/// reversed where a positive rotation would move the trailing edge along the surface normal
/// (the stick model's positive deflection moves it against the normal, raising the load).
/// Computed from the leading edges, chords and chord cut as the deck writes them.
fn hinge(cid: i64, s: &LiftingSurface, fraction: f64, path: &str) -> Result<Entry, ExportError> {
    let (first, last) = match (s.stations.first(), s.stations.last()) {
        (Some(a), Some(b)) => (a, b),
        _ => return Err(unsupported(path.into(), "at least two stations")),
    };
    let cut = if fraction < 1.0 {
        as_written(1.0 - fraction)
    } else {
        0.0
    };
    let le = |st: &crate::model::AeroStation| st.leading_edge.map(as_written);
    let point = |st: &crate::model::AeroStation| {
        let mut p = le(st);
        p[0] += cut * as_written(st.chord);
        p
    };
    let (h0, h1) = (point(first), point(last));
    let along = unit(sub(h1, h0))
        .ok_or_else(|| unsupported(format!("{path}.stations"), "a hinge line of some length"))?;
    let raw = cross([1.0, 0.0, 0.0], sub(le(last), le(first)));
    let flip = if raw[2].abs() >= raw[1].abs() {
        raw[2] < 0.0
    } else {
        raw[1] < 0.0
    };
    let normal = if flip { raw.map(|x| -x) } else { raw };
    let trailing_edge = [0.0, along[2], -along[1]];
    let y = if dot(trailing_edge, normal) > 0.0 {
        along.map(|a| -a)
    } else {
        along
    };
    let x = unit(sub([1.0, 0.0, 0.0], y.map(|c| c * y[0]))).ok_or_else(|| {
        unsupported(
            format!("{path}.control_surface"),
            "a hinge line across the stream (this one runs along x)",
        )
    })?;
    let z = cross(x, y);
    let b = [h0[0] + z[0], h0[1] + z[1], h0[2] + z[2]];
    let c = [h0[0] + x[0], h0[1] + x[1], h0[2] + x[2]];
    let mut f: Vec<Value> = vec![Value::Int(cid), Value::Blank];
    f.extend(h0.into_iter().chain(b).chain(c).map(Value::Real));
    Ok(Entry::new("CORD2R", f))
}
