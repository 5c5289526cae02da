//! RBAR: a rigid bar between two grids (QRG, RBAR). The stick model's rigid link makes one
//! grid follow the other in all six DOFs, which is the RBAR with all six independent DOFs at
//! one end (CNA or CNB = 123456) and all six dependent at the other (CM blank or 123456).

use super::card::Card;
use super::cards::{Components, Rbe2, id, unused_fields};
use super::error::{NastranError, Warning};
use super::field::Field;

const ALL: &str = "123456";

/// Components at `position`, `None` if blank.
fn components(card: &Card, position: usize) -> Result<Option<Components>, NastranError> {
    match card.field(position) {
        Field::Blank | Field::Int(0) => Ok(None),
        _ => Components::from_field(card, position).map(Some),
    }
}

impl Rbe2 {
    /// Reads an RBAR as the one-grid RBE2 it is equal to; other DOF patterns are refused.
    pub fn from_rbar(card: &Card, warnings: &mut Vec<Warning>) -> Result<Self, NastranError> {
        unused_fields(card, &[], 9, warnings);
        let eid = id(card, 1, "an element ID")?;
        let ga = id(card, 2, "a grid ID")?;
        let gb = id(card, 3, "a grid ID")?;
        if ga == gb {
            return Err(card.field_error(3, format!("a grid other than GA = {ga}")));
        }
        let [cna, cnb, cma, cmb] = [
            components(card, 4)?,
            components(card, 5)?,
            components(card, 6)?,
            components(card, 7)?,
        ];
        let all = |c: Option<Components>| c.is_some_and(|c| c.to_string() == ALL);
        let (gn, gm) = match (cna, cnb, cma, cmb) {
            (a, None, None, b) if all(a) && (b.is_none() || all(b)) => (ga, gb),
            (None, b, a, None) if all(b) && (a.is_none() || all(a)) => (gb, ga),
            _ => {
                let show = |c: Option<Components>| c.map_or("blank".into(), |c| c.to_string());
                return Err(card.card_error(format!(
                    "CNA = {}, CNB = {}, CMA = {}, CMB = {}: only an RBAR with all six \
                     independent DOFs at one grid (CNA or CNB = 123456) and all six dependent at \
                     the other (its CM blank or 123456) is a rigid link of the stick model",
                    show(cna),
                    show(cnb),
                    show(cma),
                    show(cmb)
                )));
            }
        };
        Ok(Rbe2 {
            card: "RBAR",
            eid,
            gn,
            cm: Components::ALL,
            gm: vec![gm],
            alpha: card.real_or(8, 0.0)?,
            tref: card.real_or(9, 0.0)?,
            origin: card.origin.clone(),
        })
    }
}
