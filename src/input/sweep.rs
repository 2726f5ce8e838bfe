//! Parameter sweeps of `doublet run`: a `[sweep]` table lists values of one parameter, and
//! every value (a *case*) runs the whole chain into its own folder.
//!
//! ```toml
//! [sweep]
//! parameter = "gust.gradient"   # | "flight.airspeed" | "flow.mach" | "command.frequency_hz"
//! values = [9, 20, 40, 60, 80, 107]
//! ```
//!
//! Each case is the scenario file with the parameter set to the value (and `[sweep]` left
//! out), validated exactly like a plain scenario, so a case's results are those of a plain
//! `doublet run` of that file. `command.frequency_hz` sets `frequency_hz` of every
//! `[[command]]` of kind "sine". Cases that share the Mach number (every sweep but
//! `flow.mach`) share one GAF table and Roger fit (the fit is in reduced frequency; airspeed,
//! density, gust and commands enter only the state space and its inputs).
//!
//! The fits are made one after the other (the DPM assembly is itself parallel and each holds
//! its AIC matrix); the time simulations, which need little memory, run in parallel (rayon).
//!
//! Output, under `logs/<name>/` (or `--out`): one folder per case, `<parameter>=<value>`
//! (e.g. `gust.gradient=40`; characters other than letters, digits, `.`, `-`, `_`, `=`
//! replaced by `_`), holding the usual model.json, timeseries.csv, summary.json and plots;
//! and `sweep_summary.json` / `sweep_summary.csv`: one row per case with the peak |value| of
//! every output, the critical case of every output (the largest peak |value|) and the
//! overall critical case (largest |root_bending_moment|; `lift` when the model has no root
//! bending moment output).
//!
//! `--shard i/n` runs only the cases whose index (0-based, in `values` order) is ≡ i mod n
//! and writes `sweep_summary.shard-i-of-n.json` / `.csv` instead; `doublet sweep-summary DIR`
//! merges the shard summaries found in DIR into `sweep_summary.json` / `.csv`.

use std::collections::HashSet;
use std::path::Path;

use rayon::prelude::*;
use serde::Deserialize;

use crate::input::InputError;
use crate::pipeline::sweep::{Shard, Sweep, SweepCase};
use crate::sim::gust::{MAX_GRADIENT, MIN_GRADIENT};
use crate::units::UnitSystem;

/// The parameters a sweep may vary, with what each value must be.
pub const PARAMETERS: [(&str, &str); 8] = [
    (
        "gust.gradient",
        "the gust gradient H, in [9, 107] m (CS 25.341(a)(3)) in the file's length unit; needs [gust] kind = \"one_minus_cosine\"",
    ),
    ("flight.airspeed", "the true airspeed (m/s in SI), > 0"),
    (
        "flow.mach",
        "the Mach number of the aerodynamics, in [0, 1)",
    ),
    (
        "command.frequency_hz",
        "the frequency in Hz of every [[command]] of kind \"sine\", >= 0 and below the Nyquist \
         frequency 1/(2 simulation.time_step)",
    ),
    (
        "gust.sign",
        "1 (upward gust) or -1 (downward); needs [gust] kind = \"one_minus_cosine\" or \
         \"sharp_edged\"",
    ),
    (
        "flight.altitude",
        "the altitude of the flight point in the file's length unit, -1000 m to 20 000 m; needs \
         [flight] mach or equivalent_airspeed (the airspeed and density follow)",
    ),
    (
        "flight.mach",
        "the flight Mach number, in (0, 1); needs [flight] mach with altitude",
    ),
    (
        "flight.equivalent_airspeed",
        "the equivalent airspeed, > 0; needs [flight] equivalent_airspeed with altitude",
    ),
];

/// `[sweep]` as written: one parameter and its values, or `[sweep.grid]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepInput {
    parameter: Option<String>,
    values: Option<Vec<f64>>,
    grid: Option<toml::Table>,
}

/// Parses `--shard i/n` (0 <= i < n, n >= 1).
pub fn parse_shard(text: &str) -> Result<Shard, String> {
    let bad = || format!("`{text}`: expected i/n with integers 0 <= i < n (e.g. 0/4)");
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let index: usize = i.trim().parse().map_err(|_| bad())?;
    let count: usize = n.trim().parse().map_err(|_| bad())?;
    if count == 0 {
        return Err(format!("`{text}`: the shard count n must be >= 1"));
    }
    if index >= count {
        return Err(format!(
            "`{text}`: the shard index must satisfy 0 <= i < n = {count}, got i = {index}"
        ));
    }
    Ok(Shard { index, count })
}

/// The folder name of a case: `<parameter>=<value>`, with every character other than ASCII
/// letters, digits, `.`, `-`, `_` and `=` replaced by `_` (no separator, no path escape).
pub fn case_name(parameter: &str, value: f64) -> String {
    format!("{parameter}={value}")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_' | '=') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn invalid(file: &Path, key: &str, message: impl std::fmt::Display) -> InputError {
    InputError::Invalid {
        file: file.to_path_buf(),
        key: key.into(),
        message: message.to_string(),
    }
}

/// Reads a scenario file; `Ok(None)` when it has no `[sweep]` table.
pub fn load(file: &Path) -> Result<Option<Sweep>, InputError> {
    load_selected(file, None)
}

/// [`load`] keeping only the cases `shard` selects ([`parse_selected`]).
pub fn load_selected(file: &Path, shard: Option<Shard>) -> Result<Option<Sweep>, InputError> {
    let text = std::fs::read_to_string(file).map_err(|source| InputError::Io {
        file: file.to_path_buf(),
        source,
    })?;
    parse_selected(&text, file, shard)
}

/// Parses scenario text with a `[sweep]` table into its validated cases (`Ok(None)` without
/// the table); `file` is used in messages and to resolve the scenario's file references.
pub fn parse(text: &str, file: &Path) -> Result<Option<Sweep>, InputError> {
    parse_selected(text, file, None)
}

/// [`parse`], keeping only the cases `shard` selects (`Sweep::cases_total` counts them all):
/// a shard of a 100 000-case campaign holds its own cases only. Every case's values and name
/// are checked; the whole-scenario validation is made for the kept cases (and the first),
/// in parallel: each shard validates the cases it runs.
pub fn parse_selected(
    text: &str,
    file: &Path,
    shard: Option<Shard>,
) -> Result<Option<Sweep>, InputError> {
    let mut table: toml::Table = match toml::from_str(text) {
        Ok(t) => t,
        // The scenario parser gives the syntax error in its usual form.
        Err(_) => {
            super::parse(text, file)?;
            return Err(InputError::Syntax {
                file: file.to_path_buf(),
                message: "not a TOML table".into(),
            });
        }
    };
    let Some(raw) = table.remove("sweep") else {
        return Ok(None);
    };
    let input: SweepInput = raw.try_into().map_err(|e: toml::de::Error| {
        invalid(
            file,
            "sweep",
            format!(
                "{}; allowed keys: parameter (one of {}) and values (a list of numbers), or a \
                 [sweep.grid] table of parameter = [values]",
                e.to_string().trim_end(),
                allowed_names()
            ),
        )
    })?;
    let sweep_axes = axes(file, input)?;
    check_compatible(file, &sweep_axes.axes, &|p| format!("sweep.grid.\"{p}\""))?;
    for (i, (parameter, _)) in sweep_axes.axes.iter().enumerate() {
        // The one-parameter form names `sweep.parameter` for a missing target table.
        let key = if sweep_axes.grid {
            sweep_axes.key(i)
        } else {
            "sweep.parameter".to_string()
        };
        check_target(&table, parameter).map_err(|m| invalid(file, &key, m))?;
    }
    let axes = &sweep_axes.axes;
    let mut names = HashSet::new();
    // The Cartesian product in the order written: the last parameter varies fastest. First
    // the cheap checks of every case, in order, up to the first that fails; then the
    // scenario validation of the kept cases in parallel; the first error in case order wins,
    // as in one pass.
    let count: usize = axes.iter().map(|(_, v)| v.len()).product();
    let mut pending: Vec<(usize, String, Vec<f64>, String, toml::Table)> = Vec::new();
    let mut check_error: Option<(usize, InputError)> = None;
    for index in 0..count {
        let mut rest = index;
        let mut picks = vec![0; axes.len()];
        for (a, (_, values)) in axes.iter().enumerate().rev() {
            picks[a] = rest % values.len();
            rest /= values.len();
        }
        let keep = index == 0 || shard.is_none_or(|s| s.selects(index));
        let mut case = if keep {
            table.clone()
        } else {
            toml::Table::new()
        };
        let mut values = Vec::with_capacity(axes.len());
        let mut parts = Vec::with_capacity(axes.len());
        let mut failed = None;
        for (a, (parameter, list)) in axes.iter().enumerate() {
            let value = list[picks[a]];
            let key = format!("{}[{}]", sweep_axes.key(a), picks[a]);
            if let Err(m) = check_value(&table, parameter, value) {
                failed = Some(invalid(file, &key, m));
                break;
            }
            if keep {
                set_value(&mut case, parameter, value);
            }
            values.push(value);
            parts.push(case_name(parameter, value));
        }
        if let Some(e) = failed {
            check_error = Some((index, e));
            break;
        }
        let name = parts.join(GRID_SEPARATOR);
        let key = if axes.len() == 1 {
            format!("{}[{index}]", sweep_axes.key(0))
        } else {
            format!("sweep.grid (case {index}, {name})")
        };
        if !names.insert(name.clone()) {
            let e = invalid(
                file,
                &key,
                format!(
                    "{} repeats an earlier value (case `{name}`); list each value once",
                    values[0]
                ),
            );
            check_error = Some((index, e));
            break;
        }
        if keep {
            pending.push((index, name, values, key, case));
        }
    }
    let parsed: Vec<Result<SweepCase, InputError>> = pending
        .into_par_iter()
        .map(|(index, name, values, key, case)| {
            let case_text = toml::to_string(&case)
                .map_err(|e| invalid(file, &key, format!("cannot write case {name}: {e}")))?;
            let case = super::parse(&case_text, file)
                .map_err(|e| invalid(file, &key, format!("{name}: {e}")))?;
            Ok(SweepCase {
                index,
                name,
                value: values[0],
                values,
                case,
            })
        })
        .collect();
    let mut cases = Vec::with_capacity(parsed.len());
    let mut first = None;
    for c in parsed {
        let c = c?;
        if c.index == 0 {
            first = Some((c.case.name.clone(), c.case.run.is_none()));
        }
        if c.index == 0 && shard.is_some_and(|s| !s.selects(0)) {
            continue;
        }
        cases.push(c);
    }
    if let Some((_, e)) = check_error {
        return Err(e);
    }
    let (name, no_run) = first.expect("case 0 is always validated");
    if no_run {
        return Err(invalid(
            file,
            "sweep",
            "is a `doublet run` table and needs a [structure] table",
        ));
    }
    let parameters: Vec<String> = axes.iter().map(|(p, _)| p.to_string()).collect();
    Ok(Some(Sweep {
        name,
        file: file.to_path_buf(),
        parameter: parameters.join(","),
        parameters,
        cases,
        cases_total: count,
        scenario_hash: format!("{:08x}", crc32fast::hash(text.as_bytes())),
    }))
}

/// Between the parts of a grid case's name (each `<parameter>=<value>`).
pub const GRID_SEPARATOR: &str = "__";

/// The parameters of a sweep and their values, and whether they came as `[sweep.grid]`.
struct Axes {
    grid: bool,
    axes: Vec<(&'static str, Vec<f64>)>,
}

impl Axes {
    /// The key of axis `a` in messages: `sweep.values` in the one-parameter form, else
    /// `sweep.grid."<parameter>"`.
    fn key(&self, a: usize) -> String {
        if self.grid {
            format!("sweep.grid.\"{}\"", self.axes[a].0)
        } else {
            "sweep.values".to_string()
        }
    }
}

/// The parameters and their values: `parameter` + `values`, or `[sweep.grid]` in the order
/// written.
fn axes(file: &Path, input: SweepInput) -> Result<Axes, InputError> {
    let known = |key: &str, name: &str| -> Result<&'static str, InputError> {
        PARAMETERS
            .iter()
            .find(|(p, _)| *p == name)
            .map(|(p, _)| *p)
            .ok_or_else(|| {
                invalid(
                    file,
                    key,
                    format!("unknown parameter `{name}`; allowed: {}", allowed_names()),
                )
            })
    };
    let nonempty = |key: &str, values: &[f64]| {
        if values.is_empty() {
            return Err(invalid(file, key, "is empty; list at least one value"));
        }
        for (i, v) in values.iter().enumerate() {
            if values[..i].contains(v) {
                return Err(invalid(
                    file,
                    &format!("{key}[{i}]"),
                    format!("{v} repeats an earlier value; list each value once"),
                ));
            }
        }
        Ok(())
    };
    match (input.parameter, input.values, input.grid) {
        (Some(parameter), Some(values), None) => {
            let parameter = known("sweep.parameter", &parameter)?;
            nonempty("sweep.values", &values)?;
            Ok(Axes {
                grid: false,
                axes: vec![(parameter, values)],
            })
        }
        (None, None, Some(grid)) => {
            if grid.is_empty() {
                return Err(invalid(
                    file,
                    "sweep.grid",
                    format!(
                        "is empty; give parameter = [values] rows, parameters: {}",
                        allowed_names()
                    ),
                ));
            }
            let mut axes = Vec::with_capacity(grid.len());
            for (name, list) in grid {
                let key = format!("sweep.grid.\"{name}\"");
                let parameter = known(&key, &name)?;
                let values: Vec<f64> = list
                    .as_array()
                    .and_then(|a| {
                        a.iter()
                            .map(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
                            .collect()
                    })
                    .ok_or_else(|| invalid(file, &key, "must be a list of numbers"))?;
                nonempty(&key, &values)?;
                axes.push((parameter, values));
            }
            Ok(Axes { grid: true, axes })
        }
        (_, _, Some(_)) => Err(invalid(
            file,
            "sweep.grid",
            "give either parameter and values (one parameter) or a [sweep.grid] table, not both",
        )),
        (None, _, None) => Err(invalid(
            file,
            "sweep.parameter",
            format!(
                "missing: give parameter (one of {}) and values, or a [sweep.grid] table",
                allowed_names()
            ),
        )),
        (Some(_), None, None) => Err(invalid(
            file,
            "sweep.values",
            "missing: a list of the parameter's values",
        )),
    }
}

/// Parameters of one grid that would set the same thing twice or contradict each other.
/// `key` names a parameter in the message (`sweep.grid."<p>"` in a file, the parameter itself
/// for [`with_values`]).
fn check_compatible(
    file: &Path,
    axes: &[(&'static str, Vec<f64>)],
    key: &dyn Fn(&str) -> String,
) -> Result<(), InputError> {
    let has = |p: &str| axes.iter().any(|(q, _)| *q == p);
    let flight_point = [
        "flight.altitude",
        "flight.mach",
        "flight.equivalent_airspeed",
    ];
    let conflicts: [(&str, &[&str], &str); 3] = [
        (
            "flow.mach",
            &flight_point,
            "the flight point sets the Mach number of the aerodynamics",
        ),
        (
            "flight.airspeed",
            &flight_point,
            "the flight point sets the airspeed",
        ),
        (
            "flight.mach",
            &["flight.equivalent_airspeed"],
            "a flight point is mach or equivalent_airspeed, not both",
        ),
    ];
    for (a, others, why) in conflicts {
        if let Some(b) = others.iter().find(|b| has(a) && has(b)) {
            return Err(invalid(
                file,
                &key(a),
                format!("contradicts \"{b}\" in the same grid: {why}"),
            ));
        }
    }
    Ok(())
}

/// The scenario text with sweep parameters set to values (each checked as a `[sweep]` value
/// is, keyed by its parameter name; a `[sweep]` table is left out), and its validated case:
/// one case of a sweep, made by hand (the Python package's `Case.with_values`).
pub fn with_values(
    text: &str,
    file: &Path,
    values: &[(String, f64)],
) -> Result<(String, crate::pipeline::Case), InputError> {
    let mut table: toml::Table = toml::from_str(text).map_err(|e| InputError::Syntax {
        file: file.to_path_buf(),
        message: e.to_string().trim_end().to_string(),
    })?;
    table.remove("sweep");
    let mut axes = Vec::with_capacity(values.len());
    for (parameter, value) in values {
        let Some((known, _)) = PARAMETERS.iter().find(|(p, _)| p == parameter) else {
            return Err(invalid(
                file,
                parameter,
                format!("is not a sweep parameter; allowed: {}", allowed_names()),
            ));
        };
        axes.push((*known, vec![*value]));
    }
    // As in a sweep: the values checked against the scenario as written, then set together.
    check_compatible(file, &axes, &|p| p.to_string())?;
    let mut case = table.clone();
    for (parameter, list) in &axes {
        check_target(&table, parameter).map_err(|m| invalid(file, parameter, m))?;
        check_value(&table, parameter, list[0]).map_err(|m| invalid(file, parameter, m))?;
        set_value(&mut case, parameter, list[0]);
    }
    let case_text = toml::to_string(&case)
        .map_err(|e| invalid(file, "(scenario)", format!("cannot write the case: {e}")))?;
    let case = super::parse(&case_text, file)?;
    Ok((case_text, case))
}

fn allowed_names() -> String {
    PARAMETERS
        .iter()
        .map(|(p, _)| format!("\"{p}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

fn sub<'a>(table: &'a toml::Table, key: &str) -> Option<&'a toml::Table> {
    table.get(key).and_then(|v| v.as_table())
}

/// The tables the parameter lives in must exist (and fit it).
fn check_target(table: &toml::Table, parameter: &str) -> Result<(), String> {
    match parameter {
        "gust.gradient" => {
            let kind = sub(table, "gust")
                .and_then(|g| g.get("kind"))
                .and_then(|k| k.as_str());
            if kind != Some("one_minus_cosine") {
                return Err(
                    "\"gust.gradient\" needs a [gust] table with kind = \"one_minus_cosine\""
                        .into(),
                );
            }
        }
        "flight.airspeed" => {
            if sub(table, "flight").is_none() {
                return Err("\"flight.airspeed\" needs a [flight] table".into());
            }
        }
        "flow.mach" => {}
        "gust.sign" => {
            let kind = sub(table, "gust")
                .and_then(|g| g.get("kind"))
                .and_then(|k| k.as_str());
            if !matches!(kind, Some("one_minus_cosine" | "sharp_edged")) {
                return Err(
                    "\"gust.sign\" needs a [gust] table with kind = \"one_minus_cosine\" \
                            or \"sharp_edged\""
                        .into(),
                );
            }
        }
        "flight.altitude" | "flight.mach" | "flight.equivalent_airspeed" => {
            let flight = sub(table, "flight");
            let has = |key: &str| flight.is_some_and(|f| f.contains_key(key));
            let ok = match parameter {
                "flight.altitude" => has("mach") || has("equivalent_airspeed"),
                "flight.mach" => has("mach"),
                _ => has("equivalent_airspeed"),
            };
            if !ok {
                let form = if parameter == "flight.equivalent_airspeed" {
                    "equivalent_airspeed"
                } else if parameter == "flight.mach" {
                    "mach"
                } else {
                    "mach or equivalent_airspeed"
                };
                return Err(format!(
                    "\"{parameter}\" needs [flight] {form} with altitude (a flight point of the \
                     standard atmosphere, so that the airspeed and density follow)"
                ));
            }
        }
        "command.frequency_hz" => {
            if sine_commands(table) == 0 {
                return Err(
                    "\"command.frequency_hz\" needs at least one [[command]] with kind = \"sine\""
                        .into(),
                );
            }
        }
        _ => unreachable!("checked against PARAMETERS"),
    }
    Ok(())
}

fn sine_commands(table: &toml::Table) -> usize {
    table
        .get("command")
        .and_then(|c| c.as_array())
        .map(|a| {
            a.iter()
                .filter(|c| c.get("kind").and_then(|k| k.as_str()) == Some("sine"))
                .count()
        })
        .unwrap_or(0)
}

/// One length unit of the scenario table in metres (`[reference] units`; an unknown name is
/// reported by the scenario's own check, SI meanwhile).
fn metre_of(table: &toml::Table) -> f64 {
    sub(table, "reference")
        .and_then(|r| r.get("units"))
        .and_then(|u| u.as_str())
        .and_then(UnitSystem::from_name)
        .unwrap_or_default()
        .metre()
}

/// A value's range, by parameter (see [`PARAMETERS`]).
fn check_value(table: &toml::Table, parameter: &str, value: f64) -> Result<(), String> {
    if !value.is_finite() {
        return Err(format!("must be a finite number, got {value}"));
    }
    let ok = match parameter {
        // The CS-25 range is in metres: the value is in the file's length unit.
        "gust.gradient" => (MIN_GRADIENT..=MAX_GRADIENT).contains(&(value * metre_of(table))),
        "flight.airspeed" => value > 0.0,
        "flow.mach" => (0.0..1.0).contains(&value),
        "gust.sign" => value == 1.0 || value == -1.0,
        "flight.altitude" => {
            let (lo, hi) = super::flight::ALTITUDE_RANGE_M;
            (lo..=hi).contains(&(value * metre_of(table)))
        }
        "flight.mach" => value > 0.0 && value < 1.0,
        "flight.equivalent_airspeed" => value > 0.0,
        "command.frequency_hz" => {
            let dt = sub(table, "simulation")
                .and_then(|s| s.get("time_step"))
                .and_then(|t| t.as_float().or_else(|| t.as_integer().map(|i| i as f64)));
            // An invalid time step is reported by the scenario's own check.
            value >= 0.0 && dt.is_none_or(|dt| dt.is_nan() || dt <= 0.0 || value < 0.5 / dt)
        }
        _ => unreachable!("checked against PARAMETERS"),
    };
    if ok {
        Ok(())
    } else {
        let what = PARAMETERS
            .iter()
            .find(|(p, _)| *p == parameter)
            .map(|(_, w)| *w)
            .unwrap_or("");
        Err(format!(
            "{value} is out of range for \"{parameter}\": {what}"
        ))
    }
}

fn set_value(table: &mut toml::Table, parameter: &str, value: f64) {
    let set = |t: &mut toml::Table, section: &str, key: &str| {
        if let Some(s) = t.get_mut(section).and_then(|v| v.as_table_mut()) {
            s.insert(key.to_string(), toml::Value::Float(value));
        }
    };
    match parameter {
        "gust.gradient" => set(table, "gust", "gradient"),
        "flight.airspeed" => set(table, "flight", "airspeed"),
        "flow.mach" => set(table, "flow", "mach"),
        "gust.sign" => set(table, "gust", "sign"),
        "flight.altitude" | "flight.mach" | "flight.equivalent_airspeed" => {
            set(table, "flight", &parameter["flight.".len()..]);
            // The flow's Mach follows the flight point's (`[flow]` holds nothing else).
            table.remove("flow");
        }
        "command.frequency_hz" => {
            if let Some(commands) = table.get_mut("command").and_then(|c| c.as_array_mut()) {
                for c in commands.iter_mut().filter_map(|c| c.as_table_mut()) {
                    if c.get("kind").and_then(|k| k.as_str()) == Some("sine") {
                        c.insert("frequency_hz".into(), toml::Value::Float(value));
                    }
                }
            }
        }
        _ => unreachable!("checked against PARAMETERS"),
    }
}
