//! The consistent unit system of a scenario (`[reference] units`): every dimensional input
//! and output is in it, time always in seconds and angles in radians. The numerics never
//! depend on the system (the equations are consistent in any of them) except where a
//! physical constant or a rule tabulated in SI enters: standard gravity for load factors,
//! the ISA speed of sound, and the CS-25 gust rules (applied in SI and converted,
//! [`crate::sim::gust::GustInput::validate_in`]). The labels name the units in text, JSON
//! and logs.

/// A consistent system: length, mass and force units with F = M L / s².
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UnitSystem {
    /// m, kg, N, Pa.
    #[default]
    Si,
    /// mm, tonne, N, MPa (the FE modeller's system).
    MillimetreTonne,
    /// in, lbf s²/in, lbf, psi.
    InchPound,
    /// ft, slug, lbf, lbf/ft².
    FootSlug,
}

impl UnitSystem {
    /// The names accepted by `[reference] units`.
    pub const NAMES: [&'static str; 4] = ["SI", "mm-t-s", "in-lbf-s", "ft-slug-s"];

    pub fn from_name(name: &str) -> Option<UnitSystem> {
        match name {
            "SI" => Some(UnitSystem::Si),
            "mm-t-s" => Some(UnitSystem::MillimetreTonne),
            "in-lbf-s" => Some(UnitSystem::InchPound),
            "ft-slug-s" => Some(UnitSystem::FootSlug),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            UnitSystem::Si => "SI",
            UnitSystem::MillimetreTonne => "mm-t-s",
            UnitSystem::InchPound => "in-lbf-s",
            UnitSystem::FootSlug => "ft-slug-s",
        }
    }

    /// One length unit in metres (exact by definition: 1 in = 0.0254 m, 1 ft = 0.3048 m).
    pub fn metre(self) -> f64 {
        match self {
            UnitSystem::Si => 1.0,
            UnitSystem::MillimetreTonne => 1e-3,
            UnitSystem::InchPound => 0.0254,
            UnitSystem::FootSlug => 0.3048,
        }
    }

    /// One mass unit in kilograms (t = 1000 kg; 1 lbf s²/in = 4.4482216152605 N s² / 0.0254 m;
    /// 1 slug = 4.4482216152605 / 0.3048 kg).
    pub fn kilogram(self) -> f64 {
        match self {
            UnitSystem::Si => 1.0,
            UnitSystem::MillimetreTonne => 1e3,
            UnitSystem::InchPound => 4.448_221_615_260_5 / 0.0254,
            UnitSystem::FootSlug => 4.448_221_615_260_5 / 0.3048,
        }
    }

    /// One density unit (mass / length³) in kg/m³.
    pub fn kilogram_per_cubic_metre(self) -> f64 {
        self.kilogram() / self.metre().powi(3)
    }

    pub fn length(self) -> &'static str {
        match self {
            UnitSystem::Si => "m",
            UnitSystem::MillimetreTonne => "mm",
            UnitSystem::InchPound => "in",
            UnitSystem::FootSlug => "ft",
        }
    }

    pub fn mass(self) -> &'static str {
        match self {
            UnitSystem::Si => "kg",
            UnitSystem::MillimetreTonne => "t",
            UnitSystem::InchPound => "lbf s^2/in",
            UnitSystem::FootSlug => "slug",
        }
    }

    pub fn force(self) -> &'static str {
        match self {
            UnitSystem::Si | UnitSystem::MillimetreTonne => "N",
            UnitSystem::InchPound | UnitSystem::FootSlug => "lbf",
        }
    }

    pub fn pressure(self) -> &'static str {
        match self {
            UnitSystem::Si => "Pa",
            UnitSystem::MillimetreTonne => "MPa",
            UnitSystem::InchPound => "psi",
            UnitSystem::FootSlug => "lbf/ft^2",
        }
    }

    pub fn speed(self) -> String {
        format!("{}/s", self.length())
    }

    pub fn acceleration(self) -> String {
        format!("{}/s^2", self.length())
    }

    pub fn moment(self) -> String {
        format!("{} {}", self.force(), self.length())
    }

    /// Mass per volume; for in-lbf-s "lbf s^2/in^4".
    pub fn density(self) -> String {
        match self {
            UnitSystem::InchPound => "lbf s^2/in^4".into(),
            other => format!("{}/{}^3", other.mass(), other.length()),
        }
    }

    /// Standard gravity g₀ = 9.80665 m/s² (CGPM 1901) in this system's length unit per s².
    pub fn standard_gravity(self) -> f64 {
        9.80665 / self.metre()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each system is consistent: its force unit is its mass unit times its length unit per
    /// s², checked in SI (1 lbf = 4.4482216152605 N, 1 lbf s²/in = 175.126835... kg, 1 slug =
    /// 14.5939029... kg), and every name round-trips.
    #[test]
    fn systems_are_consistent_and_named() {
        let lbf = 4.448_221_615_260_5;
        // (kg per mass unit, N per force unit)
        for (system, kg, newton) in [
            (UnitSystem::Si, 1.0, 1.0),
            (UnitSystem::MillimetreTonne, 1000.0, 1.0),
            (UnitSystem::InchPound, lbf / 0.0254, lbf),
            (UnitSystem::FootSlug, lbf / 0.3048, lbf),
        ] {
            assert!(
                (system.kilogram() - kg).abs() < 1e-12 * kg,
                "{}",
                system.name()
            );
            let f = kg * system.metre();
            assert!((f - newton).abs() < 1e-12 * newton, "{}", system.name());
            assert_eq!(UnitSystem::from_name(system.name()), Some(system));
        }
        assert_eq!(UnitSystem::default(), UnitSystem::Si);
        assert!((UnitSystem::InchPound.standard_gravity() - 386.088_582_677).abs() < 1e-6);
        assert!((UnitSystem::FootSlug.standard_gravity() - 32.174_048_556).abs() < 1e-6);
        assert_eq!(UnitSystem::from_name("si"), None);
    }
}
