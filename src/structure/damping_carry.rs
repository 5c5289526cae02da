//! Modal damping forces carried through the linear generalised-α recursions (DESIGN §4).
//!
//! With linear kinematics C is constant and the Newmark/α relations are linear, so the images
//! C·v, C·a_alg and C·a at n+1 follow from those at n and C·Θ exactly as v, a_alg and a do, with
//! C·Θ = C·Θ_pred + C·δ and C·δ from the Woodbury solve of the iteration matrix. A step then
//! needs no product by C; the recursion has the scheme's own high-frequency amplification
//! (|λ| = ρ∞ < 1), so round-off does not grow, and checked steps restart it from exact products.

use super::transient::{DynamicState, GeneralizedAlpha};

/// C·v, C·a_alg and C·a of one state.
#[derive(Debug, Clone, PartialEq)]
pub struct DampingImages {
    pub velocity: Vec<f64>,
    pub algorithmic: Vec<f64>,
    pub acceleration: Vec<f64>,
}

impl DampingImages {
    /// Exact products by `c` (linear kinematics: v ↦ C·v, no rigid-body projection).
    pub fn exact(c: &dyn Fn(&[f64]) -> Vec<f64>, state: &DynamicState) -> Self {
        DampingImages {
            velocity: c(&state.velocity),
            algorithmic: c(&state.algorithmic_acceleration),
            acceleration: c(&state.acceleration),
        }
    }

    /// C·Θ_pred of the constant-acceleration predictor.
    pub fn predicted_increment(&self, sc: &GeneralizedAlpha, h: f64) -> Vec<f64> {
        (0..self.velocity.len())
            .map(|i| {
                sc.predicted_increment(
                    h,
                    self.velocity[i],
                    self.algorithmic[i],
                    self.acceleration[i],
                )
            })
            .collect()
    }

    /// The images at n+1 of a step whose increment has the image `c_theta` = C·Θ.
    pub fn advance(&self, sc: &GeneralizedAlpha, h: f64, c_theta: &[f64]) -> Self {
        let n = self.velocity.len();
        let mut next = DampingImages {
            velocity: vec![0.0; n],
            algorithmic: vec![0.0; n],
            acceleration: vec![0.0; n],
        };
        sc.advance_all(
            h,
            c_theta,
            [&self.velocity, &self.algorithmic, &self.acceleration],
            [
                &mut next.velocity,
                &mut next.algorithmic,
                &mut next.acceleration,
            ],
        );
        next
    }
}

/// Images carried from the last accepted step, with the kinematic vectors of that state (a
/// step from any other state starts from exact products).
#[derive(Debug, Clone, Default)]
pub struct CarriedDamping {
    carried: Option<(DampingImages, DampingImages)>,
}

impl CarriedDamping {
    /// The images of `state`, taken out: carried if it is the state they were carried to, else
    /// products by `c`.
    pub fn take(&mut self, c: &dyn Fn(&[f64]) -> Vec<f64>, state: &DynamicState) -> DampingImages {
        match self.carried.take() {
            Some((key, images))
                if key.velocity == state.velocity
                    && key.algorithmic == state.algorithmic_acceleration
                    && key.acceleration == state.acceleration =>
            {
                images
            }
            _ => DampingImages::exact(c, state),
        }
    }

    /// Remembers the images of an accepted state (or forgets them with `None`).
    pub fn set(&mut self, state: &DynamicState, images: Option<DampingImages>) {
        self.carried = images.map(|images| {
            let key = DampingImages {
                velocity: state.velocity.clone(),
                algorithmic: state.algorithmic_acceleration.clone(),
                acceleration: state.acceleration.clone(),
            };
            (key, images)
        });
    }
}
