//! What a stability analysis is built from: the structural modal basis, the clamped
//! co-rotational structure, the (vortex-lattice corrected) strips and their aerodynamics at a
//! speed.

use nalgebra::{DMatrix, Vector3};

use super::FlutterError;
use super::system::{self, StructuralModal};
use crate::aero::vlm::VlmError;
use crate::aero::{
    AeroOptions, AeroStrips, FlightCondition, PlanformStation, StripAero, SurfacePlanform,
    VlmOptions, VortexLattice,
};
use crate::analysis::aeroelastic::AeroelasticError;
use crate::model::ValidatedModel;
use crate::structure::{LinearStructure, ModalAnalysis, NodeDofs, NonlinearStructure};

/// A structural modal basis: frequencies, reduced shapes Φ (DOFs × modes) and node-level
/// shapes Ψ (6 rows per model node: B·Φ through the DOF map, zero on fixed nodes).
#[derive(Debug, Clone)]
pub(super) struct Basis {
    pub omega: Vec<f64>,
    /// Read by the test comparing differences of the nonlinear strips with the operator.
    #[cfg_attr(not(test), allow(dead_code))]
    pub phi: DMatrix<f64>,
    pub psi: DMatrix<f64>,
}

impl Basis {
    /// The lowest `modes` normal modes of a linear structure (massless DOFs condensed out).
    pub fn new(linear: &LinearStructure, modes: usize) -> Result<Basis, FlutterError> {
        let nm = ModalAnalysis {
            max_modes: Some(modes),
        }
        .solve(linear)?;
        let n = linear.dof_count();
        let m = nm.omega.len();
        let phi = DMatrix::from_fn(n, m, |i, j| nm.shapes[(i, j)]);
        Ok(Basis {
            omega: nm.omega,
            psi: system::node_shapes(linear, &phi),
            phi,
        })
    }

    /// ΦᵀMΦ = I, 2ζω, ω² of the mass-normalised basis.
    pub(super) fn structural(&self, zeta: f64) -> StructuralModal {
        let m = self.omega.len();
        let diag = |f: &dyn Fn(f64) -> f64| {
            DMatrix::from_fn(m, m, |i, j| if i == j { f(self.omega[i]) } else { 0.0 })
        };
        StructuralModal {
            mass: DMatrix::identity(m, m),
            damping: diag(&|w| 2.0 * zeta * w),
            stiffness: diag(&|w| w * w),
        }
    }
}

/// Fails unless some node is fixed (a clamped model).
pub(super) fn require_clamped(linear: &LinearStructure) -> Result<(), FlutterError> {
    if linear
        .dofs
        .nodes
        .iter()
        .any(|d| matches!(d, NodeDofs::Fixed))
    {
        Ok(())
    } else {
        Err(FlutterError::NotClamped)
    }
}

/// The co-rotational structure of a model (its linear part is the reference structure).
pub(super) fn structure(model: &ValidatedModel) -> Result<NonlinearStructure, FlutterError> {
    let s = NonlinearStructure::new(LinearStructure::new(model)?)?;
    require_clamped(&s.linear)?;
    Ok(s)
}

/// The strips of a model, 2D or with the vortex-lattice 3D lift-slope factors (of the model
/// mirrored about the x–z plane when `reflection` is set and it is a half model).
pub(super) fn strips(
    model: &ValidatedModel,
    vlm: bool,
    reflection: bool,
) -> Result<AeroStrips, FlutterError> {
    let mut strips = AeroStrips::from_model(model)?;
    if strips.is_empty() {
        return Err(AeroelasticError::NoLiftingSurface.into());
    }
    if !vlm {
        return Ok(strips);
    }
    let vlm_error = |e: VlmError| FlutterError::from(AeroelasticError::Vlm(e.to_string()));
    let mut surfaces = SurfacePlanform::from_model(model);
    let ys = || {
        surfaces
            .iter()
            .flat_map(|s| s.stations.iter().map(|p| p.leading_edge.y))
    };
    let half = ys().all(|y| y >= 0.0) || ys().all(|y| y <= 0.0);
    if reflection && half {
        let images: Vec<SurfacePlanform> = surfaces
            .iter()
            .filter(|s| s.stations.iter().any(|p| p.leading_edge.y != 0.0))
            .map(|s| SurfacePlanform {
                name: format!("{} (mirror image)", s.name),
                // Not a model component, so its slopes never reach the model's strips.
                component: usize::MAX,
                stations: s
                    .stations
                    .iter()
                    .map(|p| PlanformStation {
                        leading_edge: Vector3::new(
                            p.leading_edge.x,
                            -p.leading_edge.y,
                            p.leading_edge.z,
                        ),
                        chord: p.chord,
                    })
                    .collect(),
                ..s.clone()
            })
            .collect();
        surfaces.extend(images);
    }
    let area = model.model().wing_planform().map_or(1.0, |p| p.area);
    let solution = VortexLattice::new(surfaces, &VlmOptions::default())
        .and_then(|l| l.solve(area))
        .map_err(vlm_error)?;
    let factors = strips.vlm_lift_slope_factors(&solution)?;
    strips.set_lift_slope_factors(&factors)?;
    Ok(strips)
}

/// Strip aerodynamics of `strips` at density `density` and airspeed `speed` (no drag).
pub(super) fn aero_at(
    strips: &AeroStrips,
    density: f64,
    speed: f64,
) -> Result<StripAero, FlutterError> {
    Ok(StripAero::new(
        strips.clone(),
        FlightCondition {
            density,
            airspeed: speed,
            attitude: 0.0,
        },
        AeroOptions::default(),
        &[],
    )?)
}
