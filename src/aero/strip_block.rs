//! One strip's linearised loads: the block `out = reference + B·y` of the first-order expansion
//! of its strip loads and lag rates about the expansion point, and the layout of its inputs y and
//! outputs (documented in [`super::linear`]), and its derivation from the nonlinear strip loads
//! (derivation in the module documentation of [`super::unsteady`]; first-order terms only, all
//! of them).

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::flow::FlightCondition;
use super::indicial::{KUSSNER, WAGNER};
use super::motion::{StripKinematics, kinematics};
use super::node_motion::NodeMotion;
use super::strips::{AeroStrip, ChordPoint};
use super::unsteady::{AeroOptions, StripInputs, StripLoad, strip_loads};

type V3 = Vector3<f64>;
type Row = SMatrix<f64, 1, COLS>;
type Block3 = SMatrix<f64, 3, COLS>;

/// Inputs of a strip block.
pub const COLS: usize = 44;
/// Outputs of a strip block.
pub const ROWS: usize = 27;
/// First input column of each group.
pub const COL_DISPLACEMENT: usize = 0;
pub const COL_VELOCITY: usize = 12;
pub const COL_ACCELERATION: usize = 24;
pub const COL_LAG: usize = 36;
pub const COL_GUST: usize = 40;
pub const COL_CONTROL: usize = 43;
/// First output row of each group.
pub const ROW_LOADS: usize = 0;
pub const ROW_LAG: usize = 12;
pub const ROW_FORCE: usize = 16;
pub const ROW_MOMENT: usize = 19;
pub const ROW_CIRCULATORY: usize = 22;
pub const ROW_GUST_LIFT: usize = 23;
pub const ROW_APPARENT: usize = 24;
pub const ROW_INCIDENCE: usize = 25;
pub const ROW_GUST_ANGLE: usize = 26;

/// The linearised loads of one strip.
#[derive(Debug, Clone, PartialEq)]
pub struct StripBlock {
    /// Flat node indices of ends A and B.
    pub nodes: [usize; 2],
    /// Control variable of the strip, if any (column [`COL_CONTROL`]).
    pub control: Option<usize>,
    /// ∂out/∂y (layout in the module documentation).
    pub matrix: SMatrix<f64, ROWS, COLS>,
    /// Outputs at the expansion point.
    pub reference: SVector<f64, ROWS>,
    /// Lag states at the expansion point.
    pub reference_lag: [f64; 4],
    /// Control deflection at the expansion point.
    pub reference_control: f64,
    /// Airspeed seen by the strip at the expansion point (the free stream) [m/s].
    pub reference_airspeed: f64,
}

/// The Jacobian of [`strip_loads`] and of the transfer at the jig at rest, with the outputs
/// there: the nonlinear evaluation at the lag states in equilibrium, then its first-order terms.
pub(super) fn strip_block(
    s: &AeroStrip,
    jig: &[NodeMotion],
    flight: &FlightCondition,
    options: &AeroOptions,
    control: f64,
) -> StripBlock {
    let kin = kinematics(s, jig, None);
    let mut inputs = StripInputs {
        lag: [0.0; 4],
        gust: V3::zeros(),
        control,
    };
    let incidence0 = strip_loads(s, &kin, flight, options, &inputs).0.incidence;
    inputs.lag = [incidence0, incidence0, 0.0, 0.0];
    let (load0, rates0) = strip_loads(s, &kin, flight, options, &inputs);

    let motion = motion_rows(s);
    let flow = flow_rows(s, flight, &motion);
    let loads = load_rows(s, flight, options, control, &load0, &motion, &flow);
    StripBlock {
        nodes: s.attachment.nodes,
        control: s.control.map(|c| c.variable),
        matrix: jacobian(s, &load0, &inputs.lag, &flow, &loads),
        reference: reference_outputs(s, &kin, &load0, rates0),
        reference_lag: inputs.lag,
        reference_control: control,
        reference_airspeed: flow.v,
    }
}

/// The section's motion as rows of y, interpolated between the ends A and B: its rotation θ,
/// the velocity at the three-quarter chord, the acceleration at mid-chord, ω and ω̇.
struct MotionRows {
    theta: Block3,
    v34: Block3,
    a_mid: Block3,
    omega: Block3,
    omega_dot: Block3,
}

fn motion_rows(s: &AeroStrip) -> MotionRows {
    let at = &s.attachment;
    let [wa, wb] = at.weights();
    let d = |p: ChordPoint, j: usize| at.offset(p, j);
    let id = Matrix3::identity();

    let mut theta = Block3::zeros();
    put(&mut theta, COL_DISPLACEMENT + 3, &(id * wa));
    put(&mut theta, COL_DISPLACEMENT + 9, &(id * wb));
    // v_P = v + ω × d_P at each end.
    let point_block = |col: usize, p: ChordPoint| {
        let mut b = Block3::zeros();
        put(&mut b, col, &(id * wa));
        put(&mut b, col + 3, &(-skew(&d(p, 0)) * wa));
        put(&mut b, col + 6, &(id * wb));
        put(&mut b, col + 9, &(-skew(&d(p, 1)) * wb));
        b
    };
    let angular_block = |col: usize| {
        let mut b = Block3::zeros();
        put(&mut b, col + 3, &(id * wa));
        put(&mut b, col + 9, &(id * wb));
        b
    };
    MotionRows {
        theta,
        v34: point_block(COL_VELOCITY, ChordPoint::ThreeQuarterChord),
        a_mid: point_block(COL_ACCELERATION, ChordPoint::MidChord),
        omega: angular_block(COL_VELOCITY),
        omega_dot: angular_block(COL_ACCELERATION),
    }
}

/// The relative wind at the three-quarter chord in the section's chordwise and normal
/// components (u_c, u_n) and airspeed V at the expansion point, and the rows of their changes:
/// δu_c, δu_n, δV, the incidence δα_in (with the control's effectiveness τ) and the gust angle.
struct FlowRows {
    uc: f64,
    un: f64,
    v: f64,
    du_c: Row,
    du_n: Row,
    d_speed: Row,
    d_incidence: Row,
    d_gust_angle: Row,
}

fn flow_rows(s: &AeroStrip, flight: &FlightCondition, m: &MotionRows) -> FlowRows {
    let (ec, en) = (s.chordwise, s.normal);
    let u0 = flight.wind() * flight.airspeed;
    let (uc, un) = (u0.dot(&ec), u0.dot(&en));
    let v = uc.hypot(un);
    let du_c = -ec.transpose() * m.v34 + ec.cross(&u0).transpose() * m.theta;
    let du_n = -en.transpose() * m.v34 + en.cross(&u0).transpose() * m.theta;
    let d_alpha = (du_n * uc - du_c * un) / (v * v);
    let d_speed = (du_c * uc + du_n * un) / v;
    let tau = s.control.map_or(0.0, |c| c.effectiveness);
    let d_incidence = d_alpha + unit(COL_CONTROL) * tau;
    let mut d_gust_angle = Row::zeros();
    d_gust_angle
        .fixed_view_mut::<1, 3>(0, COL_GUST)
        .copy_from(&((en * uc - ec * un) / (v * v)).transpose());
    FlowRows {
        uc,
        un,
        v,
        du_c,
        du_n,
        d_speed,
        d_incidence,
        d_gust_angle,
    }
}

/// Rows of the strip's load changes: circulatory and gust lift, the apparent-mass force and
/// its rotation part, and the force and moment at the aerodynamic centre.
struct LoadRows {
    d_lc: Row,
    d_lg: Row,
    d_f_mass: Row,
    d_f_rate: Row,
    d_force: Block3,
    d_moment: Block3,
}

fn load_rows(
    s: &AeroStrip,
    flight: &FlightCondition,
    options: &AeroOptions,
    control: f64,
    load0: &StripLoad,
    m: &MotionRows,
    f: &FlowRows,
) -> LoadRows {
    let (ec, es, en) = (s.chordwise, s.spanwise, s.normal);
    let (uc, un, v) = (f.uc, f.un, f.v);
    let (du_c, du_n, d_speed) = (&f.du_c, &f.du_n, &f.d_speed);
    let cm_delta = s.control.map_or(0.0, |c| c.moment_slope);
    let slope = s.lift_slope();
    let (a, k) = (WAGNER.amplitudes, KUSSNER.amplitudes);
    let d_cl_circ =
        (f.d_incidence * WAGNER.direct() + unit(COL_LAG) * a[0] + unit(COL_LAG + 1) * a[1]) * slope;
    let d_cl_gust =
        (f.d_gust_angle * KUSSNER.direct() + unit(COL_LAG + 2) * k[0] + unit(COL_LAG + 3) * k[1])
            * slope;
    let cw = s.chord * s.width;
    let qcw = 0.5 * flight.density * v * v * cw;
    let d_qcw = d_speed * (flight.density * v * cw);
    let (lc0, lg0) = (load0.circulatory_lift, load0.gust_lift);
    let d_lc = d_qcw * (lc0 / qcw) + d_cl_circ * qcw;
    let d_lg = d_qcw * (lg0 / qcw) + d_cl_gust * qcw;
    let d_cos = du_c / v - d_speed * (uc / (v * v));
    let d_sin = du_n / v - d_speed * (un / (v * v));
    let rot = |e: &V3| -skew(e) * m.theta;
    let d_lift_dir = en * d_cos - ec * d_sin + rot(&en) * (uc / v) - rot(&ec) * (un / v);
    let d_wind_dir = ec * d_cos + en * d_sin + rot(&ec) * (uc / v) + rot(&en) * (un / v);
    let lift_dir0 = (en * uc - ec * un) / v;
    let wind_dir0 = (ec * uc + en * un) / v;
    let cd = options.drag_coefficient;
    let mut d_force = lift_dir0 * (d_lc + d_lg)
        + d_lift_dir * (lc0 + lg0)
        + wind_dir0 * (d_qcw * cd)
        + d_wind_dir * (qcw * cd);

    // Apparent mass πρb²·width: the normal acceleration at mid-chord and the rotation rate.
    let b = 0.5 * s.chord;
    let mass = std::f64::consts::PI * flight.density * b * b * s.width;
    let d_f_mass = -(en.transpose() * m.a_mid) * mass;
    let d_f_rate = (es.transpose() * m.omega) * (mass * v);
    d_force += en * (d_f_mass + d_f_rate);
    let cm0 = s.cm0 + cm_delta * control;
    let arm = |p: ChordPoint| s.point(p) - s.reference_point();
    let d_moment = es * (d_qcw * (s.chord * cm0) + unit(COL_CONTROL) * (qcw * s.chord * cm_delta))
        + rot(&es) * (qcw * s.chord * cm0)
        - es * (es.transpose() * m.omega_dot) * (mass * b * b / 8.0)
        + skew(&arm(ChordPoint::MidChord)) * en * d_f_mass
        + skew(&arm(ChordPoint::ThreeQuarterChord)) * en * d_f_rate;
    LoadRows {
        d_lc,
        d_lg,
        d_f_mass,
        d_f_rate,
        d_force,
        d_moment,
    }
}

/// B = ∂out/∂y: the loads transferred to the ends (with the follower terms of the reference
/// force on the lever arms), the lag rates (Wagner, Küssner) and the scalar outputs.
fn jacobian(
    s: &AeroStrip,
    load0: &StripLoad,
    lag0: &[f64; 4],
    f: &FlowRows,
    l: &LoadRows,
) -> SMatrix<f64, ROWS, COLS> {
    let at = &s.attachment;
    let [wa, wb] = at.weights();
    let (d_force, d_moment) = (&l.d_force, &l.d_moment);
    let mut matrix = SMatrix::<f64, ROWS, COLS>::zeros();
    let f0 = load0.force;
    let q = ChordPoint::QuarterChord;
    for (j, w) in [wa, wb].into_iter().enumerate() {
        let row = ROW_LOADS + 6 * j;
        let lever = skew(&at.offset(q, j));
        matrix.fixed_rows_mut::<3>(row).copy_from(&(d_force * w));
        matrix
            .fixed_rows_mut::<3>(row + 3)
            .copy_from(&((lever * d_force + d_moment) * w));
        let follower = skew(&f0) * lever * w;
        let col = COL_DISPLACEMENT + 6 * j + 3;
        let mut view = matrix.fixed_view_mut::<3, 3>(row + 3, col);
        view += follower;
    }
    let b = 0.5 * s.chord;
    let rate = f.v / b;
    let lag_rows = [
        (
            WAGNER.exponents[0],
            &f.d_incidence,
            load0.incidence,
            lag0[0],
            COL_LAG,
        ),
        (
            WAGNER.exponents[1],
            &f.d_incidence,
            load0.incidence,
            lag0[1],
            COL_LAG + 1,
        ),
        (
            KUSSNER.exponents[0],
            &f.d_gust_angle,
            load0.gust_angle,
            lag0[2],
            COL_LAG + 2,
        ),
        (
            KUSSNER.exponents[1],
            &f.d_gust_angle,
            load0.gust_angle,
            lag0[3],
            COL_LAG + 3,
        ),
    ];
    for (i, (exponent, d_input, input0, state0, col)) in lag_rows.into_iter().enumerate() {
        let r = (f.d_speed * ((input0 - state0) / b) + (d_input - unit(col)) * rate)
            * (exponent * s.lag_rate_scale);
        matrix.fixed_rows_mut::<1>(ROW_LAG + i).copy_from(&r);
    }
    matrix.fixed_rows_mut::<3>(ROW_FORCE).copy_from(d_force);
    matrix.fixed_rows_mut::<3>(ROW_MOMENT).copy_from(d_moment);
    let scalars = [
        (ROW_CIRCULATORY, l.d_lc),
        (ROW_GUST_LIFT, l.d_lg),
        (ROW_APPARENT, l.d_f_mass + l.d_f_rate),
        (ROW_INCIDENCE, f.d_incidence),
        (ROW_GUST_ANGLE, f.d_gust_angle),
    ];
    for (r, row) in scalars {
        matrix.fixed_rows_mut::<1>(r).copy_from(&row);
    }
    matrix
}

/// The outputs at the expansion point: the loads at the ends, the lag rates and the scalars.
fn reference_outputs(
    s: &AeroStrip,
    kin: &StripKinematics,
    load0: &StripLoad,
    rates0: [f64; 4],
) -> SVector<f64, ROWS> {
    let [wa, wb] = s.attachment.weights();
    let (f0, m0) = (load0.force, load0.moment);
    let mut reference = SVector::<f64, ROWS>::zeros();
    for (j, w) in [wa, wb].into_iter().enumerate() {
        let row = ROW_LOADS + 6 * j;
        reference.fixed_rows_mut::<3>(row).copy_from(&(f0 * w));
        reference
            .fixed_rows_mut::<3>(row + 3)
            .copy_from(&((kin.levers[j].cross(&f0) + m0) * w));
    }
    reference
        .fixed_rows_mut::<4>(ROW_LAG)
        .copy_from(&SVector::<f64, 4>::from(rates0));
    reference.fixed_rows_mut::<3>(ROW_FORCE).copy_from(&f0);
    reference.fixed_rows_mut::<3>(ROW_MOMENT).copy_from(&m0);
    reference[ROW_CIRCULATORY] = load0.circulatory_lift;
    reference[ROW_GUST_LIFT] = load0.gust_lift;
    reference[ROW_APPARENT] = load0.apparent_force;
    reference[ROW_INCIDENCE] = load0.incidence;
    reference[ROW_GUST_ANGLE] = load0.gust_angle;
    reference
}

fn skew(v: &V3) -> Matrix3<f64> {
    v.cross_matrix()
}

fn unit(i: usize) -> Row {
    let mut r = Row::zeros();
    r[i] = 1.0;
    r
}

/// Places `m` (3×3) at column `col` of a 3-row block.
fn put(b: &mut Block3, col: usize, m: &Matrix3<f64>) {
    b.fixed_view_mut::<3, 3>(0, col).copy_from(m);
}
