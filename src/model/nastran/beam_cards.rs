//! CBEAM and PBEAM as far as a stick model's beam holds them: a CBEAM is a CBAR with warping
//! DOFs the stick model lacks, a PBEAM of constant section is a PBAR with K1 = K2 = 1 by
//! default. Fields, defaults and station layout as in the MSC Nastran QRG, CBEAM and PBEAM.

use super::card::Card;
use super::cards::{Cbar, Pbar, id, unused_fields};
use super::error::{NastranError, Warning};
use super::field::Field;

/// Relative difference between two stations' values still read as one constant section
/// (the same number spelt differently, e.g. `2.-6` and `.000002`).
const SAME_VALUE: f64 = 1e-12;

impl Cbar {
    /// Reads a CBEAM card into the CBAR fields; warping scalar points SA/SB and a built-in
    /// twist BIT are refused (the stick model's beams have six DOFs per node and a straight
    /// section).
    pub fn from_cbeam(card: &Card, warnings: &mut Vec<Warning>) -> Result<Self, NastranError> {
        unused_fields(card, &[], 18, warnings);
        if let Field::Real(_) = card.field(8) {
            return Err(card.field_error(
                8,
                "OFFT (e.g. GGG) or blank: a built-in twist BIT (p-version beams) is not \
                 converted to the stick model",
            ));
        }
        for position in [17, 18] {
            if !card.field(position).is_blank() {
                return Err(card.field_error(
                    position,
                    "blank SA/SB: warping scalar points are not converted (the stick model's \
                     beams have no warping DOF)",
                ));
            }
        }
        Cbar::read(card, "CBEAM")
    }
}

/// The section values of a PBEAM station, in card order.
const STATION_NAMES: [&str; 6] = ["A", "I1", "I2", "I12", "J", "NSM"];

fn same(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= SAME_VALUE * a.abs().max(b.abs())
}

impl Pbar {
    /// Reads a PBEAM of constant section: every station (intermediate and end B) equal to
    /// end A; a tapered beam, warping (CW), shear relief (S1, S2) and offsets of the
    /// nonstructural mass or neutral axis from the shear centre (M, N) are refused. NSI (equal
    /// at both ends) is kept as the section's torsional mass inertia.
    pub fn from_pbeam(card: &Card, _warnings: &mut Vec<Warning>) -> Result<Self, NastranError> {
        let pid = id(card, 1, "a property ID")?;
        let mid = id(card, 2, "a material ID")?;
        let mut end_a = [0.0; 6];
        for (k, value) in end_a.iter_mut().enumerate() {
            *value = card.real_or(3 + k, 0.0)?;
        }
        if end_a[3] != 0.0 {
            return Err(card.field_error(
                6,
                "I12(A) = 0 (the stick model's section axes are principal axes)",
            ));
        }
        // Stations: SO, X/XB, A, I1, I2, I12, J, NSM, then C1…F2 when SO = YES. The stress
        // points of end A (9–16) may be left out, the SO of the first station then at 9.
        let mut p = if matches!(card.field(9), Field::Text(_)) {
            9
        } else {
            17
        };
        while let Field::Text(so) = card.field(p) {
            let stress_points = match so.as_str() {
                "YES" => true,
                "YESA" | "NO" => false,
                _ => return Err(card.field_error(p, "SO: YES, YESA or NO")),
            };
            let x = card.real(p + 1)?;
            if !(0.0..=1.0).contains(&x) || x == 0.0 {
                return Err(card.field_error(p + 1, "X/XB in (0, 1]"));
            }
            for k in 0..6 {
                let value = card.real_or(p + 2 + k, end_a[k])?;
                if !same(value, end_a[k]) {
                    return Err(card.field_error(
                        p + 2 + k,
                        format!(
                            "{}(A) = {} again: a tapered PBEAM is not converted (the stick \
                             model's beams have constant sections; write one CBEAM per \
                             constant-section segment)",
                            STATION_NAMES[k], end_a[k]
                        ),
                    ));
                }
            }
            p += if stress_points { 16 } else { 8 };
        }
        let k1 = card.real_or(p, 1.0)?;
        let k2 = card.real_or(p + 1, 1.0)?;
        for position in [p + 2, p + 3] {
            if card.real_or(position, 0.0)? != 0.0 {
                return Err(card.field_error(
                    position,
                    "S1, S2 = 0: shear relief of a tapered beam is not converted",
                ));
            }
        }
        let nsi = card.real_or(p + 4, 0.0)?;
        if !same(card.real_or(p + 5, nsi)?, nsi) {
            return Err(card.field_error(
                p + 5,
                format!("NSI(B) = NSI(A) = {nsi}: the stick model's sections are constant"),
            ));
        }
        if nsi < 0.0 {
            return Err(card.field_error(p + 4, "NSI(A) ≥ 0"));
        }
        for position in [p + 6, p + 7] {
            if card.real_or(position, 0.0)? != 0.0 {
                return Err(card.field_error(
                    position,
                    "CW = 0: warping is not converted (the stick model's beams have no \
                     warping DOF)",
                ));
            }
        }
        for position in p + 8..p + 16 {
            if card.real_or(position, 0.0)? != 0.0 {
                return Err(card.field_error(
                    position,
                    "M1…N2 = 0: the stick model's sections have their nonstructural mass and \
                     neutral axis on the beam axis (the shear centre)",
                ));
            }
        }
        if card.fields().len() > p + 16 {
            return Err(card.field_error(p + 16, "nothing after N2(B)"));
        }
        let [a, i1, i2, _, j, nsm] = end_a;
        Ok(Pbar {
            card: "PBEAM",
            pid,
            mid,
            a,
            i1,
            i2,
            j,
            nsm,
            stress_points: [[0.0; 2]; 4],
            k1: Some(k1),
            k2: Some(k2),
            i12: 0.0,
            nsi,
            principal_angle: 0.0,
            origin: card.origin.clone(),
        })
    }
}
