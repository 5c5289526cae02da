//! The reference-model generators: validity, fidelity to `docs/reference-aircraft.md`, mass,
//! mirror symmetry and the shipped `examples/*.json`.

use std::path::PathBuf;

use flexloads::model::*;
use flexloads::reference::{gbj, gbj_fuselage_masses, gbj_station_tables, goland, hale};
use nalgebra::Vector3;

/// The repository the tests run in. `cargo test` sets `CARGO_MANIFEST_DIR` when it runs a test
/// binary, so a binary built in another checkout (a shared target directory) still reads this
/// tree's files; the compile-time value is the fallback for running the binary by hand.
fn repository() -> PathBuf {
    std::env::var_os("CARGO_MANIFEST_DIR")
        .map_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")), PathBuf::from)
}

/// The GBJ reference document shipped in the repository (its station tables are data).
fn reference_document() -> PathBuf {
    repository().join("docs").join("reference-aircraft.md")
}

fn component<'a>(m: &'a StickModel, name: &str) -> &'a Component {
    m.components
        .iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("no component {name}"))
}

fn validated(m: StickModel) -> ValidatedModel {
    let name = m.name.clone();
    m.validate()
        .unwrap_or_else(|e| panic!("{name} does not validate: {e:?}"))
}

/// Beam mass (per-length mass × element length) of one component, plus its lumped masses.
fn component_mass(c: &Component) -> f64 {
    let pos = |id: &str| {
        let n = c
            .nodes
            .iter()
            .find(|n| n.id == id)
            .expect("element node exists");
        Vector3::from(n.position)
    };
    let beams: f64 = c
        .elements
        .iter()
        .map(|e| {
            let len = (pos(&e.nodes[1]) - pos(&e.nodes[0])).norm();
            (e.section.structural_mass + e.section.nonstructural_mass) * len
        })
        .sum();
    beams + c.masses.iter().map(|m| m.mass).sum::<f64>()
}

#[test]
fn gbj_validates_and_refines() {
    for n in [1, 2, 4] {
        let m = gbj(n);
        for side in ["wing_right", "wing_left"] {
            assert_eq!(
                component(&m, side).elements.len(),
                10 * n,
                "{side} at N = {n}"
            );
        }
        assert_eq!(component(&m, "vtp").elements.len(), 4 * n);
        assert_eq!(component(&m, "htp_right").elements.len(), 4 * n);
        let v = validated(m);
        assert!(
            v.warnings().is_empty(),
            "GBJ(N = {n}) warnings: {:?}",
            v.warnings()
        );
        assert_eq!(v.topology().stations.len(), 11);
    }
    assert_eq!(gbj(0), gbj(1));
}

#[test]
fn gbj_monitoring_stations_sit_where_the_reference_says() {
    for n in [1, 3] {
        let m = gbj(n);
        let wing = component(&m, "wing_right");
        let span = 14.5;
        for (name, eta) in [
            ("wing_root_right", 0.1),
            ("wing_eta30_right", 0.3),
            ("wing_eta50_right", 0.5),
            ("wing_eta70_right", 0.7),
        ] {
            let s = m
                .monitoring_stations
                .iter()
                .find(|s| s.name == name)
                .expect(name);
            assert_eq!(s.end, ElementEnd::A);
            let e = wing
                .elements
                .iter()
                .find(|e| e.id == s.element)
                .expect("station element");
            let a = wing
                .nodes
                .iter()
                .find(|p| p.id == e.nodes[0])
                .expect("node A");
            assert!(
                (a.position[1] - eta * span).abs() < 1e-9,
                "{name}: y = {}",
                a.position[1]
            );
        }
    }
}

#[test]
fn goland_and_hale_validate() {
    for n in [1, 20] {
        let g = validated(goland(n));
        assert_eq!(g.model().components[0].elements.len(), n);
        let h = validated(hale(n));
        assert_eq!(h.model().components[0].elements.len(), n);
    }
    let section = &goland(4).components[0].elements[0].section;
    let e = 0.1 * 1.8288;
    assert!((section.cg_offset - e).abs() < 1e-12);
    assert!((section.torsional_inertia + 35.71 * e * e - 8.64).abs() < 1e-12);
}

/// Rows of the first markdown table after `heading`, header and separator dropped.
fn markdown_table(text: &str, heading: &str) -> Vec<Vec<String>> {
    let start = text
        .find(heading)
        .unwrap_or_else(|| panic!("heading {heading:?} not found"));
    text[start..]
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            l.trim()
                .trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_string())
                .collect()
        })
        .collect()
}

fn number(cell: &str) -> f64 {
    cell.parse()
        .unwrap_or_else(|e| panic!("cell {cell:?}: {e}"))
}

#[test]
fn gbj_tables_equal_the_reference_document() {
    let path = reference_document();
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{} is not readable: {e}", path.display()));
    let headings = [
        ("wing", "## Wing"),
        ("vtp", "## Vertical tail"),
        ("htp", "## Horizontal tail"),
    ];
    let tables = gbj_station_tables();
    for ((name, heading), (table_name, rows)) in headings.iter().zip(tables.iter()) {
        assert_eq!(name, table_name);
        let md = markdown_table(&text, heading);
        assert_eq!(md[0].len(), 12, "{name} header");
        let body = &md[2..];
        assert_eq!(body.len(), rows.len(), "{name} row count");
        for (r, (cells, row)) in body.iter().zip(rows.iter()).enumerate() {
            assert_eq!(cells.len(), 12, "{name} row {r}");
            for (c, (cell, value)) in cells.iter().zip(row.iter()).enumerate() {
                assert_eq!(
                    number(cell),
                    *value,
                    "{name} row {r} column {c} ({})",
                    md[0][c]
                );
            }
        }
    }
    let md = markdown_table(&text, "## Fuselage");
    let (x, mass) = gbj_fuselage_masses();
    assert_eq!(md[0][0], "x [m]");
    assert_eq!(md[2][0], "mass");
    let md_x: Vec<f64> = md[0][1..].iter().map(|c| number(c)).collect();
    let md_mass: Vec<f64> = md[2][1..].iter().map(|c| number(c)).collect();
    assert_eq!(md_x, x.to_vec());
    assert_eq!(md_mass, mass.to_vec());
    assert_eq!(mass.iter().sum::<f64>(), 19_990.0);
}

#[test]
fn gbj_mass_matches_the_reference_totals() {
    for n in [1, 4] {
        let m = gbj(n);
        let mut total = 0.0;
        let mut moment = Vector3::zeros();
        println!("GBJ, {n} element(s) per interval:");
        for c in &m.components {
            let mass = component_mass(c);
            total += mass;
            println!("  {:<14} {mass:10.1} kg", c.name);
            let pos = |id: &str| {
                Vector3::from(c.nodes.iter().find(|p| p.id == id).expect("node").position)
            };
            for e in &c.elements {
                let (a, b) = (pos(&e.nodes[0]), pos(&e.nodes[1]));
                let s = &e.section;
                let axis = (b - a).normalize();
                let aft = Vector3::x() - axis * axis.x;
                let offset = if s.cg_offset == 0.0 {
                    Vector3::zeros()
                } else {
                    aft.normalize() * s.cg_offset
                };
                let mass = (s.structural_mass + s.nonstructural_mass) * (b - a).norm();
                moment += ((a + b) * 0.5 + offset) * mass;
            }
            for lm in &c.masses {
                moment += (pos(&lm.node) + Vector3::from(lm.offset)) * lm.mass;
            }
        }
        let cg = moment / total;
        let (mac, mac_le) = (3.564, 14.434);
        println!("  total          {total:10.1} kg");
        println!(
            "  CG x = {:.3} m = {:.1} % MAC",
            cg.x,
            100.0 * (cg.x - mac_le) / mac
        );
        assert!((total / 34_000.0 - 1.0).abs() < 0.01, "total {total} kg");
        for side in ["wing_right", "wing_left"] {
            let w = component_mass(component(&m, side));
            assert!((w / 4_990.0 - 1.0).abs() < 0.02, "{side} {w} kg");
        }
    }
}

#[test]
fn gbj_left_side_mirrors_the_right() {
    let m = gbj(2);
    for (right, left) in [
        ("wing_right", "wing_left"),
        ("htp_right", "htp_left"),
        ("engine_right", "engine_left"),
    ] {
        let (r, l) = (component(&m, right), component(&m, left));
        assert_eq!(r.kind, l.kind);
        assert_eq!(r.nodes.len(), l.nodes.len());
        for (a, b) in r.nodes.iter().zip(&l.nodes) {
            assert_eq!(a.id, b.id);
            let [x, y, z] = a.position;
            assert_eq!(b.position, [x, -y, z], "{left} node {}", b.id);
        }
        assert_eq!(r.elements.len(), l.elements.len());
        for (a, b) in r.elements.iter().zip(&l.elements) {
            assert_eq!(a.id, b.id);
            assert_eq!(a.nodes, b.nodes);
            assert_eq!(a.section, b.section, "{left} element {}", b.id);
            let [x, y, z] = a.orientation;
            assert_eq!(b.orientation, [x, -y, z]);
        }
        assert_eq!(r.masses.len(), l.masses.len());
        for (a, b) in r.masses.iter().zip(&l.masses) {
            assert_eq!((a.mass, &a.node), (b.mass, &b.node));
        }
        assert_eq!(r.lifting_surfaces.len(), l.lifting_surfaces.len());
        for (a, b) in r.lifting_surfaces.iter().zip(&l.lifting_surfaces) {
            assert_eq!(a.control_surface, b.control_surface);
            for (sa, sb) in a.stations.iter().zip(&b.stations) {
                let [x, y, z] = sa.leading_edge;
                assert_eq!(sb.leading_edge, [x, -y, z]);
                assert_eq!(
                    (sa.chord, sa.twist_deg, &sa.airfoil),
                    (sb.chord, sb.twist_deg, &sb.airfoil)
                );
            }
        }
    }
}

fn example_path(file: &str) -> PathBuf {
    repository().join("examples").join(file)
}

fn examples() -> [(&'static str, StickModel, &'static str); 3] {
    [
        (
            "gbj.json",
            gbj(2),
            "cargo run -- generate gbj > examples/gbj.json",
        ),
        (
            "goland.json",
            goland(20),
            "cargo run -- generate goland > examples/goland.json",
        ),
        (
            "hale.json",
            hale(20),
            "cargo run -- generate hale > examples/hale.json",
        ),
    ]
}

fn pretty(m: &StickModel) -> String {
    serde_json::to_string_pretty(m).expect("a stick model serialises") + "\n"
}

#[test]
fn shipped_examples_equal_the_generators() {
    for (file, model, command) in examples() {
        let Ok(on_disk) = std::fs::read_to_string(example_path(file)) else {
            continue;
        };
        let expected = pretty(&model);
        if on_disk != expected {
            let line = on_disk
                .lines()
                .zip(expected.lines())
                .position(|(a, b)| a != b)
                .map_or_else(|| "length".to_string(), |i| format!("line {}", i + 1));
            panic!("examples/{file} differs from the generator (first at {line}): run `{command}`");
        }
        validated(StickModel::from_json_str(&on_disk).expect("example parses"));
    }
}

#[test]
#[ignore = "writes examples/*.json; run with --ignored regenerate_examples"]
fn regenerate_examples() {
    for (file, model, _) in examples() {
        std::fs::write(example_path(file), pretty(&model)).expect("examples/ is writable");
    }
}
