//! Co-rotational 3D beam (Crisfield 1990; Battini & Pacoste 2002, §3–4).
//!
//! The element frame follows the current end positions and the mean of the nodal triads; the
//! deformational DOFs (axial stretch ū and the local end rotations θ̄₁, θ̄₂) feed the *same*
//! local stiffness as the linear element, so the small-rotation limit is the linear element.
//! Global DOFs per node are (δu, δw) with δw the spatial spin.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::beam::Matrix12;
use super::frame::ElementFrame;
use super::rotation::{log_map, tangent_inverse, tangent_inverse_transpose_derivative};

type Matrix7 = SMatrix<f64, 7, 7>;
type Vector7 = SVector<f64, 7>;
type Vector12 = SVector<f64, 12>;

/// Local DOFs of the 12×12 linear element that are the co-rotational deformational DOFs
/// (u₂, θ₁, θ₂): in the co-rotated frame u₁ = v = w = 0.
const DEFORMATIONAL: [usize; 7] = [6, 3, 4, 5, 9, 10, 11];

/// Position and total rotation (since the reference configuration) of a node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeState {
    pub x: Vector3<f64>,
    pub r: Matrix3<f64>,
}

/// Internal force (conjugate to δu, δw of both nodes, aircraft axes) and tangent.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementResponse {
    pub force: Vector12,
    pub tangent: Matrix12,
    /// Local deformational forces [N, m̄₁, m̄₂] in the co-rotated frame.
    pub local_force: Vector7,
    /// Co-rotated frame, columns = current local axes.
    pub frame: Matrix3<f64>,
}

/// A co-rotational beam element in its reference configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct CoRotationalBeam {
    /// Reference element frame, columns = local axes.
    r0: Matrix3<f64>,
    l0: f64,
    k_local: Matrix7,
}

impl CoRotationalBeam {
    /// The element with the reference frame and the linear element's local stiffness `k12`.
    pub fn new(frame: &ElementFrame, k12: &Matrix12) -> Self {
        let k_local = Matrix7::from_fn(|i, j| k12[(DEFORMATIONAL[i], DEFORMATIONAL[j])]);
        CoRotationalBeam {
            r0: frame.rotation.transpose(),
            l0: frame.length,
            k_local,
        }
    }

    /// Local deformational displacements p = [ū, θ̄₁, θ̄₂] and the co-rotated frame.
    pub fn local_deformation(&self, n1: &NodeState, n2: &NodeState) -> (Vector7, Matrix3<f64>) {
        let d = n2.x - n1.x;
        let ln = d.norm();
        let r1 = d / ln;
        let e2 = self.r0.column(1).into_owned();
        let q = (n1.r * e2 + n2.r * e2) * 0.5;
        let r3 = r1.cross(&q).normalize();
        let rr = Matrix3::from_columns(&[r1, r3.cross(&r1), r3]);
        let th1 = log_map(&(rr.transpose() * n1.r * self.r0));
        let th2 = log_map(&(rr.transpose() * n2.r * self.r0));
        (
            Vector7::from_column_slice(&[ln - self.l0, th1.x, th1.y, th1.z, th2.x, th2.y, th2.z]),
            rr,
        )
    }

    /// Strain energy ½·pᵀ·K_l·p.
    pub fn strain_energy(&self, n1: &NodeState, n2: &NodeState) -> f64 {
        let (p, _) = self.local_deformation(n1, n2);
        0.5 * (p.transpose() * self.k_local * p)[0]
    }

    /// Internal force and consistent tangent for the current node states.
    pub fn response(&self, n1: &NodeState, n2: &NodeState) -> ElementResponse {
        let g = self.deformation(n1, n2);
        let tangent = self.tangent(&g);
        ElementResponse {
            force: g.force,
            tangent,
            local_force: g.fl,
            frame: g.rr,
        }
    }

    /// Internal force alone, the tangent zero (modified Newton iterations need the residual
    /// alone).
    pub fn internal_force(&self, n1: &NodeState, n2: &NodeState) -> ElementResponse {
        let g = self.deformation(n1, n2);
        ElementResponse {
            force: g.force,
            tangent: Matrix12::zeros(),
            local_force: g.fl,
            frame: g.rr,
        }
    }

    /// Largest entry of the local stiffness: the scale of the element's round-off floor.
    pub fn stiffness_scale(&self) -> f64 {
        self.k_local.amax()
    }

    /// The co-rotated frame, the local deformations and forces, and the global internal force
    /// f = Bᵀ·B_aᵀ·f_l (eqs. 27–38).
    fn deformation(&self, n1: &NodeState, n2: &NodeState) -> Deformation {
        let d = n2.x - n1.x;
        let ln = d.norm();
        let r1 = d / ln;
        let e2 = self.r0.column(1).into_owned();
        let q1 = n1.r * e2;
        let q2 = n2.r * e2;
        let q = (q1 + q2) * 0.5;
        let r3 = r1.cross(&q).normalize();
        let r2 = r3.cross(&r1);
        let rr = Matrix3::from_columns(&[r1, r2, r3]);
        let th1 = log_map(&(rr.transpose() * n1.r * self.r0));
        let th2 = log_map(&(rr.transpose() * n2.r * self.r0));
        let pl =
            Vector7::from_column_slice(&[ln - self.l0, th1.x, th1.y, th1.z, th2.x, th2.y, th2.z]);
        let fl = self.k_local * pl;
        let ti1 = tangent_inverse(&th1);
        let ti2 = tangent_inverse(&th2);
        let mut ba = Matrix7::identity();
        ba.fixed_view_mut::<3, 3>(1, 1).copy_from(&ti1);
        ba.fixed_view_mut::<3, 3>(4, 4).copy_from(&ti2);
        let fa = ba.transpose() * fl;

        // Spin of the element frame δw_r = Gᵀ·Eᵀ·δd (local components), eq. 27.
        let ql = rr.transpose() * q;
        let q1l = rr.transpose() * q1;
        let q2l = rr.transpose() * q2;
        let eta = ql.x / ql.y;
        let (e11, e12) = (q1l.x / ql.y, q1l.y / ql.y);
        let (e21, e22) = (q2l.x / ql.y, q2l.y / ql.y);
        let mut gt = SMatrix::<f64, 3, 12>::zeros();
        gt[(0, 2)] = eta / ln;
        gt[(0, 3)] = 0.5 * e12;
        gt[(0, 4)] = -0.5 * e11;
        gt[(0, 8)] = -eta / ln;
        gt[(0, 9)] = 0.5 * e22;
        gt[(0, 10)] = -0.5 * e21;
        gt[(1, 2)] = 1.0 / ln;
        gt[(1, 8)] = -1.0 / ln;
        gt[(2, 1)] = -1.0 / ln;
        gt[(2, 7)] = 1.0 / ln;
        let mut p = SMatrix::<f64, 6, 12>::zeros();
        for i in 0..3 {
            p[(i, 3 + i)] = 1.0;
            p[(3 + i, 9 + i)] = 1.0;
        }
        for i in 0..3 {
            for j in 0..12 {
                p[(i, j)] -= gt[(i, j)];
                p[(3 + i, j)] -= gt[(i, j)];
            }
        }
        let mut e = Matrix12::zeros();
        for b in 0..4 {
            e.fixed_view_mut::<3, 3>(3 * b, 3 * b).copy_from(&rr);
        }
        let pe = p * e.transpose();
        let mut b = SMatrix::<f64, 7, 12>::zeros();
        for i in 0..3 {
            b[(0, i)] = -r1[i];
            b[(0, 6 + i)] = r1[i];
        }
        b.fixed_view_mut::<6, 12>(1, 0).copy_from(&pe);
        let force = b.transpose() * fa;
        Deformation {
            ln,
            r1,
            rr,
            th1,
            th2,
            fl,
            ba,
            fa,
            ql,
            q1l,
            q2l,
            eta,
            e: [e11, e12, e21, e22],
            gt,
            p,
            frame_blocks: e,
            b,
            force,
        }
    }

    /// Tangent K = Bᵀ·K_a·B + K_m (eqs. 39–45).
    fn tangent(&self, g: &Deformation) -> Matrix12 {
        let Deformation {
            ln,
            r1,
            rr,
            th1,
            th2,
            fl,
            ba,
            fa,
            ql,
            q1l,
            q2l,
            eta,
            e: [e11, e12, e21, e22],
            gt,
            p,
            frame_blocks: e,
            b,
            ..
        } = *g;
        let m1 = Vector3::new(fl[1], fl[2], fl[3]);
        let m2 = Vector3::new(fl[4], fl[5], fl[6]);
        let mut ka = ba.transpose() * self.k_local * ba;
        let kh1 = tangent_inverse_transpose_derivative(&th1, &m1);
        let kh2 = tangent_inverse_transpose_derivative(&th2, &m2);
        ka.fixed_view_mut::<3, 3>(1, 1).add_assign(&kh1);
        ka.fixed_view_mut::<3, 3>(4, 4).add_assign(&kh2);
        let mut tangent = b.transpose() * ka * b;
        let n = fa[0];
        let d3 = (Matrix3::identity() - r1 * r1.transpose()) / ln;
        for (bi, si) in [(0usize, 1.0), (6, -1.0)] {
            for (bj, sj) in [(0usize, 1.0), (6, -1.0)] {
                tangent
                    .fixed_view_mut::<3, 3>(bi, bj)
                    .add_assign(&(d3 * (n * si * sj)));
            }
        }
        let m = SVector::<f64, 6>::from_column_slice(&[fa[1], fa[2], fa[3], fa[4], fa[5], fa[6]]);
        let nvec = p.transpose() * m;
        let mut qm = SMatrix::<f64, 12, 3>::zeros();
        for k in 0..4 {
            let nk = Vector3::new(nvec[3 * k], nvec[3 * k + 1], nvec[3 * k + 2]);
            qm.fixed_view_mut::<3, 3>(3 * k, 0)
                .copy_from(&nk.cross_matrix());
        }
        // δE·Pᵀ·m: the frame spin turns the end moments.
        tangent -= e * qm * gt * e.transpose();
        // −E·δG·(m₁ + m₂): G varies with the length (through 1/l) and with η, η₁₁…η₂₂.
        let s = Vector3::new(m[0] + m[3], m[1] + m[4], m[2] + m[5]);
        let a = Vector3::new(0.0, (eta * s.x + s.y) / ln, s.z / ln);
        tangent += e * gt.transpose() * a * b.row(0);
        let gr = gt * e.transpose();
        let mut s1 = SMatrix::<f64, 3, 12>::zeros();
        let mut s2 = SMatrix::<f64, 3, 12>::zeros();
        s1.fixed_view_mut::<3, 3>(0, 3).copy_from(&rr.transpose());
        s2.fixed_view_mut::<3, 3>(0, 9).copy_from(&rr.transpose());
        let dq1 = -q1l.cross_matrix() * (s1 - gr);
        let dq2 = -q2l.cross_matrix() * (s2 - gr);
        let dq = (dq1 + dq2) * 0.5;
        let ratio = |num: SMatrix<f64, 1, 12>, value: f64| (num - dq.row(1) * value) / ql.y;
        let d_eta = ratio(dq.row(0).into_owned(), eta);
        let d_e11 = ratio(dq1.row(0).into_owned(), e11);
        let d_e12 = ratio(dq1.row(1).into_owned(), e12);
        let d_e21 = ratio(dq2.row(0).into_owned(), e21);
        let d_e22 = ratio(dq2.row(1).into_owned(), e22);
        let mut h = Matrix12::zeros();
        for (row, v) in [
            (2, d_eta / ln),
            (3, d_e12 * 0.5),
            (4, -d_e11 * 0.5),
            (8, -d_eta / ln),
            (9, d_e22 * 0.5),
            (10, -d_e21 * 0.5),
        ] {
            h.set_row(row, &(v * -s.x));
        }
        tangent += e * h;
        tangent
    }
}

/// The element's deformed state (Battini & Pacoste 2002, §3): length l, first axis r₁ and
/// co-rotated frame R_r, local end rotations θ̄, local forces f_l and f_a = B_aᵀ·f_l, the
/// frame-spin matrix Gᵀ with η = q₁/q₂ and η₁₁…η₂₂, P = I − G, E = diag(R_r) and B.
struct Deformation {
    ln: f64,
    r1: Vector3<f64>,
    rr: Matrix3<f64>,
    th1: Vector3<f64>,
    th2: Vector3<f64>,
    fl: Vector7,
    ba: Matrix7,
    fa: Vector7,
    ql: Vector3<f64>,
    q1l: Vector3<f64>,
    q2l: Vector3<f64>,
    eta: f64,
    /// η₁₁, η₁₂, η₂₁, η₂₂.
    e: [f64; 4],
    gt: SMatrix<f64, 3, 12>,
    p: SMatrix<f64, 6, 12>,
    frame_blocks: Matrix12,
    b: SMatrix<f64, 7, 12>,
    force: Vector12,
}

trait AddAssign3 {
    fn add_assign(&mut self, m: &Matrix3<f64>);
}

impl<S> AddAssign3 for nalgebra::Matrix<f64, nalgebra::U3, nalgebra::U3, S>
where
    S: nalgebra::StorageMut<f64, nalgebra::U3, nalgebra::U3>,
{
    fn add_assign(&mut self, m: &Matrix3<f64>) {
        for j in 0..3 {
            for i in 0..3 {
                self[(i, j)] += m[(i, j)];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Section;
    use crate::structure::beam::{global_stiffness, local_stiffness};
    use crate::structure::rotation::exp_map;

    fn element() -> (CoRotationalBeam, ElementFrame, Matrix12, [Vector3<f64>; 2]) {
        let a = Vector3::new(0.2, -0.1, 0.3);
        let b = Vector3::new(1.4, 0.9, 0.1);
        let frame = ElementFrame::new(&a, &b, &Vector3::new(0.1, 0.2, 1.0));
        let s = Section::stiffness(3e6, 2e4, 5e4, 8e4);
        let k12 = local_stiffness(&s, frame.length);
        (CoRotationalBeam::new(&frame, &k12), frame, k12, [a, b])
    }

    fn perturbed(s: &NodeState, du: Vector3<f64>, dw: Vector3<f64>) -> NodeState {
        NodeState {
            x: s.x + du,
            r: exp_map(&dw) * s.r,
        }
    }

    #[test]
    fn reference_state_has_zero_force_and_the_linear_stiffness() {
        let (el, frame, k12, [a, b]) = element();
        let i = Matrix3::identity();
        let res = el.response(&NodeState { x: a, r: i }, &NodeState { x: b, r: i });
        assert!(res.force.norm() < 1e-9);
        let kl = global_stiffness(&frame, &k12);
        assert!(
            (res.tangent - kl).norm() < 1e-9 * kl.norm(),
            "{}",
            (res.tangent - kl).norm() / kl.norm()
        );
    }

    #[test]
    fn tangent_matches_finite_differences_in_a_large_deformation() {
        let (el, _, _, [a, b]) = element();
        let s1 = NodeState {
            x: a + Vector3::new(0.05, 0.1, -0.2),
            r: exp_map(&Vector3::new(0.4, -0.3, 0.6)),
        };
        let s2 = NodeState {
            x: b + Vector3::new(-0.3, 0.25, 0.4),
            r: exp_map(&Vector3::new(-0.5, 0.7, 0.2)),
        };
        let res = el.response(&s1, &s2);
        let h = 1e-6;
        let mut fd = Matrix12::zeros();
        for k in 0..12 {
            let mut d = [Vector3::zeros(); 4];
            d[k / 3][k % 3] = h;
            let plus = el
                .response(&perturbed(&s1, d[0], d[1]), &perturbed(&s2, d[2], d[3]))
                .force;
            let minus = el
                .response(&perturbed(&s1, -d[0], -d[1]), &perturbed(&s2, -d[2], -d[3]))
                .force;
            fd.set_column(k, &((plus - minus) / (2.0 * h)));
        }
        let err = (res.tangent - fd).norm() / fd.norm();
        assert!(
            err < 1e-6,
            "relative tangent error {err:e}\n{}",
            res.tangent - fd
        );
    }

    #[test]
    fn rigid_motion_carries_no_force() {
        let (el, _, _, [a, b]) = element();
        let rot = exp_map(&Vector3::new(1.1, -2.0, 0.7));
        let t = Vector3::new(5.0, -3.0, 2.0);
        let res = el.response(
            &NodeState {
                x: rot * a + t,
                r: rot,
            },
            &NodeState {
                x: rot * b + t,
                r: rot,
            },
        );
        assert!(res.force.norm() < 1e-6, "{}", res.force.norm());
    }
}
