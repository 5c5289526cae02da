//! CBEAM, PBEAM, PBARL, CONM1 and RBAR: each deck using one of them gives the stick model (to
//! 1e-12) and the free-free frequencies of the equivalent deck written with CBAR, PBAR, CONM2
//! and RBE2; PBARL's section constants against closed forms; every refusal names file, line
//! and card; corrupted decks of these cards never panic and their errors name file and line.

use flexloads::analysis::ModelSummary;
use flexloads::model::nastran::stick::{ImportOptions, import_stick_model};
use flexloads::model::nastran::{ReadOptions, read_bulk_str, section_constants};
use flexloads::model::{StickModel, ValidatedModel};
use proptest::prelude::*;
use serde_json::Value;

const G: f64 = 2.7e10;

fn import(text: &str, name: &str) -> Result<StickModel, String> {
    let deck = read_bulk_str(text, name, &ReadOptions::default()).map_err(|e| e.to_string())?;
    import_stick_model(&deck, &ImportOptions::default())
        .map(|i| i.model)
        .map_err(|e| e.to_string())
}

fn imported(text: &str) -> StickModel {
    import(text, "cards.bdf").unwrap_or_else(|e| panic!("{e}"))
}

fn refused(text: &str) -> String {
    match import(text, "cards.bdf") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

fn assert_has(text: &str, parts: &[&str]) {
    assert!(
        parts.iter().all(|p| text.contains(p)),
        "{text}\nlacks one of {parts:?}"
    );
}

fn valid(m: &StickModel) -> ValidatedModel {
    m.clone()
        .validate()
        .unwrap_or_else(|e| panic!("{:#?}", e.issues()))
}

/// The first six elastic free-free frequencies [Hz] (the six rigid-body modes left out).
fn frequencies(m: &StickModel) -> Vec<f64> {
    let s = ModelSummary::compute(&valid(m), 12).expect("modes");
    assert_eq!(s.rigid_body_modes, 6);
    s.modes[6..].iter().map(|m| m.frequency_hz).collect()
}

/// Largest relative difference between two JSON documents of the same shape (numbers
/// compared relative to the larger of the two, or absolutely below 1e-300); `None` when they
/// differ in anything but numbers.
fn max_relative(a: &Value, b: &Value) -> Option<f64> {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64()?, y.as_f64()?);
            let scale = x.abs().max(y.abs());
            Some(if scale < 1e-300 {
                0.0
            } else {
                (x - y).abs() / scale
            })
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .map(|(x, y)| max_relative(x, y))
            .try_fold(0.0_f64, |acc, d| Some(acc.max(d?))),
        (Value::Object(x), Value::Object(y)) if x.len() == y.len() => x
            .iter()
            .map(|(k, v)| max_relative(v, y.get(k)?))
            .try_fold(0.0_f64, |acc, d| Some(acc.max(d?))),
        _ => (a == b).then_some(0.0),
    }
}

/// The two models are the same to `tol` relative in every number, and so are their
/// frequencies; prints what was measured.
fn assert_same_model(what: &str, a: &StickModel, b: &StickModel, tol: f64) {
    let (ja, jb) = (
        serde_json::to_value(a).expect("serialises"),
        serde_json::to_value(b).expect("serialises"),
    );
    let d = max_relative(&ja, &jb)
        .unwrap_or_else(|| panic!("{what}: the models differ in structure:\n{ja:#}\n{jb:#}"));
    let (fa, fb) = (frequencies(a), frequencies(b));
    let df = fa
        .iter()
        .zip(&fb)
        .map(|(x, y)| ((x - y) / y).abs())
        .fold(0.0_f64, f64::max);
    println!("{what}: model Δ = {d:.2e}, frequency Δ = {df:.2e}, f = {fa:.6?} Hz");
    assert!(d <= tol, "{what}: model differs by {d:e}");
    assert!(
        df <= tol,
        "{what}: frequencies differ by {df:e}: {fa:?} vs {fb:?}"
    );
}

/// A real with every digit, in a form the reader takes.
fn real(x: f64) -> String {
    format!("{x:.17E}")
}

/// A free-field card of `fields` (after the name), eight to a line with `+` continuations.
fn card(name: &str, fields: &[String]) -> String {
    let mut out = name.to_string();
    for (k, chunk) in fields.chunks(8).enumerate() {
        if k > 0 {
            out.push_str(",+\n+");
        }
        for f in chunk {
            out.push(',');
            out.push_str(f);
        }
    }
    out + "\n"
}

/// A free-free beam of three elements along y (grids 1–4) with masses, an RBE2-tied pod
/// (grid 5) and `beams`, `props` and `extra` cards; the material has RHO so the beam has
/// distributed mass as well.
fn airframe(beams: &str, props: &str, extra: &str) -> String {
    format!(
        "GRID,1,,0.,0.,0.\nGRID,2,,0.,1.,0.\nGRID,3,,0.,2.,0.\nGRID,4,,0.,3.,0.\n\
         {beams}{props}MAT1,70,7.0+10,2.7+10,,2700.\n\
         CONM2,90,1,,10.\nCONM2,91,3,,5.,0.1,0.,0.05,+\n+,0.2,0.01,0.3,0.02,0.03,0.4\n{extra}"
    )
}

fn bars(card: &str, tail: &str) -> String {
    (1..=3)
        .map(|k| format!("{card},{},7,{},{},0.,0.,1.{tail}\n", 10 + k, k, k + 1))
        .collect()
}

const PBAR_K1: &str = "PBAR,7,70,3.0E-3,2.0E-6,8.0E-6,5.0E-6,0.5,,+\n+,,,,,,,,,+\n+,1.0,1.0\n";
const POD: &str = "GRID,5,,0.5,3.,0.2\nCONM2,92,5,,20.\n";

#[test]
fn cbeam_with_a_constant_pbeam_is_the_cbar_with_pbar_k_1() {
    let reference = imported(&airframe(
        &bars("CBAR", ""),
        PBAR_K1,
        &format!("{POD}RBE2,80,4,123456,5\n"),
    ));
    // PBEAM: K1 = K2 = 1 by default; an end-B station equal to end A is still constant.
    for (what, pbeam) in [
        (
            "end A only",
            "PBEAM,7,70,3.0E-3,2.0E-6,8.0E-6,0.,5.0E-6,0.5\n",
        ),
        (
            "end B written",
            "PBEAM,7,70,3.0E-3,2.0E-6,8.0E-6,0.,5.0E-6,0.5,+\n+,,,,,,,,,+\n\
             +,YESA,1.,.003,2.-6,8.-6,,5.-6,.5,+\n+,1.,1.\n",
        ),
    ] {
        let beam = imported(&airframe(
            &bars("CBEAM", ""),
            pbeam,
            &format!("{POD}RBE2,80,4,123456,5\n"),
        ));
        let s = &beam.components[0].elements[0].section;
        assert_eq!(
            (s.ga1, s.ga2),
            (Some(G * 3.0e-3), Some(G * 3.0e-3)),
            "{what}"
        );
        assert_same_model(&format!("CBEAM/PBEAM ({what})"), &beam, &reference, 1e-12);
    }
}

/// Offsets WA, WB (in the displacement system of the grid) are rigid arms: the CBEAM with
/// offsets is the CBAR between the offset points, each tied to its grid by an RBE2.
#[test]
fn cbeam_offsets_are_the_rigid_arms_of_an_rbe2() {
    let cord = "CORD2R,9,,0.,0.,0.,1.,0.,0.,+\n+,0.,0.,1.\n";
    // System 9: z along basic x, x along basic z → a written (0.1, 0, 0) is basic (0, 0, 0.1)…
    // so grid 4's end-B offset (0., 0., -0.05) in CD 9 is basic (-0.05, 0, 0).
    let beams = "CBEAM,11,7,1,2,0.,0.,1.,,+\n+,,,0.,0.,0.1,0.,0.,0.1\n\
                 CBEAM,12,7,2,3,0.,0.,1.\n\
                 CBEAM,13,7,3,4,0.,0.,1.,,+\n+,,,,,,0.,0.,-0.05\n";
    let pbeam = "PBEAM,7,70,3.0E-3,2.0E-6,8.0E-6,0.,5.0E-6,0.5\n";
    let grid4_cd9 = "GRID,4,,0.,3.,0.,9\n";
    let offset = imported(
        &airframe(beams, pbeam, &format!("{POD}RBE2,80,4,123456,5\n{cord}"))
            .replace("GRID,4,,0.,3.,0.\n", grid4_cd9),
    );
    let bar_beams = "CBAR,11,7,101,102,0.,0.,1.\nCBAR,12,7,2,3,0.,0.,1.\n\
                     CBAR,13,7,3,104,0.,0.,1.\n";
    let tied = "GRID,101,,0.,0.,0.1\nGRID,102,,0.,1.,0.1\nGRID,104,,-0.05,3.,0.\n\
                RBE2,81,1,123456,101\nRBE2,82,2,123456,102\nRBE2,83,4,123456,104\n";
    let reference = imported(&airframe(
        bar_beams,
        PBAR_K1,
        &format!("{POD}RBE2,80,4,123456,5\n{tied}"),
    ));
    let fo = frequencies(&offset);
    let fr = frequencies(&reference);
    let df = fo
        .iter()
        .zip(&fr)
        .map(|(x, y)| ((x - y) / y).abs())
        .fold(0.0_f64, f64::max);
    println!("CBEAM offsets vs CBAR + RBE2: frequency Δ = {df:.2e}, f = {fo:.6?} Hz");
    assert!(df <= 1e-10, "{fo:?} vs {fr:?}");
    let c = &offset.components[0];
    let e13 = c
        .elements
        .iter()
        .find(|e| e.id == "13")
        .expect("element 13");
    let end = c
        .nodes
        .iter()
        .find(|n| n.id == e13.nodes[1])
        .expect("end node");
    assert_eq!(end.position, [-0.05, 3.0, 0.0]);
    let links: Vec<(&str, &str)> = offset
        .connections
        .iter()
        .map(|l| (l.master.node.as_str(), l.slave.node.as_str()))
        .collect();
    for link in [("1", "1@11"), ("2", "2@11"), ("4", "4@13")] {
        assert!(links.contains(&link), "{link:?} not in {links:?}");
    }
    // The split refines the beam between the offset ends, as it refines the CBARs.
    let (so, sr) = (
        offset.split_beams(3).expect("splits"),
        reference.split_beams(3).expect("splits"),
    );
    let (fso, fsr) = (frequencies(&so), frequencies(&sr));
    let ds = fso
        .iter()
        .zip(&fsr)
        .map(|(x, y)| ((x - y) / y).abs())
        .fold(0.0_f64, f64::max);
    println!("--split 3, CBEAM offsets vs CBAR + RBE2: frequency Δ = {ds:.2e}, f = {fso:.6?} Hz");
    assert!(ds <= 1e-10, "{fso:?} vs {fsr:?}");
    assert!(
        (fso[0] - fo[0]).abs() > 1e-6 * fo[0],
        "the split changes the lumping of the distributed mass"
    );
}

#[test]
fn split_serves_cbeam_elements_as_cbar_elements() {
    let pbeam = "PBEAM,7,70,3.0E-3,2.0E-6,8.0E-6,0.,5.0E-6,0.5\n";
    let beam = imported(&airframe(&bars("CBEAM", ""), pbeam, ""));
    let bar = imported(&airframe(&bars("CBAR", ""), PBAR_K1, ""));
    let (sb, sr) = (
        beam.split_beams(4).expect("splits"),
        bar.split_beams(4).expect("splits"),
    );
    assert_eq!(sb.components[0].elements.len(), 12);
    assert_same_model("--split 4, CBEAM vs CBAR", &sb, &sr, 0.0);
}

/// PBARL constants against closed forms written independently of the composite-rectangle
/// sums: solid and hollow circles and rectangles exactly, the box and I beam also against
/// their thin-walled limits.
#[test]
fn pbarl_sections_match_closed_forms() {
    let pi = std::f64::consts::PI;
    let close = |what: &str, got: f64, want: f64, tol: f64| {
        let d = ((got - want) / want).abs();
        println!("PBARL {what}: {got:.12e} vs {want:.12e} (Δ = {d:.1e})");
        assert!(d <= tol, "{what}: {got:e} vs {want:e}");
    };
    let rod = section_constants("ROD", &[0.05]).expect("ROD");
    close("ROD A", rod.a, pi * 0.0025, 1e-15);
    close("ROD I", rod.i1, pi * 0.05f64.powi(4) / 4.0, 1e-15);
    close("ROD J", rod.j, pi * 0.05f64.powi(4) / 2.0, 1e-15);
    let tube = section_constants("TUBE", &[0.05, 0.04]).expect("TUBE");
    close("TUBE A", tube.a, pi * (0.0025 - 0.0016), 1e-14);
    close(
        "TUBE I2",
        tube.i2,
        pi * (0.05f64.powi(4) - 0.04f64.powi(4)) / 4.0,
        1e-14,
    );
    close(
        "TUBE J",
        tube.j,
        pi * (0.05f64.powi(4) - 0.04f64.powi(4)) / 2.0,
        1e-14,
    );
    // BAR: DIM1 along z (width 0.1), DIM2 along y (height 0.02).
    let bar = section_constants("BAR", &[0.1, 0.02]).expect("BAR");
    close("BAR I1", bar.i1, 0.1 * 0.02f64.powi(3) / 12.0, 1e-14);
    close("BAR I2", bar.i2, 0.02 * 0.1f64.powi(3) / 12.0, 1e-14);
    // Roark: b/t = 5 gives J = 0.2913·b·t³ (tabulated β for a/b = 5 is 0.291).
    close("BAR J", bar.j, 0.291 * 0.1 * 0.02f64.powi(3), 2e-3);
    // BOX 0.4 × 0.2, walls 2 mm (DIM3 top/bottom) and 3 mm (DIM4 sides): outer − inner.
    let (b, h, t1, t2) = (0.4, 0.2, 0.002, 0.003);
    let bx = section_constants("BOX", &[b, h, t1, t2]).expect("BOX");
    let (bi, hi) = (b - 2.0 * t2, h - 2.0 * t1);
    close("BOX A", bx.a, b * h - bi * hi, 1e-12);
    close(
        "BOX I1",
        bx.i1,
        (b * h.powi(3) - bi * hi.powi(3)) / 12.0,
        1e-12,
    );
    close(
        "BOX I2",
        bx.i2,
        (h * b.powi(3) - hi * bi.powi(3)) / 12.0,
        1e-12,
    );
    // Thin-walled on the outer dimensions: I1 ≈ 2·(b t1)(h/2)² + 2·t2 h³/12,
    // J ≈ 2 b² h² t1 t2/(b t2 + h t1); they differ from the exact and the centre-line forms by
    // O(2t/h) = 2–3 % here (t/h = 0.01–0.015), the tolerance.
    let thin_i1 = 2.0 * b * t1 * (h / 2.0).powi(2) + 2.0 * t2 * h.powi(3) / 12.0;
    close("BOX I1 thin-walled", bx.i1, thin_i1, 0.03);
    let thin_j = 2.0 * b * b * h * h * t1 * t2 / (b * t2 + h * t1);
    close("BOX J thin-walled", bx.j, thin_j, 0.03);
    // I: height 0.3, equal flanges 0.15 × 0.01, web 0.006.
    let (h, bf, tf, tw) = (0.3, 0.15, 0.01, 0.006);
    let i = section_constants("I", &[h, bf, bf, tw, tf, tf]).expect("I");
    close("I A", i.a, 2.0 * bf * tf + (h - 2.0 * tf) * tw, 1e-12);
    close(
        "I I1",
        i.i1,
        (bf * h.powi(3) - (bf - tw) * (h - 2.0 * tf).powi(3)) / 12.0,
        1e-12,
    );
    close(
        "I I2",
        i.i2,
        (2.0 * tf * bf.powi(3) + (h - 2.0 * tf) * tw.powi(3)) / 12.0,
        1e-12,
    );
    // Thin-walled on the centre line (flanges at ±(h − t_f)/2, web between them): it leaves
    // out the flanges' own b·t³/12 and counts the web twice over the flanges, O(t_f/h) = 3 %.
    let hm = h - tf;
    let thin_i1 = 2.0 * bf * tf * (hm / 2.0).powi(2) + tw * hm.powi(3) / 12.0;
    close("I I1 thin-walled", i.i1, thin_i1, 0.03);
    close(
        "I J",
        i.j,
        (2.0 * bf * tf.powi(3) + (h - tf) * tw.powi(3)) / 3.0,
        1e-12,
    );
    // CHAN: the same flanges and web as the I, the flanges to one side: I1 is the I's.
    let ch = section_constants("CHAN", &[bf, h, tw, tf]).expect("CHAN");
    close(
        "CHAN I1",
        ch.i1,
        (bf * h.powi(3) - (bf - tw) * (h - 2.0 * tf).powi(3)) / 12.0,
        1e-12,
    );
    // CHAN I2 about its centroid z_c = Σ A z / A from the web's outer face.
    let (aw, af) = (h * tw, (bf - tw) * tf);
    let zc = (aw * tw / 2.0 + 2.0 * af * (tw + (bf - tw) / 2.0)) / (aw + 2.0 * af);
    let i2 = h * tw.powi(3) / 3.0 + 2.0 * tf * (bf.powi(3) - tw.powi(3)) / 3.0
        - (aw + 2.0 * af) * zc * zc;
    close("CHAN I2", ch.i2, i2, 1e-10);
    // T: flange 0.1 × 0.01 on a web 0.008 × 0.09 (total height 0.1).
    let t = section_constants("T", &[0.1, 0.1, 0.01, 0.008]).expect("T");
    let (af, aw): (f64, f64) = (0.1 * 0.01, 0.09 * 0.008);
    let yc = (af * 0.095 + aw * 0.045) / (af + aw);
    let i1 = 0.1 * 0.01f64.powi(3) / 12.0
        + af * (0.095 - yc).powi(2)
        + 0.008 * 0.09f64.powi(3) / 12.0
        + aw * (0.045 - yc).powi(2);
    close("T I1", t.i1, i1, 1e-12);
    close(
        "T I2",
        t.i2,
        (0.01 * 0.1f64.powi(3) + 0.09 * 0.008f64.powi(3)) / 12.0,
        1e-12,
    );
    // Equal-leg angle b = 0.1, t = 0.01: centroid c = (b² + bt − t²)/(2(2b − t)) from the
    // heel, I = [t(b − c)³ + b c³ − (b − t)(c − t)³]/3 about each leg's centroidal axis.
    let (b, tk) = (0.1, 0.01);
    let l = section_constants("L", &[b, b, tk, tk]).expect("L");
    let c = (b * b + b * tk - tk * tk) / (2.0 * (2.0 * b - tk));
    let ileg = (tk * (b - c).powi(3) + b * c.powi(3) - (b - tk) * (c - tk).powi(3)) / 3.0;
    close("L A", l.a, tk * (2.0 * b - tk), 1e-12);
    close("L I1", l.i1, ileg, 1e-12);
    close("L I2", l.i2, ileg, 1e-12);
    assert!(l.i12 < 0.0, "legs along +y and +z: I12 = {}", l.i12);
}

fn pbar_of(c: &flexloads::model::nastran::SectionConstants, nsm: f64) -> String {
    card(
        "PBAR",
        &[
            "7".into(),
            "70".into(),
            real(c.a),
            real(c.i1),
            real(c.i2),
            real(c.j),
            real(nsm),
        ],
    )
}

#[test]
fn cbar_with_pbarl_is_the_cbar_with_its_pbar() {
    for (shape, dims) in [
        ("ROD", vec![0.03]),
        ("TUBE", vec![0.04, 0.035]),
        ("BAR", vec![0.1, 0.03]),
        ("BOX", vec![0.2, 0.1, 0.004, 0.005]),
        ("I", vec![0.12, 0.08, 0.06, 0.005, 0.008, 0.006]),
        ("T", vec![0.1, 0.1, 0.01, 0.008]),
        ("CHAN", vec![0.06, 0.12, 0.005, 0.007]),
    ] {
        let c = section_constants(shape, &dims).expect("dims");
        assert_eq!(c.i12, 0.0, "{shape} is symmetric");
        let mut fields = vec!["7".into(), "70".into(), "".into(), shape.into()];
        fields.extend(std::iter::repeat_n(String::new(), 4));
        fields.extend(dims.iter().map(|d| real(*d)));
        fields.push("0.5".into());
        let pbarl = imported(&airframe(&bars("CBAR", ""), &card("PBARL", &fields), ""));
        let pbar = imported(&airframe(&bars("CBAR", ""), &pbar_of(&c, 0.5), ""));
        let s = &pbarl.components[0].elements[0].section;
        assert_eq!(
            (s.ga1, s.ga2),
            (None, None),
            "PBARL: shear flexibility neglected"
        );
        assert_same_model(&format!("PBARL {shape}"), &pbarl, &pbar, 1e-12);
    }
}

/// An equal-leg angle's principal axes are its axis of symmetry and the normal to it, at 45°
/// to the legs: the PBARL L is the PBAR of the principal moments I ± |I12| with v turned by
/// 45° about the beam.
#[test]
fn pbarl_angle_is_its_principal_pbar_with_v_turned_45_degrees() {
    let (b, t) = (0.08, 0.006);
    let c = section_constants("L", &[b, b, t, t]).expect("L");
    let fields: Vec<String> = ["7", "70", "", "L", "", "", "", ""]
        .iter()
        .map(|s| s.to_string())
        .chain([b, b, t, t].iter().map(|d| real(*d)))
        .collect();
    let angle = imported(&airframe(&bars("CBAR", ""), &card("PBARL", &fields), ""));
    let principal = flexloads::model::nastran::SectionConstants {
        i1: c.i1 + c.i12.abs(),
        i2: c.i1 - c.i12.abs(),
        i12: 0.0,
        ..c
    };
    // Beam along +y, v = +z: element y = basic z, element z = x × y = basic x; I12 < 0 puts
    // principal axis 1 at −45°, cos 45°·e_y − sin 45°·e_z.
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let v = format!("{},0.,{}", real(-h), real(h));
    let turned: String = (1..=3)
        .map(|k| format!("CBAR,{},7,{},{},{v}\n", 10 + k, k, k + 1))
        .collect();
    let pbar = imported(&airframe(&turned, &pbar_of(&principal, 0.0), ""));
    assert_same_model("PBARL L (principal axes)", &angle, &pbar, 1e-12);
}

/// The 6×6 mass matrix of a rigid body (m, r, I_c about its CG) in the DOFs of its grid,
/// lower triangle by rows, written independently of the reader: KE = ½m|u̇ + θ̇×r|² + ½θ̇ᵀI_cθ̇.
fn rigid_matrix(m: f64, r: [f64; 3], ic: [[f64; 3]; 3]) -> Vec<String> {
    let mut full = [[0.0; 6]; 6];
    // u_cg = u + θ × r = u − S θ with S = [r×]; M = [[m, −m S], [m S, I_c + m Sᵀ S]].
    let s = [[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]];
    for i in 0..3 {
        full[i][i] = m;
        for j in 0..3 {
            full[3 + i][j] = m * s[i][j];
            full[j][3 + i] = m * s[i][j];
            let sts: f64 = (0..3).map(|k| s[k][i] * s[k][j]).sum();
            full[3 + i][3 + j] = ic[i][j] + m * sts;
        }
    }
    (0..6)
        .flat_map(|i| (0..=i).map(move |j| (i, j)))
        .map(|(i, j)| real(full[i][j]))
        .collect()
}

#[test]
fn conm1_of_a_rigid_body_is_the_conm2() {
    // CONM2 inertia fields I11, I21, I22, I31, I32, I33 with products I21 = −Ixy etc.
    let (m, r) = (7.5, [0.3, -0.2, 0.25]);
    let ic = [[0.9, -0.05, 0.02], [-0.05, 1.4, -0.03], [0.02, -0.03, 0.6]];
    let conm2_fields = |cid: &str| {
        let mut f: Vec<String> = vec!["95".into(), "2".into(), cid.into(), real(m)];
        f.extend(r.iter().map(|x| real(*x)));
        f.push(String::new());
        f.extend(
            [
                ic[0][0], -ic[1][0], ic[1][1], -ic[2][0], -ic[2][1], ic[2][2],
            ]
            .map(real),
        );
        f
    };
    let cord = "CORD2R,9,,0.,0.,0.,0.6,0.,0.8,+\n+,0.,1.,0.\n";
    for cid in ["", "9"] {
        let mut conm1: Vec<String> = vec!["95".into(), "2".into(), cid.into()];
        conm1.extend(rigid_matrix(m, r, ic));
        let a = imported(&airframe(
            &bars("CBAR", ""),
            PBAR_K1,
            &format!("{cord}{}", card("CONM1", &conm1)),
        ));
        let b = imported(&airframe(
            &bars("CBAR", ""),
            PBAR_K1,
            &format!("{cord}{}", card("CONM2", &conm2_fields(cid))),
        ));
        assert_same_model(&format!("CONM1 in CID {cid:?}"), &a, &b, 1e-12);
    }
}

#[test]
fn rbar_with_one_independent_end_is_the_rbe2() {
    let reference = imported(&airframe(
        &bars("CBAR", ""),
        PBAR_K1,
        &format!("{POD}RBE2,80,4,123456,5\n"),
    ));
    for rbar in ["RBAR,80,4,5,123456\n", "RBAR,80,5,4,,123456,123456\n"] {
        let mut m = imported(&airframe(
            &bars("CBAR", ""),
            PBAR_K1,
            &format!("{POD}{rbar}"),
        ));
        assert_eq!(m.connections[0].name, "rbar_80_5", "{rbar}");
        m.connections[0].name = "rbe2_80_5".into();
        assert_same_model(&format!("RBAR {}", rbar.trim()), &m, &reference, 0.0);
    }
}

/// A CONM1 at grid 2 with the lower-triangle entries `entries` (index in M11, M21, M22, M31, …).
fn conm1(entries: &[(usize, f64)]) -> String {
    let mut lower = vec![String::new(); 21];
    for &(k, x) in entries {
        lower[k] = real(x);
    }
    let fields: Vec<String> = ["95", "2", ""]
        .iter()
        .map(|s| s.to_string())
        .chain(lower)
        .collect();
    card("CONM1", &fields)
}

#[test]
fn what_a_stick_model_cannot_hold_is_refused_with_file_line_and_card() {
    let pbeam = "PBEAM,7,70,3.0E-3,2.0E-6,8.0E-6,0.,5.0E-6\n";
    let beam = |tail: &str| airframe(&bars("CBEAM", tail), pbeam, "");
    // Bars start at line 5; CBEAM 11 is the first.
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            beam(",,+\n+,,456"),
            vec!["cards.bdf:6", "CBEAM 11", "pin flags"],
        ),
        (
            beam(",GOO,+\n+,,,0.1"),
            vec!["cards.bdf:5", "CBEAM 11", "element system"],
        ),
        (beam(",0.5"), vec!["cards.bdf:5", "CBEAM 11", "BIT"]),
        (
            beam(",,+\n+,,,,,,,,,+\n+,101"),
            vec!["cards.bdf:7", "CBEAM 11", "warping"],
        ),
        (
            airframe(
                &bars("CBEAM", ""),
                "PBEAM,7,70,3.0E-3,2.0E-6,8.0E-6,0.,5.0E-6,,+\n+,,,,,,,,,+\n\
                 +,NO,1.,2.0E-3\n",
                "",
            ),
            vec!["cards.bdf:10", "PBEAM 7", "tapered"],
        ),
        (
            airframe(
                &bars("CBEAM", ""),
                "PBEAM,7,70,3.0E-3,2.0E-6,8.0E-6,0.,5.0E-6,,+\n+,,,,,,,,,+\n\
                 +,,,,,,,1.0-9\n",
                "",
            ),
            vec!["cards.bdf:10", "PBEAM 7", "warping"],
        ),
        (
            airframe(&bars("CBEAM", ""), PBAR_K1, ""),
            vec!["cards.bdf:5", "CBEAM 11", "no PBEAM", "PBAR"],
        ),
        (
            airframe(
                &bars("CBAR", ""),
                "PBARL,7,70,,HAT,,,,,+\n+,1.,1.,1.,1.\n",
                "",
            ),
            vec!["cards.bdf:8", "PBARL 7", "TYPE", "ROD"],
        ),
        (
            airframe(
                &bars("CBAR", ""),
                "PBARL,7,70,,BOX,,,,,+\n+,0.1,0.1,0.01,0.06\n",
                "",
            ),
            vec!["cards.bdf:8", "PBARL 7", "DIM1 > 2·DIM4"],
        ),
        (
            airframe(
                &bars("CBAR", ""),
                PBAR_K1,
                &conm1(&[(0, 1.0), (2, 2.0), (5, 1.0)]),
            ),
            vec![
                "cards.bdf:15",
                "CONM1 95",
                "rigid body",
                "translational block",
            ],
        ),
        (
            airframe(
                &bars("CBAR", ""),
                PBAR_K1,
                &conm1(&[
                    (0, 1.0),
                    (2, 1.0),
                    (5, 1.0),
                    (7, 0.5),
                    (9, 1.0),
                    (10, 0.5),
                    (14, 1.0),
                    (20, 1.0),
                ]),
            ),
            vec!["cards.bdf:15", "CONM1 95", "skew"],
        ),
        (
            airframe(
                &bars("CBAR", ""),
                PBAR_K1,
                &format!("{POD}RBAR,80,4,5,123,456\n"),
            ),
            vec!["cards.bdf:17", "RBAR 80", "CNA = 123, CNB = 456"],
        ),
    ];
    for (text, parts) in cases {
        let e = refused(&text);
        println!("{e}");
        assert_has(&e, &parts);
    }
}

/// All the new cards in one deck, for the corruption run.
fn all_cards() -> String {
    let beams = "CBEAM,11,7,1,2,0.,0.,1.,,+\n+,,,0.,0.,0.1\nCBEAM,12,7,2,3,0.,0.,1.\n\
                 CBAR,13,8,3,4,0.,0.,1.\n";
    let props = "PBEAM,7,70,3.0E-3,2.0E-6,8.0E-6,0.,5.0E-6,0.5\n\
                 PBARL,8,70,,I,,,,,+\n+,0.12,0.08,0.06,0.005,0.008,0.006\n";
    let extra = format!(
        "{POD}RBAR,80,4,5,123456\n{}",
        card(
            "CONM1",
            &["96".to_string(), "2".into(), "".into()]
                .into_iter()
                .chain(rigid_matrix(
                    2.0,
                    [0.1, 0.0, 0.0],
                    [[0.1, 0.0, 0.0], [0.0, 0.2, 0.0], [0.0, 0.0, 0.3]]
                ))
                .collect::<Vec<_>>()
        )
    );
    airframe(beams, props, &extra)
}

#[test]
fn the_corruption_deck_imports_and_validates() {
    let m = imported(&all_cards());
    valid(&m);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn corrupted_decks_of_the_new_cards_never_panic(
        edits in proptest::collection::vec(
            (any::<proptest::sample::Index>(), prop_oneof![
                Just(","), Just(""), Just("1"), Just("-"), Just("0."), Just("+"), Just("\n"),
                Just("YES"), Just("1.-4"), Just("GOO"), Just("123"), Just("CBEAM"), Just("PBARL"),
                Just("L"), Just("BOX"), Just("9"), Just("THRU"), Just(" "),
            ]),
            1..6,
        ),
    ) {
        let mut text = all_cards();
        for (at, token) in edits {
            let mut k = at.index(text.len());
            while !text.is_char_boundary(k) {
                k -= 1;
            }
            text.replace_range(k..(k + 1).min(text.len()), token);
        }
        let lines = text.split('\n').count();
        match import(&text, "cards.bdf") {
            Ok(m) => { let _ = m.validate(); }
            Err(e) => {
                let line: usize = e
                    .strip_prefix("cards.bdf:")
                    .and_then(|rest| rest.split(|c: char| !c.is_ascii_digit()).next())
                    .and_then(|n| n.parse().ok())
                    .unwrap_or_else(|| panic!("no file:line in {e}"));
                prop_assert!(line >= 1 && line <= lines, "{e}");
            }
        }
    }
}
