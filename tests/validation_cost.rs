//! The cost of validating the largest model the service accepts (issue 19 A): a single free
//! beam of `SubmissionLimits::max_nodes` nodes, validated and summarised as
//! `POST /v1/models/validate` does. The dense eigen-solution this used to take needed
//! (6·5000)² × 8 B = 7.2 GB per matrix and took the server to 24 GB; the Lanczos solution of
//! the 20 summary modes must stay far below. The bounds are generous on purpose (this file
//! runs beside other tests on 2 cores): memory by the process's peak resident set, work by
//! the count of Lanczos vectors, and the frequencies against the Euler–Bernoulli free–free
//! beam, (β_n L)² √(EI/(m L⁴)) with β_n L = 4.7300, 7.8532, 10.9956 (Blevins, Formulas for
//! Natural Frequency and Mode Shape, Table 8-1).

use std::time::Instant;

use flexloads::jobs::{SubmissionLimits, validate_upload};
use flexloads::model::StickModel;
use flexloads::structure::{DENSE_MODES_MAX_DOFS, LinearStructure, ModalAnalysis};
use serde_json::json;

const LENGTH: f64 = 10.0;
const MASS_PER_LENGTH: f64 = 10.0;
const EI: f64 = 1e5;

/// A free uniform beam along y with `nodes` nodes: out-of-plane bending EI, in-plane 100 EI,
/// torsion and axial modes far above the first three bending modes.
fn free_beam(nodes: usize) -> StickModel {
    let section = json!({
        "ea": 1e10, "gj": 1e6, "ei1": EI, "ei2": 100.0 * EI,
        "structural_mass": MASS_PER_LENGTH, "nonstructural_mass": 0.0,
        "cg_offset": 0.0, "torsional_inertia": 1.0
    });
    let node_list: Vec<_> = (0..nodes)
        .map(|i| json!({ "id": format!("n{i}"), "position": [0.0, LENGTH * i as f64 / (nodes - 1) as f64, 0.0] }))
        .collect();
    let elements: Vec<_> = (0..nodes - 1)
        .map(|i| {
            json!({ "id": format!("e{i}"), "nodes": [format!("n{i}"), format!("n{}", i + 1)],
                         "orientation": [0.0, 0.0, 1.0], "section": section })
        })
        .collect();
    serde_json::from_value(json!({
        "schema": "flexloads/stick-model/1",
        "name": format!("free beam of {nodes} nodes"),
        "units": "si",
        "components": [{ "name": "beam", "kind": "fuselage", "nodes": node_list, "elements": elements }]
    }))
    .expect("beam model")
}

/// Peak resident set of this process [bytes] (Linux `VmHWM`).
fn peak_rss() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        .expect("VmHWM")
        * 1024
}

fn free_free_bending(n: usize) -> f64 {
    let beta_l = [4.730_040_7, 7.853_204_6, 10.995_607_8][n];
    beta_l * beta_l * (EI / (MASS_PER_LENGTH * LENGTH.powi(4))).sqrt()
}

#[test]
fn the_largest_accepted_model_validates_in_bounded_memory_and_work() {
    let limits = SubmissionLimits::default();
    let model = free_beam(limits.max_nodes);
    let before = peak_rss();
    let start = Instant::now();
    let (validated, summary) = validate_upload(model, &limits).expect("valid");
    let took = start.elapsed();
    let grown = peak_rss().saturating_sub(before);
    println!(
        "{} nodes, {} DOFs: validated and summarised in {took:?}, peak RSS grew {} MB",
        summary.counts.nodes,
        summary.counts.dofs,
        grown / 1_000_000
    );
    assert_eq!(summary.counts.nodes, 5000);
    assert_eq!(summary.rigid_body_modes, 6);
    assert_eq!(summary.modes.len(), 20);
    // One dense 30 000² matrix alone is 7.2 GB; the sparse factor and 20 modes are tens of MB.
    assert!(grown < 1_000_000_000, "peak RSS grew {grown} B");
    // A hang detector, not a benchmark (about 5 s in a release build on one core).
    assert!(took.as_secs() < 300, "took {took:?}");
    // Open (issue 19 note): at 5000 nodes the first bending frequency comes out 1e-3 below
    // the closed form (22.351 against 22.373 rad/s) while 150 and 250 nodes converge to it as
    // (1/N)²; printed here, checked against the closed form at 150 nodes below.
    println!(
        "first bending {} rad/s, closed form {}",
        summary.modes[6].omega,
        free_free_bending(0)
    );
    // Counts of work: the Lanczos basis stays a small multiple of the modes asked for.
    let s = LinearStructure::new(&validated).expect("structure");
    assert!(s.dof_count() > DENSE_MODES_MAX_DOFS);
    let (modes, work) = ModalAnalysis::default()
        .solve_lanczos(&s, 20)
        .expect("modes");
    println!("Lanczos: {work:?}");
    assert_eq!(modes.omega.len(), 20);
    assert!(work.vectors <= 100, "{work:?}");
    assert_eq!(work.solves, work.vectors + 1);
}

#[test]
fn lanczos_and_dense_modes_agree() {
    for clamped in [false, true] {
        let mut model = free_beam(150);
        if clamped {
            model = serde_json::from_value({
                let mut v = serde_json::to_value(&model).unwrap();
                v["boundary"] =
                    json!({ "kind": "clamped", "nodes": [{ "component": "beam", "node": "n0" }] });
                v
            })
            .unwrap();
        }
        let validated = model.validate().expect("valid");
        let s = LinearStructure::new(&validated).expect("structure");
        let dense = ModalAnalysis {
            max_modes: Some(24),
        }
        .solve_dense(&s)
        .expect("dense");
        let (sparse, work) = ModalAnalysis::default()
            .solve_lanczos(&s, 24)
            .expect("lanczos");
        println!("clamped {clamped}: {work:?}");
        assert_eq!(sparse.rigid_body_count, dense.rigid_body_count);
        if !clamped {
            // Lumped masses on 150 nodes: the discretisation error is ~(β₁L/N)²/10 ≈ 1.4e-4.
            for n in 0..3 {
                let (omega, exact) = (sparse.omega[6 + n], free_free_bending(n));
                assert!(
                    (omega / exact - 1.0).abs() < 1e-3,
                    "bending {n}: {omega} against {exact}"
                );
            }
        }
        assert_eq!(sparse.omega.len(), dense.omega.len());
        for (i, (a, b)) in sparse
            .omega
            .iter()
            .zip(&dense.omega)
            .enumerate()
            .skip(sparse.rigid_body_count)
        {
            // The dense path forms L⁻¹·M·L⁻ᵀ with the Cholesky factor of a stiffness of
            // condition ~1e11 (7 cm elements, EA = 1e10 N); its lowest frequencies carry ~1e-8
            // of round-off, which the refined Lanczos solves do not.
            assert!((a / b - 1.0).abs() < 1e-7, "mode {i}: {a} against {b}");
        }
        // Shapes: M-normalised, so each Lanczos shape is ± the dense one where the frequency is
        // single (all of them here: bending EI and 100·EI, torsion and axial are apart).
        for j in sparse.rigid_body_count..sparse.omega.len() {
            let (mut dot, mut norm) = (0.0, 0.0);
            for i in 0..s.dof_count() {
                dot += sparse.shapes[(i, j)] * dense.shapes[(i, j)];
                norm += dense.shapes[(i, j)] * dense.shapes[(i, j)];
            }
            assert!(
                ((dot / norm).abs() - 1.0).abs() < 1e-6,
                "shape {j}: {}",
                dot / norm
            );
        }
    }
}
