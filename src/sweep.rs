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
//! `flow.mach`) share one GAF sweep and Roger fit (the fit is in reduced frequency; airspeed,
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
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, bail};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use crate::files::write_atomic;
use crate::rfa;
use crate::run;
use crate::scenario::{self, Scenario};
use crate::sim::gust::{MAX_GRADIENT, MIN_GRADIENT};
use crate::units::UnitSystem;

/// The parameters a sweep may vary, with what each value must be.
pub const PARAMETERS: [(&str, &str); 4] = [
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
];

/// The output whose largest peak |value| names the overall critical case (`lift` without it).
pub const CRITICAL_OUTPUT: &str = "root_bending_moment";

/// `[sweep]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepInput {
    parameter: String,
    values: Vec<f64>,
}

/// One case of a sweep: the scenario with the parameter set.
#[derive(Debug, Clone)]
pub struct Case {
    /// 0-based position in `values`.
    pub index: usize,
    /// The folder name, `<parameter>=<value>` (sanitized).
    pub name: String,
    pub value: f64,
    pub scenario: Scenario,
}

/// A validated sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The scenario name (the sweep's folder under logs/).
    pub name: String,
    pub file: PathBuf,
    pub parameter: String,
    pub cases: Vec<Case>,
}

/// `--shard i/n`: run the cases with index ≡ i (mod n).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub fn selects(&self, case: usize) -> bool {
        case % self.count == self.index
    }
    fn suffix(&self) -> String {
        format!("shard-{}-of-{}", self.index, self.count)
    }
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

fn invalid(file: &Path, key: &str, message: impl std::fmt::Display) -> anyhow::Error {
    anyhow::anyhow!("{}: `{key}`: {message}", file.display())
}

/// Reads a scenario file; `Ok(None)` when it has no `[sweep]` table.
pub fn load(file: &Path) -> anyhow::Result<Option<Sweep>> {
    let text = std::fs::read_to_string(file)
        .with_context(|| format!("{}: cannot read the file", file.display()))?;
    parse(&text, file)
}

/// Parses scenario text with a `[sweep]` table into its validated cases (`Ok(None)` without
/// the table); `file` is used in messages and to resolve the scenario's file references.
pub fn parse(text: &str, file: &Path) -> anyhow::Result<Option<Sweep>> {
    let mut table: toml::Table = match toml::from_str(text) {
        Ok(t) => t,
        // The scenario parser gives the syntax error in its usual form.
        Err(_) => {
            scenario::parse(text, file)?;
            bail!("{}: not a TOML table", file.display());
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
                "{}; allowed keys: parameter (one of {}), values (a list of numbers)",
                e.to_string().trim_end(),
                allowed_names()
            ),
        )
    })?;
    let Some((parameter, _)) = PARAMETERS.iter().find(|(p, _)| *p == input.parameter) else {
        return Err(invalid(
            file,
            "sweep.parameter",
            format!(
                "unknown parameter `{}`; allowed: {}",
                input.parameter,
                allowed_names()
            ),
        ));
    };
    if input.values.is_empty() {
        return Err(invalid(
            file,
            "sweep.values",
            "is empty; list at least one value",
        ));
    }
    check_target(&table, parameter).map_err(|m| invalid(file, "sweep.parameter", m))?;
    let mut names = HashSet::new();
    let mut cases = Vec::new();
    for (index, &value) in input.values.iter().enumerate() {
        let key = format!("sweep.values[{index}]");
        check_value(&table, parameter, value).map_err(|m| invalid(file, &key, m))?;
        let name = case_name(parameter, value);
        if !names.insert(name.clone()) {
            return Err(invalid(
                file,
                &key,
                format!("{value} repeats an earlier value (case `{name}`); list each value once"),
            ));
        }
        let mut case = table.clone();
        set_value(&mut case, parameter, value);
        let case_text = toml::to_string(&case)
            .with_context(|| format!("{}: cannot write case {name}", file.display()))?;
        let scenario = scenario::parse(&case_text, file)
            .map_err(|e| invalid(file, &key, format!("{parameter} = {value}: {e}")))?;
        cases.push(Case {
            index,
            name,
            value,
            scenario,
        });
    }
    let name = cases[0].scenario.name.clone();
    if cases[0].scenario.run.is_none() {
        return Err(invalid(
            file,
            "sweep",
            "is a `doublet run` table and needs a [structure] table",
        ));
    }
    Ok(Some(Sweep {
        name,
        file: file.to_path_buf(),
        parameter: parameter.to_string(),
        cases,
    }))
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

// ---- Running ---------------------------------------------------------------------------------

/// The peak |value| of one output in one case.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct OutputPeak {
    pub output: String,
    pub unit: String,
    pub max_abs: f64,
    pub time_of_max_abs: f64,
}

/// One row of the sweep summary.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseRow {
    pub index: usize,
    pub name: String,
    pub value: f64,
    /// The case folder, relative to the sweep folder.
    pub folder: String,
    pub max_real_eigenvalue: f64,
    pub interrupted: bool,
    pub peaks: Vec<OutputPeak>,
}

/// What a sweep (or one shard of it) produced.
#[derive(Debug, Clone)]
pub struct SweepOutcome {
    pub rows: Vec<CaseRow>,
    pub summary: Value,
    /// Per case that ran: its warnings.
    pub warnings: Vec<(String, Vec<String>)>,
    pub fits: usize,
}

/// Runs the cases of `sweep` selected by `shard` into `dir/<case name>/` and writes the
/// (shard) summary to `dir`. `stop` (Ctrl-C) ends every running time loop early.
pub fn run_sweep(
    sweep: &Sweep,
    dir: &Path,
    shard: Option<Shard>,
    progress: bool,
    stop: &AtomicBool,
) -> anyhow::Result<SweepOutcome> {
    let selected: Vec<&Case> = sweep
        .cases
        .iter()
        .filter(|c| shard.is_none_or(|s| s.selects(c.index)))
        .collect();
    // One fit per distinct Mach number (bit-equal), in order, one at a time.
    let mut machs: Vec<u64> = Vec::new();
    for c in &selected {
        let m = c.scenario.model.mach.to_bits();
        if !machs.contains(&m) {
            machs.push(m);
        }
    }
    let mut fits: Vec<(u64, rfa::Fit)> = Vec::new();
    for (i, m) in machs.iter().enumerate() {
        let case = selected
            .iter()
            .find(|c| c.scenario.model.mach.to_bits() == *m)
            .expect("a case of this Mach");
        if progress && machs.len() > 1 {
            eprintln!("fit {}/{}: M = {}", i + 1, machs.len(), f64::from_bits(*m));
        }
        let fit = run::fit_aero(&case.scenario, progress)?;
        fits.push((*m, fit));
    }
    let bar = if progress {
        ProgressBar::new(selected.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} cases, {elapsed}, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(format!("sweep {}", sweep.parameter));
    // Per case: its row and warnings, or None when skipped after Ctrl-C.
    type CaseResult = anyhow::Result<Option<(CaseRow, Vec<String>)>>;
    let results: Vec<CaseResult> = selected
        .par_iter()
        .map(|case| {
            // After Ctrl-C the cases not yet started are skipped (not written).
            if stop.load(Ordering::SeqCst) {
                return Ok(None);
            }
            let fit = fits
                .iter()
                .find(|(m, _)| *m == case.scenario.model.mach.to_bits())
                .map(|(_, f)| f);
            let result = run::simulate_with_fit(&case.scenario, fit, false, stop)
                .with_context(|| format!("case {}", case.name))?;
            let case_dir = dir.join(&case.name);
            let written = crate::output::run::write_files(&case_dir, &case.scenario, &result)
                .with_context(|| format!("case {}", case.name))?;
            let m = &result.model;
            let peaks = m
                .outputs
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    let (v, t) = result
                        .times
                        .iter()
                        .zip(&result.outputs)
                        .map(|(t, y)| (y[i].abs(), *t))
                        .fold((0.0f64, 0.0), |a, b| if b.0 > a.0 { b } else { a });
                    OutputPeak {
                        output: s.name.clone(),
                        unit: s.unit.clone(),
                        max_abs: v,
                        time_of_max_abs: t,
                    }
                })
                .collect();
            bar.inc(1);
            Ok(Some((
                CaseRow {
                    index: case.index,
                    name: case.name.clone(),
                    value: case.value,
                    folder: case.name.clone(),
                    max_real_eigenvalue: result.max_real_eigenvalue,
                    interrupted: result.interrupted,
                    peaks,
                },
                result
                    .warnings
                    .into_iter()
                    .chain(written)
                    .collect::<Vec<_>>(),
            )))
        })
        .collect();
    bar.finish_and_clear();
    let mut rows = Vec::new();
    let mut warnings = Vec::new();
    let mut errors = Vec::new();
    let mut skipped = 0;
    for r in results {
        match r {
            Ok(Some((row, w))) => {
                warnings.push((row.name.clone(), w));
                rows.push(row);
            }
            Ok(None) => skipped += 1,
            Err(e) => errors.push(format!("{e:#}")),
        }
    }
    if skipped > 0 {
        warnings.push((
            "sweep".to_string(),
            vec![format!(
                "interrupted (Ctrl-C): {skipped} of {} cases not run",
                selected.len()
            )],
        ));
    }
    let summary = summary_json(
        &sweep.name,
        &sweep.file.display().to_string(),
        &sweep.parameter,
        sweep.cases.len(),
        shard,
        &rows,
    );
    let stem = match shard {
        Some(s) => format!("sweep_summary.{}", s.suffix()),
        None => "sweep_summary".to_string(),
    };
    write_summary(dir, &stem, &summary, &rows)?;
    if !errors.is_empty() {
        bail!(
            "{} of {} cases failed (the others are written):\n{}",
            errors.len(),
            selected.len(),
            errors.join("\n")
        );
    }
    Ok(SweepOutcome {
        rows,
        summary,
        warnings,
        fits: fits.len(),
    })
}

/// The critical case of one output: the row with the largest peak |value| (the first such).
fn critical(rows: &[CaseRow], output: &str) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (r, row) in rows.iter().enumerate() {
        if let Some(p) = row.peaks.iter().find(|p| p.output == output)
            && best.is_none_or(|(_, v)| p.max_abs > v)
        {
            best = Some((r, p.max_abs));
        }
    }
    best
}

fn outputs_of(rows: &[CaseRow]) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for row in rows {
        for p in &row.peaks {
            if !out.iter().any(|(o, _)| *o == p.output) {
                out.push((p.output.clone(), p.unit.clone()));
            }
        }
    }
    out
}

/// The overall critical output: [`CRITICAL_OUTPUT`], else `lift`, else the first output.
fn overall_output(outputs: &[(String, String)]) -> Option<String> {
    [CRITICAL_OUTPUT, "lift"]
        .iter()
        .find(|o| outputs.iter().any(|(n, _)| n == *o))
        .map(|o| o.to_string())
        .or_else(|| outputs.first().map(|(n, _)| n.clone()))
}

/// sweep_summary.json: the cases (sorted by index), the critical case per output and overall.
pub fn summary_json(
    scenario: &str,
    file: &str,
    parameter: &str,
    cases_total: usize,
    shard: Option<Shard>,
    rows: &[CaseRow],
) -> Value {
    let mut rows = rows.to_vec();
    rows.sort_by_key(|r| r.index);
    let outputs = outputs_of(&rows);
    let mut crit = serde_json::Map::new();
    for (o, unit) in &outputs {
        if let Some((r, v)) = critical(&rows, o) {
            crit.insert(
                o.clone(),
                json!({"case": rows[r].name, "index": rows[r].index, "value": rows[r].value,
                       "max_abs": v, "unit": unit}),
            );
        }
    }
    let overall = overall_output(&outputs).and_then(|o| {
        critical(&rows, &o).map(|(r, v)| {
            json!({"output": o, "case": rows[r].name, "index": rows[r].index,
                   "value": rows[r].value, "max_abs": v})
        })
    });
    json!({
        "scenario": scenario,
        "file": file,
        "parameter": parameter,
        "cases_total": cases_total,
        "cases_run": rows.len(),
        "shard": shard.map(|s| json!({"index": s.index, "count": s.count})),
        "critical_rule": format!("per output: the case of largest peak |value|; overall: the \
            largest |{CRITICAL_OUTPUT}| (lift without it)"),
        "outputs": outputs.iter().map(|(o, _)| o.clone()).collect::<Vec<_>>(),
        "units": outputs.iter().map(|(o, u)| (o.clone(), json!(u))).collect::<serde_json::Map<_, _>>(),
        "critical": crit,
        "critical_overall": overall,
        "cases": rows,
    })
}

/// sweep_summary.csv: `index,case,<parameter>,<output max |value|>...,critical_for`, where
/// `critical_for` lists (`;`-separated) the outputs whose critical case the row is, with
/// `overall` first when it is the overall critical case.
pub fn summary_csv(summary: &Value, rows: &[CaseRow]) -> String {
    let mut rows = rows.to_vec();
    rows.sort_by_key(|r| r.index);
    let outputs = outputs_of(&rows);
    let parameter = summary["parameter"].as_str().unwrap_or("value");
    let mut s = format!("index,case,{parameter}");
    for (o, _) in &outputs {
        let _ = write!(s, ",{o}");
    }
    s.push_str(",critical_for\n");
    for row in &rows {
        let _ = write!(s, "{},{},{}", row.index, row.name, row.value);
        for (o, _) in &outputs {
            match row.peaks.iter().find(|p| p.output == *o) {
                Some(p) => {
                    let _ = write!(s, ",{:e}", p.max_abs);
                }
                None => s.push(','),
            }
        }
        let mut tags = Vec::new();
        if summary["critical_overall"]["index"].as_u64() == Some(row.index as u64) {
            tags.push("overall".to_string());
        }
        for (o, _) in &outputs {
            if summary["critical"][o]["index"].as_u64() == Some(row.index as u64) {
                tags.push(o.clone());
            }
        }
        let _ = writeln!(s, ",{}", tags.join(";"));
    }
    s
}

fn write_summary(dir: &Path, stem: &str, summary: &Value, rows: &[CaseRow]) -> anyhow::Result<()> {
    write_atomic(
        &dir.join(format!("{stem}.json")),
        serde_json::to_string_pretty(summary)?.as_bytes(),
    )?;
    write_atomic(
        &dir.join(format!("{stem}.csv")),
        summary_csv(summary, rows).as_bytes(),
    )
}

/// The critical cases of the headline outputs (lift, root bending, hinge moments, load factor).
pub fn summary_text(summary: &Value) -> String {
    let mut text = String::new();
    if let Some(crit) = summary["critical"].as_object() {
        for (o, c) in crit {
            if o == "lift"
                || o == CRITICAL_OUTPUT
                || o.starts_with("hinge_moment")
                || o.ends_with("load_factor")
            {
                let _ = writeln!(
                    text,
                    "  critical {o}: {} (peak |value| {:.6e} {})",
                    c["case"].as_str().unwrap_or(""),
                    c["max_abs"].as_f64().unwrap_or(f64::NAN),
                    c["unit"].as_str().unwrap_or("")
                );
            }
        }
    }
    if let Some(c) = summary["critical_overall"].as_object() {
        let _ = writeln!(
            text,
            "  critical overall ({}): {}",
            c["output"].as_str().unwrap_or(""),
            c["case"].as_str().unwrap_or("")
        );
    }
    text
}

/// `doublet sweep-summary DIR`: merges the `sweep_summary.shard-i-of-n.json` files in DIR
/// (all of one sweep and one n) into `sweep_summary.json` / `.csv`. Missing shards or cases
/// are an error naming them; nothing is written then.
pub fn merge(dir: &Path) -> anyhow::Result<Value> {
    let mut parts = Vec::new();
    let entries =
        std::fs::read_dir(dir).with_context(|| format!("cannot read folder {}", dir.display()))?;
    for e in entries {
        let name = e?.file_name().to_string_lossy().into_owned();
        if name.starts_with("sweep_summary.shard-") && name.ends_with(".json") {
            parts.push(name);
        }
    }
    parts.sort();
    if parts.is_empty() {
        bail!(
            "{}: no sweep_summary.shard-i-of-n.json files (written by `doublet run --shard i/n`)",
            dir.display()
        );
    }
    let mut rows: Vec<CaseRow> = Vec::new();
    let mut head: Option<(String, String, String, usize, usize)> = None;
    let mut shards = HashSet::new();
    for p in &parts {
        let path = dir.join(p);
        let v: Value = serde_json::from_str(
            &std::fs::read_to_string(&path)
                .with_context(|| format!("cannot read {}", path.display()))?,
        )
        .with_context(|| format!("{}: not JSON", path.display()))?;
        let this = (
            v["scenario"].as_str().unwrap_or("").to_string(),
            v["file"].as_str().unwrap_or("").to_string(),
            v["parameter"].as_str().unwrap_or("").to_string(),
            v["cases_total"].as_u64().unwrap_or(0) as usize,
            v["shard"]["count"].as_u64().unwrap_or(0) as usize,
        );
        match &head {
            None => head = Some(this.clone()),
            Some(h) if *h != this => bail!(
                "{}: another sweep or shard count (scenario {}, parameter {}, {} cases, n = {}) \
                 than {} (scenario {}, parameter {}, {} cases, n = {})",
                path.display(),
                this.0,
                this.2,
                this.3,
                this.4,
                parts[0],
                h.0,
                h.2,
                h.3,
                h.4
            ),
            _ => {}
        }
        shards.insert(v["shard"]["index"].as_u64().unwrap_or(0) as usize);
        let cases: Vec<CaseRow> = serde_json::from_value(v["cases"].clone())
            .with_context(|| format!("{}: `cases`", path.display()))?;
        rows.extend(cases);
    }
    let (scenario, file, parameter, total, count) = head.expect("at least one part");
    let missing_shards: Vec<String> = (0..count)
        .filter(|i| !shards.contains(i))
        .map(|i| format!("{i}/{count}"))
        .collect();
    let mut seen = HashSet::new();
    for r in &rows {
        if !seen.insert(r.index) {
            bail!(
                "{}: case {} ({}) appears in two shards",
                dir.display(),
                r.index,
                r.name
            );
        }
    }
    let missing: Vec<String> = (0..total)
        .filter(|i| !seen.contains(i))
        .map(|i| i.to_string())
        .collect();
    if !missing_shards.is_empty() || !missing.is_empty() {
        bail!(
            "{}: incomplete sweep: missing shards [{}], missing case indices [{}]",
            dir.display(),
            missing_shards.join(", "),
            missing.join(", ")
        );
    }
    let summary = summary_json(&scenario, &file, &parameter, total, None, &rows);
    write_summary(dir, "sweep_summary", &summary, &rows)?;
    Ok(summary)
}
