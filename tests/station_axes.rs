//! Monitoring stations in their own axes (MONPNT1 with CD ≠ 0): the axes are validated as a
//! right-handed orthonormal frame with JSON paths; the six loads Fx … Mz at a station are the
//! element-axes loads turned into the station's axes (exact to round-off, linear and
//! nonlinear); a station without axes reports what it reported before.

mod common;

use flexloads::aero::{GustDirection, GustEncounter, GustProfile, GustSign};
use flexloads::analysis::{
    GustResponse, GustRunOptions, Quantity, RunResult, TrimOptions, gust_response, trim,
};
use flexloads::model::{MonitoringStation, StationAxes, StickModel, ValidatedModel};
use flexloads::reference::gbj;
use flexloads::structure::{ElementFrame, Kinematics};
use nalgebra::Vector3;

/// The jig frame of the element of station `name` (rows: element x, y, z in model axes).
fn element_axes(v: &ValidatedModel, name: &str) -> [[f64; 3]; 3] {
    let st = v
        .topology()
        .stations
        .iter()
        .find(|s| s.name == name)
        .expect("station");
    let e = v.topology().elements[st.element];
    let [a, b] = e.nodes.map(|n| v.topology().nodes[n].position);
    let frame = ElementFrame::new(&a, &b, &Vector3::from(v.element(st.element).orientation));
    let r = frame.rotation;
    [0, 1, 2].map(|i| [r[(i, 0)], r[(i, 1)], r[(i, 2)]])
}

fn rows_to_axes(r: [[f64; 3]; 3]) -> StationAxes {
    StationAxes {
        x: r[0],
        y: r[1],
        z: r[2],
    }
}

/// The element frame turned by `theta` about the element's x axis: y' = cos y + sin z.
fn turned(r: [[f64; 3]; 3], theta: f64) -> [[f64; 3]; 3] {
    let (s, c) = theta.sin_cos();
    let [x, y, z] = r.map(Vector3::from);
    let y2 = y * c + z * s;
    let z2 = z * c - y * s;
    [x.into(), y2.into(), z2.into()]
}

const TURN_DEG: f64 = 30.0;

/// GBJ with two more stations on the right wing root's element and end: one in the element's
/// own axes, one in them turned by [`TURN_DEG`] about the element axis.
fn gbj_with_axes() -> StickModel {
    let mut m = gbj(1);
    let root = m
        .monitoring_stations
        .iter()
        .find(|s| s.name == "wing_root_right")
        .expect("root")
        .clone();
    let r = element_axes(&m.clone().validate().expect("GBJ"), "wing_root_right");
    for (name, rows) in [
        ("root_element_axes", r),
        ("root_turned", turned(r, TURN_DEG.to_radians())),
    ] {
        m.monitoring_stations.push(MonitoringStation {
            name: name.into(),
            axes: Some(rows_to_axes(rows)),
            ..root.clone()
        });
    }
    m
}

fn run(model: &ValidatedModel, kinematics: Kinematics) -> (RunResult, GustResponse) {
    let system = common::gbj_aeroelastic(model, 1.0);
    let t = trim(&system, kinematics, &TrimOptions::default()).expect("trim");
    let profile =
        GustProfile::new(24.05, 15.24, GustDirection::Vertical, GustSign::Up).expect("gust");
    let gust = GustEncounter::new(profile, 140.0, -10.0).expect("encounter");
    let options = GustRunOptions {
        step: 0.005,
        duration: 0.25,
        ..GustRunOptions::default()
    };
    let r = gust_response(model, &system, &t, gust, &options).expect("run");
    (RunResult::new(&t.report, &r), r)
}

#[test]
fn rotated_station_axes_give_the_rotated_loads() {
    let v = gbj_with_axes().validate().expect("valid with axes");
    for kinematics in [Kinematics::Linear, Kinematics::Nonlinear] {
        let (result, r) = run(&v, kinematics);
        let h = |name: &str| r.stations.iter().find(|s| s.name == name).expect(name);
        let (plain, own, turned) = (
            h("wing_root_right"),
            h("root_element_axes"),
            h("root_turned"),
        );
        assert!(plain.axes.is_none());
        let own = own.axes.as_ref().expect("axes history");
        let turned = turned.axes.as_ref().expect("axes history");
        let largest = own
            .series()
            .iter()
            .flat_map(|s| s.iter())
            .fold(0.0_f64, |m, x| m.max(x.abs()));
        let (s, c) = TURN_DEG.to_radians().sin_cos();
        let mut worst = 0.0_f64;
        for k in 0..r.times.len() {
            let pairs = [
                // The element's own axes: the element-axes loads themselves.
                (own.mz[k], plain.bending_moment[k]),
                (own.my[k], plain.in_plane_moment[k]),
                (own.mx[k], plain.torsion[k]),
                (own.fy[k], plain.shear[k]),
                // Turned about x: x components kept, y and z rotated.
                (turned.fx[k], own.fx[k]),
                (turned.fy[k], c * own.fy[k] + s * own.fz[k]),
                (turned.fz[k], c * own.fz[k] - s * own.fy[k]),
                (turned.mx[k], own.mx[k]),
                (turned.my[k], c * own.my[k] + s * own.mz[k]),
                (turned.mz[k], c * own.mz[k] - s * own.my[k]),
            ];
            for (got, want) in pairs {
                worst = worst.max((got - want).abs());
            }
        }
        println!(
            "{kinematics:?}: largest load {largest:.4e}, worst difference {:.1e} of it",
            worst / largest
        );
        assert!(largest > 1e3, "the root carries load: {largest}");
        assert!(worst <= 1e-12 * largest, "{kinematics:?}: {worst:e}");

        let peaks = |name: &str, q: Quantity| result.peaks_of(name, q).expect("peaks");
        let turned_mz = peaks("root_turned", Quantity::Mz);
        let bending = peaks("wing_root_right", Quantity::BendingMoment);
        let in_plane = peaks("wing_root_right", Quantity::InPlaneMoment);
        let one_g = c * bending.one_g - s * in_plane.one_g;
        assert!(
            (turned_mz.one_g - one_g).abs() <= 1e-12 * largest,
            "{} vs {one_g}",
            turned_mz.one_g
        );
        assert!(result.peaks_of("wing_root_right", Quantity::Fx).is_err());
        assert!(result.units.contains_key("stations[].fx.max"));
        let json = serde_json::to_value(&result).expect("serialises");
        let stations = json["stations"].as_array().expect("stations");
        let plain = stations
            .iter()
            .find(|s| s["station"] == "wing_root_right")
            .expect("plain");
        assert!(plain.get("fx").is_none(), "no own-axes loads without axes");
    }
}

/// A model without station axes gives the same result as before: no Fx … Mz and no units of
/// them.
#[test]
fn stations_without_axes_report_only_the_element_axes_loads() {
    let v = gbj(1).validate().expect("GBJ");
    let (result, r) = run(&v, Kinematics::Linear);
    assert!(r.stations.iter().all(|s| s.axes.is_none()));
    assert!(!result.units.keys().any(|k| k.contains(".fx.")));
    let json = serde_json::to_string(&result).expect("serialises");
    for q in Quantity::STATION_AXES {
        assert!(
            !json.contains(&format!("\"{}\":", q.name())),
            "{}",
            q.name()
        );
    }
}

fn issues_of(m: StickModel) -> Vec<(String, String, String)> {
    match m.validate() {
        Ok(_) => panic!("accepted"),
        Err(e) => e
            .issues()
            .iter()
            .map(|i| (i.path.clone(), i.code.to_string(), i.expected.clone()))
            .collect(),
    }
}

fn with_root_axes(axes: StationAxes) -> StickModel {
    let mut m = gbj(1);
    m.monitoring_stations[0].axes = Some(axes);
    m
}

#[test]
fn station_axes_must_be_a_right_handed_orthonormal_frame() {
    let (s, c) = 0.3_f64.sin_cos();
    let good = StationAxes {
        x: [c, s, 0.0],
        y: [-s, c, 0.0],
        z: [0.0, 0.0, 1.0],
    };
    with_root_axes(good.clone())
        .validate()
        .expect("rotated axes are valid");
    let path = "$.monitoring_stations[0].axes";
    let cases = [
        (
            StationAxes {
                x: [2.0 * c, 2.0 * s, 0.0],
                ..good.clone()
            },
            format!("{path}.x"),
            "axis_not_unit",
        ),
        (
            StationAxes {
                y: [0.0, 0.6, 0.8],
                ..good.clone()
            },
            format!("{path}.y"),
            "axes_not_orthogonal",
        ),
        (
            StationAxes {
                z: [0.0, 0.0, -1.0],
                ..good.clone()
            },
            format!("{path}.z"),
            "left_handed_axes",
        ),
        (
            StationAxes {
                x: [f64::NAN, 0.0, 0.0],
                ..good.clone()
            },
            format!("{path}.x[0]"),
            "not_finite",
        ),
    ];
    for (axes, want_path, want_code) in cases {
        let issues = issues_of(with_root_axes(axes));
        println!("{issues:?}");
        assert!(
            issues
                .iter()
                .any(|(p, c, _)| *p == want_path && c == want_code),
            "{want_path} {want_code}: {issues:?}"
        );
    }
    // A document without one of the three axes is refused with its path.
    let mut doc = serde_json::to_value(with_root_axes(good)).expect("json");
    doc["monitoring_stations"][0]["axes"]
        .as_object_mut()
        .expect("axes")
        .remove("z");
    let e = StickModel::from_json_str(&doc.to_string()).expect_err("refused");
    let text = e.to_string();
    assert!(
        text.contains("$.monitoring_stations[0].axes") && text.contains('z'),
        "{text}"
    );
}

/// A study cannot monitor Fx … Mz at a station that has no axes of its own.
#[test]
fn own_axes_quantities_need_a_station_with_axes() {
    use flexloads::study::{MonitorSpec, resolve_monitors};
    let m = gbj_with_axes();
    let spec = |station: &str, quantity| MonitorSpec {
        station: Some(station.into()),
        tip: None,
        quantity,
    };
    let ok = [spec("root_turned", Quantity::Mz)];
    assert!(resolve_monitors(Some(&ok), &m, Vec::new).is_ok());
    let bad = [spec("wing_root_right", Quantity::Mz)];
    let issues = resolve_monitors(Some(&bad), &m, Vec::new).expect_err("refused");
    assert_eq!(issues[0].path, "$.monitor[0].quantity", "{issues:?}");
    assert!(
        issues[0].expected.contains("no axes of its own"),
        "{issues:?}"
    );
}
