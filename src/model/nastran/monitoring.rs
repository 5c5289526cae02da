//! MONPNT1 → monitoring stations at an element end; the AECOMP/SET1 grids of the point decide
//! which CBAR the cut goes through (QRG, MONPNT1, AECOMP, SET1).

use std::collections::{BTreeMap, BTreeSet};

use super::aero_cards::id_list;
use super::card::Card;
use super::cards::{Components, int_at_least};
use super::components::IdItem;
use super::coord::{dot, sub};
use super::deck::BulkDeck;
use super::error::{NastranError, Warning};
use super::model::StructuralModel;
use crate::model::{ElementEnd, MonitoringStation, StationAxes};

/// A CBAR as the stations see it: component index, element id in the stick model and end
/// grids.
pub(crate) struct Beam {
    pub component: usize,
    pub id: String,
    pub ends: [i64; 2],
}

/// The stations and which AECOMP names and SET1 IDs they used.
pub(crate) struct Stations {
    pub stations: Vec<MonitoringStation>,
    pub aecomp_used: BTreeSet<String>,
    pub set1_used: BTreeSet<i64>,
}

/// One monitoring station per MONPNT1: at the CBAR that crosses the boundary of its AECOMP's
/// SET1 grids (the end inside, nearest the point), else at the nearest element end.
pub(crate) fn stations(
    deck: &BulkDeck,
    model: &StructuralModel,
    names: &[String],
    beams: &[Beam],
    warnings: &mut Vec<Warning>,
) -> Result<Stations, NastranError> {
    let aecomp = aecomps(deck)?;
    let sets = set1s(deck)?;
    let position = |g: i64| model.grid_position(g).unwrap_or_default();
    let distance = |g: i64, p: [f64; 3]| {
        let d = sub(position(g), p);
        dot(d, d).sqrt()
    };
    let mut out = Stations {
        stations: Vec::new(),
        aecomp_used: BTreeSet::new(),
        set1_used: BTreeSet::new(),
    };
    for card in deck.cards_named("MONPNT1") {
        let name = card.span(1).map(|s| s.raw.clone()).unwrap_or_default();
        card.string(1)?;
        let axes = Components::from_field(card, 9)?;
        let comp = card.string(10)?.to_string();
        let (point, cd) = point_and_cd(card, model)?;
        let station_axes = output_axes(card, model, cd)?;
        if axes.to_string() != "123456" {
            warnings.push(Warning {
                at: card.origin.clone(),
                card: card.label(),
                message: format!("AXES = {axes}: the station recovers all six load components"),
            });
        }
        let grids = cut_grids(card, &comp, &aecomp, &sets, beams, &mut out)?;
        let nearest = |filter: &dyn Fn(&Beam, usize) -> bool| {
            beams
                .iter()
                .flat_map(|b| (0..2).map(move |k| (b, k)))
                .filter(|(b, k)| filter(b, *k))
                .min_by(|a, b| {
                    distance(a.0.ends[a.1], point).total_cmp(&distance(b.0.ends[b.1], point))
                })
        };
        let crossing = grids
            .as_ref()
            .and_then(|g| nearest(&|b, k| g.contains(&b.ends[k]) && !g.contains(&b.ends[1 - k])));
        let chosen = match (&grids, crossing) {
            (_, Some(c)) => Some(c),
            (Some(g), None) => {
                let inside = nearest(&|b, _| g.contains(&b.ends[0]) && g.contains(&b.ends[1]));
                warnings.push(Warning {
                    at: card.origin.clone(),
                    card: card.label(),
                    message: format!(
                        "no CBAR crosses the boundary of AECOMP {comp}'s grids (the cut is \
                         through a rigid element); the station is the nearest element end, \
                         which leaves out the loads of that end's grid"
                    ),
                });
                inside.or_else(|| nearest(&|_, _| true))
            }
            (None, None) => {
                warnings.push(Warning {
                    at: card.origin.clone(),
                    card: card.label(),
                    message: format!(
                        "COMP {comp} is no AECOMP of type SET1; the station is the element end \
                         nearest the point"
                    ),
                });
                nearest(&|_, _| true)
            }
        };
        let Some((beam, end)) = chosen else {
            return Err(card.card_error("the model has no CBAR to put the station on"));
        };
        // Loads are recovered about the element end; MONPNT1 sums them about its point.
        let offset = distance(beam.ends[end], point);
        if offset > 1e-3 {
            warnings.push(Warning {
                at: card.origin.clone(),
                card: card.label(),
                message: format!(
                    "the point (X1–X3) is {offset:.3} m from grid {}, the element end the \
                     station is put on; its moments are about that grid, not moved to the point",
                    beam.ends[end]
                ),
            });
        }
        out.stations.push(MonitoringStation {
            name,
            component: names[beam.component].clone(),
            element: beam.id.clone(),
            end: if end == 0 {
                ElementEnd::A
            } else {
                ElementEnd::B
            },
            axes: station_axes,
        });
    }
    Ok(out)
}

/// AECOMP name → its type and its list's IDs.
fn aecomps(deck: &BulkDeck) -> Result<BTreeMap<String, (String, Vec<i64>)>, NastranError> {
    let mut aecomp: BTreeMap<String, (String, Vec<i64>)> = BTreeMap::new();
    for card in deck.cards_named("AECOMP") {
        let name = card.string(1)?.to_string();
        let kind = card.string(2)?.to_string();
        let ids = (3..card.fields().len())
            .filter(|p| !card.field(*p).is_blank())
            .map(|p| card.int(p))
            .collect::<Result<Vec<i64>, _>>()?;
        aecomp.insert(name, (kind, ids));
    }
    Ok(aecomp)
}

/// SET1 ID → its grid IDs and ranges (after SKIN, if given).
fn set1s(deck: &BulkDeck) -> Result<BTreeMap<i64, Vec<IdItem>>, NastranError> {
    let mut sets: BTreeMap<i64, Vec<IdItem>> = BTreeMap::new();
    for card in deck.cards_named("SET1") {
        let sid = super::cards::id(card, 1, "a set ID")?;
        let start = if matches!(card.field(2), super::field::Field::Text(t) if t == "SKIN") {
            3
        } else {
            2
        };
        sets.insert(sid, id_list(card, start)?);
    }
    Ok(sets)
}

/// MONPNT1's point in basic (X1–X3 in CP) and its CD.
fn point_and_cd(card: &Card, model: &StructuralModel) -> Result<([f64; 3], i64), NastranError> {
    let cp = int_at_least(card, 11, 0, 0, "a coordinate system ID")?;
    let local = [
        card.real_or(12, 0.0)?,
        card.real_or(13, 0.0)?,
        card.real_or(14, 0.0)?,
    ];
    let cd = int_at_least(card, 15, 0, 0, "a coordinate system ID")?;
    let frame = model.frame(cp).ok_or_else(|| {
        card.field_error(
            11,
            format!("a rectangular coordinate system (no CORD1R/CORD2R {cp})"),
        )
    })?;
    Ok((frame.point_to_basic(local), cd))
}

/// The station's own axes from MONPNT1's CD (0: none), in basic.
fn output_axes(
    card: &Card,
    model: &StructuralModel,
    cd: i64,
) -> Result<Option<StationAxes>, NastranError> {
    if cd == 0 {
        return Ok(None);
    }
    let f = model.frame(cd).ok_or_else(|| {
        card.field_error(
            15,
            format!("a rectangular coordinate system (no CORD1R/CORD2R {cd})"),
        )
    })?;
    Ok(Some(StationAxes {
        x: f.axes[0],
        y: f.axes[1],
        z: f.axes[2],
    }))
}

/// The beam-end grids in the SET1s of AECOMP `comp` (None if it is no AECOMP of type SET1);
/// the AECOMP and SET1s are marked used.
fn cut_grids(
    card: &Card,
    comp: &str,
    aecomp: &BTreeMap<String, (String, Vec<i64>)>,
    sets: &BTreeMap<i64, Vec<IdItem>>,
    beams: &[Beam],
    out: &mut Stations,
) -> Result<Option<BTreeSet<i64>>, NastranError> {
    Ok(match aecomp.get(comp) {
        Some((kind, ids)) if kind == "SET1" => {
            out.aecomp_used.insert(comp.to_string());
            let mut g = BTreeSet::new();
            for sid in ids {
                let items = sets.get(sid).ok_or_else(|| {
                    card.card_error(format!(
                        "AECOMP {comp} lists SET1 {sid}, which the deck does not hold"
                    ))
                })?;
                out.set1_used.insert(*sid);
                for b in beams {
                    g.extend(
                        b.ends
                            .iter()
                            .filter(|e| items.iter().any(|i| i.contains(**e))),
                    );
                }
            }
            Some(g)
        }
        _ => None,
    })
}
