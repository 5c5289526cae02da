//! The linear mode of the strip aerodynamics: the exact first-order expansion of the nonlinear
//! strip loads ([`super::unsteady`]) about the jig at rest, free stream V·ŵ, reference control
//! deflections and lag states in equilibrium (DESIGN §1: no separate linear code path — the
//! reference values come from the nonlinear evaluation and the operator is its Jacobian).
//!
//! Per strip the expansion is one block `out = reference + B·y` with the inputs
//! y = [δx_A, δθ_A, δx_B, δθ_B | v_A, ω_A, v_B, ω_B | a_A, ω̇_A, a_B, ω̇_B | δz₁, δz₂, δg₁, δg₂ |
//! gust at the leading edge | δ control] (δx = x − X, δθ = log R: spatial rotation vector) and
//! the outputs [F_A, M_A, F_B, M_B | ż₁, ż₂, ġ₁, ġ₂ | F, M at the aerodynamic centre | circulatory
//! lift, gust lift, apparent-mass force, α_in, α_g]. The lag rates do not depend on
//! accelerations. The terms of the reference load turning with the section and its lever arms
//! (follower terms) are included, so B is exactly what central differences of the nonlinear
//! evaluation give.

use nalgebra::{DMatrix, DVector, Matrix3, SMatrix, SVector, Vector3, Vector6};

use super::flow::FlightCondition;
use super::indicial::{KUSSNER, LAG_STATES_PER_STRIP, WAGNER};
use super::linear_mirror::{StripMirror, mirror_node_load};
use super::motion::{kinematics, log_so3};
use super::node_motion::NodeMotion;
use super::strip_block::*;
use super::strips::{AeroStrip, AeroStrips, ChordPoint};
use super::unsteady::{
    AeroLoads, AeroOptions, AeroState, StripInputs, StripLoad, strip_inputs, strip_loads,
};

type V3 = Vector3<f64>;
type Row = SMatrix<f64, 1, COLS>;
type Block3 = SMatrix<f64, 3, COLS>;

/// Dense aerodynamic matrices of a whole model for eigenvalue analysis (small models; 6 rows
/// and columns per node in flat node order, 4 lag states and 3 gust components per strip):
/// f = f₀ + K δq + C q̇ + M q̈ + E δz + G g + D δu, ż = ż₀ + A_q δq + A_v q̇ + A_z δz + A_g g + A_u δu,
/// with δz = z − z₀ and δu the control deflections from the reference.
#[derive(Debug, Clone, PartialEq)]
pub struct DenseAeroOperator {
    /// f₀: nodal loads at the expansion point.
    pub reference_loads: DVector<f64>,
    /// ż₀: lag rates at the expansion point (zero: the lag states are in equilibrium).
    pub reference_lag_rates: DVector<f64>,
    /// z₀: lag states of the expansion point.
    pub reference_lag_states: DVector<f64>,
    /// K = ∂f/∂(δx, δθ) (aerodynamic stiffness; the structure sees −K).
    pub stiffness: DMatrix<f64>,
    /// C = ∂f/∂(v, ω).
    pub damping: DMatrix<f64>,
    /// M = ∂f/∂(a, ω̇) (apparent mass).
    pub mass: DMatrix<f64>,
    pub lag: DMatrix<f64>,
    pub gust: DMatrix<f64>,
    pub control: DMatrix<f64>,
    pub lag_displacement: DMatrix<f64>,
    pub lag_velocity: DMatrix<f64>,
    pub lag_lag: DMatrix<f64>,
    pub lag_gust: DMatrix<f64>,
    pub lag_control: DMatrix<f64>,
}

/// The linear operator of all strips.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearAero {
    blocks: Vec<StripBlock>,
    /// Per strip the rows a time step needs — nodal loads, α_in, α_g — contiguous.
    compact: Vec<CompactBlock>,
    /// The strips' mirror images, when every block is the mirror of its image's.
    mirror: Option<StripMirror>,
    controls: usize,
    nodes: usize,
}

impl LinearAero {
    pub(crate) fn new(
        strips: &AeroStrips,
        flight: &FlightCondition,
        options: &AeroOptions,
        controls: &[f64],
    ) -> Self {
        let jig = strips.jig_motion();
        let blocks: Vec<StripBlock> = strips
            .strips()
            .iter()
            .map(|s| {
                let control = s.control.map_or(0.0, |c| controls[c.variable]);
                strip_block(s, &jig, flight, options, control)
            })
            .collect();
        let compact = blocks.iter().map(CompactBlock::new).collect();
        let mirror = StripMirror::of(strips, &blocks);
        LinearAero {
            blocks,
            compact,
            mirror,
            controls: controls.len(),
            nodes: strips.node_count(),
        }
    }

    pub fn blocks(&self) -> &[StripBlock] {
        &self.blocks
    }

    /// The strips' mirror images about the x–z plane, if the operator is mirror-symmetric.
    pub fn mirror(&self) -> Option<&StripMirror> {
        self.mirror.as_ref()
    }

    /// Lag states of the expansion point, strip after strip.
    pub fn reference_lag_states(&self) -> Vec<f64> {
        self.blocks.iter().flat_map(|b| b.reference_lag).collect()
    }

    /// The blocks assembled into dense matrices.
    pub fn assemble(&self) -> DenseAeroOperator {
        let (n, s, c) = (
            6 * self.nodes,
            LAG_STATES_PER_STRIP * self.blocks.len(),
            self.controls,
        );
        let g = 3 * self.blocks.len();
        let z = |r, c| DMatrix::zeros(r, c);
        let mut d = DenseAeroOperator {
            reference_loads: DVector::zeros(n),
            reference_lag_rates: DVector::zeros(s),
            reference_lag_states: DVector::zeros(s),
            stiffness: z(n, n),
            damping: z(n, n),
            mass: z(n, n),
            lag: z(n, s),
            gust: z(n, g),
            control: z(n, c),
            lag_displacement: z(s, n),
            lag_velocity: z(s, n),
            lag_lag: z(s, s),
            lag_gust: z(s, g),
            lag_control: z(s, c),
        };
        for (k, b) in self.blocks.iter().enumerate() {
            let m = &b.matrix;
            let node_rows = |i: usize| 6 * b.nodes[i / 6] + i % 6;
            for i in 0..12 {
                let r = node_rows(i);
                d.reference_loads[r] += b.reference[ROW_LOADS + i];
                for j in 0..12 {
                    let col = node_rows(j);
                    d.stiffness[(r, col)] += m[(ROW_LOADS + i, COL_DISPLACEMENT + j)];
                    d.damping[(r, col)] += m[(ROW_LOADS + i, COL_VELOCITY + j)];
                    d.mass[(r, col)] += m[(ROW_LOADS + i, COL_ACCELERATION + j)];
                }
                for j in 0..4 {
                    d.lag[(r, 4 * k + j)] += m[(ROW_LOADS + i, COL_LAG + j)];
                }
                for j in 0..3 {
                    d.gust[(r, 3 * k + j)] += m[(ROW_LOADS + i, COL_GUST + j)];
                }
                if let Some(u) = b.control {
                    d.control[(r, u)] += m[(ROW_LOADS + i, COL_CONTROL)];
                }
            }
            for i in 0..4 {
                let r = 4 * k + i;
                d.reference_lag_rates[r] = b.reference[ROW_LAG + i];
                d.reference_lag_states[r] = b.reference_lag[i];
                for j in 0..12 {
                    let col = node_rows(j);
                    d.lag_displacement[(r, col)] += m[(ROW_LAG + i, COL_DISPLACEMENT + j)];
                    d.lag_velocity[(r, col)] += m[(ROW_LAG + i, COL_VELOCITY + j)];
                }
                for j in 0..4 {
                    d.lag_lag[(r, 4 * k + j)] = m[(ROW_LAG + i, COL_LAG + j)];
                }
                for j in 0..3 {
                    d.lag_gust[(r, 3 * k + j)] = m[(ROW_LAG + i, COL_GUST + j)];
                }
                if let Some(u) = b.control {
                    d.lag_control[(r, u)] = m[(ROW_LAG + i, COL_CONTROL)];
                }
            }
        }
        d
    }

    /// The linear-mode loads of a checked state: per strip out = reference + B·y.
    pub(crate) fn evaluate(&self, strips: &AeroStrips, state: &AeroState) -> AeroLoads {
        let n = self.blocks.len();
        let mut out = AeroLoads {
            nodal: vec![Vector6::zeros(); self.nodes],
            lag_rates: Vec::with_capacity(LAG_STATES_PER_STRIP * n),
            strips: Vec::with_capacity(n),
        };
        let jig = strips.jig_positions();
        for (k, (b, s)) in self.blocks.iter().zip(strips.strips()).enumerate() {
            let y = block_inputs(b, s, k, jig, state);
            let mut o = b.reference;
            o.gemv(1.0, &b.matrix, &y, 1.0);
            for (j, &node) in b.nodes.iter().enumerate() {
                out.nodal[node] += o.fixed_rows::<6>(ROW_LOADS + 6 * j);
            }
            out.lag_rates
                .extend_from_slice(o.fixed_rows::<4>(ROW_LAG).as_slice());
            out.strips.push(StripLoad {
                point: s.reference_point(),
                force: o.fixed_rows::<3>(ROW_FORCE).into_owned(),
                moment: o.fixed_rows::<3>(ROW_MOMENT).into_owned(),
                circulatory_lift: o[ROW_CIRCULATORY],
                gust_lift: o[ROW_GUST_LIFT],
                apparent_force: o[ROW_APPARENT],
                incidence: o[ROW_INCIDENCE],
                gust_angle: o[ROW_GUST_ANGLE],
                airspeed: b.reference_airspeed,
                lift_direction: s.normal,
            });
        }
        out
    }

    /// Only the rows α_in and α_g of [`LinearAero::evaluate`] (the targets of the lag states),
    /// per strip, of a checked state. On a mirror-symmetric state (`symmetric`) one strip of
    /// each mirror pair is evaluated and its image has the same targets.
    pub(crate) fn lag_targets(
        &self,
        strips: &AeroStrips,
        state: &AeroState,
        symmetric: bool,
    ) -> Vec<[f64; 2]> {
        let jig = strips.jig_positions();
        let mirror = self.mirror.as_ref().filter(|_| symmetric);
        let mut targets = vec![[0.0; 2]; self.blocks.len()];
        let parts = self.blocks.iter().zip(&self.compact).zip(strips.strips());
        for (k, ((b, c), s)) in parts.enumerate() {
            if mirror.is_some_and(|m| !m.is_representative(k)) {
                continue;
            }
            let y = block_inputs(b, s, k, jig, state);
            targets[k] = c.targets_at(&y);
            if let Some(m) = mirror {
                targets[m.image(k)] = targets[k];
            }
        }
        targets
    }

    /// The nodal loads at the end of a time step, with the lag states advanced in the same
    /// pass: per strip the targets [α_in, α_g] at the lags of `state`, `advance(k, targets)`
    /// returns the new lags z′, and the loads are those at z′ (the targets do not depend on
    /// the lags). Returns the loads and the targets. On a mirror-symmetric state (`symmetric`)
    /// one strip of each mirror pair is evaluated; its image's loads are their mirror image
    /// and its image has the same targets and new lags (the caller copies them).
    pub(crate) fn loads_advancing_lags(
        &self,
        strips: &AeroStrips,
        state: &AeroState,
        symmetric: bool,
        advance: &mut dyn FnMut(usize, [f64; 2]) -> [f64; 4],
    ) -> (Vec<Vector6<f64>>, Vec<[f64; 2]>) {
        let jig = strips.jig_positions();
        let mirror = self.mirror.as_ref().filter(|_| symmetric);
        let mut nodal = vec![Vector6::zeros(); self.nodes];
        let mut targets = vec![[0.0; 2]; self.blocks.len()];
        let parts = self.blocks.iter().zip(&self.compact).zip(strips.strips());
        for (k, ((b, c), s)) in parts.enumerate() {
            if mirror.is_some_and(|m| !m.is_representative(k)) {
                continue;
            }
            let mut y = block_inputs(b, s, k, jig, state);
            let t = c.targets_at(&y);
            let lag = advance(k, t);
            for (w, z) in lag.iter().enumerate() {
                y[COL_LAG + w] = z - b.reference_lag[w];
            }
            // In place: a product of the by-value blocks would copy them first.
            let mut o = c.loads_reference;
            o.gemv(1.0, &c.loads, &y, 1.0);
            targets[k] = t;
            for (j, &node) in b.nodes.iter().enumerate() {
                nodal[node] += o.fixed_rows::<6>(6 * j);
            }
            if let Some(i) = mirror.map(|m| m.image(k)).filter(|&i| i != k) {
                targets[i] = t;
                for (j, &node) in self.blocks[i].nodes.iter().enumerate() {
                    nodal[node] += mirror_node_load(&o.fixed_rows::<6>(6 * j).into_owned());
                }
            }
        }
        (nodal, targets)
    }
}

/// The rows of a strip block one time step needs.
#[derive(Debug, Clone, PartialEq)]
struct CompactBlock {
    loads: SMatrix<f64, 12, COLS>,
    loads_reference: SVector<f64, 12>,
    /// Rows α_in, α_g.
    targets: SMatrix<f64, 2, COLS>,
    targets_reference: SVector<f64, 2>,
}

impl CompactBlock {
    /// [α_in, α_g] at the inputs y.
    fn targets_at(&self, y: &SVector<f64, COLS>) -> [f64; 2] {
        let mut t = self.targets_reference;
        t.gemv(1.0, &self.targets, y, 1.0);
        [t[0], t[1]]
    }

    fn new(b: &StripBlock) -> Self {
        let rows = [ROW_INCIDENCE, ROW_GUST_ANGLE];
        CompactBlock {
            loads: b.matrix.fixed_rows::<12>(ROW_LOADS).into_owned(),
            loads_reference: b.reference.fixed_rows::<12>(ROW_LOADS).into_owned(),
            targets: SMatrix::from_fn(|i, j| b.matrix[(rows[i], j)]),
            targets_reference: SVector::from_fn(|i, _| b.reference[rows[i]]),
        }
    }
}

/// The input vector y of strip `k` (layout in the module documentation).
fn block_inputs(
    b: &StripBlock,
    s: &AeroStrip,
    k: usize,
    jig: &[V3],
    state: &AeroState,
) -> SVector<f64, COLS> {
    let inputs = strip_inputs(s, k, state);
    let mut y = SVector::<f64, COLS>::zeros();
    for (j, &node) in b.nodes.iter().enumerate() {
        let m = &state.nodes[node];
        let a = state.accelerations.map(|a| a[node]).unwrap_or_default();
        let theta = state
            .rotation_vectors
            .map_or_else(|| log_so3(&m.r), |r| r[node]);
        let blocks = [
            (COL_DISPLACEMENT, m.x - jig[node], theta),
            (COL_VELOCITY, m.v, m.omega),
            (COL_ACCELERATION, a.linear, a.angular),
        ];
        for (col, lin, ang) in blocks {
            y.fixed_rows_mut::<3>(col + 6 * j).copy_from(&lin);
            y.fixed_rows_mut::<3>(col + 6 * j + 3).copy_from(&ang);
        }
    }
    for i in 0..4 {
        y[COL_LAG + i] = inputs.lag[i] - b.reference_lag[i];
    }
    y.fixed_rows_mut::<3>(COL_GUST).copy_from(&inputs.gust);
    y[COL_CONTROL] = inputs.control - b.reference_control;
    y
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

/// The Jacobian of [`strip_loads`] and of the transfer at the jig at rest (derivation in the
/// module documentation of [`super::unsteady`]; first-order terms only, all of them).
fn strip_block(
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

    let at = &s.attachment;
    let [wa, wb] = at.weights();
    let d = |p: ChordPoint, j: usize| at.offset(p, j);
    let id = Matrix3::identity();
    let (ec, es, en) = (s.chordwise, s.spanwise, s.normal);

    let mut theta = Block3::zeros();
    put(&mut theta, COL_DISPLACEMENT + 3, &(id * wa));
    put(&mut theta, COL_DISPLACEMENT + 9, &(id * wb));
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
    let v34 = point_block(COL_VELOCITY, ChordPoint::ThreeQuarterChord);
    let a_mid = point_block(COL_ACCELERATION, ChordPoint::MidChord);
    let omega = angular_block(COL_VELOCITY);
    let omega_dot = angular_block(COL_ACCELERATION);

    let u0 = flight.wind() * flight.airspeed;
    let (uc, un) = (u0.dot(&ec), u0.dot(&en));
    let v = uc.hypot(un);
    let du_c = -ec.transpose() * v34 + ec.cross(&u0).transpose() * theta;
    let du_n = -en.transpose() * v34 + en.cross(&u0).transpose() * theta;
    let d_alpha = (du_n * uc - du_c * un) / (v * v);
    let d_speed = (du_c * uc + du_n * un) / v;
    let (tau, cm_delta) = s
        .control
        .map_or((0.0, 0.0), |c| (c.effectiveness, c.moment_slope));
    let d_incidence = d_alpha + unit(COL_CONTROL) * tau;
    let mut d_gust_angle = Row::zeros();
    d_gust_angle
        .fixed_view_mut::<1, 3>(0, COL_GUST)
        .copy_from(&((en * uc - ec * un) / (v * v)).transpose());

    let slope = s.lift_slope();
    let (a, k) = (WAGNER.amplitudes, KUSSNER.amplitudes);
    let d_cl_circ =
        (d_incidence * WAGNER.direct() + unit(COL_LAG) * a[0] + unit(COL_LAG + 1) * a[1]) * slope;
    let d_cl_gust =
        (d_gust_angle * KUSSNER.direct() + unit(COL_LAG + 2) * k[0] + unit(COL_LAG + 3) * k[1])
            * slope;
    let cw = s.chord * s.width;
    let qcw = 0.5 * flight.density * v * v * cw;
    let d_qcw = d_speed * (flight.density * v * cw);
    let (lc0, lg0) = (load0.circulatory_lift, load0.gust_lift);
    let d_lc = d_qcw * (lc0 / qcw) + d_cl_circ * qcw;
    let d_lg = d_qcw * (lg0 / qcw) + d_cl_gust * qcw;
    let d_cos = du_c / v - d_speed * (uc / (v * v));
    let d_sin = du_n / v - d_speed * (un / (v * v));
    let rot = |e: &V3| -skew(e) * theta;
    let d_lift_dir = en * d_cos - ec * d_sin + rot(&en) * (uc / v) - rot(&ec) * (un / v);
    let d_wind_dir = ec * d_cos + en * d_sin + rot(&ec) * (uc / v) + rot(&en) * (un / v);
    let lift_dir0 = (en * uc - ec * un) / v;
    let wind_dir0 = (ec * uc + en * un) / v;
    let cd = options.drag_coefficient;
    let mut d_force = lift_dir0 * (d_lc + d_lg)
        + d_lift_dir * (lc0 + lg0)
        + wind_dir0 * (d_qcw * cd)
        + d_wind_dir * (qcw * cd);

    let b = 0.5 * s.chord;
    let mass = std::f64::consts::PI * flight.density * b * b * s.width;
    let d_f_mass = -(en.transpose() * a_mid) * mass;
    let d_f_rate = (es.transpose() * omega) * (mass * v);
    d_force += en * (d_f_mass + d_f_rate);
    let cm0 = s.cm0 + cm_delta * control;
    let arm = |p: ChordPoint| s.point(p) - s.reference_point();
    let d_moment = es * (d_qcw * (s.chord * cm0) + unit(COL_CONTROL) * (qcw * s.chord * cm_delta))
        + rot(&es) * (qcw * s.chord * cm0)
        - es * (es.transpose() * omega_dot) * (mass * b * b / 8.0)
        + skew(&arm(ChordPoint::MidChord)) * en * d_f_mass
        + skew(&arm(ChordPoint::ThreeQuarterChord)) * en * d_f_rate;

    let mut matrix = SMatrix::<f64, ROWS, COLS>::zeros();
    let (f0, m0) = (load0.force, load0.moment);
    let q = ChordPoint::QuarterChord;
    for (j, w) in [wa, wb].into_iter().enumerate() {
        let row = ROW_LOADS + 6 * j;
        let lever = skew(&d(q, j));
        matrix.fixed_rows_mut::<3>(row).copy_from(&(d_force * w));
        matrix
            .fixed_rows_mut::<3>(row + 3)
            .copy_from(&((lever * d_force + d_moment) * w));
        let follower = skew(&f0) * lever * w;
        let col = COL_DISPLACEMENT + 6 * j + 3;
        let mut view = matrix.fixed_view_mut::<3, 3>(row + 3, col);
        view += follower;
    }
    let rate = v / b;
    let lag_rows = [
        (
            WAGNER.exponents[0],
            d_incidence,
            load0.incidence,
            inputs.lag[0],
            COL_LAG,
        ),
        (
            WAGNER.exponents[1],
            d_incidence,
            load0.incidence,
            inputs.lag[1],
            COL_LAG + 1,
        ),
        (
            KUSSNER.exponents[0],
            d_gust_angle,
            load0.gust_angle,
            inputs.lag[2],
            COL_LAG + 2,
        ),
        (
            KUSSNER.exponents[1],
            d_gust_angle,
            load0.gust_angle,
            inputs.lag[3],
            COL_LAG + 3,
        ),
    ];
    for (i, (exponent, d_input, input0, state0, col)) in lag_rows.into_iter().enumerate() {
        let r = (d_speed * ((input0 - state0) / b) + (d_input - unit(col)) * rate)
            * (exponent * s.lag_rate_scale);
        matrix.fixed_rows_mut::<1>(ROW_LAG + i).copy_from(&r);
    }
    matrix.fixed_rows_mut::<3>(ROW_FORCE).copy_from(&d_force);
    matrix.fixed_rows_mut::<3>(ROW_MOMENT).copy_from(&d_moment);
    let scalars = [
        (ROW_CIRCULATORY, d_lc),
        (ROW_GUST_LIFT, d_lg),
        (ROW_APPARENT, d_f_mass + d_f_rate),
        (ROW_INCIDENCE, d_incidence),
        (ROW_GUST_ANGLE, d_gust_angle),
    ];
    for (r, row) in scalars {
        matrix.fixed_rows_mut::<1>(r).copy_from(&row);
    }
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
    reference[ROW_CIRCULATORY] = lc0;
    reference[ROW_GUST_LIFT] = lg0;
    reference[ROW_APPARENT] = load0.apparent_force;
    reference[ROW_INCIDENCE] = load0.incidence;
    reference[ROW_GUST_ANGLE] = load0.gust_angle;
    StripBlock {
        nodes: at.nodes,
        control: s.control.map(|c| c.variable),
        matrix,
        reference,
        reference_lag: inputs.lag,
        reference_control: control,
        reference_airspeed: v,
    }
}
