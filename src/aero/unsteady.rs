//! Unsteady strip theory as first-order state equations (DESIGN §5): Wagner lag states driven by
//! the three-quarter-chord angle of attack, Küssner lag states driven by the gust angle at the
//! leading edge, apparent-mass terms and the moment about the aerodynamic centre.
//!
//! Indicial functions (R.T. Jones; s = Vt/b semi-chords travelled, b = c/2):
//! φ(s) = 1 − A₁e^(−β₁s) − A₂e^(−β₂s) (Wagner), ψ(s) = 1 − K₁e^(−γ₁s) − K₂e^(−γ₂s) (Küssner).
//! Their exact realisation, with lag states normalised to be lagged angles (steady value = input):
//!
//! - ż_i = (β_i V/b)(α_in − z_i), c_l,circ = c_lα [(1 − A₁ − A₂) α_in + A₁z₁ + A₂z₂];
//! - ġ_j = (γ_j V/b)(α_g − g_j), c_l,gust = c_lα [(1 − K₁ − K₂) α_g + K₁g₁ + K₂g₂];
//!
//! a unit step from rest gives z_i = 1 − e^(−β_i s), hence c_l/c_lα = φ(s) (and ψ(s)) exactly.
//! Inputs: α_in = α_¾ + θ − α₀ + τδ, with α_¾ = atan2(u·e_n, u·e_c) of the relative wind
//! u = V x̂ − ṗ_¾ in the current section axes (large angles handled; no stall), twist θ, zero-lift
//! angle α₀, flap effectiveness τ and control deflection δ; α_g = (g_n u_c − g_c u_n)/|u|², the
//! gust velocity g at the leading edge normal to the local relative wind over the airspeed: the
//! Küssner states are driven linearly by the gust velocity (DESIGN §5), so the nonlinear increment
//! Δ carries the deformed geometry and the strip's own motion but no gust-amplitude nonlinearity.
//!
//! Loads on a strip of width w (q = ½ρV², V the in-plane airspeed |u − (u·e_s)e_s|):
//! - lift q c w (c_l,circ + c_l,gust) ⟂ the in-plane relative wind (l̂ = û × e_s), at the
//!   aerodynamic centre; drag q c w c_d0 along û (c_d0 = 0 by default);
//! - apparent mass (Theodorsen, NACA Report 496, non-circulatory terms): πρb²w(−a_mid·e_n) along e_n at
//!   mid-chord, πρb²w V q along e_n at the ¾ chord (q = ω·e_s the pitch rate) and the pure
//!   moment −πρb⁴w/8 q̇ about e_s — together Theodorsen's πρb²(ḧ + Vα̇ − baα̈) and its moment;
//! - moment q c² w (c_m0 + c_mδ δ) about e_s at the aerodynamic centre.
//!
//! [`Kinematics::Nonlinear`] evaluates these on the current geometry (follower loads);
//! [`Kinematics::Linear`] is their exact first-order expansion about the jig at rest with the
//! free stream V x̂ and lag states in equilibrium ([`super::linear`]).

use nalgebra::{Vector3, Vector6};

use super::flow::FlightCondition;
use super::indicial::{KUSSNER, LAG_STATES_PER_STRIP, WAGNER};
use super::motion::StripKinematics;
use super::node_motion::{NodeAcceleration, NodeMotion};
use super::strips::{AeroStrip, ChordPoint};

type V3 = Vector3<f64>;

/// Nodal loads and per strip the lag targets [α_in, α_g].
pub type LoadsAndTargets = (Vec<Vector6<f64>>, Vec<[f64; 2]>);

/// Modelling options of the strips.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AeroOptions {
    /// Sectional drag coefficient c_d0 along the relative wind (0: drag ignored).
    pub drag_coefficient: f64,
}

/// Everything the loads depend on at one instant.
#[derive(Debug, Clone, Copy)]
pub struct AeroState<'a> {
    /// One per model node.
    pub nodes: &'a [NodeMotion],
    /// One per model node, or `None` for zero accelerations (no apparent-mass inertia terms).
    pub accelerations: Option<&'a [NodeAcceleration]>,
    /// [`LAG_STATES_PER_STRIP`] per strip, strip after strip.
    pub lag: &'a [f64],
    /// Gust velocity at each strip's leading edge (aircraft axes), or empty for still air.
    pub gust: &'a [V3],
    /// One per control variable ([`AeroStrips::controls`]) [rad].
    pub controls: &'a [f64],
    /// One per model node: log R, the rotation vector since the jig, when the caller has it
    /// (linear kinematics integrate it); `None` takes it from the rotation matrices.
    pub rotation_vectors: Option<&'a [V3]>,
}

/// Loads and diagnostics of one strip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripLoad {
    /// Reference point (aerodynamic centre) the force acts at [m].
    pub point: V3,
    pub force: V3,
    /// Moment about `point` [N·m].
    pub moment: V3,
    /// Circulatory (Wagner) lift q c w c_l,circ [N].
    pub circulatory_lift: f64,
    /// Gust (Küssner) lift q c w c_l,gust [N].
    pub gust_lift: f64,
    /// Apparent-mass normal force [N].
    pub apparent_force: f64,
    /// Circulatory input α_in [rad].
    pub incidence: f64,
    /// Gust input α_g [rad].
    pub gust_angle: f64,
    /// In-plane airspeed V [m/s].
    pub airspeed: f64,
    /// Unit lift direction l̂.
    pub lift_direction: V3,
}

/// Loads of all strips.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroLoads {
    /// [F; M] per model node.
    pub nodal: Vec<Vector6<f64>>,
    /// Rates of the lag states, laid out like [`AeroState::lag`].
    pub lag_rates: Vec<f64>,
    pub strips: Vec<StripLoad>,
}

impl AeroLoads {
    /// Power of the nodal loads on the nodes' motion, Σ F·v + M·ω [W]: the rate of work done by
    /// the air on the structure (virtual work of the interpolated strip loads, Eq. 39–40).
    pub fn power(&self, nodes: &[NodeMotion]) -> f64 {
        nodal_power(&self.nodal, nodes)
    }
}

/// Σ F_i·v_i + M_i·ω_i over the nodes present in both slices [W].
pub fn nodal_power(loads: &[Vector6<f64>], nodes: &[NodeMotion]) -> f64 {
    loads
        .iter()
        .zip(nodes)
        .map(|(f, n)| f.fixed_rows::<3>(0).dot(&n.v) + f.fixed_rows::<3>(3).dot(&n.omega))
        .sum()
}

/// Inputs of one strip besides its kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StripInputs {
    pub lag: [f64; 4],
    pub gust: V3,
    pub control: f64,
}

/// Inputs of strip `k` from a checked state.
pub(crate) fn strip_inputs(s: &AeroStrip, k: usize, state: &AeroState) -> StripInputs {
    let l = &state.lag[LAG_STATES_PER_STRIP * k..LAG_STATES_PER_STRIP * (k + 1)];
    StripInputs {
        lag: [l[0], l[1], l[2], l[3]],
        gust: state.gust.get(k).copied().unwrap_or_else(V3::zeros),
        control: s.control.map_or(0.0, |c| state.controls[c.variable]),
    }
}

/// The nonlinear strip loads about the current reference point and the lag-state rates
/// (module documentation).
pub(crate) fn strip_loads(
    s: &AeroStrip,
    kin: &StripKinematics,
    flight: &FlightCondition,
    options: &AeroOptions,
    inputs: &StripInputs,
) -> (StripLoad, [f64; 4]) {
    let rho = flight.density;
    let (ec, es, en) = (
        kin.axes.column(0).into_owned(),
        kin.axes.column(1).into_owned(),
        kin.axes.column(2).into_owned(),
    );
    let b = 0.5 * s.chord;
    let u = flight.wind() * flight.airspeed - kin.velocity(ChordPoint::ThreeQuarterChord);
    let (uc, un) = (u.dot(&ec), u.dot(&en));
    let speed = uc.hypot(un);
    let (lift_direction, wind) = if speed > 0.0 {
        ((en * uc - ec * un) / speed, (ec * uc + en * un) / speed)
    } else {
        (en, ec)
    };
    let alpha = un.atan2(uc);
    let (tau, cm_delta) = s
        .control
        .map_or((0.0, 0.0), |c| (c.effectiveness, c.moment_slope));
    let incidence = alpha + s.twist - s.alpha_zero + tau * inputs.control;
    let (g_c, g_n) = (inputs.gust.dot(&ec), inputs.gust.dot(&en));
    let gust_angle = if speed > 0.0 {
        (g_n * uc - g_c * un) / (speed * speed)
    } else {
        0.0
    };
    let [z1, z2, g1, g2] = inputs.lag;
    let (a, k) = (WAGNER.amplitudes, KUSSNER.amplitudes);
    let slope = s.lift_slope();
    let cl_circ = slope * (WAGNER.direct() * incidence + a[0] * z1 + a[1] * z2);
    let cl_gust = slope * (KUSSNER.direct() * gust_angle + k[0] * g1 + k[1] * g2);
    let qcw = 0.5 * rho * speed * speed * s.chord * s.width;
    let (circulatory_lift, gust_lift) = (qcw * cl_circ, qcw * cl_gust);
    let mass = std::f64::consts::PI * rho * b * b * s.width;
    let pitch_rate = kin.angular_velocity.dot(&es);
    let pitch_acceleration = kin.angular_acceleration.dot(&es);
    let f_mass = -mass * kin.acceleration(ChordPoint::MidChord).dot(&en);
    let f_rate = mass * speed * pitch_rate;
    let point = kin.point(ChordPoint::QuarterChord);
    let arm = |p: ChordPoint| kin.point(p) - point;
    let force = lift_direction * (circulatory_lift + gust_lift)
        + wind * (qcw * options.drag_coefficient)
        + en * (f_mass + f_rate);
    let moment = es
        * (qcw * s.chord * (s.cm0 + cm_delta * inputs.control)
            - mass * b * b / 8.0 * pitch_acceleration)
        + arm(ChordPoint::MidChord).cross(&(en * f_mass))
        + arm(ChordPoint::ThreeQuarterChord).cross(&(en * f_rate));
    let rate = s.lag_rate_scale * speed / b;
    let rates = [
        WAGNER.exponents[0] * rate * (incidence - z1),
        WAGNER.exponents[1] * rate * (incidence - z2),
        KUSSNER.exponents[0] * rate * (gust_angle - g1),
        KUSSNER.exponents[1] * rate * (gust_angle - g2),
    ];
    let load = StripLoad {
        point,
        force,
        moment,
        circulatory_lift,
        gust_lift,
        apparent_force: f_mass + f_rate,
        incidence,
        gust_angle,
        airspeed: speed,
        lift_direction,
    };
    (load, rates)
}
