//! Prandtl–Glauert compressibility (issue 18, point 3): the vortex lattice at M 0.5 and 0.7
//! against the incompressible lattice of the same wing stretched by 1/β (Göthert's rule,
//! NACA TM 1105) and against Helmbold's lift slope with the Prandtl–Glauert factor; the strips
//! of an uncorrected model; the Mach limit.

use flexloads::aero::{
    MACH_LIMIT, PlanformStation, PrandtlGlauert, SurfacePlanform, VlmOptions, VortexLattice,
};
use flexloads::analysis::{AeroelasticModel, FlightPoint, STANDARD_GRAVITY};
use flexloads::model::ComponentKind;
use flexloads::reference::gbj;
use nalgebra::Vector3;

const OPTIONS: VlmOptions = VlmOptions {
    spanwise_per_interval: 40,
    chordwise: 6,
    max_panels: 8000,
};

/// A flat tapered wing (root chord 1, taper 0.5, quarter-chord sweep about 10°) of span `span`
/// as one planform tip to tip; x of the leading edges and the chords multiplied by `stretch`.
fn wing(span: f64, stretch: f64) -> Vec<SurfacePlanform> {
    let station = |y: f64| {
        let eta = (2.0 * y / span).abs();
        let chord = 1.0 - 0.5 * eta;
        PlanformStation {
            leading_edge: Vector3::new(stretch * 0.6 * eta, y, 0.0),
            chord: stretch * chord,
        }
    };
    vec![SurfacePlanform {
        name: "wing".into(),
        kind: ComponentKind::Wing,
        component: 0,
        surface: 0,
        stations: (0..=4)
            .map(|i| station(span * (i as f64 / 4.0 - 0.5)))
            .collect(),
    }]
}

fn rel(value: f64, reference: f64) -> f64 {
    ((value - reference) / reference).abs()
}

#[test]
fn lattice_at_mach_equals_the_stretched_incompressible_wing_scaled_by_prandtl_glauert() {
    let span = 8.0;
    let area = 0.75 * span;
    let real = VortexLattice::new(wing(span, 1.0), &OPTIONS).expect("lattice");
    let behind = Vector3::new(4.0, 0.3, 0.4);
    for mach in [0.5, 0.7] {
        let pg = PrandtlGlauert::new(mach).expect("subsonic");
        let beta = pg.beta();
        let compressible = real.solve_compressible(area, pg).expect("solves");
        // Göthert: the incompressible lattice of the wing stretched by 1/β in x, its
        // coefficients (on the stretched area S/β) divided by β.
        let stretched = VortexLattice::new(wing(span, 1.0 / beta), &OPTIONS)
            .and_then(|l| l.solve(area / beta))
            .expect("stretched lattice");
        let scaled = stretched.cl_alpha / beta;
        println!(
            "M {mach}: C_Lα {:.5}, stretched incompressible / β {scaled:.5}",
            compressible.cl_alpha
        );
        assert!(rel(compressible.cl_alpha, scaled) < 1e-10);
        let strips = |s: &flexloads::aero::VlmSolution| {
            s.surfaces[0]
                .strips
                .iter()
                .map(|x| x.cl_alpha)
                .collect::<Vec<_>>()
        };
        for (c, s) in strips(&compressible).iter().zip(strips(&stretched)) {
            assert!(rel(*c, s / beta) < 1e-10, "strip slope {c} vs {}", s / beta);
        }
        // The downwash angle is the stretched flow's at the stretched point (no 1/β).
        let point = Vector3::new(behind.x / beta, behind.y, behind.z);
        assert!(
            rel(
                compressible.downwash_gradient(behind),
                stretched.downwash_gradient(point)
            ) < 1e-10
        );
    }
}

/// Helmbold's lift slope with the Prandtl–Glauert factor (DATCOM 4.1.3.2, straight wing, section
/// slope 2π): C_Lα = 2πA / (2 + √(A²β² + 4)); the lattice's rise with Mach follows it, and is
/// less than the 2D factor 1/β (the finite wing's relief).
#[test]
fn lattice_rise_with_mach_follows_helmbold_and_stays_below_the_2d_factor() {
    let span = 8.0;
    let area = 0.75 * span;
    let aspect = span * span / area;
    let lattice = VortexLattice::new(wing(span, 1.0), &OPTIONS).expect("lattice");
    let at = |m: f64| {
        lattice
            .solve_compressible(area, PrandtlGlauert::new(m).expect("subsonic"))
            .expect("solves")
            .cl_alpha
    };
    let helmbold = |beta: f64| {
        2.0 * std::f64::consts::PI * aspect / (2.0 + (aspect * aspect * beta * beta + 4.0).sqrt())
    };
    let incompressible = at(0.0);
    assert_eq!(
        incompressible.to_bits(),
        lattice.solve(area).expect("solves").cl_alpha.to_bits()
    );
    for mach in [0.5, 0.7] {
        let beta = (1.0f64 - mach * mach).sqrt();
        let ratio = at(mach) / incompressible;
        let reference = helmbold(beta) / helmbold(1.0);
        println!(
            "M {mach}: C_Lα ratio {ratio:.4}, Helmbold {reference:.4}, 1/β {:.4}",
            1.0 / beta
        );
        assert!(
            rel(ratio, reference) < 0.02,
            "ratio {ratio} vs Helmbold {reference}"
        );
        assert!(ratio > 1.0 && ratio < 1.0 / beta);
    }
}

#[test]
fn strips_without_the_lattice_take_2pi_over_beta_and_lags_on_beta_squared_time() {
    let model = gbj(2).validate().expect("GBJ");
    let flight = FlightPoint {
        density: 1.225,
        airspeed: 140.0,
        load_factor: 1.0,
        gravity: STANDARD_GRAVITY,
    };
    let pg = PrandtlGlauert::new(0.6).expect("subsonic");
    let plain = AeroelasticModel::new(&model, flight, 0.02, false).expect("model");
    let compressible =
        AeroelasticModel::compressible(&model, flight, 0.02, false, pg, None).expect("model");
    for (a, b) in plain
        .aero
        .strips()
        .strips()
        .iter()
        .zip(compressible.aero.strips().strips())
    {
        assert_eq!(a.lag_rate_scale, 1.0);
        assert!(rel(b.lift_slope(), a.lift_slope() / 0.8) < 1e-14);
        assert!(rel(b.lag_rate_scale, 0.64) < 1e-14);
    }
}

#[test]
fn beyond_the_mach_limit_the_correction_is_refused() {
    assert!(PrandtlGlauert::new(MACH_LIMIT).is_ok());
    for m in [0.851, 1.0, -0.1, f64::NAN] {
        let e = PrandtlGlauert::new(m).expect_err("refused");
        assert!(e.to_string().contains("transonic"), "{e}");
    }
    assert_eq!(PrandtlGlauert::new(0.0), Ok(PrandtlGlauert::INCOMPRESSIBLE));
}
