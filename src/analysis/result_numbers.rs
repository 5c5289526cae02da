//! How results state their numbers (issue 16, deliverable 5): times on the step grid, a noise
//! floor below which a value is reported as zero, and what a result was computed from and by.
//!
//! **Noise floor.** The time integration accepts a Newton iterate when its residual is below
//! [`NOISE_FLOOR_RELATIVE`] (its force tolerance, `TransientOptions::new`) times the force scale,
//! so a section load is resolved to about that fraction of the largest load of its kind in the
//! same run and no finer: a load below it (the fin root's 1e-7 N·m under a symmetric gust,
//! where the wing root carries 1e6 N·m) is round-off and reported as 0. The floor of a moment
//! is that fraction of the largest |moment| (bending, in-plane or torsion) at any station and
//! time of the run, of a shear force of the largest |shear|, of a tip deflection of the largest
//! |deflection|; each result states its floors.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Relative noise floor of a run's loads: the Newton force tolerance of the time integration.
pub const NOISE_FLOOR_RELATIVE: f64 = 1e-8;

/// Unit of every time in a result.
pub const TIME_UNIT: &str = "s";

/// The magnitudes below which a run's values are reported as zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NoiseFloor {
    /// [`NOISE_FLOOR_RELATIVE`] [-].
    pub relative: f64,
    /// Floor of the bending moments and torsion [N·m].
    pub moment: f64,
    /// Floor of the shear forces [N].
    pub shear: f64,
    /// Floor of the tip deflections [m].
    pub tip_deflection: f64,
}

/// `time` on the grid of step `step`: n·h with n = round(t/h), as the double nearest to the
/// decimal n·h when h has at most 12 decimals (so 121 steps of 0.0025 s read 0.3025, not the
/// 0.30250000000000005 the sum of steps gives); n·h otherwise.
pub fn on_step_grid(time: f64, step: f64) -> f64 {
    if !(step > 0.0 && time.is_finite() && step.is_finite()) {
        return time;
    }
    let n = (time / step).round();
    for decimals in 0..=12 {
        let scale = 10f64.powi(decimals);
        let m = (step * scale).round();
        if m > 0.0 && (m / scale - step).abs() <= 4.0 * f64::EPSILON * step {
            let units = n * m;
            // Both integers are exact doubles; one correctly rounded division.
            if units.abs() < 9.0e15 {
                return units / scale;
            }
            break;
        }
    }
    n * step
}

/// The crate version and, when the build set `FLEXLOADS_GIT_COMMIT`, the git commit
/// (`0.1.0+3f2c1ab`): no build script, so a plain build says the version only.
pub fn code_version() -> String {
    match option_env!("FLEXLOADS_GIT_COMMIT") {
        Some(commit) if !commit.is_empty() => {
            format!("{}+{commit}", env!("CARGO_PKG_VERSION"))
        }
        _ => env!("CARGO_PKG_VERSION").to_string(),
    }
}

/// What a result was computed from and by.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct Provenance {
    /// [`code_version`] of the code that computed it.
    pub code_version: String,
    /// SHA-256 (hex) of the model's canonical document (SI units, compact JSON): the content
    /// hash the store keeps it under.
    pub model_hash: String,
    /// SHA-256 (hex) of the request: for one run its run key (code version, model hash and run
    /// specification); for an analysis or a study, its document with the model given by hash.
    pub request_hash: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_land_on_the_decimal_step_grid() {
        let mut t = 0.0;
        for _ in 0..121 {
            t += 0.0025;
        }
        assert_ne!(t, 0.3025, "the summed steps carry round-off");
        assert_eq!(on_step_grid(t, 0.0025), 0.3025);
        assert_eq!(on_step_grid(1.5 - 1e-13, 0.0025), 1.5);
        assert_eq!(on_step_grid(0.0, 0.005), 0.0);
        // A step with no short decimal form: the nearest multiple.
        let h = 1.0 / 3.0;
        assert_eq!(on_step_grid(7.0 * h + 1e-14, h), 7.0 * h);
    }
}
