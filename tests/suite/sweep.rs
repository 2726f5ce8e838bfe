//! `doublet run` sweeps: case folders, the sweep summary and its critical cases, `--shard`,
//! the merge command, validation of `[sweep]`, and that a case equals a plain run.

use std::path::Path;
use std::process::Command;

use doublet::input::sweep::{self, case_name, parse_shard};

use crate::common;
use crate::common::Scenario;

/// The bundled section scenario, shortened to 0.4 s.
fn section() -> Scenario {
    Scenario::bundled("bact_section_gust").set("simulation.duration", 0.4)
}

/// [`section`] with the `[sweep]` table `sweep`, as text.
fn swept(sweep: &str) -> String {
    section().add_table("sweep", sweep).text()
}

fn doublet(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_doublet"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn run_ok(file: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args = vec![
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    common::doublet_ok(args)
}

#[test]
fn three_case_sweep_writes_cases_and_names_the_critical_case() {
    let dir = common::temp_dir("sweep", "three");
    let file = dir.join("s.toml");
    std::fs::write(
        &file,
        swept("parameter = \"gust.gradient\"\nvalues = [9, 30, 60]"),
    )
    .unwrap();
    let out = dir.join("out");
    let stdout = run_ok(&file, &out, &[]);
    assert!(stdout.contains("3 ran (1 GAF fit)"), "{stdout}");
    let names = ["gust.gradient=9", "gust.gradient=30", "gust.gradient=60"];
    let mut case_summaries = Vec::new();
    for n in names {
        for f in ["model.json", "timeseries.csv", "summary.json"] {
            assert!(out.join(n).join(f).is_file(), "{n}/{f} missing");
        }
        let s = common::read_json(&out.join(n).join("summary.json"));
        // The CS-25 design gust velocity at each H (no amplitude given).
        assert!(s["gust"]["amplitude"].as_f64().unwrap() > 10.0);
        case_summaries.push(s);
    }
    let summary = common::read_json(&out.join("sweep_summary.json"));
    assert_eq!(summary["parameter"], "gust.gradient");
    assert_eq!(summary["cases"].as_array().unwrap().len(), 3);
    let outputs: Vec<String> = summary["outputs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o.as_str().unwrap().to_string())
        .collect();
    assert!(outputs.contains(&"root_bending_moment".to_string()));
    for o in &outputs {
        // The critical case from the per-case summary.json peaks.
        let (best, peak) = case_summaries
            .iter()
            .enumerate()
            .map(|(i, s)| (i, s["peaks"][o]["max_abs"].as_f64().unwrap()))
            .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
        assert_eq!(summary["critical"][o]["case"], names[best], "{o}");
        assert_eq!(
            summary["critical"][o]["max_abs"].as_f64().unwrap(),
            peak,
            "{o}"
        );
        for (i, s) in case_summaries.iter().enumerate() {
            let row = &summary["cases"][i];
            let p = row["peaks"]
                .as_array()
                .unwrap()
                .iter()
                .find(|p| p["output"] == o.as_str())
                .unwrap();
            assert_eq!(p["max_abs"], s["peaks"][o]["max_abs"]);
        }
    }
    let overall = &summary["critical_overall"];
    assert_eq!(overall["output"], "root_bending_moment");
    assert_eq!(
        overall["case"],
        summary["critical"]["root_bending_moment"]["case"]
    );
    let csv = std::fs::read_to_string(out.join("sweep_summary.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 4);
    assert!(lines[0].starts_with("index,case,gust.gradient,"));
    assert!(lines[0].ends_with(",critical_for"));
    let crit_line = lines
        .iter()
        .find(|l| l.contains(",overall"))
        .expect("one row is the overall critical case");
    assert!(crit_line.contains(overall["case"].as_str().unwrap()));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shard_runs_the_odd_cases_and_the_shards_merge() {
    let dir = common::temp_dir("sweep", "shard");
    let file = dir.join("s.toml");
    std::fs::write(
        &file,
        swept("parameter = \"gust.gradient\"\nvalues = [9, 20, 40, 60, 80]"),
    )
    .unwrap();
    let out = dir.join("out");
    run_ok(&file, &out, &["--shard", "1/2"]);
    let mut folders: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.path().is_dir())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    folders.sort();
    assert_eq!(folders, ["gust.gradient=20", "gust.gradient=60"]);
    assert!(!out.join("sweep_summary.json").exists());
    let shard = common::read_json(&out.join("sweep_summary.shard-1-of-2.json"));
    let idx: Vec<u64> = shard["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["index"].as_u64().unwrap())
        .collect();
    assert_eq!(idx, [1, 3]);
    assert_eq!(shard["shard"]["index"], 1);
    assert_eq!(shard["shard"]["count"], 2);
    assert_eq!(shard["cases_total"], 5);
    // Merging one shard of two is refused, naming what is missing.
    let (ok, _, stderr) = doublet(&["sweep-summary", out.to_str().unwrap()]);
    assert!(!ok);
    assert!(stderr.contains("missing shards [0/2]"), "{stderr}");
    run_ok(&file, &out, &["--shard", "0/2"]);
    let (ok, _, stderr) = doublet(&["sweep-summary", out.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    let merged = common::read_json(&out.join("sweep_summary.json"));
    assert_eq!(merged["cases"].as_array().unwrap().len(), 5);
    // The merge equals an unsharded run.
    let whole = dir.join("whole");
    run_ok(&file, &whole, &[]);
    let direct = common::read_json(&whole.join("sweep_summary.json"));
    assert_eq!(merged["critical"], direct["critical"]);
    assert_eq!(merged["critical_overall"], direct["critical_overall"]);
    assert_eq!(merged["cases"], direct["cases"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_sweep_case_equals_a_plain_run() {
    let dir = common::temp_dir("sweep", "equal");
    // Gust gradient (the fit is shared between cases).
    let file = dir.join("s.toml");
    std::fs::write(
        &file,
        swept("parameter = \"gust.gradient\"\nvalues = [9, 30]"),
    )
    .unwrap();
    let out = dir.join("out");
    run_ok(&file, &out, &[]);
    let plain = dir.join("plain.toml");
    let text = section().set("gust.gradient", 30.0).text();
    assert!(text.contains("\ngradient = 30.0\n"));
    std::fs::write(&plain, text).unwrap();
    let plain_out = dir.join("plain_out");
    run_ok(&plain, &plain_out, &[]);
    let a = std::fs::read(out.join("gust.gradient=30/timeseries.csv")).unwrap();
    let b = std::fs::read(plain_out.join("timeseries.csv")).unwrap();
    assert!(a == b, "sweep case and plain run differ");
    // Mach: one fit per case.
    let file = dir.join("m.toml");
    std::fs::write(
        &file,
        swept("parameter = \"flow.mach\"\nvalues = [0.3, 0.5]"),
    )
    .unwrap();
    let out = dir.join("mach");
    let stdout = run_ok(&file, &out, &[]);
    assert!(stdout.contains("2 ran (2 GAF fits)"), "{stdout}");
    let plain = dir.join("plain_m.toml");
    let text = section().set("flow.mach", 0.5).text();
    std::fs::write(&plain, text).unwrap();
    let plain_out = dir.join("plain_m_out");
    run_ok(&plain, &plain_out, &[]);
    let a = std::fs::read(out.join("flow.mach=0.5/timeseries.csv")).unwrap();
    let b = std::fs::read(plain_out.join("timeseries.csv")).unwrap();
    assert!(a == b, "Mach sweep case and plain run differ");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn airspeed_and_command_frequency_sweeps_set_the_value() {
    let file = Path::new("/nowhere/s.toml");
    let s = sweep::parse(
        &swept("parameter = \"flight.airspeed\"\nvalues = [80, 98.6]"),
        file,
    )
    .unwrap()
    .unwrap();
    assert_eq!(s.cases.len(), 2);
    assert_eq!(s.cases[0].case.run.as_ref().unwrap().flight.airspeed, 80.0);
    assert_eq!(s.cases[1].name, "flight.airspeed=98.6");
    let text = section()
        .push(
            "command",
            "surface = \"flap\"\nkind = \"sine\"\namplitude = 0.01\nfrequency_hz = 1.0",
        )
        .add_table(
            "sweep",
            "parameter = \"command.frequency_hz\"\nvalues = [2, 7.5]",
        )
        .text();
    let s = sweep::parse(&text, file).unwrap().unwrap();
    let c = &s.cases[1].case.run.as_ref().unwrap().commands[0].1;
    assert!(format!("{c:?}").contains("7.5"), "{c:?}");
    assert_eq!(s.cases[1].name, "command.frequency_hz=7.5");
}

/// The error of [`section`] with the `[sweep]` table `sweep`.
fn sweep_error(sweep: &str) -> String {
    let file = Path::new("/nowhere/bad.toml");
    match sweep::parse(&swept(sweep), file) {
        Ok(_) => panic!("accepted: {sweep}"),
        Err(e) => {
            let m = format!("{e:#}");
            assert!(m.starts_with("/nowhere/bad.toml: "), "{m}");
            m
        }
    }
}

#[test]
fn bad_sweeps_are_clear_errors() {
    let m = sweep_error("parameter = \"gust.length\"\nvalues = [9]");
    assert!(
        m.contains("`sweep.parameter`") && m.contains("unknown parameter `gust.length`"),
        "{m}"
    );
    assert!(
        m.contains(
            "\"gust.gradient\", \"flight.airspeed\", \"flow.mach\", \"command.frequency_hz\""
        ),
        "{m}"
    );
    let m = sweep_error("parameter = \"gust.gradient\"\nvalues = []");
    assert!(m.contains("`sweep.values`") && m.contains("empty"), "{m}");
    let m = sweep_error("parameter = \"gust.gradient\"\nvalues = [9, 120]");
    assert!(
        m.contains("`sweep.values[1]`") && m.contains("[9, 107]"),
        "{m}"
    );
    let m = sweep_error("parameter = \"gust.gradient\"\nvalues = [5]");
    assert!(
        m.contains("`sweep.values[0]`") && m.contains("5 is out of range"),
        "{m}"
    );
    let m = sweep_error("parameter = \"gust.gradient\"\nvalues = [9, nan]");
    assert!(
        m.contains("`sweep.values[1]`") && m.contains("finite"),
        "{m}"
    );
    let m = sweep_error("parameter = \"gust.gradient\"\nvalues = [9, 9.0]");
    assert!(
        m.contains("`sweep.values[1]`") && m.contains("repeats"),
        "{m}"
    );
    let m = sweep_error("parameter = \"flow.mach\"\nvalues = [1.0]");
    assert!(
        m.contains("`sweep.values[0]`") && m.contains("[0, 1)"),
        "{m}"
    );
    let m = sweep_error("parameter = \"flight.airspeed\"\nvalues = [-3]");
    assert!(m.contains("> 0"), "{m}");
    let m = sweep_error("parameter = \"command.frequency_hz\"\nvalues = [1]");
    assert!(
        m.contains("`sweep.parameter`") && m.contains("kind = \"sine\""),
        "{m}"
    );
    let m = sweep_error("parameter = \"gust.gradient\"\nvalues = [9]\nstep = 2");
    assert!(m.contains("`sweep`") && m.contains("step"), "{m}");
    let m = sweep_error("parameter = \"gust.gradient\"\nvalues = \"9\"");
    assert!(m.contains("`sweep`"), "{m}");
}

#[test]
fn shards_and_case_names() {
    assert_eq!(
        parse_shard("1/2").unwrap(),
        doublet::pipeline::sweep::Shard { index: 1, count: 2 }
    );
    assert!(parse_shard("2/2").unwrap_err().contains("0 <= i < n"));
    assert!(parse_shard("0/0").unwrap_err().contains(">= 1"));
    assert!(parse_shard("a/2").is_err());
    assert!(parse_shard("-1/2").is_err());
    assert!(parse_shard("1").is_err());
    assert_eq!(case_name("gust.gradient", 30.0), "gust.gradient=30");
    assert_eq!(case_name("flow.mach", 0.25), "flow.mach=0.25");
    assert_eq!(case_name("x/../y", 1.0), "x_.._y=1");
    // --shard without a sweep is refused.
    let dir = common::temp_dir("sweep", "noshard");
    let file = dir.join("plain.toml");
    std::fs::write(&file, section().text()).unwrap();
    let (ok, _, stderr) = doublet(&["run", file.to_str().unwrap(), "--shard", "0/2"]);
    assert!(!ok);
    assert!(stderr.contains("no [sweep] table"), "{stderr}");
    let (ok, _, stderr) = doublet(&["run", file.to_str().unwrap(), "--shard", "3/2"]);
    assert!(!ok);
    assert!(stderr.contains("--shard"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `[sweep.grid]`: the Cartesian product in the order written (last parameter fastest), each
/// case the one-parameter case with every value set; the CLI writes one folder per case and a
/// summary with one column per parameter.
#[test]
fn a_grid_is_the_cartesian_product_in_the_order_written() {
    let file = Path::new("grid.toml");
    let text = swept("[grid]\n\"gust.gradient\" = [9, 40]\n\"gust.sign\" = [1, -1]");
    let s = sweep::parse(&text, file).unwrap().unwrap();
    assert_eq!(s.parameters, ["gust.gradient", "gust.sign"]);
    let names: Vec<&str> = s.cases.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "gust.gradient=9__gust.sign=1",
            "gust.gradient=9__gust.sign=-1",
            "gust.gradient=40__gust.sign=1",
            "gust.gradient=40__gust.sign=-1"
        ]
    );
    assert_eq!(s.cases[3].values, [40.0, -1.0]);
    // Each case is the scenario with both values written in.
    let (one, _) = sweep::with_values(
        &section().text(),
        file,
        &[("gust.gradient".into(), 40.0), ("gust.sign".into(), -1.0)],
    )
    .unwrap();
    let by_hand = doublet::input::parse(&one, file).unwrap();
    assert_eq!(
        format!("{:?}", by_hand.run.as_ref().unwrap().gust),
        format!("{:?}", s.cases[3].case.run.as_ref().unwrap().gust)
    );
    // The order written, not sorted: sign first varies slowest.
    let text = swept("[grid]\n\"gust.sign\" = [1, -1]\n\"gust.gradient\" = [9, 40]");
    let s = sweep::parse(&text, file).unwrap().unwrap();
    assert_eq!(s.cases[1].name, "gust.sign=1__gust.gradient=40");

    let dir = common::temp_dir("sweep", "grid");
    let path = dir.join("grid.toml");
    std::fs::write(
        &path,
        swept("[grid]\n\"gust.gradient\" = [9, 40]\n\"gust.sign\" = [1, -1]"),
    )
    .unwrap();
    let out = dir.join("out");
    run_ok(&path, &out, &[]);
    let csv = std::fs::read_to_string(out.join("sweep_summary.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("index,case,gust.gradient,gust.sign,"),
        "{csv}"
    );
    assert!(
        lines
            .nth(1)
            .unwrap()
            .starts_with("1,gust.gradient=9__gust.sign=-1,9,-1,"),
        "{csv}"
    );
    let summary = common::read_json(&out.join("sweep_summary.json"));
    assert_eq!(summary["parameters"][1], "gust.sign");
    assert_eq!(summary["cases_run"], 4);
    // A downward gust mirrors the upward one: the same peaks |value|.
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 4);
    let peaks = |r: &[&str]| r[4..r.len() - 1].join(",");
    assert_eq!(peaks(&rows[0]), peaks(&rows[1]));
    for case in [
        "gust.gradient=9__gust.sign=1",
        "gust.gradient=40__gust.sign=-1",
    ] {
        assert!(out.join(case).join("summary.json").is_file(), "{case}");
    }
}

#[test]
fn bad_grids_are_clear_errors() {
    let m = sweep_error("[grid]");
    assert!(m.contains("`sweep.grid`") && m.contains("is empty"), "{m}");
    let m = sweep_error("[grid]\n\"gust.length\" = [9]");
    assert!(
        m.contains("`sweep.grid.\"gust.length\"`") && m.contains("unknown parameter"),
        "{m}"
    );
    let m = sweep_error("[grid]\n\"gust.gradient\" = []");
    assert!(
        m.contains("`sweep.grid.\"gust.gradient\"`") && m.contains("empty"),
        "{m}"
    );
    let m = sweep_error("[grid]\n\"gust.gradient\" = 9");
    assert!(m.contains("list of numbers"), "{m}");
    let m = sweep_error("[grid]\n\"gust.gradient\" = [9, 500]");
    assert!(
        m.contains("`sweep.grid.\"gust.gradient\"[1]`") && m.contains("out of range"),
        "{m}"
    );
    let m = sweep_error("parameter = \"gust.gradient\"\nvalues = [9]\n[grid]\n\"gust.sign\" = [1]");
    assert!(m.contains("`sweep.grid`") && m.contains("not both"), "{m}");
    let m = sweep_error("[grid]\n\"flow.mach\" = [0.3]\n\"flight.altitude\" = [0, 1000]");
    assert!(
        m.contains("`sweep.grid.\"flow.mach\"`") && m.contains("contradicts \"flight.altitude\""),
        "{m}"
    );
    let m = sweep_error("[grid]\n\"gust.gradient\" = [9]\n\"gust.sign\" = [1, -1, 1]");
    assert!(
        m.contains("`sweep.grid.\"gust.sign\"[2]`") && m.contains("repeats"),
        "{m}"
    );
    let m = sweep_error("values = [9]");
    assert!(
        m.contains("`sweep.parameter`") && m.contains("missing"),
        "{m}"
    );
}

/// `[output] files`: a campaign writes only what it asks for in each case folder (the sweep
/// summary always); the files it writes are those of a full run; bad names are named errors.
#[test]
fn output_files_choose_what_each_case_writes() {
    let dir = common::temp_dir("sweep", "files");
    let path = dir.join("files.toml");
    std::fs::write(
        &path,
        section()
            .add_table("output", "files = [\"summary\"]")
            .add_table("sweep", "parameter = \"gust.gradient\"\nvalues = [9, 40]")
            .text(),
    )
    .unwrap();
    let out = dir.join("out");
    run_ok(&path, &out, &[]);
    let mut written: Vec<String> = std::fs::read_dir(out.join("gust.gradient=9"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    written.sort();
    assert_eq!(written, ["model.json", "summary.json"]);
    assert!(out.join("sweep_summary.csv").is_file() && out.join("sweep_summary.json").is_file());
    // The same summary.json as a run that writes everything (but for the file it names).
    let full = dir.join("full.toml");
    std::fs::write(&full, section().set("gust.gradient", 9.0).text()).unwrap();
    run_ok(&full, &dir.join("full"), &[]);
    let without_file = |path: &Path| {
        let mut v = common::read_json(path);
        v.as_object_mut().unwrap().remove("file");
        v
    };
    assert_eq!(
        without_file(&dir.join("full/summary.json")),
        without_file(&out.join("gust.gradient=9/summary.json"))
    );
    assert!(dir.join("full/run.mcap").is_file() && dir.join("full/timeseries.csv").is_file());

    let csv_only = dir.join("csv.toml");
    std::fs::write(
        &csv_only,
        section()
            .add_table("output", "files = [\"csv\", \"mcap\"]")
            .text(),
    )
    .unwrap();
    run_ok(&csv_only, &dir.join("csv"), &[]);
    assert!(dir.join("csv/timeseries.csv").is_file() && dir.join("csv/run.mcap").is_file());
    assert!(!dir.join("csv/summary.json").exists() && !dir.join("csv/run.rrd").exists());

    for (files, says) in [
        (
            "[\"summary\", \"pdf\"]",
            "`output.files[1]`: unknown file kind `pdf`; allowed: \"summary\"",
        ),
        (
            "[\"csv\", \"csv\"]",
            "`output.files[1]`: `csv` is listed twice",
        ),
    ] {
        let text = section()
            .add_table("output", &format!("files = {files}"))
            .text();
        let e = doublet::input::parse(&text, Path::new("f.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains(says), "{e}");
    }
}

/// `sweep-summary` refuses shards made from another scenario text (its CRC-32 in every shard
/// summary, with the doublet version).
#[test]
fn shards_of_another_scenario_text_are_refused() {
    let dir = common::temp_dir("sweep", "hash");
    let body = "parameter = \"gust.gradient\"\nvalues = [9, 40]";
    let a = dir.join("a.toml");
    let b = dir.join("b.toml");
    std::fs::write(&a, section().add_table("sweep", body).text()).unwrap();
    std::fs::write(
        &b,
        section()
            .set("simulation.duration", 0.3)
            .add_table("sweep", body)
            .text(),
    )
    .unwrap();
    let out = dir.join("out");
    run_ok(&a, &out, &["--shard", "0/2"]);
    run_ok(&b, &out, &["--shard", "1/2"]);
    let shard = common::read_json(&out.join("sweep_summary.shard-0-of-2.json"));
    assert_eq!(shard["scenario_hash"].as_str().unwrap().len(), 8, "{shard}");
    assert_eq!(shard["doublet_version"], env!("CARGO_PKG_VERSION"));
    let (ok, _, stderr) = doublet(&["sweep-summary", out.to_str().unwrap()]);
    assert!(!ok, "merged shards of two scenario texts");
    assert!(
        stderr.contains("another scenario text or doublet version"),
        "{stderr}"
    );
    // The same text merges.
    run_ok(&a, &out, &["--shard", "1/2"]);
    let (ok, _, stderr) = doublet(&["sweep-summary", out.to_str().unwrap()]);
    assert!(ok, "{stderr}");
}
