//! `[[load_station]]`: streamwise cuts of a surface where the internal loads are summed
//! ([`crate::aero::station`]), and their inertial parts from the structure's masses
//! ([`crate::structure::inertia`]).

use std::collections::HashSet;

use crate::aero::LoadStation;
use crate::geometry::{FRACTION_TOLERANCE, Mesh};
use crate::statespace::{Plant, StationOutputs};
use crate::structure::inertia::{Cut, MassModel};

use super::file::LoadStationInput;
use super::{Checked, Validator};

impl Validator<'_> {
    /// The stations (lengths over `b`) and, with a plant, their inertial parts, which are set
    /// on `plant`.
    pub(super) fn load_stations(
        &self,
        input: &[LoadStationInput],
        mesh: &Mesh,
        plant: Option<&mut Plant>,
        b: f64,
    ) -> Checked<Vec<LoadStation>> {
        if let Some(p) = &plant
            && p.structure.kind == "section"
            && !input.is_empty()
        {
            return Err(self.error(
                "load_station",
                "a section model ([structure] kind = \"section\") has no span to cut: load \
                 stations need kind = \"beam\" or \"modal\"",
            ));
        }
        let mut names = HashSet::new();
        let mut stations = Vec::new();
        for (i, s) in input.iter().enumerate() {
            let key = format!("load_station[{i}]");
            let name_ok = !s.name.is_empty()
                && s.name.len() <= 100
                && s.name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_'));
            if !name_ok {
                return Err(self.error(
                    format!("{key}.name"),
                    format!(
                        "`{}` is not allowed: use 1-100 letters, digits, '-' or '_'",
                        s.name
                    ),
                ));
            }
            if !names.insert(s.name.clone()) {
                return Err(self.error(
                    format!("{key}.name"),
                    format!("duplicate load station name `{}`", s.name),
                ));
            }
            let Some(surface) = mesh.surfaces.iter().position(|x| x.name == s.surface) else {
                let known: Vec<_> = mesh.surfaces.iter().map(|x| x.name.as_str()).collect();
                return Err(self.error(
                    format!("{key}.surface"),
                    format!(
                        "unknown surface `{}`; defined: {}",
                        s.surface,
                        known.join(", ")
                    ),
                ));
            };
            let spec = &mesh.surfaces[surface];
            let eta = self.finite(&format!("{key}.eta"), s.eta)?;
            if !(0.0..1.0).contains(&eta) {
                return Err(self.error(
                    format!("{key}.eta"),
                    format!(
                        "must be a span fraction of surface `{}` in [0, 1) (0 = root side; a \
                         station at the tip carries nothing), got {eta}",
                        s.surface
                    ),
                ));
            }
            // On an element boundary, so every element is wholly in or out.
            let Some(&eta) = spec
                .span_divisions
                .iter()
                .find(|d| (*d - eta).abs() <= FRACTION_TOLERANCE)
            else {
                let below = spec.span_divisions.iter().rev().find(|d| **d < eta);
                let above = spec.span_divisions.iter().find(|d| **d > eta);
                return Err(self.error(
                    format!("{key}.eta"),
                    format!(
                        "{eta} cuts through elements of surface `{}`: a station must lie on a \
                         spanwise element boundary (the nearest are {} and {}); move it or \
                         add the division",
                        s.surface,
                        below.map_or("-".into(), |v| v.to_string()),
                        above.map_or("-".into(), |v| v.to_string()),
                    ),
                ));
            };
            let y = spec.span_y(eta);
            let direction = if spec.span_y(1.0) >= spec.span_y(0.0) {
                1.0
            } else {
                -1.0
            };
            let axis_x = match s.axis_x {
                Some(x) => self.length(&format!("{key}.axis_x"), x, b)?,
                None => default_axis(plant.as_deref(), surface, y * b)
                    .map(|x| x / b)
                    .unwrap_or_else(|| {
                        let (x_le, chord) = spec.section(eta);
                        x_le + 0.25 * chord
                    }),
            };
            stations.push(LoadStation {
                name: s.name.clone(),
                surface,
                eta,
                y,
                direction,
                axis_x,
            });
        }
        if let Some(p) = plant {
            let n = p.structure.len();
            p.stations = stations
                .iter()
                .map(|s| StationOutputs {
                    name: s.name.clone(),
                    inertia: p.structure.masses.station_inertia(
                        &Cut {
                            surface: s.surface,
                            y: s.y * b,
                            direction: s.direction,
                            axis_x: s.axis_x * b,
                        },
                        n,
                    ),
                })
                .collect();
        }
        Ok(stations)
    }
}

/// The beam's elastic axis x where it crosses y (length unit), for a station on the beam's
/// surface.
fn default_axis(plant: Option<&Plant>, surface: usize, y: f64) -> Option<f64> {
    let MassModel::Beam { modes, surface: s } = &plant?.structure.masses else {
        return None;
    };
    if *s != surface {
        return None;
    }
    let beam = &modes.beam;
    let (e, _) = beam.frame();
    Some(beam.root[0] + (y - beam.root[1]) / e[1] * e[0])
}
