//! The aerodynamics layer (DESIGN §5–§6): what the air does to the lifting surfaces.
//!
//! A one-way stack, each file importing only those above it:
//!
//! - leaves: the standard atmosphere and airspeeds ([`atmosphere`]), the Prandtl–Glauert
//!   factors and Mach limit ([`compressibility`]), the flow condition and kinematics ([`flow`]), the Wagner/Küssner indicial
//!   functions ([`indicial`]), node motions ([`node_motion`]), the 1-cos and CS-25.341(a) gusts
//!   ([`gust`]), and the steady vortex lattice of the undeformed planform ([`vlm`]: 3D lift-slope
//!   corrections, the wing's downwash gradient at the tail);
//! - strip geometry ([`strips`]), strip kinematics and consistent load transfer ([`motion`]);
//! - unsteady strip theory with its lag states in both kinematics ([`unsteady`]);
//! - its exact first-order expansion: one block per strip ([`strip_block`]), mirror images
//!   ([`linear_mirror`]), the operator of all strips ([`linear`]);
//! - the wing's delayed downwash on the tail strips ([`downwash`]);
//! - the façade the analysis uses, [`StripAero`] ([`strip_aero`]).
//!
//! Must not: import structure internals (elements, matrices, DOF maps) or anything of the
//! service; it sees the aircraft only through [`crate::model::ValidatedModel`], node motions
//! ([`NodeMotion`]) and plain geometry, SI units throughout, no I/O.

// Bottom to top: each file imports only files above it in this list.
pub mod atmosphere;
mod biot_savart;
pub mod compressibility;
pub mod downwash;
pub mod flow;
pub mod gust;
pub mod indicial;
pub mod linear;
pub mod linear_mirror;
pub mod motion;
pub mod node_motion;
pub mod strip_aero;
pub mod strip_block;
pub mod strips;
pub mod unsteady;
pub mod vlm;

pub use atmosphere::{Airspeed, Airspeeds, Atmosphere, AtmosphereError};
pub use compressibility::{CompressibilityError, MACH_LIMIT, PrandtlGlauert};
pub use downwash::{TailDownwash, WingAngleHistory};
pub use flow::{FlightCondition, Kinematics};
pub use gust::{
    Alleviation, Cs25Gust, DesignWeights, GustDirection, GustEncounter, GustError, GustProfile,
    GustSign, cs25_gradients, design_gust_velocity, eas_to_tas, reference_gust_velocity,
};
pub use indicial::{Jones, KUSSNER, LAG_STATES_PER_STRIP, WAGNER};
pub use linear::{DenseAeroOperator, LinearAero};
pub use linear_mirror::StripMirror;
pub use motion::StripKinematics;
pub use node_motion::{NodeAcceleration, NodeMotion};
pub use strip_aero::StripAero;
pub use strip_block::StripBlock;
pub use strips::{
    AeroStrip, AeroStrips, Attachment, ChordPoint, ControlSurface, StripControl, StripError,
};
pub use unsteady::{AeroLoads, AeroOptions, AeroState, StripLoad, nodal_power};
pub use vlm::{
    Incidence, PlanformStation, StripGeometry, StripSlope, SurfacePlanform, SurfaceSlopes,
    VlmError, VlmOptions, VlmSolution, VortexLattice, solve_model, tail_point,
};
