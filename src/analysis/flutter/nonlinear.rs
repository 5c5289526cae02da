//! Nonlinear flutter: the flutter speed of a clamped wing linearised about its static
//! aeroelastic equilibrium, as a function of the static tip deflection (Patil, Hodges & Cesnik
//! 2001; VALIDATION F3).
//!
//! The static deflection is produced either by a dead vertical force at the tip (the wing at
//! zero incidence: the source's curve) or by a root incidence α_r added to the twist of every
//! station (for the strips the same as a rigid root pitch of the lifting surface; the beam is
//! not rotated), in both cases together with the aerodynamic loads of the deformed wing, so it
//! depends on the speed. For a target tip deflection d, the margin g(V) = max Re λ/|λ| of the
//! linearisation about the equilibrium at speed V whose tip deflection is d (the force or the
//! incidence found by a secant iteration) is scanned over the sweep speeds until it turns
//! positive, and the crossing is bisected: the flutter speed at tip deflection d. Gravity is off
//! unless set.

use super::deformed::{self, Equilibrium, StaticOptions};
use super::{FlutterError, FlutterOptions, bisect};
use crate::aero::{AeroStrips, StripAero};
use crate::model::ValidatedModel;
use crate::structure::{Configuration, LoadCase, NodalLoad, NodeDofs, NonlinearStructure};

/// What produces the static deflection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StaticDeflection {
    /// A dead force along +z at the tip (the independent node farthest from the clamp).
    TipForce,
    /// A root incidence added to the twist of every lifting-surface station.
    RootIncidence,
}

/// Settings of the nonlinear-flutter curve.
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearFlutterOptions {
    /// Density, modes, damping, scan speeds (ascending; the scan stops at the first unstable
    /// one) and tolerances.
    pub flutter: FlutterOptions,
    pub deflection: StaticDeflection,
    /// Relative tolerance on the tip deflection of the equilibrium.
    pub tip_tolerance: f64,
    /// Newton iterations of one static solution.
    pub max_iterations: usize,
    /// Gravitational acceleration on the wing along −z [m/s²] (0: none, as for F3).
    pub gravity: f64,
}

impl NonlinearFlutterOptions {
    /// Defaults around `flutter`: tip force, tip tolerance 1e-4, 30 Newton iterations, no
    /// gravity.
    pub fn new(flutter: FlutterOptions) -> Self {
        NonlinearFlutterOptions {
            flutter,
            deflection: StaticDeflection::TipForce,
            tip_tolerance: 1e-4,
            max_iterations: 30,
            gravity: 0.0,
        }
    }
}

/// One point of the nonlinear-flutter curve.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct NonlinearFlutterPoint {
    /// Static tip deflection of the equilibrium at the flutter speed [m].
    pub tip_deflection: f64,
    /// [m/s]
    pub flutter_speed: f64,
    /// [rad/s]
    pub frequency: f64,
    /// Tip force [N] or root incidence [deg] that produces the deflection at that speed.
    pub load: f64,
    /// Static aeroelastic solutions computed for this point.
    pub equilibria: usize,
}

/// A converged state to start the next solution from.
#[derive(Clone)]
struct Warm {
    speed: f64,
    /// Tip force [N] or root incidence [rad].
    load: f64,
    configuration: Configuration,
}

struct Wing<'a> {
    model: &'a ValidatedModel,
    structure: NonlinearStructure,
    /// Strips at zero incidence.
    strips: AeroStrips,
    /// Lift-slope factors of the strips (1 without the VLM correction).
    factors: Vec<f64>,
    tip: usize,
    options: &'a NonlinearFlutterOptions,
    solves: usize,
}

/// Stability of the linearisation about one equilibrium.
struct Margin {
    margin: f64,
    frequency: f64,
    warm: Warm,
    tip: f64,
}

/// The independent node farthest from every fixed node (the tip of a cantilever).
fn tip_node(s: &NonlinearStructure) -> usize {
    let lin = &s.linear;
    let fixed: Vec<usize> = (0..lin.positions.len())
        .filter(|&i| matches!(lin.dofs.nodes[i], NodeDofs::Fixed))
        .collect();
    let distance = |i: usize| {
        fixed
            .iter()
            .map(|&f| (lin.positions[i] - lin.positions[f]).norm())
            .fold(f64::INFINITY, f64::min)
    };
    lin.dofs
        .owners
        .iter()
        .copied()
        .max_by(|&a, &b| distance(a).total_cmp(&distance(b)))
        .unwrap_or(0)
}

impl Wing<'_> {
    fn incidence(&self, load: f64) -> f64 {
        match self.options.deflection {
            StaticDeflection::RootIncidence => load,
            StaticDeflection::TipForce => 0.0,
        }
    }

    /// Gravity and the tip force on the structure.
    fn loads(&self, load: f64) -> LoadCase {
        let g = self.options.gravity;
        LoadCase {
            gravity: (g != 0.0).then(|| nalgebra::Vector3::new(0.0, 0.0, -g)),
            dead: match self.options.deflection {
                StaticDeflection::TipForce => vec![NodalLoad {
                    node: self.tip,
                    force: nalgebra::Vector3::new(0.0, 0.0, load),
                    moment: nalgebra::Vector3::zeros(),
                }],
                StaticDeflection::RootIncidence => Vec::new(),
            },
            ..Default::default()
        }
    }

    /// Strips of the model with root incidence `alpha` at `speed`.
    fn aero(&self, alpha: f64, speed: f64) -> Result<StripAero, FlutterError> {
        let density = self.options.flutter.density;
        if alpha == 0.0 {
            return super::aero_at(&self.strips, density, speed);
        }
        let mut m = self.model.model().clone();
        for c in &mut m.components {
            for s in &mut c.lifting_surfaces {
                for st in &mut s.stations {
                    st.twist_deg += alpha.to_degrees();
                }
            }
        }
        let v = m.validate().map_err(|e| FlutterError::Model {
            incidence_deg: alpha.to_degrees(),
            reason: e.to_string(),
        })?;
        let mut strips = AeroStrips::from_model(&v)?;
        strips.set_lift_slope_factors(&self.factors)?;
        super::aero_at(&strips, density, speed)
    }

    /// Equilibrium under `load` at `speed` from a warm state, halving the load step on
    /// failure (continuation).
    fn equilibrium(
        &mut self,
        load: f64,
        speed: f64,
        warm: &Warm,
    ) -> Result<Equilibrium, FlutterError> {
        let mut from = (warm.load, warm.configuration.clone());
        let mut to = load;
        for _ in 0..16 {
            let aero = self.aero(self.incidence(to), speed)?;
            let options = StaticOptions {
                loads: self.loads(to),
                max_iterations: self.options.max_iterations,
                tolerance: 1e-10,
            };
            self.solves += 1;
            match deformed::equilibrium(&self.structure, &aero, &from.1, speed, &options) {
                Ok(eq) if to == load => return Ok(eq),
                Ok(eq) => {
                    from = (to, eq.configuration);
                    to = load;
                }
                Err(_) => to = 0.5 * (from.0 + to),
            }
        }
        Err(FlutterError::NoEquilibrium {
            speed,
            load,
            reason: "Newton failed even with load continuation".into(),
        })
    }

    /// The equilibrium at `speed` whose tip deflection is `target` (secant on the load).
    fn trimmed(
        &mut self,
        target: f64,
        speed: f64,
        warm: &Warm,
    ) -> Result<(Equilibrium, f64, f64), FlutterError> {
        let tol = self.options.tip_tolerance * target;
        // Predictor: the incidence scales like 1/V² for a given lift; the force hardly moves.
        let mut load = match self.options.deflection {
            StaticDeflection::RootIncidence => warm.load * (warm.speed / speed).powi(2),
            StaticDeflection::TipForce => warm.load,
        };
        if load == 0.0 {
            load = match self.options.deflection {
                StaticDeflection::RootIncidence => 1e-3,
                StaticDeflection::TipForce => 1.0,
            };
        }
        let mut base = warm.clone();
        let mut previous: Option<(f64, f64)> = None;
        for _ in 0..30 {
            let eq = self.equilibrium(load, speed, &base)?;
            let tip = deformed::tip_deflection(&self.structure.linear, &eq.configuration);
            if (tip - target).abs() <= tol {
                return Ok((eq, load, tip));
            }
            let next = match previous {
                Some((l0, t0)) if tip != t0 => load + (target - tip) * (load - l0) / (tip - t0),
                _ if tip > 0.0 => load * target / tip,
                _ => 2.0 * load,
            };
            previous = Some((load, tip));
            base = Warm {
                speed,
                load,
                configuration: eq.configuration,
            };
            load = next;
        }
        Err(FlutterError::NoFlutter {
            tip_deflection: target,
            reason: format!("no load gives this tip deflection at {speed} m/s"),
        })
    }

    /// Flutter margin of the equilibrium with tip deflection `target` at `speed`.
    fn margin(&mut self, target: f64, speed: f64, warm: &Warm) -> Result<Margin, FlutterError> {
        let (eq, load, tip) = self.trimmed(target, speed, warm)?;
        let aero = self.aero(self.incidence(load), speed)?;
        let f = &self.options.flutter;
        let system = deformed::system_at(
            &self.structure,
            &aero,
            &eq,
            &self.loads(load),
            f.modes,
            f.structural_damping,
            speed,
        )?;
        let a = system.analyse(speed)?;
        Ok(Margin {
            margin: a.flutter_margin - f.damping_tolerance,
            frequency: a.critical.map_or(0.0, |c| a.roots[c].im),
            tip,
            warm: Warm {
                speed,
                load,
                configuration: eq.configuration,
            },
        })
    }
}

/// The scan's options, the tip deflections (positive), the tip tolerance (positive) and the
/// gravity (non-negative).
fn check_options(
    tip_deflections: &[f64],
    options: &NonlinearFlutterOptions,
) -> Result<(), FlutterError> {
    options.flutter.check()?;
    if let Some(&d) = tip_deflections
        .iter()
        .find(|d| !(d.is_finite() && **d > 0.0))
    {
        return Err(FlutterError::BadOption {
            what: "tip_deflections",
            reason: format!("must be positive, got {d}"),
        });
    }
    let bad = |what: &'static str, v: f64| {
        Err(FlutterError::BadOption {
            what,
            reason: format!("must be finite and positive (gravity: non-negative), got {v}"),
        })
    };
    if !(options.tip_tolerance.is_finite() && options.tip_tolerance > 0.0) {
        return bad("tip_tolerance", options.tip_tolerance);
    }
    if !(options.gravity.is_finite() && options.gravity >= 0.0) {
        return bad("gravity", options.gravity);
    }
    Ok(())
}

/// Flutter speed of a clamped wing versus static tip deflection (one point per entry of
/// `tip_deflections`, each positive) — VALIDATION F3.
pub fn nonlinear_flutter(
    model: &ValidatedModel,
    tip_deflections: &[f64],
    options: &NonlinearFlutterOptions,
) -> Result<Vec<NonlinearFlutterPoint>, FlutterError> {
    let f = &options.flutter;
    check_options(tip_deflections, options)?;
    let structure = super::structure(model)?;
    let strips = super::strips(model, f.vlm, f.vlm_reflection)?;
    let factors = strips
        .strips()
        .iter()
        .map(|s| s.lift_slope_factor)
        .collect();
    let reference = Configuration::reference(&structure.linear);
    let mut wing = Wing {
        model,
        tip: tip_node(&structure),
        structure,
        strips,
        factors,
        options,
        solves: 0,
    };
    let mut out = Vec::with_capacity(tip_deflections.len());
    for &target in tip_deflections {
        wing.solves = 0;
        let mut warm = Warm {
            speed: f.speeds[0],
            load: 0.0,
            configuration: reference.clone(),
        };
        let mut below: Option<Margin> = None;
        let mut above: Option<Margin> = None;
        for &speed in &f.speeds {
            let m = wing.margin(target, speed, &warm)?;
            warm = m.warm.clone();
            if m.margin > 0.0 {
                above = Some(m);
                break;
            }
            below = Some(m);
        }
        let unstable_first = below.is_none();
        let (Some(lo), Some(hi)) = (below, above) else {
            let state = if unstable_first {
                "already unstable at the first scan speed"
            } else {
                "stable over the whole scan"
            };
            return Err(FlutterError::NoFlutter {
                tip_deflection: target,
                reason: format!(
                    "the linearisation is {state} ({}–{} m/s)",
                    f.speeds[0],
                    f.speeds[f.speeds.len() - 1]
                ),
            });
        };
        let mut last = hi;
        let mut start = lo.warm.clone();
        let (v_lo, v_hi) = bisect(lo.warm.speed, last.warm.speed, f.tolerance, &mut |v| {
            let m = wing.margin(target, v, &start)?;
            start = m.warm.clone();
            let unstable = m.margin > 0.0;
            if unstable {
                last = m;
            }
            Ok(unstable)
        })?;
        let load = match options.deflection {
            StaticDeflection::TipForce => last.warm.load,
            StaticDeflection::RootIncidence => last.warm.load.to_degrees(),
        };
        out.push(NonlinearFlutterPoint {
            tip_deflection: last.tip,
            flutter_speed: 0.5 * (v_lo + v_hi),
            frequency: last.frequency,
            load,
            equilibria: wing.solves,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Linear interpolation in a table of (x, y) rows.
    fn interpolate(table: &[(f64, f64)], x: f64) -> f64 {
        let k = table
            .windows(2)
            .position(|w| x <= w[1].0)
            .unwrap_or(table.len() - 2);
        let ((x0, y0), (x1, y1)) = (table[k], table[k + 1]);
        y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    }

    /// In-vacuo frequencies of the HALE wing bent by a dead tip force: the first torsion mode
    /// falls and the first edgewise mode rises with the tip deflection (Patil, Hodges & Cesnik
    /// 2001, digitised: torsion 31.07 → 21.06 rad/s and edgewise 31.85 → 41.24 rad/s at ≈ 1.1 m),
    /// the mechanism of the F3 curve. Within 5 %.
    #[test]
    fn bent_wing_frequencies_follow_the_literature() {
        let torsion = [
            (0.0132, 31.07),
            (0.5275, 26.11),
            (0.7292, 24.19),
            (1.0947, 21.06),
        ];
        let edgewise = [
            (0.0105, 31.85),
            (0.5172, 36.65),
            (0.8369, 39.32),
            (1.1155, 41.24),
        ];
        let v = crate::reference::hale(16).validate().expect("valid");
        let s = super::super::structure(&v).expect("structure");
        let tip = tip_node(&s);
        let strips = super::super::strips(&v, false, false).expect("strips");
        // Practically still air: the tip force alone bends the wing.
        let aero = super::super::aero_at(&strips, 1e-12, 1.0).expect("aero");
        let mut config = Configuration::reference(&s.linear);
        for force in [8.0, 12.0, 16.0] {
            let loads = LoadCase {
                dead: vec![NodalLoad {
                    node: tip,
                    force: nalgebra::Vector3::new(0.0, 0.0, force),
                    moment: nalgebra::Vector3::zeros(),
                }],
                ..Default::default()
            };
            let options = StaticOptions {
                loads: loads.clone(),
                max_iterations: 30,
                tolerance: 1e-10,
            };
            config = deformed::equilibrium(&s, &aero, &config, 1.0, &options)
                .expect("equilibrium")
                .configuration;
            let d = deformed::tip_deflection(&s.linear, &config);
            let (w, _, _) = deformed::structure_at(&s, &config, &loads, 6, 0.0).expect("modes");
            println!("tip {d:.3} m: {:?}", &w[..5]);
            // The torsion mode is the third; the edgewise mode the fourth or, once it has
            // veered past the third flap mode (38.96 rad/s), the fifth.
            let reference = interpolate(&edgewise, d);
            let t = w[2];
            let e = if (w[3] - reference).abs() < (w[4] - reference).abs() {
                w[3]
            } else {
                w[4]
            };
            for (value, table, what) in [(t, &torsion, "torsion"), (e, &edgewise, "edgewise")] {
                let reference = interpolate(table, d);
                assert!(
                    ((value - reference) / reference).abs() < 0.05,
                    "{what} at {d} m: {value} vs {reference}"
                );
            }
        }
    }
}
