//! summary.json's `load_stations`: the stations, what their loads include, and their
//! correlated loads ([`crate::pipeline::correlated`]).

use serde_json::{Value, json};

use crate::pipeline::correlated::station_peaks;
use crate::pipeline::{Case, RunResult};
use crate::structure::inertia::MassModel;

/// What the station loads include, in words for summary.json.
pub fn inertia_note(case: &Case) -> String {
    match case.plant.as_ref().map(|p| &p.structure.masses) {
        None => "none: no structure, the station loads are aerodynamic only".into(),
        Some(MassModel::Unknown) => "none: the structure gives no masses (a modal file without \
             a `mass` column), so the station loads are aerodynamic only"
            .into(),
        Some(MassModel::Points(p)) => format!(
            "aerodynamic minus inertial: {} lumped masses of the mode file",
            p.len()
        ),
        Some(MassModel::Beam { .. }) => "aerodynamic minus inertial: the beam's mass per length \
             at its centre of gravity and its rotary inertia"
            .into(),
    }
}

/// summary.json's `load_stations`: the stations, what their loads include, and the
/// correlated loads at each quantity's max and min (`correlated.<quantity>.<max|min>` =
/// {time, shear, bending, torsion}).
pub fn summary_value(case: &Case, result: &RunResult) -> Value {
    let units = case.units;
    let peaks = station_peaks(case, result);
    let b = case.semichord;
    let stations: Vec<Value> = case
        .model
        .load_stations
        .iter()
        .map(|s| {
            let mut correlated = serde_json::Map::new();
            for p in peaks.iter().filter(|p| p.station == s.name) {
                let entry = correlated
                    .entry(p.quantity.clone())
                    .or_insert_with(|| json!({}));
                entry[&p.extreme] = json!({"time": p.time, "shear": p.shear,
                                           "bending": p.bending, "torsion": p.torsion});
            }
            json!({
                "name": s.name,
                "surface": case.model.mesh.surfaces[s.surface].name,
                "eta": s.eta, "y": s.y * b, "axis_x": s.axis_x * b,
                "correlated": correlated,
            })
        })
        .collect();
    json!({
        "inertia": inertia_note(case),
        "units": {"shear": units.force(), "bending": units.moment(), "torsion": units.moment()},
        "stations": stations,
    })
}
