//! Total mass, centre of gravity and inertia of the CONM2 cards of a deck, in the basic system.
//! CONM2 conventions (CID −1 / 0 / other, offsets, inertia signs) as in the MSC Nastran QRG.

use super::cards::Conm2;
use super::coord::{add, dot, scale, sub};
use super::deck::BulkDeck;
use super::error::NastranError;
use super::model::StructuralModel;

/// Mass properties of a set of lumped masses, in basic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Number of CONM2 cards summed.
    pub count: usize,
    pub mass: f64,
    /// Centre of gravity; `None` when the total mass is zero.
    pub cg: Option<[f64; 3]>,
    /// Inertia tensor about the CG in basic axes (`[0][2]` is −∫xz dm).
    pub inertia: [[f64; 3]; 3],
}

/// One CONM2 placed in basic: its CG and its inertia tensor about that CG, in basic axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedMass {
    pub mass: f64,
    pub cg: [f64; 3],
    pub inertia: [[f64; 3]; 3],
}

impl StructuralModel {
    /// Places one CONM2 in basic: with CID −1 the offset is the basic position and the inertia
    /// is in basic; otherwise the offset and inertia are in system CID, from the grid.
    pub fn place_conm2(&self, m: &Conm2) -> Result<PlacedMass, NastranError> {
        let error = |message: String| NastranError::Card {
            at: m.origin.clone(),
            card: format!("{} {}", m.card, m.eid),
            message,
        };
        if m.cid == -1 {
            return Ok(PlacedMass {
                mass: m.mass,
                cg: m.offset,
                inertia: m.inertia_tensor(),
            });
        }
        let grid = self
            .grid_position(m.g)
            .ok_or_else(|| error(format!("G {}: no GRID with a resolved position", m.g)))?;
        let frame = self
            .frame(m.cid)
            .ok_or_else(|| error(format!("CID {}: no rectangular system with this ID", m.cid)))?;
        Ok(PlacedMass {
            mass: m.mass,
            cg: add(grid, frame.vector_to_basic(m.offset)),
            inertia: frame.tensor_to_basic(m.inertia_tensor()),
        })
    }

    /// Mass properties of every CONM2 of the model.
    pub fn conm2_mass(&self) -> Result<MassProperties, NastranError> {
        self.conm2_mass_where(|_| true)
    }

    /// Mass properties of the CONM2 cards for which `keep` is true.
    pub fn conm2_mass_where(
        &self,
        keep: impl Fn(&Conm2) -> bool,
    ) -> Result<MassProperties, NastranError> {
        let placed: Vec<PlacedMass> = self
            .conm2
            .values()
            .filter(|m| keep(m))
            .map(|m| self.place_conm2(m))
            .collect::<Result<_, _>>()?;
        let mass: f64 = placed.iter().map(|p| p.mass).sum();
        let moment = placed
            .iter()
            .fold([0.0; 3], |acc, p| add(acc, scale(p.cg, p.mass)));
        let cg = (mass != 0.0).then(|| scale(moment, 1.0 / mass));
        let centre = cg.unwrap_or([0.0; 3]);
        let mut inertia = [[0.0; 3]; 3];
        for p in &placed {
            let d = sub(p.cg, centre);
            let d2 = dot(d, d);
            for i in 0..3 {
                for j in 0..3 {
                    let delta = if i == j { d2 } else { 0.0 };
                    inertia[i][j] += p.inertia[i][j] + p.mass * (delta - d[i] * d[j]);
                }
            }
        }
        Ok(MassProperties {
            count: placed.len(),
            mass,
            cg,
            inertia,
        })
    }
}

/// Mass properties of all CONM2 cards of `deck` (typing and checking the deck first).
pub fn conm2_mass(deck: &BulkDeck) -> Result<MassProperties, NastranError> {
    StructuralModel::from_deck(deck)?.conm2_mass()
}
