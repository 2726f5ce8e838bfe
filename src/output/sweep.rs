//! The summary of a sweep ([`crate::pipeline::sweep`]): `sweep_summary.json` / `.csv` (one
//! row per case with the peak |value| of every output, the critical case of every output and
//! overall), the printed lines, and `doublet sweep-summary DIR`, which merges the summaries of
//! the shards of one sweep.

use std::collections::HashSet;
use std::fmt::Write as _;
use std::path::Path;

use serde_json::{Value, json};

use crate::files::{OutputError, Staged};
use crate::output::results::{merge_tables, parse_csv, stage_table, table_of};
use crate::pipeline::sweep::{CaseRow, Shard};

/// The output whose largest peak |value| names the overall critical case (`lift` without it).
pub const CRITICAL_OUTPUT: &str = "root_bending_moment";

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
    parameters: &[String],
    scenario_hash: &str,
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
        "parameter": parameters.join(","),
        "parameters": parameters,
        "scenario_hash": scenario_hash,
        "doublet_version": env!("CARGO_PKG_VERSION"),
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
    let parameters: Vec<&str> = summary["parameters"]
        .as_array()
        .map(|a| a.iter().filter_map(|p| p.as_str()).collect())
        .unwrap_or_else(|| vec![summary["parameter"].as_str().unwrap_or("value")]);
    let grid = parameters.len() > 1;
    let mut s = format!("index,case,{}", parameters.join(","));
    for (o, _) in &outputs {
        let _ = write!(s, ",{o}");
    }
    s.push_str(",critical_for\n");
    for row in &rows {
        let _ = write!(s, "{},{}", row.index, row.name);
        if grid {
            for v in &row.values {
                let _ = write!(s, ",{v}");
            }
        } else {
            let _ = write!(s, ",{}", row.value);
        }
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

/// Writes `<stem>.json` and `<stem>.csv` of a (shard) summary into `dir`, and for a whole
/// sweep (a summary without `shard`) with load stations the loads envelope
/// ([`super::envelope`]).
pub fn write_summary(
    dir: &Path,
    stem: &str,
    summary: &Value,
    rows: &[CaseRow],
) -> Result<(), OutputError> {
    write_summary_and_table(dir, stem, summary, rows, false)
}

/// [`write_summary`], and with `table` the results table of the rows ([`super::results`]):
/// `results.csv` / `.arrow`, a shard's `results.shard-i-of-n.csv` / `.arrow`. All the files
/// are written with one sync ([`Staged`]).
pub fn write_summary_and_table(
    dir: &Path,
    stem: &str,
    summary: &Value,
    rows: &[CaseRow],
    table: bool,
) -> Result<(), OutputError> {
    let mut staged = Staged::new();
    staged.write(
        &dir.join(format!("{stem}.json")),
        serde_json::to_string_pretty(summary)?.as_bytes(),
    )?;
    staged.write(
        &dir.join(format!("{stem}.csv")),
        summary_csv(summary, rows).as_bytes(),
    )?;
    if table {
        let parameters = parameters_of(summary);
        stage_table(
            &mut staged,
            dir,
            &results_stem(summary),
            &table_of(&parameters, rows),
        )?;
    }
    if summary["shard"].is_null() {
        let scenario = summary["scenario"].as_str().unwrap_or("");
        super::envelope::stage_envelope(&mut staged, dir, scenario, &summary["units"], rows)?;
    }
    staged.commit()
}

/// The sweep parameters of a summary (`parameters`, or `parameter` of older ones).
fn parameters_of(summary: &Value) -> Vec<String> {
    match summary["parameters"].as_array() {
        Some(a) => a
            .iter()
            .filter_map(|p| p.as_str().map(str::to_string))
            .collect(),
        None => vec![summary["parameter"].as_str().unwrap_or("value").to_string()],
    }
}

/// `results` or `results.shard-i-of-n`.
fn results_stem(summary: &Value) -> String {
    match (
        summary["shard"]["index"].as_u64(),
        summary["shard"]["count"].as_u64(),
    ) {
        (Some(i), Some(n)) => format!("results.shard-{i}-of-{n}"),
        _ => "results".to_string(),
    }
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
pub fn merge(dir: &Path) -> Result<Value, OutputError> {
    let mut parts = Vec::new();
    let entries = std::fs::read_dir(dir)
        .map_err(|e| merge_error(format!("cannot read folder {}: {e}", dir.display())))?;
    for e in entries {
        let name = e
            .map_err(|e| merge_error(format!("cannot read folder {}: {e}", dir.display())))?
            .file_name()
            .to_string_lossy()
            .into_owned();
        if name.starts_with("sweep_summary.shard-") && name.ends_with(".json") {
            parts.push(name);
        }
    }
    parts.sort();
    if parts.is_empty() {
        return Err(merge_error(format!(
            "{}: no sweep_summary.shard-i-of-n.json files (written by `doublet run --shard i/n`)",
            dir.display()
        )));
    }
    let mut rows: Vec<CaseRow> = Vec::new();
    let mut head: Option<SweepIdentity> = None;
    let mut shards = HashSet::new();
    for p in &parts {
        let path = dir.join(p);
        let v: Value = serde_json::from_str(
            &std::fs::read_to_string(&path)
                .map_err(|e| merge_error(format!("cannot read {}: {e}", path.display())))?,
        )
        .map_err(|e| merge_error(format!("{}: not JSON: {e}", path.display())))?;
        let this = SweepIdentity::of(&v);
        match &head {
            None => head = Some(this.clone()),
            Some(h)
                if (&h.scenario_hash, &h.doublet_version)
                    != (&this.scenario_hash, &this.doublet_version) =>
            {
                return Err(merge_error(format!(
                    "{}: made from another scenario text or doublet version (scenario hash {}, \
                     doublet {}) than {} (scenario hash {}, doublet {}); run every shard of the \
                     sweep from the same file with the same doublet",
                    path.display(),
                    this.scenario_hash,
                    this.doublet_version,
                    parts[0],
                    h.scenario_hash,
                    h.doublet_version
                )));
            }
            Some(h) if *h != this => {
                return Err(merge_error(format!(
                    "{}: another sweep or shard count (scenario {}, parameter {}, {} cases, n = {}) \
                 than {} (scenario {}, parameter {}, {} cases, n = {})",
                    path.display(),
                    this.scenario,
                    this.parameters.join(","),
                    this.cases_total,
                    this.shard_count,
                    parts[0],
                    h.scenario,
                    h.parameters.join(","),
                    h.cases_total,
                    h.shard_count
                )));
            }
            _ => {}
        }
        shards.insert(v["shard"]["index"].as_u64().unwrap_or(0) as usize);
        let cases: Vec<CaseRow> = serde_json::from_value(v["cases"].clone())
            .map_err(|e| merge_error(format!("{}: `cases`: {e}", path.display())))?;
        rows.extend(cases);
    }
    let head = head.expect("at least one part");
    let (total, count) = (head.cases_total, head.shard_count);
    let missing_shards: Vec<String> = (0..count)
        .filter(|i| !shards.contains(i))
        .map(|i| format!("{i}/{count}"))
        .collect();
    let mut seen = HashSet::new();
    for r in &rows {
        if !seen.insert(r.index) {
            return Err(merge_error(format!(
                "{}: case {} ({}) appears in two shards",
                dir.display(),
                r.index,
                r.name
            )));
        }
    }
    let missing: Vec<String> = (0..total)
        .filter(|i| !seen.contains(i))
        .map(|i| i.to_string())
        .collect();
    if !missing_shards.is_empty() || !missing.is_empty() {
        return Err(merge_error(format!(
            "{}: incomplete sweep: missing shards [{}], missing case indices [{}]",
            dir.display(),
            missing_shards.join(", "),
            missing.join(", ")
        )));
    }
    let summary = summary_json(
        &head.scenario,
        &head.file,
        &head.parameters,
        &head.scenario_hash,
        total,
        None,
        &rows,
    );
    let table = merged_table(dir, count, &seen)?;
    let mut staged = Staged::new();
    staged.write(
        &dir.join("sweep_summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    staged.write(
        &dir.join("sweep_summary.csv"),
        summary_csv(&summary, &rows).as_bytes(),
    )?;
    if let Some(table) = &table {
        stage_table(&mut staged, dir, "results", table)?;
    }
    let scenario = summary["scenario"].as_str().unwrap_or("");
    super::envelope::stage_envelope(&mut staged, dir, scenario, &summary["units"], &rows)?;
    staged.commit()?;
    Ok(summary)
}

/// The shards' results tables (`results.shard-i-of-<count>.csv`) merged, when the shards
/// wrote them: every shard's, holding exactly the cases of the shard summaries (`cases`).
fn merged_table(
    dir: &Path,
    count: usize,
    cases: &HashSet<usize>,
) -> Result<Option<crate::output::results::Table>, OutputError> {
    let mut parts = Vec::new();
    for i in 0..count {
        let path = dir.join(format!("results.shard-{i}-of-{count}.csv"));
        match std::fs::read_to_string(&path) {
            Ok(text) => parts.push(parse_csv(&text, &path)?),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                if !parts.is_empty() {
                    return Err(merge_error(format!(
                        "{}: missing, while other shards wrote their results table",
                        path.display()
                    )));
                }
            }
            Err(e) => return Err(merge_error(format!("cannot read {}: {e}", path.display()))),
        }
    }
    if parts.is_empty() {
        return Ok(None);
    }
    if parts.len() != count {
        return Err(merge_error(format!(
            "{}: results tables of {} of {count} shards (results.shard-i-of-{count}.csv)",
            dir.display(),
            parts.len()
        )));
    }
    let table = merge_tables(parts);
    let indices = crate::output::results::indices(&table);
    let mut tabled: Vec<usize> = indices.iter().map(|&i| i as usize).collect();
    tabled.sort_unstable();
    let mut expected: Vec<usize> = cases.iter().copied().collect();
    expected.sort_unstable();
    if tabled != expected {
        return Err(merge_error(format!(
            "{}: the shards' results tables hold other cases ({} rows) than their summaries \
             ({} cases)",
            dir.display(),
            tabled.len(),
            expected.len()
        )));
    }
    Ok(Some(table))
}

/// What every shard summary of one sweep shares.
#[derive(Debug, Clone, PartialEq)]
struct SweepIdentity {
    scenario: String,
    file: String,
    parameters: Vec<String>,
    cases_total: usize,
    shard_count: usize,
    scenario_hash: String,
    doublet_version: String,
}

impl SweepIdentity {
    /// From a shard's sweep_summary JSON (`parameters`, or `parameter` of older shards).
    fn of(v: &Value) -> SweepIdentity {
        let text = |key: &str| v[key].as_str().unwrap_or("").to_string();
        SweepIdentity {
            scenario: text("scenario"),
            file: text("file"),
            parameters: match v["parameters"].as_array() {
                Some(a) => a
                    .iter()
                    .filter_map(|p| p.as_str().map(str::to_string))
                    .collect(),
                None => vec![text("parameter")],
            },
            cases_total: v["cases_total"].as_u64().unwrap_or(0) as usize,
            shard_count: v["shard"]["count"].as_u64().unwrap_or(0) as usize,
            scenario_hash: text("scenario_hash"),
            doublet_version: text("doublet_version"),
        }
    }
}

fn merge_error(message: String) -> OutputError {
    OutputError::Merge(message)
}
