//! Implicit dynamics: generalised-α on the rotation group (Brüls, Cardona & Arnold 2012) with
//! Newton iterations per step; one integrator for both kinematics (DESIGN §1, §4):
//!
//! - `Nonlinear`: co-rotational elements, node rigid bodies with exact inertia under large
//!   rotation (translational velocity in aircraft axes, angular velocity Ω in the node frame;
//!   R_{n+1} = R_n·exp(Θ̃)), loads evaluated on the current configuration;
//! - `Linear`: the same equations linearised at the reference state — constant K and M, small
//!   additive rotations, loads at the reference configuration.

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::configuration::Configuration;
use std::sync::Arc;

use super::damping::{ModalDamping, RestrictedDamping};
use super::damping_carry::{CarriedDamping, DampingImages};
use super::iteration_matrix::{Correction, IterationFactor};
use super::mirror_subspace::SymmetricSubspace;
use super::nonlinear::{FailureReason, NonlinearError, NonlinearStructure, Reached};
use super::rigid_body::NodeBody;
use super::rotation::{exp_map, log_map, orthonormalize, tangent_inverse};
use super::transient::{
    DynamicState, Forcing, IterationCoefficients, Kinematics, StepReport, TransientOptions,
};

/// Nonlinear runs refactorise the iteration matrix at the first iteration of a step once it is
/// this many steps old …
const REFACTOR_STEPS: usize = 4;

/// … and on every iteration after this many of a step, or after the fourth unless the observed
/// contraction reaches the force tolerance by this iteration. Iterations that contract well
/// keep the factor: their rate is set by the damping the sparse matrix leaves out, not by its
/// age, so a new factor there costs without saving iterations.
const SLOW_ITERATIONS: usize = 6;

/// Margin on the predicted norm: the contraction of modified Newton can slow down.
const CONTRACTION_MARGIN: f64 = 0.1;

/// Whether a norm (‖r‖ or ‖δ‖) contracting at its last observed rate ρ = n_{k−1}/n_{k−2}
/// reaches `target` by iterate `SLOW_ITERATIONS` with the margin:
/// n_{k−1}·ρ^(SLOW_ITERATIONS − k + 1) ≤ margin·target.
fn contracting_in_time(norms: [f64; 2], target: f64, it: usize) -> bool {
    let rho = norms[1] / norms[0];
    let left = SLOW_ITERATIONS.saturating_sub(it) as i32 + 1;
    rho < 1.0 && norms[1] * rho.powi(left) <= CONTRACTION_MARGIN * target
}

/// Linear runs with affine forcing accept one exact correction per step without evaluating the
/// corrected state, and evaluate it (the residual check, which also restarts the carried
/// damping images from exact products) on every this many steps. The carried recursion is
/// stable (|λ| = ρ∞ < 1): on the GBJ paper gust the peak RBM moved by 7e-14 relative between
/// checks every 16 and every 64 steps, and a check costs about two plain steps.
const LINEAR_CHECK_STEPS: usize = 64;

/// How the first iterate of a step is guessed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Predictor {
    /// v̇_{n+1} = v̇_n.
    ConstantAcceleration,
    /// Θ = h·v_n.
    ConstantVelocity,
}

/// Residual of the equations of motion with its tangent and convergence scales.
struct DynamicResidual {
    r: Vec<f64>,
    tangent: Option<Vec<f64>>,
    /// Magnitude of the external and inertia forces.
    scale: f64,
    /// Round-off floor of the internal forces.
    floor: f64,
}

/// The damping images at the step's start with C·Θ_pred, and C·δ of the accepted correction.
type CarriedCorrection = ((DampingImages, Vec<f64>), Vec<f64>);

/// Residual and correction norms of the last two Newton iterates (their ratio is the observed
/// contraction) and the tolerances of the last one.
struct NewtonHistory {
    norms: [f64; 2],
    target: f64,
    corrections: [f64; 2],
    correction_target: f64,
}

impl Default for NewtonHistory {
    fn default() -> Self {
        NewtonHistory {
            norms: [f64::NAN; 2],
            target: f64::NAN,
            corrections: [f64::NAN; 2],
            correction_target: f64::NAN,
        }
    }
}

/// The implicit integrator of one structure.
pub struct TransientSolver<'a> {
    structure: &'a NonlinearStructure,
    reference: Configuration,
    /// Round-off floor of K·q with q taken from absolute positions: 64·ε·max|K|·max|x|.
    linear_floor: f64,
    /// Steps since the iteration matrix was last factorised.
    factor_age: std::cell::Cell<usize>,
    /// The current factorisation of the iteration matrix (modified Newton).
    factor: std::cell::RefCell<Option<IterationFactor>>,
    /// Steps taken (the residual-check cadence of exact linear corrections).
    steps_taken: std::cell::Cell<usize>,
    /// Damping forces carried through linear steps.
    carried: std::cell::RefCell<CarriedDamping>,
    damping: Option<&'a ModalDamping>,
    bodies: Vec<NodeBody>,
    /// Linear kinematics: the constant 6×6 mass block of every independent node.
    linear_masses: Vec<Matrix6<f64>>,
    /// The symmetric subspace of a mirror-symmetric structure, with the damping restricted to
    /// it (linear kinematics), while the loads stay symmetric.
    mirror: Option<MirrorSolve<'a>>,
    /// Set once a matrix was not mirror-symmetric or a residual had a part outside the
    /// symmetric subspace: the run continues with full factors.
    mirror_left: std::cell::Cell<bool>,
    options: TransientOptions,
}

/// The symmetric subspace of the Newton corrections and the damping restricted to it.
struct MirrorSolve<'a> {
    subspace: Arc<SymmetricSubspace>,
    damping: Option<&'a RestrictedDamping>,
}

impl<'a> TransientSolver<'a> {
    pub fn new(
        structure: &'a NonlinearStructure,
        damping: Option<&'a ModalDamping>,
        options: TransientOptions,
    ) -> Self {
        let bodies = structure.linear.independent_bodies();
        let linear_masses = bodies.iter().map(reference_block_mass).collect();
        // Linear kinematics put the damping into the factor exactly, so a damped linear run
        // solves in the subspace only with the damping restricted at model set-up.
        let damped_linear = options.kinematics == Kinematics::Linear && damping.is_some();
        let mirror = structure
            .symmetric_subspace()
            .filter(|_| options.mirror_subspace)
            .and_then(|subspace| {
                let restricted = damping.and_then(ModalDamping::symmetric_half);
                (!damped_linear || restricted.is_some()).then(|| MirrorSolve {
                    subspace: subspace.clone(),
                    damping: restricted.filter(|_| damped_linear),
                })
            });
        TransientSolver {
            structure,
            reference: Configuration::reference(&structure.linear),
            linear_floor: linear_floor(structure),
            factor: std::cell::RefCell::new(None),
            factor_age: std::cell::Cell::new(0),
            steps_taken: std::cell::Cell::new(0),
            carried: std::cell::RefCell::new(CarriedDamping::default()),
            damping,
            bodies,
            linear_masses,
            mirror,
            mirror_left: std::cell::Cell::new(false),
            options,
        }
    }

    /// Whether the run so far has solved every correction in the symmetric subspace (it
    /// leaves for good at an asymmetric matrix or residual).
    pub fn solves_in_symmetric_subspace(&self) -> bool {
        !self.mirror_left.get()
            && self
                .factor
                .borrow()
                .as_ref()
                .is_some_and(|f| f.is_mirrored())
    }

    /// The symmetric subspace while the run works in it (a mirror-symmetric structure it has
    /// not left), so that its states are mirror-symmetric.
    fn active_mirror(&self) -> Option<&MirrorSolve<'a>> {
        self.mirror.as_ref().filter(|_| !self.mirror_left.get())
    }

    /// C·v of linear kinematics: in the symmetric subspace while the run solves there.
    fn linear_damping_force(&self, d: &ModalDamping, v: &[f64]) -> Vec<f64> {
        match self.mirror.as_ref() {
            Some(MirrorSolve {
                subspace,
                damping: Some(restricted),
            }) if self.solves_in_symmetric_subspace() => restricted.force(subspace, v),
            _ => d.force(&[], v, false),
        }
    }

    /// The factor of the iteration matrix with these tangent values: in the symmetric subspace
    /// when the structure and the matrix are mirror-symmetric, else full; with linear
    /// kinematics the modal damping enters exactly (Woodbury form).
    fn factorise(&self, values: Vec<f64>, gamma_p: f64) -> Option<IterationFactor> {
        let linear = self.options.kinematics == Kinematics::Linear;
        if let Some(m) = self.active_mirror() {
            let damping = match (linear, self.damping, &m.damping) {
                (true, Some(_), Some(d)) => Some((*d, gamma_p)),
                _ => None,
            };
            if let Some(f) = IterationFactor::mirrored(m.subspace.clone(), &values, damping) {
                return Some(f);
            }
            // Not mirror-symmetric (or singular there): the run continues with full factors.
            self.mirror_left.set(true);
        }
        match (linear, self.damping) {
            (true, Some(d)) => IterationFactor::with_damping(self.structure, values, d, gamma_p),
            _ => IterationFactor::sparse(self.structure, values),
        }
    }

    /// A state at rest in `configuration` with consistent initial accelerations M·v̇ = −r.
    pub fn initial_state(
        &self,
        configuration: Configuration,
        forcing: &mut dyn Forcing,
    ) -> DynamicState {
        let n = self.structure.dof_count();
        let blocks = n / 6;
        let state = DynamicState {
            time: 0.0,
            configuration,
            rotations: vec![Vector3::zeros(); blocks],
            velocity: vec![0.0; n],
            acceleration: vec![0.0; n],
            algorithmic_acceleration: vec![0.0; n],
        };
        self.with_consistent_acceleration(state, forcing)
    }

    /// Advances one step of size `options.step`. The step starts from a constant-acceleration
    /// predictor (close for smooth responses); if Newton fails from there, it is retried from a
    /// constant-velocity predictor, Θ = h·v_n, which is safe for stiff unresolved modes whose
    /// accelerations alternate in sign (a released lumped-mass structure).
    pub fn step(
        &self,
        state: &DynamicState,
        forcing: &mut dyn Forcing,
    ) -> Result<(DynamicState, StepReport), NonlinearError> {
        match self.step_from(state, forcing, Predictor::ConstantAcceleration) {
            Ok(done) => Ok(done),
            Err(_) if self.options.kinematics == Kinematics::Nonlinear => {
                *self.factor.borrow_mut() = None;
                self.step_from(state, forcing, Predictor::ConstantVelocity)
            }
            Err(e) => Err(e),
        }
    }

    /// One step from `predictor`: modified Newton on the generalized-α residual, then the
    /// converged iterate accepted, or on the linear kinematics' unchecked steps the first
    /// correction accepted unevaluated.
    fn step_from(
        &self,
        state: &DynamicState,
        forcing: &mut dyn Forcing,
        predictor: Predictor,
    ) -> Result<(DynamicState, StepReport), NonlinearError> {
        let o = &self.options;
        let (h, sc) = (o.step, o.scheme);
        let beta_p = (1.0 - sc.alpha_m) / (h * h * sc.beta * (1.0 - sc.alpha_f));
        let gamma_p = sc.gamma / (h * sc.beta);
        let fail = |reason| NonlinearError {
            reason,
            reached: Reached::Time(state.time),
        };
        let theta = self.predicted_increments(state, predictor);
        let mut next = state.clone();
        next.time = state.time + h;
        self.place(state, &theta, &mut next);
        let mut theta = theta;
        let exact_correction = self.exact_correction(forcing, predictor);
        // … and then the damping forces are carried: C·Θ_pred and C·v_pred without a product.
        let carry = self.damping.filter(|_| exact_correction).map(|d| {
            let product = |v: &[f64]| self.linear_damping_force(d, v);
            let images = self.carried.borrow_mut().take(&product, state);
            let c_theta = images.predicted_increment(&sc, h);
            let c_velocity = images.advance(&sc, h, &c_theta).velocity;
            (images, c_theta, c_velocity)
        });
        let mut history = NewtonHistory::default();
        for it in 1..=o.max_iterations {
            self.kinematic_update(state, &theta, &mut next);
            let lambdas = self.rotation_jacobians(state, &theta);
            let refactor = self.refactor_now(it, &history);
            let DynamicResidual {
                r,
                tangent,
                scale,
                floor,
            } = {
                let c = IterationCoefficients {
                    step: h,
                    beta_p,
                    gamma_p,
                    tangent: refactor,
                    mirror_symmetric: self.active_mirror().is_some(),
                };
                let loads = forcing.loads(state, &next, c);
                let coefficients = refactor.then_some((beta_p, gamma_p, lambdas.as_slice()));
                let damping_force = carry.as_ref().filter(|_| it == 1).map(|c| c.2.as_slice());
                self.residual(&next, &loads, coefficients, damping_force)
            };
            let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
            if !norm.is_finite() {
                return Err(fail(FailureReason::NotFinite));
            }
            history.norms = [history.norms[1], norm];
            history.target = (o.force_tolerance * scale).max(floor);
            if refactor {
                self.refactorise(tangent, gamma_p)
                    .ok_or_else(|| fail(FailureReason::SingularTangent))?;
            }
            let Some((correction, mirrored)) = self
                .newton_correction(&r, history.target)
                .ok_or_else(|| fail(FailureReason::SingularTangent))?
            else {
                continue;
            };
            let Correction { delta, c_delta, .. } = correction;
            let dn = delta.iter().map(|x| x * x).sum::<f64>().sqrt();
            let tn = theta.iter().map(|x| x * x).sum::<f64>().sqrt();
            history.corrections = [history.corrections[1], dn];
            history.correction_target = o.displacement_tolerance * (1.0 + tn);
            // Converged at this iterate: its residual is small and so is the correction it
            // asks for. The iterate itself is accepted — the state whose residual was checked
            // and whose loads the forcing evaluated last.
            if norm <= (o.force_tolerance * scale).max(floor)
                && dn <= o.displacement_tolerance * (1.0 + tn)
            {
                return Ok(self.accept_converged(next, forcing, it, norm));
            }
            self.correct(state, &delta, &mut next, &mut theta);
            // Θ read back from the positions carries their round-off asymmetry, which nothing
            // in the subspace would correct (the antisymmetric part only follows the recursion).
            if let Some(m) = self.mirror.as_ref().filter(|_| mirrored) {
                m.subspace.project(&mut theta);
            }
            // Θ holds every independent position and rotation change (slaves follow them).
            if !theta.iter().all(|t| t.is_finite()) {
                return Err(fail(FailureReason::NotFinite));
            }
            if exact_correction && it == 1 {
                self.kinematic_update(state, &theta, &mut next);
                let images = carry.map(|(images, c_theta, _)| (images, c_theta));
                return Ok(self.accept_unevaluated(next, forcing, images.zip(c_delta), it));
            }
        }
        Err(fail(FailureReason::MaxIterations))
    }

    /// The predicted increments Θ of the step (constant acceleration or constant velocity).
    fn predicted_increments(&self, state: &DynamicState, predictor: Predictor) -> Vec<f64> {
        let (h, sc) = (self.options.step, self.options.scheme);
        let blocks = self.structure.linear.dofs.owners.len();
        match predictor {
            Predictor::ConstantVelocity => (0..6 * blocks).map(|i| h * state.velocity[i]).collect(),
            Predictor::ConstantAcceleration => (0..6 * blocks)
                .map(|i| {
                    sc.predicted_increment(
                        h,
                        state.velocity[i],
                        state.algorithmic_acceleration[i],
                        state.acceleration[i],
                    )
                })
                .collect(),
        }
    }

    /// Linear kinematics with affine loads: the residual is affine in Θ and the iteration
    /// matrix is its exact Jacobian, so r(Θ₀ + δ) = r(Θ₀) + S·δ = 0 up to round-off and the
    /// first correction is accepted unevaluated, except on checked steps (counts the step).
    fn exact_correction(&self, forcing: &dyn Forcing, predictor: Predictor) -> bool {
        let taken = self.steps_taken.get();
        self.steps_taken.set(taken + 1);
        self.options.kinematics == Kinematics::Linear
            && forcing.affine()
            && predictor == Predictor::ConstantAcceleration
            && !taken.is_multiple_of(LINEAR_CHECK_STEPS)
    }

    /// Modified Newton: the linear kinematics keep one factorisation for the whole run
    /// (constant iteration matrix); the nonlinear one refactorises at the start of a step once
    /// the factor is REFACTOR_STEPS old, and on every iteration once convergence is slow.
    fn refactor_now(&self, it: usize, history: &NewtonHistory) -> bool {
        let h = history;
        let age = self.factor_age.get();
        self.factor.borrow().is_none()
            || (self.options.kinematics == Kinematics::Nonlinear
                && ((it == 1 && age >= REFACTOR_STEPS)
                    || it > SLOW_ITERATIONS
                    || (it > 4
                        && !(contracting_in_time(h.norms, h.target, it)
                            && contracting_in_time(h.corrections, h.correction_target, it)))))
    }

    /// The Newton correction δ = −S⁻¹·r with the factor in use, and whether it is the
    /// symmetric subspace's; `Some(None)` when the residual leaves the subspace beyond
    /// `target` (asymmetric loads): the run then leaves it and refactorises in full.
    fn newton_correction(&self, r: &[f64], target: f64) -> Option<Option<(Correction, bool)>> {
        let guard = self.factor.borrow();
        let lu = guard.as_ref()?;
        let neg: Vec<f64> = r.iter().map(|x| -x).collect();
        let mirrored = lu.is_mirrored();
        let correction = lu.solve_with_damping(&neg)?;
        drop(guard);
        if correction.outside > target {
            self.mirror_left.set(true);
            *self.factor.borrow_mut() = None;
            return Some(None);
        }
        Some(Some((correction, mirrored)))
    }

    /// Factorises a fresh iteration matrix (its age zero); `None` when the tangent is missing
    /// or singular.
    fn refactorise(&self, tangent: Option<Vec<f64>>, gamma_p: f64) -> Option<()> {
        self.factor_age.set(0);
        let lu = self.factorise(tangent?, gamma_p)?;
        *self.factor.borrow_mut() = Some(lu);
        Some(())
    }

    /// Accepts the converged iterate `next`, whose residual was checked.
    fn accept_converged(
        &self,
        next: DynamicState,
        forcing: &mut dyn Forcing,
        iterations: usize,
        norm: f64,
    ) -> (DynamicState, StepReport) {
        forcing.accept(&next, true);
        self.carried.borrow_mut().set(&next, None);
        self.factor_age.set(self.factor_age.get() + 1);
        let report = StepReport {
            iterations,
            residual_norm: Some(norm),
        };
        (next, report)
    }

    /// Accepts the exactly corrected iterate `next` unevaluated, with the damping images
    /// carried to it: C·Θ = C·Θ_pred + C·δ.
    fn accept_unevaluated(
        &self,
        next: DynamicState,
        forcing: &mut dyn Forcing,
        carry: Option<CarriedCorrection>,
        iterations: usize,
    ) -> (DynamicState, StepReport) {
        let (h, sc) = (self.options.step, self.options.scheme);
        forcing.accept(&next, false);
        let images = carry.map(|((images, c_theta), c_delta)| {
            let c_theta: Vec<f64> = c_theta.iter().zip(&c_delta).map(|(a, b)| a + b).collect();
            images.advance(&sc, h, &c_theta)
        });
        self.carried.borrow_mut().set(&next, images);
        self.factor_age.set(self.factor_age.get() + 1);
        let report = StepReport {
            iterations,
            residual_norm: None,
        };
        (next, report)
    }

    /// Configuration at n+1 from the increments Θ: x = x_n + Θ_u, R = R_n·exp(Θ̃_Ω).
    fn place(&self, state: &DynamicState, theta: &[f64], next: &mut DynamicState) {
        let s = &self.structure.linear;
        for (b, &node) in s.dofs.owners.iter().enumerate() {
            let t = &theta[6 * b..6 * b + 6];
            let prev = &state.configuration.nodes[node];
            let n = &mut next.configuration.nodes[node];
            n.x = prev.x + Vector3::new(t[0], t[1], t[2]);
            let th = Vector3::new(t[3], t[4], t[5]);
            match self.options.kinematics {
                Kinematics::Nonlinear => n.r = orthonormalize(&(prev.r * exp_map(&th))),
                Kinematics::Linear => next.rotations[b] = state.rotations[b] + th,
            }
        }
        self.place_slaves(next);
    }

    /// Slaves on their masters: rigidly (nonlinear) or by the linear link (linear kinematics).
    fn place_slaves(&self, next: &mut DynamicState) {
        let s = &self.structure.linear;
        match self.options.kinematics {
            Kinematics::Nonlinear => next.configuration.follow_masters(s),
            Kinematics::Linear => next.configuration.follow_masters_linear(s, &next.rotations),
        }
    }

    /// Applies a Newton correction (spatial spins for nonlinear rotations) and recomputes Θ.
    fn correct(
        &self,
        state: &DynamicState,
        delta: &[f64],
        next: &mut DynamicState,
        theta: &mut [f64],
    ) {
        let s = &self.structure.linear;
        for (b, &node) in s.dofs.owners.iter().enumerate() {
            let d = &delta[6 * b..6 * b + 6];
            let n = &mut next.configuration.nodes[node];
            n.x += Vector3::new(d[0], d[1], d[2]);
            let dw = Vector3::new(d[3], d[4], d[5]);
            let prev = &state.configuration.nodes[node];
            let u = n.x - prev.x;
            let th = match self.options.kinematics {
                Kinematics::Nonlinear => {
                    n.r = orthonormalize(&(exp_map(&dw) * n.r));
                    log_map(&(prev.r.transpose() * n.r))
                }
                Kinematics::Linear => {
                    next.rotations[b] += dw;
                    next.rotations[b] - state.rotations[b]
                }
            };
            theta[6 * b..6 * b + 6].copy_from_slice(&[u.x, u.y, u.z, th.x, th.y, th.z]);
        }
        self.place_slaves(next);
    }

    /// ∂Θ_Ω/∂δw = T_s⁻¹(Θ_Ω)·R_nᵀ per block (identity for linear kinematics).
    fn rotation_jacobians(&self, state: &DynamicState, theta: &[f64]) -> Vec<Matrix3<f64>> {
        let s = &self.structure.linear;
        s.dofs
            .owners
            .iter()
            .enumerate()
            .map(|(b, &node)| match self.options.kinematics {
                Kinematics::Linear => Matrix3::identity(),
                Kinematics::Nonlinear => {
                    let th = Vector3::new(theta[6 * b + 3], theta[6 * b + 4], theta[6 * b + 5]);
                    tangent_inverse(&th) * state.configuration.nodes[node].r.transpose()
                }
            })
            .collect()
    }

    /// Newmark/α relations: accelerations and velocities at n+1 from Θ.
    fn kinematic_update(&self, state: &DynamicState, theta: &[f64], next: &mut DynamicState) {
        self.options.scheme.advance_all(
            self.options.step,
            theta,
            [
                &state.velocity,
                &state.algorithmic_acceleration,
                &state.acceleration,
            ],
            [
                &mut next.velocity,
                &mut next.algorithmic_acceleration,
                &mut next.acceleration,
            ],
        );
    }

    /// Rotation of a block's node (identity for linear kinematics).
    fn node_rotation(&self, b: usize, state: &DynamicState) -> Matrix3<f64> {
        match self.options.kinematics {
            Kinematics::Nonlinear => {
                state.configuration.nodes[self.structure.linear.dofs.owners[b]].r
            }
            Kinematics::Linear => Matrix3::identity(),
        }
    }
}

/// The mass block of a node body at the reference orientation, relating the inertia forces to
/// [ü; Ω̇]: [m·I, −[s]×; [s]×, J] with s the first moment and J the inertia about the node.
fn reference_block_mass(body: &NodeBody) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    let s0 = body.first_moment.cross_matrix();
    m.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * body.mass));
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s0));
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&s0);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&body.inertia);
    m
}

#[path = "dynamics_energy.rs"]
mod energy;
use energy::linear_floor;

#[path = "dynamics_residual.rs"]
mod residual;

#[cfg(test)]
#[path = "dynamics_tests.rs"]
mod tests;
