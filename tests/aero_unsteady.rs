//! Unsteady strip theory on a rigid airfoil: VALIDATION A1 (Wagner step in angle of attack) and
//! A2 (Küssner sharp-edged gust), time-marched with the lag-state equations, and positive
//! aerodynamic damping in plunge and pitch against Theodorsen (NACA Report 496).

mod common;

use std::f64::consts::PI;

use flexloads::aero::{
    AeroOptions, AeroState, AeroStrips, FlightCondition, KUSSNER, Kinematics, NodeAcceleration,
    NodeMotion, StripAero, StripLoad, WAGNER,
};
use nalgebra::{Matrix3, Rotation3, Vector3};

type V3 = Vector3<f64>;

const RHO: f64 = 1.225;
const SPEED: f64 = 50.0;
/// Chord 2 m: semi-chord b = 1 m, so s = V t / b.
const CHORD: f64 = 2.0;
const B: f64 = 0.5 * CHORD;
const MODES: [Kinematics; 2] = [Kinematics::Linear, Kinematics::Nonlinear];

/// A rigid airfoil: one strip of unit span on one beam element along y at 40 % chord.
fn airfoil() -> StripAero {
    let model = common::rigid_airfoil(CHORD, 0.4 * CHORD);
    let strips = AeroStrips::from_model(&model).unwrap_or_else(|e| panic!("{e}"));
    let flight = FlightCondition {
        density: RHO,
        airspeed: SPEED,
        attitude: 0.0,
    };
    StripAero::new(strips, flight, AeroOptions::default(), &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// Rigid motion: plunge h (up) and nose-up pitch θ about the spanwise line through x = `pivot`,
/// each as (value, rate, acceleration).
#[derive(Clone, Copy)]
struct Rigid {
    pivot: f64,
    h: [f64; 3],
    theta: [f64; 3],
}

impl Rigid {
    fn nodes(&self, aero: &StripAero) -> (Vec<NodeMotion>, Vec<NodeAcceleration>) {
        let r: Matrix3<f64> = Rotation3::from_axis_angle(&V3::y_axis(), self.theta[0]).into_inner();
        let (omega, alpha) = (V3::y() * self.theta[1], V3::y() * self.theta[2]);
        let pivot = V3::new(self.pivot, 0.0, 0.0);
        aero.strips()
            .jig_positions()
            .iter()
            .map(|&x0| {
                let arm = r * (x0 - pivot);
                let spin = omega.cross(&arm);
                let motion = NodeMotion {
                    x: pivot + arm + V3::z() * self.h[0],
                    r,
                    v: V3::z() * self.h[1] + spin,
                    omega,
                };
                let acc = NodeAcceleration {
                    linear: V3::z() * self.h[2] + alpha.cross(&arm) + omega.cross(&spin),
                    angular: alpha,
                };
                (motion, acc)
            })
            .unzip()
    }
}

/// Loads of the single strip and the power of the air on the airfoil.
fn evaluate(
    aero: &StripAero,
    mode: Kinematics,
    motion: &Rigid,
    lag: &[f64],
    gust: &[V3],
) -> (StripLoad, Vec<f64>, f64) {
    let (nodes, acc) = motion.nodes(aero);
    let state = AeroState {
        nodes: &nodes,
        accelerations: Some(&acc),
        lag,
        gust,
        controls: &[],
        rotation_vectors: None,
    };
    let loads = aero
        .evaluate(mode, &state)
        .unwrap_or_else(|e| panic!("{e}"));
    let power = loads.power(&nodes);
    (loads.strips[0], loads.lag_rates, power)
}

/// One classical Runge–Kutta step of the lag states under a prescribed motion and gust.
fn rk4(
    aero: &StripAero,
    mode: Kinematics,
    (motion, gust): (&dyn Fn(f64) -> Rigid, &[V3]),
    t: f64,
    dt: f64,
    lag: &[f64],
) -> Vec<f64> {
    let rate = |t: f64, z: &[f64]| evaluate(aero, mode, &motion(t), z, gust).1;
    let axpy = |z: &[f64], k: &[f64], h: f64| -> Vec<f64> {
        z.iter().zip(k).map(|(a, b)| a + h * b).collect()
    };
    let k1 = rate(t, lag);
    let k2 = rate(t + 0.5 * dt, &axpy(lag, &k1, 0.5 * dt));
    let k3 = rate(t + 0.5 * dt, &axpy(lag, &k2, 0.5 * dt));
    let k4 = rate(t + dt, &axpy(lag, &k3, dt));
    (0..lag.len())
        .map(|i| lag[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        .collect()
}

/// Steady lift per unit angle of the strip, ½ρV² c·1 m·2π [N/rad].
fn steady_lift_slope() -> f64 {
    0.5 * RHO * SPEED * SPEED * CHORD * 2.0 * PI
}

/// VALIDATION A1 (Wagner, R.T. Jones): after a step in angle of attack of a rigid airfoil the
/// circulatory lift over the steady lift is φ(s) = 1 − 0.165e^(−0.0455s) − 0.335e^(−0.3s),
/// s = 2Vt/c, within 1e-4, time-marched.
#[test]
fn a1_wagner_step_in_angle_of_attack() {
    let aero = airfoil();
    let alpha = 0.02;
    let step = Rigid {
        pivot: 0.25 * CHORD,
        h: [0.0; 3],
        theta: [alpha, 0.0, 0.0],
    };
    let ds = 0.05;
    let dt = ds * B / SPEED;
    for mode in MODES {
        let mut lag = vec![0.0; 4];
        let mut worst: f64 = 0.0;
        for n in 0..=2000 {
            let s = n as f64 * ds;
            let (load, _, _) = evaluate(&aero, mode, &step, &lag, &[]);
            let ratio = load.circulatory_lift / (steady_lift_slope() * alpha);
            worst = worst.max((ratio - WAGNER.indicial(s)).abs());
            lag = rk4(&aero, mode, (&|_| step, &[]), n as f64 * dt, dt, &lag);
        }
        println!("A1 {mode:?}: worst |L_c/L_steady − φ(s)| over s ∈ [0, 100] = {worst:.2e}");
        assert!(worst < 1e-4, "{mode:?}: {worst:e}");
    }
}

/// VALIDATION A2 (Küssner): a rigid airfoil entering a sharp-edged gust; lift over the steady
/// lift is ψ(s) = 1 − 0.5e^(−0.13s) − 0.5e^(−s) within 1e-4, time-marched.
#[test]
fn a2_kussner_sharp_edged_gust() {
    let aero = airfoil();
    let gust = [V3::z() * 1.0];
    let rest = Rigid {
        pivot: 0.0,
        h: [0.0; 3],
        theta: [0.0; 3],
    };
    let ds = 0.05;
    let dt = ds * B / SPEED;
    for mode in MODES {
        let mut lag = vec![0.0; 4];
        let mut worst: f64 = 0.0;
        for n in 0..=2000 {
            let s = n as f64 * ds;
            let (load, _, _) = evaluate(&aero, mode, &rest, &lag, &gust);
            let steady = steady_lift_slope() * load.gust_angle;
            worst = worst.max((load.force.z / steady - KUSSNER.indicial(s)).abs());
            assert!((load.force.z - load.gust_lift).abs() <= 1e-12 * steady);
            lag = rk4(&aero, mode, (&|_| rest, &gust), n as f64 * dt, dt, &lag);
        }
        println!("A2 {mode:?}: worst |L/L_steady − ψ(s)| over s ∈ [0, 100] = {worst:.2e}");
        assert!(worst < 1e-4, "{mode:?}: {worst:e}");
    }
}

/// Complex numbers as (re, im) for the frequency-domain references.
type C = (f64, f64);

fn cmul(a: C, b: C) -> C {
    (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}

fn cdiv(a: C, b: C) -> C {
    let d = b.0 * b.0 + b.1 * b.1;
    ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
}

/// Theodorsen's C(k) = H₁⁽²⁾/(H₁⁽²⁾ + iH₀⁽²⁾), Bessel functions by their ascending series
/// (Abramowitz & Stegun 9.1.10–9.1.13; converged for k ≤ 1).
fn theodorsen(k: f64) -> C {
    let gamma = 0.577_215_664_901_532_9;
    let x = 0.25 * k * k;
    let (mut j0, mut j1, mut y0s, mut y1s) = (0.0, 0.0, 0.0, 0.0);
    let (mut term, mut harmonic) = (1.0, 0.0);
    for m in 0..30 {
        if m > 0 {
            term *= -x / (m * m) as f64;
            harmonic += 1.0 / m as f64;
        }
        let t1 = term * 0.5 * k / (m + 1) as f64;
        j0 += term;
        j1 += t1;
        y0s -= term * harmonic;
        y1s += t1 * (2.0 * harmonic + 1.0 / (m + 1) as f64 - 2.0 * gamma);
    }
    let log = (0.5 * k).ln();
    let y0 = 2.0 / PI * ((log + gamma) * j0 + y0s);
    let y1 = -2.0 / (PI * k) + 2.0 / PI * log * j1 - y1s / PI;
    let h1 = (j1, -y1);
    let h0 = (j0, -y0);
    cdiv(h1, (h1.0 - h0.1, h1.1 + h0.0))
}

/// C(k) of the R.T. Jones approximation: 1 − Σ A_i ik/(ik + β_i).
fn jones(k: f64) -> C {
    (0..2).fold((1.0, 0.0), |c, i| {
        let (a, b) = (WAGNER.amplitudes[i], WAGNER.exponents[i]);
        let r = cdiv((0.0, a * k), (b, k));
        (c.0 - r.0, c.1 - r.1)
    })
}

/// Work per cycle per unit span of the air on a plunging airfoil, h = h₀ sin ωt (Theodorsen):
/// W = −2π²ρVbωh₀²F(k).
fn plunge_work(c: C, omega: f64, h0: f64) -> f64 {
    -2.0 * PI * PI * RHO * SPEED * B * omega * h0 * h0 * c.0
}

/// Work per cycle per unit span on an airfoil pitching by θ₀ about a (semi-chords aft of mid
/// chord) (Theodorsen): W = π²ρV²b²θ₀²[2(a + ½)(G + Fk(½ − a)) − k(½ − a)].
fn pitch_work(c: C, k: f64, a: f64, theta0: f64) -> f64 {
    let bracket = 2.0 * (a + 0.5) * (c.1 + c.0 * k * (0.5 - a)) - k * (0.5 - a);
    PI * PI * RHO * SPEED * SPEED * B * B * theta0 * theta0 * bracket
}

/// Work of the air over the second of two cycles, lag states started on the periodic
/// solution of linear theory z_i = Re(β_i/(β_i + ik) α̂) (so no transient to wait for).
fn cycle_work(
    aero: &StripAero,
    mode: Kinematics,
    k: f64,
    alpha_hat: C,
    motion: &dyn Fn(f64) -> Rigid,
) -> f64 {
    let omega = k * SPEED / B;
    let steps = 400;
    let dt = 2.0 * PI / omega / steps as f64;
    let mut lag: Vec<f64> = (0..2)
        .map(|i| {
            let b = WAGNER.exponents[i];
            cmul(cdiv((b, 0.0), (b, k)), alpha_hat).0
        })
        .chain([0.0, 0.0])
        .collect();
    let mut work = 0.0;
    for n in 0..2 * steps {
        let t = n as f64 * dt;
        if n >= steps {
            let p0 = evaluate(aero, mode, &motion(t), &lag, &[]).2;
            let next = rk4(aero, mode, (motion, &[]), t, dt, &lag);
            let p1 = evaluate(aero, mode, &motion(t + dt), &next, &[]).2;
            work += 0.5 * dt * (p0 + p1);
            lag = next;
        } else {
            lag = rk4(aero, mode, (motion, &[]), t, dt, &lag);
        }
    }
    work
}

/// Positive aerodynamic damping: in still air a rigid strip plunging (h = h₀ sin ωt) or
/// pitching (θ = θ₀ sin ωt about the quarter chord or the 40 % elastic axis) loses energy to
/// the air every cycle, at k = ωb/V = 0.05, 0.2, 0.5 and 1, in both modes. The time-marched
/// work equals the frequency-domain work with Jones's C(k) within 0.2 %; Theodorsen's exact
/// C(k) differs from Jones's by up to 2.2 % in plunge and 4 % in pitch about the elastic axis.
#[test]
fn positive_aerodynamic_damping_plunge_and_pitch() {
    let aero = airfoil();
    let (h0, theta0) = (0.02 * B, 0.01);
    for k in [0.05, 0.2, 0.5, 1.0] {
        let omega = k * SPEED / B;
        let plunge = move |t: f64| Rigid {
            pivot: 0.0,
            h: [
                h0 * (omega * t).sin(),
                h0 * omega * (omega * t).cos(),
                -h0 * omega * omega * (omega * t).sin(),
            ],
            theta: [0.0; 3],
        };
        let alpha_plunge = (-h0 * omega / SPEED, 0.0);
        let w_jones = plunge_work(jones(k), omega, h0);
        let w_theo = plunge_work(theodorsen(k), omega, h0);
        for mode in MODES {
            let w = cycle_work(&aero, mode, k, alpha_plunge, &plunge);
            println!(
                "plunge k = {k:4}: {mode:?} W = {w:.6e} J, Jones {w_jones:.6e}, Theodorsen \
                 {w_theo:.6e} (sim/Theodorsen − 1 = {:+.4})",
                w / w_theo - 1.0
            );
            assert!(w < 0.0, "plunge k = {k} {mode:?}: W = {w}");
            assert!((w / w_jones - 1.0).abs() < 2e-3, "plunge k = {k} {mode:?}");
            assert!((w / w_theo - 1.0).abs() < 0.03, "plunge k = {k} {mode:?}");
        }
        for pivot_fraction in [0.25, 0.4] {
            let pivot = pivot_fraction * CHORD;
            let a = (pivot - B) / B;
            let pitch = move |t: f64| Rigid {
                pivot,
                h: [0.0; 3],
                theta: [
                    theta0 * (omega * t).sin(),
                    theta0 * omega * (omega * t).cos(),
                    -theta0 * omega * omega * (omega * t).sin(),
                ],
            };
            let alpha_pitch = ((0.75 * CHORD - pivot) * theta0 * omega / SPEED, -theta0);
            let w_jones = pitch_work(jones(k), k, a, theta0);
            let w_theo = pitch_work(theodorsen(k), k, a, theta0);
            for mode in MODES {
                let w = cycle_work(&aero, mode, k, alpha_pitch, &pitch);
                println!(
                    "pitch about {pivot_fraction} c, k = {k:4}: {mode:?} W = {w:.6e} J, Jones \
                     {w_jones:.6e}, Theodorsen {w_theo:.6e} (sim/Theodorsen − 1 = {:+.4})",
                    w / w_theo - 1.0
                );
                assert!(w < 0.0, "pitch {pivot_fraction} k = {k} {mode:?}: W = {w}");
                assert!(
                    (w / w_jones - 1.0).abs() < 2e-3,
                    "pitch {pivot_fraction} k = {k}"
                );
                assert!(
                    (w / w_theo - 1.0).abs() < 0.05,
                    "pitch {pivot_fraction} k = {k}"
                );
            }
        }
    }
}
