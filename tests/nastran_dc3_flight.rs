//! The DC-3 of DLR's Loads Kernel in flight (issue 15): mass case M3 (`examples/dc3-m3.json`)
//! trimmed with its elevators at sea level, 70 m/s TAS, and the CS-25 gust H = 23 m,
//! U_ds = 12.11 m/s (`examples/dc3-gust.json`), linear and nonlinear. Lift = weight from the
//! strip loads against the CONM2 sums; the 1-g root bending at WR01 against a free body of the
//! trimmed loads and against a hand estimate (Schrenk lift, wing and engine weight); WR01 = WL01
//! by symmetry; the study `examples/dc3-study.json` through the CLI.

use std::path::{Path, PathBuf};
use std::process::Command;

use flexloads::aero::AeroState;
use flexloads::analysis::{
    AeroelasticModel, AnalysisRequest, FlightPoint, RunResult, STANDARD_GRAVITY, TrimSpec,
    TrimState, run_analysis, trim,
};
use flexloads::model::nastran::stick::{ComponentMap, ImportOptions, import_stick_model};
use flexloads::model::nastran::{BulkDeck, ReadOptions, conm2_mass, read_bulk};
use flexloads::model::{StickModel, ValidatedModel};
use flexloads::structure::Kinematics;
use nalgebra::{Matrix3, Vector3};

const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples");
/// The model name `examples/README`'s import command gives the M3 model.
const M3_NAME: &str = "DC-3 M3 (DLR Loads Kernel tutorial model, MTOM with 49 % fuel)";

fn example(name: &str) -> PathBuf {
    Path::new(EXAMPLES).join(name)
}

fn read(path: &Path) -> BulkDeck {
    read_bulk(path, &ReadOptions::default()).expect("reads")
}

/// The decks of the import command in its order: structure, monitoring stations, every file of
/// `aero/*/` in path order (the shell's glob), then the M3 mass case.
fn m3_deck() -> BulkDeck {
    let dc3 = example("dc3");
    let mut d = read(&dc3.join("fem/structure_only.bdf"));
    d.append(read(&dc3.join("fem/export_monitoring-stations.csv")));
    let mut aero: Vec<PathBuf> = std::fs::read_dir(dc3.join("aero"))
        .expect("aero folder")
        .flat_map(|c| std::fs::read_dir(c.expect("entry").path()).expect("component folder"))
        .map(|f| f.expect("file").path())
        .collect();
    aero.sort();
    for f in aero {
        d.append(read(&f));
    }
    d.append(read(&dc3.join("fem/mass_case_M3_payload.bdf")));
    d
}

fn m3_import() -> String {
    let map = std::fs::read_to_string(example("dc3-components.json")).expect("mapping");
    let components = Some(ComponentMap::from_json_str(&map).expect("mapping parses"));
    let options = ImportOptions {
        name: Some(M3_NAME.into()),
        components,
    };
    let imported = import_stick_model(&m3_deck(), &options).expect("imports");
    serde_json::to_string_pretty(&imported.model).expect("serialises") + "\n"
}

fn m3() -> ValidatedModel {
    let text = std::fs::read_to_string(example("dc3-m3.json")).expect("examples/dc3-m3.json");
    StickModel::from_json_str(&text)
        .expect("parses")
        .validate()
        .expect("valid")
}

fn request() -> AnalysisRequest {
    let text = std::fs::read_to_string(example("dc3-gust.json")).expect("examples/dc3-gust.json");
    serde_json::from_str(&text).expect("request parses")
}

fn system(model: &ValidatedModel, r: &AnalysisRequest) -> AeroelasticModel {
    let flight = FlightPoint {
        density: r.flight.density,
        airspeed: r.flight.airspeed,
        load_factor: r.flight.load_factor,
        gravity: STANDARD_GRAVITY,
    };
    AeroelasticModel::new(
        model,
        flight,
        r.options.damping_ratio,
        r.options.vlm_correction,
    )
    .expect("aeroelastic model")
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// `examples/dc3-m3.json` is the CLI's import of the M3 mass case (the command in the README).
#[test]
fn dc3_m3_example_is_the_import() {
    let on_disk = std::fs::read_to_string(example("dc3-m3.json")).expect("examples/dc3-m3.json");
    assert!(
        on_disk == m3_import(),
        "examples/dc3-m3.json drifted: run the import command of README \"Bring your own \
         Nastran model\" or `cargo test --test nastran_dc3_flight -- --ignored regenerate`"
    );
}

#[test]
#[ignore = "writes examples/dc3-m3.json"]
fn regenerate_dc3_m3_example() {
    std::fs::write(example("dc3-m3.json"), m3_import()).expect("examples/ is writable");
}

/// The CONM2 cards with I22 (or I11, I33) only are no rigid body's inertia: one warning counts
/// them and names the first three, instead of one warning per mass.
#[test]
fn lumped_inertia_warnings_are_one_that_counts_them() {
    let v = m3();
    let lumped: Vec<_> = v
        .warnings()
        .iter()
        .filter(|w| w.code == "not_a_rigid_body_inertia")
        .collect();
    assert_eq!(lumped.len(), 1, "{lumped:#?}");
    // Counted here from the tensors: principal moments a, b, c that break a + b ≥ c.
    let expected = v
        .model()
        .components
        .iter()
        .flat_map(|c| &c.masses)
        .filter(|m| {
            let j = Matrix3::from_fn(|r, c| m.inertia[r][c]);
            let e = j.symmetric_eigenvalues();
            let tol = 1e-9 * j.amax().max(f64::MIN_POSITIVE);
            e[0] + e[1] < e[2] - tol || e[0] + e[2] < e[1] - tol || e[1] + e[2] < e[0] - tol
        })
        .count();
    println!("{}", lumped[0]);
    assert!(expected > 100, "{expected}");
    assert!(
        lumped[0].found.starts_with(&format!(
            "{expected} lumped masses: $.components[0].masses[0].inertia"
        )),
        "{}",
        lumped[0].found
    );
    assert!(
        lumped[0]
            .found
            .ends_with(&format!("and {} more", expected - 3))
    );
}

/// A pitch trim variable the model does not have is refused before anything is computed, with
/// the JSON path and the model's control variables.
#[test]
fn an_unknown_pitch_control_names_its_path_and_the_choices() {
    let model = m3();
    let mut r = request();
    r.trim.pitch_control = Some("flap".into());
    let e = run_analysis(&r, &model).expect_err("refused").to_string();
    for part in [
        "$.trim.pitch_control",
        "\"flap\"",
        "[elevator, left_aileron, right_aileron, rudder]",
    ] {
        assert!(e.contains(part), "{e}");
    }
}

/// The total vertical force of the strip loads at the trimmed state, evaluated anew, and the
/// pitching moment of their nodal loads about the CG: the CONM2 CG on the jig for linear
/// kinematics (small-displacement equilibrium; the nodal loads carry the linear strips'
/// first-order lever terms), the CG of the displaced node bodies for nonlinear kinematics.
fn strip_balance(system: &AeroelasticModel, t: &TrimState, cg: Vector3<f64>) -> (f64, f64) {
    let sys = t.system(system);
    let lin = &sys.structure.linear;
    let (motions, _) = sys.node_motions(&t.state, t.kinematics);
    let mut flow = vec![Vector3::zeros(); sys.aero.strips().len()];
    if let Some(d) = sys.aero.downwash() {
        d.add_velocities(d.steady_wing_angle(&t.lag), sys.aero.flight(), &mut flow);
    }
    let mode = t.kinematics;
    let loads = sys
        .aero
        .evaluate(
            mode,
            &AeroState {
                nodes: &motions,
                accelerations: None,
                lag: &t.lag,
                gust: &flow,
                controls: &t.controls,
                rotation_vectors: None,
            },
        )
        .expect("strip loads");
    let up = sys.vertical();
    let lift = loads.strips.iter().map(|l| l.force.dot(&up)).sum();
    let (positions, cg): (Vec<Vector3<f64>>, Vector3<f64>) = match t.kinematics {
        Kinematics::Linear => (lin.positions.clone(), cg),
        Kinematics::Nonlinear => {
            let x: Vec<Vector3<f64>> = motions.iter().map(|m| m.x).collect();
            let (mut mass, mut first) = (0.0, Vector3::zeros());
            for ((b, m), p) in lin.bodies.iter().zip(&motions).zip(&x) {
                mass += b.mass;
                first += p * b.mass + m.r * b.first_moment;
            }
            (x, first / mass)
        }
    };
    let moment = loads
        .nodal
        .iter()
        .zip(&positions)
        .map(|(f, p)| {
            ((p - cg).cross(&Vector3::new(f[0], f[1], f[2])) + Vector3::new(f[3], f[4], f[5])).y
        })
        .sum();
    (lift, moment)
}

/// M3 trims with its elevators, linear and nonlinear: the strip loads carry the CONM2 weight
/// and have no pitching moment about the CONM2 CG; α and δ_e are those of an aircraft whose CG
/// sits at the wing's aerodynamic centre (27 % MAC, the tail nearly unloaded).
#[test]
fn dc3_m3_trims_with_its_elevators() {
    let model = m3();
    let r = request();
    let system = system(&model, &r);
    let controls = system.aero.strips().controls().to_vec();
    let options = r.trim.options(&controls).expect("elevator exists");
    assert_eq!(controls[options.pitch_control], "elevator");
    let conm2 = conm2_mass(&m3_deck()).expect("CONM2 sums");
    let weight = conm2.mass * STANDARD_GRAVITY;
    let cg = Vector3::from(conm2.cg.expect("CG"));
    let q = 0.5 * r.flight.density * r.flight.airspeed.powi(2);
    // Rigid-wing estimate: W = q·α·Σ c_lα,i S_i over the wing strips (VLM-corrected slopes).
    let wing_slope: f64 = system
        .aero
        .strips()
        .strips()
        .iter()
        .filter(|s| s.kind == flexloads::model::ComponentKind::Wing)
        .map(|s| s.lift_slope() * s.area * s.normal.z)
        .sum();
    let alpha_rigid = weight / (q * wing_slope);
    let mac = model.model().wing_planform().expect("wing").mac;
    for kinematics in [Kinematics::Linear, Kinematics::Nonlinear] {
        let t = trim(&system, kinematics, &options).expect("trims");
        let rep = &t.report;
        let (lift, moment) = strip_balance(&system, &t, cg);
        println!(
            "{kinematics:?}: α {:.4}°, elevator {:.4}°, {} iterations, ε {:?}°, lift {lift:.6} N vs \
             CONM2 weight {weight:.6} N, moment about the CG {moment:.3e} N·m, roll reaction \
             {:.3e} N·m; rigid-wing α {:.4}°",
            rep.angle_of_attack_deg,
            rep.controls_deg[0].1,
            rep.iterations,
            rep.tail_downwash_deg,
            rep.residual_roll_moment,
            alpha_rigid.to_degrees()
        );
        // The trim converges its residuals to 1e-10·W or the round-off floor (≈ 0.1 N here:
        // stiff tail elements 11 m from the fuselage's master node), 1e-6 of W; the CONM2 sums
        // and the model's mass agree to 1e-9.
        assert!(rel(lift, weight) < 1e-6, "lift {lift} vs weight {weight}");
        assert!(moment.abs() < 1e-6 * weight * mac, "moment {moment}");
        assert_eq!(rep.pitch_control, "elevator");
        // The elastic wing washes out under load (its outer panel is swept): α a few % above
        // the rigid wing's; the tail is nearly unloaded, so the elevator takes back the tail's
        // own incidence α − ε: δ_e·τ ≈ −(α − ε), τ ≈ 0.8 (hinge at 44–73 % of the chord).
        let alpha = rep.angle_of_attack_deg.to_radians();
        assert!(
            alpha > alpha_rigid && alpha < 1.1 * alpha_rigid,
            "α {alpha} vs {alpha_rigid}"
        );
        let epsilon = rep.tail_downwash_deg.expect("downwash").to_radians();
        let elevator = rep.controls_deg[0].1.to_radians();
        assert!(
            elevator < 0.0 && (elevator * 0.8 + (alpha - epsilon)).abs() < 0.2 * (alpha - epsilon),
            "δ_e {elevator} against α − ε = {}",
            alpha - epsilon
        );
        // The control surfaces it deflected, with thin-aerofoil theory (Glauert): τ = 1 − (θ −
        // sin θ)/π and dc_m/dδ = −½ sin θ (1 − cos θ), cos θ = 2E − 1.
        assert_eq!(rep.control_surfaces.len(), 10);
        for c in &rep.control_surfaces {
            let theta = (2.0 * c.chord_fraction - 1.0).acos();
            let tau = 1.0 - (theta - theta.sin()) / std::f64::consts::PI;
            let cm = -0.5 * theta.sin() * (1.0 - theta.cos());
            assert!((c.flap_effectiveness - tau).abs() < 1e-12, "{c:?}");
            assert!((c.moment_slope - cm).abs() < 1e-12, "{c:?}");
            assert_eq!(c.variable, "elevator");
            assert_eq!(c.deflection_deg, rep.controls_deg[0].1);
        }
    }
    // Naming no pitch control trims with the first control variable in name order: here the
    // same elevator.
    let default = TrimSpec::default().options(&controls).expect("default");
    let named = trim(&system, Kinematics::Linear, &options).expect("trims");
    let first = trim(&system, Kinematics::Linear, &default).expect("trims");
    assert_eq!(named.report, first.report);
}

/// Loads on the free body outboard of the cut at `end` of `element`, about the cut: the nodal
/// strip loads and the weight of the node bodies at the linear trim (jig geometry).
fn outboard_moment(
    model: &ValidatedModel,
    system: &AeroelasticModel,
    t: &TrimState,
    element: usize,
    end: usize,
) -> Vector3<f64> {
    let topo = model.topology();
    let lin = &system.structure.linear;
    let [a, b] = topo.elements[element].nodes;
    let (cut, start) = if end == 0 { (a, b) } else { (b, a) };
    // Nodes connected to `start` through elements and rigid links without crossing `cut`.
    let mut inside = vec![false; topo.nodes.len()];
    let mut stack = vec![start];
    inside[start] = true;
    while let Some(n) = stack.pop() {
        let neighbours = topo
            .elements
            .iter()
            .filter_map(|e| match e.nodes {
                [p, q] if p == n => Some(q),
                [p, q] if q == n => Some(p),
                _ => None,
            })
            .chain(topo.links.iter().filter_map(|l| {
                (l.master == n)
                    .then_some(l.slave)
                    .or((l.slave == n).then_some(l.master))
            }));
        for m in neighbours.collect::<Vec<_>>() {
            if m != cut && !inside[m] {
                inside[m] = true;
                stack.push(m);
            }
        }
    }
    let sys = t.system(system);
    let (motions, _) = sys.node_motions(&t.state, t.kinematics);
    let mut flow = vec![Vector3::zeros(); sys.aero.strips().len()];
    if let Some(d) = sys.aero.downwash() {
        d.add_velocities(d.steady_wing_angle(&t.lag), sys.aero.flight(), &mut flow);
    }
    let loads = sys
        .aero
        .evaluate(
            Kinematics::Linear,
            &AeroState {
                nodes: &motions,
                accelerations: None,
                lag: &t.lag,
                gust: &flow,
                controls: &t.controls,
                rotation_vectors: None,
            },
        )
        .expect("strip loads");
    let g = sys.vertical() * (-STANDARD_GRAVITY * sys.flight.load_factor);
    let origin = lin.positions[cut];
    let mut moment = Vector3::zeros();
    for n in (0..topo.nodes.len()).filter(|&n| inside[n]) {
        let f = &loads.nodal[n];
        let arm = lin.positions[n] - origin;
        moment += arm.cross(&Vector3::new(f[0], f[1], f[2])) + Vector3::new(f[3], f[4], f[5]);
        let body = &lin.bodies[n];
        moment += arm.cross(&(g * body.mass)) + body.first_moment.cross(&g);
    }
    moment
}

/// The 1-g bending moment at the wing root (WR01: the x-axis at y = 0) by hand: the wing lift
/// W − L_t spread over the span by Schrenk's approximation (mean of the planform chord and the
/// elliptic chord of the same area and span), the tail's share L_t from the moment balance
/// about the CG (wing lift at its Schrenk-weighted quarter-chord line, tail lift at the area
/// centroid of its quarter-chord line), less the weight of the right wing and engine about the
/// root; levers perpendicular to the panel (dihedral).
fn hand_root_bending(model: &StickModel, weight: f64, cg: Vector3<f64>, z_root: f64) -> f64 {
    let component = |name: &str| {
        model
            .components
            .iter()
            .find(|c| c.name == name)
            .expect(name)
    };
    // Per station interval: width, mean chord, mid-span y, lever about the root x-axis,
    // quarter-chord x.
    let intervals = |name: &str| -> Vec<[f64; 5]> {
        component(name)
            .lifting_surfaces
            .iter()
            .flat_map(|s| s.stations.windows(2))
            .filter_map(|w| {
                let (p, q) = (w[0].leading_edge, w[1].leading_edge);
                let (dy, dz) = (q[1] - p[1], q[2] - p[2]);
                (dy.abs() > 1e-9).then(|| {
                    let chord = 0.5 * (w[0].chord + w[1].chord);
                    let (y, z) = (0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2]));
                    let lever = y + (z - z_root) * dz / dy;
                    let x = 0.5 * (p[0] + q[0]) + 0.25 * chord;
                    [dy.abs(), chord, y, lever, x]
                })
            })
            .collect()
    };
    let wing = intervals("wing_right");
    let half_area: f64 = wing.iter().map(|s| s[0] * s[1]).sum();
    let semi_span: f64 = wing.iter().map(|s| s[0]).sum();
    let root_chord = 4.0 * half_area / (std::f64::consts::PI * semi_span);
    let load: Vec<f64> = wing
        .iter()
        .map(|s| {
            let elliptic = root_chord * (1.0 - (s[2] / semi_span).powi(2)).max(0.0).sqrt();
            s[0] * 0.5 * (s[1] + elliptic)
        })
        .collect();
    let total: f64 = load.iter().sum();
    let centroid = |k: usize| load.iter().zip(&wing).map(|(l, s)| l * s[k]).sum::<f64>() / total;
    let (lever, x_wing) = (centroid(3), centroid(4));
    let tail = intervals("htp_right");
    let x_tail = tail.iter().map(|s| s[0] * s[1] * s[4]).sum::<f64>()
        / tail.iter().map(|s| s[0] * s[1]).sum::<f64>();
    let tail_lift = weight * (cg.x - x_wing) / (x_tail - x_wing);
    // Masses outboard of the root: the wing's and the engine's (hung on the wing by RBE2).
    let mut weight_moment = 0.0;
    for name in ["wing_right", "engine_right"] {
        let c = component(name);
        for m in &c.masses {
            let node = c.nodes.iter().find(|n| n.id == m.node).expect("mass node");
            weight_moment += m.mass * STANDARD_GRAVITY * (node.position[1] + m.offset[1]);
        }
    }
    println!(
        "hand estimate: Schrenk lever {lever:.4} m, wing x_ac {x_wing:.4} m, tail x_ac \
         {x_tail:.4} m, tail lift {tail_lift:.1} N, weight moment {weight_moment:.1} N·m"
    );
    0.5 * (weight - tail_lift) * lever - weight_moment
}

fn station<'a>(run: &'a RunResult, name: &str) -> &'a flexloads::analysis::StationResult {
    run.stations.iter().find(|s| s.station == name).expect(name)
}

fn tip<'a>(run: &'a RunResult, name: &str) -> &'a flexloads::analysis::TipResult {
    run.tips.iter().find(|s| s.tip == name).expect(name)
}

/// The gust of `examples/dc3-gust.json`, linear and nonlinear: both complete with finite peaks;
/// WR01 and WL01 agree by symmetry; the linear 1-g WR01 equals the moment of the loads on the
/// wing outboard of it, and a hand estimate within the elastic relief.
#[test]
fn dc3_m3_cs25_gust_linear_and_nonlinear() {
    let model = m3();
    let r = request();
    let started = std::time::Instant::now();
    let (result, _) = run_analysis(&r, &model).expect("runs");
    println!(
        "analysis (set-up, both trims and runs): {:.2} s",
        started.elapsed().as_secs_f64()
    );
    assert_eq!(result.runs.len(), 2);
    let h = r.gust.gradient;
    let v = r.flight.airspeed;
    // The gust front starts at x = 0; the wing's leading edge is at x = 6.89 m.
    let wing_entry = 6.89 / v;
    for run in &result.runs {
        let (right, left) = (station(run, "WR01"), station(run, "WL01"));
        let (tr, tl) = (tip(run, "wing_right_tip"), tip(run, "wing_left_tip"));
        println!(
            "{:?}: α {:.4}°, elevator {:.4}°, trim iterations {}; WR01 1-g {:.1} N·m, max \
             {:.1} at {:.4} s, min {:.1} at {:.4} s; WL01 1-g {:.1}, max {:.1}, min {:.1}; wing \
             tip 1-g {:.4} m, max {:.4} m at {:.4} s, min {:.4} m at {:.4} s (left max {:.4}); \
             {:?}",
            run.kinematics,
            run.trim.angle_of_attack_deg,
            run.trim.controls_deg[0].1,
            run.trim.iterations,
            right.one_g,
            right.max,
            right.max_time,
            right.min,
            right.min_time,
            left.one_g,
            left.max,
            left.min,
            tr.one_g,
            tr.max,
            tr.max_time,
            tr.min,
            tr.min_time,
            tl.max,
            run.diagnostics
        );
        for s in &run.stations {
            assert!(
                s.max.is_finite() && s.min.is_finite() && s.one_g.is_finite(),
                "{s:?}"
            );
        }
        // An up-gust: the peak while the gust crosses the wing, well above 1 g.
        assert!(
            right.max > 1.5 * right.one_g && right.one_g > 0.0,
            "{right:?}"
        );
        assert!(
            right.max_time > wing_entry + 0.5 * h / v && right.max_time < wing_entry + 2.0 * h / v,
            "{right:?}"
        );
        assert!(tr.one_g > 0.0 && tr.max > tr.one_g, "{tr:?}");
        // Mirror symmetry of the DC-3 data holds to its printed digits only (CONM2 offsets
        // such as y = −3.8e-5 m on one side, elevator chord fractions 0.44370 / 0.44358):
        // 1e-4 of the moment.
        for (a, b) in [
            (right.one_g, left.one_g),
            (right.max, left.max),
            (right.min, left.min),
        ] {
            assert!(rel(b, a) < 1e-4, "WR01 {a} vs WL01 {b}");
        }
        assert!(rel(tl.max, tr.max) < 1e-4, "{tr:?} vs {tl:?}");
    }
    let increment = result
        .nonlinear_increment
        .iter()
        .find(|i| i.station == "WR01")
        .expect("Δ at WR01");
    let nonlinear = station(&result.runs[1], "WR01");
    println!(
        "Δ at WR01: 1-g {:.1} N·m ({:.3} %), max {:.1} N·m ({:.3} % of the nonlinear peak), min \
         {:.1} N·m",
        increment.one_g,
        100.0 * increment.one_g / nonlinear.one_g,
        increment.max,
        100.0 * increment.max / nonlinear.max,
        increment.min
    );

    // The linear 1-g WR01 against statics and a hand estimate.
    let system = system(&model, &r);
    let options = r
        .trim
        .options(system.aero.strips().controls())
        .expect("elevator");
    let t = trim(&system, Kinematics::Linear, &options).expect("trims");
    let st = model
        .topology()
        .stations
        .iter()
        .find(|s| s.name == "WR01")
        .expect("WR01");
    let lin = &system.structure.linear;
    let axis = lin.frames[st.element].rotation.row(2).transpose();
    let free_body = outboard_moment(&model, &system, &t, st.element, st.end).dot(&axis);
    let one_g = station(&result.runs[0], "WR01").one_g;
    println!("WR01 1-g {one_g:.3} N·m, free body outboard of it {free_body:.3} N·m");
    // Equilibrium of the outboard wing at the converged linear trim: its residuals (≤ the
    // round-off floor, < 0.1 N per DOF) over levers up to 14 m.
    assert!(rel(free_body, one_g) < 1e-6, "{free_body} vs {one_g}");

    let conm2 = conm2_mass(&m3_deck()).expect("CONM2 sums");
    let weight = conm2.mass * STANDARD_GRAVITY;
    let cg = Vector3::from(conm2.cg.expect("CG"));
    let root = lin.positions[model.topology().elements[st.element].nodes[st.end]];
    let hand = hand_root_bending(model.model(), weight, cg, root.z);
    // The same aircraft with every beam 1000 times stiffer: the rigid wing the hand estimate
    // is for (its 1-g tip deflection drops from 0.63 m to under 1 mm).
    let stiff = stiffened(model.model(), 1e3);
    let stiff_system = self::system(&stiff, &r);
    let ts = trim(&stiff_system, Kinematics::Linear, &options).expect("trims");
    let rigid = outboard_moment(&stiff, &stiff_system, &ts, st.element, st.end).dot(&axis);
    println!(
        "hand estimate {hand:.1} N·m; 1000× stiffer aircraft {rigid:.1} N·m ({:+.3} %); the DC-3 \
         {one_g:.1} N·m ({:+.3} %)",
        100.0 * (rigid / hand - 1.0),
        100.0 * (one_g / hand - 1.0)
    );
    // Schrenk's approximation puts the lift centroid of a moderately tapered, slightly swept
    // wing within about 1 % of a lifting-surface solution; the bending moment is the
    // difference of the lift's and the weight's moments (ratio 1.3), so 2 %.
    assert!(rel(rigid, hand) < 0.02, "rigid {rigid} vs hand {hand}");
    // The elastic wing bends and its swept outer panel washes out: lift moves inboard, the
    // root bending is below the rigid wing's (by 4 % here), never above.
    assert!(
        one_g < rigid && one_g > 0.9 * rigid,
        "{one_g} vs rigid {rigid}"
    );
}

/// `examples/dc3-study.json` through the CLI: two parameters (wing EI₁ backward, engine mass
/// central), five design points, verdicts at WR01.
#[test]
fn dc3_study_runs_through_the_cli() {
    let out_dir = std::env::temp_dir().join(format!("flexloads-dc3-study-{}", std::process::id()));
    let started = std::time::Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_flexloads"))
        .args([
            "study",
            "examples/dc3-study.json",
            "--threads",
            "2",
            "--out",
        ])
        .arg(&out_dir)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("runs flexloads");
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!(
        "{stdout}\n(study wall time {:.1} s)",
        started.elapsed().as_secs_f64()
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(out_dir.join("results.json")).expect("results.json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(v["station"], "WR01");
    let parameters = v["results"]["parameters"].as_array().expect("parameters");
    let names: Vec<&str> = parameters
        .iter()
        .filter_map(|p| p["parameter"].as_str())
        .collect();
    assert_eq!(names, ["wing_ei1", "engine_mass"]);
    for p in parameters {
        let error = p["max_error"].as_f64().expect("max error");
        let change = p["peak_change"].as_f64().expect("peak change");
        println!(
            "{}: verdict {}, max error {:.4} %, peak change {:.3} %",
            p["parameter"],
            p["negative"]["check"]["verdict"],
            100.0 * error,
            100.0 * change
        );
        assert!(error.is_finite() && error >= 0.0 && change > 0.0, "{p}");
    }
    let _ = std::fs::remove_dir_all(&out_dir);
}

/// `model` with EA, GJ, EI₁ and EI₂ of every beam times `factor`.
fn stiffened(model: &StickModel, factor: f64) -> ValidatedModel {
    let mut stiff = model.clone();
    for e in stiff.components.iter_mut().flat_map(|c| &mut c.elements) {
        let s = &mut e.section;
        (s.ea, s.gj, s.ei1, s.ei2) = (factor * s.ea, factor * s.gj, factor * s.ei1, factor * s.ei2);
    }
    stiff.validate().expect("valid")
}

/// A very stiff aircraft's linear trim is limited by round-off: its residual, the wing angle
/// that sets the tail downwash and the expansion attitude wander at the floor (1e-8 rad for
/// beams 1000× stiffer). It used to stall or converge with the last digit of one CONM2 offset
/// (−0.6501 against −0.6501000000000001); the settle tests now accept a change whose lift is
/// within the residual already accepted. The trims agree with each other and approach the
/// rigid aircraft as 1/k.
#[test]
fn a_very_stiff_dc3_trims_whatever_the_last_digit_of_an_offset() {
    let model = m3();
    let r = request();
    let controls = system(&model, &r).aero.strips().controls().to_vec();
    let options = r.trim.options(&controls).expect("elevator exists");
    let mut alphas = Vec::new();
    for factor in [1e2, 1e3, 1e4] {
        let mut pair = Vec::new();
        for nudge in [false, true] {
            let mut m = model.model().clone();
            let offsets = m
                .components
                .iter_mut()
                .flat_map(|c| &mut c.masses)
                .flat_map(|m| &mut m.offset)
                .filter(|o| **o == -0.6501);
            let mut nudged = 0;
            for o in offsets {
                if nudge {
                    *o = -0.650_100_000_000_000_1;
                }
                nudged += 1;
            }
            assert!(nudged > 0, "the M3 model has a CONM2 offset of -0.6501 m");
            let stiff = stiffened(&m, factor);
            let t = trim(&system(&stiff, &r), Kinematics::Linear, &options)
                .unwrap_or_else(|e| panic!("{factor}× stiffer, nudged {nudge}: {e}"));
            println!(
                "{factor:e}× nudged {nudge}: α {:.9}°, {} iterations, largest residual {:.3e}",
                t.report.angle_of_attack_deg, t.report.iterations, t.report.largest_residual
            );
            pair.push(t.report.angle_of_attack_deg);
        }
        // One ulp of one offset moves the CG by 1e-17 m: the trims agree to their round-off.
        assert!((pair[0] - pair[1]).abs() < 1e-6, "{factor}: {pair:?}");
        alphas.push(pair[0]);
    }
    // Elastic wash-out ∝ 1/k: the change from 1000× to 10 000× is a tenth of that from 100×
    // to 1000× (within the floor's wander).
    let (d1, d2) = (alphas[1] - alphas[0], alphas[2] - alphas[1]);
    assert!(
        (d2 / d1 - 0.1).abs() < 0.02,
        "α {alphas:?}: steps {d1:e}, {d2:e}"
    );
}
