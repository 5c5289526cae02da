//! Design deltas (DESIGN §8, paper §II.B Eq. 2–6): box rule against a hand calculation, solved
//! Î₁₁, translations, mass and section scaling, composition and typed errors.

mod common;

use common::{cantilever, rel};
use flexloads::model::{Component, Section, StickModel, ThinWalledBox};
use flexloads::reference::gbj;
use flexloads::structure::{LinearStructure, MassProperties};
use flexloads::study::{
    AppliedModel, DeltaError, DeltaOutcome, DesignDelta, Parameter, SectionProperty,
    StiffnessOutcome, apply,
};

fn mass_properties(model: &StickModel) -> MassProperties {
    let v = model.clone().validate().expect("valid model");
    LinearStructure::new(&v)
        .expect("structure")
        .mass_properties()
}

fn applied(model: &StickModel, deltas: &[DesignDelta]) -> AppliedModel {
    apply(model, deltas).unwrap_or_else(|e| panic!("deltas apply: {e}"))
}

fn component<'a>(m: &'a StickModel, name: &str) -> &'a Component {
    m.components.iter().find(|c| c.name == name).expect(name)
}

fn node(m: &StickModel, comp: &str, id: &str) -> [f64; 3] {
    component(m, comp)
        .nodes
        .iter()
        .find(|n| n.id == id)
        .expect(id)
        .position
}

/// Sections of component `c` in models `a` and `b`, element by element.
fn sections<'a>(a: &'a StickModel, b: &'a StickModel, c: &str) -> Vec<(&'a Section, &'a Section)> {
    let (ca, cb) = (component(a, c), component(b, c));
    ca.elements
        .iter()
        .zip(&cb.elements)
        .map(|(x, y)| (&x.section, &y.section))
        .collect()
}

fn height(s: &Section) -> f64 {
    s.thin_walled_box.as_ref().map_or(f64::NAN, |b| b.height)
}

/// Element lengths of a component in element order.
fn lengths(c: &Component) -> Vec<f64> {
    let pos = |id: &str| c.nodes.iter().find(|n| n.id == id).unwrap().position;
    c.elements
        .iter()
        .map(|e| {
            let (a, b) = (pos(&e.nodes[0]), pos(&e.nodes[1]));
            ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt()
        })
        .collect()
}

/// Σ P·L over the elements of the components, for a section property P.
fn weighted(m: &StickModel, comps: &[&str], p: impl Fn(&Section) -> f64) -> f64 {
    comps
        .iter()
        .map(|name| {
            let c = component(m, name);
            c.elements
                .iter()
                .zip(lengths(c))
                .map(|(e, l)| p(&e.section) * l)
                .sum::<f64>()
        })
        .sum()
}

/// Mass of one component from the model: Σ (m_s + m_ns)·L + lumped masses.
fn component_mass(m: &StickModel, name: &str) -> f64 {
    let c = component(m, name);
    weighted(m, &[name], |s| s.structural_mass + s.nonstructural_mass)
        + c.masses.iter().map(|lm| lm.mass).sum::<f64>()
}

fn stiffness_outcome(a: &AppliedModel) -> &StiffnessOutcome {
    match &a.outcomes[0] {
        DeltaOutcome::WingStiffness(o) => o,
        other => panic!("expected a stiffness outcome, got {other:?}"),
    }
}

/// A delta from its JSON form (the service's input).
fn json(text: &str) -> DesignDelta {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{text}: {e}"))
}

fn scale_section(components: &[&str], property: SectionProperty, factor: f64) -> DesignDelta {
    DesignDelta::ScaleSection {
        components: components.iter().map(|c| c.to_string()).collect(),
        property,
        factor,
    }
}

const WINGS: [&str; 2] = ["wing_right", "wing_left"];

/// GBJ wing root box (docs/reference-aircraft.md, η = 0): a = 2.250 m, b = 0.550 m, t = 9 mm.
fn root_box() -> ThinWalledBox {
    ThinWalledBox {
        width: 2.25,
        height: 0.55,
        wall: 0.009,
        youngs_modulus: 71e9,
        shear_modulus: 27e9,
    }
}

/// Hand calculation, b halved to 0.275 m (paper Eq. 2–5):
/// A  = 2t(a+b)          = 0.018·2.525                 = 0.04545 m²     (base 0.0504)
/// I₁ = t b²(b+3a)/6     = 0.009·0.075625·7.025/6      = 7.968984375e-4 (base 3.312375e-3)
/// I₂ = t a²(a+3b)/6     = 0.009·5.0625·3.075/6        = 2.335078125e-2 (base 2.9615625e-2)
/// J  = 2t a²b²/(a+b)    = 0.018·5.0625·0.075625/2.525 = 2.72923886e-3  (base 9.84475446e-3)
#[test]
fn box_rule_with_halved_height_matches_the_hand_calculation() {
    let (a0, i10, i20, j0) = (0.0504, 3.312375e-3, 2.9615625e-2, 0.0275653125 / 2.8);
    let (a1, i11, i21, j1) = (
        0.04545,
        7.968984375e-4,
        2.335078125e-2,
        0.006891328125 / 2.525,
    );
    let half = ThinWalledBox {
        height: 0.275,
        ..root_box()
    }
    .properties();
    let base = root_box().properties();
    for (got, want) in [
        (base.area, a0),
        (base.i1, i10),
        (base.i2, i20),
        (base.j, j0),
        (half.area, a1),
        (half.i1, i11),
        (half.i2, i21),
        (half.j, j1),
    ] {
        assert!(rel(got, want) < 1e-14, "{got} vs {want}");
    }

    // One element with the root table values; requesting Î₁₁ = I₁(b/2)/I₁(b) must give β = ½.
    let (ms, mns, chord) = (225.8, 426.0, 5.0);
    let mut sec = common::section(3.578e9, 2.658e8, 2.352e8, 2.103e9, ms, 0.0);
    sec.nonstructural_mass = mns;
    sec.torsional_inertia = (ms + mns) * (0.25 * chord) * (0.25 * chord);
    sec.ga1 = Some(1.0e9);
    sec.ga2 = Some(2.0e9);
    sec.thin_walled_box = Some(root_box());
    let model = cantilever(1, 1.45, [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], sec.clone());
    let delta = DesignDelta::WingStiffness {
        components: vec![],
        normalised_i11: i11 / i10,
    };
    let out = applied(&model, &[delta]);
    let o = stiffness_outcome(&out);
    assert!((o.height_ratio - 0.5).abs() < 1e-15, "β {}", o.height_ratio);
    let s = &out.model.components[0].elements[0].section;
    assert!(rel(s.ea, 3.578e9 * a1 / a0) < 1e-14);
    assert!(rel(s.ei1, 2.352e8 * i11 / i10) < 1e-14);
    assert!(rel(s.ei2, 2.103e9 * i21 / i20) < 1e-14);
    assert!(rel(s.gj, 2.658e8 * j1 / j0) < 1e-14);
    // Eq. 6: structural mass with A; non-structural unchanged; I_θ keeps its ratio to the mass.
    assert!(rel(s.structural_mass, ms * a1 / a0) < 1e-14);
    assert_eq!(s.nonstructural_mass, mns);
    let expected_inertia = (ms * a1 / a0 + mns) * 1.25 * 1.25;
    assert!(rel(s.torsional_inertia, expected_inertia) < 1e-14);
    assert!(rel(s.ga1.unwrap(), 0.5e9) < 1e-15, "web shear area ∝ b");
    assert_eq!(s.ga2, Some(2.0e9), "cover shear area unchanged");
    assert!(rel(s.thin_walled_box.as_ref().unwrap().height, 0.275) < 1e-15);
    assert!(out.warnings.is_empty(), "{:?}", out.warnings);
}

#[test]
fn gbj_stiffness_targets_are_solved_and_reproduced() {
    let base = gbj(1);
    let ei1_base = weighted(&base, &WINGS, |s| s.ei1);
    let mass_base = mass_properties(&base).mass;
    for target in [0.25, 0.5, 0.55, 0.75, 1.0] {
        let out = applied(&base, &Parameter::WingStiffness.deltas(target));
        let o = stiffness_outcome(&out);
        let achieved = weighted(&out.model, &WINGS, |s| s.ei1) / ei1_base;
        assert!(rel(achieved, target) < 1e-12, "Î₁₁ {achieved} for {target}");
        assert!(rel(o.normalised_i11, target) < 1e-12);
        // One β for every wing element's box height.
        for w in WINGS {
            for (s0, s1) in sections(&base, &out.model, w) {
                assert!(rel(height(s1), height(s0) * o.height_ratio) < 1e-15);
            }
        }
        let dm = mass_properties(&out.model).mass - mass_base;
        println!(
            "Î₁₁ {target:.2}: β {:.6}, wing structural mass {:.1} kg → Δ {:+.1} kg \
             (model Δm {dm:+.1} kg), EI2 ratio {:.4}, GJ ratio {:.4}, EA ratio {:.4}",
            o.height_ratio,
            o.base_structural_mass,
            o.structural_mass_change,
            o.normalised_ei2,
            o.normalised_gj,
            o.normalised_ea
        );
        assert!((dm - o.structural_mass_change).abs() < 1e-9 * mass_base);
        // Fig. 2 trend: in-plane and torsional stiffness and mass fall more slowly than Î₁₁.
        if target < 1.0 {
            assert!(o.normalised_gj > target && o.normalised_ei2 > o.normalised_gj);
            assert!(o.structural_mass_change < 0.0);
        }
    }
}

#[test]
fn baseline_values_leave_the_model_bit_identical() {
    let base = gbj(2);
    let text = serde_json::to_string(&base).unwrap();
    for p in [
        Parameter::WingStiffness,
        Parameter::WingPosition,
        Parameter::TailPosition,
        Parameter::EnginePositionX,
        Parameter::EnginePositionY,
        Parameter::EngineMass,
    ] {
        let out = applied(&base, &p.deltas(p.baseline()));
        assert_eq!(out.model, base, "{p:?}");
        assert_eq!(serde_json::to_string(&out.model).unwrap(), text, "{p:?}");
    }
    let out = applied(&base, &Parameter::WingStiffness.deltas(1.0));
    assert_eq!(stiffness_outcome(&out).height_ratio, 1.0);
}

/// Paper Eq. 6: M_new = M_base·A_new/A_base per element; the model's mass change is the wing
/// structural-mass change and nothing else.
#[test]
fn structural_mass_scales_with_the_box_area() {
    let base = gbj(1);
    let out = applied(&base, &Parameter::WingStiffness.deltas(0.5));
    let mut expected_change = 0.0;
    for w in WINGS {
        let (c0, c1) = (component(&base, w), component(&out.model, w));
        for ((e0, e1), l) in c0.elements.iter().zip(&c1.elements).zip(lengths(c0)) {
            let (s0, s1) = (&e0.section, &e1.section);
            let area_ratio = s1.thin_walled_box.as_ref().unwrap().properties().area
                / s0.thin_walled_box.as_ref().unwrap().properties().area;
            assert!(rel(s1.structural_mass, s0.structural_mass * area_ratio) < 1e-14);
            assert_eq!(s1.nonstructural_mass, s0.nonstructural_mass);
            assert_eq!(s1.cg_offset, s0.cg_offset);
            expected_change += s0.structural_mass * (area_ratio - 1.0) * l;
        }
    }
    let dm = mass_properties(&out.model).mass - mass_properties(&base).mass;
    println!("Î₁₁ 0.5: both wings Δm {dm:.2} kg (expected {expected_change:.2} kg)");
    assert!(rel(dm, expected_change) < 1e-9);
    for c in ["fuselage", "vtp", "htp_right", "engine_left"] {
        assert_eq!(component(&out.model, c), component(&base, c));
    }
}

#[test]
fn translated_wing_keeps_mass_and_stiffness_and_moves_the_cg() {
    let base = gbj(1);
    let dx = 0.127;
    let out = applied(&base, &Parameter::WingPosition.deltas(dx));
    let (p0, p1) = (mass_properties(&base), mass_properties(&out.model));
    assert!(rel(p1.mass, p0.mass) < 1e-13);
    for (c0, c1) in base.components.iter().zip(&out.model.components) {
        for (e0, e1) in c0.elements.iter().zip(&c1.elements) {
            assert_eq!(e0.section, e1.section);
            assert_eq!(e0.orientation, e1.orientation);
        }
        assert_eq!(c0.masses, c1.masses);
    }
    let m_wings: f64 = WINGS.iter().map(|w| component_mass(&base, w)).sum();
    let expected = m_wings * dx / p0.mass;
    let shift = p1.cg - p0.cg;
    println!(
        "wing Δx {dx}: wings {m_wings:.1} kg of {:.1} kg, ΔCG {shift:?}",
        p0.mass
    );
    assert!(
        (shift.x - expected).abs() < 1e-9,
        "{} vs {expected}",
        shift.x
    );
    assert!(shift.y.abs() < 1e-12 && shift.z.abs() < 1e-12);
    // Re-attached to the same fuselage node: the link offset grows by Δx.
    assert_eq!(out.model.connections, base.connections);
    assert_eq!(node(&out.model, "fuselage", "x14"), [14.0, 0.0, 0.0]);
    let root = node(&out.model, "wing_right", "n000");
    assert!((root[0] - node(&base, "wing_right", "n000")[0] - dx).abs() < 1e-14);
    let st = &component(&out.model, "wing_left").lifting_surfaces[0].stations[3];
    let st0 = &component(&base, "wing_left").lifting_surfaces[0].stations[3];
    assert!((st.leading_edge[0] - st0.leading_edge[0] - dx).abs() < 1e-14);
    assert!(
        matches!(out.outcomes[0], DeltaOutcome::Translated { moved_mass } if rel(moved_mass, m_wings) < 1e-14)
    );
}

#[test]
fn tail_translation_keeps_the_links_inside_the_group() {
    let base = gbj(1);
    let dx = -0.254;
    let out = applied(&base, &Parameter::TailPosition.deltas(dx));
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let tip = component(&base, "vtp").nodes.last().unwrap().id.clone();
    for htp in ["htp_right", "htp_left"] {
        let link0 = sub(node(&base, htp, "n000"), node(&base, "vtp", &tip));
        let link1 = sub(node(&out.model, htp, "n000"), node(&out.model, "vtp", &tip));
        for k in 0..3 {
            assert!((link1[k] - link0[k]).abs() < 1e-14);
        }
    }
    let fin0 = sub(node(&base, "vtp", "n000"), node(&base, "fuselage", "x26"));
    let fin1 = sub(
        node(&out.model, "vtp", "n000"),
        node(&out.model, "fuselage", "x26"),
    );
    assert!((fin1[0] - fin0[0] - dx).abs() < 1e-14);
    let (p0, p1) = (mass_properties(&base), mass_properties(&out.model));
    let m_tail: f64 = ["vtp", "htp_right", "htp_left"]
        .iter()
        .map(|c| component_mass(&base, c))
        .sum();
    assert!(((p1.cg - p0.cg).x - m_tail * dx / p0.mass).abs() < 1e-9);
}

#[test]
fn symmetric_engine_translation_keeps_the_aircraft_symmetric() {
    let base = gbj(1);
    let dy = 0.127;
    let out = applied(&base, &Parameter::EnginePositionY.deltas(dy));
    let (r, l) = (
        node(&out.model, "engine_right", "cg"),
        node(&out.model, "engine_left", "cg"),
    );
    assert!((r[1] - 2.3 - dy).abs() < 1e-15);
    assert_eq!(l, [r[0], -r[1], r[2]], "exact mirror image");
    for (right, left) in [
        ("wing_right", "wing_left"),
        ("htp_right", "htp_left"),
        ("engine_right", "engine_left"),
    ] {
        for (nr, nl) in component(&out.model, right)
            .nodes
            .iter()
            .zip(&component(&out.model, left).nodes)
        {
            let (p, q) = (nr.position, nl.position);
            assert_eq!([p[0], p[1], p[2]], [q[0], -q[1], q[2]], "{right}/{left}");
        }
    }
    let p = mass_properties(&out.model);
    assert!(p.cg.y.abs() < 1e-12, "CG y {}", p.cg.y);
    let scale = p.inertia.amax();
    assert!(p.inertia[(0, 1)].abs() < 1e-12 * scale && p.inertia[(1, 2)].abs() < 1e-12 * scale);
    // Outboard by dy raises I_xx by 2·m_e·((y+dy)² − y²) (the engines' own CG offsets are 0).
    let di = p.inertia[(0, 0)] - mass_properties(&base).inertia[(0, 0)];
    let expected = 2.0 * 1650.0 * ((2.3 + dy) * (2.3 + dy) - 2.3 * 2.3);
    assert!(rel(di, expected) < 1e-9, "ΔI_xx {di} vs {expected}");
}

#[test]
fn engine_mass_scaling_changes_the_total_mass_by_the_expected_amount() {
    let base = gbj(1);
    let p0 = mass_properties(&base);
    let out = applied(&base, &Parameter::EngineMass.deltas(0.05));
    let p1 = mass_properties(&out.model);
    let dm = 0.05 * 2.0 * 1650.0;
    assert!(
        (p1.mass - p0.mass - dm).abs() < 1e-9,
        "Δm {}",
        p1.mass - p0.mass
    );
    // Engines at x = 23.5: the CG moves towards them.
    let cg_x = (p0.mass * p0.cg.x + dm * 23.5) / (p0.mass + dm);
    assert!((p1.cg.x - cg_x).abs() < 1e-9);
    let total: f64 = out
        .outcomes
        .iter()
        .map(|o| match o {
            DeltaOutcome::MassScaled { mass_change } => *mass_change,
            _ => 0.0,
        })
        .sum();
    assert!((total - dm).abs() < 1e-9);
    let e = &component(&out.model, "engine_right").masses[0];
    assert!(rel(e.mass, 1732.5) < 1e-15 && rel(e.inertia[1][1], 945.0) < 1e-15);
    // Naming the lumped mass gives the same model as scaling all of the engine.
    let named: Vec<DesignDelta> = ["engine_right", "engine_left"]
        .into_iter()
        .map(|c| DesignDelta::ScaleMass {
            component: c.into(),
            mass: Some("m_cg".into()),
            factor: 1.05,
        })
        .collect();
    assert_eq!(applied(&base, &named).model, out.model);
}

#[test]
fn scale_section_multiplies_one_property_of_the_components() {
    let base = gbj(1);
    let out = applied(
        &base,
        &[scale_section(&["fuselage"], SectionProperty::Ei2, 1.2)],
    );
    for (s0, s1) in sections(&base, &out.model, "fuselage") {
        assert_eq!(s1.ei2, s0.ei2 * 1.2);
        let mut rest = s1.clone();
        rest.ei2 = s0.ei2;
        assert_eq!(&rest, s0);
    }
    assert!(matches!(
        out.outcomes[0],
        DeltaOutcome::SectionScaled { elements: 15 }
    ));
    // Removing the fuel (non-structural mass × 0) is a valid design.
    let fuel = scale_section(&WINGS, SectionProperty::NonstructuralMass, 0.0);
    let dry = applied(&base, &[fuel]);
    let m_fuel = weighted(&base, &WINGS, |s| s.nonstructural_mass);
    let dm = mass_properties(&base).mass - mass_properties(&dry.model).mass;
    assert!(rel(dm, m_fuel) < 1e-12);
    // The GBJ has no shear stiffness to scale.
    let ga = scale_section(&["vtp"], SectionProperty::Ga1, 2.0);
    assert!(matches!(
        apply(&base, &[ga]),
        Err(DeltaError::PropertyAbsent {
            delta: 0,
            property: "ga1"
        })
    ));
}

#[test]
fn deltas_compose_in_order() {
    let base = gbj(1);
    let translate = Parameter::WingPosition.deltas(0.0762).remove(0);
    let engines = Parameter::EngineMass.deltas(-0.03);
    let stiffness = Parameter::WingStiffness.deltas(0.625).remove(0);
    let tail = Parameter::TailPosition.deltas(0.1524).remove(0);
    // Translation and mass scaling touch different fields: they commute exactly.
    let ab: Vec<DesignDelta> = [vec![translate.clone()], engines.clone()].concat();
    let ba: Vec<DesignDelta> = [engines.clone(), vec![translate.clone()]].concat();
    assert_eq!(applied(&base, &ab).model, applied(&base, &ba).model);
    // Stiffness and translation commute up to the round-off of the element lengths.
    let st = applied(&base, &[stiffness.clone(), translate.clone()]).model;
    let ts = applied(&base, &[translate.clone(), stiffness.clone()]).model;
    for w in WINGS {
        for (a, b) in sections(&st, &ts, w) {
            assert!(rel(a.ei1, b.ei1) < 1e-12);
            assert!(rel(a.structural_mass, b.structural_mass) < 1e-12);
        }
    }
    // The composed model carries every change.
    let all = applied(
        &base,
        &[[stiffness, translate, tail].to_vec(), engines].concat(),
    );
    assert_eq!(all.outcomes.len(), 5);
    let o = stiffness_outcome(&all);
    let p = mass_properties(&all.model);
    let p0 = mass_properties(&base);
    let dm = o.structural_mass_change - 0.03 * 2.0 * 1650.0;
    assert!((p.mass - p0.mass - dm).abs() < 1e-9 * p0.mass);
    // Scaling by 2 and then by ½ restores the model exactly.
    let scale = |f: f64| scale_section(&["vtp", "htp_left"], SectionProperty::Gj, f);
    assert_eq!(applied(&base, &[scale(2.0), scale(0.5)]).model, base);
}

#[test]
fn invalid_deltas_are_errors_naming_the_delta() {
    let base = gbj(1);
    let ok = Parameter::WingPosition.deltas(0.0254).remove(0);
    // A zero bending stiffness fails validation after the second delta.
    let zero = scale_section(&["fuselage"], SectionProperty::Ei1, 0.0);
    let err = apply(&base, &[ok.clone(), zero]).unwrap_err();
    println!("{err}");
    assert_eq!(err.delta(), Some(1));
    assert_eq!(err.path("$.deltas").as_deref(), Some("$.deltas[1]"));
    assert!(err.to_string().contains("delta 1"));
    let DeltaError::MakesModelInvalid { issues, .. } = &err else {
        panic!("{err:?}");
    };
    assert!(issues.iter().all(|i| i.code == "non_positive_stiffness"));
    assert_eq!(issues[0].path, "$.components[0].elements[0].section.ei1");
    // A translation out of the admissible coordinate range.
    let far = json(r#"{"kind": "translate", "components": ["wing_left"], "offset": [0, -2e5, 0]}"#);
    match apply(&base, &[far]) {
        Err(DeltaError::MakesModelInvalid { delta: 0, issues }) => {
            assert!(issues.iter().any(|i| i.code == "position_out_of_range"))
        }
        other => panic!("{other:?}"),
    }
    // Typed errors before anything is changed.
    let negative = json(r#"{"kind": "scale_mass", "component": "engine_left", "factor": -1}"#);
    let infinite = DesignDelta::Translate {
        components: vec!["vtp".into()],
        offset: [f64::INFINITY, 0.0, 0.0],
    };
    let mut cases = vec![
        (negative, "factor"),
        (
            scale_section(&["vtp"], SectionProperty::Ea, f64::NAN),
            "factor",
        ),
        (infinite, "offset"),
    ];
    for v in [0.0, -0.5, 1.6, f64::NAN] {
        cases.push((
            Parameter::WingStiffness.deltas(v).remove(0),
            "normalised_i11",
        ));
    }
    for (delta, field) in cases {
        match apply(&base, &[ok.clone(), ok.clone(), delta.clone()]) {
            Err(DeltaError::InvalidValue {
                delta: 2, field: f, ..
            }) => assert_eq!(f, field),
            other => panic!("{delta:?}: {other:?}"),
        }
    }
    let unknown = json(
        r#"{"kind": "translate", "components": ["wing_right", "canard"], "offset": [0.1, 0, 0]}"#,
    );
    let canard = DeltaError::UnknownComponent {
        delta: 1,
        name: "canard".into(),
    };
    assert_eq!(apply(&base, &[ok.clone(), unknown]), Err(canard));
    let twice = json(
        r#"{"kind": "translate_symmetric", "components": ["engine_right", "engine_right"], "offset": [0, 0.1, 0]}"#,
    );
    let no_mass = json(
        r#"{"kind": "scale_mass", "component": "engine_right", "mass": "fan", "factor": 1.1}"#,
    );
    let no_beam =
        json(r#"{"kind": "wing_stiffness", "components": ["engine_left"], "normalised_i11": 0.5}"#);
    let results = [twice, no_mass, no_beam].map(|d| apply(&base, &[d]));
    assert!(matches!(
        results[0],
        Err(DeltaError::DuplicateComponent { delta: 0, .. })
    ));
    assert!(matches!(
        results[1],
        Err(DeltaError::UnknownMass { delta: 0, .. })
    ));
    assert!(matches!(
        results[2],
        Err(DeltaError::EmptySelection { delta: 0, .. })
    ));
    let mut broken = base.clone();
    broken.components[1].elements[0].section.ea = -1.0;
    let err = apply(&broken, &[ok]).unwrap_err();
    assert!(matches!(err, DeltaError::BaselineInvalid { .. }) && err.delta().is_none());
}

#[test]
fn missing_boxes_are_fitted_and_reported() {
    let boxed = gbj(1);
    let mut bare = boxed.clone();
    for e in &mut bare.components[1].elements {
        e.section.thin_walled_box = None;
    }
    let delta = DesignDelta::WingStiffness {
        components: vec!["wing_right".into()],
        normalised_i11: 0.6,
    };
    let out = applied(&bare, std::slice::from_ref(&delta));
    let o = stiffness_outcome(&out);
    assert_eq!(o.fitted_boxes, 10);
    assert!(rel(o.normalised_i11, 0.6) < 1e-12);
    assert_eq!(out.warnings.len(), 1);
    assert!(out.warnings[0].contains("fitted") && out.warnings[0].contains("aluminium"));
    // The fitted boxes agree with the tabulated ones to the table's rounding.
    let reference = applied(&boxed, &[delta]);
    let r = stiffness_outcome(&reference);
    assert!(rel(o.height_ratio, r.height_ratio) < 2e-3);
    for (a, b) in sections(&out.model, &reference.model, "wing_right") {
        assert!(rel(a.ei2, b.ei2) < 2e-3);
        assert!(rel(a.structural_mass, b.structural_mass) < 2e-3);
        // The rows interpolate EI linearly (and round it), not the box: heights within 3 %.
        assert!(rel(height(a), height(b)) < 3e-2);
    }
    // At Î₁₁ = 1 the fitted box is recorded and nothing else changes.
    let same = applied(&bare, &Parameter::WingStiffness.deltas(1.0));
    for (a, b) in sections(&bare, &same.model, "wing_right") {
        let mut s = b.clone();
        s.thin_walled_box = None;
        assert_eq!(&s, a);
    }
}
