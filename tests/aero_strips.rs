//! Aerodynamic strips of the reference aircraft GBJ (docs/reference-aircraft.md): geometry and
//! attachment, exact load transfer (paper Eq. 39–40), virtual-work consistency, left/right
//! symmetry, the linear mode as the exact linearisation of the nonlinear one, and large-angle
//! kinematics.

use flexloads::aero::strip_block::{COL_CONTROL, ROW_LOADS};
use flexloads::aero::{
    AeroOptions, AeroState, AeroStrips, ChordPoint, FlightCondition, GustDirection, GustEncounter,
    GustProfile, GustSign, Kinematics, NodeAcceleration, NodeMotion, StripAero, VlmOptions,
    solve_model,
};
use flexloads::model::{ComponentKind, ValidatedModel};
use flexloads::reference::gbj;
use nalgebra::{DMatrix, Matrix3, Rotation3, Vector3, Vector6};

type V3 = Vector3<f64>;

fn model() -> ValidatedModel {
    gbj(1).validate().unwrap_or_else(|e| panic!("{e}"))
}

fn strips(model: &ValidatedModel) -> AeroStrips {
    AeroStrips::from_model(model).unwrap_or_else(|e| panic!("{e}"))
}

/// Cruise-like condition: ρ = 0.4 kg/m³, V = 200 m/s.
const FLIGHT: FlightCondition = FlightCondition {
    density: 0.4,
    airspeed: 200.0,
    attitude: 0.0,
};

/// Deterministic uniform numbers in [−1, 1) (xorshift64*).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        2.0 * (bits as f64 / (1u64 << 53) as f64) - 1.0
    }
    fn vector(&mut self, scale: f64) -> V3 {
        V3::new(self.next(), self.next(), self.next()) * scale
    }
}

fn rotation(theta: V3) -> Matrix3<f64> {
    Rotation3::new(theta).into_inner()
}

/// Every node displaced, rotated and moving at random.
fn deformed(strips: &AeroStrips, rng: &mut Random) -> Vec<NodeMotion> {
    strips
        .jig_positions()
        .iter()
        .map(|&x| NodeMotion {
            x: x + rng.vector(0.5),
            r: rotation(rng.vector(0.3)),
            v: rng.vector(5.0),
            omega: rng.vector(0.5),
        })
        .collect()
}

fn relative(a: f64, scale: f64) -> f64 {
    a.abs() / scale.max(1e-300)
}

/// 10 + 10 wing, 4 VTP and 4 + 4 HTP intervals; wing strips cover the wing planform area
/// 94.25 m² (docs/reference-aircraft.md) in x–y projection, the HTP 2·4.6·(2.6 + 1.1)/2 m² and the
/// VTP 4.9·(4.2 + 2.8)/2 m²; normals oriented like the VLM's; attachments on own beams.
#[test]
fn gbj_strip_geometry_and_attachment() {
    let model = model();
    let s = strips(&model);
    assert_eq!(s.len(), 32);
    assert_eq!(
        strips(&gbj(3).validate().unwrap_or_else(|e| panic!("{e}"))).len(),
        96
    );
    assert_eq!(s.controls(), ["htp_incidence".to_string()]);
    let area = |kind: ComponentKind, projected: bool| -> f64 {
        s.strips()
            .iter()
            .filter(|st| st.kind == kind)
            .map(|st| {
                if projected {
                    st.area * st.normal.z.abs()
                } else {
                    st.area
                }
            })
            .sum()
    };
    let wing = area(ComponentKind::Wing, true);
    println!("wing strip area (x–y projection) {wing:.12} m²");
    assert!(relative(wing - 94.25, 94.25) < 1e-12);
    let planform = model.model().wing_planform().map_or(0.0, |p| p.area);
    assert!(relative(wing - planform, planform) < 1e-12);
    assert!(relative(area(ComponentKind::HorizontalTail, false) - 17.02, 17.02) < 1e-12);
    assert!(relative(area(ComponentKind::VerticalTail, false) - 17.15, 17.15) < 1e-12);
    let topo = model.topology();
    for st in s.strips() {
        match st.kind {
            ComponentKind::VerticalTail => assert!((st.normal - V3::y()).norm() < 1e-12),
            _ => assert!(st.normal.z > 0.99),
        }
        let axes = st.axes();
        assert!((axes.determinant() - 1.0).abs() < 1e-12);
        assert!((st.chordwise - V3::x()).norm() == 0.0);
        let at = &st.attachment;
        assert_eq!(topo.elements[at.element].component, st.component);
        assert!((0.0..=1.0).contains(&at.xi));
        let ac = st.reference_point();
        let qc = st.leading_edge + V3::x() * (0.25 * st.chord);
        assert!((ac - qc).norm() < 1e-12);
        for end in 0..2 {
            let x = topo.nodes[at.nodes[end]].position;
            let d = at.offset(ChordPoint::ThreeQuarterChord, end);
            assert!((x + d - st.point(ChordPoint::ThreeQuarterChord)).norm() < 1e-12);
        }
        if st.kind == ComponentKind::HorizontalTail {
            let c = st
                .control
                .unwrap_or_else(|| panic!("HTP strip without control"));
            assert_eq!((c.effectiveness, c.moment_slope), (1.0, 0.0));
        }
    }
    let vlm = solve_model(&model, &VlmOptions::default(), None).unwrap_or_else(|e| panic!("{e}"));
    let factors = s
        .vlm_lift_slope_factors(&vlm)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(factors.iter().all(|f| *f > 0.2 && *f < 1.3), "{factors:?}");
    let mut scaled = s.clone();
    scaled
        .set_lift_slope_factors(&factors)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(scaled.set_lift_slope_factors(&factors[1..]).is_err());

    let aero = StripAero::new(s.clone(), FLIGHT, AeroOptions::default(), &[])
        .unwrap_or_else(|e| panic!("{e}"));
    let profile = GustProfile::new(10.0, 30.0, GustDirection::Vertical, GustSign::Up)
        .unwrap_or_else(|e| panic!("{e}"));
    let encounter =
        GustEncounter::new(profile, FLIGHT.airspeed, 5.0).unwrap_or_else(|e| panic!("{e}"));
    let t = 0.1;
    let gust = aero
        .gust_at_leading_edges(Kinematics::Linear, &s.jig_motion(), &encounter, t)
        .unwrap_or_else(|e| panic!("{e}"));
    for (g, st) in gust.iter().zip(s.strips()) {
        let expected = profile.velocity(FLIGHT.airspeed * t - (st.leading_edge.x - 5.0));
        assert_eq!(*g, V3::z() * expected);
    }
}

/// Σ nodal forces = Σ strip forces and Σ nodal moments about the origin = Σ (p × F + M) to
/// 1e-12 relative, in the jig and in a randomly deformed configuration.
#[test]
fn load_transfer_preserves_force_and_moment() {
    let s = strips(&model());
    let mut rng = Random(0x9e37_79b9_7f4a_7c15);
    for configuration in [s.jig_motion(), deformed(&s, &mut rng)] {
        let mut loads = vec![Vector6::zeros(); s.node_count()];
        let (mut force, mut moment) = (V3::zeros(), V3::zeros());
        for _ in 0..40 {
            let k = ((rng.next() + 1.0) * 0.5 * s.len() as f64) as usize % s.len();
            let (f, m) = (rng.vector(1e4), rng.vector(3e4));
            s.transfer_load(k, &configuration, f, m, &mut loads)
                .unwrap_or_else(|e| panic!("{e}"));
            let p = s
                .strip_kinematics(k, &configuration, None)
                .unwrap_or_else(|e| panic!("{e}"))
                .point(ChordPoint::QuarterChord);
            force += f;
            moment += p.cross(&f) + m;
        }
        let (mut nf, mut nm) = (V3::zeros(), V3::zeros());
        for (l, n) in loads.iter().zip(&configuration) {
            let (f, m) = (
                l.fixed_rows::<3>(0).into_owned(),
                l.fixed_rows::<3>(3).into_owned(),
            );
            nf += f;
            nm += n.x.cross(&f) + m;
        }
        let ef = relative((nf - force).norm(), force.norm());
        let em = relative((nm - moment).norm(), moment.norm());
        println!("resultant errors: force {ef:.1e}, moment {em:.1e}");
        assert!(ef < 1e-12 && em < 1e-12, "{ef:e} {em:e}");
    }
}

/// The nodal loads do the same virtual work as the strip loads on the interpolated motion:
/// Σ F·ṗ + M·ω_s = Σ_i F_i·v_i + M_i·ω_i (the transfer is the transpose of the interpolation).
#[test]
fn load_transfer_is_virtual_work_consistent() {
    let s = strips(&model());
    let mut rng = Random(12345);
    let nodes = deformed(&s, &mut rng);
    let mut loads = vec![Vector6::zeros(); s.node_count()];
    let mut strip_work = 0.0;
    for k in 0..s.len() {
        let (f, m) = (rng.vector(1e4), rng.vector(3e4));
        s.transfer_load(k, &nodes, f, m, &mut loads)
            .unwrap_or_else(|e| panic!("{e}"));
        let kin = s
            .strip_kinematics(k, &nodes, None)
            .unwrap_or_else(|e| panic!("{e}"));
        strip_work += f.dot(&kin.velocity(ChordPoint::QuarterChord)) + m.dot(&kin.angular_velocity);
    }
    let nodal_work = flexloads::aero::nodal_power(&loads, &nodes);
    let scale: f64 = loads
        .iter()
        .zip(&nodes)
        .map(|(l, n)| {
            l.fixed_rows::<3>(0).norm() * n.v.norm() + l.fixed_rows::<3>(3).norm() * n.omega.norm()
        })
        .sum();
    let e = relative(nodal_work - strip_work, scale);
    println!("virtual work: strips {strip_work:.9e}, nodes {nodal_work:.9e}, error {e:.1e}");
    assert!(e < 1e-12);
}

/// Mirror pairs of nodes: right/left components swapped, the others onto themselves.
fn mirror_nodes(model: &ValidatedModel) -> Vec<usize> {
    let topo = model.topology();
    let components = &model.model().components;
    let index = |name: &str| components.iter().position(|c| c.name == name);
    topo.nodes
        .iter()
        .map(|n| {
            let name = &components[n.component].name;
            let partner = if let Some(base) = name.strip_suffix("_right") {
                index(&format!("{base}_left"))
            } else if let Some(base) = name.strip_suffix("_left") {
                index(&format!("{base}_right"))
            } else {
                Some(n.component)
            };
            topo.node_index(partner.unwrap_or(n.component), n.local)
        })
        .collect()
}

/// The symmetric aircraft in a symmetric state (jig at rest, HTP incidence, vertical gust at
/// every leading edge) carries mirror-image nodal loads: F ↦ (F_x, −F_y, F_z),
/// M ↦ (−M_x, M_y, −M_z), both modes, to 1e-12 of the largest load.
#[test]
fn left_right_symmetry() {
    let model = model();
    let s = strips(&model);
    let mirror = mirror_nodes(&model);
    let aero = StripAero::new(s.clone(), FLIGHT, AeroOptions::default(), &[0.01])
        .unwrap_or_else(|e| panic!("{e}"));
    let nodes = s.jig_motion();
    let gust: Vec<V3> = s
        .strips()
        .iter()
        .map(|st| V3::z() * (0.1 * st.leading_edge.x))
        .collect();
    let lag: Vec<f64> = (0..aero.lag_state_count())
        .map(|i| match s.strips()[i / 4].kind {
            ComponentKind::VerticalTail => 0.0,
            _ => 0.01 * (i % 4) as f64,
        })
        .collect();
    for mode in [Kinematics::Nonlinear, Kinematics::Linear] {
        let state = AeroState {
            nodes: &nodes,
            accelerations: None,
            lag: &lag,
            gust: &gust,
            controls: &[-0.02],
            rotation_vectors: None,
        };
        let loads = aero
            .evaluate(mode, &state)
            .unwrap_or_else(|e| panic!("{e}"))
            .nodal;
        let flip = Vector6::new(1.0, -1.0, 1.0, -1.0, 1.0, -1.0);
        let scale = loads.iter().map(|l| l.amax()).fold(0.0, f64::max);
        let worst = (0..loads.len())
            .map(|i| (loads[mirror[i]] - loads[i].component_mul(&flip)).amax())
            .fold(0.0, f64::max);
        println!(
            "{mode:?}: mirror error {:.1e} of {scale:.3e}",
            worst / scale
        );
        assert!(scale > 1e3 && worst <= 1e-12 * scale, "{mode:?}: {worst:e}");
    }
}

/// Central differences of the nonlinear evaluation about the jig (node displacements and
/// rotations, velocities, accelerations, lag states, gust, control) against the linear
/// operator: max |ΔFD − J| / max |J| per matrix below 1e-6 (the linearisation check).
#[test]
fn linear_operator_is_the_linearisation_of_the_nonlinear_evaluation() {
    let s = strips(&model());
    let options = AeroOptions {
        drag_coefficient: 0.01,
    };
    let aero =
        StripAero::new(s.clone(), FLIGHT, options, &[0.03]).unwrap_or_else(|e| panic!("{e}"));
    let op = aero.linear().assemble();
    let (nn, ns) = (6 * s.node_count(), aero.lag_state_count());
    let jig = s.jig_motion();
    let lag0 = aero.reference_lag_states();
    let gust0 = vec![V3::zeros(); s.len()];
    let eval =
        |nodes: &[NodeMotion], acc: &[NodeAcceleration], lag: &[f64], gust: &[V3], u: f64| {
            let state = AeroState {
                nodes,
                accelerations: Some(acc),
                lag,
                gust,
                controls: &[u],
                rotation_vectors: None,
            };
            let l = aero
                .evaluate(Kinematics::Nonlinear, &state)
                .unwrap_or_else(|e| panic!("{e}"));
            let mut out: Vec<f64> = l
                .nodal
                .iter()
                .flat_map(|v| v.iter().copied().collect::<Vec<_>>())
                .collect();
            out.extend(l.lag_rates);
            out
        };
    let acc0 = vec![NodeAcceleration::default(); s.node_count()];
    let base = eval(&jig, &acc0, &lag0, &gust0, 0.03);
    let reference: Vec<f64> = op
        .reference_loads
        .iter()
        .chain(op.reference_lag_rates.iter())
        .copied()
        .collect();
    let lin_ref = {
        let state = AeroState {
            nodes: &jig,
            accelerations: None,
            lag: &lag0,
            gust: &gust0,
            controls: &[0.03],
            rotation_vectors: None,
        };
        let l = aero
            .evaluate(Kinematics::Linear, &state)
            .unwrap_or_else(|e| panic!("{e}"));
        l.nodal
            .iter()
            .flat_map(|v| v.iter().copied().collect::<Vec<_>>())
            .chain(l.lag_rates)
            .collect::<Vec<_>>()
    };
    for i in 0..base.len() {
        assert!((base[i] - reference[i]).abs() <= 1e-12 * (1.0 + base[i].abs()));
        assert!((lin_ref[i] - reference[i]).abs() <= 1e-12 * (1.0 + base[i].abs()));
    }
    let columns = |count: usize, h: f64, perturb: &dyn Fn(usize, f64) -> Vec<f64>| {
        let mut m = DMatrix::zeros(nn + ns, count);
        for j in 0..count {
            let (plus, minus) = (perturb(j, h), perturb(j, -h));
            for i in 0..nn + ns {
                m[(i, j)] = (plus[i] - minus[i]) / (2.0 * h);
            }
        }
        m
    };
    let perturb_node = |kind: usize, j: usize, h: f64| {
        let (node, dof) = (j / 6, j % 6);
        let mut nodes = jig.clone();
        let mut acc = acc0.clone();
        let e = V3::ith(dof % 3, h);
        let n = &mut nodes[node];
        match (kind, dof < 3) {
            (0, true) => n.x += e,
            (0, false) => n.r = rotation(e) * n.r,
            (1, true) => n.v += e,
            (1, false) => n.omega += e,
            (_, true) => acc[node].linear += e,
            (_, false) => acc[node].angular += e,
        }
        eval(&nodes, &acc, &lag0, &gust0, 0.03)
    };
    let stack = |loads: &DMatrix<f64>, lag: &DMatrix<f64>| {
        let mut m = DMatrix::zeros(nn + ns, loads.ncols());
        m.rows_mut(0, nn).copy_from(loads);
        m.rows_mut(nn, ns).copy_from(lag);
        m
    };
    let zero_lag = DMatrix::zeros(ns, nn);
    let checks = [
        (
            "displacement",
            columns(nn, 1e-5, &|j, h| perturb_node(0, j, h)),
            stack(&op.stiffness, &op.lag_displacement),
        ),
        (
            "velocity",
            columns(nn, 1e-3, &|j, h| perturb_node(1, j, h)),
            stack(&op.damping, &op.lag_velocity),
        ),
        (
            "acceleration",
            columns(nn, 1e-2, &|j, h| perturb_node(2, j, h)),
            stack(&op.mass, &zero_lag),
        ),
        (
            "lag states",
            columns(ns, 1e-5, &|j, h| {
                let mut lag = lag0.clone();
                lag[j] += h;
                eval(&jig, &acc0, &lag, &gust0, 0.03)
            }),
            stack(&op.lag, &op.lag_lag),
        ),
        (
            "gust",
            columns(3 * s.len(), 1e-3, &|j, h| {
                let mut gust = gust0.clone();
                gust[j / 3][j % 3] += h;
                eval(&jig, &acc0, &lag0, &gust, 0.03)
            }),
            stack(&op.gust, &op.lag_gust),
        ),
        (
            "control",
            columns(1, 1e-5, &|_, h| eval(&jig, &acc0, &lag0, &gust0, 0.03 + h)),
            stack(&op.control, &op.lag_control),
        ),
    ];
    for (name, fd, exact) in checks {
        for (rows, start, count) in [("loads", 0, nn), ("lag rates", nn, ns)] {
            let (fd, exact) = (fd.rows(start, count), exact.rows(start, count));
            let scale = exact.amax();
            let error = (fd - exact).amax() / scale.max(1e-300);
            println!(
                "{name} → {rows}: max |FD − J| / max |J| = {error:.2e} (max |J| = {scale:.3e})"
            );
            if scale == 0.0 {
                assert!(fd.amax() < 1e-6, "{name} → {rows}: {}", fd.amax());
            } else {
                assert!(error < 1e-6, "{name} → {rows}: {error:e}");
            }
        }
    }

    // The linear mode is f₀ + J·δ exactly, and departs from the nonlinear mode at second order.
    let mut rng = Random(777);
    let direction: Vec<[V3; 6]> = (0..s.node_count())
        .map(|_| {
            [
                rng.vector(1.0),
                rng.vector(1.0),
                rng.vector(200.0),
                rng.vector(1.0),
                rng.vector(1e3),
                rng.vector(10.0),
            ]
        })
        .collect();
    let lag_direction: Vec<f64> = (0..ns).map(|_| rng.next()).collect();
    let mut departures = Vec::new();
    for eps in [1e-3, 5e-4] {
        let nodes: Vec<NodeMotion> = jig
            .iter()
            .zip(&direction)
            .map(|(n, d)| NodeMotion {
                x: n.x + d[0] * eps,
                r: rotation(d[1] * eps),
                v: d[2] * eps,
                omega: d[3] * eps,
            })
            .collect();
        let acc: Vec<NodeAcceleration> = direction
            .iter()
            .map(|d| NodeAcceleration {
                linear: d[4] * eps,
                angular: d[5] * eps,
            })
            .collect();
        let lag: Vec<f64> = lag0
            .iter()
            .zip(&lag_direction)
            .map(|(z, d)| z + d * eps)
            .collect();
        let state = AeroState {
            nodes: &nodes,
            accelerations: Some(&acc),
            lag: &lag,
            gust: &gust0,
            controls: &[0.03],
            rotation_vectors: None,
        };
        let flat = |mode| {
            let l = aero
                .evaluate(mode, &state)
                .unwrap_or_else(|e| panic!("{e}"));
            nalgebra::DVector::from_iterator(
                nn + ns,
                l.nodal
                    .iter()
                    .flat_map(|v| v.iter().copied().collect::<Vec<_>>())
                    .chain(l.lag_rates),
            )
        };
        let (linear, nonlinear) = (flat(Kinematics::Linear), flat(Kinematics::Nonlinear));
        let column = |k: usize| {
            nalgebra::DVector::from_iterator(
                nn,
                direction.iter().flat_map(|d| {
                    d[k].iter()
                        .chain(d[k + 1].iter())
                        .map(|v| v * eps)
                        .collect::<Vec<_>>()
                }),
            )
        };
        let (dq, dv, da) = (column(0), column(2), column(4));
        let dz = nalgebra::DVector::from_iterator(ns, lag_direction.iter().map(|d| d * eps));
        let mut expected = nalgebra::DVector::zeros(nn + ns);
        expected.rows_mut(0, nn).copy_from(
            &(&op.reference_loads
                + &op.stiffness * &dq
                + &op.damping * &dv
                + &op.mass * &da
                + &op.lag * &dz),
        );
        expected.rows_mut(nn, ns).copy_from(
            &(&op.reference_lag_rates
                + &op.lag_displacement * &dq
                + &op.lag_velocity * &dv
                + &op.lag_lag * &dz),
        );
        let assembled = (&linear - &expected).amax() / linear.amax();
        assert!(assembled < 1e-12, "linear mode vs f₀ + J·δ: {assembled:e}");
        departures.push((&nonlinear - &linear).rows(0, nn).amax());
    }
    let order = (departures[0] / departures[1]).log2();
    println!(
        "nonlinear − linear at ε, ε/2: {:.3e}, {:.3e} (order {order:.3})",
        departures[0], departures[1]
    );
    assert!((order - 2.0).abs() < 0.1, "order {order}");
    let block = &aero.linear().blocks()[s.len() - 1];
    assert!(block.matrix[(ROW_LOADS + 2, COL_CONTROL)].abs() > 0.0);
}

/// A nonlinear evaluation of the whole aircraft rotated by 60° about a skew axis and moving:
/// every strip's lift (c_d0 = 0, no apparent mass) is perpendicular to its local relative wind
/// and to its current span axis, with magnitude ½ρ|u_p|² c w c_lα (atan2(u_n, u_c) + θ − α₀).
#[test]
fn large_rotation_keeps_lift_perpendicular_to_the_relative_wind() {
    let s = strips(&model());
    let aero = StripAero::new(s.clone(), FLIGHT, AeroOptions::default(), &[])
        .unwrap_or_else(|e| panic!("{e}"));
    let r = rotation(V3::new(0.2, 1.0, 0.3).normalize() * 60f64.to_radians());
    let v = V3::new(-5.0, 3.0, 10.0);
    let nodes: Vec<NodeMotion> = s
        .jig_positions()
        .iter()
        .map(|&x| NodeMotion {
            x: r * x,
            r,
            v,
            omega: V3::zeros(),
        })
        .collect();
    let mut state = AeroState {
        nodes: &nodes,
        accelerations: None,
        lag: &[],
        gust: &[],
        controls: &[0.0],
        rotation_vectors: None,
    };
    let lag = aero
        .steady_lag_states(Kinematics::Nonlinear, &state)
        .unwrap_or_else(|e| panic!("{e}"));
    state.lag = &lag;
    let loads = aero
        .evaluate(Kinematics::Nonlinear, &state)
        .unwrap_or_else(|e| panic!("{e}"));
    let mut worst: f64 = 0.0;
    for (load, st) in loads.strips.iter().zip(s.strips()) {
        let u = V3::x() * FLIGHT.airspeed - v;
        let (ec, es, en) = (r * st.chordwise, r * st.spanwise, r * st.normal);
        let (uc, un) = (u.dot(&ec), u.dot(&en));
        let alpha = un.atan2(uc) + st.twist - st.alpha_zero;
        let magnitude = 0.5
            * FLIGHT.density
            * (uc * uc + un * un)
            * st.chord
            * st.width
            * st.lift_slope()
            * alpha;
        let f = load.force;
        worst = worst
            .max(relative(f.dot(&u), f.norm() * u.norm()))
            .max(relative(f.dot(&es), f.norm()))
            .max(relative(f.norm() - magnitude.abs(), magnitude.abs()));
        assert!(f.dot(&en) * magnitude > 0.0);
    }
    println!("60° rotation: worst relative error {worst:.1e}");
    assert!(worst < 1e-12, "{worst:e}");
}

/// Model axes pitched by θ from the flight path (`FlightCondition::attitude`, the frame of linear
/// runs expanded at a trimmed attitude) are a change of frame only: the strips at rest in the
/// jig, seen in pitched axes, carry the loads of the jig rigidly pitched by θ in flight-path
/// axes, rotated into the body (F_body = Rᵀ F), with the vertical gust penetrating along the
/// flight path; and the linear mode's reference loads there are the nonlinear ones.
#[test]
fn pitched_model_axes_are_a_change_of_frame() {
    let s = strips(&model());
    let theta = 4f64.to_radians();
    let r = rotation(V3::y() * theta);
    let pitched = FlightCondition {
        attitude: theta,
        ..FLIGHT
    };
    let profile = GustProfile::new(20.0, 15.0, GustDirection::Vertical, GustSign::Up)
        .unwrap_or_else(|e| panic!("{e}"));
    let gust =
        GustEncounter::new(profile, FLIGHT.airspeed, -10.0).unwrap_or_else(|e| panic!("{e}"));
    let t = 0.1;
    let loads = |flight: FlightCondition, nodes: &[NodeMotion]| {
        let aero = StripAero::new(s.clone(), flight, AeroOptions::default(), &[0.02])
            .unwrap_or_else(|e| panic!("{e}"));
        let g = aero
            .gust_at_leading_edges(Kinematics::Nonlinear, nodes, &gust, t)
            .unwrap_or_else(|e| panic!("{e}"));
        let mut state = AeroState {
            nodes,
            accelerations: None,
            lag: &[],
            gust: &g,
            controls: &[0.02],
            rotation_vectors: None,
        };
        let lag = aero
            .steady_lag_states(Kinematics::Nonlinear, &state)
            .unwrap_or_else(|e| panic!("{e}"));
        state.lag = &lag;
        let nonlinear = aero
            .evaluate(Kinematics::Nonlinear, &state)
            .unwrap_or_else(|e| panic!("{e}"));
        let linear = aero
            .evaluate(Kinematics::Linear, &state)
            .unwrap_or_else(|e| panic!("{e}"));
        (nonlinear.nodal, linear.nodal)
    };
    let at_rest = |x: V3, r: Matrix3<f64>| NodeMotion {
        x,
        r,
        v: V3::zeros(),
        omega: V3::zeros(),
    };
    let jig: Vec<NodeMotion> = s
        .jig_positions()
        .iter()
        .map(|&x| at_rest(x, Matrix3::identity()))
        .collect();
    let turned: Vec<NodeMotion> = s
        .jig_positions()
        .iter()
        .map(|&x| at_rest(r * x, r))
        .collect();
    let (body, body_linear) = loads(pitched, &jig);
    let (earth, _) = loads(FLIGHT, &turned);
    let scale = earth.iter().map(|f| f.norm()).fold(0.0, f64::max);
    assert!(scale > 0.0);
    let mut worst: f64 = 0.0;
    for ((b, e), l) in body.iter().zip(&earth).zip(&body_linear) {
        let rotated_force = r.transpose() * V3::new(e[0], e[1], e[2]);
        let rotated_moment = r.transpose() * V3::new(e[3], e[4], e[5]);
        worst = worst
            .max((V3::new(b[0], b[1], b[2]) - rotated_force).norm() / scale)
            .max((V3::new(b[3], b[4], b[5]) - rotated_moment).norm() / scale)
            .max((b - l).norm() / scale);
    }
    println!("pitched axes against a pitched jig: worst {worst:.1e} of the largest nodal load");
    assert!(worst < 1e-10, "{worst:e}");
}
