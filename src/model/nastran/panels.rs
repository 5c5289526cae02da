//! A CAERO1 panel on its component, as the surface builders see it: the component carrying it
//! ([`Carrier`]), its span axis, the panel placed along that axis, and the AESURF control
//! surfaces with their boxes and hinge lines.

use super::aero_cards::{Aesurf, Panel};
use super::components::IdItem;
use super::coord::{add, dot, scale, sub};
use super::error::Warning;
use crate::model::{Airfoil, ComponentKind};

type P3 = [f64; 3];

/// What the surface builder needs of one component.
pub(crate) struct Carrier<'a> {
    pub name: &'a str,
    pub kind: ComponentKind,
    /// CBAR end grids of the component.
    pub beams: Vec<[i64; 2]>,
    /// CAERO1 IDs the mapping document assigns to it, with their JSON paths.
    pub mapped: Vec<(String, IdItem)>,
    pub airfoil: Option<Airfoil>,
}

/// A component's span axis: root point and unit direction (perpendicular to x).
pub(crate) struct Span {
    pub root: P3,
    pub axis: P3,
}

impl Span {
    pub fn eta(&self, p: P3) -> f64 {
        dot(sub(p, self.root), self.axis)
    }
}

/// A panel seen from its component: span coordinates of P1 and P4.
pub(crate) struct Placed<'a> {
    pub panel: &'a Panel,
    pub eta1: f64,
    pub eta4: f64,
}

impl Placed<'_> {
    pub fn range(&self) -> (f64, f64) {
        (self.eta1.min(self.eta4), self.eta1.max(self.eta4))
    }
    fn t(&self, eta: f64) -> f64 {
        ((eta - self.eta1) / (self.eta4 - self.eta1)).clamp(0.0, 1.0)
    }
    /// Leading edge and chord at span coordinate `eta`.
    pub fn at(&self, eta: f64) -> (P3, f64) {
        let t = self.t(eta);
        let p = self.panel;
        (
            add(p.p1, scale(sub(p.p4, p.p1), t)),
            p.x12 + t * (p.x43 - p.x12),
        )
    }
    pub fn eta_of_fraction(&self, f: f64) -> f64 {
        self.eta1 + f * (self.eta4 - self.eta1)
    }
    /// The panel's span direction P4 − P1 projected on the y–z plane.
    pub fn lateral(&self) -> P3 {
        let p = self.panel;
        [0.0, p.p4[1] - p.p1[1], p.p4[2] - p.p1[2]]
    }
    /// Span fraction (0 at P1, 1 at P4) of point `x` projected on the panel's span direction.
    pub fn local(&self, x: P3) -> f64 {
        let s = self.lateral();
        dot(sub(x, self.panel.p1), s) / dot(s, s)
    }
}

/// One AESURF on one component: variable, hinge line (a point and the unit y axis of CID1)
/// and its boxes.
pub(crate) struct Control<'a> {
    pub surface: &'a Aesurf,
    pub variable: String,
    pub hinge: (P3, P3),
    pub boxes: Vec<ControlBox>,
}

/// A box of a control surface: its panel (index into the component's panels), its span range
/// in η and its chord range as fractions of the panel's chord.
pub(crate) struct ControlBox {
    pub panel: usize,
    pub span: (f64, f64),
    pub chord: (f64, f64),
}

pub(crate) fn warning(s: &Aesurf, message: &str) -> Warning {
    Warning {
        at: s.origin.clone(),
        card: format!("AESURF {}", s.label),
        message: message.into(),
    }
}
