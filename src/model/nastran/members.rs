//! CBAR/PBAR/MAT1 → beam elements, CONM2 → lumped masses, RBE2 → rigid connections and
//! SPC/SPC1/GRID PS → clamped nodes. Conventions of the MSC Nastran QRG for each entry.

use std::collections::{BTreeMap, BTreeSet};

use nalgebra::Matrix3;

use super::aero_cards::id_list;
use super::card::Card;
use super::cards::{Cbar, Components, Conm2};
use super::coord::sub;
use super::deck::BulkDeck;
use super::error::{NastranError, Warning};
use super::mapping::SectionExtras;
use super::model::StructuralModel;
use crate::model::{LumpedMass, Section};

/// Relative size of a negative principal moment that is taken as rounding of the printed values
/// and repaired.
const INERTIA_ROUNDING: f64 = 1e-6;
/// Defect the stick model's validation accepts (relative).
const INERTIA_EXACT: f64 = 1e-10;

type Tensor = [[f64; 3]; 3];

/// The card `name` whose field 1 is `id`, for errors that point at one field.
pub(crate) fn find_card<'a>(deck: &'a BulkDeck, name: &'a str, id: i64) -> Option<&'a Card> {
    deck.cards_named(name).find(|c| c.int(1).ok() == Some(id))
}

fn card_error(at: &super::SourceLine, card: String, message: String) -> NastranError {
    NastranError::Card {
        at: at.clone(),
        card,
        message,
    }
}

/// The stick-model section of a CBAR or CBEAM: EA, GJ, EI1 (plane 1: element x–y, y towards
/// v, as in the stick model), EI2, shear K·G·A if given, structural mass ρA, NSM and NSI (QRG,
/// PBAR, PBARL, PBEAM), with the mapping's CG offset, torsional inertia and box for its PID.
pub(crate) fn section(
    bar: &Cbar,
    model: &StructuralModel,
    deck: &BulkDeck,
    extras: Option<&SectionExtras>,
    warnings: &mut Vec<Warning>,
) -> Result<Section, NastranError> {
    let bar_card = find_card(deck, bar.card, bar.eid);
    let refuse = |position: usize, expected: &str| match bar_card {
        Some(c) => c.field_error(position, expected),
        None => card_error(
            &bar.origin,
            format!("{} {}", bar.card, bar.eid),
            expected.into(),
        ),
    };
    if bar.pa != 0 || bar.pb != 0 {
        let position = if bar.pa != 0 { 9 } else { 10 };
        return Err(refuse(
            position,
            "no pin flags (PA, PB blank): the stick model's beams are continuous at their nodes",
        ));
    }
    let label = |name: &str, id: i64| format!("{name} {id}");
    let Some(p) = model.pbar.get(&bar.pid) else {
        return Err(refuse(2, "the ID of a PBAR"));
    };
    let Some(m) = model.mat1.get(&p.mid) else {
        return Err(card_error(
            &p.origin,
            label(p.card, p.pid),
            format!("MID {}: no MAT1", p.mid),
        ));
    };
    let (e, g, _) = m.elastic();
    let pbar_card = find_card(deck, p.card, p.pid);
    let pbar_error = |position: usize, expected: &str| match pbar_card {
        Some(c) => c.field_error(position, expected),
        None => card_error(&p.origin, label(p.card, p.pid), expected.into()),
    };
    // Field positions of A, I1, I2, J on the card (a PBARL's come from its DIMs).
    let positions = match p.card {
        "PBEAM" => [3, 4, 5, 7],
        "PBARL" => [9; 4],
        _ => [3, 4, 5, 6],
    };
    for (position, value, what) in [
        (positions[0], p.a, "area A"),
        (positions[1], p.i1, "I1"),
        (positions[2], p.i2, "I2"),
        (positions[3], p.j, "torsion constant J"),
    ] {
        if value.is_nan() || value <= 0.0 {
            return Err(pbar_error(
                position,
                &format!("a positive {what} (the stick model's stiffnesses are positive)"),
            ));
        }
    }
    if p.i12 != 0.0 {
        return Err(pbar_error(
            19,
            "I12 = 0 (the stick model's section axes are principal axes)",
        ));
    }
    if !(e > 0.0 && g > 0.0) {
        return Err(card_error(
            &m.origin,
            label("MAT1", m.mid),
            format!("E = {e:e} and G = {g:e} must both be positive for EA, EI and GJ"),
        ));
    }
    if m.ge != 0.0 && !warnings.iter().any(|w| w.card == label("MAT1", m.mid)) {
        warnings.push(Warning {
            at: m.origin.clone(),
            card: label("MAT1", m.mid),
            message: format!("structural damping GE = {} is not imported", m.ge),
        });
    }
    let shear = |k: Option<f64>| k.filter(|k| *k > 0.0).map(|k| k * g * p.a);
    let extras = extras.cloned().unwrap_or_default();
    Ok(Section {
        ga1: shear(p.k1),
        ga2: shear(p.k2),
        structural_mass: m.rho * p.a,
        nonstructural_mass: p.nsm,
        cg_offset: extras.cg_offset,
        torsional_inertia: extras.torsional_inertia + p.nsi,
        thin_walled_box: extras.thin_walled_box,
        ..Section::stiffness(e * p.a, g * p.j, e * p.i1, e * p.i2)
    })
}

/// A CONM2 as a lumped mass at its grid, offset and inertia in basic (`place_conm2`), and the
/// inertia added to complete its tensor (see [`physical`]); `None` for a CONM2 without mass
/// and inertia (with a warning).
pub(crate) fn lumped_mass(
    m: &Conm2,
    model: &StructuralModel,
    warnings: &mut Vec<Warning>,
) -> Result<Option<LumpedMass>, NastranError> {
    let placed = model.place_conm2(m)?;
    let label = format!("{} {}", m.card, m.eid);
    let empty = placed.inertia.iter().flatten().all(|x| *x == 0.0);
    if placed.mass == 0.0 && empty {
        warnings.push(Warning {
            at: m.origin.clone(),
            card: label,
            message: "no mass and no inertia: not imported".into(),
        });
        return Ok(None);
    }
    if placed.mass.is_nan() || placed.mass <= 0.0 {
        let message = format!("M = {}: the stick model's masses are positive", placed.mass);
        return Err(card_error(&m.origin, label, message));
    }
    let inertia = match physical(placed.inertia) {
        Ok(Fix::Exact) => placed.inertia,
        Ok(Fix::Rounding(fixed, defect)) => {
            warnings.push(Warning {
                at: m.origin.clone(),
                card: label,
                message: format!(
                    "inertia tensor off physical by {defect:.2e} kg·m² (rounding of the printed \
                     values); nearest physical tensor imported"
                ),
            });
            fixed
        }
        Err(negative) => {
            let message = format!(
                "its inertia tensor has a negative principal moment ({negative:.3e} kg·m²)"
            );
            return Err(card_error(&m.origin, label, message));
        }
    };
    // The offset as written (in basic axes), not CG − grid, which would lose digits to
    // cancellation; with CID −1 the card gives the CG itself.
    let offset = match model.frame(m.cid) {
        Some(frame) if m.cid != -1 => frame.vector_to_basic(m.offset),
        _ => sub(placed.cg, model.grid_position(m.g).unwrap_or_default()),
    };
    let lumped = LumpedMass {
        id: m.eid.to_string(),
        node: m.g.to_string(),
        mass: placed.mass,
        offset,
        inertia,
    };
    Ok(Some(lumped))
}

/// How an inertia tensor was made physical.
enum Fix {
    Exact,
    /// Rounding of the printed values repaired; the defect [kg·m²].
    Rounding(Tensor, f64),
}

/// A tensor the stick model accepts (positive semi-definite; a single-axis CONM2 inertia such
/// as I22 only is kept as given, a lumped idealisation), or `Err` for a negative principal
/// moment beyond rounding.
fn physical(j: Tensor) -> Result<Fix, f64> {
    let m = Matrix3::from_fn(|r, c| 0.5 * (j[r][c] + j[c][r]));
    let eig = m.symmetric_eigen();
    let mut l = eig.eigenvalues;
    let scale = l.amax();
    let negative = (-l.min()).max(0.0);
    if negative > INERTIA_ROUNDING * scale {
        return Err(-negative);
    }
    if negative <= INERTIA_EXACT * scale {
        return Ok(Fix::Exact);
    }
    l.apply(|x| *x = x.max(0.0));
    let r = eig.eigenvectors * Matrix3::from_diagonal(&l) * eig.eigenvectors.transpose();
    let fixed = std::array::from_fn(|a| std::array::from_fn(|b| 0.5 * (r[(a, b)] + r[(b, a)])));
    Ok(Fix::Rounding(fixed, negative))
}

/// Grids clamped in all six DOFs by SPC, SPC1 (one set) or GRID PS; anything else is refused.
pub(crate) fn clamped(
    deck: &BulkDeck,
    model: &StructuralModel,
) -> Result<BTreeSet<i64>, NastranError> {
    let mut out = BTreeSet::new();
    let mut sid: Option<(i64, super::SourceLine)> = None;
    let all = |card: &Card, position: usize| -> Result<(), NastranError> {
        let c = Components::from_field(card, position)?;
        if c.to_string() == "123456" {
            Ok(())
        } else {
            Err(card.field_error(
                position,
                "123456 (the stick model clamps all six DOFs of a node or none)",
            ))
        }
    };
    for card in deck
        .cards
        .iter()
        .filter(|c| c.name == "SPC" || c.name == "SPC1")
    {
        let set = super::cards::id(card, 1, "a set ID")?;
        match &sid {
            Some((first, at)) if *first != set => {
                return Err(card.card_error(format!(
                    "a second constraint set (SID {set}; SID {first} at {at}): the case control \
                     that selects one is not read"
                )));
            }
            _ => sid = Some((set, card.origin.clone())),
        }
        if card.name == "SPC" {
            for first in [2, 5] {
                if card.field(first).is_blank() {
                    continue;
                }
                out.insert(super::cards::id(card, first, "a grid ID")?);
                all(card, first + 1)?;
                if card.real_or(first + 2, 0.0)? != 0.0 {
                    return Err(card
                        .field_error(first + 2, "0.0 (enforced displacements are not imported)"));
                }
            }
        } else {
            all(card, 2)?;
            for item in id_list(card, 3)? {
                out.extend(model.grids.keys().filter(|g| item.contains(**g)));
            }
        }
    }
    for g in model.grids.values() {
        if let Some(ps) = g.ps {
            if ps.to_string() != "123456" {
                return Err(card_error(
                    &g.origin,
                    format!("GRID {}", g.id),
                    format!("PS = {ps}: permanent constraints must be 123456 or blank"),
                ));
            }
            out.insert(g.id);
        }
    }
    Ok(out)
}

/// The dependent grids of every RBE2 (and RBAR) with the element that makes them dependent;
/// a grid dependent twice or CM other than 123456 is refused.
pub(crate) fn rigid_links(
    deck: &BulkDeck,
    model: &StructuralModel,
) -> Result<Vec<(i64, i64, i64)>, NastranError> {
    let mut dependent: BTreeMap<i64, i64> = BTreeMap::new();
    let mut out = Vec::new();
    for r in model.rbe2.values() {
        if r.cm.to_string() != "123456" {
            let expected = "CM = 123456 (the stick model's connections are rigid in all six DOFs)";
            return Err(match find_card(deck, r.card, r.eid) {
                Some(c) => c.field_error(3, expected),
                None => card_error(&r.origin, format!("{} {}", r.card, r.eid), expected.into()),
            });
        }
        for &gm in &r.gm {
            if let Some(first) = dependent.insert(gm, r.eid) {
                let first = &model.rbe2[&first];
                return Err(card_error(
                    &r.origin,
                    format!("{} {}", r.card, r.eid),
                    format!(
                        "GRID {gm} is already dependent in {} {}",
                        first.card, first.eid
                    ),
                ));
            }
            out.push((r.eid, r.gn, gm));
        }
    }
    Ok(out)
}
