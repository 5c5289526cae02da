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

use super::downwash::TailDownwash;
use super::gust::GustEncounter;
use super::linear::LinearAero;
use super::motion::{NodeAcceleration, NodeMotion, StripKinematics, kinematics, transfer};
use super::strips::{AeroStrip, AeroStrips, ChordPoint, StripError, check_len};

type V3 = Vector3<f64>;

/// Lag states per strip: Wagner z₁, z₂, then Küssner g₁, g₂.
pub const LAG_STATES_PER_STRIP: usize = 4;

/// Nodal loads and per strip the lag targets [α_in, α_g].
pub type LoadsAndTargets = (Vec<Vector6<f64>>, Vec<[f64; 2]>);

/// A two-term exponential indicial function 1 − Σ A_i e^(−b_i s) (R.T. Jones 1940).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jones {
    pub amplitudes: [f64; 2],
    pub exponents: [f64; 2],
}

impl Jones {
    /// The value at s semi-chords.
    pub fn indicial(&self, s: f64) -> f64 {
        1.0 - (0..2)
            .map(|i| self.amplitudes[i] * (-self.exponents[i] * s).exp())
            .sum::<f64>()
    }

    /// The value at s = 0, the weight of the input passed straight through.
    pub fn direct(&self) -> f64 {
        1.0 - self.amplitudes[0] - self.amplitudes[1]
    }
}

/// Wagner φ(s) = 1 − 0.165e^(−0.0455s) − 0.335e^(−0.3s) (R.T. Jones, NACA Report 681).
pub const WAGNER: Jones = Jones {
    amplitudes: [0.165, 0.335],
    exponents: [0.0455, 0.3],
};

/// Küssner ψ(s) = 1 − 0.5e^(−0.13s) − 0.5e^(−s) (DESIGN §5).
pub const KUSSNER: Jones = Jones {
    amplitudes: [0.5, 0.5],
    exponents: [0.13, 1.0],
};

/// Which kinematics the loads are evaluated with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kinematics {
    /// Current geometry: relative wind from the actual velocity and orientation, follower loads.
    Nonlinear,
    /// First-order expansion of the nonlinear loads about the jig.
    Linear,
}

/// Air density, true airspeed and the pitch attitude of the model axes; the undisturbed air
/// moves at V·ŵ relative to the aircraft, ŵ = (cos θ, 0, sin θ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightCondition {
    /// [kg/m³]
    pub density: f64,
    /// [m/s]
    pub airspeed: f64,
    /// Nose-up pitch θ of the model axes from the flight path [rad]: 0 for models whose axes
    /// are the flight-path axes (nonlinear runs rotate the structure instead); a linear run
    /// expanded about the jig at a trimmed attitude sets it (DESIGN §7).
    pub attitude: f64,
}

impl FlightCondition {
    /// Unit vector of the free stream in model axes, ŵ = Rᵀx̂ with R the pitch rotation.
    pub fn wind(&self) -> V3 {
        V3::new(self.attitude.cos(), 0.0, self.attitude.sin())
    }

    /// A flight-path (earth) vector in model axes, Rᵀ·v.
    pub fn to_model_axes(&self, v: &V3) -> V3 {
        let (s, c) = self.attitude.sin_cos();
        V3::new(c * v.x - s * v.z, v.y, s * v.x + c * v.z)
    }

    /// Flight-path x of a point given in model axes, (R·p)·x̂.
    pub fn flight_path_x(&self, p: &V3) -> f64 {
        let (s, c) = self.attitude.sin_cos();
        c * p.x + s * p.z
    }
}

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

/// Unsteady strip aerodynamics of a model in both evaluation modes.
#[derive(Debug, Clone, PartialEq)]
pub struct StripAero {
    strips: AeroStrips,
    flight: FlightCondition,
    options: AeroOptions,
    linear: LinearAero,
    /// The wing's downwash at the tail, when a vortex-lattice gradient is known.
    downwash: Option<TailDownwash>,
}

impl StripAero {
    /// `reference_controls` (one per control variable, or empty for zeros) are the deflections
    /// the linear mode is expanded about.
    pub fn new(
        strips: AeroStrips,
        flight: FlightCondition,
        options: AeroOptions,
        reference_controls: &[f64],
    ) -> Result<Self, StripError> {
        for (what, value) in [("density", flight.density), ("airspeed", flight.airspeed)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(StripError::BadFlight { what, value });
            }
        }
        if !flight.attitude.is_finite() {
            return Err(StripError::NotFinite {
                what: "attitude",
                value: flight.attitude,
            });
        }
        let cd = options.drag_coefficient;
        if !(cd.is_finite() && cd >= 0.0) {
            return Err(StripError::BadDrag(cd));
        }
        let controls = match reference_controls.len() {
            0 => vec![0.0; strips.controls().len()],
            _ => {
                check_len(
                    "reference controls",
                    strips.controls().len(),
                    reference_controls.len(),
                )?;
                if let Some(&value) = reference_controls.iter().find(|u| !u.is_finite()) {
                    return Err(StripError::NotFinite {
                        what: "reference control",
                        value,
                    });
                }
                reference_controls.to_vec()
            }
        };
        let linear = LinearAero::new(&strips, &flight, &options, &controls);
        Ok(StripAero {
            strips,
            flight,
            options,
            linear,
            downwash: None,
        })
    }

    /// The same strips with the wing's downwash on the tail.
    pub fn with_downwash(self, downwash: Option<TailDownwash>) -> Self {
        StripAero { downwash, ..self }
    }

    /// The wing–tail downwash coupling, if any.
    pub fn downwash(&self) -> Option<&TailDownwash> {
        self.downwash.as_ref()
    }

    pub fn strips(&self) -> &AeroStrips {
        &self.strips
    }
    pub fn flight(&self) -> &FlightCondition {
        &self.flight
    }
    pub fn options(&self) -> &AeroOptions {
        &self.options
    }
    /// The linear operator (per-strip blocks, dense assembly) of [`Kinematics::Linear`].
    pub fn linear(&self) -> &LinearAero {
        &self.linear
    }
    /// Number of lag states, [`LAG_STATES_PER_STRIP`] per strip.
    pub fn lag_state_count(&self) -> usize {
        LAG_STATES_PER_STRIP * self.strips.len()
    }
    /// Lag states in equilibrium with the jig at rest and the reference controls: the
    /// expansion point of the linear mode.
    pub fn reference_lag_states(&self) -> Vec<f64> {
        self.linear.reference_lag_states()
    }

    /// Linear mode only: per strip the targets of its lag states, [α_in, α_g], as
    /// [`StripAero::evaluate`] would give them (two rows of each strip block instead of all);
    /// `symmetric`: the state is mirror-symmetric, one strip of each mirror pair is evaluated.
    pub fn linear_lag_targets(
        &self,
        state: &AeroState,
        symmetric: bool,
    ) -> Result<Vec<[f64; 2]>, StripError> {
        self.check(state)?;
        Ok(self.linear.lag_targets(&self.strips, state, symmetric))
    }

    /// Nonlinear mode with the lag states advanced in the same pass: each strip is evaluated
    /// with the lags of `state`, `advance(k, load)` returns its new lags z′, and the nodal loads
    /// are those at z′. At fixed kinematics the lift is affine in the lags, C_L = slope·(c₀·α
    /// plus Σ aᵢzᵢ), along the lift direction at the quarter chord, and the moment does not
    /// depend on them, so the force at z′ is F + lift_dir·q·c·w·slope·Σ aᵢ(z′ᵢ − zᵢ): one
    /// evaluation instead of two. The strip outputs and lag rates are those at the lags of `state`.
    pub fn evaluate_advancing_lags(
        &self,
        state: &AeroState,
        advance: &mut dyn FnMut(usize, &StripLoad) -> [f64; LAG_STATES_PER_STRIP],
    ) -> Result<AeroLoads, StripError> {
        self.check(state)?;
        let n = self.strips.len();
        let mut out = AeroLoads {
            nodal: vec![Vector6::zeros(); self.strips.node_count()],
            lag_rates: Vec::with_capacity(LAG_STATES_PER_STRIP * n),
            strips: Vec::with_capacity(n),
        };
        let (a, k) = (WAGNER.amplitudes, KUSSNER.amplitudes);
        let amplitudes = [a[0], a[1], k[0], k[1]];
        for (i, s) in self.strips.strips().iter().enumerate() {
            let kin = kinematics(s, state.nodes, state.accelerations);
            let inputs = strip_inputs(s, i, state);
            let (load, rates) = strip_loads(s, &kin, &self.flight, &self.options, &inputs);
            let next = advance(i, &load);
            let qcw = 0.5 * self.flight.density * load.airspeed * load.airspeed * s.chord * s.width;
            let dcl: f64 = (0..LAG_STATES_PER_STRIP)
                .map(|w| amplitudes[w] * (next[w] - inputs.lag[w]))
                .sum();
            let force = load.force + load.lift_direction * (qcw * s.lift_slope() * dcl);
            transfer(
                &s.attachment,
                &kin.levers,
                force,
                load.moment,
                &mut out.nodal,
            );
            out.lag_rates.extend_from_slice(&rates);
            out.strips.push(load);
        }
        Ok(out)
    }

    /// Linear mode only: the nodal loads at the lags `advance` returns from each strip's
    /// [α_in, α_g], with those targets ([`LinearAero::loads_advancing_lags`]); `symmetric`: the
    /// state is mirror-symmetric, one strip of each mirror pair is evaluated.
    pub fn linear_loads_advancing_lags(
        &self,
        state: &AeroState,
        symmetric: bool,
        advance: &mut dyn FnMut(usize, [f64; 2]) -> [f64; 4],
    ) -> Result<LoadsAndTargets, StripError> {
        self.check(state)?;
        Ok(self
            .linear
            .loads_advancing_lags(&self.strips, state, symmetric, advance))
    }

    /// Strip loads as nodal 6-vectors and the lag-state rates.
    pub fn evaluate(&self, mode: Kinematics, state: &AeroState) -> Result<AeroLoads, StripError> {
        self.check(state)?;
        match mode {
            Kinematics::Linear => Ok(self.linear.evaluate(&self.strips, state)),
            // The advancing pass with the lags left as they are (z′ = z: no lift change).
            Kinematics::Nonlinear => self.evaluate_advancing_lags(state, &mut |k, _| {
                let l = &state.lag[LAG_STATES_PER_STRIP * k..LAG_STATES_PER_STRIP * (k + 1)];
                [l[0], l[1], l[2], l[3]]
            }),
        }
    }

    /// Lag states in equilibrium with the instantaneous inputs (z_i = α_in, g_j = α_g): the
    /// quasi-steady values for trim or for starting a run; `state.lag` is ignored.
    pub fn steady_lag_states(
        &self,
        mode: Kinematics,
        state: &AeroState,
    ) -> Result<Vec<f64>, StripError> {
        let zeros = vec![0.0; self.lag_state_count()];
        let probe = AeroState {
            lag: &zeros,
            ..*state
        };
        let loads = self.evaluate(mode, &probe)?;
        Ok(loads
            .strips
            .iter()
            .flat_map(|l| [l.incidence, l.incidence, l.gust_angle, l.gust_angle])
            .collect())
    }

    /// Gust velocities at the strips' leading edges at time `t` (current positions in the
    /// nonlinear mode, jig positions in the linear mode: penetration per strip, VALIDATION A6).
    pub fn gust_at_leading_edges(
        &self,
        mode: Kinematics,
        nodes: &[NodeMotion],
        gust: &GustEncounter,
        t: f64,
    ) -> Result<Vec<V3>, StripError> {
        let f = &self.flight;
        Ok(self
            .strips
            .leading_edges(mode, nodes)?
            .into_iter()
            .map(|p| f.to_model_axes(&gust.velocity_vector(f.flight_path_x(&p), t)))
            .collect())
    }

    fn check(&self, state: &AeroState) -> Result<(), StripError> {
        self.strips.check_nodes(state.nodes, state.accelerations)?;
        check_len("lag states", self.lag_state_count(), state.lag.len())?;
        if !state.gust.is_empty() {
            check_len("gust velocities", self.strips.len(), state.gust.len())?;
        }
        check_len(
            "controls",
            self.strips.controls().len(),
            state.controls.len(),
        )
    }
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
    let rate = speed / b;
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
