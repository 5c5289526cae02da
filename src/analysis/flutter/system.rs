//! The linearised aeroelastic equations in a structural modal basis and their eigenvalues.
//!
//! With q = Φη (Φ: structural modes) and z the Wagner lag states of every strip:
//! M̃η̈ + C̃η̇ + K̃η = L z, ż = Z_q η + Z_v η̇ + Z_a η̈ + Z_z z, where M̃ = Φᵀ(M − A_mass)Φ,
//! C̃ = Φᵀ(C − A_damp)Φ, K̃ = Φᵀ(K − A_stiff)Φ and A the aerodynamic load Jacobian. The state
//! x = [η, η̇, z] obeys ẋ = A x; its eigenvalues decide stability. The Küssner (gust) states are
//! inputs only: nothing but a gust drives them, so they drop out.

use faer::Mat;
use nalgebra::{DMatrix, SMatrix};

use super::FlutterError;
use crate::aero::StripBlock;
use crate::aero::strip_block::{
    COL_ACCELERATION, COL_DISPLACEMENT, COL_LAG, COL_VELOCITY, COLS, ROW_LAG, ROW_LOADS, ROWS,
};
use crate::structure::LinearStructure;

/// Wagner lag states per strip (the first two of [`crate::aero::LAG_STATES_PER_STRIP`]).
pub(super) const WAGNER_STATES: usize = 2;

/// The aerodynamic part of the modal equations (loads on the structure are +Φᵀ f).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct AeroModal {
    /// Φᵀ ∂f/∂q Φ.
    pub stiffness: DMatrix<f64>,
    /// Φᵀ ∂f/∂q̇ Φ.
    pub damping: DMatrix<f64>,
    /// Φᵀ ∂f/∂q̈ Φ (apparent mass).
    pub mass: DMatrix<f64>,
    /// Φᵀ ∂f/∂z (modes × lag states).
    pub lag: DMatrix<f64>,
    /// ∂ż/∂η, ∂ż/∂η̇, ∂ż/∂η̈ (lag states × modes) and ∂ż/∂z.
    pub lag_displacement: DMatrix<f64>,
    pub lag_velocity: DMatrix<f64>,
    pub lag_acceleration: DMatrix<f64>,
    pub lag_lag: DMatrix<f64>,
}

impl AeroModal {
    pub fn zeros(modes: usize, lags: usize) -> Self {
        let z = DMatrix::zeros;
        AeroModal {
            stiffness: z(modes, modes),
            damping: z(modes, modes),
            mass: z(modes, modes),
            lag: z(modes, lags),
            lag_displacement: z(lags, modes),
            lag_velocity: z(lags, modes),
            lag_acceleration: z(lags, modes),
            lag_lag: z(lags, lags),
        }
    }

    /// Projection of the exact linear strip blocks ([`crate::aero::LinearAero::blocks`]) on
    /// node-level mode shapes `psi` (6 rows per model node, one column per mode).
    pub fn from_blocks(blocks: &[StripBlock], psi: &DMatrix<f64>) -> Self {
        let m = psi.ncols();
        let mut out = AeroModal::zeros(m, WAGNER_STATES * blocks.len());
        for (k, b) in blocks.iter().enumerate() {
            let p = DMatrix::from_fn(12, m, |i, j| psi[(6 * b.nodes[i / 6] + i % 6, j)]);
            let bm: &SMatrix<f64, ROWS, COLS> = &b.matrix;
            let sub = |r: usize, c: usize, nr: usize, nc: usize| {
                DMatrix::from_fn(nr, nc, |i, j| bm[(r + i, c + j)])
            };
            let pt = p.transpose();
            out.stiffness += &pt * sub(ROW_LOADS, COL_DISPLACEMENT, 12, 12) * &p;
            out.damping += &pt * sub(ROW_LOADS, COL_VELOCITY, 12, 12) * &p;
            out.mass += &pt * sub(ROW_LOADS, COL_ACCELERATION, 12, 12) * &p;
            let cols = WAGNER_STATES * k;
            let lag_cols = &pt * sub(ROW_LOADS, COL_LAG, 12, WAGNER_STATES);
            out.lag
                .columns_mut(cols, WAGNER_STATES)
                .copy_from(&lag_cols);
            let rows = |c: usize| sub(ROW_LAG, c, WAGNER_STATES, 12) * &p;
            out.lag_displacement
                .rows_mut(cols, WAGNER_STATES)
                .copy_from(&rows(COL_DISPLACEMENT));
            out.lag_velocity
                .rows_mut(cols, WAGNER_STATES)
                .copy_from(&rows(COL_VELOCITY));
            out.lag_acceleration
                .rows_mut(cols, WAGNER_STATES)
                .copy_from(&rows(COL_ACCELERATION));
            out.lag_lag
                .view_mut((cols, cols), (WAGNER_STATES, WAGNER_STATES))
                .copy_from(&sub(ROW_LAG, COL_LAG, WAGNER_STATES, WAGNER_STATES));
        }
        out
    }
}

/// Structural modal matrices Φᵀ M Φ, Φᵀ C Φ, Φᵀ K Φ.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct StructuralModal {
    pub mass: DMatrix<f64>,
    pub damping: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
}

/// A root of the aeroelastic system with the modal part η of its eigenvector.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SystemRoot {
    pub re: f64,
    pub im: f64,
    /// η part of the right eigenvector, unit norm (real part, imaginary part per mode).
    pub shape: Vec<(f64, f64)>,
}

impl SystemRoot {
    pub fn modulus(&self) -> f64 {
        self.re.hypot(self.im)
    }

    /// |⟨a, b⟩| of two unit shapes (1 = the same mode shape).
    pub fn correlation(&self, other: &[(f64, f64)]) -> f64 {
        let (mut re, mut im) = (0.0, 0.0);
        for (a, b) in self.shape.iter().zip(other) {
            re += a.0 * b.0 + a.1 * b.1;
            im += a.0 * b.1 - a.1 * b.0;
        }
        re.hypot(im)
    }
}

/// Eigen-analysis of the system at one speed.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Analysis {
    /// Roots with Im ≥ 0 (one of each complex-conjugate pair, every real root).
    pub roots: Vec<SystemRoot>,
    /// Index in `roots` of the oscillatory root with the largest Re/|λ|, if any.
    pub critical: Option<usize>,
    /// Re/|λ| of the critical root (−damping ratio), −∞ without oscillatory roots.
    pub flutter_margin: f64,
    /// Whether the static aeroelastic stiffness K̃ + L Z_z⁻¹ Z_q has a positive determinant.
    pub statically_stable: bool,
}

/// The modal aeroelastic system at one speed.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct ModalSystem {
    pub structure: StructuralModal,
    pub aero: AeroModal,
}

/// A root is oscillatory when |Im| exceeds this fraction of |λ|.
const OSCILLATORY: f64 = 1e-6;

impl ModalSystem {
    fn mode_count(&self) -> usize {
        self.structure.mass.nrows()
    }

    /// M̃, C̃, K̃ of the coupled equations.
    fn coupled(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        (
            &self.structure.mass - &self.aero.mass,
            &self.structure.damping - &self.aero.damping,
            &self.structure.stiffness - &self.aero.stiffness,
        )
    }

    /// The first-order system matrix A of ẋ = A x, x = [η, η̇, z].
    pub fn state_matrix(&self, speed: f64) -> Result<DMatrix<f64>, FlutterError> {
        let m = self.mode_count();
        let nz = self.aero.lag_lag.nrows();
        let (mass, damping, stiffness) = self.coupled();
        let lu = mass.lu();
        let singular = || FlutterError::SingularMass { speed };
        // η̈ = P_q η + P_v η̇ + P_z z.
        let pq = lu.solve(&(-stiffness)).ok_or_else(singular)?;
        let pv = lu.solve(&(-damping)).ok_or_else(singular)?;
        let pz = lu.solve(&self.aero.lag).ok_or_else(singular)?;
        let za = &self.aero.lag_acceleration;
        let n = 2 * m + nz;
        let mut a = DMatrix::zeros(n, n);
        for i in 0..m {
            a[(i, m + i)] = 1.0;
        }
        a.view_mut((m, 0), (m, m)).copy_from(&pq);
        a.view_mut((m, m), (m, m)).copy_from(&pv);
        a.view_mut((m, 2 * m), (m, nz)).copy_from(&pz);
        a.view_mut((2 * m, 0), (nz, m))
            .copy_from(&(&self.aero.lag_displacement + za * &pq));
        a.view_mut((2 * m, m), (nz, m))
            .copy_from(&(&self.aero.lag_velocity + za * &pv));
        a.view_mut((2 * m, 2 * m), (nz, nz))
            .copy_from(&(&self.aero.lag_lag + za * &pz));
        if a.iter().any(|v| !v.is_finite()) {
            return Err(FlutterError::NotFinite {
                what: "aeroelastic system matrix",
                speed,
            });
        }
        Ok(a)
    }

    /// Whether every eigenvalue of K̃ + L Z_z⁻¹ Z_q, the stiffness with the lag states in
    /// equilibrium (ż = 0), has a positive real part: a real one crosses zero at divergence.
    /// (Not the sign of the determinant: the two wings of a model clamped at the root diverge
    /// together, a mirror pair of roots crossing at once, which leaves the sign unchanged.)
    fn static_stiffness_positive(&self, speed: f64) -> Result<bool, FlutterError> {
        let (_, _, stiffness) = self.coupled();
        let steady = self
            .aero
            .lag_lag
            .clone()
            .lu()
            .solve(&self.aero.lag_displacement)
            .ok_or(FlutterError::SingularMass { speed })?;
        let k = stiffness + &self.aero.lag * steady;
        if k.iter().any(|v| !v.is_finite()) {
            return Err(FlutterError::NotFinite {
                what: "static aeroelastic stiffness",
                speed,
            });
        }
        Ok(k.complex_eigenvalues().iter().all(|l| l.re > 0.0))
    }

    /// Eigenvalues and modal eigenvector parts of the state matrix, with stability measures.
    pub fn analyse(&self, speed: f64) -> Result<Analysis, FlutterError> {
        let a = self.state_matrix(speed)?;
        let rows: Vec<usize> = (0..self.mode_count()).collect();
        let roots = eigen_roots(&a, &rows, speed)?;
        let mut critical = None;
        let mut flutter_margin = f64::NEG_INFINITY;
        for (i, r) in roots.iter().enumerate() {
            if r.im > 0.0 {
                let margin = r.re / r.modulus();
                if margin > flutter_margin {
                    flutter_margin = margin;
                    critical = Some(i);
                }
            }
        }
        Ok(Analysis {
            roots,
            critical,
            flutter_margin,
            statically_stable: self.static_stiffness_positive(speed)?,
        })
    }
}

/// Roots of ẋ = A x with Im ≥ 0 (one of each conjugate pair, every real root), sorted by
/// (Im, Re); each root's shape is the unit-normalised part of its right eigenvector on the
/// state indices `shape_rows`.
pub(super) fn eigen_roots(
    a: &DMatrix<f64>,
    shape_rows: &[usize],
    speed: f64,
) -> Result<Vec<SystemRoot>, FlutterError> {
    let n = a.nrows();
    let fa = Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)]);
    let evd = fa.eigen().map_err(|e| FlutterError::Eigen {
        speed,
        reason: format!("{e:?}"),
    })?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let mut roots = Vec::with_capacity(n / 2 + 1);
    for k in 0..n {
        let (re, im) = (s[k].re, s[k].im);
        if !(re.is_finite() && im.is_finite()) {
            return Err(FlutterError::NotFinite {
                what: "eigenvalue",
                speed,
            });
        }
        let modulus = re.hypot(im);
        let real = im.abs() <= OSCILLATORY * modulus;
        if im < 0.0 && !real {
            continue;
        }
        let mut shape: Vec<(f64, f64)> = shape_rows
            .iter()
            .map(|&i| (u[(i, k)].re, u[(i, k)].im))
            .collect();
        let norm = shape.iter().map(|(r, i)| r * r + i * i).sum::<f64>().sqrt();
        if norm > 0.0 {
            shape.iter_mut().for_each(|c| *c = (c.0 / norm, c.1 / norm));
        }
        roots.push(SystemRoot {
            re,
            im: if real { 0.0 } else { im },
            shape,
        });
    }
    roots.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
    Ok(roots)
}

/// Node-level shapes Ψ = B·Φ (6 rows per model node, zero on fixed nodes) of reduced shapes Φ.
pub(super) fn node_shapes(linear: &LinearStructure, phi: &DMatrix<f64>) -> DMatrix<f64> {
    let nodes = linear.positions.len();
    let mut psi = DMatrix::zeros(6 * nodes, phi.ncols());
    for node in 0..nodes {
        if let Some((first, b)) = linear.dofs.node_map(node) {
            let shape = b * phi.rows(first, 6);
            psi.rows_mut(6 * node, 6).copy_from(&shape);
        }
    }
    psi
}
