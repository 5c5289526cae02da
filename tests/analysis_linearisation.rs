//! The linear analysis is the nonlinear one linearised at the reference state (DESIGN §1, §7):
//! the jig at the trimmed attitude and trim setting. Then a (nearly) rigid aircraft has the
//! same linear and nonlinear trim, and Δ = M_NL − M_L measures only the deformation's
//! geometric nonlinearity (DESIGN: "Δ is purely the effect of geometric nonlinearity").

mod common;

use flexloads::analysis::{TrimOptions, TrimState, trim};
use flexloads::reference::gbj;
use flexloads::structure::Kinematics;

fn root_one_g(system: &flexloads::analysis::AeroelasticModel, t: &TrimState) -> f64 {
    use flexloads::analysis::station_loads;
    let v = common::stiffened_gbj(1.0);
    let station = v
        .topology()
        .stations
        .iter()
        .find(|s| s.name == "wing_root_right")
        .expect("station");
    station_loads(
        t.system(system),
        t.kinematics,
        &t.state,
        station.element,
        station.end,
    )[0]
}

/// A 1000× stiffer GBJ (tip deflection under a millimetre) trims to the same angle of attack,
/// HTP incidence and 1-g root bending moment linearly and nonlinearly: the remaining
/// differences are the geometric nonlinearity of sub-millimetre deflections (≪ 1e-4).
#[test]
fn rigid_aircraft_has_no_nonlinear_increment_in_trim() {
    let v = common::stiffened_gbj(1000.0);
    let system = common::gbj_aeroelastic(&v, 1.0);
    let [l, n] = [Kinematics::Linear, Kinematics::Nonlinear]
        .map(|k| trim(&system, k, &TrimOptions::default()).expect("trims"));
    let (rl, rn) = (&l.report, &n.report);
    println!("linear {rl:?}\nnonlinear {rn:?}");
    assert!(
        (rl.angle_of_attack_deg - rn.angle_of_attack_deg).abs() < 1e-4,
        "α {} vs {} deg",
        rl.angle_of_attack_deg,
        rn.angle_of_attack_deg
    );
    let (dl, dn) = (rl.controls_deg[0].1, rn.controls_deg[0].1);
    assert!(
        (dl - dn).abs() < 1e-4 * dn.abs().max(1.0),
        "HTP {dl} vs {dn} deg"
    );
    let (ml, mn) = (root_one_g(&system, &l), root_one_g(&system, &n));
    println!("1-g root bending moment: linear {ml:.6e}, nonlinear {mn:.6e} N·m");
    assert!(
        ((mn - ml) / ml).abs() < 1e-4,
        "1-g RBM linear {ml} vs nonlinear {mn}"
    );
}

/// The linear trim settles at its own attitude: its strips are expanded at the angle of
/// attack and HTP incidence it reports, and the support does not rotate from there.
#[test]
fn linear_trim_is_expanded_at_its_own_attitude() {
    let v = gbj(1).validate().expect("GBJ");
    let system = common::gbj_aeroelastic(&v, 1.0);
    let t = trim(&system, Kinematics::Linear, &TrimOptions::default()).expect("trims");
    let reference = t.linearisation.as_ref().expect("a linearisation");
    let alpha = t.report.angle_of_attack_deg.to_radians();
    assert!(
        (reference.attitude() - alpha).abs() < 1e-9,
        "expanded at {} rad, trimmed at {alpha} rad",
        reference.attitude()
    );
    assert!(alpha > 0.0, "GBJ trims nose up: {alpha}");
    let nonlinear = trim(&system, Kinematics::Nonlinear, &TrimOptions::default()).expect("trims");
    assert!(nonlinear.linearisation.is_none());
}
