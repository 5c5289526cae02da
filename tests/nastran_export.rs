//! `flexloads export nastran`: stick model → bulk data + mapping → stick model for GBJ, Goland,
//! HALE, VFA and the DC-3 (ids, positions, sections, masses, inertia, lifting and control
//! surfaces, monitoring stations, boundary, components), bulk data → model → bulk data
//! character for character, the deck's large-field form, and a reading without the mapping.

use std::path::Path;

use flexloads::model::nastran::mapping::ComponentMap;
use flexloads::model::nastran::stick::{ImportOptions, Imported, import_stick_model};
use flexloads::model::nastran::{
    ExportError, Exported, ReadOptions, export_stick_model, read_bulk_str,
};
use flexloads::model::{ModelError, StickModel};
use flexloads::structure::LinearStructure;
use serde_json::Value;

const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples");

/// Relative round-off of a value that crosses the deck: a real in 16 columns keeps at least 11
/// significant digits (half a unit: 5·10⁻¹¹), and a section value is rebuilt from two written
/// ones (E·A from E and A = EA/E; ρ·A; K·G·A from three) — 2·10⁻¹⁰ bounds that.
const ROUND_OFF: f64 = 2e-10;

fn example(name: &str) -> StickModel {
    let text = std::fs::read_to_string(Path::new(EXAMPLES).join(format!("{name}.json")))
        .expect("example file");
    StickModel::from_json_str(&text).expect("example parses")
}

/// The deck and mapping read back, the mapping through its JSON text as a file carries it.
fn read_back(x: &Exported) -> Imported {
    let deck = read_bulk_str(&x.bulk, "model.bdf", &ReadOptions::default()).expect("deck reads");
    let text = serde_json::to_string_pretty(&x.mapping).expect("mapping serialises");
    let map = ComponentMap::from_json_str(&text).expect("mapping parses");
    import_stick_model(
        &deck,
        &ImportOptions {
            name: None,
            components: Some(map),
        },
    )
    .expect("deck imports")
}

/// `a` and `b` equal as JSON: same keys, lengths, strings; numbers to `tol` relative.
fn assert_close(a: &Value, b: &Value, tol: f64, path: &str) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let (kx, ky): (Vec<&String>, Vec<&String>) = (x.keys().collect(), y.keys().collect());
            assert_eq!(kx, ky, "{path}: keys");
            for (k, v) in x {
                assert_close(v, &y[k], tol, &format!("{path}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}: length");
            for (k, (u, v)) in x.iter().zip(y).enumerate() {
                assert_close(u, v, tol, &format!("{path}[{k}]"));
            }
        }
        (Value::Number(x), Value::Number(y)) => {
            let (u, v) = (
                x.as_f64().unwrap_or(f64::NAN),
                y.as_f64().unwrap_or(f64::NAN),
            );
            assert!(
                (u - v).abs() <= tol * u.abs().max(v.abs()),
                "{path}: {u:e} written, {v:e} read back"
            );
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

fn json(m: &StickModel) -> Value {
    serde_json::to_value(m).expect("model serialises")
}

/// The largest relative difference of two equal-shaped documents' numbers.
fn largest_difference(a: &Value, b: &Value) -> f64 {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => x
            .iter()
            .map(|(k, v)| largest_difference(v, &y[k]))
            .fold(0.0, f64::max),
        (Value::Array(x), Value::Array(y)) => x
            .iter()
            .zip(y)
            .map(|(u, v)| largest_difference(u, v))
            .fold(0.0, f64::max),
        (Value::Number(x), Value::Number(y)) => {
            let (u, v) = (x.as_f64().unwrap_or(0.0), y.as_f64().unwrap_or(0.0));
            if u == v {
                0.0
            } else {
                (u - v).abs() / u.abs().max(v.abs())
            }
        }
        _ => 0.0,
    }
}

/// Every line is a comment or large-field bulk data: at most 80 columns, field 1 `NAME*` (a
/// name of at most 7 characters) or `*`, four 16-column fields, reals with a decimal point,
/// integers below 10⁸, character values of at most 8 characters; lines in pairs per entry.
fn assert_large_field(bulk: &str) {
    let mut pending = 0usize;
    for (k, line) in bulk.lines().enumerate() {
        let at = k + 1;
        if line.starts_with('$') {
            assert_eq!(
                pending % 2,
                0,
                "line {at}: an entry of an odd number of lines ends"
            );
            continue;
        }
        assert!(line.len() <= 80 && line.is_ascii(), "line {at}: {line}");
        let head = &line[..line.len().min(8)];
        if head.trim() == "*" {
            pending += 1;
        } else {
            assert_eq!(
                pending % 2,
                0,
                "line {at}: an entry of an odd number of lines ends"
            );
            let name = head.trim_end().strip_suffix('*').expect("large-field name");
            assert!(
                (1..=7).contains(&name.len()) && name.chars().all(|c| c.is_ascii_alphanumeric()),
                "line {at}: name {name:?}"
            );
            pending = 1;
        }
        for f in 0..4 {
            let Some(text) = line.get(8 + 16 * f..(24 + 16 * f).min(line.len())) else {
                break;
            };
            let t = text.trim();
            if t.is_empty() {
                continue;
            }
            assert!(!t.contains(' '), "line {at}: field {t:?}");
            if let Ok(i) = t.parse::<i64>() {
                assert!(i.abs() < 100_000_000, "line {at}: ID {i}");
            } else if t.starts_with(|c: char| c.is_ascii_digit() || "+-.".contains(c)) {
                assert!(t.contains('.'), "line {at}: real without a point {t:?}");
            } else {
                assert!(t.len() <= 8, "line {at}: character value {t:?}");
            }
        }
    }
    assert_eq!(pending % 2, 0, "the last entry has an odd number of lines");
}

/// Model → deck → model equals the model to [`ROUND_OFF`]; deck → model → deck is the same
/// text and the same model exactly (idempotent).
fn round_trip(name: &str) -> (StickModel, Exported) {
    let model = example(name);
    let x1 = export_stick_model(&model).expect("exports");
    assert_large_field(&x1.bulk);
    let back = read_back(&x1);
    for w in &back.warnings {
        println!("{name}: warning: {w}");
    }
    let m1 = back.model;
    assert_close(&json(&model), &json(&m1), ROUND_OFF, "$");
    println!(
        "{name}: {} lines of bulk data, largest relative change {:.1e}",
        x1.bulk.lines().count(),
        largest_difference(&json(&model), &json(&m1))
    );
    let x2 = export_stick_model(&m1).expect("exports again");
    if let Some((k, (a, b))) = x1
        .bulk
        .lines()
        .zip(x2.bulk.lines())
        .enumerate()
        .find(|(_, (a, b))| a != b)
    {
        panic!(
            "{name}: the second deck differs at line {}:\n{a}\n{b}",
            k + 1
        );
    }
    assert_eq!(x2.bulk, x1.bulk, "{name}: the second deck");
    assert_eq!(x2.mapping, x1.mapping, "{name}: mapping");
    let m2 = read_back(&x2).model;
    assert_eq!(m2, m1, "{name}: the model read from the second deck");
    m1.clone()
        .validate()
        .expect("read back, the model validates");
    (m1, x1)
}

#[test]
fn gbj_round_trips() {
    let (m, x) = round_trip("gbj");
    // Twist, the wing airfoil (α₀ = −2°, c_m0 = −0.05), the thin-walled boxes and the section
    // CG offsets travel in the mapping; the all-moving HTP is an AESURF over whole chords.
    assert!(
        x.mapping
            .sections
            .values()
            .any(|s| s.thin_walled_box.is_some())
    );
    assert!(x.bulk.contains("AESURF*"));
    assert_eq!(m.monitoring_stations.len(), 11);
}

#[test]
fn goland_round_trips() {
    let (m, x) = round_trip("goland");
    assert!(x.bulk.contains("SPC1*"));
    assert!(matches!(
        m.boundary,
        flexloads::model::Boundary::Clamped { .. }
    ));
}

#[test]
fn hale_round_trips() {
    round_trip("hale");
}

#[test]
fn vfa_round_trips() {
    // Timoshenko sections: K·G·A as PBAR K1, K2.
    let (m, _) = round_trip("vfa");
    assert!(m.components[0].elements[0].section.ga1.is_some());
}

/// The DC-3 as imported from DLR's deck: its own GRID, CBAR, CONM2 and RBE2 numbers come back,
/// so the mapping only names components, controls and the stations it renames.
#[test]
fn dc3_round_trips_with_its_own_ids() {
    let (m, x) = round_trip("dc3");
    for c in &x.mapping.components {
        assert!(c.nodes.is_empty() && c.elements.is_empty() && c.masses.is_empty());
    }
    assert!(x.mapping.connections.is_empty(), "RBE2s keep their IDs");
    assert!(x.bulk.contains("64090001"));
    let controls: Vec<&str> = m
        .components
        .iter()
        .flat_map(|c| &c.lifting_surfaces)
        .filter_map(|s| s.control_surface.as_ref().map(|c| c.variable.as_str()))
        .collect();
    assert!(controls.contains(&"elevator") && controls.contains(&"right_aileron"));
}

/// Without the mapping a Nastran reader takes the standard cards: the same grids, beams and
/// CONM2s, the same total mass (distributed ρ·A and NSM plus the CONM2s).
#[test]
fn without_the_mapping_the_standard_cards_carry_the_structure() {
    // The DC-3's aero cards are left out: a reading without the mapping gives each panel to the
    // nearest beam, and the root strips of its fin lie nearer the tailplane's beam. Its
    // monitoring stations go too: the outboard ones name their own axes, a CORD2R.
    let aero = [
        "CAERO1", "PAERO1", "AEFACT", "AESURF", "AELIST", "CORD2R", "MONPNT1", "AECOMP", "SET1",
    ];
    for (name, skip) in [("gbj", &[][..]), ("vfa", &[][..]), ("dc3", &aero[..])] {
        let model = example(name);
        let x = export_stick_model(&model).expect("exports");
        let options = skip.iter().fold(ReadOptions::default(), |o, c| o.ignore(c));
        let deck = read_bulk_str(&x.bulk, "model.bdf", &options).expect("reads");
        let plain = import_stick_model(&deck, &ImportOptions::default()).expect("imports");
        let count = |m: &StickModel, f: fn(&flexloads::model::Component) -> usize| -> usize {
            m.components.iter().map(f).sum()
        };
        for f in [
            |c: &flexloads::model::Component| c.nodes.len(),
            |c: &flexloads::model::Component| c.elements.len(),
            |c: &flexloads::model::Component| c.masses.len(),
        ] {
            assert_eq!(count(&plain.model, f), count(&model, f), "{name}");
        }
        let mass = |m: &StickModel| {
            let v = m.clone().validate().expect("validates");
            LinearStructure::new(&v)
                .expect("assembles")
                .mass_properties()
                .mass
        };
        let (a, b) = (mass(&model), mass(&plain.model));
        println!("{name}: mass {a:.6} kg, read without mapping {b:.6} kg");
        assert!((a - b).abs() <= 1e-9 * a, "{name}: {a} vs {b}");
    }
}

#[test]
fn an_invalid_model_is_refused_with_its_json_path() {
    let mut model = example("goland");
    model.components[0].elements[3].section.ei1 = -1.0;
    match export_stick_model(&model) {
        Err(ExportError::Model(ModelError::Invalid(issues))) => {
            assert!(
                issues
                    .iter()
                    .any(|i| i.path.contains("elements[3].section.ei1"))
            );
        }
        other => panic!("expected a validation error, got {other:?}"),
    }
}

/// The mapping's names are checked against the deck: a CBAR of another component, a PBAR or
/// MONPNT1 the deck lacks, a panel listed twice.
#[test]
fn mapping_names_that_miss_the_deck_are_refused_with_their_path() {
    let x = export_stick_model(&example("gbj")).expect("exports");
    let deck = read_bulk_str(&x.bulk, "gbj.bdf", &ReadOptions::default()).expect("reads");
    let refused = |edit: &dyn Fn(&mut ComponentMap)| -> String {
        let mut map = x.mapping.clone();
        edit(&mut map);
        match import_stick_model(
            &deck,
            &ImportOptions {
                name: None,
                components: Some(map),
            },
        ) {
            Ok(_) => panic!("accepted"),
            Err(e) => e.to_string(),
        }
    };
    let e = refused(&|m| {
        let (id, name) = m.components[1].elements.pop_first().expect("named element");
        m.components[0].elements.insert(id, name);
    });
    assert!(e.contains("$.components[0].elements."), "{e}");
    let e = refused(&|m| {
        m.sections.insert(999, Default::default());
    });
    assert!(e.contains("$.sections.999"), "{e}");
    let e = refused(&|m| {
        m.monitoring_stations.insert("NOPE".into(), "x".into());
    });
    assert!(e.contains("$.monitoring_stations.NOPE"), "{e}");
    let e = refused(&|m| {
        let first = m.components[1].lifting_surfaces[0].caero[0];
        m.components[1].lifting_surfaces[0].caero.push(first);
    });
    assert!(
        e.contains("lifting_surfaces[0].caero[") && e.contains("already"),
        "{e}"
    );
}

/// The commands: `export nastran -o` writes the deck and `<stem>.components.json` beside it,
/// `import nastran --components` reads them back, `--split 2` doubles the elements.
#[test]
fn export_and_import_commands_round_trip() {
    let bin = env!("CARGO_BIN_EXE_flexloads");
    let dir = std::env::temp_dir().join(format!("flexloads_export_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let deck = dir.join("vfa.bdf");
    let run = |args: &[&str]| {
        let out = std::process::Command::new(bin)
            .args(args)
            .output()
            .expect("runs");
        assert!(
            out.status.success(),
            "flexloads {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    let model = format!("{EXAMPLES}/vfa.json");
    let deck_s = deck.display().to_string();
    run(&["export", "nastran", &model, "-o", &deck_s]);
    let mapping = dir.join("vfa.components.json");
    assert!(mapping.exists(), "the mapping beside the deck");
    for (split, file) in [("1", "back.json"), ("2", "split.json")] {
        let out = dir.join(file).display().to_string();
        let map = mapping.display().to_string();
        run(&[
            "import",
            "nastran",
            &deck_s,
            "--components",
            &map,
            "--split",
            split,
            "-o",
            &out,
        ]);
    }
    let read = |f: &str| -> StickModel {
        StickModel::from_json_str(&std::fs::read_to_string(dir.join(f)).expect("written"))
            .expect("parses")
    };
    assert_close(
        &json(&example("vfa")),
        &json(&read("back.json")),
        ROUND_OFF,
        "$",
    );
    let count = |m: &StickModel| m.components.iter().map(|c| c.elements.len()).sum::<usize>();
    assert_eq!(count(&read("split.json")), 2 * count(&example("vfa")));
    let _ = std::fs::remove_dir_all(&dir);
}
