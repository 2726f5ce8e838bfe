//! `[flight]` as a flight point of the standard atmosphere, and `[flow] mach`:
//!
//! ```toml
//! [flight]
//! mach = 0.3                   # or equivalent_airspeed = 90.0 (speed unit, EAS)
//! altitude = 3000.0            # length unit, geopotential, -1000 m to 20 000 m
//! ```
//!
//! gives TAS = M a(h) (or EAS sqrt(ρ0/ρ(h))) and ρ = ρ(h) of the ISA ([`crate::atmosphere`]),
//! written into `airspeed` and `density` as if given, and the Mach of the aerodynamics
//! (`[flow] mach`, which may then be left out; given, it must agree). `airspeed` or `density`
//! beside them, or both forms at once, contradict and are errors. So a sweep over
//! `flight.altitude`, `flight.mach` or `flight.equivalent_airspeed` moves the airspeed, the
//! density and (where it changes) the aerodynamics together.

use crate::atmosphere::{Atmosphere, RHO0};

use super::file::ScenarioFile;
use super::{Checked, Validator};

/// The altitudes a flight point may have, m (the ISA's layers as [`crate::atmosphere`] has
/// them).
pub const ALTITUDE_RANGE_M: (f64, f64) = (-1000.0, 20_000.0);

/// Two Mach numbers closer than this agree (`[flow] mach` against the flight point's).
pub const MACH_AGREEMENT: f64 = 1e-6;

impl Validator<'_> {
    /// Resolves a flight point in `[flight]` into its airspeed and density (in place) and
    /// returns the Mach number of the aerodynamics (`[flow] mach`, or the flight point's).
    pub(super) fn flight_point(&self, input: &mut ScenarioFile) -> Checked<f64> {
        let flow = input.flow.as_ref().map(|f| f.mach);
        let Some(f) = input.flight.as_mut() else {
            return flow.ok_or_else(|| self.missing_flow());
        };
        let (key, given) = match (f.mach, f.equivalent_airspeed) {
            (None, None) => return flow.ok_or_else(|| self.missing_flow()),
            (Some(_), Some(_)) => {
                return Err(self.error(
                    "flight.equivalent_airspeed",
                    "contradicts flight.mach: a flight point is mach or equivalent_airspeed \
                     with altitude; give one",
                ));
            }
            (Some(m), None) => ("flight.mach", m),
            (None, Some(v)) => ("flight.equivalent_airspeed", v),
        };
        for (other, present) in [
            ("flight.airspeed", f.airspeed.is_some()),
            ("flight.density", f.density.is_some()),
        ] {
            if present {
                return Err(self.error(
                    other,
                    format!(
                        "contradicts {key}: with {key} and altitude the airspeed and the density \
                         follow from the standard atmosphere; give one or the other"
                    ),
                ));
            }
        }
        let Some(altitude) = f.altitude else {
            return Err(self.error(
                "flight.altitude",
                format!(
                    "missing: {key} needs the altitude ({}) of the flight point",
                    self.units.length()
                ),
            ));
        };
        let metre = self.units.metre();
        let altitude_m = self.finite("flight.altitude", altitude)? * metre;
        if !(ALTITUDE_RANGE_M.0..=ALTITUDE_RANGE_M.1).contains(&altitude_m) {
            return Err(self.error(
                "flight.altitude",
                format!(
                    "{altitude} {} is outside the standard atmosphere's {} m to {} m",
                    self.units.length(),
                    ALTITUDE_RANGE_M.0,
                    ALTITUDE_RANGE_M.1
                ),
            ));
        }
        let air = Atmosphere::at(altitude_m);
        let given = self.finite(key, given)?;
        let airspeed_si = if key == "flight.mach" {
            if !(given > 0.0 && given < 1.0) {
                return Err(self.error(
                    key,
                    format!("must be in (0, 1) (subsonic flight), got {given}"),
                ));
            }
            given * air.speed_of_sound
        } else {
            if given <= 0.0 {
                return Err(self.error(
                    key,
                    format!("must be > 0 ({}, EAS), got {given}", self.units.speed()),
                ));
            }
            // EAS: ½ ρ0 EAS² = ½ ρ TAS².
            given * metre * (RHO0 / air.density).sqrt()
        };
        let mach = airspeed_si / air.speed_of_sound;
        if mach >= 1.0 {
            return Err(self.error(
                key,
                format!(
                    "{given} at {altitude} {} is M = {mach:.3}: not subsonic",
                    self.units.length()
                ),
            ));
        }
        if let Some(flow) = flow
            && (flow - mach).abs() > MACH_AGREEMENT
        {
            return Err(self.error(
                "flow.mach",
                format!(
                    "{flow} contradicts the flight point ({key} = {given} at altitude {altitude} \
                     {}: M = {mach:.6}); leave [flow] mach out (it follows) or give the same",
                    self.units.length()
                ),
            ));
        }
        f.airspeed = Some(airspeed_si / metre);
        f.density = Some(air.density / self.units.kilogram_per_cubic_metre());
        Ok(mach)
    }

    fn missing_flow(&self) -> super::InputError {
        self.error(
            "flow.mach",
            "missing: the Mach number of the aerodynamics ([flow] mach), or a flight point \
             ([flight] mach or equivalent_airspeed with altitude) it follows from",
        )
    }
}
