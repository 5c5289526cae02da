//! A Nastran deck as a `flexloads/stick-model/1` document: GRID → nodes, CBAR/CBEAM → beams
//! (an offset end → a node rigidly linked to its grid), CONM2/CONM1 → lumped masses,
//! RBE2/RBAR → rigid connections, SPC → clamps, CAERO1/AESURF → lifting surfaces, MONPNT1 →
//! monitoring stations. Every card is converted, refused, or reported as unused.

pub use super::import_error::ImportError;
use std::collections::{BTreeMap, BTreeSet};

use super::aero::lifting_surfaces;
use super::aero_cards::{AeroCards, read_aero};
use super::bar_ends::{BarEnds, bar_ends, orientation};
pub use super::components::ComponentMap;
use super::components::{Planned, plan};
use super::deck::BulkDeck;
use super::error::{NastranError, Warning};
use super::mapped_surfaces::mapped_surfaces;
use super::members::{clamped, lumped_mass, rigid_links, section};
use super::model::StructuralModel;
use super::monitoring::{Beam, stations};
use super::names::Names;
use super::panels::Carrier;
use crate::model::{
    BeamElement, Boundary, Component, Connection, ConnectionKind, Node, NodeRef,
    STICK_MODEL_SCHEMA, StickModel, UnitSystem,
};

/// Cards the conversion reads.
const CONVERTED: [&str; 23] = [
    "GRID", "CORD2R", "CORD1R", "CBAR", "CBEAM", "PBAR", "PBARL", "PBEAM", "MAT1", "CONM2",
    "CONM1", "RBE2", "RBAR", "SPC", "SPC1", "CAERO1", "PAERO1", "AEFACT", "AESURF", "AELIST",
    "MONPNT1", "AECOMP", "SET1",
];

const SPLINES: &str = "splines are not imported: each strip follows the beam of its component";
const SOLUTION: &str = "solution and output requests are not imported";

/// Cards knowingly not used (a warning each), with the reason.
const NOT_IMPORTED: [(&str, &str); 23] = [
    (
        "DMI",
        "direct matrix input is not imported (a W2GJ camber/twist downwash is lost: the stations \
         are flat, with zero twist and zero-lift angle)",
    ),
    ("SPLINE1", SPLINES),
    ("SPLINE2", SPLINES),
    ("SPLINE4", SPLINES),
    ("SPLINE5", SPLINES),
    ("SPLINE6", SPLINES),
    ("SPLINE7", SPLINES),
    ("SET2", SPLINES),
    ("AERO", "reference values are not imported"),
    ("AEROS", "reference values are not imported"),
    (
        "AESTAT",
        "trim variables are the stick model's angle of attack and control surfaces",
    ),
    (
        "AEPARM",
        "trim variables are the stick model's angle of attack and control surfaces",
    ),
    ("AELINK", "control surface links are not imported"),
    ("AECOMPL", "only AECOMP of type SET1 is used, by MONPNT1"),
    ("TRIM", SOLUTION),
    ("MKAERO1", SOLUTION),
    ("MKAERO2", SOLUTION),
    ("FLFACT", SOLUTION),
    ("FLUTTER", SOLUTION),
    ("GUST", SOLUTION),
    ("EIGR", SOLUTION),
    ("EIGRL", SOLUTION),
    ("PARAM", SOLUTION),
];

/// How to convert.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ImportOptions {
    /// Model name (default: the mapping's, else "Nastran import").
    pub name: Option<String>,
    /// Components by the mapping document; inferred without one.
    pub components: Option<ComponentMap>,
}

/// The converted model and what the conversion noticed on the way.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    pub model: StickModel,
    pub warnings: Vec<Warning>,
}

/// Converts a deck (all its files already merged) into a stick model in SI (the deck's units
/// are taken as SI: m, kg, N).
pub fn import_stick_model(
    deck: &BulkDeck,
    options: &ImportOptions,
) -> Result<Imported, ImportError> {
    let mut warnings = card_policy(deck)?;
    let model = StructuralModel::from_deck(deck)?;
    warnings.extend(model.warnings.iter().cloned());
    structural_grids(&model)?;
    let clamps = clamped(deck, &model)?;
    let links = rigid_links(deck, &model)?;
    let mut nodes: BTreeSet<i64> = clamps.clone();
    nodes.extend(model.cbar.values().flat_map(|b| [b.ga, b.gb]));
    nodes.extend(links.iter().flat_map(|l| [l.1, l.2]));
    nodes.extend(model.conm2.values().map(|m| m.g));
    unused_grids(&model, &nodes, &mut warnings);
    let map = options.components.as_ref();
    let planned = plan(&model, &nodes, map)?;
    let mut owner: BTreeMap<i64, usize> = BTreeMap::new();
    for (ci, p) in planned.iter().enumerate() {
        owner.extend(p.grids.iter().map(|g| (*g, ci)));
    }
    let names = Names::new(map, &planned, &model)?;
    let mut components = component_nodes(&planned, &names, &model);
    let owners = Owners {
        planned: &planned,
        owner: &owner,
        names: &names,
    };
    let (beams, offset_links) =
        place_beams(deck, &model, map, &owners, &mut components, &mut warnings)?;
    for m in model.conm2.values() {
        let ci = owner[&m.g];
        if let Some(mut lm) = lumped_mass(m, &model, &mut warnings)? {
            lm.id = names.mass(ci, m.eid);
            lm.node = names.node(ci, m.g);
            components[ci].masses.push(lm);
        }
    }
    let node_ref = |g: i64| NodeRef {
        component: planned[owner[&g]].name.clone(),
        node: names.node(owner[&g], g),
    };
    let connections = links
        .iter()
        .map(|&(eid, gn, gm)| Connection {
            name: names.connection(model.rbe2[&eid].card, eid, gm),
            kind: ConnectionKind::Rigid,
            master: node_ref(gn),
            slave: node_ref(gm),
        })
        .chain(offset_links)
        .collect();
    let cards = read_aero(deck, &model)?;
    let component_names: Vec<String> = planned.iter().map(|p| p.name.clone()).collect();
    attach_surfaces(
        &cards,
        &model,
        map,
        &planned,
        &beams,
        &mut components,
        &mut warnings,
    )?;
    let mut found = stations(deck, &model, &component_names, &beams, &mut warnings)?;
    names.station_names(&mut found.stations)?;
    unused_sets(deck, &found, &mut warnings);
    let boundary = if clamps.is_empty() {
        Boundary::Free
    } else {
        Boundary::Clamped {
            nodes: clamps.iter().map(|g| node_ref(*g)).collect(),
        }
    };
    Ok(Imported {
        model: StickModel {
            schema: STICK_MODEL_SCHEMA.into(),
            name: options
                .name
                .clone()
                .or_else(|| map.and_then(|m| m.name.clone()))
                .unwrap_or_else(|| "Nastran import".into()),
            description: map.and_then(|m| m.description.clone()),
            units: UnitSystem::Si,
            components,
            connections,
            boundary,
            monitoring_stations: found.stations,
        },
        warnings,
    })
}

/// One component per planned one, holding the nodes of its grids (elements, masses and
/// surfaces come later).
fn component_nodes(planned: &[Planned], names: &Names, model: &StructuralModel) -> Vec<Component> {
    planned
        .iter()
        .enumerate()
        .map(|(ci, p)| Component {
            name: p.name.clone(),
            kind: p.kind,
            nodes: p
                .grids
                .iter()
                .map(|g| Node {
                    id: names.node(ci, *g),
                    position: model.grid_position(*g).unwrap_or_default(),
                })
                .collect(),
            elements: Vec::new(),
            masses: Vec::new(),
            lifting_surfaces: Vec::new(),
        })
        .collect()
}

/// Which component owns each grid, and the names of the stick model's items.
struct Owners<'a> {
    planned: &'a [Planned],
    owner: &'a BTreeMap<i64, usize>,
    names: &'a Names<'a>,
}

/// Every CBAR/CBEAM as a beam of the component owning both its grids (offset ends as nodes
/// with rigid links); the beams as the stations see them and the offset links.
fn place_beams(
    deck: &BulkDeck,
    model: &StructuralModel,
    map: Option<&ComponentMap>,
    own: &Owners,
    components: &mut [Component],
    warnings: &mut Vec<Warning>,
) -> Result<(Vec<Beam>, Vec<Connection>), ImportError> {
    let mut beams = Vec::new();
    let mut offset_links = Vec::new();
    for bar in model.cbar.values() {
        let (a, b) = (own.owner[&bar.ga], own.owner[&bar.gb]);
        if a != b {
            return Err(NastranError::Card {
                at: bar.origin.clone(),
                card: format!("{} {}", bar.card, bar.eid),
                message: format!(
                    "it joins GRID {} of component \"{}\" and GRID {} of \"{}\"; a beam lies in \
                     one component (components meet at RBE2s)",
                    bar.ga, own.planned[a].name, bar.gb, own.planned[b].name
                ),
            }
            .into());
        }
        let extras = map.and_then(|m| m.sections.get(&bar.pid));
        let id = own.names.element(a, bar.eid);
        let ends = bar_ends(bar, model, deck)?;
        let nodes = offset_ends(
            &ends,
            &id,
            [bar.ga, bar.gb],
            own.names,
            a,
            &own.planned[a].name,
            &mut components[a],
            &mut offset_links,
        );
        components[a].elements.push(BeamElement {
            id: id.clone(),
            nodes,
            orientation: orientation(bar, &ends, model, deck)?,
            section: section(bar, model, deck, extras, warnings)?,
        });
        beams.push(Beam {
            component: a,
            id,
            ends: [bar.ga, bar.gb],
        });
    }
    Ok((beams, offset_links))
}

/// Refuses superelement and fluid grids (SEID ≠ 0, CD = −1).
fn structural_grids(model: &StructuralModel) -> Result<(), ImportError> {
    for g in model.grids.values() {
        if g.seid != 0 || g.cd < 0 {
            return Err(NastranError::Card {
                at: g.origin.clone(),
                card: format!("GRID {}", g.id),
                message: "superelements and fluid grids (SEID ≠ 0, CD = −1) are not imported"
                    .into(),
            }
            .into());
        }
    }
    Ok(())
}

/// The end nodes of a beam of component `a`: its grids' nodes, or for an offset end a new node
/// `<node>@<element>` at the offset, rigidly linked to the grid's (`<element>_offset_a`/`_b`).
#[allow(clippy::too_many_arguments)]
fn offset_ends(
    ends: &BarEnds,
    id: &str,
    [ga, gb]: [i64; 2],
    names: &Names,
    a: usize,
    component: &str,
    owner: &mut Component,
    offset_links: &mut Vec<Connection>,
) -> [String; 2] {
    let mut nodes = [names.node(a, ga), names.node(a, gb)];
    for (k, grid_node) in nodes.iter_mut().enumerate() {
        if ends.offsets[k].is_some() {
            let end = format!("{grid_node}@{id}");
            owner.nodes.push(Node {
                id: end.clone(),
                position: ends.end(k),
            });
            offset_links.push(Connection {
                name: format!("{id}_offset_{}", ["a", "b"][k]),
                kind: ConnectionKind::Rigid,
                master: NodeRef {
                    component: component.to_string(),
                    node: grid_node.clone(),
                },
                slave: NodeRef {
                    component: component.to_string(),
                    node: end.clone(),
                },
            });
            *grid_node = end;
        }
    }
    nodes
}

/// The lifting surfaces of every component: as the mapping places them, else on the beams the
/// CAERO1 panels lie along.
fn attach_surfaces(
    cards: &AeroCards,
    model: &StructuralModel,
    map: Option<&ComponentMap>,
    planned: &[Planned],
    beams: &[Beam],
    components: &mut [Component],
    warnings: &mut Vec<Warning>,
) -> Result<(), ImportError> {
    if let Some(m) = map.filter(|m| m.maps_surfaces()) {
        let surfaces = mapped_surfaces(cards, model, m, warnings)?;
        for (c, list) in components.iter_mut().zip(surfaces) {
            c.lifting_surfaces = list;
        }
    } else if cards.panels.is_empty() {
        if let Some(s) = cards.surfaces.first() {
            warnings.push(super::panels::warning(
                s,
                "no CAERO1 panels: control surfaces not imported",
            ));
        }
    } else {
        let carriers: Vec<Carrier> = planned
            .iter()
            .enumerate()
            .map(|(ci, p)| Carrier {
                name: &p.name,
                kind: p.kind,
                beams: beams
                    .iter()
                    .filter(|b| b.component == ci)
                    .map(|b| b.ends)
                    .collect(),
                mapped: p.caero.clone(),
                airfoil: p.airfoil.clone(),
            })
            .collect();
        let empty = BTreeMap::new();
        let controls = map.map_or(&empty, |m| &m.controls);
        let surfaces = lifting_surfaces(cards, model, &carriers, controls, warnings)?;
        for (c, list) in components.iter_mut().zip(surfaces) {
            c.lifting_surfaces = list;
        }
    }
    Ok(())
}

/// Refuses cards the conversion cannot convert; one warning per card name knowingly unused.
fn card_policy(deck: &BulkDeck) -> Result<Vec<Warning>, NastranError> {
    let mut first: BTreeMap<&str, (&super::Card, usize)> = BTreeMap::new();
    for c in &deck.cards {
        first.entry(c.name.as_str()).or_insert((c, 0)).1 += 1;
    }
    let mut warnings = Vec::new();
    for (name, (card, n)) in first {
        if CONVERTED.contains(&name) {
            continue;
        }
        match NOT_IMPORTED.iter().find(|(n, _)| *n == name) {
            Some((_, why)) => warnings.push(Warning {
                at: card.origin.clone(),
                card: name.to_string(),
                message: format!("{n} card(s) not imported: {why}"),
            }),
            None => {
                return Err(card.card_error(format!(
                    "{name} is not converted to the stick model ({n} card(s)); skip it \
                     knowingly with --ignore {name}"
                )));
            }
        }
    }
    Ok(warnings)
}

fn unused_grids(model: &StructuralModel, nodes: &BTreeSet<i64>, warnings: &mut Vec<Warning>) {
    let g0: BTreeSet<i64> = model
        .cbar
        .values()
        .filter_map(|b| match b.orientation {
            super::BarOrientation::Grid(g) => Some(g),
            super::BarOrientation::Vector(_) => None,
        })
        .collect();
    let unused: Vec<&super::Grid> = model
        .grids
        .values()
        .filter(|g| !nodes.contains(&g.id) && !g0.contains(&g.id))
        .collect();
    if let Some(g) = unused.first() {
        warnings.push(Warning {
            at: g.origin.clone(),
            card: format!("GRID {}", g.id),
            message: format!(
                "{} grid(s) used by no CBAR, CBEAM, CONM2, CONM1, RBE2, RBAR or SPC are not \
                 imported",
                unused.len()
            ),
        });
    }
}

fn unused_sets(deck: &BulkDeck, found: &super::monitoring::Stations, warnings: &mut Vec<Warning>) {
    let set1: Vec<&super::Card> = deck
        .cards_named("SET1")
        .filter(|c| !c.int(1).is_ok_and(|s| found.set1_used.contains(&s)))
        .collect();
    if let Some(c) = set1.first() {
        warnings.push(Warning {
            at: c.origin.clone(),
            card: "SET1".into(),
            message: format!(
                "{} SET1 card(s) used by no AECOMP of a MONPNT1 are not imported (spline sets: {SPLINES})",
                set1.len()
            ),
        });
    }
    let aecomp: Vec<&super::Card> = deck
        .cards_named("AECOMP")
        .filter(|c| !c.string(1).is_ok_and(|s| found.aecomp_used.contains(s)))
        .collect();
    if let Some(c) = aecomp.first() {
        warnings.push(Warning {
            at: c.origin.clone(),
            card: "AECOMP".into(),
            message: format!(
                "{} AECOMP card(s) used by no MONPNT1 are not imported",
                aecomp.len()
            ),
        });
    }
}
