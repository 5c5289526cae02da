//! Consistent unit systems accepted at the boundary; everything inside is SI.
//!
//! A consistent system fixes length, force and time; mass is derived (force·s²/length), so
//! `in-lbf-s` masses are in lbf·s²/in (snails), as in a Nastran deck in inches.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Unit system of a stick-model document.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
pub enum UnitSystem {
    /// m, N, kg, s.
    #[default]
    #[serde(rename = "si")]
    Si,
    /// in, lbf, lbf·s²/in, s.
    #[serde(rename = "in-lbf-s")]
    InLbfS,
    /// ft, lbf, slug, s.
    #[serde(rename = "ft-lbf-s")]
    FtLbfS,
    /// mm, N, tonne, s.
    #[serde(rename = "mm-N-s")]
    MmNS,
}

/// Scale factors from a unit system to SI for the base quantities.
#[derive(Debug, Clone, Copy)]
pub(super) struct Scales {
    pub(super) length: f64,
    pub(super) force: f64,
}

impl UnitSystem {
    pub(super) fn scales(self) -> Scales {
        const INCH: f64 = 0.0254;
        const LBF: f64 = 4.448_221_615_260_5;
        match self {
            UnitSystem::Si => Scales {
                length: 1.0,
                force: 1.0,
            },
            UnitSystem::InLbfS => Scales {
                length: INCH,
                force: LBF,
            },
            UnitSystem::FtLbfS => Scales {
                length: 12.0 * INCH,
                force: LBF,
            },
            UnitSystem::MmNS => Scales {
                length: 1e-3,
                force: 1.0,
            },
        }
    }
}
