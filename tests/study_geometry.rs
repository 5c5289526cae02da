//! The geometric and rigid design deltas (issue 16, `docs/design-deltas.md`): sweep and dihedral
//! of GBJ's wings against the trigonometry of a turned root-to-tip line, strip normals, a scaled
//! HTP's area (∝ s²), mass and stiffness by its section law, the rigid fuselage against a
//! fuselage 10⁶ times stiffer, the JSON paths of refused deltas, and every delta kind driven by
//! a generic parameter.

use flexloads::analysis::ModelSummary;
use flexloads::model::{Component, Connection, NodeRef, StickModel};
use flexloads::reference::gbj;
use flexloads::structure::{LinearStructure, ModalAnalysis, describe};
use flexloads::study::{
    DeltaError, DeltaOutcome, DeltaTemplate, DesignDelta, SizeLaw, StudyDefinition, apply, plan,
};
use serde_json::{Value, json};

fn component<'a>(m: &'a StickModel, name: &str) -> &'a Component {
    m.components.iter().find(|c| c.name == name).expect(name)
}

fn delta(v: Value) -> DesignDelta {
    serde_json::from_value(v).unwrap_or_else(|e| panic!("delta: {e}"))
}

fn applied(m: &StickModel, d: Value) -> flexloads::study::AppliedModel {
    apply(m, &[delta(d)]).unwrap_or_else(|e| panic!("applies: {e}"))
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn element_lengths(c: &Component) -> Vec<f64> {
    let at = |id: &str| c.nodes.iter().find(|n| n.id == id).unwrap().position;
    c.elements
        .iter()
        .map(|e| norm(sub(at(&e.nodes[1]), at(&e.nodes[0]))))
        .collect()
}

/// Unit normal of each strip of the component's first surface: streamwise chord × span step,
/// oriented upward (or to +y for a vertical surface).
fn strip_normals(c: &Component) -> Vec<[f64; 3]> {
    c.lifting_surfaces[0]
        .stations
        .windows(2)
        .map(|w| {
            let s = sub(w[1].leading_edge, w[0].leading_edge);
            let n = [0.0, -s[2], s[1]]; // e_x × s
            let n = n.map(|x| x / norm(n));
            if n[2] < 0.0 { n.map(|x| -x) } else { n }
        })
        .collect()
}

#[test]
fn swept_wing_tips_follow_the_turned_root_to_tip_line() {
    let base = gbj(1);
    let dl = 10.0_f64;
    let out = applied(
        &base,
        json!({ "kind": "sweep", "components": ["wing_right", "wing_left"], "angle_deg": dl }),
    );
    assert!(out.warnings.is_empty(), "{:?}", out.warnings);
    for (name, side) in [("wing_right", 1.0), ("wing_left", -1.0)] {
        let (b, s) = (component(&base, name), component(&out.model, name));
        let root = b.nodes[0].position;
        let tip0 = b.nodes.last().unwrap().position;
        assert_eq!(s.nodes[0].position, root, "{name}: the root stays");
        // Each point turns in the horizontal plane: its horizontal distance from the root
        // keeps its length, its angle aft of the y axis grows by Δ; z stays.
        let turned = |p: [f64; 3]| {
            let (dx, dy) = (p[0] - root[0], side * (p[1] - root[1]));
            let (rho, phi) = (dx.hypot(dy), dx.atan2(dy));
            let phi = phi + dl.to_radians();
            [
                root[0] + rho * phi.sin(),
                root[1] + side * rho * phi.cos(),
                p[2],
            ]
        };
        for (nb, ns) in b.nodes.iter().zip(&s.nodes) {
            let want = turned(nb.position);
            assert!(
                norm(sub(ns.position, want)) < 1e-12,
                "{name} {}: {:?}",
                nb.id,
                ns.position
            );
        }
        let tip = s.nodes.last().unwrap().position;
        eprintln!("{name}: tip {tip0:?} -> {tip:?}");
        assert!(
            tip[0] - tip0[0] > 2.0,
            "{name}: the tip goes aft by about 14.5·sin 10°"
        );
        for (lb, ls) in element_lengths(b).iter().zip(element_lengths(s)) {
            assert!((lb - ls).abs() < 1e-12 * lb, "beam lengths are kept");
        }
        for (eb, es) in b.elements.iter().zip(&s.elements) {
            let v = eb.orientation;
            let want = turned([root[0] + v[0], root[1] + v[1], v[2]]);
            let want = [want[0] - root[0], want[1] - root[1], want[2]];
            assert!(norm(sub(es.orientation, want)) < 1e-14, "orientation turns");
            assert_eq!(es.section, eb.section, "sections are kept");
        }
        let (sb, ss) = (
            &b.lifting_surfaces[0].stations,
            &s.lifting_surfaces[0].stations,
        );
        // Each station moves with the point of the (straight) beam at its spanwise position
        // η, taken in the y–z plane; the root chord stays on the plane of symmetry.
        let axis = sub(tip0, root);
        for (a, z) in sb.iter().zip(ss) {
            let d = sub(a.leading_edge, root);
            let eta = (d[1] * axis[1] + d[2] * axis[2]) / (axis[1].powi(2) + axis[2].powi(2));
            let q = [0, 1, 2].map(|i| root[i] + eta * axis[i]);
            let want = [0, 1, 2].map(|i| a.leading_edge[i] + turned(q)[i] - q[i]);
            assert!(
                norm(sub(z.leading_edge, want)) < 1e-12,
                "{name}: {:?}",
                z.leading_edge
            );
            assert_eq!(
                (z.chord, z.twist_deg),
                (a.chord, a.twist_deg),
                "streamwise chord kept"
            );
        }
        assert_eq!(
            ss[0].leading_edge, sb[0].leading_edge,
            "the root chord stays"
        );
    }
    // The pair stays mirror images bit for bit.
    let (r, l) = (
        component(&out.model, "wing_right"),
        component(&out.model, "wing_left"),
    );
    for (a, b) in r.nodes.iter().zip(&l.nodes) {
        assert_eq!(a.position, [b.position[0], -b.position[1], b.position[2]]);
    }
    assert!(matches!(
        out.outcomes[0],
        DeltaOutcome::Rotated { components: 2, .. }
    ));
    // The wing's lift slope moves smoothly with the sweep (a root chord pushed across the
    // plane of symmetry gave the vortex lattice overlapping roots: C_Lα = −2.4 at −0.5°).
    let cl_alpha = |deg: f64| {
        let m = applied(
            &base,
            json!({ "kind": "sweep", "components": ["wing_right", "wing_left"], "angle_deg": deg }),
        )
        .model;
        let v = m.validate().expect("valid");
        let s = ModelSummary::compute(&v, 0).expect("summary");
        s.aerodynamics.expect("aerodynamics").cl_alpha
    };
    let c: Vec<f64> = [-2.0, -0.5, 0.0, 0.5, 2.0].map(cl_alpha).to_vec();
    eprintln!("C_Lα at sweep changes −2, −0.5, 0, 0.5, 2°: {c:?}");
    for w in c.windows(2) {
        assert!(
            w[1] < w[0] && w[0] - w[1] < 0.03 * c[2],
            "C_Lα falls slowly with sweep: {c:?}"
        );
    }
    // A zero change leaves every bit.
    let zero = applied(
        &base,
        json!({ "kind": "sweep", "components": ["wing_right"], "angle_deg": 0.0 }),
    );
    assert_eq!(zero.model, apply(&base, &[]).unwrap().model);
}

#[test]
fn dihedral_turns_the_strip_normals_by_the_change() {
    let base = gbj(1);
    let out = applied(
        &base,
        json!({ "kind": "dihedral", "components": ["wing_right", "wing_left", "htp_right",
                "htp_left"], "angle_deg": 4.0 }),
    );
    for name in ["wing_right", "wing_left", "htp_right", "htp_left"] {
        let side = if name.ends_with("right") { 1.0 } else { -1.0 };
        let (b, s) = (component(&base, name), component(&out.model, name));
        // The normal's angle from the vertical in the y–z plane, outboard positive, is the
        // strip's dihedral Γ; it becomes Γ + 4°.
        let gamma = |n: [f64; 3]| (-side * n[1]).atan2(n[2]).to_degrees();
        for (nb, ns) in strip_normals(b).iter().zip(strip_normals(s)) {
            let d = gamma(ns) - gamma(*nb);
            assert!(
                (d - 4.0).abs() < 1e-10,
                "{name}: Γ {} → {}",
                gamma(*nb),
                gamma(ns)
            );
            assert!(
                ns[0].abs() < 1e-15,
                "a streamwise chord keeps the normal in y–z"
            );
        }
        // Every node keeps its x and its distance from the root's x axis.
        let root = b.nodes[0].position;
        for (nb, ns) in b.nodes.iter().zip(&s.nodes) {
            let r = |p: [f64; 3]| (p[1] - root[1]).hypot(p[2] - root[2]);
            assert!((ns.position[0] - nb.position[0]).abs() < 1e-12);
            assert!((r(ns.position) - r(nb.position)).abs() < 1e-12);
        }
    }
    // GBJ's wing tip rises by 14.5·sin 4° (nearly: it starts at a 3° dihedral).
    let (t0, t1) = (
        *component(&base, "wing_right")
            .nodes
            .last()
            .map(|n| &n.position)
            .unwrap(),
        *component(&out.model, "wing_right")
            .nodes
            .last()
            .map(|n| &n.position)
            .unwrap(),
    );
    let (dy, dz) = (t0[1], t0[2] + 1.0);
    let (rho, g) = (dy.hypot(dz), dz.atan2(dy) + 4f64.to_radians());
    assert!((t1[2] - (-1.0 + rho * g.sin())).abs() < 1e-12, "{t1:?}");
}

#[test]
fn scaled_tail_area_mass_and_stiffness_follow_the_law() {
    let base = gbj(1);
    let s = 1.2_f64;
    let area = |c: &Component| -> f64 {
        c.lifting_surfaces[0]
            .stations
            .windows(2)
            .map(|w| {
                let h = (w[1].leading_edge[1] - w[0].leading_edge[1]).abs();
                0.5 * h * (w[0].chord + w[1].chord)
            })
            .sum()
    };
    let mass = |c: &Component| -> f64 {
        c.elements
            .iter()
            .zip(element_lengths(c))
            .map(|(e, l)| (e.section.structural_mass + e.section.nonstructural_mass) * l)
            .sum::<f64>()
            + c.masses.iter().map(|m| m.mass).sum::<f64>()
    };
    for (law, mass_power, ei_power) in [
        (SizeLaw::GeometricSimilarity, 3, 4),
        (SizeLaw::ConstantGauge, 2, 3),
        (SizeLaw::Held, 1, 0),
    ] {
        let out = applied(
            &base,
            json!({ "kind": "scale_surface", "components": ["htp_right", "htp_left"],
                    "factor": s, "section_law": law }),
        );
        for name in ["htp_right", "htp_left"] {
            let (b, c) = (component(&base, name), component(&out.model, name));
            let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
            assert!(rel(area(c), s * s * area(b)) < 1e-12, "{law:?} area ∝ s²");
            assert!(
                rel(mass(c), s.powi(mass_power) * mass(b)) < 1e-12,
                "{law:?} mass"
            );
            let root = b.nodes[0].position;
            let tip = |c: &Component| c.nodes.last().unwrap().position;
            let want = [0, 1, 2].map(|i| root[i] + s * (tip(b)[i] - root[i]));
            assert!(norm(sub(tip(c), want)) < 1e-12);
            for (eb, ec) in b.elements.iter().zip(&c.elements) {
                assert!(rel(ec.section.ei1, s.powi(ei_power) * eb.section.ei1) < 1e-14);
                assert!(rel(ec.section.gj, s.powi(ei_power) * eb.section.gj) < 1e-14);
            }
        }
        if let DeltaOutcome::SurfaceScaled { mass_change, .. } = out.outcomes[0] {
            let both = 2.0 * mass(component(&base, "htp_right"));
            let want = (s.powi(mass_power) - 1.0) * both;
            assert!(
                (mass_change - want).abs() < 1e-9 * both,
                "{law:?}: {mass_change} vs {want}"
            );
        } else {
            panic!("{:?}", out.outcomes[0]);
        }
    }
    // The VTP carries the T-tail's HTP at its tip: scaling it alone warns that those links
    // stretch.
    let vtp = applied(
        &base,
        json!({ "kind": "scale_surface", "components": ["vtp"], "factor": 1.1,
                "section_law": "constant_gauge" }),
    );
    assert_eq!(vtp.warnings.len(), 2, "{:?}", vtp.warnings);
    assert!(
        vtp.warnings[0].contains("htp_right_attachment"),
        "{:?}",
        vtp.warnings
    );
}

/// Elastic frequencies of a model [Hz] and the dominant component of each elastic mode.
fn elastic_modes(m: &StickModel, count: usize) -> Vec<(f64, String)> {
    let v = m.clone().validate().expect("valid");
    let s = LinearStructure::new(&v).expect("structure");
    let modes = ModalAnalysis::default().solve(&s).expect("modes");
    (modes.rigid_body_count..modes.rigid_body_count + count)
        .map(|k| {
            let q: Vec<f64> = (0..modes.shapes.nrows())
                .map(|i| modes.shapes[(i, k)])
                .collect();
            let d = describe(&v, &s, None, &q, false);
            (modes.omega[k] / std::f64::consts::TAU, d.component)
        })
        .collect()
}

#[test]
fn a_rigid_fuselage_has_the_modes_of_a_very_stiff_one() {
    let base = gbj(1);
    let rigid = applied(
        &base,
        json!({ "kind": "make_rigid", "components": ["fuselage"], "rigid": 1 }),
    );
    let DeltaOutcome::MadeRigid { links, masters } = &rigid.outcomes[0] else {
        panic!("{:?}", rigid.outcomes[0]);
    };
    assert_eq!(*links, component(&base, "fuselage").nodes.len() - 1);
    eprintln!("rigid fuselage: master node {masters:?}");
    let mp = |m: &StickModel| {
        LinearStructure::new(&m.clone().validate().unwrap())
            .unwrap()
            .mass_properties()
    };
    let (a, b) = (mp(&base), mp(&rigid.model));
    assert!((a.mass - b.mass).abs() < 1e-12 * a.mass && (a.cg - b.cg).norm() < 1e-12);
    // The same fuselage with EA, GJ, EI₁, EI₂ × 10⁶: its own modes rise 1000-fold, and the
    // others' frequencies differ from the rigid ones by O((ω/ω_f)²·10⁻⁶) ≲ 10⁻⁶.
    let mut stiff = base.clone();
    for e in &mut stiff.components[0].elements {
        for p in [
            &mut e.section.ea,
            &mut e.section.gj,
            &mut e.section.ei1,
            &mut e.section.ei2,
        ] {
            *p *= 1e6;
        }
    }
    let n = 12;
    let (flexible, rigid_modes, stiff_modes) = (
        elastic_modes(&base, n),
        elastic_modes(&rigid.model, n),
        elastic_modes(&stiff, n),
    );
    let mut worst: f64 = 0.0;
    for ((fr, cr), (fs, _)) in rigid_modes.iter().zip(&stiff_modes) {
        worst = worst.max((fr - fs).abs() / fs);
        assert_ne!(cr, "fuselage", "no fuselage mode is left at {fr} Hz");
    }
    eprintln!(
        "flexible {flexible:?}\nrigid {rigid_modes:?}\nlargest relative difference rigid vs 1e6·EI: {worst:e}"
    );
    assert!(worst < 1e-5, "{worst:e}");
    assert!(
        flexible.iter().any(|(_, c)| c == "fuselage"),
        "the flexible GBJ has a fuselage mode among its first {n}"
    );
    // rigid = 0 leaves every bit; other values are refused at their field.
    let flexible_model = applied(
        &base,
        json!({ "kind": "make_rigid", "components": ["fuselage"], "rigid": 0 }),
    );
    assert_eq!(flexible_model.model, apply(&base, &[]).unwrap().model);
    let half = apply(
        &base,
        &[delta(
            json!({ "kind": "make_rigid", "components": ["fuselage"], "rigid": 0.5 }),
        )],
    )
    .unwrap_err();
    assert_eq!(half.path("$.deltas").as_deref(), Some("$.deltas[0].rigid"));
    // A wing on its attachment: its root follows the fuselage and becomes its master.
    let wing = applied(
        &base,
        json!({ "kind": "make_rigid", "components": ["wing_right"], "rigid": 1 }),
    );
    assert!(
        matches!(&wing.outcomes[0], DeltaOutcome::MadeRigid { masters, .. } if masters[0] == "n000")
    );
    assert!(
        wing.warnings.iter().any(|w| w.contains("wing_root_right")),
        "{:?}",
        wing.warnings
    );
}

#[test]
fn refused_geometric_deltas_name_their_field() {
    let base = gbj(1);
    let cases = [
        (
            json!({ "kind": "sweep", "components": ["wing_right", "fuselage"], "angle_deg": 5 }),
            "$.deltas[0].components[1]",
            "no lifting surface",
        ),
        (
            json!({ "kind": "dihedral", "components": ["vtp"], "angle_deg": 5 }),
            "$.deltas[0].components[0]",
            "spanning sideways",
        ),
        (
            json!({ "kind": "sweep", "components": ["wing_right"], "angle_deg": 50 }),
            "$.deltas[0].angle_deg",
            "±45",
        ),
        (
            json!({ "kind": "scale_surface", "components": ["engine_left"], "factor": 1.1,
                 "section_law": "held" }),
            "$.deltas[0].components[0]",
            "no lifting surface",
        ),
        (
            json!({ "kind": "scale_surface", "components": ["vtp"], "factor": 0,
                 "section_law": "held" }),
            "$.deltas[0].factor",
            "0 < s ≤ 10",
        ),
        (
            json!({ "kind": "sweep", "components": ["wing"], "angle_deg": 5 }),
            "$.deltas[0]",
            "unknown component",
        ),
    ];
    for (d, path, words) in cases {
        let e: DeltaError = apply(&base, &[delta(d.clone())]).expect_err("refused");
        assert_eq!(e.path("$.deltas").as_deref(), Some(path), "{d}: {e}");
        assert!(e.to_string().contains(words), "{d}: {e}");
    }
    // A fuselage whose two ends already follow other components cannot follow one master.
    let mut held = gbj(1);
    let link = |name: &str, master: (&str, &str), slave: &str| Connection {
        name: name.into(),
        kind: Default::default(),
        master: NodeRef {
            component: master.0.into(),
            node: master.1.into(),
        },
        slave: NodeRef {
            component: "fuselage".into(),
            node: slave.into(),
        },
    };
    held.connections
        .push(link("tail_strut", ("vtp", "n004"), "x30"));
    held.connections
        .push(link("nose_strut", ("engine_right", "cg"), "x00"));
    let rigid =
        delta(json!({ "kind": "make_rigid", "components": ["vtp", "fuselage"], "rigid": 1 }));
    let e = apply(&held, &[rigid]).expect_err("two dependent nodes");
    assert_eq!(
        e.path("$.deltas").as_deref(),
        Some("$.deltas[0].components[1]"),
        "{e}"
    );
    assert!(e.to_string().contains("\"x00\" and \"x30\""), "{e}");
}

/// The numeric field(s) of every kind; a new kind fails to compile here until it is listed.
fn driven(d: &DesignDelta) -> Vec<f64> {
    match d {
        DesignDelta::WingStiffness { normalised_i11, .. } => vec![*normalised_i11],
        DesignDelta::Translate { offset, .. }
        | DesignDelta::TranslateSymmetric { offset, .. }
        | DesignDelta::MoveMass { offset, .. } => offset.to_vec(),
        DesignDelta::ScaleMass { factor, .. }
        | DesignDelta::ScaleSection { factor, .. }
        | DesignDelta::ScaleSurface { factor, .. } => vec![*factor],
        DesignDelta::ScaleSectionSpan {
            factor, span_range, ..
        } => vec![*factor, span_range[0], span_range[1]],
        DesignDelta::Sweep { angle_deg, .. } | DesignDelta::Dihedral { angle_deg, .. } => {
            vec![*angle_deg]
        }
        DesignDelta::MakeRigid { rigid, .. } => vec![*rigid],
    }
}

#[test]
fn every_delta_kind_is_driven_by_a_generic_parameter() {
    let x = json!({ "a": 0, "b": 1 });
    let one_plus = json!({ "a": 1, "b": 1 });
    let templates = json!([
        { "kind": "wing_stiffness", "normalised_i11": { "a": 1, "b": -0.1 } },
        { "kind": "translate", "components": ["vtp"], "offset": [x, x, x] },
        { "kind": "translate_symmetric", "components": ["engine_right", "engine_left"],
          "offset": [x, x, x] },
        { "kind": "scale_mass", "component": "engine_right", "factor": one_plus },
        { "kind": "move_mass", "component": "fuselage", "mass": "m_x12", "offset": [x, x, x] },
        { "kind": "scale_section", "components": ["wing_right"], "property": "gj",
          "factor": one_plus },
        { "kind": "scale_section", "components": ["wing_right"], "property": "ei1",
          "factor": one_plus, "span_range": [{ "a": 0, "b": 0.1 }, { "a": 0.5, "b": 0.1 }] },
        { "kind": "sweep", "components": ["wing_right"], "angle_deg": x },
        { "kind": "dihedral", "components": ["htp_left"], "angle_deg": x },
        { "kind": "scale_surface", "components": ["vtp"], "factor": one_plus,
          "section_law": "geometric_similarity" },
        { "kind": "make_rigid", "components": ["fuselage"], "rigid": x }
    ]);
    let templates: Vec<DeltaTemplate> = serde_json::from_value(templates).unwrap();
    let base = gbj(1);
    let unchanged = apply(&base, &[]).unwrap().model;
    let mut kinds = std::collections::BTreeSet::new();
    for t in &templates {
        let (d0, d1) = (t.at(0.0), t.at(1.0));
        assert!(
            driven(&d0).iter().zip(driven(&d1)).all(|(a, b)| *a != b),
            "{t:?}"
        );
        let a = apply(&base, &[d1]).unwrap_or_else(|e| panic!("{}: {e}", t.kind()));
        assert_ne!(
            a.model,
            unchanged,
            "{} at x = 1 changes the model",
            t.kind()
        );
        kinds.insert(t.kind());
    }
    assert_eq!(kinds.len(), 10, "{kinds:?}");
    // And in a study: a generic parameter of the new kinds plans on GBJ.
    let study = StudyDefinition::from_json(
        &json!({
            "schema": "flexloads/study/1", "model": "gbj.json",
            "parameters": [{ "name": "tail_size", "unit": "-", "baseline": 1.0, "lower": 0.9,
                "upper": 1.1, "step": 0.1, "scheme": "central",
                "deltas": [{ "kind": "scale_surface", "components": ["htp_right", "htp_left"],
                             "factor": x, "section_law": "constant_gauge" }] },
                { "name": "rigid_fuselage", "unit": "-", "baseline": 0.0, "lower": 0.0,
                  "upper": 1.0, "step": 1.0, "scheme": "forward",
                  "deltas": [{ "kind": "make_rigid", "components": ["fuselage"], "rigid": x }] }],
            "flight": { "density": 1.225, "airspeed": 140.0 },
            "gusts": [{ "u_ds": 24.05, "gradient": 15.24 }]
        })
        .to_string(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let p = plan(&study, &base).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(p.design_points.len(), 4, "baseline shared");
    assert!(p.parameters.iter().all(|q| q.warnings.is_empty()));
}
