//! The aeroelastic aircraft: structure, unsteady strip aerodynamics (3D-corrected by the vortex
//! lattice), modal damping and a flight condition, with the coupling of the strip loads and lag
//! states into the structural time integration (DESIGN §7).
//!
//! Lag states advance by the trapezoidal rule, condensed per step: with ż = λ(α − z),
//! z_{n+1} = (z_n + ½h·ż_n + ½h·λ·α_{n+1}) / (1 + ½h·λ), so they are no extra Newton unknowns.

use nalgebra::{Matrix6, Vector3};

use crate::aero::linear::{
    COL_ACCELERATION, COL_CONTROL, COL_DISPLACEMENT, COL_LAG, COL_VELOCITY, ROW_INCIDENCE,
    ROW_LOADS,
};
use crate::aero::vlm::{VlmError, VlmSolution};
use crate::aero::{
    AeroOptions, AeroState, AeroStrips, FlightCondition, GustEncounter, KUSSNER,
    Kinematics as AeroKinematics, NodeAcceleration, NodeMotion, StripAero, StripError, VlmOptions,
    VortexLattice, WAGNER,
};
use crate::model::ValidatedModel;
use crate::structure::{
    Configuration, DynamicState, ExternalLoads, Forcing, IterationCoefficients, Kinematics,
    LinearStructure, LoadCase, ModalAnalysis, ModalDamping, NodalLoad, NodeDofs,
    NonlinearStructure, StructureError, exp_map,
};

/// Standard gravity [m/s²].
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// The flight condition of an analysis.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FlightPoint {
    /// Air density [kg/m³].
    pub density: f64,
    /// True airspeed [m/s].
    pub airspeed: f64,
    /// Load factor n of the trim (1 for level flight).
    #[serde(default = "one")]
    pub load_factor: f64,
    /// Gravitational acceleration [m/s²].
    #[serde(default = "standard_gravity")]
    pub gravity: f64,
}

fn one() -> f64 {
    1.0
}
fn standard_gravity() -> f64 {
    STANDARD_GRAVITY
}

/// Why an aeroelastic model could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AeroelasticError {
    #[error(transparent)]
    Structure(#[from] StructureError),
    #[error(transparent)]
    Strips(#[from] StripError),
    #[error("vortex lattice: {0}")]
    Vlm(String),
    #[error("the model has no lifting surface")]
    NoLiftingSurface,
}

/// Structure + aerodynamics + damping of one model at one flight point.
pub struct AeroelasticModel {
    pub structure: NonlinearStructure,
    pub aero: StripAero,
    pub damping: ModalDamping,
    pub flight: FlightPoint,
    /// Whether strip lift slopes carry the vortex-lattice 3D correction.
    pub vlm_corrected: bool,
}

impl AeroelasticModel {
    /// Builds the structure, strips (with the 3D lift-slope correction when `vlm` is set) and
    /// modal damping `zeta` on the reference elastic modes.
    pub fn new(
        model: &ValidatedModel,
        flight: FlightPoint,
        zeta: f64,
        vlm: bool,
    ) -> Result<Self, AeroelasticError> {
        Self::build(model, flight, zeta, vlm, None)
    }

    /// As [`AeroelasticModel::new`], taking the vortex-lattice solution from `cache` when the
    /// same lattice was solved before (a study's design points that move no lifting surface).
    pub fn with_vlm_cache(
        model: &ValidatedModel,
        flight: FlightPoint,
        zeta: f64,
        vlm: bool,
        cache: &VlmCache,
    ) -> Result<Self, AeroelasticError> {
        Self::build(model, flight, zeta, vlm, Some(cache))
    }

    fn build(
        model: &ValidatedModel,
        flight: FlightPoint,
        zeta: f64,
        vlm: bool,
        cache: Option<&VlmCache>,
    ) -> Result<Self, AeroelasticError> {
        let linear = LinearStructure::new(model)?;
        let modes = ModalAnalysis::default().solve(&linear)?;
        let damping = ModalDamping::new(&linear, &modes, zeta);
        let structure = NonlinearStructure::new(linear)?;
        let mut strips = AeroStrips::from_model(model)?;
        if strips.is_empty() {
            return Err(AeroelasticError::NoLiftingSurface);
        }
        if vlm {
            let area = model.model().wing_planform().map_or(1.0, |p| p.area);
            let solution = VortexLattice::from_model(model, &VlmOptions::default())
                .and_then(|l| match cache {
                    Some(c) => c.solve(l, area),
                    None => l.solve(area),
                })
                .map_err(|e| AeroelasticError::Vlm(e.to_string()))?;
            let factors = strips.vlm_lift_slope_factors(&solution)?;
            strips.set_lift_slope_factors(&factors)?;
        }
        let aero = StripAero::new(
            strips,
            FlightCondition {
                density: flight.density,
                airspeed: flight.airspeed,
            },
            AeroOptions {
                drag_coefficient: 0.0,
            },
            &[],
        )?;
        Ok(AeroelasticModel {
            structure,
            aero,
            damping,
            flight,
            vlm_corrected: vlm,
        })
    }

    /// Number of control (trim) variables.
    pub fn control_count(&self) -> usize {
        self.aero.strips().controls().len()
    }

    /// Gravity load case at the flight's load factor.
    pub fn gravity(&self) -> LoadCase {
        LoadCase {
            gravity: Some(Vector3::new(
                0.0,
                0.0,
                -self.flight.gravity * self.flight.load_factor,
            )),
            ..Default::default()
        }
    }

    /// Motion of every model node (slaves follow their masters rigidly) from a dynamic state.
    pub fn node_motions(
        &self,
        state: &DynamicState,
        kinematics: Kinematics,
    ) -> (Vec<NodeMotion>, Vec<NodeAcceleration>) {
        let s = &self.structure.linear;
        let at_rest = |x| {
            (
                NodeMotion::at_rest(x),
                NodeAcceleration {
                    linear: Vector3::zeros(),
                    angular: Vector3::zeros(),
                },
            )
        };
        // Motion of the independent node of block b.
        let block = |b: usize, node: usize| {
            let v = &state.velocity[6 * b..6 * b + 6];
            let a = &state.acceleration[6 * b..6 * b + 6];
            let (w, al) = (
                Vector3::new(v[3], v[4], v[5]),
                Vector3::new(a[3], a[4], a[5]),
            );
            let (r, omega, alpha) = match kinematics {
                Kinematics::Nonlinear => {
                    let r = state.configuration.nodes[node].r;
                    (r, r * w, r * al)
                }
                Kinematics::Linear => (exp_map(&state.rotations[b]), w, al),
            };
            let x = state.configuration.nodes[node].x;
            (
                NodeMotion {
                    x,
                    r,
                    v: Vector3::new(v[0], v[1], v[2]),
                    omega,
                },
                NodeAcceleration {
                    linear: Vector3::new(a[0], a[1], a[2]),
                    angular: alpha,
                },
            )
        };
        (0..s.positions.len())
            .map(|i| match &s.dofs.nodes[i] {
                NodeDofs::Fixed => at_rest(state.configuration.nodes[i].x),
                NodeDofs::Independent(first) => block(first / 6, i),
                NodeDofs::Slave { first, .. } => {
                    let (m, ma) = block(first / 6, s.dofs.owners[first / 6]);
                    let x = state.configuration.nodes[i].x;
                    let d = x - m.x;
                    let w = m.omega;
                    (
                        NodeMotion {
                            x,
                            r: m.r,
                            v: m.v + w.cross(&d),
                            omega: w,
                        },
                        NodeAcceleration {
                            // Linear kinematics: first order, without the centripetal term.
                            linear: match kinematics {
                                Kinematics::Nonlinear => {
                                    ma.linear + ma.angular.cross(&d) + w.cross(&w.cross(&d))
                                }
                                Kinematics::Linear => ma.linear + ma.angular.cross(&d),
                            },
                            angular: ma.angular,
                        },
                    )
                }
            })
            .unzip()
    }

    /// −∂f_aero/∂(δu, δw) as node-pair blocks, from the exact linear operator at the jig, with
    /// the lag states condensed by `kappa` (per strip and Wagner state: ∂z/∂α_in) and the
    /// velocity/acceleration columns scaled by γ′ and β′.
    pub fn aero_tangent(
        &self,
        c: IterationCoefficients,
        kappa: &dyn Fn(usize, usize) -> f64,
    ) -> Vec<(usize, usize, Matrix6<f64>)> {
        let mut out = Vec::new();
        for (k, block) in self.aero.linear().blocks().iter().enumerate() {
            let m = &block.matrix;
            for a in 0..2 {
                for b in 0..2 {
                    let mut kab = Matrix6::zeros();
                    for i in 0..6 {
                        let row = ROW_LOADS + 6 * a + i;
                        for j in 0..6 {
                            let col = 6 * b + j;
                            let mut v = m[(row, COL_DISPLACEMENT + col)]
                                + c.gamma_p * m[(row, COL_VELOCITY + col)]
                                + c.beta_p * m[(row, COL_ACCELERATION + col)];
                            for w in 0..2 {
                                let dalpha = m[(ROW_INCIDENCE, COL_DISPLACEMENT + col)]
                                    + c.gamma_p * m[(ROW_INCIDENCE, COL_VELOCITY + col)];
                                v += m[(row, COL_LAG + w)] * kappa(k, w) * dalpha;
                            }
                            kab[(i, j)] = -v;
                        }
                    }
                    out.push((block.nodes[a], block.nodes[b], kab));
                }
            }
        }
        out
    }

    /// −∂f_aero/∂u_c for control `control` with steady lags, as nodal 6-vectors per model node.
    pub fn control_derivative(&self, control: usize) -> Vec<(usize, nalgebra::Vector6<f64>)> {
        let mut out = Vec::new();
        for block in self.aero.linear().blocks() {
            if block.control != Some(control) {
                continue;
            }
            let m = &block.matrix;
            for a in 0..2 {
                let mut f = nalgebra::Vector6::zeros();
                for i in 0..6 {
                    let row = ROW_LOADS + 6 * a + i;
                    let mut v = m[(row, COL_CONTROL)];
                    for w in 0..2 {
                        v += m[(row, COL_LAG + w)] * m[(ROW_INCIDENCE, COL_CONTROL)];
                    }
                    f[i] = -v;
                }
                out.push((block.nodes[a], f));
            }
        }
        out
    }
}

/// Solved vortex lattices keyed by the lattice itself and the reference area (the solution is a
/// function of those two alone), shared between threads.
#[derive(Debug, Default)]
pub struct VlmCache {
    solved: std::sync::Mutex<Vec<(VortexLattice, f64, VlmSolution)>>,
}

impl VlmCache {
    fn solve(&self, lattice: VortexLattice, area: f64) -> Result<VlmSolution, VlmError> {
        let find = |list: &[(VortexLattice, f64, VlmSolution)]| {
            list.iter()
                .find(|(l, a, _)| *l == lattice && a.to_bits() == area.to_bits())
                .map(|hit| hit.2.clone())
        };
        if let Some(hit) = find(&self.solved.lock().unwrap_or_else(|e| e.into_inner())) {
            return Ok(hit);
        }
        let solution = lattice.solve(area)?;
        let mut list = self.solved.lock().unwrap_or_else(|e| e.into_inner());
        if find(&list).is_none() {
            list.push((lattice, area, solution.clone()));
        }
        Ok(solution)
    }
}

/// Strip loads and lag states at the end of a step.
#[derive(Clone)]
struct StripStep {
    nodal: Vec<nalgebra::Vector6<f64>>,
    lag: Vec<f64>,
    rate: Vec<f64>,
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
    /// The state of the last evaluation and its lag states: a step is accepted at the iterate
    /// evaluated last, so `accept` need not evaluate the strips again.
    last: Option<(DynamicState, StripStep)>,
}

impl<'a> AeroForcing<'a> {
    pub fn new(
        system: &'a AeroelasticModel,
        kinematics: Kinematics,
        gust: Option<GustEncounter>,
        controls: Vec<f64>,
        lag: Vec<f64>,
    ) -> Self {
        let n = lag.len();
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
        }
    }

    fn mode(&self) -> AeroKinematics {
        match self.kinematics {
            Kinematics::Linear => AeroKinematics::Linear,
            Kinematics::Nonlinear => AeroKinematics::Nonlinear,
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

    /// The lag states at the end of a step of size h and their rates, from each strip's
    /// targets [α_in, α_g] and airspeed at the end of the step (trapezoidal rule).
    fn advance_lags(
        &self,
        targets: impl Iterator<Item = ([f64; 2], f64)>,
        h: f64,
    ) -> (Vec<f64>, Vec<f64>) {
        let mut lag = self.lag.clone();
        let mut rate = vec![0.0; lag.len()];
        for (k, ([incidence, gust_angle], airspeed)) in targets.enumerate() {
            for w in 0..4 {
                let target = if w < 2 { incidence } else { gust_angle };
                let lam = self.rate_constant(k, w, airspeed);
                let i = 4 * k + w;
                lag[i] = (self.lag[i] + 0.5 * h * self.lag_rate[i] + 0.5 * h * lam * target)
                    / (1.0 + 0.5 * h * lam);
                rate[i] = lam * (target - lag[i]);
            }
        }
        (lag, rate)
    }

    /// Gust velocities at the strips' leading edges (jig positions in linear runs).
    fn gust_velocities(
        &self,
        motions: &[NodeMotion],
        time: f64,
    ) -> Result<Vec<Vector3<f64>>, StripError> {
        let aero = &self.system.aero;
        match &self.gust {
            Some(g) => aero.gust_at_leading_edges(self.mode(), motions, g, time),
            None => Ok(vec![Vector3::zeros(); aero.strips().len()]),
        }
    }

    /// Linear runs: the lag states and rates at the end of the step from the lag-target rows of
    /// the strip blocks alone (no loads), for a state accepted without being evaluated.
    fn linear_lags(
        &self,
        state: &DynamicState,
        h: f64,
    ) -> Result<(Vec<f64>, Vec<f64>), StripError> {
        let aero = &self.system.aero;
        let (motions, accelerations) = self.system.node_motions(state, self.kinematics);
        let gust = self.gust_velocities(&motions, state.time)?;
        let probe = AeroState {
            nodes: &motions,
            accelerations: Some(&accelerations),
            lag: &self.lag,
            gust: &gust,
            controls: &self.controls,
        };
        let targets = aero.linear_lag_targets(&probe)?;
        let speeds = aero.linear().blocks().iter().map(|b| b.reference_airspeed);
        Ok(self.advance_lags(targets.into_iter().zip(speeds), h))
    }

    /// Nodal strip loads, the lag states at the end of a step of size h, and their rates.
    fn evaluate_step(&self, state: &DynamicState, h: f64) -> Result<StripStep, StripError> {
        let aero = &self.system.aero;
        let (motions, accelerations) = self.system.node_motions(state, self.kinematics);
        let gust = self.gust_velocities(&motions, state.time)?;
        let probe = AeroState {
            nodes: &motions,
            accelerations: Some(&accelerations),
            lag: &self.lag,
            gust: &gust,
            controls: &self.controls,
        };
        let inputs = aero.evaluate(self.mode(), &probe)?;
        let targets = inputs
            .strips
            .iter()
            .map(|s| ([s.incidence, s.gust_angle], s.airspeed));
        let (lag, rate) = self.advance_lags(targets, h);
        let nodal = match self.kinematics {
            // The linear loads are affine in the lag states: add their columns times the change.
            Kinematics::Linear => {
                let mut nodal = inputs.nodal;
                for (k, block) in aero.linear().blocks().iter().enumerate() {
                    let m = &block.matrix;
                    for (j, &node) in block.nodes.iter().enumerate() {
                        for (i, f) in nodal[node].iter_mut().enumerate() {
                            let row = ROW_LOADS + 6 * j + i;
                            *f += (0..4)
                                .map(|w| {
                                    m[(row, COL_LAG + w)] * (lag[4 * k + w] - self.lag[4 * k + w])
                                })
                                .sum::<f64>();
                        }
                    }
                }
                nodal
            }
            Kinematics::Nonlinear => {
                aero.evaluate(self.mode(), &AeroState { lag: &lag, ..probe })?
                    .nodal
            }
        };
        Ok(StripStep { nodal, lag, rate })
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
        let mut case = self.system.gravity();
        let evaluated = self.evaluate_step(state, c.step);
        self.last = evaluated
            .as_ref()
            .ok()
            .map(|step| (state.clone(), step.clone()));
        match evaluated {
            Ok(StripStep { nodal, .. }) => {
                case.dead = nodal
                    .iter()
                    .enumerate()
                    .filter(|(_, f)| f.iter().any(|x| *x != 0.0))
                    .map(|(node, f)| NodalLoad {
                        node,
                        force: Vector3::new(f[0], f[1], f[2]),
                        moment: Vector3::new(f[3], f[4], f[5]),
                    })
                    .collect();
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
            self.system.aero_tangent(c, &self.kappa(c.step))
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

    fn accept(&mut self, state: &DynamicState) {
        let evaluated = match self.last.take() {
            Some((last, step)) if same_state(&last, state) => Ok((step.lag, step.rate)),
            // An exact linear correction accepted unevaluated: its loads are not needed.
            _ if self.kinematics == Kinematics::Linear => self.linear_lags(state, self.step),
            _ => self
                .evaluate_step(state, self.step)
                .map(|step| (step.lag, step.rate)),
        };
        match evaluated {
            Ok((lag, rate)) => {
                self.lag = lag;
                self.lag_rate = rate;
                // A failure of a rejected first attempt of this step does not count.
                self.failure = None;
            }
            Err(e) => self.failure = Some(e),
        }
    }
}

/// Whether two states are the same instant and motion (exact comparison).
fn same_state(a: &DynamicState, b: &DynamicState) -> bool {
    a.time == b.time
        && a.velocity == b.velocity
        && a.acceleration == b.acceleration
        && a.rotations == b.rotations
        && a.configuration == b.configuration
}

/// A dynamic state at rest in a configuration (rotations additive for linear kinematics).
pub fn state_at_rest(
    s: &NonlinearStructure,
    configuration: Configuration,
    rotations: Vec<Vector3<f64>>,
) -> DynamicState {
    let n = s.dof_count();
    DynamicState {
        time: 0.0,
        configuration,
        rotations,
        velocity: vec![0.0; n],
        acceleration: vec![0.0; n],
        algorithmic_acceleration: vec![0.0; n],
    }
}
