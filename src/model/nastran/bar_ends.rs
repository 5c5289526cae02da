//! Where a CBAR or CBEAM runs and how its section is turned: the orientation vector v (OFFT's
//! first letter: G = displacement system of GA, B = basic; or towards G0) and the offsets WA,
//! WB (OFFT's second and third letters G: displacement systems of GA and GB). An offset end is
//! a rigid arm from the grid to the end of the beam (QRG, CBAR remarks on offsets), which the
//! stick model writes as a node at the end rigidly linked to the grid's node.

use super::cards::{BarOrientation, Cbar};
use super::coord::{add, cross, dot, norm, scale, sub};
use super::deck::BulkDeck;
use super::error::NastranError;
use super::members::find_card;
use super::model::StructuralModel;

/// The two ends of a beam in basic: the grids' positions and, for an offset end, the offset in
/// basic axes.
pub(crate) struct BarEnds {
    pub grids: [[f64; 3]; 2],
    pub offsets: [Option<[f64; 3]>; 2],
}

impl BarEnds {
    /// Position of end `k` of the beam itself (grid + offset).
    pub fn end(&self, k: usize) -> [f64; 3] {
        add(self.grids[k], self.offsets[k].unwrap_or_default())
    }
}

fn error(bar: &Cbar, deck: &BulkDeck, position: usize, expected: &str) -> NastranError {
    match find_card(deck, bar.card, bar.eid) {
        Some(c) => c.field_error(position, expected),
        None => NastranError::Card {
            at: bar.origin.clone(),
            card: format!("{} {}", bar.card, bar.eid),
            message: expected.into(),
        },
    }
}

/// The displacement system of `grid` as a frame; basic when unresolved (references are
/// checked when the model is built).
fn displacement_frame(model: &StructuralModel, grid: i64) -> super::Frame {
    let cd = model.grids.get(&grid).map_or(0, |g| g.cd);
    model.frame(cd).unwrap_or(super::Frame::BASIC)
}

/// The ends of `bar`; offsets in the element system (OFFT letter O) are refused.
pub(crate) fn bar_ends(
    bar: &Cbar,
    model: &StructuralModel,
    deck: &BulkDeck,
) -> Result<BarEnds, NastranError> {
    let letters: Vec<char> = bar.offt.chars().collect();
    let mut offsets = [None, None];
    for (k, (w, grid)) in [(bar.wa, bar.ga), (bar.wb, bar.gb)].into_iter().enumerate() {
        if w.iter().all(|c| *c == 0.0) {
            continue;
        }
        if letters.get(1 + k) == Some(&'O') {
            return Err(error(
                bar,
                deck,
                8,
                "offsets in the displacement systems of the grids (OFFT GGG or BGG): offsets \
                 in the element system (O) are not converted",
            ));
        }
        offsets[k] = Some(displacement_frame(model, grid).vector_to_basic(w));
    }
    let at = |g: i64| model.grid_position(g).unwrap_or_default();
    Ok(BarEnds {
        grids: [at(bar.ga), at(bar.gb)],
        offsets,
    })
}

/// The orientation vector of `bar` in basic for the stick model: v as written (X1–X3 in the
/// displacement system of GA, or basic with OFFT B…; or from GA towards G0), turned about the
/// beam axis by the section's principal angle when its written axes are not principal.
pub(crate) fn orientation(
    bar: &Cbar,
    ends: &BarEnds,
    model: &StructuralModel,
    deck: &BulkDeck,
) -> Result<[f64; 3], NastranError> {
    let v = match bar.orientation {
        BarOrientation::Vector(v) if bar.offt.starts_with('B') => v,
        BarOrientation::Vector(v) => displacement_frame(model, bar.ga).vector_to_basic(v),
        BarOrientation::Grid(g0) => sub(model.grid_position(g0).unwrap_or_default(), ends.grids[0]),
    };
    let angle = model.pbar.get(&bar.pid).map_or(0.0, |p| p.principal_angle);
    if angle == 0.0 {
        return Ok(v);
    }
    // e_y: v without its part along the axis; the principal axis 1 is cos θ e_y + sin θ e_z.
    let axis = sub(ends.end(1), ends.end(0));
    let ex = scale(axis, 1.0 / norm(axis));
    let vy = sub(v, scale(ex, dot(v, ex)));
    let length = norm(vy);
    if length.is_nan() || length <= 1e-9 * norm(v) {
        return Err(error(
            bar,
            deck,
            5,
            "an orientation vector not parallel to the beam",
        ));
    }
    let ey = scale(vy, 1.0 / length);
    let ez = cross(ex, ey);
    Ok(add(scale(ey, angle.cos()), scale(ez, angle.sin())))
}
