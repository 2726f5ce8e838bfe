//! The International Standard Atmosphere (ICAO Doc 7488, 3rd ed., 1993; the same as the US
//! Standard Atmosphere 1976 below 32 km) at a geopotential altitude, in SI: the troposphere
//! with a lapse of 6.5 K/km to 11 000 m, then the isothermal layer at 216.65 K (valid to
//! 20 000 m, used unchanged above). Flight points (`[flight] mach` or `equivalent_airspeed`
//! with `altitude`), the CS-25 gust velocities and the Mach check of a run use it.

/// Sea-level temperature (K), pressure (Pa) and density (kg/m³).
pub const T0: f64 = 288.15;
pub const P0: f64 = 101_325.0;
pub const RHO0: f64 = 1.225;
/// Temperature lapse of the troposphere, K/m.
pub const LAPSE: f64 = 0.0065;
/// The tropopause, m.
pub const TROPOPAUSE: f64 = 11_000.0;
/// Standard gravity (m/s²), the specific gas constant of air (J/(kg K)) and γ.
pub const G0: f64 = 9.80665;
pub const R: f64 = 287.05287;
pub const GAMMA: f64 = 1.4;

/// The state of the standard atmosphere at one altitude, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Atmosphere {
    /// K.
    pub temperature: f64,
    /// Pa.
    pub pressure: f64,
    /// kg/m³.
    pub density: f64,
    /// m/s, a = sqrt(γ R T).
    pub speed_of_sound: f64,
}

impl Atmosphere {
    /// At geopotential altitude `altitude` (m): p/p0 = (T/T0)^(g0/(R L)) in the troposphere,
    /// p = p11 exp(-g0 (h - 11 km)/(R T11)) above; ρ = p/(R T).
    pub fn at(altitude: f64) -> Atmosphere {
        let (temperature, pressure) = if altitude <= TROPOPAUSE {
            let t = T0 - LAPSE * altitude;
            (t, P0 * (t / T0).powf(G0 / (R * LAPSE)))
        } else {
            let t11 = T0 - LAPSE * TROPOPAUSE;
            let p11 = P0 * (t11 / T0).powf(G0 / (R * LAPSE));
            (t11, p11 * (-G0 * (altitude - TROPOPAUSE) / (R * t11)).exp())
        };
        Atmosphere {
            temperature,
            pressure,
            density: pressure / (R * temperature),
            speed_of_sound: (GAMMA * R * temperature).sqrt(),
        }
    }

    /// σ = ρ/ρ0.
    pub fn density_ratio(&self) -> f64 {
        self.density / RHO0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The standard atmosphere's table by geopotential altitude H (US Standard Atmosphere
    /// 1976, Table I; ICAO Doc 7488): T, p, ρ, a to the printed digits. (By geometric altitude
    /// 3000 m, H = 2998.6 m, the tables print 70 121 Pa and 0.90925 kg/m³.)
    #[test]
    fn standard_atmosphere_table() {
        for (h, t, p, rho, a) in [
            (0.0, 288.15, 101_325.0, 1.2250, 340.29),
            (3000.0, 268.65, 70_108.0, 0.90912, 328.58),
            (11_000.0, 216.65, 22_632.0, 0.36392, 295.07),
            (15_000.0, 216.65, 12_045.0, 0.19367, 295.07),
        ] {
            let s = Atmosphere::at(h);
            assert!((s.temperature - t).abs() < 1e-9, "{h}: T {}", s.temperature);
            assert!((s.pressure / p - 1.0).abs() < 5e-5, "{h}: p {}", s.pressure);
            assert!(
                (s.density / rho - 1.0).abs() < 1e-4,
                "{h}: rho {}",
                s.density
            );
            assert!(
                (s.speed_of_sound - a).abs() < 0.01,
                "{h}: a {}",
                s.speed_of_sound
            );
        }
        // ρ0 = p0/(R T0) to the constants' digits.
        assert!((Atmosphere::at(0.0).density / RHO0 - 1.0).abs() < 1e-5);
    }
}
