//! docs/validation.md A4 (Pratt & Walker, NACA TR 1206): a rigid airfoil in plunge only meets a
//! 1-cos gust of gradient H = 12.5 c̄; the peak load-factor increment equals
//! K_g·ρ₀·U_de·V·a / (2·W/S) with K_g = 0.88μ/(5.3 + μ), μ = 2(W/S)/(ρ·c̄·a·g), within 5 %,
//! for μ = 10, 30, 100. The aerodynamics is the project's unsteady strip theory (Wagner and
//! Küssner lag states, apparent mass); the plunge equation m·z̈ = L is marched here by RK4.

mod common;

use std::f64::consts::PI;

use flexloads::aero::{
    AeroOptions, AeroState, AeroStrips, FlightCondition, GustDirection, GustEncounter, GustProfile,
    GustSign, Kinematics, NodeAcceleration, NodeMotion, StripAero,
};
use nalgebra::Vector3;

const RHO: f64 = 1.225;
const SPEED: f64 = 100.0;
const CHORD: f64 = 2.0;
const G: f64 = 9.80665;
const A: f64 = 2.0 * PI;

/// One rigid strip of unit span (2D strip theory, lift slope 2π, no 3D correction).
fn airfoil() -> StripAero {
    let model = common::rigid_airfoil(CHORD, 0.25 * CHORD);
    let strips = AeroStrips::from_model(&model).expect("strips");
    StripAero::new(
        strips,
        FlightCondition {
            density: RHO,
            airspeed: SPEED,
            attitude: 0.0,
        },
        AeroOptions::default(),
        &[],
    )
    .expect("aero")
}

/// Vertical strip force and lag rates for plunge (z, ż, z̈) at time t.
fn lift(
    aero: &StripAero,
    gust: &GustEncounter,
    z: f64,
    zd: f64,
    zdd: f64,
    lag: &[f64],
    t: f64,
) -> (f64, Vec<f64>) {
    let nodes: Vec<NodeMotion> = aero
        .strips()
        .jig_positions()
        .iter()
        .map(|&x0| NodeMotion {
            x: x0 + Vector3::z() * z,
            v: Vector3::z() * zd,
            ..NodeMotion::at_rest(x0)
        })
        .collect();
    let acc: Vec<NodeAcceleration> = nodes
        .iter()
        .map(|_| NodeAcceleration {
            linear: Vector3::z() * zdd,
            angular: Vector3::zeros(),
        })
        .collect();
    let g = aero
        .gust_at_leading_edges(Kinematics::Linear, &nodes, gust, t)
        .expect("gust");
    let loads = aero
        .evaluate(
            Kinematics::Linear,
            &AeroState {
                nodes: &nodes,
                accelerations: Some(&acc),
                lag,
                gust: &g,
                controls: &[],
                rotation_vectors: None,
            },
        )
        .expect("loads");
    (loads.nodal.iter().map(|f| f[2]).sum(), loads.lag_rates)
}

/// Peak Δn of the plunging airfoil of mass ratio μ.
fn peak_load_factor(mu: f64, u_de: f64) -> (f64, f64) {
    let aero = airfoil();
    let wing_loading = 0.5 * mu * RHO * CHORD * A * G; // W/S from μ = 2(W/S)/(ρ c a g)
    let mass = wing_loading * CHORD / G; // unit span
    let h = 12.5 * CHORD;
    let gust = GustEncounter::new(
        GustProfile::new(u_de, h, GustDirection::Vertical, GustSign::Up).expect("gust"),
        SPEED,
        0.0,
    )
    .expect("encounter");
    // State [z, ż, lag…]; z̈ from m·z̈ = L(z̈) with the apparent mass linear in z̈.
    let rhs = |t: f64, y: &[f64]| -> (Vec<f64>, f64) {
        let lag = &y[2..];
        let (l0, rates) = lift(&aero, &gust, y[0], y[1], 0.0, lag, t);
        let (l1, _) = lift(&aero, &gust, y[0], y[1], 1.0, lag, t);
        let zdd = l0 / (mass - (l1 - l0));
        let mut d = vec![y[1], zdd];
        d.extend(rates);
        (d, zdd)
    };
    let dt = 0.05 * CHORD / (2.0 * SPEED);
    let mut y = vec![0.0; 2 + aero.lag_state_count()];
    let (mut t, mut peak) = (0.0, 0.0_f64);
    while t < 2.0 * 2.0 * h / SPEED + 1.0 {
        let (k1, a) = rhs(t, &y);
        peak = peak.max(a / G);
        let step = |k: &[f64], s: f64| y.iter().zip(k).map(|(v, d)| v + s * d).collect::<Vec<_>>();
        let (k2, _) = rhs(t + 0.5 * dt, &step(&k1, 0.5 * dt));
        let (k3, _) = rhs(t + 0.5 * dt, &step(&k2, 0.5 * dt));
        let (k4, _) = rhs(t + dt, &step(&k3, dt));
        for i in 0..y.len() {
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        t += dt;
    }
    let k_g = 0.88 * mu / (5.3 + mu);
    (peak, k_g * RHO * u_de * SPEED * A / (2.0 * wing_loading))
}

#[test]
fn a4_pratt_walker_gust_load_factor() {
    for mu in [10.0, 30.0, 100.0] {
        let (dn, reference) = peak_load_factor(mu, 10.0);
        let error = (dn - reference) / reference;
        println!(
            "μ = {mu}: Δn {dn:.5}, Pratt–Walker {reference:.5}, error {:+.2} %",
            100.0 * error
        );
        assert!(error.abs() < 0.05, "μ = {mu}: {dn} vs {reference}");
    }
}
