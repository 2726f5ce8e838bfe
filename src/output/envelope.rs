//! The loads envelope of a sweep with load stations: `loads_envelope.json` / `.csv` (every
//! case's correlated loads at the peaks of each station quantity,
//! [`crate::pipeline::correlated`]) and `potato_<station>.svg` (torsion against bending:
//! every case's points, their convex hull, the critical cases labelled). Written for a
//! whole sweep (an unsharded run, or `doublet sweep-summary` after the shards).
//!
//! The critical case of a station and quantity is the case with the largest |value| of that
//! quantity among its correlated points (the first such in case order).
//!
//! With `[trim]` (a case's 1 g trimmed loads, [`crate::pipeline::correlated::steady_loads`])
//! each point also carries its `total` = the case's steady loads + the increment (CS
//! 25.341(a): the limit gust load is the 1 g load plus the gust's increment, both signs), each
//! station its `steady` loads, the totals' hull `hull_total_bending_torsion` and their
//! critical cases `critical_total`; the CSV adds `total_shear,total_bending,total_torsion,
//! critical_total_for`; the potato plot draws the totals and their hull beside the
//! increments'.

use std::fmt::Write as _;
use std::path::Path;

use serde_json::{Value, json};

use crate::aero::StationQuantity;
use crate::aero::station::station_output_name;
use crate::files::{OutputError, Staged};
use crate::pipeline::correlated::{CorrelatedLoads, SteadyLoads};
use crate::pipeline::sweep::CaseRow;
use crate::plot::{Corner, Figure, Series};

/// One point of the envelope: a case's correlated loads.
struct Point<'a> {
    index: usize,
    case: &'a str,
    loads: &'a CorrelatedLoads,
    /// The case's 1 g loads at this station, with `[trim]`.
    steady: Option<&'a SteadyLoads>,
}

impl Point<'_> {
    /// Steady + increment of `quantity`, with `[trim]`.
    fn total(&self, quantity: StationQuantity) -> Option<f64> {
        self.steady
            .map(|s| s.load(quantity) + self.loads.load(quantity))
    }
}

/// The stations of the rows, in first-seen order.
fn stations(rows: &[CaseRow]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for r in rows {
        for c in &r.correlated_loads {
            if !out.contains(&c.station) {
                out.push(c.station.clone());
            }
        }
    }
    out
}

fn points<'a>(rows: &'a [CaseRow], station: &str) -> Vec<Point<'a>> {
    rows.iter()
        .flat_map(|r| {
            r.correlated_loads
                .iter()
                .filter(move |c| c.station == station)
                .map(move |c| Point {
                    index: r.index,
                    case: &r.name,
                    loads: c,
                    steady: r.steady_loads.iter().find(|s| s.station == station),
                })
        })
        .collect()
}

/// Indices of the convex hull of `xy`, counter-clockwise from the lowest-x point (Andrew's
/// monotone chain, A. M. Andrew, Inf. Process. Lett. 9(5), 1979); collinear points dropped.
pub fn convex_hull(xy: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..xy.len()).collect();
    order.sort_by(|&a, &b| {
        xy[a]
            .0
            .total_cmp(&xy[b].0)
            .then(xy[a].1.total_cmp(&xy[b].1))
    });
    order.dedup_by(|a, b| xy[*a] == xy[*b]);
    if order.len() < 3 {
        return order;
    }
    let cross = |o: usize, a: usize, b: usize| {
        (xy[a].0 - xy[o].0) * (xy[b].1 - xy[o].1) - (xy[a].1 - xy[o].1) * (xy[b].0 - xy[o].0)
    };
    let mut hull: Vec<usize> = Vec::with_capacity(2 * order.len());
    for pass in [order.clone(), order.iter().rev().copied().collect()] {
        let start = hull.len();
        for p in pass {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        // The last point of each chain starts the other.
        hull.pop();
    }
    hull
}

/// The critical point of `quantity`: the largest |value| (the first in case order).
fn critical(points: &[Point], quantity: StationQuantity) -> Option<usize> {
    let mut best: Option<usize> = None;
    for (i, p) in points.iter().enumerate() {
        if best.is_none_or(|b| p.loads.load(quantity).abs() > points[b].loads.load(quantity).abs())
        {
            best = Some(i);
        }
    }
    best
}

fn point_json(p: &Point) -> Value {
    let mut v = json!({"index": p.index, "case": p.case, "quantity": p.loads.quantity,
           "extreme": p.loads.extreme, "time": p.loads.time, "shear": p.loads.shear,
           "bending": p.loads.bending, "torsion": p.loads.torsion});
    if let (Some(shear), Some(bending), Some(torsion)) = (
        p.total(StationQuantity::Shear),
        p.total(StationQuantity::Bending),
        p.total(StationQuantity::Torsion),
    ) {
        v["total"] = json!({"shear": shear, "bending": bending, "torsion": torsion});
    }
    v
}

/// The point of largest |steady + increment| of `quantity` (the first such), with `[trim]`.
fn critical_total(points: &[Point], quantity: StationQuantity) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, p) in points.iter().enumerate() {
        let v = p.total(quantity)?.abs();
        if v.is_finite() && best.is_none_or(|(_, b)| v > b) {
            best = Some((i, v));
        }
    }
    best.map(|(i, _)| i)
}

/// loads_envelope.json: per station its points, the hull in the torsion-bending plane (as
/// indices into `points`, counter-clockwise) and the critical point per quantity.
/// `output_units` maps output names to units (the sweep summary's `units`).
pub fn envelope_json(scenario: &str, output_units: &Value, rows: &[CaseRow]) -> Value {
    let mut rows = rows.to_vec();
    rows.sort_by_key(|r| r.index);
    let stations: Vec<Value> = stations(&rows)
        .iter()
        .map(|s| {
            let pts = points(&rows, s);
            let xy: Vec<(f64, f64)> = pts
                .iter()
                .map(|p| (p.loads.bending, p.loads.torsion))
                .collect();
            let mut crit = serde_json::Map::new();
            for q in StationQuantity::ALL {
                if let Some(i) = critical(&pts, q) {
                    crit.insert(q.name().into(), point_json(&pts[i]));
                }
            }
            let unit = |q: StationQuantity| {
                output_units[station_output_name(s, q)]
                    .as_str()
                    .unwrap_or("")
                    .to_string()
            };
            let mut station = json!({
                "name": s,
                "units": {"shear": unit(StationQuantity::Shear),
                          "bending": unit(StationQuantity::Bending),
                          "torsion": unit(StationQuantity::Torsion)},
                "points": pts.iter().map(point_json).collect::<Vec<_>>(),
                "hull_bending_torsion": convex_hull(&xy),
                "critical": crit,
            });
            if let Some(steady) = pts.first().and_then(|p| p.steady) {
                let totals: Vec<(f64, f64)> = pts
                    .iter()
                    .filter_map(|p| {
                        Some((
                            p.total(StationQuantity::Bending)?,
                            p.total(StationQuantity::Torsion)?,
                        ))
                    })
                    .collect();
                let mut crit = serde_json::Map::new();
                for q in StationQuantity::ALL {
                    if let Some(i) = critical_total(&pts, q) {
                        crit.insert(q.name().into(), point_json(&pts[i]));
                    }
                }
                station["steady"] = json!({"shear": steady.shear, "bending": steady.bending,
                                           "torsion": steady.torsion});
                if totals.len() == pts.len() {
                    station["hull_total_bending_torsion"] = json!(convex_hull(&totals));
                }
                station["critical_total"] = Value::Object(crit);
            }
            station
        })
        .collect();
    json!({
        "scenario": scenario,
        "critical_rule": "per station and quantity: the case of largest |value| among its correlated points",
        "hull": "convex hull of the (bending, torsion) points, counter-clockwise, as indices into points",
        "total": "with [trim]: a point's total is the case's 1 g trimmed loads (the station's steady) plus its increment (CS 25.341(a))",
        "stations": stations,
    })
}

/// loads_envelope.csv: one line per point,
/// `station,index,case,quantity,extreme,time,shear,bending,torsion,on_hull,critical_for`.
pub fn envelope_csv(envelope: &Value) -> String {
    let with_totals = envelope["stations"]
        .as_array()
        .into_iter()
        .flatten()
        .any(|s| s.get("steady").is_some());
    let mut s = String::from(
        "station,index,case,quantity,extreme,time,shear,bending,torsion,on_hull,critical_for",
    );
    s.push_str(if with_totals {
        ",total_shear,total_bending,total_torsion,critical_total_for\n"
    } else {
        "\n"
    });
    for station in envelope["stations"].as_array().into_iter().flatten() {
        let name = station["name"].as_str().unwrap_or("");
        let hull: Vec<u64> = station["hull_bending_torsion"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(Value::as_u64)
            .collect();
        for (i, p) in station["points"]
            .as_array()
            .into_iter()
            .flatten()
            .enumerate()
        {
            let critical_for: Vec<&str> = StationQuantity::ALL
                .iter()
                .map(|q| q.name())
                .filter(|q| station["critical"][q] == *p)
                .collect();
            let f = |k: &str| p[k].as_f64().unwrap_or(f64::NAN);
            let _ = write!(
                s,
                "{name},{},{},{},{},{},{:e},{:e},{:e},{},{}",
                p["index"],
                p["case"].as_str().unwrap_or(""),
                p["quantity"].as_str().unwrap_or(""),
                p["extreme"].as_str().unwrap_or(""),
                f("time"),
                f("shear"),
                f("bending"),
                f("torsion"),
                hull.contains(&(i as u64)),
                critical_for.join(";")
            );
            if with_totals {
                let t = |k: &str| p["total"][k].as_f64().unwrap_or(f64::NAN);
                let critical_total_for: Vec<&str> = StationQuantity::ALL
                    .iter()
                    .map(|q| q.name())
                    .filter(|q| station["critical_total"][q] == *p)
                    .collect();
                let _ = write!(
                    s,
                    ",{:e},{:e},{:e},{}",
                    t("shear"),
                    t("bending"),
                    t("torsion"),
                    critical_total_for.join(";")
                );
            }
            s.push('\n');
        }
    }
    s
}

/// A station's correlated (bending, torsion) points, each read from `pick(point)`, and the
/// closed polygon of its convex hull (the point indices under `hull_key`).
fn points_and_hull(
    station: &Value,
    pick: impl Fn(&Value) -> &Value,
    hull_key: &str,
) -> (Vec<(f64, f64)>, Vec<(f64, f64)>) {
    let points: Vec<(f64, f64)> = station["points"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|p| {
            let p = pick(p);
            (
                p["bending"].as_f64().unwrap_or(0.0),
                p["torsion"].as_f64().unwrap_or(0.0),
            )
        })
        .collect();
    let mut hull: Vec<(f64, f64)> = station[hull_key]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|i| points.get(i.as_u64()? as usize).copied())
        .collect();
    if let Some(&first) = hull.first() {
        hull.push(first);
    }
    (points, hull)
}

/// potato_<station>.svg for every station of an envelope.
fn stage_potatoes(staged: &mut Staged, dir: &Path, envelope: &Value) -> Result<(), OutputError> {
    for station in envelope["stations"].as_array().into_iter().flatten() {
        let units = &station["units"];
        let name = station["name"].as_str().unwrap_or("");
        let (pts, hull) = points_and_hull(station, |p| p, "hull_bending_torsion");
        let mut series = vec![
            Series {
                label: format!("correlated loads ({} points)", pts.len()),
                points: pts.clone(),
                dashed: false,
                colour: 0,
                markers: true,
            },
            Series {
                label: "convex hull".into(),
                points: hull,
                dashed: false,
                colour: 1,
                markers: false,
            },
        ];
        if station.get("steady").is_some() {
            let (totals, hull) =
                points_and_hull(station, |p| &p["total"], "hull_total_bending_torsion");
            series.push(Series {
                label: "1 g + increment".into(),
                points: totals,
                dashed: false,
                colour: 2,
                markers: true,
            });
            series.push(Series {
                label: "1 g + increment: hull".into(),
                points: hull,
                dashed: true,
                colour: 2,
                markers: false,
            });
        }
        for (colour, q) in [(3, "bending"), (4, "torsion")] {
            let c = &station["critical"][q];
            if let (Some(b), Some(t)) = (c["bending"].as_f64(), c["torsion"].as_f64()) {
                series.push(Series {
                    label: format!(
                        "critical |{q}|: {} ({} {})",
                        c["case"].as_str().unwrap_or(""),
                        c["quantity"].as_str().unwrap_or(""),
                        c["extreme"].as_str().unwrap_or("")
                    ),
                    points: vec![(b, t)],
                    dashed: false,
                    colour,
                    markers: true,
                });
            }
        }
        let x_label = format!("bending ({})", units["bending"].as_str().unwrap_or(""));
        let y_label = format!("torsion ({})", units["torsion"].as_str().unwrap_or(""));
        Figure {
            title: format!(
                "{}: station {name}",
                envelope["scenario"].as_str().unwrap_or("")
            ),
            x_label: &x_label,
            y_label: &y_label,
            series,
            legend: Corner::emptiest(&pts),
        }
        .render()
        .and_then(|svg| staged.write(&dir.join(format!("potato_{name}.svg")), svg.as_bytes()))?;
    }
    Ok(())
}

/// Writes loads_envelope.json, loads_envelope.csv and the potato plots into `dir` when the
/// rows carry correlated loads; returns whether it did.
pub fn write_envelope(
    dir: &Path,
    scenario: &str,
    output_units: &Value,
    rows: &[CaseRow],
) -> Result<bool, OutputError> {
    let mut staged = Staged::new();
    let wrote = stage_envelope(&mut staged, dir, scenario, output_units, rows)?;
    staged.commit()?;
    Ok(wrote)
}

/// [`write_envelope`] into `staged` (written with the other files staged there).
pub fn stage_envelope(
    staged: &mut Staged,
    dir: &Path,
    scenario: &str,
    output_units: &Value,
    rows: &[CaseRow],
) -> Result<bool, OutputError> {
    if rows.iter().all(|r| r.correlated_loads.is_empty()) {
        return Ok(false);
    }
    let envelope = envelope_json(scenario, output_units, rows);
    staged.write(
        &dir.join("loads_envelope.json"),
        serde_json::to_string_pretty(&envelope)?.as_bytes(),
    )?;
    staged.write(
        &dir.join("loads_envelope.csv"),
        envelope_csv(&envelope).as_bytes(),
    )?;
    stage_potatoes(staged, dir, &envelope)?;
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::convex_hull;

    #[test]
    fn hull_of_a_square_with_inner_and_edge_points() {
        let xy = [
            (0.0, 0.0),
            (1.0, 0.5),
            (2.0, 0.0),
            (2.0, 2.0),
            (1.0, 0.0), // on an edge: dropped
            (0.0, 2.0),
            (0.5, 1.5),
            (2.0, 2.0), // repeated
        ];
        assert_eq!(convex_hull(&xy), vec![0, 2, 3, 5]);
        assert_eq!(convex_hull(&[(1.0, 1.0)]), vec![0]);
        assert_eq!(convex_hull(&[]), Vec::<usize>::new());
    }
}
