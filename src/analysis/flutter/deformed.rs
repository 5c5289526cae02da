//! Linearisation about a deformed static aeroelastic equilibrium.
//!
//! - Equilibrium: f_int(x) = f_aero(x) with the lag states in equilibrium (steady strip loads on
//!   the deformed geometry, follower terms included), by Newton with the co-rotational tangent
//!   and a central-difference aerodynamic Jacobian, backtracking on the residual.
//! - Structure there: the co-rotational tangent K_T (material + geometric stiffness) and the
//!   spatial mass matrix of the rotated node bodies, [[mI, −[Rs]×], [[Rs]×, R J Rᵀ]] — the
//!   inertia of the nonlinear dynamics linearised at rest. The modal basis is that of
//!   (sym K_T, M(x)).
//! - Aerodynamics there: central differences of the nonlinear strip evaluation along each mode
//!   (displacement as spatial spins, velocity, acceleration) and along each Wagner state. At the
//!   jig this reproduces the exact linear operator (tested).

use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Vector3, Vector6};

use super::FlutterError;
use super::system::{AeroModal, ModalSystem, StructuralModal, WAGNER_STATES};
use crate::aero::{AeroState, LAG_STATES_PER_STRIP, NodeAcceleration, NodeMotion, StripAero};
use crate::structure::{
    Configuration, Kinematics, LinearStructure, LoadCase, ModalAnalysis, NodeDofs,
    NonlinearStructure,
};

/// Relative step of the central differences.
const STEP: f64 = 1e-6;
/// A Newton correction below this (relative to the length scale, or in radians) is round-off.
const ROUNDOFF_STEP: f64 = 1e-11;

/// A static aeroelastic equilibrium.
#[derive(Debug, Clone)]
pub(super) struct Equilibrium {
    pub configuration: Configuration,
    /// All lag states (Wagner and Küssner) in equilibrium.
    pub lag: Vec<f64>,
    /// Control (trim variable) deflections of the equilibrium [rad].
    pub controls: Vec<f64>,
}

/// Why the Newton solution of a static aeroelastic equilibrium stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub(super) enum EquilibriumError {
    #[error(transparent)]
    Loads(#[from] Box<FlutterError>),
    #[error("the residual is not finite")]
    ResidualNotFinite,
    #[error("the aeroelastic tangent is singular (beyond divergence?)")]
    SingularTangent,
    #[error("the configuration is not finite")]
    ConfigurationNotFinite,
    #[error("no convergence in {0} Newton iterations")]
    NotConverged(usize),
}

/// Newton settings of the static aeroelastic solution.
#[derive(Debug, Clone)]
pub(super) struct StaticOptions {
    /// Structural loads besides the strips (gravity), also in the tangent.
    pub loads: LoadCase,
    pub max_iterations: usize,
    /// Converged when ‖r‖ ≤ this × ‖f_aero‖ (or the round-off floor).
    pub tolerance: f64,
}

/// Largest coordinate of the jig (≥ 1 m): the length scale of the difference steps.
fn length_scale(linear: &LinearStructure) -> f64 {
    linear
        .positions
        .iter()
        .map(|x| x.amax())
        .fold(1.0, f64::max)
}

/// Motion of every model node from a configuration and spatial block velocities and
/// accelerations [u̇; ω], [ü; ω̇] of the independent nodes (slaves follow rigidly).
fn node_motions(
    linear: &LinearStructure,
    config: &Configuration,
    v: &[f64],
    a: &[f64],
) -> (Vec<NodeMotion>, Vec<NodeAcceleration>) {
    let v3 = |x: &[f64], i: usize| Vector3::new(x[i], x[i + 1], x[i + 2]);
    linear
        .dofs
        .nodes
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let n = &config.nodes[i];
            let rest = NodeMotion {
                x: n.x,
                r: n.r,
                v: Vector3::zeros(),
                omega: Vector3::zeros(),
            };
            match d {
                NodeDofs::Fixed => (rest, NodeAcceleration::default()),
                NodeDofs::Independent(first) => (
                    NodeMotion {
                        v: v3(v, *first),
                        omega: v3(v, first + 3),
                        ..rest
                    },
                    NodeAcceleration {
                        linear: v3(a, *first),
                        angular: v3(a, first + 3),
                    },
                ),
                NodeDofs::Slave { first, .. } => {
                    let master = linear.dofs.owners[first / 6];
                    let r = n.x - config.nodes[master].x;
                    let (vm, w) = (v3(v, *first), v3(v, first + 3));
                    let (am, wd) = (v3(a, *first), v3(a, first + 3));
                    (
                        NodeMotion {
                            v: vm + w.cross(&r),
                            omega: w,
                            ..rest
                        },
                        NodeAcceleration {
                            linear: am + wd.cross(&r) + w.cross(&w.cross(&r)),
                            angular: wd,
                        },
                    )
                }
            }
        })
        .unzip()
}

/// Σ Bᵀ f of nodal loads [F; M] with the links of the configuration.
fn reduce(linear: &LinearStructure, config: &Configuration, nodal: &[Vector6<f64>]) -> Vec<f64> {
    let mut out = vec![0.0; linear.dof_count()];
    for (n, f) in nodal.iter().enumerate() {
        if let Some((first, b, _)) = config.link(linear, n) {
            let r = b.transpose() * f;
            for i in 0..6 {
                out[first + i] += r[i];
            }
        }
    }
    out
}

/// Reduced strip loads and lag rates of a motion with given lag states and controls.
#[allow(clippy::too_many_arguments)]
fn loads(
    linear: &LinearStructure,
    aero: &StripAero,
    config: &Configuration,
    v: &[f64],
    a: &[f64],
    lag: &[f64],
    controls: &[f64],
    speed: f64,
) -> Result<(Vec<f64>, Vec<f64>), FlutterError> {
    let (nodes, acc) = node_motions(linear, config, v, a);
    let out = aero.evaluate(
        Kinematics::Nonlinear,
        &AeroState {
            nodes: &nodes,
            accelerations: Some(&acc),
            lag,
            gust: &[],
            controls,
            rotation_vectors: None,
        },
    )?;
    let f = reduce(linear, config, &out.nodal);
    if f.iter().chain(&out.lag_rates).any(|x| !x.is_finite()) {
        return Err(FlutterError::NotFinite {
            what: "strip loads",
            speed,
        });
    }
    Ok((f, out.lag_rates))
}

/// Steady strip loads at rest in a configuration (lag states in equilibrium, controls at their
/// reference) and those lags.
fn steady_loads(
    linear: &LinearStructure,
    aero: &StripAero,
    config: &Configuration,
    speed: f64,
) -> Result<(Vec<f64>, Vec<f64>), FlutterError> {
    let n = linear.dof_count();
    let zeros = vec![0.0; n];
    let (nodes, _) = node_motions(linear, config, &zeros, &zeros);
    let controls = vec![0.0; aero.strips().controls().len()];
    let lag = aero.steady_lag_states(
        Kinematics::Nonlinear,
        &AeroState {
            nodes: &nodes,
            accelerations: None,
            lag: &[],
            gust: &[],
            controls: &controls,
            rotation_vectors: None,
        },
    )?;
    let (f, _) = loads(linear, aero, config, &zeros, &zeros, &lag, &controls, speed)?;
    Ok((f, lag))
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

fn dense(s: &NonlinearStructure, values: Vec<f64>) -> DMatrix<f64> {
    let m = s.pattern().matrix(values).to_dense();
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// The co-rotational tangent of the internal forces minus the structural loads (gravity) at a
/// configuration (dense).
pub(super) fn internal_tangent(
    s: &NonlinearStructure,
    config: &Configuration,
    loads: &LoadCase,
) -> (Vec<f64>, DMatrix<f64>, f64) {
    let lin = s.residual_and_tangent(config, loads, 1.0);
    let k = dense(s, lin.tangent.unwrap_or_else(|| s.pattern().zeros()));
    (lin.residual, k, lin.roundoff_floor)
}

/// The configuration moved by a reduced increment (spins for rotations).
fn moved(linear: &LinearStructure, config: &Configuration, dq: &[f64]) -> Configuration {
    let mut c = config.clone();
    c.update(linear, dq);
    c
}

/// Static aeroelastic equilibrium from a starting configuration.
pub(super) fn equilibrium(
    s: &NonlinearStructure,
    aero: &StripAero,
    start: &Configuration,
    speed: f64,
    options: &StaticOptions,
) -> Result<Equilibrium, EquilibriumError> {
    let linear = &s.linear;
    let n = linear.dof_count();
    let ls = length_scale(linear);
    let steady =
        |config: &Configuration| steady_loads(linear, aero, config, speed).map_err(Box::new);
    let residual = |config: &Configuration| -> Result<_, EquilibriumError> {
        let lin = s.residual(config, &options.loads, 1.0);
        let (f, lag) = steady(config)?;
        let r: Vec<f64> = lin.residual.iter().zip(&f).map(|(a, b)| a - b).collect();
        Ok((r, lag, norm(&f), lin.roundoff_floor))
    };
    let mut config = start.clone();
    let (mut r, mut lag, mut load, mut floor) = residual(&config)?;
    for it in 0..=options.max_iterations {
        let rn = norm(&r);
        if !rn.is_finite() {
            return Err(EquilibriumError::ResidualNotFinite);
        }
        if rn <= options.tolerance * load {
            return Ok(Equilibrium {
                configuration: config,
                lag,
                controls: vec![0.0; aero.strips().controls().len()],
            });
        }
        if it == options.max_iterations {
            break;
        }
        let (_, mut j, _) = internal_tangent(s, &config, &options.loads);
        for c in 0..n {
            let h = if c % 6 < 3 { STEP * ls } else { STEP };
            let mut dq = vec![0.0; n];
            dq[c] = h;
            let (fp, _) = steady(&moved(linear, &config, &dq))?;
            dq[c] = -h;
            let (fm, _) = steady(&moved(linear, &config, &dq))?;
            for i in 0..n {
                j[(i, c)] -= (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        let dq = j
            .lu()
            .solve(&DVector::from_iterator(n, r.iter().map(|x| -x)))
            .ok_or(EquilibriumError::SingularTangent)?;
        // Full Newton steps (the residual may grow on the way: stiff axial terms react to the
        // second-order stretch of a linear predictor), rotation increments limited to 0.5 rad.
        let largest = dq
            .iter()
            .enumerate()
            .filter(|(i, _)| i % 6 >= 3)
            .map(|(_, x)| x.abs())
            .fold(0.0, f64::max);
        let scale = if largest > 0.5 { 0.5 / largest } else { 1.0 };
        let dqs: Vec<f64> = dq.iter().map(|x| x * scale).collect();
        config = moved(linear, &config, &dqs);
        if !config.is_finite() {
            return Err(EquilibriumError::ConfigurationNotFinite);
        }
        // At the round-off floor of the internal forces a vanishing correction is convergence.
        let small = dq
            .iter()
            .enumerate()
            .all(|(i, x)| x.abs() <= ROUNDOFF_STEP * if i % 6 < 3 { ls } else { 1.0 });
        let at_floor = rn <= floor;
        (r, lag, load, floor) = residual(&config)?;
        if at_floor && small {
            return Ok(Equilibrium {
                configuration: config,
                lag,
                controls: vec![0.0; aero.strips().controls().len()],
            });
        }
    }
    Err(EquilibriumError::NotConverged(options.max_iterations))
}

/// Spatial mass matrix of the rotated node bodies in the reduced DOFs.
pub(super) fn mass_at(linear: &LinearStructure, config: &Configuration) -> DMatrix<f64> {
    let n = linear.dof_count();
    let mut m = DMatrix::zeros(n, n);
    for (i, body) in linear.bodies.iter().enumerate() {
        if body.mass == 0.0 && body.inertia == Matrix3::zeros() {
            continue;
        }
        let Some((first, b, _)) = config.link(linear, i) else {
            continue;
        };
        let r = config.nodes[i].r;
        let s = (r * body.first_moment).cross_matrix();
        let mut mb = Matrix6::zeros();
        mb.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * body.mass));
        mb.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s));
        mb.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
        mb.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(r * body.inertia * r.transpose()));
        let block = b.transpose() * mb * b;
        let mut view = m.view_mut((first, first), (6, 6));
        view += block;
    }
    m
}

pub(super) fn sparse(
    m: &DMatrix<f64>,
) -> Result<faer::sparse::SparseColMat<usize, f64>, FlutterError> {
    let mut t = Vec::new();
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if m[(i, j)] != 0.0 {
                t.push(faer::sparse::Triplet::new(i, j, m[(i, j)]));
            }
        }
    }
    faer::sparse::SparseColMat::try_new_from_triplets(m.nrows(), m.ncols(), &t).map_err(|e| {
        FlutterError::Structure(crate::structure::StructureError::Assembly(format!("{e:?}")))
    })
}

/// Frequencies, shapes Φ and modal matrices at a configuration: modes of (sym K_T, M(x)), then
/// the exact projections Φᵀ K_T Φ and Φᵀ M Φ.
pub(super) fn structure_at(
    s: &NonlinearStructure,
    config: &Configuration,
    loads: &LoadCase,
    modes: usize,
    zeta: f64,
) -> Result<(Vec<f64>, DMatrix<f64>, StructuralModal), FlutterError> {
    let (_, k, _) = internal_tangent(s, config, loads);
    let mass = mass_at(&s.linear, config);
    let mut linear = s.linear.clone();
    linear.stiffness = sparse(&((&k + k.transpose()) * 0.5))?;
    linear.mass = sparse(&mass)?;
    let nm = ModalAnalysis {
        max_modes: Some(modes),
    }
    .solve(&linear)?;
    let (n, m) = (linear.dof_count(), nm.omega.len());
    let phi = DMatrix::from_fn(n, m, |i, j| nm.shapes[(i, j)]);
    let pt = phi.transpose();
    let structural = StructuralModal {
        mass: &pt * &mass * &phi,
        damping: DMatrix::from_fn(m, m, |i, j| {
            if i == j {
                2.0 * zeta * nm.omega[i]
            } else {
                0.0
            }
        }),
        stiffness: &pt * &k * &phi,
    };
    Ok((nm.omega, phi, structural))
}

/// The aerodynamic modal matrices about an equilibrium by central differences of the nonlinear
/// strip evaluation along the modes and the Wagner states.
pub(super) fn aero_at(
    linear: &LinearStructure,
    aero: &StripAero,
    eq: &Equilibrium,
    phi: &DMatrix<f64>,
    speed: f64,
) -> Result<AeroModal, FlutterError> {
    let (n, m) = (linear.dof_count(), phi.ncols());
    let strips = aero.strips().len();
    let nz = WAGNER_STATES * strips;
    let ls = length_scale(linear);
    let zeros = vec![0.0; n];
    let config = &eq.configuration;
    let mut out = AeroModal::zeros(m, nz);
    let project = |f: &[f64]| -> DVector<f64> { phi.transpose() * DVector::from_column_slice(f) };
    let wagner = |rates: &[f64]| -> DVector<f64> {
        DVector::from_iterator(
            nz,
            (0..strips)
                .flat_map(|k| (0..WAGNER_STATES).map(move |i| rates[LAG_STATES_PER_STRIP * k + i])),
        )
    };
    // Difference of (Φᵀf, ż_W) between two evaluations over 2h.
    let column = |p: (Vec<f64>, Vec<f64>), q: (Vec<f64>, Vec<f64>), h: f64| {
        (
            (project(&p.0) - project(&q.0)) / (2.0 * h),
            (wagner(&p.1) - wagner(&q.1)) / (2.0 * h),
        )
    };
    let eval = |c: &Configuration, v: &[f64], a: &[f64], lag: &[f64]| {
        loads(linear, aero, c, v, a, lag, &eq.controls, speed)
    };
    for j in 0..m {
        let shape: Vec<f64> = phi.column(j).iter().copied().collect();
        let (mut t, mut r) = (0.0_f64, 0.0_f64);
        for (i, x) in shape.iter().enumerate() {
            if i % 6 < 3 {
                t = t.max(x.abs());
            } else {
                r = r.max(x.abs());
            }
        }
        let reach = (t / ls).max(r);
        if reach == 0.0 {
            continue;
        }
        let scaled = |h: f64| -> Vec<f64> { shape.iter().map(|x| x * h).collect() };
        // Displacement: spins along the mode.
        let h = STEP / reach;
        let (fk, zk) = column(
            eval(&moved(linear, config, &scaled(h)), &zeros, &zeros, &eq.lag)?,
            eval(&moved(linear, config, &scaled(-h)), &zeros, &zeros, &eq.lag)?,
            h,
        );
        out.stiffness.set_column(j, &fk);
        out.lag_displacement.set_column(j, &zk);
        // Velocity: the largest point velocity STEP·V.
        let h = STEP * speed / (reach * ls);
        let (fc, zc) = column(
            eval(config, &scaled(h), &zeros, &eq.lag)?,
            eval(config, &scaled(-h), &zeros, &eq.lag)?,
            h,
        );
        out.damping.set_column(j, &fc);
        out.lag_velocity.set_column(j, &zc);
        // Acceleration (the loads are linear in it).
        let h = 1.0 / (reach * ls);
        let (fm, zm) = column(
            eval(config, &zeros, &scaled(h), &eq.lag)?,
            eval(config, &zeros, &scaled(-h), &eq.lag)?,
            h,
        );
        out.mass.set_column(j, &fm);
        out.lag_acceleration.set_column(j, &zm);
    }
    // Wagner states (the loads and rates are linear in them).
    let h = 1e-3;
    for k in 0..strips {
        for i in 0..WAGNER_STATES {
            let w = WAGNER_STATES * k + i;
            let mut lag = eq.lag.clone();
            lag[LAG_STATES_PER_STRIP * k + i] += h;
            let p = eval(config, &zeros, &zeros, &lag)?;
            lag[LAG_STATES_PER_STRIP * k + i] -= 2.0 * h;
            let q = eval(config, &zeros, &zeros, &lag)?;
            let (fl, zl) = column(p, q, h);
            out.lag.set_column(w, &fl);
            out.lag_lag.set_column(w, &zl);
        }
    }
    Ok(out)
}

/// The modal aeroelastic system about an equilibrium.
pub(super) fn system_at(
    s: &NonlinearStructure,
    aero: &StripAero,
    eq: &Equilibrium,
    loads: &LoadCase,
    modes: usize,
    zeta: f64,
    speed: f64,
) -> Result<ModalSystem, FlutterError> {
    let (_, phi, structure) = structure_at(s, &eq.configuration, loads, modes, zeta)?;
    let aero = aero_at(&s.linear, aero, eq, &phi, speed)?;
    Ok(ModalSystem { structure, aero })
}

/// Largest vertical (z) displacement of any node from the jig [m].
pub(super) fn tip_deflection(linear: &LinearStructure, config: &Configuration) -> f64 {
    config
        .nodes
        .iter()
        .zip(&linear.positions)
        .map(|(n, x)| (n.x.z - x.z).abs())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::flutter::{Basis, aero_at as strip_aero, strips};

    fn hale() -> (NonlinearStructure, StripAero) {
        let v = crate::reference::hale(6).validate().expect("valid");
        let s = crate::analysis::flutter::structure(&v).expect("structure");
        let a = strip_aero(&strips(&v, false, false).expect("strips"), 0.0889, 25.0).expect("aero");
        (s, a)
    }

    /// At the reference configuration the rotated mass matrix is the assembled one.
    #[test]
    fn mass_at_the_jig_is_the_linear_mass() {
        let (s, _) = hale();
        let lin = &s.linear;
        let m = mass_at(lin, &Configuration::reference(lin));
        let d = lin.mass.to_dense();
        let worst = (0..m.nrows())
            .flat_map(|i| (0..m.ncols()).map(move |j| (i, j)))
            .map(|(i, j)| (m[(i, j)] - d[(i, j)]).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-14, "{worst:e}");
    }

    /// Central differences of the nonlinear strips about the jig reproduce the exact linear
    /// operator projected on the modes.
    #[test]
    fn differences_at_the_jig_match_the_linear_operator() {
        let (s, aero) = hale();
        let lin = &s.linear;
        let basis = Basis::new(lin, 8).expect("modes");
        let eq = Equilibrium {
            configuration: Configuration::reference(lin),
            lag: vec![0.0; aero.lag_state_count()],
            controls: vec![0.0; aero.strips().controls().len()],
        };
        let fd = aero_at(lin, &aero, &eq, &basis.phi, 25.0).expect("differences");
        let exact = AeroModal::from_blocks(aero.linear().blocks(), &basis.psi);
        let pairs = [
            ("stiffness", &fd.stiffness, &exact.stiffness),
            ("damping", &fd.damping, &exact.damping),
            ("mass", &fd.mass, &exact.mass),
            ("lag", &fd.lag, &exact.lag),
            (
                "lag_displacement",
                &fd.lag_displacement,
                &exact.lag_displacement,
            ),
            ("lag_velocity", &fd.lag_velocity, &exact.lag_velocity),
            (
                "lag_acceleration",
                &fd.lag_acceleration,
                &exact.lag_acceleration,
            ),
            ("lag_lag", &fd.lag_lag, &exact.lag_lag),
        ];
        for (what, a, b) in pairs {
            let scale = b.amax().max(1e-300);
            let err = (a - b).amax() / scale;
            assert!(
                err < 1e-6,
                "{what}: relative error {err:e} (scale {scale:e})"
            );
        }
    }
}
