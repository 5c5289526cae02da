//! PBARL: a CBAR section given by the dimensions of a standard shape (QRG, PBARL; the DIM
//! definitions of the MSC/NX beam library MSCBML0), reduced to PBAR's A, I1, I2, J about the
//! centroid. Element y is "up" and element z "to the right" in the library's figures; I1 =
//! ∫y² dA (plane 1), I2 = ∫z² dA. Formulas and their sources: docs/nastran.md, "PBARL".

use std::f64::consts::PI;

use super::card::Card;
use super::cards::{Pbar, id, unused_fields};
use super::error::{NastranError, Warning};

/// The shapes converted and how many dimensions each takes.
pub const SHAPES: [(&str, usize); 8] = [
    ("ROD", 1),
    ("TUBE", 2),
    ("BAR", 2),
    ("BOX", 4),
    ("I", 6),
    ("T", 4),
    ("CHAN", 4),
    ("L", 4),
];

/// Area, moments of area about the centroid and torsion constant of a section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionConstants {
    pub a: f64,
    /// ∫(y − y_c)² dA.
    pub i1: f64,
    /// ∫(z − z_c)² dA.
    pub i2: f64,
    /// ∫(y − y_c)(z − z_c) dA.
    pub i12: f64,
    pub j: f64,
}

/// A rectangle of the section: centre (y, z), height along y, width along z.
struct Rect {
    y: f64,
    z: f64,
    h: f64,
    w: f64,
}

/// A, I1, I2, I12 of non-overlapping rectangles (parallel-axis theorem), with torsion
/// constant `j`.
fn composite(rects: &[Rect], j: f64) -> SectionConstants {
    let a: f64 = rects.iter().map(|r| r.h * r.w).sum();
    let yc = rects.iter().map(|r| r.h * r.w * r.y).sum::<f64>() / a;
    let zc = rects.iter().map(|r| r.h * r.w * r.z).sum::<f64>() / a;
    let (mut i1, mut i2, mut i12) = (0.0, 0.0, 0.0);
    for r in rects {
        let (ar, dy, dz) = (r.h * r.w, r.y - yc, r.z - zc);
        i1 += r.w * r.h.powi(3) / 12.0 + ar * dy * dy;
        i2 += r.h * r.w.powi(3) / 12.0 + ar * dz * dz;
        i12 += ar * dy * dz;
    }
    SectionConstants { a, i1, i2, i12, j }
}

/// The section constants of `shape` with dimensions `d` (DIM1 = `d[0]`, …), or which
/// dimension rule `d` breaks.
pub fn section_constants(shape: &str, d: &[f64]) -> Result<SectionConstants, String> {
    let rule = |ok: bool, text: &str| if ok { Ok(()) } else { Err(text.to_string()) };
    let rect = |y, z, h, w| Rect { y, z, h, w };
    match shape {
        "ROD" => {
            let r = d[0];
            let i = PI * r.powi(4) / 4.0;
            Ok(SectionConstants {
                a: PI * r * r,
                i1: i,
                i2: i,
                i12: 0.0,
                j: 2.0 * i,
            })
        }
        "TUBE" => {
            let (ro, ri) = (d[0], d[1]);
            rule(ri < ro, "DIM2 (inner radius) < DIM1 (outer radius)")?;
            let i = PI * (ro.powi(4) - ri.powi(4)) / 4.0;
            Ok(SectionConstants {
                a: PI * (ro * ro - ri * ri),
                i1: i,
                i2: i,
                i12: 0.0,
                j: 2.0 * i,
            })
        }
        "BAR" => {
            // DIM1 along z, DIM2 along y; J of a solid rectangle (Roark, Table 10.7 case 4).
            let (b, t) = (d[0].max(d[1]), d[0].min(d[1]));
            let j =
                b * t.powi(3) * (1.0 / 3.0 - 0.21 * t / b * (1.0 - t.powi(4) / (12.0 * b.powi(4))));
            Ok(composite(&[rect(0.0, 0.0, d[1], d[0])], j))
        }
        "BOX" => {
            // DIM1 width (z), DIM2 height (y), DIM3 top/bottom wall, DIM4 side wall; Bredt–Batho
            // J = 4 A_m² / ∮ ds/t on the wall centre lines.
            let (b, h, t1, t2) = (d[0], d[1], d[2], d[3]);
            rule(b > 2.0 * t2, "DIM1 > 2·DIM4")?;
            rule(h > 2.0 * t1, "DIM2 > 2·DIM3")?;
            let (bm, hm) = (b - t2, h - t1);
            let j = 4.0 * (bm * hm).powi(2) / (2.0 * bm / t1 + 2.0 * hm / t2);
            let (yf, zw) = ((h - t1) / 2.0, (b - t2) / 2.0);
            Ok(composite(
                &[
                    rect(yf, 0.0, t1, b),
                    rect(-yf, 0.0, t1, b),
                    rect(0.0, zw, h - 2.0 * t1, t2),
                    rect(0.0, -zw, h - 2.0 * t1, t2),
                ],
                j,
            ))
        }
        "I" => {
            // DIM1 height, DIM2/DIM5 bottom flange width/thickness, DIM3/DIM6 top flange,
            // DIM4 web; open thin-walled J = Σ b t³/3, web between flange mid-planes.
            let [h, wb, wt, tw, tb, tt] = [d[0], d[1], d[2], d[3], d[4], d[5]];
            rule(h > tb + tt, "DIM1 > DIM5 + DIM6")?;
            let web = h - tb - tt;
            let j = (wb * tb.powi(3) + wt * tt.powi(3) + (h - (tb + tt) / 2.0) * tw.powi(3)) / 3.0;
            Ok(composite(
                &[
                    rect(tb / 2.0, 0.0, tb, wb),
                    rect(h - tt / 2.0, 0.0, tt, wt),
                    rect(tb + web / 2.0, 0.0, web, tw),
                ],
                j,
            ))
        }
        "T" => {
            // DIM1 flange width, DIM2 height, DIM3 flange thickness (top), DIM4 web.
            let [b, h, tf, tw] = [d[0], d[1], d[2], d[3]];
            rule(h > tf, "DIM2 > DIM3")?;
            let j = (b * tf.powi(3) + (h - tf / 2.0) * tw.powi(3)) / 3.0;
            Ok(composite(
                &[
                    rect(h - tf / 2.0, 0.0, tf, b),
                    rect((h - tf) / 2.0, 0.0, h - tf, tw),
                ],
                j,
            ))
        }
        "CHAN" => {
            // DIM1 flange width (web included), DIM2 height, DIM3 web, DIM4 flanges; web on
            // the left (small z).
            let [b, h, tw, tf] = [d[0], d[1], d[2], d[3]];
            rule(h > 2.0 * tf, "DIM2 > 2·DIM4")?;
            rule(b > tw, "DIM1 > DIM3")?;
            let j = (2.0 * (b - tw / 2.0) * tf.powi(3) + (h - tf) * tw.powi(3)) / 3.0;
            let zf = tw + (b - tw) / 2.0;
            Ok(composite(
                &[
                    rect(h / 2.0, tw / 2.0, h, tw),
                    rect(tf / 2.0, zf, tf, b - tw),
                    rect(h - tf / 2.0, zf, tf, b - tw),
                ],
                j,
            ))
        }
        "L" => {
            // DIM1 horizontal leg width (z), DIM2 height (y), DIM3 horizontal leg thickness,
            // DIM4 vertical leg thickness; the legs meet at the lower left corner.
            let [b, h, t1, t2] = [d[0], d[1], d[2], d[3]];
            rule(b > t2, "DIM1 > DIM4")?;
            rule(h > t1, "DIM2 > DIM3")?;
            let j = ((b - t2 / 2.0) * t1.powi(3) + (h - t1 / 2.0) * t2.powi(3)) / 3.0;
            Ok(composite(
                &[
                    rect(t1 / 2.0, b / 2.0, t1, b),
                    rect(t1 + (h - t1) / 2.0, t2 / 2.0, h - t1, t2),
                ],
                j,
            ))
        }
        _ => Err(format!("one of the shapes {}", shape_list())),
    }
}

fn shape_list() -> String {
    SHAPES.iter().map(|s| s.0).collect::<Vec<_>>().join(", ")
}

impl Pbar {
    /// Reads a PBARL of a converted shape as the PBAR it stands for: A, I1, I2, J from the
    /// dimensions; a section whose written axes are not principal (L) gets its principal
    /// moments and the angle to them. Shear flexibility is neglected (as a PBAR with blank K).
    pub fn from_pbarl(card: &Card, warnings: &mut Vec<Warning>) -> Result<Self, NastranError> {
        unused_fields(card, &[5, 6, 7, 8], 8, warnings);
        let pid = id(card, 1, "a property ID")?;
        let mid = id(card, 2, "a material ID")?;
        if let Some(group) = card.string_or_blank(3)?
            && group != "MSCBML0"
        {
            return Err(card.field_error(3, "GROUP MSCBML0 (the standard beam library) or blank"));
        }
        let shape = card.string(4)?;
        let Some(&(shape, n)) = SHAPES.iter().find(|s| s.0 == shape) else {
            return Err(card.field_error(4, format!("TYPE: one of {}", shape_list())));
        };
        let mut dims = Vec::with_capacity(n);
        for k in 0..n {
            let v = card.real(9 + k)?;
            let positive = v > 0.0 || (shape == "TUBE" && k == 1 && v == 0.0);
            if !positive {
                return Err(card.field_error(9 + k, format!("DIM{} > 0 of a {shape}", k + 1)));
            }
            dims.push(v);
        }
        let nsm = card.real_or(9 + n, 0.0)?;
        if card.fields().len() > 10 + n {
            return Err(card.field_error(
                10 + n,
                format!("nothing after NSM (a {shape} has {n} DIMs)"),
            ));
        }
        let c = section_constants(shape, &dims)
            .map_err(|rule| card.card_error(format!("{shape} dimensions break the rule {rule}")))?;
        // Principal axes: tan 2θ = 2 I12 / (I1 − I2), axis 1 the one of the larger moment.
        let (angle, i1, i2) = if c.i12 == 0.0 {
            (0.0, c.i1, c.i2)
        } else {
            let mean = 0.5 * (c.i1 + c.i2);
            let radius = (0.25 * (c.i1 - c.i2).powi(2) + c.i12 * c.i12).sqrt();
            (
                0.5 * (2.0 * c.i12).atan2(c.i1 - c.i2),
                mean + radius,
                mean - radius,
            )
        };
        Ok(Pbar {
            card: "PBARL",
            pid,
            mid,
            a: c.a,
            i1,
            i2,
            j: c.j,
            nsm,
            stress_points: [[0.0; 2]; 4],
            k1: None,
            k2: None,
            i12: 0.0,
            nsi: 0.0,
            principal_angle: angle,
            origin: card.origin.clone(),
        })
    }
}
