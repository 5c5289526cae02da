//! Motion of the aerodynamic strips and transfer of their loads (DESIGN §3, paper Eq. 39–40):
//! each strip follows the two end nodes of its element ([`super::strips::Attachment`]).
//!
//! - Motion (node A, B of the nearest element, parameter ξ, jig offsets d = P − X):
//!   p = (1−ξ)(x_A + R_A d_A) + ξ(x_B + R_B d_B), velocities and accelerations likewise (rigid
//!   levers on each node). Section rotation R_s = R_A·exp(ξ·log(R_Aᵀ R_B)) (the geodesic), its
//!   spatial angular velocity and acceleration (1−ξ)ω_A + ξω_B — the geodesic's to first order in
//!   the element's relative rotation, exactly what the linearised interpolation uses.
//! - Loads (paper Eq. 39–40: F_s = Gᵀ F_a): a force F at p and moment M become
//!   F_A = (1−ξ)F, M_A = (1−ξ)(R_A d_A × F + M) and likewise at B — the transpose of the
//!   interpolation δp = Σ w(δx + δθ × R d), δθ_s = Σ w δθ — so the resultants are exact in any
//!   configuration: ΣF_i = F and Σ(x_i × F_i + M_i) = p × F + M.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3, Vector6};

use super::flow::Kinematics;
use super::node_motion::{NodeAcceleration, NodeMotion};
use super::strips::{AeroStrip, AeroStrips, Attachment, ChordPoint, StripError, check_len};

type V3 = Vector3<f64>;

/// Current kinematics of a strip interpolated from its two nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripKinematics {
    /// Positions of the chord points, indexed like [`ChordPoint::ALL`].
    pub points: [V3; 4],
    pub velocities: [V3; 4],
    pub accelerations: [V3; 4],
    /// Current section axes as columns (e_c, e_s, e_n): R_s times the jig axes.
    pub axes: Matrix3<f64>,
    pub angular_velocity: V3,
    pub angular_acceleration: V3,
    /// R_A d_A and R_B d_B of the reference point: the load-transfer lever arms.
    pub levers: [V3; 2],
}

impl StripKinematics {
    pub fn point(&self, p: ChordPoint) -> V3 {
        self.points[p.index()]
    }
    pub fn velocity(&self, p: ChordPoint) -> V3 {
        self.velocities[p.index()]
    }
    pub fn acceleration(&self, p: ChordPoint) -> V3 {
        self.accelerations[p.index()]
    }
}

impl AeroStrips {
    /// Current kinematics of strip `strip` (accelerations zero without `accelerations`).
    pub fn strip_kinematics(
        &self,
        strip: usize,
        nodes: &[NodeMotion],
        accelerations: Option<&[NodeAcceleration]>,
    ) -> Result<StripKinematics, StripError> {
        self.check_nodes(nodes, accelerations)?;
        let s = self.strip(strip)?;
        Ok(kinematics(s, nodes, accelerations))
    }

    /// Adds the nodal loads [F; M] of a strip force `force` at the strip's current reference
    /// point and moment `moment` to `loads` (one 6-vector per node).
    pub fn transfer_load(
        &self,
        strip: usize,
        nodes: &[NodeMotion],
        force: V3,
        moment: V3,
        loads: &mut [Vector6<f64>],
    ) -> Result<(), StripError> {
        self.check_nodes(nodes, None)?;
        check_len("nodal loads", self.node_count(), loads.len())?;
        let s = self.strip(strip)?;
        let levers = kinematics(s, nodes, None).levers;
        transfer(&s.attachment, &levers, force, moment, loads);
        Ok(())
    }

    /// Leading-edge positions where the gust is sampled: current (nonlinear) or jig (linear).
    pub fn leading_edges(
        &self,
        mode: Kinematics,
        nodes: &[NodeMotion],
    ) -> Result<Vec<V3>, StripError> {
        match mode {
            Kinematics::Linear => Ok(self.strips().iter().map(|s| s.leading_edge).collect()),
            Kinematics::Nonlinear => {
                self.check_nodes(nodes, None)?;
                Ok(self
                    .strips()
                    .iter()
                    .map(|s| kinematics(s, nodes, None).point(ChordPoint::LeadingEdge))
                    .collect())
            }
        }
    }
}

/// Interpolated kinematics (module documentation); node indices are valid by construction.
pub(crate) fn kinematics(
    s: &AeroStrip,
    nodes: &[NodeMotion],
    accelerations: Option<&[NodeAcceleration]>,
) -> StripKinematics {
    let at = &s.attachment;
    let w = at.weights();
    let ends = at.nodes.map(|n| nodes[n]);
    let acc = at
        .nodes
        .map(|n| accelerations.map_or(NodeAcceleration::default(), |a| a[n]));
    let relative = log_so3(&(ends[0].r.transpose() * ends[1].r));
    let rs = ends[0].r * exp_so3(&(relative * at.xi));
    let mut points = [V3::zeros(); 4];
    let mut velocities = [V3::zeros(); 4];
    let mut accelerations = [V3::zeros(); 4];
    for (k, p) in ChordPoint::ALL.into_iter().enumerate() {
        let offsets = [at.offset(p, 0), at.offset(p, 1)];
        for j in 0..2 {
            let (n, a) = (&ends[j], &acc[j]);
            let r = n.r * offsets[j];
            let spin = n.omega.cross(&r);
            points[k] += (n.x + r) * w[j];
            velocities[k] += (n.v + spin) * w[j];
            accelerations[k] += (a.linear + a.angular.cross(&r) + n.omega.cross(&spin)) * w[j];
        }
    }
    let q = ChordPoint::QuarterChord;
    StripKinematics {
        points,
        velocities,
        accelerations,
        axes: rs * s.axes(),
        angular_velocity: ends[0].omega * w[0] + ends[1].omega * w[1],
        angular_acceleration: acc[0].angular * w[0] + acc[1].angular * w[1],
        levers: [ends[0].r * at.offset(q, 0), ends[1].r * at.offset(q, 1)],
    }
}

/// Consistent load transfer F_A = w_A F, M_A = w_A (r_A × F + M) (module documentation).
pub(crate) fn transfer(
    at: &Attachment,
    levers: &[V3; 2],
    force: V3,
    moment: V3,
    loads: &mut [Vector6<f64>],
) {
    for (j, w) in at.weights().into_iter().enumerate() {
        let m = levers[j].cross(&force) + moment;
        let out = &mut loads[at.nodes[j]];
        for i in 0..3 {
            out[i] += w * force[i];
            out[i + 3] += w * m[i];
        }
    }
}

/// exp(θ̃) (Rodrigues).
pub(crate) fn exp_so3(theta: &V3) -> Matrix3<f64> {
    Rotation3::new(*theta).into_inner()
}

/// log(R), |θ| ≤ π, through the unit quaternion (robust near π).
pub(crate) fn log_so3(r: &Matrix3<f64>) -> V3 {
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r)).scaled_axis()
}
