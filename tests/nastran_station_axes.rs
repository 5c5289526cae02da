//! MONPNT1 with CD ≠ 0 (QRG, MONPNT1; CORD2R): a monitoring station imported in its own axes,
//! resolved through nested coordinate systems, and the DC-3's outboard stations in CORD2R 641.

use std::path::{Path, PathBuf};

use flexloads::model::nastran::stick::{ComponentMap, ImportOptions, Imported, import_stick_model};
use flexloads::model::nastran::{BulkDeck, ReadOptions, read_bulk, read_bulk_str};

const DC3: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/dc3");
const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples");

fn import(d: &BulkDeck, map: Option<&str>) -> Result<Imported, String> {
    let components = map.map(|m| ComponentMap::from_json_str(m).expect("mapping parses"));
    import_stick_model(
        d,
        &ImportOptions {
            name: None,
            components,
        },
    )
    .map_err(|e| e.to_string())
}

fn assert_close(a: [f64; 3], b: [f64; 3]) {
    assert!((0..3).all(|k| (a[k] - b[k]).abs() < 1e-12), "{a:?} ≠ {b:?}");
}

/// A cantilever of two CBARs along basic y (L = 4 m), clamped at grid 1, `extra` appended
/// from line 10.
fn cantilever(extra: &str) -> BulkDeck {
    let text = format!(
        "GRID,1,,0.,0.,0.\nGRID,2,,0.,2.,0.\nGRID,3,,0.,4.,0.\n\
         CBAR,11,7,1,2,0.,0.,1.\nCBAR,12,7,2,3,0.,0.,1.\n\
         PBAR,7,70,3.0E-3,2.0E-6,8.0E-6,5.0E-6\nMAT1,70,7.0+10,2.7+10,0.3\n\
         CONM2,99,3,,1.0\nSPC1,1,123456,1\n{extra}"
    );
    read_bulk_str(&text, "cantilever.bdf", &ReadOptions::default()).expect("deck reads")
}

fn read(path: PathBuf) -> BulkDeck {
    read_bulk(&path, &ReadOptions::default()).expect("reads")
}

/// The DC-3 structure, its monitoring stations and every file of `aero/*/` in path order.
fn dc3_with_aero() -> BulkDeck {
    let dc3 = Path::new(DC3);
    let mut d = read(dc3.join("fem/structure_only.bdf"));
    d.append(read(dc3.join("fem/export_monitoring-stations.csv")));
    let mut aero: Vec<PathBuf> = std::fs::read_dir(dc3.join("aero"))
        .expect("aero folder")
        .flat_map(|c| std::fs::read_dir(c.expect("entry").path()).expect("component folder"))
        .map(|f| f.expect("file").path())
        .collect();
    aero.sort();
    for f in aero {
        d.append(read(f));
    }
    d
}

/// MONPNT1 CD: the station's axes are the CD system in basic, resolved through a nested RID
/// chain (system 20 is system 10 turned 30° about its x axis; 10 is basic turned 90° about z).
#[test]
fn monpnt1_output_axes_through_nested_frames() {
    let cards = "CORD2R,10,0,0.,0.,0.,0.,0.,1.\n,0.,1.,0.\n\
                 CORD2R,20,10,0.,0.,0.,0.,-.5,.86602540378443865\n,1.,0.,0.\n\
                 MONPNT1 TIPM\n          123456TIPM           0      0.      4.      0.      20\n";
    let d = cantilever(cards);
    let m = import(&d, None).expect("imports").model;
    let axes = m.monitoring_stations[0]
        .axes
        .as_ref()
        .expect("axes from CD");
    let (s, c) = 30f64.to_radians().sin_cos();
    assert_close(axes.x, [0.0, 1.0, 0.0]);
    assert_close(axes.y, [-c, 0.0, s]);
    assert_close(axes.z, [s, 0.0, c]);
    m.clone().validate().expect("valid");
    // CD 0 keeps the station in the element axes only; an unknown CD is refused at its field.
    let plain = cantilever(
        "MONPNT1 TIPM\n          123456TIPM           0      0.      4.      0.       0\n",
    );
    assert!(
        import(&plain, None)
            .expect("imports")
            .model
            .monitoring_stations[0]
            .axes
            .is_none()
    );
    let unknown = cantilever(
        "MONPNT1 TIPM\n          123456TIPM           0      0.      4.      0.      77\n",
    );
    let Err(e) = import(&unknown, None) else {
        panic!("CD 77 accepted")
    };
    assert!(
        ["cantilever.bdf:11", "MONPNT1", "field 15", "CORD2R 77"]
            .iter()
            .all(|p| e.contains(p)),
        "{e}"
    );
}

/// The DC-3's outboard stations WR09…WR31 give CD 641, a CORD2R with z up and x from A to
/// C = (8.1000, 3.6625, 0.1973): their axes are that frame; the inboard ones (CD 0) have none.
#[test]
fn dc3_stations_with_cd_641_import_in_its_axes() {
    let map = std::fs::read_to_string(Path::new(EXAMPLES).join("dc3-components.json"))
        .expect("mapping file");
    let m = import(&dc3_with_aero(), Some(&map)).expect("imports").model;
    let station = |name: &str| {
        m.monitoring_stations
            .iter()
            .find(|s| s.name == name)
            .unwrap_or_else(|| panic!("{name}"))
    };
    assert!(station("WR01").axes.is_none() && station("WR07").axes.is_none());
    let (dx, dy) = (8.1000 - 8.01838, 3.6625 - 3.6800);
    let l = f64::hypot(dx, dy);
    let (cos, sin) = (dx / l, dy / l);
    for name in ["WR09", "WR31"] {
        let a = station(name).axes.as_ref().expect("axes");
        println!("{name}: x {:?} y {:?} z {:?}", a.x, a.y, a.z);
        assert_close(a.x, [cos, sin, 0.0]);
        assert_close(a.y, [-sin, cos, 0.0]);
        assert_close(a.z, [0.0, 0.0, 1.0]);
    }
    let turned = m
        .monitoring_stations
        .iter()
        .filter(|s| s.axes.is_some())
        .count();
    println!(
        "{turned} of {} stations in their own axes",
        m.monitoring_stations.len()
    );
    assert!(turned >= 2 && turned < m.monitoring_stations.len());
    m.clone().validate().expect("valid");
}
