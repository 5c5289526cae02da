//! `AeroForcing`, the forcing of a gust run (DESIGN §7): gravity and the unsteady strip loads,
//! with the lag states condensed per step by the trapezoidal rule,
//! z_{n+1} = (z_n + ½h·ż_n + ½h·λ·α_{n+1}) / (1 + ½h·λ) for ż = λ(α − z).

use nalgebra::{Matrix6, Vector3};

use super::aeroelastic::AeroelasticModel;
use crate::aero::{
    AeroState, GustDirection, GustEncounter, KUSSNER, NodeMotion, StripError, WAGNER,
    WingAngleHistory,
};
use crate::structure::{
    DynamicState, ExternalLoads, Forcing, IterationCoefficients, Kinematics, NodalLoad,
};

/// Strip loads and lag states at the end of a step.
struct StripStep {
    nodal: Vec<nalgebra::Vector6<f64>>,
    lag: Vec<f64>,
    rate: Vec<f64>,
    /// Per strip the lag targets [α_in, α_g] the lags were advanced with.
    targets: Vec<[f64; 2]>,
}

/// The forcing of a gust run: gravity and the unsteady strip loads with their lag states.
pub struct AeroForcing<'a> {
    pub system: &'a AeroelasticModel,
    pub kinematics: Kinematics,
    pub gust: Option<GustEncounter>,
    pub controls: Vec<f64>,
    /// Lag states and their rates at the start of the current step.
    pub lag: Vec<f64>,
    pub lag_rate: Vec<f64>,
    step: f64,
    /// Set when an evaluation failed (reported by the caller instead of a NaN).
    pub failure: Option<StripError>,
    /// The time and strip step of the last evaluation: a step converged at the iterate
    /// evaluated last, so `accept` need not evaluate the strips again.
    last: Option<(f64, StripStep)>,
    /// Largest strip incidence |α_in + α_g| at the last accepted instant [rad].
    pub accepted_incidence: f64,
    /// The last aero tangent and its (h, β′, γ′) bits.
    tangent_cache: Option<([u64; 3], NodeBlocks)>,
    /// The wing's effective angle at the accepted instants (the delayed downwash at the tail),
    /// when the aircraft has the coupling.
    wing_angles: Option<WingAngleHistory>,
    /// Linear runs: the flow velocities at the jig leading edges of the last time evaluated
    /// (a function of time alone there, and a step evaluates its instant more than once).
    linear_flow: std::cell::RefCell<Option<(f64, Vec<Vector3<f64>>)>>,
    /// Linear runs: the step's states are mirror-symmetric and so is the flow (a vertical
    /// gust), so the linear strips evaluate one strip of each mirror pair.
    symmetric: bool,
    /// Linear run, vertical gust (or none), strips' mirror pairs on mirror-image nodes: the
    /// run's mirror-symmetric states may evaluate one strip of each pair.
    mirrorable: bool,
}

/// 6×6 blocks between model nodes.
type NodeBlocks = Vec<(usize, usize, Matrix6<f64>)>;

/// Lag states and rates at the end of a step, with the targets they were advanced with.
type LagStep = (Vec<f64>, Vec<f64>, Vec<[f64; 2]>);

impl<'a> AeroForcing<'a> {
    pub fn new(
        system: &'a AeroelasticModel,
        kinematics: Kinematics,
        gust: Option<GustEncounter>,
        controls: Vec<f64>,
        lag: Vec<f64>,
    ) -> Self {
        let n = lag.len();
        // The run starts from a trim: lags in equilibrium, the downwash steady before t = 0.
        let wing_angles = system
            .aero
            .downwash()
            .map(|d| WingAngleHistory::steady(0.0, d.steady_wing_angle(&lag)));
        AeroForcing {
            system,
            kinematics,
            gust,
            controls,
            lag,
            lag_rate: vec![0.0; n],
            step: 0.0,
            failure: None,
            last: None,
            accepted_incidence: 0.0,
            tangent_cache: None,
            wing_angles,
            linear_flow: std::cell::RefCell::new(None),
            symmetric: false,
            mirrorable: kinematics == Kinematics::Linear
                && gust.is_none_or(|g| g.profile().direction() == GustDirection::Vertical)
                && system.strips_mirror_the_structure(),
        }
    }

    /// λ of lag state w of strip k (1/s).
    fn rate_constant(&self, k: usize, w: usize, airspeed: f64) -> f64 {
        let b = 0.5 * self.system.aero.strips().strips()[k].chord;
        let beta = if w < 2 {
            WAGNER.exponents[w]
        } else {
            KUSSNER.exponents[w - 2]
        };
        beta * airspeed / b
    }

    /// Lag states w of strip k at the end of a step of size h and their rates, from the
    /// strip's targets [α_in, α_g] and airspeed at the end of the step (trapezoidal rule).
    fn advance_strip(
        &self,
        k: usize,
        [incidence, gust_angle]: [f64; 2],
        airspeed: f64,
        h: f64,
    ) -> ([f64; 4], [f64; 4]) {
        let (mut lag, mut rate) = ([0.0; 4], [0.0; 4]);
        for w in 0..4 {
            let target = if w < 2 { incidence } else { gust_angle };
            let lam = self.rate_constant(k, w, airspeed);
            let i = 4 * k + w;
            lag[w] = (self.lag[i] + 0.5 * h * self.lag_rate[i] + 0.5 * h * lam * target)
                / (1.0 + 0.5 * h * lam);
            rate[w] = lam * (target - lag[w]);
        }
        (lag, rate)
    }

    /// [`AeroForcing::advance_strip`] of every strip.
    fn advance_lags(
        &self,
        targets: impl Iterator<Item = ([f64; 2], f64)>,
        h: f64,
    ) -> (Vec<f64>, Vec<f64>) {
        let mut lag = self.lag.clone();
        let mut rate = vec![0.0; lag.len()];
        for (k, (target, airspeed)) in targets.enumerate() {
            let (l, r) = self.advance_strip(k, target, airspeed, h);
            lag[4 * k..4 * k + 4].copy_from_slice(&l);
            rate[4 * k..4 * k + 4].copy_from_slice(&r);
        }
        (lag, rate)
    }

    /// Runs `f` on the strip inputs of `state`: node motions, the gust at the leading edges,
    /// the current lag states and controls.
    fn with_probe<R>(
        &self,
        state: &DynamicState,
        f: impl FnOnce(&AeroState) -> Result<R, StripError>,
    ) -> Result<R, StripError> {
        let (motions, accelerations, rotations) = match self.kinematics {
            Kinematics::Linear => {
                let (m, a, r) = self.system.linear_strip_motions(state);
                (m, a, Some(r))
            }
            Kinematics::Nonlinear => {
                let (m, a) = self.system.node_motions(state, self.kinematics);
                (m, a, None)
            }
        };
        let mut linear_flow = self.linear_flow.borrow_mut();
        let gust = match (self.kinematics, linear_flow.take()) {
            (Kinematics::Linear, Some((time, v))) if time == state.time => v,
            _ => self.gust_velocities(&motions, state.time)?,
        };
        let result = f(&AeroState {
            nodes: &motions,
            accelerations: Some(&accelerations),
            lag: &self.lag,
            gust: &gust,
            controls: &self.controls,
            rotation_vectors: rotations.as_deref(),
        });
        if self.kinematics == Kinematics::Linear {
            *linear_flow = Some((state.time, gust));
        }
        result
    }

    /// Flow velocities at the strips' leading edges (jig positions in linear runs): the gust,
    /// and on the tail the wing's downwash of τ earlier.
    fn gust_velocities(
        &self,
        motions: &[NodeMotion],
        time: f64,
    ) -> Result<Vec<Vector3<f64>>, StripError> {
        let aero = &self.system.aero;
        let mut v = match &self.gust {
            Some(g) => aero.gust_at_leading_edges(self.kinematics, motions, g, time)?,
            None => vec![Vector3::zeros(); aero.strips().len()],
        };
        if let (Some(d), Some(angle)) = (aero.downwash(), self.delayed_wing_angle(time)) {
            d.add_velocities(angle, aero.flight(), &mut v);
        }
        Ok(v)
    }

    /// ᾱ_w(t − τ), the wing angle whose wake reaches the tail at `time`.
    fn delayed_wing_angle(&self, time: f64) -> Option<f64> {
        let aero = &self.system.aero;
        let (d, history) = (aero.downwash()?, self.wing_angles.as_ref()?);
        Some(history.at(time - d.delay(aero.flight())))
    }

    /// The wing's downwash ε at the tail at `time` [rad], if the aircraft has the coupling.
    pub fn tail_downwash(&self, time: f64) -> Option<f64> {
        let d = self.system.aero.downwash()?;
        Some(d.gradient * self.delayed_wing_angle(time)?)
    }

    /// Linear runs: the lag states and rates at the end of the step from the lag-target rows of
    /// the strip blocks alone (no loads), for a state accepted without being evaluated.
    fn linear_lags(&self, state: &DynamicState, h: f64) -> Result<LagStep, StripError> {
        let aero = &self.system.aero;
        let targets = self.with_probe(state, |probe| {
            aero.linear_lag_targets(probe, self.symmetric)
        })?;
        let speeds = aero.linear().blocks().iter().map(|b| b.reference_airspeed);
        let (mut lag, mut rate) = self.advance_lags(targets.iter().copied().zip(speeds), h);
        self.mirror_lags(&mut lag, &mut rate);
        Ok((lag, rate, targets))
    }

    /// Linear runs on a mirror-symmetric state: the lag states and rates of every image strip
    /// are those of its partner, which alone was evaluated.
    fn mirror_lags(&self, lag: &mut [f64], rate: &mut [f64]) {
        let Some(m) = self
            .system
            .aero
            .linear()
            .mirror()
            .filter(|_| self.symmetric)
        else {
            return;
        };
        for k in 0..lag.len() / 4 {
            if !m.is_representative(k) {
                let (i, j) = (4 * k, 4 * m.image(k));
                lag.copy_within(j..j + 4, i);
                rate.copy_within(j..j + 4, i);
            }
        }
    }

    /// Nodal strip loads, the lag states at the end of a step of size h, and their rates: one
    /// pass per strip, the loads at the advanced lags (affine in them at fixed kinematics).
    fn evaluate_step(&self, state: &DynamicState, h: f64) -> Result<StripStep, StripError> {
        let aero = &self.system.aero;
        let (mut lag, mut rate) = (self.lag.clone(), vec![0.0; self.lag.len()]);
        let mut advance = |k: usize, target: [f64; 2], airspeed: f64| {
            let (l, r) = self.advance_strip(k, target, airspeed, h);
            lag[4 * k..4 * k + 4].copy_from_slice(&l);
            rate[4 * k..4 * k + 4].copy_from_slice(&r);
            l
        };
        let (nodal, targets) = match self.kinematics {
            Kinematics::Nonlinear => {
                let mut targets = vec![[0.0; 2]; aero.strips().len()];
                let loads = self.with_probe(state, |probe| {
                    aero.evaluate_advancing_lags(probe, &mut |k, strip| {
                        targets[k] = [strip.incidence, strip.gust_angle];
                        advance(k, targets[k], strip.airspeed)
                    })
                })?;
                (loads.nodal, targets)
            }
            Kinematics::Linear => {
                let blocks = aero.linear().blocks();
                self.with_probe(state, |probe| {
                    aero.linear_loads_advancing_lags(probe, self.symmetric, &mut |k, target| {
                        advance(k, target, blocks[k].reference_airspeed)
                    })
                })?
            }
        };
        self.mirror_lags(&mut lag, &mut rate);
        Ok(StripStep {
            nodal,
            lag,
            rate,
            targets,
        })
    }

    /// ∂z/∂α_in of Wagner state w of strip k for a step h (1 in steady state, h → ∞).
    fn kappa(&self, h: f64) -> impl Fn(usize, usize) -> f64 + '_ {
        move |k, w| {
            let lam = self.rate_constant(k, w, self.system.flight.airspeed);
            if h.is_finite() {
                0.5 * h * lam / (1.0 + 0.5 * h * lam)
            } else {
                1.0
            }
        }
    }
}

impl Forcing for AeroForcing<'_> {
    fn loads(
        &mut self,
        _previous: &DynamicState,
        state: &DynamicState,
        c: IterationCoefficients,
    ) -> ExternalLoads {
        self.step = c.step;
        self.symmetric = self.mirrorable && c.mirror_symmetric;
        let mut case = self.system.gravity();
        self.last = None;
        match self.evaluate_step(state, c.step) {
            Ok(step) => {
                case.dead = step
                    .nodal
                    .iter()
                    .enumerate()
                    .filter(|(_, f)| f.iter().any(|x| *x != 0.0))
                    .map(|(node, f)| NodalLoad {
                        node,
                        force: Vector3::new(f[0], f[1], f[2]),
                        moment: Vector3::new(f[3], f[4], f[5]),
                    })
                    .collect();
                self.last = Some((state.time, step));
            }
            Err(e) => {
                self.failure = Some(e);
                case.dead = vec![NodalLoad {
                    node: 0,
                    force: Vector3::repeat(f64::NAN),
                    moment: Vector3::zeros(),
                }];
            }
        }
        let tangent = if c.tangent && c.step > 0.0 {
            // A function of (h, β′, γ′) alone: the jig operator.
            let key = [c.step, c.beta_p, c.gamma_p].map(f64::to_bits);
            let jig = match &self.tangent_cache {
                Some((k, t)) if *k == key => t.clone(),
                _ => {
                    let t = self.system.aero_tangent(c, &self.kappa(c.step));
                    self.tangent_cache = Some((key, t.clone()));
                    t
                }
            };
            match self.kinematics {
                Kinematics::Linear => jig,
                Kinematics::Nonlinear => corotated(jig, state),
            }
        } else {
            Vec::new()
        };
        ExternalLoads {
            case,
            lambda: 1.0,
            tangent,
        }
    }

    /// Linear runs: the strip blocks are affine in the motion (gust sampled at the jig, no
    /// centripetal term), the lag states affine in α_in, and `aero_tangent` their derivative.
    fn affine(&self) -> bool {
        self.kinematics == Kinematics::Linear
    }

    fn accept(&mut self, state: &DynamicState, evaluated: bool) {
        let evaluated = match self.last.take() {
            Some((time, step)) if evaluated && time == state.time => {
                Ok((step.lag, step.rate, step.targets))
            }
            // An exact linear correction accepted unevaluated: its loads are not needed.
            _ if self.kinematics == Kinematics::Linear => self.linear_lags(state, self.step),
            _ => self
                .evaluate_step(state, self.step)
                .map(|step| (step.lag, step.rate, step.targets)),
        };
        match evaluated {
            Ok((lag, rate, targets)) => {
                if let (Some(d), Some(history)) =
                    (self.system.aero.downwash(), self.wing_angles.as_mut())
                {
                    history.record(state.time, d.wing_angle(&targets, &lag));
                }
                self.accepted_incidence = targets
                    .iter()
                    .map(|[a, g]| (a + g).abs())
                    .fold(0.0, f64::max);
                self.lag = lag;
                self.lag_rate = rate;
                // A failure of a rejected first attempt of this step does not count.
                self.failure = None;
            }
            Err(e) => self.failure = Some(e),
        }
    }
}

/// The jig operator's node blocks turned with the nodes, K′_ab = T_a·K_ab·T_bᵀ with
/// T = diag(R, R): the strips of a very flexible wing bent by tens of degrees keep the jig
/// operator's sensitivities about their own (rolled) axes, and their lift turns with them.
/// An approximation of the deformed-state tangent (exact for a rigid rotation of a strip about
/// the free stream), so Newton converges where the jig blocks lead it astray.
fn corotated(blocks: NodeBlocks, state: &DynamicState) -> NodeBlocks {
    let turn = |node: usize| {
        let r = state.configuration.nodes[node].r;
        let mut t = Matrix6::zeros();
        t.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        t.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
        t
    };
    blocks
        .into_iter()
        .map(|(a, b, k)| (a, b, turn(a) * k * turn(b).transpose()))
        .collect()
}
