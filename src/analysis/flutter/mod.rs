//! Aeroelastic stability (DESIGN §7, seeds 000/001): eigenvalues of the aeroelastic system
//! linearised about an equilibrium, swept over airspeed — flutter and divergence speeds and
//! frequencies, and the nonlinear-flutter curve versus static tip deflection.
//!
//! Method (clamped models):
//! - **Basis.** The structure is reduced to its lowest `modes` normal modes (mass-normalised,
//!   Φ). The lumped-mass idealisation leaves the bending rotations massless; a modal basis is
//!   their static condensation (the finite modes span exactly the Guyan subspace), and
//!   truncating it is the standard Rayleigh–Ritz step, checked by a mode-count convergence test.
//! - **Aerodynamics.** Unsteady strip theory with R.T. Jones's Wagner lag states (DESIGN §5).
//!   About the jig the exact linear operator ([`crate::aero::LinearAero`], rebuilt at every
//!   speed) is projected on the node-level mode shapes (Bᵀ·block·B through the DOF map); about a
//!   deformed equilibrium the nonlinear strip evaluation is differentiated by central
//!   differences along the modes (`deformed.rs`). Küssner states are gust inputs and drop out.
//!   The 3D option scales each strip's slope by the vortex-lattice factor of the undeformed
//!   planform, a half model being mirrored about the x–z plane (the clamped root a reflection
//!   plane).
//! - **System.** x = [η, η̇, z], ẋ = A x with M̃ = I − A_mass, C̃ = 2ζω − A_damp, K̃ = ω² − A_stiff
//!   and the lag rows ż = Z_q η + Z_v η̇ + Z_z z (`system.rs`); eigenvalues by faer's dense
//!   real eigen-solver.
//! - **Flutter** is the lowest speed at which an oscillatory root (|Im λ| > 10⁻⁶|λ|) gets
//!   Re λ/|λ| above `damping_tolerance` (so that modes the strips do not touch, neutral with
//!   zero structural damping, are not taken for flutter), refined by bisection; its frequency
//!   is Im λ there. **Divergence** is the lowest speed where det(K̃ + L Z_z⁻¹ Z_q) — the static
//!   aeroelastic stiffness, lag states in equilibrium — changes sign, i.e. a real root crosses
//!   zero. Aerodynamic lag roots are real and stable and cannot be mistaken for either.
//! - The trimmed free aircraft (elastic and rigid-body freedoms, body-freedom flutter, short
//!   period) is analysed by `free_aircraft.rs` with the same system, roots and onset search.
//! - Structural modes are tracked across the sweep (eigenvector correlation of the modal part,
//!   then eigenvalue proximity) for V–g / V–ω plots.

mod deformed;
mod divergence;
mod free_aircraft;
mod free_basis;
mod free_roots;
mod nonlinear;
mod setup;
mod system;

use serde::Serialize;

pub use divergence::{
    DIVERGENCE_MODES, StaticDivergence, divergence_behind, divergence_note, static_divergence,
};
pub use free_aircraft::{
    FreeFlutterOptions, FreeInstability, FreeStabilityResult, free_flutter_sweep,
};
pub use free_basis::{RIGID_MOTIONS, RigidMotion};
pub use free_roots::{BodyRoot, FreeSpeedPoint};
pub use nonlinear::{
    NonlinearFlutterOptions, NonlinearFlutterPoint, StaticDeflection, nonlinear_flutter,
};

use self::setup::{Basis, aero_at, require_clamped, strips, structure};
use self::system::{AeroModal, Analysis, ModalSystem, StructuralModal, SystemRoot};
use super::aeroelastic::AeroelasticError;
use crate::aero::{AeroStrips, StripError};
use crate::model::ValidatedModel;
use crate::structure::{LinearStructure, StructureError};

/// Settings of a stability analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlutterOptions {
    /// Air density [kg/m³].
    pub density: f64,
    /// Sweep speeds [m/s], positive and strictly ascending (at least two).
    pub speeds: Vec<f64>,
    /// Structural modes kept in the basis.
    pub modes: usize,
    /// Modal structural damping ratio ζ on every mode (0: none, as in VALIDATION F1–F3).
    pub structural_damping: f64,
    /// Strip lift slopes with the vortex-lattice 3D correction (false: 2D, a = c_lα).
    pub vlm: bool,
    /// With `vlm`: a half model (every lifting surface on one side of the x–z plane) is
    /// solved with its mirror image, the root being a reflection plane (fuselage side, tunnel
    /// wall), as lifting-line results for cantilever wings assume.
    pub vlm_reflection: bool,
    /// Relative speed tolerance of the bisection refining an onset.
    pub tolerance: f64,
    /// A root is unstable when Re λ/|λ| (minus its damping ratio) exceeds this.
    pub damping_tolerance: f64,
}

impl FlutterOptions {
    /// `points` equally spaced speeds from `from` to `to` at density `density`; 16 modes, no
    /// structural damping, 2D strip theory, tolerance 1e-5.
    pub fn new(density: f64, from: f64, to: f64, points: usize) -> Self {
        let n = points.max(2);
        FlutterOptions {
            density,
            speeds: (0..n)
                .map(|i| from + (to - from) * i as f64 / (n - 1) as f64)
                .collect(),
            modes: 16,
            structural_damping: 0.0,
            vlm: false,
            vlm_reflection: true,
            tolerance: 1e-5,
            damping_tolerance: 1e-6,
        }
    }

    fn check(&self) -> Result<(), FlutterError> {
        let bad =
            |what: &'static str, reason: String| Err(FlutterError::BadOption { what, reason });
        if !(self.density.is_finite() && self.density > 0.0) {
            return bad("density", format!("must be positive, got {}", self.density));
        }
        if self.speeds.len() < 2 {
            return bad("speeds", "at least two speeds are needed".into());
        }
        if self.speeds.iter().any(|v| !(v.is_finite() && *v > 0.0))
            || self.speeds.windows(2).any(|w| w[1] <= w[0])
        {
            return bad("speeds", "must be positive, finite and ascending".into());
        }
        if self.modes == 0 {
            return bad("modes", "at least one mode is needed".into());
        }
        if !(self.structural_damping.is_finite() && self.structural_damping >= 0.0) {
            return bad(
                "structural_damping",
                format!("must be ≥ 0, got {}", self.structural_damping),
            );
        }
        for (what, v) in [
            ("tolerance", self.tolerance),
            ("damping_tolerance", self.damping_tolerance),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(what, format!("must be positive, got {v}"));
            }
        }
        Ok(())
    }
}

/// Why a stability analysis could not be carried out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlutterError {
    #[error("invalid option {what}: {reason}")]
    BadOption { what: &'static str, reason: String },
    #[error(transparent)]
    Aeroelastic(#[from] AeroelasticError),
    #[error(transparent)]
    Structure(#[from] StructureError),
    #[error(transparent)]
    Strips(#[from] StripError),
    #[error(
        "this stability analysis is for clamped models (use the free-aircraft analysis, `free_flutter_sweep`, for a free model)"
    )]
    NotClamped,
    #[error(
        "the free-aircraft analysis needs a free model with six rigid-body modes (found {rigid_body_modes})"
    )]
    NotFree { rigid_body_modes: usize },
    #[error("trim failed at {speed} m/s: {source}{}", divergence_note(.divergence))]
    Trim {
        speed: f64,
        source: crate::analysis::trim::TrimError,
        /// The static divergence the flight point is past, when that explains the failure.
        divergence: Option<StaticDivergence>,
    },
    #[error("the aeroelastic mass or lag matrix is singular at {speed} m/s")]
    SingularMass { speed: f64 },
    #[error("eigen-solution failed at {speed} m/s: {reason}")]
    Eigen { speed: f64, reason: String },
    #[error("{what} is not finite at {speed} m/s")]
    NotFinite { what: &'static str, speed: f64 },
    #[error("model with root incidence {incidence_deg}°: {reason}")]
    Model { incidence_deg: f64, reason: String },
    #[error("no static aeroelastic equilibrium at {speed} m/s under load {load}: {reason}")]
    NoEquilibrium {
        speed: f64,
        /// Tip force [N] or root incidence [rad].
        load: f64,
        reason: String,
    },
    #[error("tip deflection {tip_deflection} m: {reason}")]
    NoFlutter { tip_deflection: f64, reason: String },
}

/// An eigenvalue λ = re + i·im [1/s] of the aeroelastic system.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Root {
    pub re: f64,
    pub im: f64,
}

impl Root {
    /// Circular frequency |Im λ| [rad/s].
    pub fn frequency(&self) -> f64 {
        self.im.abs()
    }

    /// Damping ratio −Re λ/|λ| (negative when unstable; 0 for λ = 0).
    pub fn damping_ratio(&self) -> f64 {
        let m = self.re.hypot(self.im);
        if m > 0.0 { -self.re / m } else { 0.0 }
    }
}

impl From<&SystemRoot> for Root {
    fn from(r: &SystemRoot) -> Self {
        Root { re: r.re, im: r.im }
    }
}

/// The roots at one sweep speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedPoint {
    /// [m/s]
    pub speed: f64,
    /// The tracked root of each structural mode (order of [`StabilityResult::mode_frequencies`]).
    pub modes: Vec<Root>,
    /// Every root with Im ≥ 0 (one of each conjugate pair), lag roots included.
    pub eigenvalues: Vec<Root>,
    /// Whether the static aeroelastic stiffness is positive (below divergence).
    pub statically_stable: bool,
}

/// An instability onset.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Instability {
    /// [m/s]
    pub speed: f64,
    /// [rad/s] (0 for divergence).
    pub frequency: f64,
    /// Tracked structural mode that goes unstable (index into the mode list).
    pub mode: usize,
    /// True when the system is already unstable at the first sweep speed (onset below it).
    pub below_sweep: bool,
}

/// Result of a speed sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StabilityResult {
    pub density: f64,
    pub vlm_corrected: bool,
    /// In-vacuo circular frequencies of the modes of the basis [rad/s].
    pub mode_frequencies: Vec<f64>,
    pub points: Vec<SpeedPoint>,
    pub flutter: Option<Instability>,
    pub divergence: Option<Instability>,
}

impl StabilityResult {
    /// Flutter speed [m/s], if flutter occurs within the sweep.
    pub fn flutter_speed(&self) -> Option<f64> {
        self.flutter.map(|f| f.speed)
    }
    /// Flutter frequency [rad/s].
    pub fn flutter_frequency(&self) -> Option<f64> {
        self.flutter.map(|f| f.frequency)
    }
    /// Divergence speed [m/s], if divergence occurs within the sweep.
    pub fn divergence_speed(&self) -> Option<f64> {
        self.divergence.map(|d| d.speed)
    }
}

/// Linear stability about the jig: the clamped structure's modes and the exact linear strip
/// operator rebuilt at every speed.
struct JigSystem {
    strips: AeroStrips,
    basis: Basis,
    structural: StructuralModal,
    density: f64,
}

impl JigSystem {
    fn at(&self, speed: f64) -> Result<ModalSystem, FlutterError> {
        let aero = aero_at(&self.strips, self.density, speed)?;
        Ok(ModalSystem {
            structure: self.structural.clone(),
            aero: AeroModal::from_blocks(aero.linear().blocks(), &self.basis.psi),
        })
    }
}

/// Flutter and divergence of a clamped model linearised about its jig shape, over the speeds of
/// `options` (VALIDATION F1, F2).
pub fn flutter_sweep(
    model: &ValidatedModel,
    options: &FlutterOptions,
) -> Result<StabilityResult, FlutterError> {
    options.check()?;
    let linear = LinearStructure::new(model)?;
    require_clamped(&linear)?;
    let basis = Basis::new(&linear, options.modes)?;
    let jig = JigSystem {
        strips: strips(model, options.vlm, options.vlm_reflection)?,
        structural: basis.structural(options.structural_damping),
        basis,
        density: options.density,
    };
    let analyse = |v: f64| jig.at(v)?.analyse(v);
    let mut result = sweep(&analyse, &jig.basis.omega, options)?;
    result.vlm_corrected = options.vlm;
    Ok(result)
}

/// Whether an analysis shows an oscillatory root above the damping tolerance.
fn flutters(a: &Analysis, options: &FlutterOptions) -> bool {
    a.flutter_margin > options.damping_tolerance
}

/// Structural-mode tracking across speeds.
struct Tracker {
    shapes: Vec<Vec<(f64, f64)>>,
    values: Vec<(f64, f64)>,
    omega: Vec<f64>,
}

impl Tracker {
    fn new(omega: &[f64]) -> Self {
        let m = omega.len();
        Tracker {
            shapes: (0..m)
                .map(|j| {
                    (0..m)
                        .map(|i| (if i == j { 1.0 } else { 0.0 }, 0.0))
                        .collect()
                })
                .collect(),
            values: omega.iter().map(|&w| (0.0, w)).collect(),
            omega: omega.to_vec(),
        }
    }

    /// Likeness of root `r` to the last state of mode `j`.
    fn score(&self, j: usize, r: &SystemRoot) -> f64 {
        let (re, im) = self.values[j];
        let distance = (r.re - re).hypot(r.im - im);
        r.correlation(&self.shapes[j]) - 0.5 * distance / (self.omega[j] + re.hypot(im))
    }

    /// Assigns one root to every mode (greedy on the score), updates the tracks and returns the
    /// index of each mode's root.
    fn update(&mut self, roots: &[SystemRoot]) -> Vec<usize> {
        let m = self.omega.len();
        let mut pairs: Vec<(f64, usize, usize)> = (0..m)
            .flat_map(|j| (0..roots.len()).map(move |c| (j, c)))
            .map(|(j, c)| (self.score(j, &roots[c]), j, c))
            .collect();
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut assigned = vec![usize::MAX; m];
        let mut used = vec![false; roots.len()];
        for (_, j, c) in pairs {
            if assigned[j] == usize::MAX && !used[c] {
                assigned[j] = c;
                used[c] = true;
            }
        }
        for (j, &c) in assigned.iter().enumerate() {
            if let Some(r) = roots.get(c) {
                self.shapes[j].clone_from(&r.shape);
                self.values[j] = (r.re, r.im);
            }
        }
        assigned
    }

    /// The tracked mode most like root `r`.
    fn closest(&self, r: &SystemRoot) -> usize {
        (0..self.omega.len())
            .max_by(|&a, &b| self.score(a, r).total_cmp(&self.score(b, r)))
            .unwrap_or(0)
    }
}

/// Bisection of [lo, hi] (predicate false at lo, true at hi) to a relative width `tol`.
pub(super) fn bisect(
    mut lo: f64,
    mut hi: f64,
    tol: f64,
    predicate: &mut dyn FnMut(f64) -> Result<bool, FlutterError>,
) -> Result<(f64, f64), FlutterError> {
    while hi - lo > tol * hi {
        let mid = 0.5 * (lo + hi);
        if predicate(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok((lo, hi))
}

/// The speed sweep with onset refinement, for any system builder.
fn sweep(
    analyse: &dyn Fn(f64) -> Result<Analysis, FlutterError>,
    omega: &[f64],
    options: &FlutterOptions,
) -> Result<StabilityResult, FlutterError> {
    let mut tracker = Tracker::new(omega);
    let mut points = Vec::with_capacity(options.speeds.len());
    let mut flutter: Option<Instability> = None;
    let mut divergence: Option<Instability> = None;
    let mut previous: Option<(f64, bool, bool)> = None;
    for &speed in &options.speeds {
        let a = analyse(speed)?;
        let assigned = tracker.update(&a.roots);
        let unstable = flutters(&a, options);
        if flutter.is_none() && unstable {
            let (speed, root) = match previous {
                Some((lo, false, _)) => {
                    let (lo, hi) = bisect(lo, speed, options.tolerance, &mut |v| {
                        Ok(flutters(&analyse(v)?, options))
                    })?;
                    let at = analyse(hi)?;
                    let root = at.critical.map(|c| at.roots[c].clone());
                    (0.5 * (lo + hi), root)
                }
                _ => (speed, a.critical.map(|c| a.roots[c].clone())),
            };
            if let Some(root) = root {
                flutter = Some(Instability {
                    speed,
                    frequency: root.im,
                    mode: tracker.closest(&root),
                    below_sweep: previous.is_none(),
                });
            }
        }
        if divergence.is_none() && !a.statically_stable {
            let speed = match previous {
                Some((lo, _, true)) => {
                    let (lo, hi) = bisect(lo, speed, options.tolerance, &mut |v| {
                        Ok(!analyse(v)?.statically_stable)
                    })?;
                    0.5 * (lo + hi)
                }
                _ => speed,
            };
            // The mode whose tracked root is real with the largest real part.
            let real_part = |j: usize| {
                let r = &a.roots[assigned[j]];
                if r.im == 0.0 { r.re } else { f64::NEG_INFINITY }
            };
            let mode = (0..omega.len())
                .max_by(|&x, &y| real_part(x).total_cmp(&real_part(y)))
                .unwrap_or(0);
            divergence = Some(Instability {
                speed,
                frequency: 0.0,
                mode,
                below_sweep: previous.is_none(),
            });
        }
        points.push(SpeedPoint {
            speed,
            modes: assigned.iter().map(|&c| Root::from(&a.roots[c])).collect(),
            eigenvalues: a.roots.iter().map(Root::from).collect(),
            statically_stable: a.statically_stable,
        });
        previous = Some((speed, unstable, a.statically_stable));
    }
    Ok(StabilityResult {
        density: options.density,
        vlm_corrected: false,
        mode_frequencies: omega.to_vec(),
        points,
        flutter,
        divergence,
    })
}
