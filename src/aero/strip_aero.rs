//! The strip aerodynamics of one aircraft (DESIGN §5): the strips, the flight condition, the
//! linear operator of their first-order expansion and the wing's downwash at the tail, evaluated
//! in either kinematics ([`Kinematics`]) — the façade the analysis layer uses.

use nalgebra::{Vector3, Vector6};

use super::downwash::TailDownwash;
use super::flow::{FlightCondition, Kinematics};
use super::gust::GustEncounter;
use super::indicial::{KUSSNER, LAG_STATES_PER_STRIP, WAGNER};
use super::linear::LinearAero;
use super::motion::{kinematics, transfer};
use super::node_motion::NodeMotion;
use super::strips::{AeroStrips, StripError, check_len};
use super::unsteady::{
    AeroLoads, AeroOptions, AeroState, LoadsAndTargets, StripLoad, strip_inputs, strip_loads,
};

type V3 = Vector3<f64>;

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
