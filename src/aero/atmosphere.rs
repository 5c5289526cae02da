//! The ISA (U.S. Standard Atmosphere 1976 = ICAO below 32 km) troposphere and lower
//! stratosphere, −5 km to 20 km geopotential altitude, and the airspeeds of a flight point:
//! TAS, EAS, CAS (compressible pitot relation, subsonic) and Mach.
//!
//! Hydrostatics of a perfect gas on geopotential altitude H: T = T₀ − L·H and
//! p = p₀ (T/T₀)^(g₀/(L R)) to 11 km, T = 216.65 K and p = p₁₁ exp(−g₀(H − 11 km)/(R T₁₁)) to
//! 20 km; ρ = p/(R T), a = √(γ R T) (U.S. Standard Atmosphere 1976, NOAA-S/T 76-1562, §1.2–1.3).
//! Pressure altitude, the altitude of the certification specs, is this H.

/// Standard gravity g₀ [m/s²].
pub const G0: f64 = 9.80665;
/// Specific gas constant of dry air R = R*/M₀ = 8314.32/28.9644 [J/(kg·K)].
pub const GAS_CONSTANT: f64 = 8314.32 / 28.9644;
/// Ratio of specific heats γ of air [-].
pub const GAMMA: f64 = 1.4;
/// Sea-level temperature T₀ [K].
pub const SEA_LEVEL_TEMPERATURE: f64 = 288.15;
/// Sea-level pressure p₀ [Pa].
pub const SEA_LEVEL_PRESSURE: f64 = 101_325.0;
/// Temperature lapse rate L of the troposphere [K/m].
pub const LAPSE_RATE: f64 = 0.0065;
/// Geopotential altitude of the tropopause [m].
pub const TROPOPAUSE: f64 = 11_000.0;
/// Highest altitude of this model, the top of the isothermal layer [m]: above it the 1976
/// standard's temperature rises (+1 K/km), which this model does not hold.
pub const CEILING: f64 = 20_000.0;
/// Lowest altitude, the bottom of the 1976 standard's tables [m].
pub const FLOOR: f64 = -5_000.0;
/// Effective earth radius r₀ of the geopotential altitude [m].
pub const EARTH_RADIUS: f64 = 6_356_766.0;

/// Why a flight point cannot be placed in the atmosphere.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AtmosphereError {
    #[error(
        "altitude {0} m outside the ISA model's range −5 000 to 20 000 m (troposphere and lower \
         stratosphere)"
    )]
    AltitudeOutOfRange(f64),
    #[error("{what} must be a finite number > 0, got {value}")]
    NotPositive { what: &'static str, value: f64 },
    #[error(
        "{what} = {value} gives Mach {mach:.3}: the pitot and Prandtl–Glauert relations here are \
         subsonic only"
    )]
    NotSubsonic {
        what: &'static str,
        value: f64,
        mach: f64,
    },
}

/// The standard atmosphere at one geopotential altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Atmosphere {
    /// Geopotential (pressure) altitude H [m].
    pub altitude: f64,
    /// [K]
    pub temperature: f64,
    /// [Pa]
    pub pressure: f64,
    /// [kg/m³]
    pub density: f64,
    /// [m/s]
    pub speed_of_sound: f64,
}

/// Sea-level density ρ₀ = p₀/(R T₀) ≈ 1.2250 kg/m³.
pub fn sea_level_density() -> f64 {
    SEA_LEVEL_PRESSURE / (GAS_CONSTANT * SEA_LEVEL_TEMPERATURE)
}

/// Sea-level speed of sound a₀ = √(γ R T₀) ≈ 340.294 m/s.
pub fn sea_level_speed_of_sound() -> f64 {
    (GAMMA * GAS_CONSTANT * SEA_LEVEL_TEMPERATURE).sqrt()
}

/// Geopotential altitude of a geometric altitude z: H = r₀ z/(r₀ + z) [m].
pub fn geopotential_altitude(geometric: f64) -> f64 {
    EARTH_RADIUS * geometric / (EARTH_RADIUS + geometric)
}

impl Atmosphere {
    /// The ISA at geopotential altitude `altitude` [m], within [`FLOOR`, `CEILING`].
    pub fn at(altitude: f64) -> Result<Self, AtmosphereError> {
        if !(altitude.is_finite() && (FLOOR..=CEILING).contains(&altitude)) {
            return Err(AtmosphereError::AltitudeOutOfRange(altitude));
        }
        let exponent = G0 / (LAPSE_RATE * GAS_CONSTANT);
        let t11 = SEA_LEVEL_TEMPERATURE - LAPSE_RATE * TROPOPAUSE;
        let (temperature, pressure) = if altitude <= TROPOPAUSE {
            let t = SEA_LEVEL_TEMPERATURE - LAPSE_RATE * altitude;
            (
                t,
                SEA_LEVEL_PRESSURE * (t / SEA_LEVEL_TEMPERATURE).powf(exponent),
            )
        } else {
            let p11 = SEA_LEVEL_PRESSURE * (t11 / SEA_LEVEL_TEMPERATURE).powf(exponent);
            let decay = (-G0 * (altitude - TROPOPAUSE) / (GAS_CONSTANT * t11)).exp();
            (t11, p11 * decay)
        };
        Ok(Atmosphere {
            altitude,
            temperature,
            pressure,
            density: pressure / (GAS_CONSTANT * temperature),
            speed_of_sound: (GAMMA * GAS_CONSTANT * temperature).sqrt(),
        })
    }

    /// All airspeeds of a flight at this altitude given one of them.
    pub fn airspeeds(&self, speed: Airspeed) -> Result<Airspeeds, AtmosphereError> {
        let (what, value) = speed.named();
        if !(value.is_finite() && value > 0.0) {
            return Err(AtmosphereError::NotPositive { what, value });
        }
        let sigma = self.density / sea_level_density();
        let mach = match speed {
            Airspeed::Tas(v) => v / self.speed_of_sound,
            Airspeed::Eas(v) => v / sigma.sqrt() / self.speed_of_sound,
            Airspeed::Mach(m) => m,
            Airspeed::Cas(v) => self.mach_of_cas(v)?,
        };
        if mach >= 1.0 {
            return Err(AtmosphereError::NotSubsonic { what, value, mach });
        }
        let tas = mach * self.speed_of_sound;
        let cas = match speed {
            Airspeed::Cas(v) => v,
            _ => self.cas_of_mach(mach),
        };
        Ok(Airspeeds {
            tas,
            eas: tas * sigma.sqrt(),
            cas,
            mach,
            dynamic_pressure: 0.5 * self.density * tas * tas,
        })
    }

    /// Impact pressure q_c = p[(1 + (γ−1)/2 M²)^(γ/(γ−1)) − 1] (isentropic, subsonic) [Pa].
    pub fn impact_pressure(&self, mach: f64) -> f64 {
        self.pressure * ((1.0 + 0.2 * mach * mach).powf(3.5) - 1.0)
    }

    /// CAS: the speed whose sea-level impact pressure equals this flight's,
    /// a₀ √(5[(q_c/p₀ + 1)^(2/7) − 1]) [m/s].
    pub fn cas_of_mach(&self, mach: f64) -> f64 {
        let qc = self.impact_pressure(mach);
        sea_level_speed_of_sound()
            * (5.0 * ((qc / SEA_LEVEL_PRESSURE + 1.0).powf(2.0 / 7.0) - 1.0)).sqrt()
    }

    /// Mach of a calibrated airspeed: q_c from the sea-level pitot relation, then
    /// M = √(5[(q_c/p + 1)^(2/7) − 1]); CAS ≥ a₀ needs the supersonic (Rayleigh) relation.
    pub fn mach_of_cas(&self, cas: f64) -> Result<f64, AtmosphereError> {
        let a0 = sea_level_speed_of_sound();
        if cas >= a0 {
            return Err(AtmosphereError::NotSubsonic {
                what: "calibrated airspeed",
                value: cas,
                mach: f64::INFINITY,
            });
        }
        let ratio = cas / a0;
        let qc = SEA_LEVEL_PRESSURE * ((1.0 + 0.2 * ratio * ratio).powf(3.5) - 1.0);
        Ok((5.0 * ((qc / self.pressure + 1.0).powf(2.0 / 7.0) - 1.0)).sqrt())
    }
}

/// One airspeed of a flight point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Airspeed {
    /// True airspeed [m/s].
    Tas(f64),
    /// Equivalent airspeed V_TAS √(ρ/ρ₀) [m/s].
    Eas(f64),
    /// Calibrated airspeed [m/s].
    Cas(f64),
    /// Mach number [-].
    Mach(f64),
}

impl Airspeed {
    fn named(self) -> (&'static str, f64) {
        match self {
            Airspeed::Tas(v) => ("true airspeed", v),
            Airspeed::Eas(v) => ("equivalent airspeed", v),
            Airspeed::Cas(v) => ("calibrated airspeed", v),
            Airspeed::Mach(v) => ("Mach number", v),
        }
    }
}

/// Every airspeed of one flight point, and its dynamic pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Airspeeds {
    /// [m/s]
    pub tas: f64,
    /// [m/s]
    pub eas: f64,
    /// [m/s]
    pub cas: f64,
    /// [-]
    pub mach: f64,
    /// q = ½ρV² = ½ρ₀V_EAS² [Pa]
    pub dynamic_pressure: f64,
}
