//! docs/validation.md W4: time-step and mesh convergence of the GBJ paper-gust peak root bending
//! moment — change < 0.1 % when the step is halved and < 0.5 % when the elements are doubled.

mod common;

use flexloads::aero::{GustDirection, GustEncounter, GustProfile, GustSign};
use flexloads::analysis::{GustRunOptions, TrimOptions, gust_response, trim};
use flexloads::reference::gbj;
use flexloads::structure::Kinematics;

fn peak(elements_per_interval: usize, step: f64, kinematics: Kinematics) -> f64 {
    let model = gbj(elements_per_interval).validate().expect("GBJ");
    let system = common::gbj_aeroelastic(&model, 1.0);
    let t = trim(&system, kinematics, &TrimOptions::default()).expect("trim");
    let profile =
        GustProfile::new(24.05, 15.24, GustDirection::Vertical, GustSign::Up).expect("gust");
    let gust = GustEncounter::new(profile, 140.0, -10.0).expect("encounter");
    // The positive peak occurs near 0.43 s; 0.6 s covers it.
    let options = GustRunOptions {
        step,
        duration: 0.6,
        spectral_radius: 0.9,
        ..GustRunOptions::default()
    };
    let r = gust_response(&model, &system, &t, gust, &options).expect("run");
    r.peaks
        .iter()
        .find(|p| p.name == "wing_root_right")
        .expect("station")
        .max
        .value
}

#[test]
fn w4_time_step_and_mesh_convergence() {
    for kinematics in [Kinematics::Linear, Kinematics::Nonlinear] {
        // Base mesh: two elements per table interval, the 20 strips per wing side that
        // docs/reference-aircraft.md asks for loads (one per interval is 2.8 % off).
        let (coarse, fine) = (peak(2, 0.0025, kinematics), peak(2, 0.00125, kinematics));
        let dt_change = ((fine - coarse) / fine).abs();
        let refined = peak(4, 0.0025, kinematics);
        let mesh_change = ((refined - coarse) / refined).abs();
        println!(
            "{kinematics:?}: peak {coarse:.6e}; halved step {fine:.6e} ({:.4} %); doubled elements {refined:.6e} ({:.4} %)",
            100.0 * dt_change,
            100.0 * mesh_change
        );
        assert!(
            dt_change < 1e-3,
            "step halving changes the peak by {dt_change}"
        );
        assert!(
            mesh_change < 5e-3,
            "mesh doubling changes the peak by {mesh_change}"
        );
    }
}

/// The run's own step check (`flexloads run --step-check`) applies W4's criterion over the
/// paper's 1.571 s: the paper gust at 2.5 ms passes (every station's peaks within 0.04 %), and at
/// 20 ms — about eight steps per half period of the 3 Hz wing bending — the peaks move by more
/// than 0.1 % and it says so.
#[test]
fn step_check_reports_the_w4_criterion() {
    use flexloads::analysis::{AnalysisRequest, run_analysis, step_convergence};
    let model = gbj(2).validate().expect("GBJ");
    let request = |step: f64| -> AnalysisRequest {
        serde_json::from_value(serde_json::json!({
            "schema": "flexloads/analysis/1",
            "model": model.model(),
            "flight": { "density": 1.225, "airspeed": 140.0 },
            "gust": { "u_ds": 24.05, "gradient": 15.24, "front_x": -10.0 },
            "kinematics": "both",
            "options": { "step": step, "duration": 1.5714 }
        }))
        .expect("request")
    };
    // At h = 2.5 ms every peak is within W4's 0.1 % (3.9e-4) but Δ moves 4.3 % (−1076 → −1145
    // N·m): converged for the peaks, not for the study's Δ (the old criterion said converged).
    for (step, converged) in [(0.0025, false), (0.02, false)] {
        if step == 0.0025 {
            let r = request(step);
            let (result, _) = run_analysis(&r, &model).expect("analysis");
            let check = step_convergence(&r, &model, &result).expect("step check");
            assert!(check.worst_change < 1e-3, "peaks: {}", check.worst_change);
            assert!(
                check.worst_increment_change > 1e-2,
                "Δ: {}",
                check.worst_increment_change
            );
        }
        let r = request(step);
        let (result, _) = run_analysis(&r, &model).expect("analysis");
        let check = step_convergence(&r, &model, &result).expect("step check");
        let root = &check.runs[1].stations[0];
        println!(
            "step {step}: worst peak change {:.3e}; nonlinear wing root max {:.6e} → {:.6e}; Δ max {:.1} → {:.1}",
            check.worst_change,
            result.runs[1].stations[0].max,
            root.max_half_step,
            result.nonlinear_increment[0].max,
            check.nonlinear_increment_half_step[0].max
        );
        assert_eq!(check.half_step, 0.5 * step);
        assert_eq!(check.runs.len(), 2);
        // Δ, the quantity a study differences, is judged too (issue 19: a step check said
        // converged while Δ moved 6 %): its change against max(|Δ|, 0.1 % of the peak).
        let nonlinear_root = &result.runs[1].stations[0];
        let floor = 1e-3 * nonlinear_root.max.abs().max(nonlinear_root.min.abs());
        let delta = &result.nonlinear_increment[0];
        let half = &check.nonlinear_increment_half_step[0];
        let moved = (half.max - delta.max).abs() / delta.max.abs().max(floor);
        println!(
            "step {step}: Δ max moved {moved:.3e}; worst Δ change {:.3e}",
            check.worst_increment_change
        );
        assert_eq!(check.increment_changes[0].station, delta.station);
        assert!((check.increment_changes[0].max_change - moved).abs() <= 1e-12 * moved.max(1.0));
        assert!(check.worst_increment_change >= moved);
        assert_eq!(check.converged, converged, "step {step}");
        assert_eq!(
            check.converged,
            check.worst_change < 1e-3 && check.worst_increment_change < 1e-2
        );
        assert_eq!(
            check.nonlinear_increment_half_step.len(),
            result.nonlinear_increment.len()
        );
    }
}
