//! The wing's downwash at the horizontal tail (DESIGN §5), in the downwash-lag form of flight
//! dynamics (e.g. Etkin & Reid, *Dynamics of Flight*): ε(t) = (dε/dα)·ᾱ_w(t − τ), with
//!
//! - dε/dα the vortex-lattice downwash gradient of the wing at the tail point,
//! - ᾱ_w the wing's effective circulatory angle, Σ c_lα,k·S_k·α_eff,k / Σ c_lα,k·S_k over the
//!   wing strips, α_eff = (Wagner lift + Küssner lift)/(q·S·c_lα) — the angle whose trailing
//!   vorticity makes the downwash (apparent-mass forces shed none); steady and rigid it is
//!   α − α₀ of the wing, the usual ε = (dε/dα)(α − α₀),
//! - τ = l_t/V the time the wake takes from the wing's aerodynamic centre to the tail.
//!
//! It reaches the tail strips as a flow velocity −ε·V along the flight-path vertical at their
//! leading edges, the channel the gust uses (Küssner lag), so a steady ε is felt in full and a
//! changing one with the lag of a convected flow field; linear and nonlinear strips treat it
//! alike. The delay τ is longer than any time step, so within a step ε is a known input.

use nalgebra::Vector3;

use super::flow::FlightCondition;
use super::indicial::{KUSSNER, LAG_STATES_PER_STRIP, WAGNER};
use super::strips::AeroStrips;
use crate::model::ComponentKind;

type V3 = Vector3<f64>;

/// The wing–tail downwash coupling of one aircraft.
#[derive(Debug, Clone, PartialEq)]
pub struct TailDownwash {
    /// dε/dα at the tail point.
    pub gradient: f64,
    /// Lift-slope-weighted aerodynamic centre of the wing strips (jig, model axes) [m].
    pub wing_centre: V3,
    /// Area-weighted quarter-chord point of the horizontal tail (jig, model axes) [m].
    pub tail_point: V3,
    /// Wing strips with their weights c_lα·S / Σ c_lα·S.
    wing: Vec<(usize, f64)>,
    /// Horizontal-tail strips.
    tail: Vec<usize>,
    /// Σ c_lα·S over the horizontal-tail strips [m²].
    tail_slope_area: f64,
}

impl TailDownwash {
    /// The coupling of `strips` with the gradient at `tail_point`; `None` when the model has no
    /// wing or no horizontal tail strip, or the gradient is not finite.
    pub fn new(strips: &AeroStrips, gradient: f64, tail_point: V3) -> Option<Self> {
        let all = strips.strips();
        let slope_area = |k: usize| all[k].lift_slope() * all[k].area;
        let wing: Vec<usize> = (0..all.len())
            .filter(|&k| all[k].kind == ComponentKind::Wing)
            .collect();
        let tail: Vec<usize> = (0..all.len())
            .filter(|&k| all[k].kind == ComponentKind::HorizontalTail)
            .collect();
        let total: f64 = wing.iter().map(|&k| slope_area(k)).sum();
        let positive = total.is_finite() && total > 0.0;
        if wing.is_empty() || tail.is_empty() || !positive || !gradient.is_finite() {
            return None;
        }
        let wing_centre = wing
            .iter()
            .map(|&k| all[k].reference_point() * slope_area(k))
            .sum::<V3>()
            / total;
        Some(TailDownwash {
            gradient,
            wing_centre,
            tail_point,
            wing: wing.iter().map(|&k| (k, slope_area(k) / total)).collect(),
            tail_slope_area: tail.iter().map(|&k| slope_area(k).abs()).sum(),
            tail,
        })
    }

    /// Tail lift per unit change of ᾱ_w at dynamic pressure `q`, q·(dε/dα)·Σ_tail c_lα·S
    /// [N/rad]: the steady force error an unsettled wing angle leaves on the tail.
    pub fn tail_lift_per_wing_angle(&self, q: f64) -> f64 {
        q * self.gradient.abs() * self.tail_slope_area
    }

    /// The delay τ = l_t/V of the downwash: the flight-path distance from the wing's centre to
    /// the tail over the airspeed [s] (0 for a tail ahead of the wing).
    pub fn delay(&self, flight: &FlightCondition) -> f64 {
        let arm = flight.flight_path_x(&self.tail_point) - flight.flight_path_x(&self.wing_centre);
        arm.max(0.0) / flight.airspeed
    }

    /// ᾱ_w from the strips' lag targets [α_in, α_g] and lag states [z₁, z₂, g₁, g₂].
    pub fn wing_angle(&self, targets: &[[f64; 2]], lag: &[f64]) -> f64 {
        let (a, k) = (WAGNER.amplitudes, KUSSNER.amplitudes);
        self.wing
            .iter()
            .map(|&(s, w)| {
                let [incidence, gust] = targets[s];
                let l = &lag[LAG_STATES_PER_STRIP * s..LAG_STATES_PER_STRIP * (s + 1)];
                let circulatory = WAGNER.direct() * incidence + a[0] * l[0] + a[1] * l[1];
                let gust_part = KUSSNER.direct() * gust + k[0] * l[2] + k[1] * l[3];
                w * (circulatory + gust_part)
            })
            .sum()
    }

    /// ᾱ_w of lag states in equilibrium (z₁ = z₂ = α_in, g₁ = g₂ = α_g).
    pub fn steady_wing_angle(&self, lag: &[f64]) -> f64 {
        let targets: Vec<[f64; 2]> = lag
            .chunks_exact(LAG_STATES_PER_STRIP)
            .map(|l| [l[0], l[2]])
            .collect();
        self.wing_angle(&targets, lag)
    }

    /// Adds the downwash ε = (dε/dα)·ᾱ_w as the flow velocity −ε·V·ẑ_flight-path at the tail
    /// strips' leading edges to `gust` (one per strip, model axes).
    pub fn add_velocities(&self, wing_angle: f64, flight: &FlightCondition, gust: &mut [V3]) {
        let epsilon = self.gradient * wing_angle;
        let down = flight.to_model_axes(&V3::z()) * (-epsilon * flight.airspeed);
        for &k in &self.tail {
            gust[k] += down;
        }
    }
}

/// ᾱ_w at the accepted instants of a run, for the delayed downwash ε(t) = (dε/dα)·ᾱ_w(t − τ).
#[derive(Debug, Clone, PartialEq)]
pub struct WingAngleHistory {
    /// (time, ᾱ_w), times increasing; the first is the steady state the run starts from.
    samples: Vec<(f64, f64)>,
}

impl WingAngleHistory {
    /// A history in steady state at `angle` until `time`.
    pub fn steady(time: f64, angle: f64) -> Self {
        WingAngleHistory {
            samples: vec![(time, angle)],
        }
    }

    /// Records ᾱ_w at `time`; an instant not after the last one replaces the samples from it
    /// on (a step taken again).
    pub fn record(&mut self, time: f64, angle: f64) {
        while self.samples.len() > 1 && self.samples.last().is_some_and(|s| s.0 >= time) {
            self.samples.pop();
        }
        self.samples.push((time, angle));
    }

    /// ᾱ_w at `time` by linear interpolation; the steady value before the first sample and the
    /// last value after the last one.
    pub fn at(&self, time: f64) -> f64 {
        let s = &self.samples;
        let i = s.partition_point(|p| p.0 <= time);
        match (i.checked_sub(1).map(|j| s[j]), s.get(i)) {
            (Some(a), Some(b)) => a.1 + (b.1 - a.1) * (time - a.0) / (b.0 - a.0),
            (Some(a), None) => a.1,
            (None, Some(b)) => b.1,
            (None, None) => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_interpolates_and_holds_its_ends() {
        let mut h = WingAngleHistory::steady(0.0, 0.05);
        h.record(0.01, 0.06);
        h.record(0.02, 0.08);
        assert_eq!(h.at(-1.0), 0.05);
        assert!((h.at(0.015) - 0.07).abs() < 1e-15);
        assert_eq!(h.at(0.5), 0.08);
        // A step taken again replaces what it had recorded.
        h.record(0.02, 0.09);
        assert_eq!(h.at(0.5), 0.09);
        assert!((h.at(0.005) - 0.055).abs() < 1e-15);
    }
}
