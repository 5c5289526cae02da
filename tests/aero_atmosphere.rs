//! The ISA atmosphere against the U.S. Standard Atmosphere 1976 tables, and the airspeed
//! conversions (TAS, EAS, CAS, Mach) in both directions (issue 18, point 2).

use flexloads::aero::atmosphere::{
    CEILING, FLOOR, geopotential_altitude, sea_level_density, sea_level_speed_of_sound,
};
use flexloads::aero::{Airspeed, Atmosphere, AtmosphereError};

/// U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), Table I (metric), by geometric altitude
/// Z: (Z [m], T [K], p [Pa], ρ [kg/m³], a [m/s]) as printed (5 significant figures for p, ρ).
const TABLE_1976: [(f64, f64, f64, f64, f64); 4] = [
    (0.0, 288.150, 1.01325e5, 1.2250, 340.294),
    (5_000.0, 255.676, 5.4048e4, 7.3643e-1, 320.545),
    (11_000.0, 216.774, 2.2700e4, 3.6480e-1, 295.154),
    (15_000.0, 216.650, 1.2111e4, 1.9476e-1, 295.069),
];

fn rel(value: f64, reference: f64) -> f64 {
    ((value - reference) / reference).abs()
}

#[test]
fn isa_matches_the_1976_table_at_0_5_11_and_15_km() {
    for (z, t, p, rho, a) in TABLE_1976 {
        let h = geopotential_altitude(z);
        let atm = Atmosphere::at(h).expect("inside the model");
        println!(
            "Z {z} m (H {h:.1} m): T {:.3} K, p {:.1} Pa, ρ {:.5} kg/m³, a {:.3} m/s",
            atm.temperature, atm.pressure, atm.density, atm.speed_of_sound
        );
        // The table's last printed digit: ±0.0005 K and m/s, ±½ unit of the 5th figure.
        assert!((atm.temperature - t).abs() < 6e-4, "T at {z} m");
        assert!((atm.speed_of_sound - a).abs() < 6e-4, "a at {z} m");
        assert!(rel(atm.pressure, p) < 1e-4, "p at {z} m");
        assert!(rel(atm.density, rho) < 1e-4, "ρ at {z} m");
    }
    assert!(rel(sea_level_density(), 1.2250) < 1e-5);
    assert!((sea_level_speed_of_sound() - 340.294).abs() < 6e-4);
}

#[test]
fn the_model_stops_at_20_km_and_refuses_beyond() {
    assert!(Atmosphere::at(CEILING).is_ok());
    assert!(Atmosphere::at(FLOOR).is_ok());
    for h in [CEILING + 1.0, FLOOR - 1.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(
                Atmosphere::at(h),
                Err(AtmosphereError::AltitudeOutOfRange(_))
            ),
            "{h}"
        );
    }
}

#[test]
fn eas_tas_cas_and_mach_round_trip() {
    for h in [0.0, 3_000.0, 10_668.0, 11_000.0, 15_000.0, 20_000.0] {
        let atm = Atmosphere::at(h).expect("inside the model");
        for mach in [0.1, 0.41, 0.6, 0.8, 0.95] {
            let s = atm.airspeeds(Airspeed::Mach(mach)).expect("subsonic");
            for given in [
                Airspeed::Tas(s.tas),
                Airspeed::Eas(s.eas),
                Airspeed::Cas(s.cas),
            ] {
                let back = atm.airspeeds(given).expect("subsonic");
                for (what, x, y) in [
                    ("Mach", back.mach, mach),
                    ("TAS", back.tas, s.tas),
                    ("EAS", back.eas, s.eas),
                    ("CAS", back.cas, s.cas),
                    ("q", back.dynamic_pressure, s.dynamic_pressure),
                ] {
                    assert!(
                        rel(x, y) < 1e-12,
                        "{what} from {given:?} at {h} m, M {mach}"
                    );
                }
            }
            // q = ½ρV² = ½ρ₀V_EAS², and CAS ≥ EAS (the pitot's compressibility correction).
            assert!(
                rel(
                    s.dynamic_pressure,
                    0.5 * sea_level_density() * s.eas * s.eas
                ) < 1e-12
            );
            assert!(
                s.cas >= s.eas * (1.0 - 1e-12),
                "CAS < EAS at {h} m, M {mach}"
            );
        }
    }
    // At sea level the three speeds coincide.
    let s = Atmosphere::at(0.0)
        .and_then(|a| a.airspeeds(Airspeed::Tas(140.0)))
        .expect("sea level");
    assert!(rel(s.eas, 140.0) < 1e-12 && rel(s.cas, 140.0) < 1e-12);
    println!("GBJ paper gust, sea level, 140 m/s TAS: Mach {:.4}", s.mach);
}

#[test]
fn supersonic_and_non_positive_speeds_are_refused() {
    let atm = Atmosphere::at(11_000.0).expect("inside the model");
    for speed in [
        Airspeed::Mach(1.0),
        Airspeed::Tas(400.0),
        Airspeed::Cas(sea_level_speed_of_sound()),
        Airspeed::Eas(0.0),
        Airspeed::Mach(f64::NAN),
        Airspeed::Cas(-10.0),
    ] {
        assert!(atm.airspeeds(speed).is_err(), "{speed:?}");
    }
}
