//! The typed structural layer (GRID, CORD1R/CORD2R, CONM2, CBAR, PBAR, MAT1, RBE2) and the CONM2
//! mass properties, checked against the DC-3 README and hand-worked coordinate-system cases.

use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};

use flexloads::model::nastran::{
    BarOrientation, BulkDeck, MassProperties, NastranError, ReadOptions, StructuralModel,
    conm2_mass, read_bulk, read_bulk_str, read_bulk_with,
};
use proptest::prelude::*;

const DC3: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/dc3");

fn dc3(relative: &str) -> PathBuf {
    Path::new(DC3).join(relative)
}

fn structure() -> BulkDeck {
    read_bulk(dc3("fem/structure_only.bdf"), &ReadOptions::default()).unwrap()
}

/// `value` equals `printed` to the digits printed (half a unit of the last printed decimal).
fn assert_printed(what: &str, value: f64, printed: f64, decimals: i32) {
    let half = 0.5 * 10f64.powi(-decimals);
    assert!(
        (value - printed).abs() <= half,
        "{what}: computed {value:.9}, README prints {printed:.*}",
        decimals as usize
    );
}

fn assert_mass(what: &str, p: &MassProperties, mass: f64, cg: [f64; 3]) {
    let c = p.cg.unwrap();
    println!(
        "{what}: {} CONM2, mass {:.9} kg, CG ({:.9}, {:.9}, {:.9}) m",
        p.count, p.mass, c[0], c[1], c[2]
    );
    assert_printed(&format!("{what} mass"), p.mass, mass, 3);
    for k in 0..3 {
        assert_printed(&format!("{what} CG[{k}]"), c[k], cg[k], 4);
    }
}

#[test]
fn dc3_structure_only_mass_cg_and_inertia() {
    let model = StructuralModel::from_deck(&structure()).unwrap();
    let p = model.conm2_mass().unwrap();
    assert_eq!(p.count, 104);
    assert_mass("structure only", &p, 5174.301, [9.4483, 0.0, 0.6303]);
    let i = p.inertia;
    println!(
        "inertia about CG: Ixx {:.3}, Iyy {:.3}, Izz {:.3}, xz {:.3}, xy {:.3e}, yz {:.3e}",
        i[0][0], i[1][1], i[2][2], -i[0][2], i[0][1], i[1][2]
    );
    assert_printed("Ixx", i[0][0], 63060.0, 0);
    assert_printed("Iyy", i[1][1], 94067.0, 0);
    assert_printed("Izz", i[2][2], 146933.0, 0);
    assert_printed("integral xz dm", -i[0][2], 10109.0, 0);
    assert!(i[0][1].abs() < 1e-6 && i[1][2].abs() < 1e-6);
    assert_eq!(i[0][2], i[2][0]);
}

#[test]
fn dc3_mass_case_m3() {
    let m3 = read_bulk(dc3("fem/mass_case_M3_payload.bdf"), &ReadOptions::default()).unwrap();
    let payload = conm2_mass(&{
        let mut d = structure();
        d.cards.retain(|c| c.name != "CONM2");
        d.append(m3.clone());
        d
    })
    .unwrap();
    assert_eq!(payload.count, 16);
    assert_printed("payload mass", payload.mass, 6709.682, 3);
    assert_printed("payload CG x", payload.cg.unwrap()[0], 7.9862, 4);
    assert_printed("payload CG z", payload.cg.unwrap()[2], 0.0660, 4);

    let mut deck = structure();
    deck.append(m3);
    let p = conm2_mass(&deck).unwrap();
    assert_eq!(p.count, 120);
    assert_mass("M3", &p, 11883.983, [8.6228, 0.0, 0.3117]);

    // The same through one top file that includes both (a resolver reading the disk).
    let top = "INCLUDE 'structure_only.bdf'\nINCLUDE 'mass_case_M3_payload.bdf'\n";
    let disk = |p: &Path| std::fs::read(p);
    let both = read_bulk_with(
        top.as_bytes(),
        dc3("fem/m3.bdf"),
        &ReadOptions::default(),
        &disk,
    )
    .unwrap();
    assert_eq!(conm2_mass(&both).unwrap(), p);
}

#[test]
fn dc3_component_masses_match_the_readme_table() {
    let model = StructuralModel::from_deck(&structure()).unwrap();
    let rows: [(&str, usize, f64, [f64; 3]); 8] = [
        ("export_FUS.csv", 11, 1407.800, [11.0734, 0.0, 1.5500]),
        ("export_left-nacell.csv", 3, 941.900, [5.8972, -2.7450, 0.0]),
        ("export_right-nacell.csv", 3, 941.900, [5.8972, 2.7450, 0.0]),
        (
            "export_left-wing.csv",
            31,
            808.151,
            [10.5669, -4.0910, 0.2846],
        ),
        (
            "export_right-wing.csv",
            31,
            808.151,
            [10.5669, 4.0910, 0.2846],
        ),
        ("export_left-ht.csv", 8, 75.599, [19.4060, -1.4547, 1.8670]),
        ("export_right-ht.csv", 8, 75.599, [19.4060, 1.4547, 1.8670]),
        ("export_vt.csv", 9, 115.201, [18.8924, 0.0, 2.9236]),
    ];
    for (file, n, mass, cg) in rows {
        let p = model
            .conm2_mass_where(|m| m.origin.file.file_name().is_some_and(|f| f == file))
            .unwrap();
        assert_eq!(p.count, n, "{file}");
        assert_mass(file, &p, mass, cg);
    }
}

#[test]
fn dc3_typed_cards() {
    let model = StructuralModel::from_deck(&structure()).unwrap();
    let counts = [
        model.grids.len(),
        model.cbar.len(),
        model.pbar.len(),
        model.mat1.len(),
        model.conm2.len(),
        model.rbe2.len(),
        model.coords.len(),
    ];
    assert_eq!(counts, [278, 82, 82, 5, 104, 93, 5]);
    assert!(model.untyped.is_empty(), "{:?}", model.untyped);
    assert!(model.grids.values().all(|g| g.cp == 0 && g.cd == 0));
    assert_eq!(model.conm2.values().filter(|m| m.cid == 0).count(), 42);
    assert_eq!(model.conm2.values().filter(|m| m.cid == -1).count(), 62);

    // The nacelle CONM2s carry a stray 0.00 in continuation field 8 (position 15): warnings.
    assert_eq!(model.warnings.len(), 6, "{:#?}", model.warnings);
    for w in &model.warnings {
        assert!(w.at.file.to_string_lossy().contains("nacell.csv"), "{w}");
        assert!(
            w.to_string()
                .contains("field 15 ('0.00') is not defined for CONM2"),
            "{w}"
        );
    }

    let g = &model.grids[&100001];
    assert_eq!(g.x, [2.0, 0.0, 1.55]);
    assert_eq!(
        model.grid_position(54090001).unwrap(),
        [8.01838, -5.97e-18, 0.197264]
    );
    let mat = &model.mat1[&540001];
    assert_eq!(
        (mat.e, mat.g, mat.nu, mat.rho),
        (Some(7.0e10), Some(2.69e10), Some(0.3), 0.0)
    );
    let pbar = &model.pbar[&5408001];
    assert_eq!(
        (pbar.mid, pbar.a, pbar.i1, pbar.i2, pbar.j, pbar.nsm),
        (540001, 3.553e-2, 4.375e-4, 2.553e-3, 2.663e-3, 0.0)
    );
    assert_eq!((pbar.k1, pbar.k2), (None, None));
    let bar = &model.cbar[&5408001];
    assert_eq!((bar.pid, bar.ga, bar.gb), (5408001, 54090001, 54090002));
    assert_eq!(bar.orientation, BarOrientation::Vector([0.0, 0.0, 1.0]));
    let rbe = &model.rbe2[&100000];
    assert_eq!(rbe.gn, 100004);
    assert_eq!(rbe.cm.to_string(), "123456");
    assert_eq!(
        rbe.gm,
        [
            100001, 100002, 100003, 100005, 100006, 100007, 100008, 100009, 100010, 100011
        ]
    );
    let wing_mass = &model.conm2[&5410001];
    assert_eq!((wing_mass.cid, wing_mass.mass), (-1, 59.72));
    assert_eq!(wing_mass.offset, [10.5112, 0.0, 0.1747]);
    assert_eq!(wing_mass.inertia, [0.0, 0.0, 37.9722, 0.0, 0.0, 0.0]);

    // left-wing.CORD2R_LREFAX states its direction cosines in a comment: ex = x, ey = -y, ez = -z.
    let f = model.frame(5409001).unwrap();
    let expected = [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];
    for (axis, want) in f.axes.iter().zip(expected) {
        for k in 0..3 {
            assert!((axis[k] - want[k]).abs() < 1e-12, "{:?}", f.axes);
        }
    }
    assert_eq!(f.origin, [8.01838, -5.9e-18, 0.197264]);
}

fn model(text: &str) -> Result<StructuralModel, NastranError> {
    StructuralModel::from_deck(&read_bulk_str(text, "c.bdf", &ReadOptions::default())?)
}

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    (0..3).all(|k| (a[k] - b[k]).abs() < 1e-12)
}

/// System 1 (RID 0): origin (1,0,0), x = basic y, y = −basic x, z = basic z.
/// System 2 (RID 1): origin (1,0,5) in basic, x = −basic x, y = basic z, z = basic y.
/// System 3 (CORD1R) through grids 11, 12 and 13, grid 13 given in system 2.
/// System 4 (RID 3) repeats system 3's axes: a CORD2R chained through a CORD1R.
const SYSTEMS: &str = "\
CORD2R,1,0,1.,0.,0.,1.,0.,1.,+
+,1.,1.,0.
CORD2R,2,1,0.,0.,5.,1.,0.,5.,+
+,0.,1.,5.
CORD1R,3,11,12,13
CORD2R,4,3,0.,0.,0.,0.,0.,1.,+
+,1.,0.,0.
GRID,10,2,1.,2.,3.
GRID,11,,0.,0.,0.
GRID,12,0,0.,0.,2.
GRID,13,2,-1.,0.,-3.
CONM2,100,10,2,2.,1.,0.,0.,,+
+,1.,.5,2.,0.,0.,3.
CONM2,101,11,-1,1.,4.,0.,0.
CONM2,102,12,0,1.,0.,1.,0.
";

#[test]
fn coordinate_systems_chain_through_rid_and_grids() {
    let m = model(SYSTEMS).unwrap();
    let f1 = m.frame(1).unwrap();
    assert!(close(f1.axes[0], [0.0, 1.0, 0.0]) && close(f1.axes[1], [-1.0, 0.0, 0.0]));
    let f2 = m.frame(2).unwrap();
    assert!(close(f2.origin, [1.0, 0.0, 5.0]));
    assert!(close(f2.axes[0], [-1.0, 0.0, 0.0]) && close(f2.axes[1], [0.0, 0.0, 1.0]));
    assert!(close(f2.axes[2], [0.0, 1.0, 0.0]));
    assert!(close(m.grid_position(10).unwrap(), [0.0, 3.0, 7.0]));
    assert!(close(m.grid_position(13).unwrap(), [2.0, -3.0, 5.0]));
    let f3 = m.frame(3).unwrap();
    let s = 13f64.sqrt();
    assert!(close(f3.axes[0], [2.0 / s, -3.0 / s, 0.0]), "{:?}", f3.axes);
    assert!(close(f3.axes[1], [3.0 / s, 2.0 / s, 0.0]));
    assert!(close(f3.axes[2], [0.0, 0.0, 1.0]));
    let f4 = m.frame(4).unwrap();
    for k in 0..3 {
        assert!(close(f4.axes[k], f3.axes[k]));
    }
}

#[test]
fn conm2_in_other_systems_offsets_and_inertia() {
    let m = model(SYSTEMS).unwrap();
    let a = m.place_conm2(&m.conm2[&100]).unwrap();
    assert!(
        close(a.cg, [-1.0, 3.0, 7.0]),
        "offset along system 2's x = −basic x: {:?}",
        a.cg
    );
    // Local x, y, z are basic −x, z, y: I11 → Ixx, I22 → Izz, I33 → Iyy; −I21 on (x, y) → (−x, z).
    let t = a.inertia;
    assert!((t[0][0] - 1.0).abs() < 1e-12 && (t[2][2] - 2.0).abs() < 1e-12);
    assert!((t[1][1] - 3.0).abs() < 1e-12);
    assert!((t[0][2] - 0.5).abs() < 1e-12 && (t[2][0] - 0.5).abs() < 1e-12);
    assert!(t[0][1].abs() < 1e-12 && t[1][2].abs() < 1e-12);
    assert!(close(
        m.place_conm2(&m.conm2[&101]).unwrap().cg,
        [4.0, 0.0, 0.0]
    ));
    assert!(close(
        m.place_conm2(&m.conm2[&102]).unwrap().cg,
        [0.0, 1.0, 2.0]
    ));
    let p = m.conm2_mass().unwrap();
    assert_eq!(p.mass, 4.0);
    assert!(close(p.cg.unwrap(), [0.5, 1.75, 4.0]));
    // Parallel axis: Ixx = Σ I + Σ m (dy² + dz²) about the CG.
    let d: [[f64; 3]; 3] = [[-1.5, 1.25, 3.0], [3.5, -1.75, -4.0], [-0.5, -0.75, -2.0]];
    let ms: [f64; 3] = [2.0, 1.0, 1.0];
    let ixx: f64 = 1.0
        + (0..3)
            .map(|i| ms[i] * (d[i][1].powi(2) + d[i][2].powi(2)))
            .sum::<f64>();
    assert!((p.inertia[0][0] - ixx).abs() < 1e-9);
    let ixz: f64 = 0.5 - (0..3).map(|i| ms[i] * d[i][0] * d[i][2]).sum::<f64>();
    assert!((p.inertia[0][2] - ixz).abs() < 1e-9);
}

#[test]
fn model_errors_name_file_line_and_card() {
    let cases: [(&str, &str); 10] = [
        (
            "CORD2R,5,6\nCORD2R,6,5,,,,1.\n",
            "c.bdf:1: CORD2R 5: cannot be resolved to basic: systems 5, 6",
        ),
        (
            "CORD2R,5,9\n",
            "c.bdf:1: CORD2R 5: RID 9: no coordinate system with this ID",
        ),
        (
            "CORD2C,9\nGRID,1,9\n",
            "c.bdf:2: GRID 1: CP 9 is a CORD2C; only rectangular systems (CORD1R, CORD2R) are supported",
        ),
        (
            "CORD2R,5,0,0.,0.,0.,0.,0.,1.,+\n+,0.,0.,2.\n",
            "c.bdf:1: CORD2R 5: degenerate",
        ),
        (
            "GRID,1\nGRID,2\nGRID,1\n",
            "c.bdf:3: GRID 1: ID 1 is already used by GRID at c.bdf:1",
        ),
        (
            "GRID,1\nCONM2,1,1,,1.\nRBE2,1,1,123,2\n",
            "c.bdf:3: RBE2 1: ID 1 is already used by CONM2",
        ),
        (
            "CONM2,1,7,,1.\n",
            "c.bdf:1: CONM2 1: G 7: no GRID with this ID",
        ),
        (
            "GRID,1\nGRID,2\nCBAR,3,4,1,2,0.,0.,1.\n",
            "c.bdf:3: CBAR 3: PID 4: no PBAR or PBARL with this ID",
        ),
        (
            "GRID,1\nCONM2,1,1,,1\n",
            "c.bdf:2:12: CONM2 1 (card at line 2), field 4: expected a real",
        ),
        (
            "RBE2,1,2,1237,3\n",
            "c.bdf:1:10: RBE2 1 (card at line 1), field 3: expected component",
        ),
    ];
    for (text, start) in cases {
        let e = model(text).unwrap_err().to_string();
        assert!(
            e.starts_with(start),
            "{text:?}\n  got      {e}\n  expected {start}"
        );
    }
}

/// The DC-3 structure files in memory, keyed by their normalised paths (read once).
fn dc3_files() -> BTreeMap<PathBuf, Vec<u8>> {
    static FILES: std::sync::OnceLock<BTreeMap<PathBuf, Vec<u8>>> = std::sync::OnceLock::new();
    FILES
        .get_or_init(|| {
            structure()
                .files
                .iter()
                .map(|f| (f.clone(), std::fs::read(f).unwrap()))
                .collect()
        })
        .clone()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, failure_persistence: None, ..ProptestConfig::default() })]

    /// A DC-3 file corrupted (bytes replaced, a line dropped, or cut short) gives a model and
    /// masses, or an error that names a file and a line of it — never a panic.
    #[test]
    fn corrupted_dc3_structure_never_panics(
        which in any::<proptest::sample::Index>(),
        edits in proptest::collection::vec((any::<proptest::sample::Index>(), any::<u8>()), 0..6),
        drop_line in proptest::option::of(any::<proptest::sample::Index>()),
        cut in proptest::option::of(any::<proptest::sample::Index>()),
    ) {
        let mut files = dc3_files();
        let names: Vec<PathBuf> = files.keys().cloned().collect();
        let target = names[which.index(names.len())].clone();
        let bytes = files.get_mut(&target).unwrap();
        for (at, b) in edits {
            let k = at.index(bytes.len());
            bytes[k] = b;
        }
        if let Some(line) = drop_line {
            let mut lines: Vec<&[u8]> = bytes.split(|&b| b == b'\n').collect();
            lines.remove(line.index(lines.len()));
            *bytes = lines.join(&b'\n');
        }
        if let Some(c) = cut {
            bytes.truncate(c.index(bytes.len() + 1));
        }
        let lines: BTreeMap<PathBuf, usize> = files
            .iter()
            .map(|(p, b)| (p.clone(), b.split(|&c| c == b'\n').count()))
            .collect();
        let top = dc3("fem/structure_only.bdf");
        let resolver = |p: &Path| -> io::Result<Vec<u8>> {
            files.get(p).cloned().ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, "gone"))
        };
        let result = read_bulk_with(&files[&top], &top, &ReadOptions::default(), &resolver)
            .and_then(|d| StructuralModel::from_deck(&d))
            .and_then(|m| m.conm2_mass());
        if let Err(e) = result {
            let text = e.to_string();
            let at = e.source_line().unwrap_or_else(|| panic!("no position: {text}"));
            prop_assert!(text.starts_with(&format!("{}:{}", at.file.display(), at.line)), "{}", text);
            let n = lines.get(&at.file).copied().unwrap_or_else(|| panic!("unknown file: {text}"));
            prop_assert!(at.line >= 1 && at.line <= n, "{}", text);
        }
    }
}
