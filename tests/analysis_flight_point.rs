//! Flight points of an analysis request given by ISA altitude and one airspeed (issue 18,
//! point 2), their errors by JSON path, and the GBJ with and without Prandtl–Glauert
//! compressibility: the paper gust at M 0.41 and a VC point at 35 000 ft, M 0.8 (point 3).

use flexloads::analysis::{AnalysisRequest, Compressibility, KinematicsChoice, run_analysis};
use flexloads::model::read_document;
use flexloads::reference::gbj;

fn paper_request() -> serde_json::Value {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/gbj-paper-gust.json");
    let text = std::fs::read_to_string(path).expect("example request");
    serde_json::from_str(&text).expect("JSON")
}

fn with_flight(flight: serde_json::Value) -> Result<AnalysisRequest, String> {
    let mut v = paper_request();
    v["flight"] = flight;
    let bytes = serde_json::to_vec(&v).expect("JSON");
    read_document::<AnalysisRequest>(&bytes)
        .map_err(|i| format!("{} {} {}", i.path, i.code, i.found))
}

fn issue_paths(flight: serde_json::Value) -> Vec<String> {
    let r = with_flight(flight).expect("parses");
    r.issues().into_iter().map(|i| i.path).collect()
}

#[test]
fn altitude_and_one_airspeed_give_the_flight_and_round_trip() {
    let r = with_flight(serde_json::json!({"altitude": 10668.0, "mach": 0.8})).expect("parses");
    assert!(r.issues().is_empty(), "{:?}", r.issues());
    let report = r.flight.report();
    println!("FL350 M0.8: {report:?}");
    assert_eq!(report.compressibility, Compressibility::PrandtlGlauert);
    assert!((report.mach.expect("known") - 0.8).abs() < 1e-12);
    assert!((r.flight.airspeed - report.tas).abs() < 1e-12);
    // The request serialises in the form it was given and reads back to the same flight.
    let text = serde_json::to_string(&r.flight).expect("serialises");
    assert_eq!(text, r#"{"load_factor":1.0,"altitude":10668.0,"mach":0.8}"#);
    let back = with_flight(serde_json::from_str(&text).expect("JSON")).expect("parses");
    assert_eq!(back.flight, r.flight);
    // The density form keeps its JSON (and so its run keys) unchanged.
    let d = with_flight(serde_json::json!({"density": 1.225, "airspeed": 140.0})).expect("parses");
    assert_eq!(
        serde_json::to_string(&d.flight).expect("serialises"),
        r#"{"density":1.225,"airspeed":140.0,"load_factor":1.0}"#
    );
    assert_eq!(d.flight.compressibility_used(), Compressibility::None);
    assert_eq!(d.flight.report().mach, None);
    // CAS, EAS and TAS at the same point give the same density and TAS.
    for field in ["eas", "tas", "cas"] {
        let value = match field {
            "eas" => report.eas,
            "tas" => report.tas,
            _ => report.cas.expect("known"),
        };
        let other =
            with_flight(serde_json::json!({"altitude": 10668.0, field: value})).expect("parses");
        assert!((other.flight.airspeed - report.tas).abs() < 1e-9, "{field}");
        assert_eq!(other.flight.density, r.flight.density);
    }
}

#[test]
fn flight_errors_name_their_json_path() {
    let form = |f: serde_json::Value| with_flight(f).expect_err("refused");
    let mixed = form(serde_json::json!({"density": 1.0, "airspeed": 100.0, "altitude": 0.0}));
    assert!(mixed.starts_with("$.flight mixed_flight_forms"), "{mixed}");
    let two = form(serde_json::json!({"altitude": 0.0, "tas": 100.0, "mach": 0.3}));
    assert!(two.starts_with("$.flight missing_flight_form"), "{two}");
    let none = form(serde_json::json!({"altitude": 0.0}));
    assert!(none.contains("without an airspeed"), "{none}");
    assert_eq!(
        issue_paths(serde_json::json!({"altitude": 25000.0, "mach": 0.5})),
        ["$.flight.altitude"]
    );
    assert_eq!(
        issue_paths(serde_json::json!({"altitude": 0.0, "mach": 0.9})),
        ["$.flight.mach"]
    );
    assert_eq!(
        issue_paths(serde_json::json!({"altitude": 11000.0, "tas": 280.0})),
        ["$.flight.tas"]
    );
    assert_eq!(
        issue_paths(serde_json::json!({"altitude": 0.0, "cas": 400.0})),
        ["$.flight.cas"]
    );
    assert_eq!(
        issue_paths(serde_json::json!({"density": 1.225, "airspeed": 140.0,
                                        "compressibility": "prandtl_glauert"})),
        ["$.flight.compressibility"]
    );
}

/// Wing-root bending (max, 1-g) of the first station per kinematics, and the flight report.
fn root_bending(flight: serde_json::Value) -> Vec<(f64, f64, f64)> {
    let mut request = with_flight(flight).expect("parses");
    request.kinematics = KinematicsChoice::Both;
    let model = gbj(2).validate().expect("GBJ");
    let (result, _) = run_analysis(&request, &model).expect("runs");
    println!("{:?}\n{}", result.flight, result.assumptions[1]);
    result
        .runs
        .iter()
        .map(|r| {
            let s = &r.stations[0];
            println!(
                "  {}: 1-g {:.4e}, max {:.4e}, min {:.4e}",
                s.station, s.one_g, s.max, s.min
            );
            (s.one_g, s.max, s.min)
        })
        .collect()
}

/// The GBJ paper gust at sea level, 140 m/s TAS (M 0.41): Prandtl–Glauert raises the wing
/// lift slope (2D factor 1/β = 1.097, less on the finite wing), so the gust increment of the
/// root bending grows, by less than 1/β; the 1-g moment (lift = weight) barely moves.
#[test]
fn gbj_paper_gust_with_and_without_compressibility() {
    let incompressible = root_bending(serde_json::json!({"altitude": 0.0, "tas": 140.0,
                                                         "compressibility": "none"}));
    let compressible = root_bending(serde_json::json!({"altitude": 0.0, "tas": 140.0}));
    let beta = (1.0f64 - (140.0f64 / 340.294).powi(2)).sqrt();
    for (i, c) in incompressible.iter().zip(&compressible) {
        let ratio = (c.1 - c.0) / (i.1 - i.0);
        println!(
            "gust increment ratio (PG / none) {ratio:.4}, 1/β {:.4}",
            1.0 / beta
        );
        assert!(ratio > 1.0 && ratio < 1.0 / beta, "{ratio}");
        assert!(((c.0 - i.0) / i.0).abs() < 0.05);
    }
}

/// A VC point at 35 000 ft (10 668 m), M 0.8, the paper gust: runs with Prandtl–Glauert
/// (β = 0.6) and without; the numbers are in the report of issue 18.
#[test]
fn gbj_vc_point_at_35000_ft_mach_0_8() {
    let incompressible = root_bending(serde_json::json!({"altitude": 10668.0, "mach": 0.8,
                                                         "compressibility": "none"}));
    let compressible = root_bending(serde_json::json!({"altitude": 10668.0, "mach": 0.8}));
    for (i, c) in incompressible.iter().zip(&compressible) {
        let ratio = (c.1 - c.0) / (i.1 - i.0);
        println!(
            "gust increment ratio (PG / none) {ratio:.4}, 1/β {:.4}",
            1.0 / 0.6
        );
        assert!(ratio > 1.0 && ratio < 1.0 / 0.6, "{ratio}");
    }
}
