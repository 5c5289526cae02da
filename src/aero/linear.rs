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

use nalgebra::{DMatrix, DVector, SMatrix, SVector, Vector3, Vector6};

use super::flow::FlightCondition;
use super::indicial::LAG_STATES_PER_STRIP;
use super::linear_mirror::{StripMirror, mirror_node_load};
use super::motion::log_so3;
use super::strip_block::*;
use super::strips::{AeroStrip, AeroStrips};
use super::unsteady::{AeroLoads, AeroOptions, AeroState, StripLoad, strip_inputs};

type V3 = Vector3<f64>;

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
