//! CONM1: a 6×6 mass matrix at a grid (QRG, CONM1), converted to the rigid body it stands for
//! when it has that form. A rigid body of mass m, CG offset r and inertia I_c about its CG,
//! in the DOFs (u, θ) of the grid (u_cg = u + θ × r), has
//! M = [[m·1, −m[r×]], [m[r×], I_c − m[r×]²]] (e.g. Géradin & Rixen, Mechanical Vibrations, §5).

use super::card::Card;
use super::cards::{Conm2, id, int_at_least, unused_fields};
use super::error::{NastranError, Warning};

/// Relative size of a departure from the rigid-body form taken as rounding of the printed
/// values.
const RIGID_FORM: f64 = 1e-9;

/// Mass, CG offset (from the grid) and inertia tensor about the CG of a rigid body.
pub type RigidBody = (f64, [f64; 3], [[f64; 3]; 3]);

/// The symmetric 6×6 matrix of the lower triangle M11, M21, M22, M31, … M66 (row by row).
// Index loops: the entries are named by their row and column, as on the card.
#[allow(clippy::needless_range_loop)]
fn matrix(lower: &[f64; 21]) -> [[f64; 6]; 6] {
    let mut m = [[0.0; 6]; 6];
    let mut k = 0;
    for i in 0..6 {
        for j in 0..=i {
            m[i][j] = lower[k];
            m[j][i] = lower[k];
            k += 1;
        }
    }
    m
}

/// Mass, CG offset and inertia about the CG of a rigid body whose 6×6 mass matrix is `m`, or
/// why `m` is no such matrix.
#[allow(clippy::needless_range_loop)]
pub fn rigid_body(m: &[[f64; 6]; 6]) -> Result<RigidBody, String> {
    let mass = (m[0][0] + m[1][1] + m[2][2]) / 3.0;
    let scale = m.iter().flatten().fold(0.0_f64, |acc, x| acc.max(x.abs()));
    let tol = RIGID_FORM * scale;
    if mass.is_nan() || mass <= 0.0 {
        return Err(format!(
            "M11 + M22 + M33 = {}: no positive mass",
            3.0 * mass
        ));
    }
    for i in 0..3 {
        for j in 0..3 {
            let want = if i == j { mass } else { 0.0 };
            if (m[i][j] - want).abs() > tol {
                return Err(format!(
                    "the translational block M11…M33 is not m·1 (M{}{} = {}, mass {mass}): a \
                     rigid body has one mass in all directions",
                    i.max(j) + 1,
                    i.min(j) + 1,
                    m[i][j]
                ));
            }
        }
    }
    // The coupling block C = m[r×] (rows 4–6, columns 1–3) is skew: r from its entries.
    let c = |i: usize, j: usize| m[3 + i][j];
    for (i, j) in [(0, 0), (1, 1), (2, 2), (1, 0), (2, 0), (2, 1)] {
        let symmetric = if i == j {
            c(i, i)
        } else {
            0.5 * (c(i, j) + c(j, i))
        };
        if symmetric.abs() > tol {
            return Err(format!(
                "the coupling block M41…M63 is not skew-symmetric (M{}{} = {}, M{}{} = {}): no \
                 rigid body at an offset gives it",
                4 + i,
                j + 1,
                c(i, j),
                4 + j,
                i + 1,
                c(j, i)
            ));
        }
    }
    let r = [
        0.5 * (c(2, 1) - c(1, 2)) / mass,
        0.5 * (c(0, 2) - c(2, 0)) / mass,
        0.5 * (c(1, 0) - c(0, 1)) / mass,
    ];
    // I_c = M_θθ + m[r×]², [r×]² = r rᵀ − |r|² 1.
    let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    let inertia = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let delta = if i == j { r2 } else { 0.0 };
            m[3 + i][3 + j] + mass * (r[i] * r[j] - delta)
        })
    });
    Ok((mass, r, inertia))
}

impl Conm2 {
    /// Reads a CONM1 as the CONM2 of the rigid body its matrix stands for (offset and inertia
    /// in system CID, as a CONM2's); a matrix of another form is refused with what breaks it.
    pub fn from_conm1(card: &Card, warnings: &mut Vec<Warning>) -> Result<Self, NastranError> {
        unused_fields(card, &[], 24, warnings);
        let mut lower = [0.0; 21];
        for (k, value) in lower.iter_mut().enumerate() {
            *value = card.real_or(4 + k, 0.0)?;
        }
        let (mass, offset, tensor) = rigid_body(&matrix(&lower)).map_err(|why| {
            card.card_error(format!(
                "its mass matrix is not that of a rigid body at the grid, which is all a stick \
                 model's lumped mass holds: {why}"
            ))
        })?;
        Ok(Conm2 {
            card: "CONM1",
            eid: id(card, 1, "an element ID")?,
            g: id(card, 2, "a grid ID")?,
            cid: int_at_least(card, 3, 0, 0, "a coordinate system ID")?,
            mass,
            offset,
            inertia: [
                tensor[0][0],
                -tensor[1][0],
                tensor[1][1],
                -tensor[2][0],
                -tensor[2][1],
                tensor[2][2],
            ],
            origin: card.origin.clone(),
        })
    }
}
