//! Nastran deck → stick model: beam planes on a cantilever, RBE2 → connections, CONM2 placement,
//! the mapping document's errors, refusals with file/line/card, and the DC-3 of DLR's Loads
//! Kernel (mass and CG against the CONM2 sums, aero panels, controls, monitoring stations).

use std::path::{Path, PathBuf};

use flexloads::aero::AeroStrips;
use flexloads::analysis::ModelSummary;
use flexloads::model::nastran::stick::{
    ComponentMap, ImportError, ImportOptions, Imported, import_stick_model,
};
use flexloads::model::nastran::{BulkDeck, ReadOptions, conm2_mass, read_bulk, read_bulk_str};
use flexloads::model::{Boundary, ComponentKind, ElementEnd, StickModel, ValidatedModel};
use flexloads::structure::{LinearStructure, NodalLoad};
use nalgebra::Vector3;

const DC3: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/dc3");
const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples");

fn deck(text: &str, name: &str) -> BulkDeck {
    read_bulk_str(text, name, &ReadOptions::default()).expect("deck reads")
}

fn import(d: &BulkDeck, map: Option<&str>) -> Result<Imported, ImportError> {
    let components = map.map(|m| ComponentMap::from_json_str(m).expect("mapping parses"));
    let name = None;
    import_stick_model(d, &ImportOptions { name, components })
}

fn valid(model: &StickModel) -> ValidatedModel {
    match model.clone().validate() {
        Ok(v) => v,
        Err(e) => panic!("imported model invalid: {:#?}", e.issues()),
    }
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// `text` holds every one of `parts`.
fn assert_has(text: &str, parts: &[&str]) {
    assert!(
        parts.iter().all(|p| text.contains(p)),
        "{text}\nlacks one of {parts:?}"
    );
}

fn refused(d: &BulkDeck, map: Option<&str>) -> String {
    match import(d, map) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    }
}

fn assert_rel(what: &str, got: f64, want: f64, tol: f64) {
    assert!(rel(got, want) < tol, "{what}: {got:e}, expected {want:e}");
}

const E: f64 = 7.0e10;
const G: f64 = 2.7e10;
const A: f64 = 3.0e-3;
const I1: f64 = 2.0e-6;
const I2: f64 = 8.0e-6;
const J: f64 = 5.0e-6;

/// A cantilever of two CBARs along basic y (L = 4 m), clamped at grid 1 (line 9 is its SPC1),
/// with `orientation` in CBAR fields 6–8, displacement system `cd` and `extra` cards appended.
fn cantilever(orientation: &str, cd: &str, extra: &str) -> BulkDeck {
    let text = format!(
        "GRID,1,,0.,0.,0.,{cd}\nGRID,2,,0.,2.,0.,{cd}\nGRID,3,,0.,4.,0.,{cd}\n\
         CBAR,11,7,1,2,{orientation}\nCBAR,12,7,2,3,{orientation}\n\
         PBAR,7,70,3.0E-3,2.0E-6,8.0E-6,5.0E-6\nMAT1,70,7.0+10,2.7+10,0.3\n\
         CONM2,99,3,,1.0\nSPC1,1,123456,1\n{extra}"
    );
    deck(&text, "cantilever.bdf")
}

fn assert_close(a: [f64; 3], b: [f64; 3]) {
    assert!((0..3).all(|k| (a[k] - b[k]).abs() < 1e-12), "{a:?} ≠ {b:?}");
}

fn tip(model: &StickModel, force: [f64; 3], moment: [f64; 3]) -> [f64; 6] {
    let v = valid(model);
    let s = LinearStructure::new(&v).expect("assembles");
    let node = v
        .topology()
        .nodes
        .iter()
        .position(|n| n.position.y == 4.0)
        .expect("tip");
    let load = NodalLoad {
        node,
        force: Vector3::from(force),
        moment: Vector3::from(moment),
    };
    s.solve_static(&[load]).expect("solves").nodes[node]
}

/// CBAR plane 1 (element x–y, y towards v) carries I1, as the stick model's `ei1`: with v = z
/// a tip force along z deflects F L³/(3 E I1), one along x (element z) F L³/(3 E I2). The same
/// through G0 and through a v written in a rotated displacement system of GA.
#[test]
fn cantilever_bending_planes_follow_the_cbar_orientation() {
    let l = 4.0f64;
    let cases = [
        ("v in basic", cantilever("0.,0.,1.", "", "")),
        ("G0", cantilever("5,,", "", "GRID,5,,0.,0.,3.\n")),
        (
            "v in CD of GA",
            cantilever(
                "1.,0.,0.",
                "9",
                "CORD2R,9,,0.,0.,0.,1.,0.,0.,+\n+,0.,0.,1.\n",
            ),
        ),
    ];
    for (what, d) in cases {
        let imported = import(&d, None).expect("imports");
        let m = &imported.model;
        assert_eq!(
            m.boundary,
            Boundary::Clamped {
                nodes: vec![flexloads::model::NodeRef {
                    component: m.components[0].name.clone(),
                    node: "1".into()
                }]
            },
            "{what}"
        );
        let e = &m.components[0].elements[0].section;
        for (got, want) in [
            (e.ei1, E * I1),
            (e.ei2, E * I2),
            (e.ea, E * A),
            (e.gj, G * J),
        ] {
            assert_rel(what, got, want, 1e-15);
        }
        let f = 1000.0;
        let bending = f * l.powi(3) / (3.0 * E);
        assert_rel(what, tip(m, [0.0, 0.0, f], [0.0; 3])[2], bending / I1, 1e-9);
        assert_rel(what, tip(m, [f, 0.0, 0.0], [0.0; 3])[0], bending / I2, 1e-9);
        assert_rel(
            what,
            tip(m, [0.0, f, 0.0], [0.0; 3])[1],
            f * l / (E * A),
            1e-9,
        );
        assert_rel(
            what,
            tip(m, [0.0; 3], [0.0, f, 0.0])[4],
            f * l / (G * J),
            1e-9,
        );
    }
}

#[test]
fn pin_flags_and_offsets_are_refused_with_file_line_and_card() {
    let pinned = cantilever("0.,0.,1.,,+\n+,,456", "", "");
    let e = refused(&pinned, None);
    assert_has(&e, &["cantilever.bdf:5", "CBAR 11", "pin flags"]);
    // Offsets in the grids' systems are rigid arms (tests/nastran_cards.rs); in the element
    // system (OFFT …O) they are refused.
    let offset = cantilever("0.,0.,1.,GOG,+\n+,,,0.,0.,0.1", "", "");
    let e = refused(&offset, None);
    assert_has(
        &e,
        &["cantilever.bdf:4", "CBAR 11", "offsets", "element system"],
    );
    let rbe2 = cantilever("0.,0.,1.", "", "GRID,4,,1.,4.,0.\nRBE2,50,3,123,4\n");
    let e = refused(&rbe2, None);
    assert_has(&e, &["cantilever.bdf:11", "RBE2 50", "123456"]);
    let spc = cantilever("0.,0.,1.", "", "SPC1,1,123,2\n");
    let e = refused(&spc, None);
    assert_has(&e, &["cantilever.bdf:10", "SPC1"]);
}

#[test]
fn unknown_cards_are_refused_bookkeeping_cards_reported_or_ignored() {
    let quad = "CQUAD4,80,1,1,2,3,3\n";
    let e = refused(&cantilever("0.,0.,1.", "", quad), None);
    assert_has(&e, &["cantilever.bdf:10", "CQUAD4", "--ignore CQUAD4"]);
    let text = "GRID,1,,0.,0.,0.\nGRID,2,,0.,2.,0.\nCBAR,11,7,1,2,0.,0.,1.\nPBAR,7,70,1.,1.,1.,1.\n\
                MAT1,70,1.+9,1.+9\nCONM2,99,2,,1.0\nCQUAD4,80,1,1,2,2,1\n";
    let skipped = read_bulk_str(text, "q.bdf", &ReadOptions::default().ignore("cquad4")).unwrap();
    assert!(import(&skipped, None).is_ok());
    let dmi = cantilever("0.,0.,1.", "", "DMI,W2GJ,0,2,1,0,,3,1\n");
    let w = import(&dmi, None).expect("DMI only warned").warnings;
    assert!(
        w.iter()
            .any(|w| w.card == "DMI" && w.message.contains("W2GJ")),
        "{w:?}"
    );
}

/// Two beam components and a rigid pod: RBE2 master GN → one connection per GMi.
#[test]
fn rbe2_becomes_one_connection_per_dependent_grid() {
    let text = "GRID,1,,0.,0.,0.\nGRID,2,,0.,2.,0.\n\
                GRID,21,,-1.,2.,-0.5\nGRID,22,,1.,2.,-0.5\nGRID,31,,0.,-2.,0.\n\
                CBAR,11,7,1,2,0.,0.,1.\nCBAR,13,7,1,31,0.,0.,1.\n\
                PBAR,7,70,1.-3,1.-6,1.-6,1.-6\nMAT1,70,7.+10,2.7+10\n\
                RBE2,40,2,123456,21,22\nCONM2,91,21,,50.\nCONM2,92,22,,50.,,,,+\n+,1.,,2.,,,3.\n";
    let imported = import(&deck(text, "pod.bdf"), None).expect("imports");
    let m = &imported.model;
    let names: Vec<(&str, ComponentKind)> = m
        .components
        .iter()
        .map(|c| (c.name.as_str(), c.kind))
        .collect();
    assert_eq!(
        names,
        [
            ("wing", ComponentKind::Wing),
            ("engine_right", ComponentKind::Engine)
        ]
    );
    assert_eq!(m.connections.len(), 2);
    for (c, slave) in m.connections.iter().zip(["21", "22"]) {
        let ends = [&c.master, &c.slave].map(|r| format!("{}/{}", r.component, r.node));
        assert_eq!(
            ends,
            ["wing/2".to_string(), format!("engine_right/{slave}")]
        );
        assert_eq!(c.name, format!("rbe2_40_{slave}"));
    }
    let pod = &m.components[1];
    assert_eq!(
        pod.masses[1].inertia,
        [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]]
    );
    valid(m);
}

/// CONM2 with CID 0 (offset from the grid), CID −1 (absolute CG) and a rotated CID: offsets and
/// inertia in basic, and the model's mass properties equal the CONM2 sums.
#[test]
fn conm2_offsets_and_inertia_are_placed_in_basic() {
    let extra = "CORD2R,8,,0.,0.,0.,0.,0.,1.,+\n+,0.,1.,0.\n\
                 CONM2,101,2,,10.,0.1,0.2,0.3,+\n+,1.,,2.,,,3.\n\
                 CONM2,102,3,-1,20.,1.,5.,-1.,+\n+,4.,0.5,5.,,,6.\n\
                 CONM2,103,3,8,30.,1.,0.,0.,+\n+,7.,,8.,,,9.\n";
    let d = cantilever("0.,0.,1.", "", extra);
    let m = import(&d, None).expect("imports").model;
    let masses = &m.components[0].masses;
    let by_id = |id: &str| masses.iter().find(|x| x.id == id).expect("mass");
    assert_close(by_id("101").offset, [0.1, 0.2, 0.3]);
    assert_eq!(by_id("101").node, "2");
    let absolute = by_id("102");
    assert_close(absolute.offset, [1.0, 1.0, -1.0]);
    assert_eq!(
        absolute.inertia,
        [[4.0, -0.5, 0.0], [-0.5, 5.0, 0.0], [0.0, 0.0, 6.0]]
    );
    // CORD2R 8: z = basic z, x = basic y, so y = basic −x.
    let rotated = by_id("103");
    assert_close(rotated.offset, [0.0, 1.0, 0.0]);
    let want = [[8.0, 0.0, 0.0], [0.0, 7.0, 0.0], [0.0, 0.0, 9.0]];
    rotated
        .inertia
        .iter()
        .zip(want)
        .for_each(|(r, w)| assert_close(*r, w));
    let reference = conm2_mass(&d).expect("sums");
    let mp = LinearStructure::new(&valid(&m))
        .expect("assembles")
        .mass_properties();
    assert!(rel(mp.mass, reference.mass) < 1e-12);
    let cg = reference.cg.expect("cg");
    for (k, (x, row)) in cg.iter().zip(reference.inertia).enumerate() {
        assert!((mp.cg[k] - x).abs() < 1e-12 * (1.0 + x.abs()));
        for (c, value) in row.iter().enumerate() {
            assert!((mp.inertia[(k, c)] - value).abs() < 1e-9);
        }
    }
}

#[test]
fn mapping_errors_name_their_json_path() {
    let d = cantilever("0.,0.,1.", "", "GRID,4,,1.,4.,0.\nRBE2,50,3,123456,4\n");
    let parse = |text: &str| match ComponentMap::from_json_str(text) {
        Ok(_) => panic!("accepted {text}"),
        Err(e) => e.to_string(),
    };
    let e = parse(r#"{"components": [{"name": "w", "kind": "wing", "grid": [1]}]}"#);
    assert_has(
        &e,
        &[
            "$.components[0].grid",
            "[unknown_field]",
            "one of the fields",
        ],
    );
    let e = parse(r#"{"components": [{"name": "w", "kind": "canard"}]}"#);
    assert_has(
        &e,
        &["$.components[0].kind", "[unknown_variant]", "\"wing\""],
    );
    let e = parse(r#"{"components": [{"name": "w", "kind": "wing", "grids": [[1, "x"]]}]}"#);
    assert_has(&e, &["$.components[0].grids[0]", "[wrong_type]"]);
    let e = parse(r#"{"components": [], "sections": {"3": {"torsional_inertia": true}}}"#);
    assert_has(
        &e,
        &["$.sections.3.torsional_inertia", "[wrong_type]", "a number"],
    );
    // The schema's words, never serde's.
    for text in [
        r#"{"components": [{"name": "w", "kind": "canard"}]}"#,
        r#"{"components": [{"name": "w", "kind": "wing", "grids": [[1, "x"]]}]}"#,
        r#"{"components": [], "sections": {"3": {"torsional_inertia": true}}}"#,
        r#"{"components": [], "controls": {"A": 1}}"#,
    ] {
        let e = parse(text);
        for serde_words in [
            "expected f64",
            "expected i64",
            "untagged enum",
            "unknown variant",
        ] {
            assert!(!e.contains(serde_words), "{e}");
        }
    }
    let fails = |map: &str| refused(&d, Some(map));
    let e = fails(
        r#"{"components": [{"name": "w", "kind": "wing", "grids": [[1, 3]]}, {"name": "p", "kind": "engine", "grids": [3, 4]}]}"#,
    );
    assert_has(&e, &["$.components[1].grids[0]", "GRID 3 is already"]);
    let e = fails(r#"{"components": [{"name": "w", "kind": "wing", "grids": [[1, 3]]}]}"#);
    assert_has(&e, &["$.components:", "GRID 4"]);
    let e = fails(r#"{"components": [{"name": "w", "kind": "wing", "grids": [[3, 1]]}]}"#);
    assert_has(&e, &["$.components[0].grids[0]", "first ≤ last"]);
    let e = fails(r#"{"components": [{"name": "w", "kind": "wing", "grids": [[1, 4], 77]}]}"#);
    assert_has(&e, &["$.components[0].grids[1]", "no GRID 77"]);
    let e = fails(
        r#"{"components": [{"name": "w", "kind": "wing", "grids": [[1, 4]]}, {"name": "w", "kind": "other"}]}"#,
    );
    assert_has(&e, &["$.components[1].name"]);
    let e = fails(
        r#"{"components": [{"name": "w", "kind": "wing", "grids": [[1, 3]]}, {"name": "p", "kind": "engine", "pbar": [8]}]}"#,
    );
    assert_has(&e, &["$.components[1].pbar[0]", "no PBAR 8"]);
    let e = fails(
        r#"{"components": [{"name": "a", "kind": "wing", "grids": [1, 2, 4]}, {"name": "b", "kind": "wing", "grids": [3]}]}"#,
    );
    assert_has(&e, &["CBAR 12", "cantilever.bdf:5"]);
}

fn dc3(relative: &str) -> PathBuf {
    Path::new(DC3).join(relative)
}

fn read(path: &Path) -> BulkDeck {
    read_bulk(path, &ReadOptions::default()).expect("reads")
}

fn dc3_map() -> String {
    std::fs::read_to_string(Path::new(EXAMPLES).join("dc3-components.json")).expect("mapping file")
}

/// The structure, then the monitoring stations and every file of `aero/*/` in path order.
fn dc3_with_aero() -> BulkDeck {
    let mut d = read(&dc3("fem/structure_only.bdf"));
    d.append(read(&dc3("fem/export_monitoring-stations.csv")));
    let mut aero: Vec<PathBuf> = std::fs::read_dir(dc3("aero"))
        .expect("aero folder")
        .flat_map(|c| std::fs::read_dir(c.expect("entry").path()).expect("component folder"))
        .map(|f| f.expect("file").path())
        .collect();
    aero.sort();
    for f in aero {
        d.append(read(&f));
    }
    d
}

fn assert_mass_matches(d: &BulkDeck, model: &ValidatedModel, mass: f64, cg: [f64; 3]) {
    let reference = conm2_mass(d).expect("CONM2 sums");
    let mp = LinearStructure::new(model)
        .expect("assembles")
        .mass_properties();
    let rc = reference.cg.expect("cg");
    println!(
        "mass {:.6} kg, CG ({:.6}, {:.6}, {:.6})",
        mp.mass, mp.cg.x, mp.cg.y, mp.cg.z
    );
    assert!(
        rel(mp.mass, reference.mass) < 1e-9,
        "{} vs {}",
        mp.mass,
        reference.mass
    );
    for k in 0..3 {
        assert!(
            (mp.cg[k] - rc[k]).abs() <= 1e-9 * rc[0].abs(),
            "CG[{k}] {} vs {}",
            mp.cg[k],
            rc[k]
        );
        assert!((mp.cg[k] - cg[k]).abs() <= 5e-5, "CG[{k}] {}", mp.cg[k]);
    }
    assert!((mp.mass - mass).abs() <= 5e-4, "mass {}", mp.mass);
}

fn print_modes(model: &ValidatedModel) -> ModelSummary {
    let s = ModelSummary::compute(model, 14).expect("summary");
    for m in &s.modes {
        println!(
            "mode {:>2}: {:>9.4} Hz  {}",
            m.index, m.frequency_hz, m.description.text
        );
    }
    assert_eq!(s.rigid_body_modes, 6);
    s
}

#[test]
fn dc3_structure_only_has_the_conm2_mass_and_cg() {
    let d = read(&dc3("fem/structure_only.bdf"));
    let imported = import(&d, Some(&dc3_map())).expect("imports");
    for w in &imported.warnings {
        println!("warning: {w}");
    }
    let v = valid(&imported.model);
    assert_mass_matches(&d, &v, 5174.301, [9.4483, 0.0, 0.6303]);
    let c = &imported.model.components;
    assert_eq!(c.iter().map(|c| c.nodes.len()).sum::<usize>(), 278);
    assert_eq!(c.iter().map(|c| c.elements.len()).sum::<usize>(), 82);
    assert_eq!(c.iter().map(|c| c.masses.len()).sum::<usize>(), 104);
    assert_eq!(
        imported.model.connections.len(),
        10 + 2 + 2 + 1 + 2 * 3 + 87 * 2
    );
    print_modes(&v);
}

#[test]
fn dc3_mass_case_m3_adds_the_payload() {
    let mut d = read(&dc3("fem/structure_only.bdf"));
    d.append(read(&dc3("fem/mass_case_M3_payload.bdf")));
    let imported = import(&d, Some(&dc3_map())).expect("imports");
    assert!(
        imported
            .warnings
            .iter()
            .any(|w| w.card == "CONM2 900002" && w.message.contains("rounding"))
    );
    let v = valid(&imported.model);
    assert_mass_matches(&d, &v, 11883.983, [8.6228, 0.0, 0.3117]);
    print_modes(&v);
}

/// Without a mapping the components are inferred, named and typed from the geometry, and the
/// panels go to the nearest beam.
#[test]
fn dc3_components_are_inferred_without_a_mapping() {
    let m = import(&dc3_with_aero(), None).expect("imports").model;
    let names: Vec<(&str, ComponentKind, usize, usize)> = m
        .components
        .iter()
        .map(|c| {
            (
                c.name.as_str(),
                c.kind,
                c.nodes.len(),
                c.lifting_surfaces.len(),
            )
        })
        .collect();
    assert_eq!(
        names,
        [
            ("fuselage", ComponentKind::Fuselage, 11, 0),
            ("wing_right", ComponentKind::Wing, 93, 2),
            ("wing_left", ComponentKind::Wing, 93, 2),
            (
                "horizontal_tail_right",
                ComponentKind::HorizontalTail,
                24,
                6
            ),
            ("horizontal_tail_left", ComponentKind::HorizontalTail, 24, 6),
            ("vertical_tail", ComponentKind::VerticalTail, 27, 3),
            ("engine_right", ComponentKind::Engine, 3, 0),
            ("engine_left", ComponentKind::Engine, 3, 0),
        ]
    );
    let v = valid(&m);
    let strips = AeroStrips::from_model(&v).expect("strips");
    assert_eq!(
        strips.controls(),
        ["elevator", "left_aileron", "right_aileron", "rudder"]
    );
}

#[test]
fn dc3_with_aero_validates_with_controls_and_monitoring_stations() {
    let d = dc3_with_aero();
    let imported = import(&d, Some(&dc3_map())).expect("imports");
    for w in &imported.warnings {
        println!("warning: {w}");
    }
    let m = &imported.model;
    let v = valid(m);
    let strips = AeroStrips::from_model(&v).expect("strips");
    println!("{} strips, controls {:?}", strips.len(), strips.controls());
    assert_eq!(strips.len(), 2 * (13 + 17) + 2 * 7 + 8);
    assert_eq!(
        strips.controls(),
        ["elevator", "left_aileron", "right_aileron", "rudder"]
    );
    let s = print_modes(&v);
    let wing = s.wing.expect("wing planform");
    let aero = s.aerodynamics.expect("VLM summary");
    println!(
        "wing area {:.4} m², span {:.4} m, MAC {:.4} m, C_Lα {:.4} /rad",
        wing.area, wing.span, wing.mac, aero.cl_alpha
    );
    // Projected on x–y (SOURCE.md's 44.83 m² per side is measured along the dihedral).
    assert!(
        (wing.area - 2.0 * 44.7408).abs() < 1e-3,
        "area {}",
        wing.area
    );
    assert!(
        (wing.span - 2.0 * 13.7299).abs() < 1e-3,
        "span {}",
        wing.span
    );
    assert!(
        aero.cl_alpha > 4.0 && aero.cl_alpha < 2.0 * std::f64::consts::PI,
        "{}",
        aero.cl_alpha
    );
    let st = &m.monitoring_stations;
    assert_eq!(st.len(), 32);
    let find = |n: &str| st.iter().find(|s| s.name == n).expect(n);
    assert_eq!(
        (
            find("WR01").component.as_str(),
            find("WR01").element.as_str(),
            find("WR01").end
        ),
        ("wing_right", "6408001", ElementEnd::A)
    );
    assert_eq!(
        (
            find("WL01").component.as_str(),
            find("WL01").element.as_str()
        ),
        ("wing_left", "5408001")
    );
    assert_eq!(
        (find("WR03").element.as_str(), find("WR03").end),
        ("6408002", ElementEnd::B)
    );
    let aileron = m.components[1]
        .lifting_surfaces
        .iter()
        .find_map(|s| s.control_surface.as_ref())
        .expect("aileron");
    assert_eq!(aileron.variable, "right_aileron");
    assert!(
        (aileron.chord_fraction - 0.264).abs() < 0.002,
        "{}",
        aileron.chord_fraction
    );
    assert!(
        imported
            .warnings
            .iter()
            .any(|w| w.card == "AESURF RUD" && w.message.contains("negative"))
    );
}

fn dc3_example() -> (PathBuf, String) {
    let imported = import(&dc3_with_aero(), Some(&dc3_map())).expect("imports");
    let text = serde_json::to_string_pretty(&imported.model).expect("serialises") + "\n";
    (Path::new(EXAMPLES).join("dc3.json"), text)
}

/// `examples/dc3.json` is this import of the DC-3 with its aero panels and stations, as the
/// command in its description writes it.
#[test]
fn dc3_example_is_the_import() {
    let (path, expected) = dc3_example();
    let on_disk = std::fs::read_to_string(&path).expect("examples/dc3.json");
    assert!(
        on_disk == expected,
        "examples/dc3.json drifted: run the command in its description or \
         `cargo test --test nastran_import -- --ignored regenerate_dc3_example`"
    );
    valid(&StickModel::from_json_str(&on_disk).expect("parses"));
}

#[test]
#[ignore = "writes examples/dc3.json"]
fn regenerate_dc3_example() {
    let (path, text) = dc3_example();
    std::fs::write(path, text).expect("examples/ is writable");
}
