//! Indicial functions of unsteady thin-aerofoil theory in R.T. Jones's two-term exponential form
//! (s = Vt/b semi-chords travelled, b = c/2): Wagner φ(s) for a step in incidence and Küssner
//! ψ(s) for entry into a sharp-edged gust, and the lag states per strip that realise them
//! ([`super::unsteady`]).

/// Lag states per strip: Wagner z₁, z₂, then Küssner g₁, g₂.
pub const LAG_STATES_PER_STRIP: usize = 4;

/// A two-term exponential indicial function 1 − Σ A_i e^(−b_i s) (R.T. Jones 1940).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jones {
    pub amplitudes: [f64; 2],
    pub exponents: [f64; 2],
}

impl Jones {
    /// The value at s semi-chords.
    pub fn indicial(&self, s: f64) -> f64 {
        1.0 - (0..2)
            .map(|i| self.amplitudes[i] * (-self.exponents[i] * s).exp())
            .sum::<f64>()
    }

    /// The value at s = 0, the weight of the input passed straight through.
    pub fn direct(&self) -> f64 {
        1.0 - self.amplitudes[0] - self.amplitudes[1]
    }
}

/// Wagner φ(s) = 1 − 0.165e^(−0.0455s) − 0.335e^(−0.3s) (R.T. Jones, NACA Report 681).
pub const WAGNER: Jones = Jones {
    amplitudes: [0.165, 0.335],
    exponents: [0.0455, 0.3],
};

/// Küssner ψ(s) = 1 − 0.5e^(−0.13s) − 0.5e^(−s) (DESIGN §5).
pub const KUSSNER: Jones = Jones {
    amplitudes: [0.5, 0.5],
    exponents: [0.13, 1.0],
};
