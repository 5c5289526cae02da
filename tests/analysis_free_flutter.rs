//! Stability of the trimmed free aircraft (DESIGN §7): exploration.

mod common;

use std::time::Instant;

use flexloads::analysis::{FlutterOptions, FreeFlutterOptions, free_flutter_sweep};
use flexloads::reference::gbj;

#[test]
fn explore() {
    let model = gbj(1).validate().expect("GBJ");
    let mut f = FlutterOptions::new(1.225, 140.0, 160.0, 2);
    f.vlm = true;
    f.modes = 20;
    let t = Instant::now();
    let mut o = FreeFlutterOptions::new(f);
    if std::env::var("NL").is_ok() {
        o.kinematics = flexloads::structure::Kinematics::Nonlinear;
    }
    let r = free_flutter_sweep(&model, &o).expect("sweep");
    println!("{:?}", t.elapsed());
    println!("elastic ω: {:?}", r.sweep.mode_frequencies);
    for p in &r.points {
        println!(
            "V {:.1}: α {:.2}°, δ {:?}, SP {:?}, DR {:?}, neutral {}, stable {}",
            p.speed,
            p.trim.angle_of_attack_deg,
            p.trim.controls_deg,
            p.short_period,
            p.dutch_roll,
            p.neutral_roots,
            p.stable
        );
    }
    for (i, p) in r.sweep.points.iter().enumerate() {
        let mut small: Vec<_> = p
            .eigenvalues
            .iter()
            .filter(|e| e.re.hypot(e.im) < 1e-2)
            .map(|e| (e.re, e.im))
            .collect();
        small.sort_by(|a, b| a.0.total_cmp(&b.0));
        if i < 3 {
            println!("small roots at {}: {:?}", p.speed, small);
        }
    }
    println!(
        "flutter {:?}\nbody {:?}\ndiv {:?}",
        r.flutter, r.body_freedom_flutter, r.divergence
    );
}

#[test]
fn explore_soft() {
    use flexloads::analysis::flutter_sweep;
    use flexloads::model::{Boundary, NodeRef};
    use flexloads::study::{DesignDelta, SectionProperty, apply};
    let factor: f64 = std::env::var("SOFT")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.1);
    let wings = vec!["wing_right".to_string(), "wing_left".to_string()];
    let deltas: Vec<DesignDelta> = [
        SectionProperty::Ei1,
        SectionProperty::Ei2,
        SectionProperty::Gj,
    ]
    .iter()
    .map(|&p| DesignDelta::ScaleSection {
        components: wings.clone(),
        property: p,
        factor,
    })
    .collect();
    let soft = apply(&gbj(1), &deltas).expect("deltas");
    let free_model = soft.model.clone().validate().expect("valid");
    let mut clamped = soft.model.clone();
    clamped.boundary = Boundary::Clamped {
        nodes: vec![NodeRef {
            component: "fuselage".into(),
            node: "x14".into(),
        }],
    };
    let clamped = clamped.validate().expect("valid");
    let lo: f64 = std::env::var("LO")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(40.0);
    let mut f = FlutterOptions::new(1.225, lo, 400.0, 37);
    f.vlm = true;
    f.modes = 20;
    f.structural_damping = std::env::var("ZETA")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.02);
    let t = Instant::now();
    let c = flutter_sweep(&clamped, &f).expect("clamped");
    println!(
        "clamped {:?}: ω {:?}\n flutter {:?} div {:?}",
        t.elapsed(),
        &c.mode_frequencies[..6],
        c.flutter,
        c.divergence
    );
    let mut o = FreeFlutterOptions::new(f);
    if std::env::var("NL").is_ok() {
        o.kinematics = flexloads::structure::Kinematics::Nonlinear;
    }
    let t = Instant::now();
    let r = free_flutter_sweep(&free_model, &o).expect("free");
    println!(
        "free {:?}: ω {:?}\n flutter {:?}\n body {:?}\n div {:?}",
        t.elapsed(),
        &r.sweep.mode_frequencies[..6],
        r.flutter,
        r.body_freedom_flutter,
        r.divergence
    );
    println!(" sweep flutter {:?}", r.sweep.flutter);
    for p in r.points.iter().step_by(4) {
        println!(
            "  V {:.0} α {:.2} SP {:?}",
            p.speed,
            p.trim.angle_of_attack_deg,
            p.short_period
                .map(|s| (s.natural_frequency, s.damping_ratio, s.rigid_fraction))
        );
    }
}
