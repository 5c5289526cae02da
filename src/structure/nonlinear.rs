//! Geometrically nonlinear statics: co-rotational internal forces, dead and follower loads and
//! gravity, Newton–Raphson with adaptive load stepping (DESIGN §4).
//!
//! The tangent is assembled into a fixed block pattern and factorised by sparse LU whose
//! symbolic analysis is computed once and reused by every iteration.

use std::sync::Arc;

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use nalgebra::{Matrix6, SMatrix, Vector3, Vector6};

use super::StructureError;
use super::assembly::LinearStructure;
use super::beam::Matrix12;
use super::configuration::Configuration;
use super::constraints::link_matrix;
use super::corotational::CoRotationalBeam;
use super::mirror_subspace::SymmetricSubspace;
use super::sparse_pattern::BlockPattern;
use super::statics::NodalLoad;
use super::symmetry::MirrorMap;

/// Loads of a static (or dynamic) load case, scaled together by the load factor λ.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoadCase {
    /// Fixed in direction (aircraft axes).
    pub dead: Vec<NodalLoad>,
    /// Given in the node's reference axes; they turn with the node (R·f₀, R·m₀).
    pub follower: Vec<NodalLoad>,
    /// Gravitational acceleration acting on every node body [m/s²].
    pub gravity: Option<Vector3<f64>>,
}

/// Newton–Raphson and load-stepping settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    pub max_iterations: usize,
    /// Converged when ‖residual‖ ≤ this × ‖λ·f_ext‖ …
    pub force_tolerance: f64,
    /// … and ‖Δq‖ ≤ this × (1 + ‖q‖).
    pub displacement_tolerance: f64,
    /// First load-factor increment.
    pub initial_step: f64,
    /// Smallest increment before giving up.
    pub min_step: f64,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            max_iterations: 30,
            force_tolerance: 1e-9,
            displacement_tolerance: 1e-9,
            initial_step: 0.1,
            min_step: 1e-4,
        }
    }
}

/// Why a nonlinear solution stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureReason {
    /// No convergence within the iteration limit even at the smallest load step.
    MaxIterations,
    /// The tangent could not be factorised (a mechanism, or a free model without support).
    SingularTangent,
    /// A non-finite number appeared in the residual or the update.
    NotFinite,
}

/// How far a failed nonlinear solution got: the last converged load factor λ of a static
/// solution, the last converged instant of a dynamic one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reached {
    LoadFactor(f64),
    /// Time [s].
    Time(f64),
}

impl std::fmt::Display for Reached {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Reached::LoadFactor(lambda) => write!(f, "after reaching load factor {lambda}"),
            Reached::Time(t) => write!(f, "after its last converged instant t = {t} s"),
        }
    }
}

/// A failed nonlinear solution: the reason and how far it got.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("nonlinear solution failed ({reason:?}) {reached}")]
pub struct NonlinearError {
    pub reason: FailureReason,
    pub reached: Reached,
}

/// A converged static equilibrium.
#[derive(Debug, Clone)]
pub struct StaticEquilibrium {
    pub configuration: Configuration,
    pub load_factor: f64,
    pub increments: usize,
    pub iterations: usize,
    pub residual_norm: f64,
}

/// The co-rotational model of a linear structure, with its fixed tangent pattern.
#[derive(Debug, Clone)]
pub struct NonlinearStructure {
    pub linear: LinearStructure,
    pub elements: Vec<CoRotationalBeam>,
    pattern: BlockPattern,
    symbolic_lu: SymbolicLu<usize>,
    /// The symmetric half of the DOF space, for a mirror-symmetric structure.
    mirror: Option<Arc<SymmetricSubspace>>,
    /// The node mirror map, for a structure whose nodes all have mirror images.
    mirror_map: Option<MirrorMap>,
}

/// Residual (internal − external) and, when asked, tangent values in the block pattern.
pub struct Linearisation {
    pub residual: Vec<f64>,
    pub tangent: Option<Vec<f64>>,
    /// Norm of the external load vector at this load factor.
    pub load_norm: f64,
    /// Round-off floor of the residual: 64·ε·max over elements of ‖K_e‖·|x|·max(1, |r|), with
    /// r the rigid-link lever of an element end to its master (the force round-off of the end
    /// becomes a moment round-off r × δf at the master).
    pub roundoff_floor: f64,
}

impl NonlinearStructure {
    /// Builds the co-rotational elements and the sparsity pattern.
    pub fn new(linear: LinearStructure) -> Result<Self, StructureError> {
        let elements = linear
            .frames
            .iter()
            .zip(&linear.local_stiffness)
            .map(|(f, k)| CoRotationalBeam::new(f, k))
            .collect();
        let mut blocks = Vec::new();
        for nodes in &linear.element_nodes {
            let maps: Vec<usize> = nodes
                .iter()
                .filter_map(|&n| linear.dofs.node_map(n).map(|m| m.0))
                .collect();
            for &a in &maps {
                for &b in &maps {
                    blocks.push((a, b));
                }
            }
        }
        blocks.extend((0..linear.dofs.owners.len()).map(|b| (6 * b, 6 * b)));
        let pattern = BlockPattern::new(linear.dof_count(), blocks)?;
        let symbolic_lu = SymbolicLu::try_new(pattern.symbolic().as_ref())
            .map_err(|e| StructureError::Assembly(format!("{e:?}")))?;
        let mirror_map = MirrorMap::of(&linear);
        let mirror = mirror_map
            .as_ref()
            .and_then(|m| SymmetricSubspace::new(&linear, m, pattern.symbolic()))
            .map(Arc::new);
        Ok(NonlinearStructure {
            linear,
            elements,
            pattern,
            symbolic_lu,
            mirror,
            mirror_map,
        })
    }

    /// Each node's mirror-image node about the x–z plane, if every node has one.
    pub fn mirror_map(&self) -> Option<&MirrorMap> {
        self.mirror_map.as_ref()
    }

    /// The symmetric half of the DOF space of a mirror-symmetric structure.
    pub fn symmetric_subspace(&self) -> Option<&Arc<SymmetricSubspace>> {
        self.mirror.as_ref()
    }

    /// Number of reduced DOFs.
    pub fn dof_count(&self) -> usize {
        self.linear.dof_count()
    }

    /// The linear stiffness K in the block pattern (the tangent of the linear kinematics).
    pub fn stiffness_values(&self) -> Vec<f64> {
        let k = &self.linear.stiffness;
        let col_ptr = k.symbolic().col_ptr();
        let row_idx = k.symbolic().row_idx();
        let val = k.val();
        let mut blocks = std::collections::BTreeMap::<(usize, usize), Matrix6<f64>>::new();
        for c in 0..k.ncols() {
            for p in col_ptr[c]..col_ptr[c + 1] {
                let r = row_idx[p];
                blocks
                    .entry((6 * (r / 6), 6 * (c / 6)))
                    .or_insert_with(Matrix6::zeros)[(r % 6, c % 6)] += val[p];
            }
        }
        let mut values = self.pattern.zeros();
        for ((r, c), m) in blocks {
            self.pattern.add(&mut values, r, c, &m);
        }
        values
    }

    /// The fixed sparsity pattern of tangents.
    pub fn pattern(&self) -> &BlockPattern {
        &self.pattern
    }

    /// Residual r = f_int(x) − λ·f_ext(x) and, when `with_tangent`, its tangent (for callers
    /// that decide per iteration: [`Self::residual`] or [`Self::residual_and_tangent`]).
    pub fn linearise(
        &self,
        config: &Configuration,
        loads: &LoadCase,
        lambda: f64,
        with_tangent: bool,
    ) -> Linearisation {
        if with_tangent {
            self.residual_and_tangent(config, loads, lambda)
        } else {
            self.residual(config, loads, lambda)
        }
    }

    /// Residual r = f_int(x) − λ·f_ext(x) alone (modified Newton iterations).
    pub fn residual(&self, config: &Configuration, loads: &LoadCase, lambda: f64) -> Linearisation {
        let (mut node_res, load_sq) = self.external_node_loads(config, loads, lambda, None);
        let floor = self.add_internal_forces(config, &mut node_res, None);
        Linearisation {
            residual: self.to_dofs(config, &node_res, &[], None),
            tangent: None,
            load_norm: load_sq.sqrt(),
            roundoff_floor: 64.0 * f64::EPSILON * floor,
        }
    }

    /// Residual r = f_int(x) − λ·f_ext(x) and its tangent ∂r/∂q (spins for rotations).
    pub fn residual_and_tangent(
        &self,
        config: &Configuration,
        loads: &LoadCase,
        lambda: f64,
    ) -> Linearisation {
        let mut node_k = vec![None; config.nodes.len()];
        let mut tangent = self.pattern.zeros();
        let (mut node_res, load_sq) =
            self.external_node_loads(config, loads, lambda, Some(&mut node_k));
        let floor = self.add_internal_forces(config, &mut node_res, Some(&mut tangent));
        let residual = self.to_dofs(config, &node_res, &node_k, Some(&mut tangent));
        Linearisation {
            residual,
            tangent: Some(tangent),
            load_norm: load_sq.sqrt(),
            roundoff_floor: 64.0 * f64::EPSILON * floor,
        }
    }

    /// The external part alone, −λ·f_ext(x) (no tangent).
    pub fn external_loads(
        &self,
        config: &Configuration,
        loads: &LoadCase,
        lambda: f64,
    ) -> Linearisation {
        let (node_res, load_sq) = self.external_node_loads(config, loads, lambda, None);
        Linearisation {
            residual: self.to_dofs(config, &node_res, &[], None),
            tangent: None,
            load_norm: load_sq.sqrt(),
            roundoff_floor: 0.0,
        }
    }

    /// −λ·f_ext per node (dead, follower and gravity loads) with ‖λ·f_ext‖², and each node's
    /// load stiffness into `node_k` when given.
    fn external_node_loads(
        &self,
        config: &Configuration,
        loads: &LoadCase,
        lambda: f64,
        mut node_k: Option<&mut [Option<Matrix6<f64>>]>,
    ) -> (Vec<Vector6<f64>>, f64) {
        let mut node_res = vec![Vector6::<f64>::zeros(); config.nodes.len()];
        let mut load_sq = 0.0;
        for l in &loads.dead {
            let f = Vector6::new(
                l.force.x, l.force.y, l.force.z, l.moment.x, l.moment.y, l.moment.z,
            ) * lambda;
            load_sq += f.norm_squared();
            node_res[l.node] -= f;
        }
        for l in &loads.follower {
            let r = config.nodes[l.node].r;
            let (f, m) = (r * l.force * lambda, r * l.moment * lambda);
            load_sq += f.norm_squared() + m.norm_squared();
            node_res[l.node] -= Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z);
            if let Some(node_k) = node_k.as_deref_mut() {
                // −∂(R·v)/∂w = (R·v)~ for the force and the moment rows.
                let mut k = Matrix6::zeros();
                k.fixed_view_mut::<3, 3>(0, 3).copy_from(&f.cross_matrix());
                k.fixed_view_mut::<3, 3>(3, 3).copy_from(&m.cross_matrix());
                add_node_k(node_k, l.node, k);
            }
        }
        if let Some(g) = loads.gravity {
            let g = g * lambda;
            for (n, body) in self.linear.bodies.iter().enumerate() {
                if body.mass == 0.0 {
                    continue;
                }
                let rs = config.nodes[n].r * body.first_moment;
                let f = g * body.mass;
                let m = rs.cross(&g);
                load_sq += f.norm_squared() + m.norm_squared();
                node_res[n] -= Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z);
                if let Some(node_k) = node_k.as_deref_mut() {
                    // δ((R s) × g) = g̃ (R s)~ δw, subtracted.
                    let mut k = Matrix6::zeros();
                    k.fixed_view_mut::<3, 3>(3, 3)
                        .copy_from(&(-g.cross_matrix() * rs.cross_matrix()));
                    add_node_k(node_k, n, k);
                }
            }
        }
        (node_res, load_sq)
    }

    /// Adds the elements' internal forces to the node residuals and, when given, their
    /// tangents to `tangent`; returns max ‖K_e‖·|x|·max(1, |r|) (see [`Linearisation`]).
    fn add_internal_forces(
        &self,
        config: &Configuration,
        node_res: &mut [Vector6<f64>],
        mut tangent: Option<&mut Vec<f64>>,
    ) -> f64 {
        let s = &self.linear;
        let mut floor: f64 = 0.0;
        for (e, nodes) in s.element_nodes.iter().enumerate() {
            let element = &self.elements[e];
            let (n1, n2) = (&config.nodes[nodes[0]], &config.nodes[nodes[1]]);
            let res = match tangent {
                Some(_) => element.response(n1, n2),
                None => element.internal_force(n1, n2),
            };
            let reach = n1.x.amax().max(n2.x.amax()).max(1.0);
            // An end on a rigid link passes its force round-off to the master as a moment.
            let lever = nodes
                .iter()
                .filter_map(|&n| config.link_offset(s, n).and_then(|(_, r)| r))
                .fold(1.0_f64, |m, r| m.max(r.amax()));
            floor = floor.max(element.stiffness_scale() * reach * lever);
            for (k, &n) in nodes.iter().enumerate() {
                node_res[n] += res.force.fixed_rows::<6>(6 * k);
            }
            if let Some(t) = tangent.as_deref_mut() {
                self.add_element_tangent(config, nodes, &res.tangent, t);
            }
        }
        floor
    }

    /// Bᵀ·K_e·B of an element whose ends may sit on rigid links, into the pattern.
    fn add_element_tangent(
        &self,
        config: &Configuration,
        nodes: &[usize; 2],
        element_tangent: &Matrix12,
        t: &mut [f64],
    ) {
        let s = &self.linear;
        let maps: [_; 2] = [config.link(s, nodes[0]), config.link(s, nodes[1])];
        for (a, map_a) in maps.iter().enumerate() {
            let Some((ra, ba, _)) = map_a else { continue };
            for (b, map_b) in maps.iter().enumerate() {
                let Some((rb, bb, _)) = map_b else { continue };
                let block: Matrix6<f64> = element_tangent
                    .fixed_view::<6, 6>(6 * a, 6 * b)
                    .into_owned();
                self.pattern
                    .add(t, *ra, *rb, &(ba.transpose() * block * bb));
            }
        }
    }

    /// Node residuals (and, with `tangent`, the load stiffness `node_k` and the turning of the
    /// slaves' net forces) mapped to the independent DOFs through the rigid links.
    fn to_dofs(
        &self,
        config: &Configuration,
        node_res: &[Vector6<f64>],
        node_k: &[Option<Matrix6<f64>>],
        mut tangent: Option<&mut Vec<f64>>,
    ) -> Vec<f64> {
        let s = &self.linear;
        let mut residual = vec![0.0; s.dof_count()];
        for (n, f) in node_res.iter().enumerate() {
            let Some((first, offset)) = config.link_offset(s, n) else {
                continue;
            };
            // Bᵀ·[f; m] = [f; m + r × f] without forming B.
            let force = Vector3::new(f[0], f[1], f[2]);
            let arm = offset.map_or(Vector3::zeros(), |r| r.cross(&force));
            for i in 0..3 {
                residual[first + i] += f[i];
                residual[first + 3 + i] += f[3 + i] + arm[i];
            }
            if let Some(t) = tangent.as_deref_mut() {
                if let Some(k) = &node_k[n] {
                    let b = link_matrix(offset);
                    self.pattern.add(t, first, first, &(b.transpose() * k * b));
                }
                if let Some(r) = offset {
                    // The slave's net force turns with the master: δ(r × F) = F̃ r̃ δw_m.
                    let f = Vector3::new(node_res[n][0], node_res[n][1], node_res[n][2]);
                    let mut k = Matrix6::zeros();
                    k.fixed_view_mut::<3, 3>(3, 3)
                        .copy_from(&(f.cross_matrix() * r.cross_matrix()));
                    self.pattern.add(t, first, first, &k);
                }
            }
        }
        residual
    }

    /// Factorises tangent values of the pattern (symbolic analysis reused).
    pub fn factorize(&self, values: Vec<f64>) -> Option<Lu<usize, f64>> {
        let m = self.pattern.matrix(values);
        Lu::try_new_with_symbolic(self.symbolic_lu.clone(), m.as_ref()).ok()
    }

    /// Solves K·x = b with a factorisation; `None` if the solution is not finite.
    pub fn solve(lu: &Lu<usize, f64>, b: &[f64]) -> Option<Vec<f64>> {
        let mut rhs = faer::Mat::<f64>::from_fn(b.len(), 1, |i, _| b[i]);
        lu.solve_in_place(rhs.as_mut());
        let x: Vec<f64> = (0..b.len()).map(|i| rhs[(i, 0)]).collect();
        x.iter().all(|v| v.is_finite()).then_some(x)
    }

    /// Static equilibrium under the load case at λ = 1, with adaptive load stepping.
    pub fn solve_static(
        &self,
        loads: &LoadCase,
        options: &NewtonOptions,
    ) -> Result<StaticEquilibrium, NonlinearError> {
        let mut config = Configuration::reference(&self.linear);
        let mut lambda = 0.0;
        let mut step = options.initial_step.min(1.0);
        let (mut increments, mut iterations, mut residual_norm) = (0, 0, 0.0);
        let fail = |reason, lambda| NonlinearError {
            reason,
            reached: Reached::LoadFactor(lambda),
        };
        while lambda < 1.0 {
            let target = (lambda + step).min(1.0);
            let mut trial = config.clone();
            match self.newton(&mut trial, loads, target, options) {
                Ok((its, norm)) => {
                    config = trial;
                    lambda = target;
                    increments += 1;
                    iterations += its;
                    residual_norm = norm;
                    if its <= 6 {
                        step *= 1.5;
                    }
                }
                Err(reason) => {
                    if reason == FailureReason::SingularTangent
                        && lambda == 0.0
                        && step >= options.initial_step
                    {
                        return Err(fail(reason, lambda));
                    }
                    step *= 0.5;
                    if step < options.min_step {
                        return Err(fail(reason, lambda));
                    }
                }
            }
        }
        Ok(StaticEquilibrium {
            configuration: config,
            load_factor: lambda,
            increments,
            iterations,
            residual_norm,
        })
    }

    /// Newton iterations at a fixed load factor; returns (iterations, residual norm).
    fn newton(
        &self,
        config: &mut Configuration,
        loads: &LoadCase,
        lambda: f64,
        o: &NewtonOptions,
    ) -> Result<(usize, f64), FailureReason> {
        let mut total_sq = 0.0;
        for it in 1..=o.max_iterations {
            let lin = self.residual_and_tangent(config, loads, lambda);
            let norm = lin.residual.iter().map(|r| r * r).sum::<f64>().sqrt();
            if !norm.is_finite() {
                return Err(FailureReason::NotFinite);
            }
            let Some(values) = lin.tangent else {
                return Err(FailureReason::SingularTangent);
            };
            let lu = self
                .factorize(values)
                .ok_or(FailureReason::SingularTangent)?;
            let neg: Vec<f64> = lin.residual.iter().map(|r| -r).collect();
            let dq = Self::solve(&lu, &neg).ok_or(FailureReason::SingularTangent)?;
            config.update(&self.linear, &dq);
            if !config.is_finite() {
                return Err(FailureReason::NotFinite);
            }
            let dq_norm = dq.iter().map(|d| d * d).sum::<f64>().sqrt();
            total_sq += dq_norm * dq_norm;
            let force_ok = norm <= (o.force_tolerance * lin.load_norm).max(lin.roundoff_floor);
            if force_ok && dq_norm <= o.displacement_tolerance * (1.0 + total_sq.sqrt()) {
                return Ok((it, norm));
            }
        }
        Err(FailureReason::MaxIterations)
    }
}

/// Local deformational forces of every element in a configuration, [N, m̄₁, m̄₂].
pub fn element_local_forces(
    s: &NonlinearStructure,
    config: &Configuration,
) -> Vec<SMatrix<f64, 7, 1>> {
    s.linear
        .element_nodes
        .iter()
        .zip(&s.elements)
        .map(|(n, e)| {
            e.internal_force(&config.nodes[n[0]], &config.nodes[n[1]])
                .local_force
        })
        .collect()
}

fn add_node_k(node_k: &mut [Option<Matrix6<f64>>], n: usize, k: Matrix6<f64>) {
    *node_k[n].get_or_insert_with(Matrix6::zeros) += k;
}

#[cfg(test)]
#[path = "nonlinear_tests.rs"]
mod tests;
