//! Rectangular coordinate systems CORD2R (three points) and CORD1R (three grids), resolved to the
//! basic system through their RID and CP chains. Source: MSC Nastran QRG, CORD2R and CORD1R.

use std::collections::BTreeMap;

use super::card::Card;
use super::cards::{Grid, id, int_at_least, unused_fields, vector_or_zero};
use super::error::{NastranError, SourceLine, Warning};

/// A rectangular system in basic coordinates: its origin and its unit axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub origin: [f64; 3],
    /// `axes[k]` is local axis k (x, y, z) as a unit vector in basic.
    pub axes: [[f64; 3]; 3],
}

impl Frame {
    /// The basic system (CID 0).
    pub const BASIC: Frame = Frame {
        origin: [0.0; 3],
        axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    };

    /// The system with origin `a`, z-axis towards `b` and `c` in the x-z plane (all in basic);
    /// `None` if the points are coincident or collinear.
    pub fn from_points(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Option<Frame> {
        let z = sub(b, a);
        let xz = sub(c, a);
        let y = cross(z, xz);
        let (nz, ny) = (norm(z), norm(y));
        if !(nz > 0.0 && ny > 1e-10 * nz * norm(xz)) {
            return None;
        }
        let ez = scale(z, 1.0 / nz);
        let ey = scale(y, 1.0 / ny);
        Some(Frame {
            origin: a,
            axes: [cross(ey, ez), ey, ez],
        })
    }

    /// A point given in this system, in basic.
    pub fn point_to_basic(&self, local: [f64; 3]) -> [f64; 3] {
        add(self.origin, self.vector_to_basic(local))
    }

    /// A vector given in this system, in basic axes.
    pub fn vector_to_basic(&self, v: [f64; 3]) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (k, axis) in self.axes.iter().enumerate() {
            for i in 0..3 {
                out[i] += v[k] * axis[i];
            }
        }
        out
    }

    /// A second-order tensor (e.g. inertia) given in this system, in basic axes: R T Rᵀ.
    pub fn tensor_to_basic(&self, t: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
        let mut out = [[0.0; 3]; 3];
        for (i, row) in out.iter_mut().enumerate() {
            for (j, value) in row.iter_mut().enumerate() {
                for (k, t_k) in t.iter().enumerate() {
                    for (l, t_kl) in t_k.iter().enumerate() {
                        *value += self.axes[k][i] * t_kl * self.axes[l][j];
                    }
                }
            }
        }
        out
    }
}

pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(crate) fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// CORD2R: points A (origin), B (on z) and C (in the x-z plane), given in system `rid`.
#[derive(Debug, Clone, PartialEq)]
pub struct Cord2r {
    pub cid: i64,
    pub rid: i64,
    pub a: [f64; 3],
    pub b: [f64; 3],
    pub c: [f64; 3],
    pub origin: SourceLine,
}

impl Cord2r {
    /// Reads a CORD2R card.
    pub fn from_card(card: &Card, warnings: &mut Vec<Warning>) -> Result<Self, NastranError> {
        unused_fields(card, &[], 11, warnings);
        Ok(Cord2r {
            cid: id(card, 1, "a coordinate system ID")?,
            rid: int_at_least(card, 2, 0, 0, "a reference system ID")?,
            a: vector_or_zero(card, 3)?,
            b: vector_or_zero(card, 6)?,
            c: vector_or_zero(card, 9)?,
            origin: card.origin.clone(),
        })
    }
}

/// CORD1R: the system through grids G1 (origin), G2 (on z) and G3 (in the x-z plane).
#[derive(Debug, Clone, PartialEq)]
pub struct Cord1r {
    pub cid: i64,
    pub grids: [i64; 3],
    pub origin: SourceLine,
}

impl Cord1r {
    /// Reads a CORD1R card: one or two systems (fields 2–5 and 6–9).
    pub fn from_card(card: &Card, warnings: &mut Vec<Warning>) -> Result<Vec<Self>, NastranError> {
        unused_fields(card, &[], 8, warnings);
        let mut out = Vec::new();
        for first in [1, 5] {
            if first == 5 && (5..=8).all(|p| card.field(p).is_blank()) {
                break;
            }
            let cid = id(card, first, "a coordinate system ID")?;
            let mut grids = [0; 3];
            for (k, g) in grids.iter_mut().enumerate() {
                *g = id(card, first + 1 + k, "a grid ID")?;
            }
            if grids[0] == grids[1] || grids[0] == grids[2] || grids[1] == grids[2] {
                return Err(card.card_error(format!("CID {cid}: the three grids must differ")));
            }
            out.push(Cord1r {
                cid,
                grids,
                origin: card.origin.clone(),
            });
        }
        Ok(out)
    }
}

/// A rectangular coordinate system definition.
#[derive(Debug, Clone, PartialEq)]
pub enum CoordDef {
    Cord2r(Cord2r),
    Cord1r(Cord1r),
}

impl CoordDef {
    /// The system's ID.
    pub fn cid(&self) -> i64 {
        match self {
            CoordDef::Cord2r(c) => c.cid,
            CoordDef::Cord1r(c) => c.cid,
        }
    }

    /// Where the system was defined.
    pub fn origin(&self) -> &SourceLine {
        match self {
            CoordDef::Cord2r(c) => &c.origin,
            CoordDef::Cord1r(c) => &c.origin,
        }
    }

    fn label(&self) -> String {
        match self {
            CoordDef::Cord2r(c) => format!("CORD2R {}", c.cid),
            CoordDef::Cord1r(c) => format!("CORD1R {}", c.cid),
        }
    }

    fn error(&self, message: String) -> NastranError {
        NastranError::Card {
            at: self.origin().clone(),
            card: self.label(),
            message,
        }
    }
}

/// Resolves every system to basic. `other` names systems of unsupported kinds (CORD2C, …) so a
/// reference to one is reported as such.
pub(crate) fn resolve(
    defs: &BTreeMap<i64, CoordDef>,
    grids: &BTreeMap<i64, Grid>,
    other: &BTreeMap<i64, String>,
) -> Result<BTreeMap<i64, Frame>, NastranError> {
    let mut frames: BTreeMap<i64, Frame> = BTreeMap::new();
    let known = |frames: &BTreeMap<i64, Frame>, cid: i64| -> Option<Frame> {
        if cid == 0 {
            Some(Frame::BASIC)
        } else {
            frames.get(&cid).copied()
        }
    };
    let missing = |def: &CoordDef, what: String, cid: i64| -> NastranError {
        match other.get(&cid) {
            Some(kind) => def.error(format!(
                "{what} {cid} is a {kind}; only rectangular systems (CORD1R, CORD2R) are supported"
            )),
            None => def.error(format!("{what} {cid}: no coordinate system with this ID")),
        }
    };
    loop {
        let mut progress = false;
        for (cid, def) in defs {
            if frames.contains_key(cid) {
                continue;
            }
            let points = match def {
                CoordDef::Cord2r(c) => {
                    if c.rid != 0 && !defs.contains_key(&c.rid) {
                        return Err(missing(def, "RID".into(), c.rid));
                    }
                    known(&frames, c.rid).map(|r| [c.a, c.b, c.c].map(|p| r.point_to_basic(p)))
                }
                CoordDef::Cord1r(c) => {
                    let mut points = Some([[0.0; 3]; 3]);
                    for (k, g) in c.grids.iter().enumerate() {
                        let Some(grid) = grids.get(g) else {
                            return Err(def.error(format!("grid {g}: no GRID with this ID")));
                        };
                        if grid.cp != 0 && !defs.contains_key(&grid.cp) {
                            return Err(missing(def, format!("grid {g} has CP"), grid.cp));
                        }
                        match (known(&frames, grid.cp), points.as_mut()) {
                            (Some(f), Some(p)) => p[k] = f.point_to_basic(grid.x),
                            _ => points = None,
                        }
                    }
                    points
                }
            };
            let Some([a, b, c]) = points else {
                continue;
            };
            let frame = Frame::from_points(a, b, c).ok_or_else(|| {
                def.error("degenerate: its three points are coincident or collinear".into())
            })?;
            frames.insert(*cid, frame);
            progress = true;
        }
        if !progress {
            break;
        }
    }
    let stuck: Vec<&CoordDef> = defs
        .values()
        .filter(|d| !frames.contains_key(&d.cid()))
        .collect();
    if let Some(first) = stuck.first() {
        let ids: Vec<String> = stuck.iter().map(|d| d.cid().to_string()).collect();
        return Err(first.error(format!(
            "cannot be resolved to basic: systems {} refer to each other (through RID or the CP \
             of their grids)",
            ids.join(", ")
        )));
    }
    Ok(frames)
}
