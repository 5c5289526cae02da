//! The aeroelastic aircraft: structure, unsteady strip aerodynamics (3D-corrected by the vortex
//! lattice), modal damping and a flight condition, with the jig aero tangent and the node motions
//! the forcing of a gust run ([`AeroForcing`]) couples into the time integration (DESIGN §7).

use std::sync::Arc;

use nalgebra::{Matrix3, Matrix6, Vector3};

use crate::aero::strip_block::{
    COL_ACCELERATION, COL_CONTROL, COL_DISPLACEMENT, COL_LAG, COL_VELOCITY, ROW_INCIDENCE,
    ROW_LOADS,
};
use crate::aero::vlm::{VlmError, VlmSolution};
use crate::aero::{
    AeroOptions, AeroStrips, FlightCondition, NodeAcceleration, NodeMotion, PrandtlGlauert,
    StripAero, StripError, TailDownwash, VlmOptions, VortexLattice,
};
use crate::model::ValidatedModel;
use crate::structure::{
    Configuration, DynamicState, IterationCoefficients, Kinematics, LinearStructure, LoadCase,
    ModalAnalysis, ModalDamping, NodeDofs, NonlinearStructure, StructureError, exp_map,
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

/// Structure + aerodynamics + damping of one model at one flight point. The structure and the
/// damping are shared (`Arc`): a re-expansion of the strips ([`AeroelasticModel::linearised_at`])
/// copies only the aerodynamics.
#[derive(Debug, Clone)]
pub struct AeroelasticModel {
    pub structure: Arc<NonlinearStructure>,
    pub aero: StripAero,
    pub damping: Arc<ModalDamping>,
    pub flight: FlightPoint,
    /// Whether strip lift slopes carry the vortex-lattice 3D correction.
    pub vlm_corrected: bool,
    /// The Prandtl–Glauert correction of the strips and the lattice (Mach 0: incompressible).
    pub compressibility: PrandtlGlauert,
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
        Self::build(
            model,
            flight,
            zeta,
            vlm,
            None,
            PrandtlGlauert::INCOMPRESSIBLE,
        )
    }

    /// As [`AeroelasticModel::new`] (or [`AeroelasticModel::with_vlm_cache`]) at the Mach
    /// number of `pg`: the lattice solved with Göthert's stretch, the strips' lift slopes 1/β
    /// without it, and the lag rates scaled by β².
    pub fn compressible(
        model: &ValidatedModel,
        flight: FlightPoint,
        zeta: f64,
        vlm: bool,
        pg: PrandtlGlauert,
        cache: Option<&VlmCache>,
    ) -> Result<Self, AeroelasticError> {
        Self::build(model, flight, zeta, vlm, cache, pg)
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
        Self::build(
            model,
            flight,
            zeta,
            vlm,
            Some(cache),
            PrandtlGlauert::INCOMPRESSIBLE,
        )
    }

    fn build(
        model: &ValidatedModel,
        flight: FlightPoint,
        zeta: f64,
        vlm: bool,
        cache: Option<&VlmCache>,
        pg: PrandtlGlauert,
    ) -> Result<Self, AeroelasticError> {
        let linear = LinearStructure::new(model)?;
        let modes = ModalAnalysis::default().solve(&linear)?;
        let damping = ModalDamping::new(&linear, &modes, zeta);
        let structure = NonlinearStructure::new(linear)?;
        let damping = match structure.symmetric_subspace() {
            Some(q) => damping.with_symmetric_half(q),
            None => damping,
        };
        let mut strips = AeroStrips::from_model(model)?;
        if strips.is_empty() {
            return Err(AeroelasticError::NoLiftingSurface);
        }
        let mut downwash = None;
        if vlm {
            let area = model.model().wing_planform().map_or(1.0, |p| p.area);
            let vlm_error = |e: VlmError| AeroelasticError::Vlm(e.to_string());
            let lattice =
                VortexLattice::from_model(model, &VlmOptions::default()).map_err(vlm_error)?;
            let tail = lattice.tail_point();
            let solution = match cache {
                Some(c) => c.solve(lattice, area, pg),
                None => lattice.solve_compressible(area, pg),
            }
            .map_err(vlm_error)?;
            let factors = strips.vlm_lift_slope_factors(&solution)?;
            strips.set_lift_slope_factors(&factors)?;
            downwash =
                tail.and_then(|p| TailDownwash::new(&strips, solution.downwash_gradient(p), p));
        } else if pg != PrandtlGlauert::INCOMPRESSIBLE {
            let factors = vec![pg.lift_slope_factor(); strips.len()];
            strips.set_lift_slope_factors(&factors)?;
        }
        strips.set_compressibility(&pg);
        let aero = StripAero::new(
            strips,
            FlightCondition {
                density: flight.density,
                airspeed: flight.airspeed,
                attitude: 0.0,
            },
            AeroOptions {
                drag_coefficient: 0.0,
            },
            &[],
        )?
        .with_downwash(downwash);
        Ok(AeroelasticModel {
            structure: Arc::new(structure),
            aero,
            damping: Arc::new(damping),
            flight,
            vlm_corrected: vlm,
            compressibility: pg,
        })
    }

    /// Whether the linear strips' mirror pairs attach to mirror-image nodes of the structure,
    /// end for end, so that a mirror-symmetric state gives each image strip its partner's
    /// mirrored inputs (the strip blocks alone show that the attachment points mirror, not
    /// which of two coincident centre-line nodes carries a strip).
    pub fn strips_mirror_the_structure(&self) -> bool {
        let linear = self.aero.linear();
        let (Some(pairs), Some(map)) = (linear.mirror(), self.structure.mirror_map()) else {
            return false;
        };
        let blocks = linear.blocks();
        blocks.iter().enumerate().all(|(k, b)| {
            let image = &blocks[pairs.image(k)];
            pairs.image(k) == k
                || b.nodes
                    .iter()
                    .zip(&image.nodes)
                    .all(|(&n, &m)| map.mirror[n] == m)
        })
    }

    /// Number of control (trim) variables.
    pub fn control_count(&self) -> usize {
        self.aero.strips().controls().len()
    }

    /// The same aircraft in model axes pitched by `attitude` from the flight path, its linear
    /// strip mode expanded about the jig at that attitude and the `controls` (DESIGN §7: the
    /// linear analysis is the nonlinear one linearised at the reference state — here the
    /// rigidly trimmed jig, so that a rigid aircraft has no nonlinear increment).
    pub fn linearised_at(
        &self,
        attitude: f64,
        controls: &[f64],
    ) -> Result<AeroelasticModel, AeroelasticError> {
        let flight = FlightCondition {
            attitude,
            ..*self.aero.flight()
        };
        let aero = StripAero::new(
            self.aero.strips().clone(),
            flight,
            *self.aero.options(),
            controls,
        )?
        .with_downwash(self.aero.downwash().cloned());
        Ok(AeroelasticModel {
            aero,
            ..self.clone()
        })
    }

    /// Pitch attitude of the model axes from the flight path [rad] (0 unless
    /// [`AeroelasticModel::linearised_at`] set it).
    pub fn attitude(&self) -> f64 {
        self.aero.flight().attitude
    }

    /// The flight-path vertical (up) in model axes.
    pub fn vertical(&self) -> Vector3<f64> {
        let t = self.attitude();
        Vector3::new(-t.sin(), 0.0, t.cos())
    }

    /// Gravity load case at the flight's load factor (along the flight-path vertical).
    pub fn gravity(&self) -> LoadCase {
        self.gravity_at(self.flight.load_factor)
    }

    /// Gravity load case at load factor `n` (along the flight-path vertical).
    pub fn gravity_at(&self, n: f64) -> LoadCase {
        LoadCase {
            gravity: Some(self.vertical() * (-self.flight.gravity * n)),
            ..Default::default()
        }
    }

    /// Motion of every model node (slaves follow their masters rigidly) from a dynamic state.
    pub fn node_motions(
        &self,
        state: &DynamicState,
        kinematics: Kinematics,
    ) -> (Vec<NodeMotion>, Vec<NodeAcceleration>) {
        self.motions(state, kinematics, true)
    }

    /// The inputs of the linear strips of a linear-kinematics state: the node motions at the
    /// jig orientation (`r` = I) and beside them the rotation vectors, which the linear strips
    /// take instead of log R (no exponential map per node).
    pub fn linear_strip_motions(
        &self,
        state: &DynamicState,
    ) -> (Vec<NodeMotion>, Vec<NodeAcceleration>, Vec<Vector3<f64>>) {
        let (motions, accelerations) = self.motions(state, Kinematics::Linear, false);
        (motions, accelerations, self.node_rotation_vectors(state))
    }

    /// [`Self::node_motions`]; with linear kinematics and `orient` false, every `r` is the
    /// identity.
    fn motions(
        &self,
        state: &DynamicState,
        kinematics: Kinematics,
        orient: bool,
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
                Kinematics::Linear if orient => (exp_map(&state.rotations[b]), w, al),
                Kinematics::Linear => (Matrix3::identity(), w, al),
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
                    let master = s.dofs.owners[first / 6];
                    let (m, ma) = block(first / 6, master);
                    let x = state.configuration.nodes[i].x;
                    // Linear kinematics: the jig lever, so the slave's motion stays first
                    // order (the linear link u_s = u_m + θ_m × r₀).
                    let d = match kinematics {
                        Kinematics::Nonlinear => x - m.x,
                        Kinematics::Linear => s.positions[i] - s.positions[master],
                    };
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

    /// The rotation vector since the jig of every model node of a linear-kinematics state (a
    /// slave turns with its master), which the linear strips take as their rotation input.
    pub fn node_rotation_vectors(&self, state: &DynamicState) -> Vec<Vector3<f64>> {
        let s = &self.structure.linear;
        (0..s.positions.len())
            .map(|node| state.node_rotation_vector(s, node))
            .collect()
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
    fn solve(
        &self,
        lattice: VortexLattice,
        area: f64,
        pg: PrandtlGlauert,
    ) -> Result<VlmSolution, VlmError> {
        let find = |list: &[(VortexLattice, f64, VlmSolution)]| {
            list.iter()
                .find(|(l, a, s)| {
                    *l == lattice
                        && a.to_bits() == area.to_bits()
                        && s.mach.to_bits() == pg.mach().to_bits()
                })
                .map(|hit| hit.2.clone())
        };
        if let Some(hit) = find(&self.solved.lock().unwrap_or_else(|e| e.into_inner())) {
            return Ok(hit);
        }
        let solution = lattice.solve_compressible(area, pg)?;
        let mut list = self.solved.lock().unwrap_or_else(|e| e.into_inner());
        if find(&list).is_none() {
            list.push((lattice, area, solution.clone()));
        }
        Ok(solution)
    }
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
