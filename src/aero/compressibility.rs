//! Subsonic compressibility of the linear aerodynamics: the Prandtl–Glauert factor
//! β = √(1 − M²), the Göthert affine stretch x → x/β of the vortex lattice, the 2D lift slope
//! 2π/β and the β² time scale of the indicial lags; and the Mach limit beyond which none of
//! them holds.
//!
//! Sources: Göthert's rule for 3D linearised subsonic flow (B. Göthert, "Plane and
//! three-dimensional flow at high subsonic speeds", NACA TM 1105, 1946): the compressible wing
//! at M equals the incompressible wing stretched by 1/β in x with pressures divided by β, so
//! Kutta–Joukowski loads from the stretched lattice's circulations are the compressible loads;
//! the indicial time scaling s → β²s of Beddoes (1984, *Vertica* 8(1),
//! "Practical computation of unsteady lift") as used by Leishman (*Principles of Helicopter
//! Aerodynamics*, 2nd ed., §8.14, φ(s, M) = 1 − Σ A_i exp(−b_i β² s)).

/// Highest Mach number the analysis accepts [-]: past it the flow over a transport wing is
/// transonic (shocks, critical Mach 0.7–0.8 of its sections), which linear potential theory —
/// Prandtl–Glauert and incompressible alike — does not describe; at 0.85 β = 0.53 already
/// nearly doubles every load.
pub const MACH_LIMIT: f64 = 0.85;

/// Why a Mach number is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CompressibilityError {
    #[error(
        "Mach {0} outside [0, 0.85]: beyond 0.85 the flow is transonic and the linear \
         (Prandtl–Glauert) aerodynamics does not hold"
    )]
    BeyondMachLimit(f64),
}

/// The Prandtl–Glauert correction at one Mach number (M = 0: incompressible, every factor 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrandtlGlauert {
    mach: f64,
    beta: f64,
}

impl PrandtlGlauert {
    /// Incompressible flow.
    pub const INCOMPRESSIBLE: PrandtlGlauert = PrandtlGlauert {
        mach: 0.0,
        beta: 1.0,
    };

    /// The correction at Mach `mach` in [0, [`MACH_LIMIT`]].
    pub fn new(mach: f64) -> Result<Self, CompressibilityError> {
        if !(mach.is_finite() && (0.0..=MACH_LIMIT).contains(&mach)) {
            return Err(CompressibilityError::BeyondMachLimit(mach));
        }
        if mach == 0.0 {
            return Ok(Self::INCOMPRESSIBLE);
        }
        Ok(PrandtlGlauert {
            mach,
            beta: (1.0 - mach * mach).sqrt(),
        })
    }

    pub fn mach(&self) -> f64 {
        self.mach
    }

    /// β = √(1 − M²).
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// Göthert stretch of x, 1/β (1 when incompressible).
    pub fn stretch(&self) -> f64 {
        1.0 / self.beta
    }

    /// Factor on a 2D section lift slope, 1/β.
    pub fn lift_slope_factor(&self) -> f64 {
        1.0 / self.beta
    }

    /// Factor on the indicial lag rates, β² (Beddoes's time scaling s → β² s).
    pub fn lag_rate_scale(&self) -> f64 {
        self.beta * self.beta
    }
}
