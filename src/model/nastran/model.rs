//! The typed structural model of a deck: GRID, CORD1R/CORD2R, CONM2 (and CONM1), CBAR (and
//! CBEAM), PBAR (and PBARL, PBEAM), MAT1, RBE2 (and RBAR) by ID, with IDs checked for
//! uniqueness and references checked to exist (QRG ID rules).

use std::collections::BTreeMap;

use super::card::Card;
use super::cards::{BarOrientation, Cbar, Conm2, Grid, Mat1, Pbar, Rbe2};
use super::coord::{CoordDef, Cord1r, Cord2r, Frame, resolve};
use super::deck::BulkDeck;
use super::error::{NastranError, SourceLine, Warning};

/// Coordinate system entries this layer recognises but does not support.
const OTHER_SYSTEMS: [&str; 5] = ["CORD1C", "CORD1S", "CORD2C", "CORD2S", "CORD3G"];

/// The structural cards of a deck, typed and cross-checked; coordinate systems resolved to basic.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StructuralModel {
    /// GRID by ID.
    pub grids: BTreeMap<i64, Grid>,
    /// CORD2R and CORD1R by CID (one ID space for all coordinate systems).
    pub coords: BTreeMap<i64, CoordDef>,
    /// CONM2 and CONM1 (as its rigid body) by EID (all elements share one ID space).
    pub conm2: BTreeMap<i64, Conm2>,
    /// CBAR and CBEAM by EID.
    pub cbar: BTreeMap<i64, Cbar>,
    /// PBAR, PBARL and PBEAM (as the PBAR each stands for) by PID (one ID space).
    pub pbar: BTreeMap<i64, Pbar>,
    /// MAT1 by MID.
    pub mat1: BTreeMap<i64, Mat1>,
    /// RBE2 and RBAR (as its one-grid RBE2) by EID.
    pub rbe2: BTreeMap<i64, Rbe2>,
    /// How many cards of each other name the deck holds (not read by this layer).
    pub untyped: BTreeMap<String, usize>,
    /// Oddities accepted on the way (e.g. values in fields an entry does not define).
    pub warnings: Vec<Warning>,
    frames: BTreeMap<i64, Frame>,
}

fn card_error(at: &SourceLine, card: String, message: String) -> NastranError {
    NastranError::Card {
        at: at.clone(),
        card,
        message,
    }
}

/// Inserts `value` under `id` unless the ID is taken in `ids` (one ID space per card family).
fn insert_unique<T>(
    map: &mut BTreeMap<i64, T>,
    ids: &mut BTreeMap<i64, (String, SourceLine)>,
    id: i64,
    value: T,
    card: &Card,
) -> Result<(), NastranError> {
    if let Some((name, first)) = ids.get(&id) {
        return Err(card.card_error(format!("ID {id} is already used by {name} at {first}")));
    }
    ids.insert(id, (card.name.clone(), card.origin.clone()));
    map.insert(id, value);
    Ok(())
}

impl StructuralModel {
    /// Types the supported cards of `deck`, checks IDs and references, resolves the systems.
    pub fn from_deck(deck: &BulkDeck) -> Result<Self, NastranError> {
        let mut m = StructuralModel::default();
        let w = &mut m.warnings;
        let mut grid_ids = BTreeMap::new();
        let mut coord_ids = BTreeMap::new();
        let mut element_ids = BTreeMap::new();
        let mut pbar_ids = BTreeMap::new();
        let mut mat1_ids = BTreeMap::new();
        let mut other_systems = BTreeMap::new();
        for card in &deck.cards {
            match card.name.as_str() {
                "GRID" => {
                    let g = Grid::from_card(card, w)?;
                    insert_unique(&mut m.grids, &mut grid_ids, g.id, g, card)?;
                }
                "CORD2R" => {
                    let c = Cord2r::from_card(card, w)?;
                    let cid = c.cid;
                    insert_unique(
                        &mut m.coords,
                        &mut coord_ids,
                        cid,
                        CoordDef::Cord2r(c),
                        card,
                    )?;
                }
                "CORD1R" => {
                    for c in Cord1r::from_card(card, w)? {
                        let cid = c.cid;
                        insert_unique(
                            &mut m.coords,
                            &mut coord_ids,
                            cid,
                            CoordDef::Cord1r(c),
                            card,
                        )?;
                    }
                }
                "CONM2" | "CONM1" => {
                    let e = if card.name == "CONM2" {
                        Conm2::from_card(card, w)?
                    } else {
                        Conm2::from_conm1(card, w)?
                    };
                    insert_unique(&mut m.conm2, &mut element_ids, e.eid, e, card)?;
                }
                "CBAR" | "CBEAM" => {
                    let e = if card.name == "CBAR" {
                        Cbar::from_card(card, w)?
                    } else {
                        Cbar::from_cbeam(card, w)?
                    };
                    insert_unique(&mut m.cbar, &mut element_ids, e.eid, e, card)?;
                }
                "RBE2" | "RBAR" => {
                    let e = if card.name == "RBE2" {
                        Rbe2::from_card(card, w)?
                    } else {
                        Rbe2::from_rbar(card, w)?
                    };
                    insert_unique(&mut m.rbe2, &mut element_ids, e.eid, e, card)?;
                }
                "PBAR" | "PBARL" | "PBEAM" => {
                    let p = match card.name.as_str() {
                        "PBAR" => Pbar::from_card(card, w)?,
                        "PBARL" => Pbar::from_pbarl(card, w)?,
                        _ => Pbar::from_pbeam(card, w)?,
                    };
                    insert_unique(&mut m.pbar, &mut pbar_ids, p.pid, p, card)?;
                }
                "MAT1" => {
                    let p = Mat1::from_card(card, w)?;
                    insert_unique(&mut m.mat1, &mut mat1_ids, p.mid, p, card)?;
                }
                name => {
                    if OTHER_SYSTEMS.contains(&name) {
                        let second = if name.starts_with("CORD1") {
                            Some(5)
                        } else {
                            None
                        };
                        for position in std::iter::once(1).chain(second) {
                            if let Ok(cid) = card.int(position) {
                                let kind = name.to_string();
                                insert_unique(&mut other_systems, &mut coord_ids, cid, kind, card)?;
                            }
                        }
                    }
                    *m.untyped.entry(name.to_string()).or_insert(0) += 1;
                }
            }
        }
        m.frames = resolve(&m.coords, &m.grids, &other_systems)?;
        m.check_references(&other_systems)?;
        Ok(m)
    }

    /// The resolved system `cid` (0 = basic).
    pub fn frame(&self, cid: i64) -> Option<Frame> {
        if cid == 0 {
            Some(Frame::BASIC)
        } else {
            self.frames.get(&cid).copied()
        }
    }

    /// The location of grid `id` in basic.
    pub fn grid_position(&self, id: i64) -> Option<[f64; 3]> {
        let g = self.grids.get(&id)?;
        Some(self.frame(g.cp)?.point_to_basic(g.x))
    }

    fn check_references(&self, other: &BTreeMap<i64, String>) -> Result<(), NastranError> {
        let system = |at: &SourceLine, card: String, what: &str, cid: i64| {
            if cid <= 0 || self.frames.contains_key(&cid) {
                return Ok(());
            }
            let message = match other.get(&cid) {
                Some(kind) => format!(
                    "{what} {cid} is a {kind}; only rectangular systems (CORD1R, CORD2R) are supported"
                ),
                None => format!("{what} {cid}: no coordinate system with this ID"),
            };
            Err(card_error(at, card, message))
        };
        let grid = |at: &SourceLine, card: String, what: &str, id: i64| {
            if self.grids.contains_key(&id) {
                Ok(())
            } else {
                Err(card_error(
                    at,
                    card,
                    format!("{what} {id}: no GRID with this ID"),
                ))
            }
        };
        for g in self.grids.values() {
            system(&g.origin, format!("GRID {}", g.id), "CP", g.cp)?;
            system(&g.origin, format!("GRID {}", g.id), "CD", g.cd)?;
        }
        for e in self.conm2.values() {
            let label = || format!("{} {}", e.card, e.eid);
            grid(&e.origin, label(), "G", e.g)?;
            system(&e.origin, label(), "CID", e.cid)?;
        }
        for e in self.cbar.values() {
            let label = || format!("{} {}", e.card, e.eid);
            grid(&e.origin, label(), "GA", e.ga)?;
            grid(&e.origin, label(), "GB", e.gb)?;
            if let BarOrientation::Grid(g0) = e.orientation {
                grid(&e.origin, label(), "G0", g0)?;
            }
            // A CBAR takes a PBAR or PBARL, a CBEAM a PBEAM (QRG, CBAR and CBEAM field PID).
            let kinds: &[&str] = if e.card == "CBEAM" {
                &["PBEAM"]
            } else {
                &["PBAR", "PBARL"]
            };
            match self.pbar.get(&e.pid) {
                Some(p) if kinds.contains(&p.card) => {}
                found => {
                    let m = format!(
                        "PID {}: no {} with this ID{}",
                        e.pid,
                        kinds.join(" or "),
                        found.map_or(String::new(), |p| format!(" (it is a {})", p.card))
                    );
                    return Err(card_error(&e.origin, label(), m));
                }
            }
        }
        for p in self.pbar.values() {
            if !self.mat1.contains_key(&p.mid) {
                let m = format!("MID {}: no MAT1 with this ID", p.mid);
                return Err(card_error(&p.origin, format!("{} {}", p.card, p.pid), m));
            }
        }
        for e in self.rbe2.values() {
            let label = || format!("{} {}", e.card, e.eid);
            grid(&e.origin, label(), "GN", e.gn)?;
            for g in &e.gm {
                grid(&e.origin, label(), "GM", *g)?;
            }
        }
        Ok(())
    }
}
