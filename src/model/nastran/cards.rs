//! Typed entries of the structural card set the DC-3 uses: GRID, CONM2, CBAR, PBAR, MAT1, RBE2.
//! Fields, defaults and rules as in the MSC Nastran Quick Reference Guide for each entry.

use std::fmt;

use super::card::Card;
use super::error::{NastranError, SourceLine, Warning, printable};
use super::field::Field;

/// An integer > 0 (an ID) at `position`.
pub(crate) fn id(card: &Card, position: usize, what: &str) -> Result<i64, NastranError> {
    match card.field(position) {
        Field::Int(i) if *i > 0 => Ok(*i),
        _ => Err(card.field_error(position, format!("{what} (an integer > 0)"))),
    }
}

/// An integer ≥ `min` at `position`, `default` if blank.
pub(crate) fn int_at_least(
    card: &Card,
    position: usize,
    default: i64,
    min: i64,
    what: &str,
) -> Result<i64, NastranError> {
    match card.field(position) {
        Field::Blank => Ok(default),
        Field::Int(i) if *i >= min => Ok(*i),
        _ => Err(card.field_error(position, format!("{what} (an integer ≥ {min}, or blank)"))),
    }
}

/// Three reals at `position`…`position + 2`, blanks read as 0.
pub(crate) fn vector_or_zero(card: &Card, position: usize) -> Result<[f64; 3], NastranError> {
    Ok([
        card.real_or(position, 0.0)?,
        card.real_or(position + 1, 0.0)?,
        card.real_or(position + 2, 0.0)?,
    ])
}

/// A warning for every non-blank field at the `unused` positions and past `last`.
pub(crate) fn unused_fields(
    card: &Card,
    unused: &[usize],
    last: usize,
    warnings: &mut Vec<Warning>,
) {
    for (position, field) in card.fields().iter().enumerate() {
        if field.is_blank() || (position <= last && !unused.contains(&position)) {
            continue;
        }
        let (line, raw) = card
            .span(position)
            .map_or((card.origin.line, String::new()), |s| {
                (s.line, printable(&s.raw))
            });
        warnings.push(Warning {
            at: SourceLine::new(card.origin.file.clone(), line),
            card: card.label(),
            message: format!(
                "field {position} ('{raw}') is not defined for {}; ignored",
                card.name
            ),
        });
    }
}

/// A set of degrees of freedom written as digits 1–6, e.g. `123456`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Components(u8);

impl Components {
    /// All six DOFs, `123456`.
    pub const ALL: Components = Components(0b11_1111);

    /// The components at `position`: distinct digits 1–6, at least one.
    pub fn from_field(card: &Card, position: usize) -> Result<Self, NastranError> {
        let expected = "component numbers (distinct digits 1-6)";
        let Field::Int(i) = card.field(position) else {
            return Err(card.field_error(position, expected));
        };
        let text = i.to_string();
        let mut mask = 0u8;
        for c in text.chars() {
            let bit = match c.to_digit(10) {
                Some(d @ 1..=6) => 1u8 << (d - 1),
                _ => return Err(card.field_error(position, expected)),
            };
            if mask & bit != 0 {
                return Err(card.field_error(position, expected));
            }
            mask |= bit;
        }
        Ok(Components(mask))
    }

    /// True if DOF `dof` (1–6) is in the set.
    pub fn contains(self, dof: u8) -> bool {
        (1..=6).contains(&dof) && self.0 & (1 << (dof - 1)) != 0
    }
}

impl fmt::Display for Components {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for d in 1..=6u8 {
            if self.contains(d) {
                write!(f, "{d}")?;
            }
        }
        Ok(())
    }
}

/// GRID: a grid point at `x` in system `cp`, displacements in system `cd` (QRG, GRID).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub id: i64,
    /// Coordinate system of `x` (0 = basic).
    pub cp: i64,
    /// Location in system `cp`.
    pub x: [f64; 3],
    /// Coordinate system of displacements and constraints (0 = basic, −1 = fluid point).
    pub cd: i64,
    /// Permanent single-point constraints.
    pub ps: Option<Components>,
    /// Superelement ID (0 = residual).
    pub seid: i64,
    pub origin: SourceLine,
}

impl Grid {
    /// Reads a GRID card.
    pub fn from_card(card: &Card, warnings: &mut Vec<Warning>) -> Result<Self, NastranError> {
        unused_fields(card, &[], 8, warnings);
        Ok(Grid {
            id: id(card, 1, "a grid ID")?,
            cp: int_at_least(card, 2, 0, 0, "a coordinate system ID")?,
            x: vector_or_zero(card, 3)?,
            cd: int_at_least(card, 6, 0, -1, "a coordinate system ID")?,
            ps: match card.field(7) {
                Field::Blank => None,
                _ => Some(Components::from_field(card, 7)?),
            },
            seid: int_at_least(card, 8, 0, 0, "a superelement ID")?,
            origin: card.origin.clone(),
        })
    }
}

/// CONM2: a rigid mass at grid `g` (QRG, CONM2). `cid` = −1 makes `offset` the absolute basic
/// position of the mass; otherwise it is the offset from the grid in system `cid`.
#[derive(Debug, Clone, PartialEq)]
pub struct Conm2 {
    /// The entry it was read from: `CONM2`, or `CONM1` reduced to this rigid-body form.
    pub card: &'static str,
    pub eid: i64,
    pub g: i64,
    pub cid: i64,
    pub mass: f64,
    /// X1–X3: offset of the CG from the grid in `cid`, or its basic coordinates if `cid` = −1.
    pub offset: [f64; 3],
    /// I11, I21, I22, I31, I32, I33 about the mass's CG in system `cid` (basic if `cid` = −1);
    /// the tensor is `[[I11, −I21, −I31], [−I21, I22, −I32], [−I31, −I32, I33]]`.
    pub inertia: [f64; 6],
    pub origin: SourceLine,
}

impl Conm2 {
    /// Reads a CONM2 card; a value in the undefined field 8 or past I33 is a warning.
    pub fn from_card(card: &Card, warnings: &mut Vec<Warning>) -> Result<Self, NastranError> {
        unused_fields(card, &[8], 14, warnings);
        let mut inertia = [0.0; 6];
        for (k, value) in inertia.iter_mut().enumerate() {
            *value = card.real_or(9 + k, 0.0)?;
        }
        Ok(Conm2 {
            card: "CONM2",
            eid: id(card, 1, "an element ID")?,
            g: id(card, 2, "a grid ID")?,
            cid: int_at_least(card, 3, 0, -1, "a coordinate system ID")?,
            mass: card.real(4)?,
            offset: vector_or_zero(card, 5)?,
            inertia,
            origin: card.origin.clone(),
        })
    }

    /// The 3×3 inertia tensor about the mass's CG in system `cid`.
    pub fn inertia_tensor(&self) -> [[f64; 3]; 3] {
        let [i11, i21, i22, i31, i32, i33] = self.inertia;
        [[i11, -i21, -i31], [-i21, i22, -i32], [-i31, -i32, i33]]
    }
}

/// How a CBAR's element y-z plane is oriented (QRG, CBAR fields 6–8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BarOrientation {
    /// Vector v from end A, in the displacement system of grid A.
    Vector([f64; 3]),
    /// v points from end A towards grid G0.
    Grid(i64),
}

/// CBAR: a simple beam between grids `ga` and `gb` (QRG, CBAR); a CBEAM of constant section
/// is read into the same fields (QRG, CBEAM: the same first 16 fields).
#[derive(Debug, Clone, PartialEq)]
pub struct Cbar {
    /// The entry it was read from: `CBAR` or `CBEAM`.
    pub card: &'static str,
    pub eid: i64,
    /// Property ID (default: `eid`).
    pub pid: i64,
    pub ga: i64,
    pub gb: i64,
    pub orientation: BarOrientation,
    /// Offset vector interpretation, e.g. `GGG` (default).
    pub offt: String,
    /// Pin flags at ends A and B (0 = none).
    pub pa: i64,
    pub pb: i64,
    /// Offset vectors at ends A and B.
    pub wa: [f64; 3],
    pub wb: [f64; 3],
    pub origin: SourceLine,
}

const OFFT: [&str; 8] = ["GGG", "BGG", "GGO", "BGO", "GOG", "BOG", "GOO", "BOO"];

impl Cbar {
    /// Reads a CBAR card. A blank orientation (BAROR defaults) is refused: BAROR is not read.
    pub fn from_card(card: &Card, warnings: &mut Vec<Warning>) -> Result<Self, NastranError> {
        unused_fields(card, &[], 16, warnings);
        Self::read(card, "CBAR")
    }

    /// The fields CBAR and CBEAM share (1–16), as entry `kind`.
    pub(crate) fn read(card: &Card, kind: &'static str) -> Result<Self, NastranError> {
        let eid = id(card, 1, "an element ID")?;
        let ga = id(card, 3, "a grid ID")?;
        let gb = id(card, 4, "a grid ID")?;
        if ga == gb {
            return Err(card.field_error(4, format!("a grid other than GA = {ga}")));
        }
        let orientation = match card.field(5) {
            Field::Int(_) => {
                card.blank(6)?;
                card.blank(7)?;
                let g0 = id(card, 5, "a grid ID G0")?;
                if g0 == ga || g0 == gb {
                    return Err(card.field_error(5, "a grid G0 other than GA and GB"));
                }
                BarOrientation::Grid(g0)
            }
            _ => {
                let v = vector_or_zero(card, 5)?;
                if v.iter().all(|c| *c == 0.0) {
                    return Err(card.field_error(
                        5,
                        "an orientation vector X1-X3 or a grid G0 (BAROR is not supported)",
                    ));
                }
                BarOrientation::Vector(v)
            }
        };
        let offt = card.string_or_blank(8)?.unwrap_or("GGG").to_string();
        if !OFFT.contains(&offt.as_str()) {
            return Err(card.field_error(8, format!("one of {}", OFFT.join(", "))));
        }
        Ok(Cbar {
            card: kind,
            eid,
            pid: int_at_least(card, 2, eid, 1, "a property ID")?,
            ga,
            gb,
            orientation,
            offt,
            pa: int_at_least(card, 9, 0, 0, "pin flags")?,
            pb: int_at_least(card, 10, 0, 0, "pin flags")?,
            wa: vector_or_zero(card, 11)?,
            wb: vector_or_zero(card, 14)?,
            origin: card.origin.clone(),
        })
    }
}

/// PBAR: properties of a simple beam (QRG, PBAR).
#[derive(Debug, Clone, PartialEq)]
pub struct Pbar {
    /// The entry it was read from: `PBAR`, or `PBARL`/`PBEAM` reduced to these fields.
    pub card: &'static str,
    pub pid: i64,
    pub mid: i64,
    /// Area, area moments I1 (plane 1), I2 (plane 2), torsion constant J, mass per length NSM.
    pub a: f64,
    pub i1: f64,
    pub i2: f64,
    pub j: f64,
    pub nsm: f64,
    /// Stress recovery points C, D, E, F as (y, z) pairs.
    pub stress_points: [[f64; 2]; 4],
    /// Shear area factors K1, K2 (blank: shear flexibility neglected).
    pub k1: Option<f64>,
    pub k2: Option<f64>,
    pub i12: f64,
    /// Nonstructural mass moment of inertia per length about the beam axis (PBEAM NSI).
    pub nsi: f64,
    /// Angle [rad] about element x from element y (towards v) to the section's principal
    /// axis 1, for a PBARL section whose written axes are not principal (L).
    pub principal_angle: f64,
    pub origin: SourceLine,
}

impl Pbar {
    /// Reads a PBAR card.
    pub fn from_card(card: &Card, warnings: &mut Vec<Warning>) -> Result<Self, NastranError> {
        unused_fields(card, &[8], 19, warnings);
        let mut stress_points = [[0.0; 2]; 4];
        for (k, p) in stress_points.iter_mut().enumerate() {
            *p = [
                card.real_or(9 + 2 * k, 0.0)?,
                card.real_or(10 + 2 * k, 0.0)?,
            ];
        }
        Ok(Pbar {
            card: "PBAR",
            pid: id(card, 1, "a property ID")?,
            mid: id(card, 2, "a material ID")?,
            a: card.real_or(3, 0.0)?,
            i1: card.real_or(4, 0.0)?,
            i2: card.real_or(5, 0.0)?,
            j: card.real_or(6, 0.0)?,
            nsm: card.real_or(7, 0.0)?,
            stress_points,
            k1: card.real_or_blank(17)?,
            k2: card.real_or_blank(18)?,
            i12: card.real_or(19, 0.0)?,
            nsi: 0.0,
            principal_angle: 0.0,
            origin: card.origin.clone(),
        })
    }
}

/// MAT1: isotropic material (QRG, MAT1). Blank E, G or NU are derived by [`Mat1::elastic`].
#[derive(Debug, Clone, PartialEq)]
pub struct Mat1 {
    pub mid: i64,
    pub e: Option<f64>,
    pub g: Option<f64>,
    pub nu: Option<f64>,
    pub rho: f64,
    /// Thermal expansion coefficient, reference temperature, structural damping.
    pub a: f64,
    pub tref: f64,
    pub ge: f64,
    /// Stress limits for tension, compression, shear (margins only).
    pub st: Option<f64>,
    pub sc: Option<f64>,
    pub ss: Option<f64>,
    pub mcsid: Option<i64>,
    pub origin: SourceLine,
}

impl Mat1 {
    /// Reads a MAT1 card; E and G may not both be blank.
    pub fn from_card(card: &Card, warnings: &mut Vec<Warning>) -> Result<Self, NastranError> {
        unused_fields(card, &[], 12, warnings);
        let m = Mat1 {
            mid: id(card, 1, "a material ID")?,
            e: card.real_or_blank(2)?,
            g: card.real_or_blank(3)?,
            nu: card.real_or_blank(4)?,
            rho: card.real_or(5, 0.0)?,
            a: card.real_or(6, 0.0)?,
            tref: card.real_or(7, 0.0)?,
            ge: card.real_or(8, 0.0)?,
            st: card.real_or_blank(9)?,
            sc: card.real_or_blank(10)?,
            ss: card.real_or_blank(11)?,
            mcsid: card.int_or_blank(12)?,
            origin: card.origin.clone(),
        };
        if m.e.is_none() && m.g.is_none() {
            return Err(card.field_error(2, "E or G (they may not both be blank)"));
        }
        Ok(m)
    }

    /// (E, G, ν) with blanks filled as the QRG's MAT1 remark says: two given fix the third;
    /// E alone gives G = ν = 0, G alone gives E = ν = 0.
    pub fn elastic(&self) -> (f64, f64, f64) {
        match (self.e, self.g, self.nu) {
            (Some(e), Some(g), Some(nu)) => (e, g, nu),
            (Some(e), Some(g), None) => (e, g, e / (2.0 * g) - 1.0),
            (Some(e), None, Some(nu)) => (e, e / (2.0 * (1.0 + nu)), nu),
            (None, Some(g), Some(nu)) => (2.0 * (1.0 + nu) * g, g, nu),
            (Some(e), None, None) => (e, 0.0, 0.0),
            (None, Some(g), None) => (0.0, g, 0.0),
            (None, None, nu) => (0.0, 0.0, nu.unwrap_or(0.0)),
        }
    }
}

/// RBE2: grids `gm` rigidly tied to the independent grid `gn` in components `cm` (QRG, RBE2).
#[derive(Debug, Clone, PartialEq)]
pub struct Rbe2 {
    /// The entry it was read from: `RBE2`, or an `RBAR` that is this rigid link.
    pub card: &'static str,
    pub eid: i64,
    pub gn: i64,
    pub cm: Components,
    pub gm: Vec<i64>,
    /// Thermal expansion coefficient and reference temperature (after the last GM).
    pub alpha: f64,
    pub tref: f64,
    pub origin: SourceLine,
}

impl Rbe2 {
    /// Reads an RBE2 card: dependent grids until the first real (ALPHA, then TREF).
    pub fn from_card(card: &Card, _warnings: &mut Vec<Warning>) -> Result<Self, NastranError> {
        let (mut gm, mut reals) = (Vec::new(), Vec::new());
        for (position, field) in card.fields().iter().enumerate().skip(4) {
            match field {
                Field::Blank => {}
                Field::Int(_) if reals.is_empty() => gm.push(id(card, position, "a grid ID")?),
                Field::Real(x) if reals.len() < 2 => reals.push(*x),
                _ => {
                    let expected = if reals.is_empty() {
                        "a grid ID, or ALPHA (a real)"
                    } else {
                        "TREF (a real) or nothing"
                    };
                    return Err(card.field_error(position, expected));
                }
            }
        }
        if gm.is_empty() {
            return Err(card.field_error(4, "at least one dependent grid GM1"));
        }
        let gn = id(card, 2, "a grid ID")?;
        if gm.contains(&gn) {
            return Err(card.card_error(format!("independent grid GN = {gn} is also dependent")));
        }
        Ok(Rbe2 {
            card: "RBE2",
            eid: id(card, 1, "an element ID")?,
            gn,
            cm: Components::from_field(card, 3)?,
            gm,
            alpha: reals.first().copied().unwrap_or(0.0),
            tref: reals.get(1).copied().unwrap_or(0.0),
            origin: card.origin.clone(),
        })
    }
}
