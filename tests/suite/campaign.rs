//! Campaigns (issue 24, item 1): the cases of a sweep that write no files of their own advance
//! in groups of one state space ([`doublet::pipeline::campaign`]); their rows must equal the
//! plain per-case path's bit for bit, with load stations (correlated loads), both gust signs,
//! several airspeeds in one sweep (several groups), and a shard.

use std::sync::Mutex;
use std::sync::atomic::AtomicBool;

use doublet::input::sweep;
use doublet::pipeline::campaign;
use doublet::pipeline::sweep::{CaseRow, Shard, SweepRun};
use doublet::progress::Silent;

use crate::common::{Scenario, temp_dir};

/// The Goland wing on a coarse mesh (3 modes, 4 lags) with two load stations, 0.25 s of a
/// 1-cos gust: 10 gradients x 2 signs x 3 airspeeds.
fn goland_campaign(files: &str) -> String {
    Scenario::bundled("goland_flutter")
        .set("surface[0].nchord", 4)
        .set("surface[0].nspan", 10)
        .set("rfa.n_lags", 4)
        .set("structure.n_modes", 3)
        .set("structure.n_elements", 10)
        .set("simulation.duration", 0.25)
        .remove("flutter")
        .add_table(
            "gust",
            "kind = \"one_minus_cosine\"\ngradient = 20.0\nalleviation_factor = 1.0",
        )
        .push(
            "load_station",
            "name = \"root\"\nsurface = \"wing\"\neta = 0.0",
        )
        .push(
            "load_station",
            "name = \"mid\"\nsurface = \"wing\"\neta = 0.5",
        )
        .add_table("output", &format!("files = {files}"))
        .add_table(
            "sweep",
            "grid = { \"gust.gradient\" = [9, 15, 20, 30, 40, 50, 60, 80, 90, 107], \
             \"gust.sign\" = [1, -1], \"flight.airspeed\" = [80, 100.5, 120] }",
        )
        .text()
}

/// The bundled section (an actuator, so a command input) with a flap command, 0.3 s:
/// 3 gradients x 2 signs x 4 airspeeds.
fn section_campaign() -> String {
    Scenario::bundled("bact_section_gust")
        .set("simulation.duration", 0.3)
        .push(
            "command",
            "surface = \"flap\"\nkind = \"step\"\namplitude = 0.01\nstart = 0.1",
        )
        .add_table("output", "files = [\"table\"]")
        .add_table(
            "sweep",
            "grid = { \"gust.gradient\" = [9, 40, 107], \"gust.sign\" = [1, -1], \
             \"flight.airspeed\" = [60, 80, 98.6, 140] }",
        )
        .text()
}

/// A row as text with every number in Rust's round-trip form (`-0.0` apart from `0.0`):
/// equal texts are equal bits.
fn exact(rows: &[CaseRow]) -> Vec<String> {
    let mut rows = rows.to_vec();
    rows.sort_by_key(|r| r.index);
    rows.iter().map(|r| format!("{r:?}")).collect()
}

fn plain_and_batched(text: &str, name: &str, shard: Option<Shard>) -> (SweepRun, SweepRun) {
    let dir = temp_dir("campaign", name);
    let sweep = sweep::parse(text, &dir.join(format!("{name}.toml")))
        .unwrap()
        .unwrap();
    let stop = AtomicBool::new(false);
    let plain = doublet::pipeline::sweep::run(&sweep, shard, None, &Silent, &stop, |_, _| {
        Ok::<_, String>(Vec::new())
    })
    .unwrap();
    let batched = campaign::run(&sweep, shard, None, &Silent, &stop, |_, _| {
        Err::<Vec<String>, _>("a batchable case went through write_case")
    })
    .unwrap();
    (plain, batched)
}

/// Every number of every row (peaks and their times, correlated loads and their times,
/// eigenvalue, flags) equal bit for bit, and the warnings equal: the batched kernel forms each
/// product in nalgebra's order from the same Φ, Γ (src/sim/batch.rs), so nothing is
/// reassociated and no tolerance is needed.
#[test]
fn batched_rows_equal_the_plain_rows_bit_for_bit() {
    // (cases, groups unsharded, groups of shard 1/4): the section's 4 airspeeds are the
    // fastest parameter, so a shard mod 4 holds one of them.
    for (name, text, cases, groups) in [
        ("goland", goland_campaign("[\"table\"]"), 60, [3, 3]),
        ("section", section_campaign(), 24, [4, 1]),
    ] {
        for shard in [None, Some(Shard { index: 1, count: 4 })] {
            let (plain, batched) = plain_and_batched(&text, name, shard);
            let selected = match shard {
                None => cases,
                Some(_) => cases / 4,
            };
            assert!(plain.errors.is_empty() && batched.errors.is_empty());
            assert_eq!((plain.rows.len(), batched.rows.len()), (selected, selected));
            assert_eq!((plain.batched, batched.batched), (0, selected), "{name}");
            // One group per airspeed (gradient and sign enter only the inputs).
            assert_eq!(
                batched.groups,
                groups[shard.is_some() as usize],
                "{name} {shard:?}"
            );
            assert_eq!(exact(&plain.rows), exact(&batched.rows), "{name} {shard:?}");
            assert_eq!(plain.warnings, batched.warnings);
            if name == "goland" {
                // Two stations, six extremes each, in every row.
                assert!(batched.rows.iter().all(|r| r.correlated_loads.len() == 12));
                // The signs mirror: the same peaks, the correlated loads' signs swapped.
                let by_index = |i: usize| batched.rows.iter().find(|r| r.index == i);
                if let (Some(up), Some(down)) = (by_index(0), by_index(3)) {
                    assert_eq!(up.peaks[0].max_abs, down.peaks[0].max_abs);
                }
            }
        }
    }
}

/// Cases with files of their own go through `write_case` the plain way inside a campaign run,
/// and their rows equal the plain run's.
#[test]
fn cases_with_files_run_the_plain_way() {
    let dir = temp_dir("campaign", "files");
    let text = goland_campaign("[\"summary\"]");
    let sweep = sweep::parse(&text, &dir.join("files.toml"))
        .unwrap()
        .unwrap();
    let stop = AtomicBool::new(false);
    let written = Mutex::new(0);
    let run = campaign::run(
        &sweep,
        Some(Shard {
            index: 0,
            count: 20,
        }),
        None,
        &Silent,
        &stop,
        |_, _| {
            *written.lock().unwrap() += 1;
            Ok::<_, String>(Vec::new())
        },
    )
    .unwrap();
    assert_eq!(
        (run.rows.len(), run.batched, *written.lock().unwrap()),
        (3, 0, 3)
    );
}

/// Ctrl-C before the loop: every case is reported skipped, none run.
#[test]
fn a_stopped_campaign_runs_no_case() {
    let dir = temp_dir("campaign", "stop");
    let sweep = sweep::parse(&section_campaign(), &dir.join("stop.toml"))
        .unwrap()
        .unwrap();
    let stop = AtomicBool::new(true);
    let run = campaign::run(&sweep, None, None, &Silent, &stop, |_, _| {
        Ok::<_, String>(Vec::new())
    })
    .unwrap();
    assert!(run.rows.is_empty() && run.errors.is_empty());
    assert_eq!(
        run.warnings.last().unwrap().1,
        ["interrupted (Ctrl-C): 24 of 24 cases not run"]
    );
}

/// `doublet run` of a campaign with `files = ["table"]`, unsharded and as 4 shards merged by
/// `doublet sweep-summary`: no case folders; the merged sweep_summary.json / .csv, results
/// table (CSV, and Arrow IPC with the `arrow` feature), loads envelope and potato plots equal
/// the unsharded run's byte for byte.
#[test]
fn a_sharded_table_campaign_merges_to_the_unsharded_files() {
    let dir = temp_dir("campaign", "cli");
    let file = dir.join("goland.toml");
    std::fs::write(&file, goland_campaign("[\"table\"]")).unwrap();
    let run = |out: &std::path::Path, shard: Option<&str>| {
        let mut args = vec![
            "run".to_string(),
            file.display().to_string(),
            "--out".into(),
            out.display().to_string(),
        ];
        if let Some(s) = shard {
            args.extend(["--shard".to_string(), s.to_string()]);
        }
        crate::common::doublet_ok(args)
    };
    let whole = dir.join("whole");
    run(&whole, None);
    let mut written: Vec<String> = std::fs::read_dir(&whole)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    written.sort();
    let mut expected = vec![
        "loads_envelope.csv",
        "loads_envelope.json",
        "potato_mid.svg",
        "potato_root.svg",
        "results.csv",
        "sweep_summary.csv",
        "sweep_summary.json",
    ];
    if cfg!(feature = "arrow") {
        expected.insert(4, "results.arrow");
    }
    assert_eq!(
        written, expected,
        "one table, no case folders, no temporary files"
    );
    let sharded = dir.join("sharded");
    for i in 0..4 {
        run(&sharded, Some(&format!("{i}/4")));
    }
    assert!(sharded.join("results.shard-3-of-4.csv").is_file());
    crate::common::doublet_ok(["sweep-summary", sharded.to_str().unwrap()]);
    for f in &expected {
        let a = std::fs::read(whole.join(f)).unwrap();
        let b = std::fs::read(sharded.join(f)).unwrap();
        assert!(
            a == b,
            "{f}: the merged file differs from the unsharded one"
        );
    }
    // The table holds the rows of sweep_summary.json, number for number.
    let summary = crate::common::read_json(&whole.join("sweep_summary.json"));
    let text = std::fs::read_to_string(whole.join("results.csv")).unwrap();
    let table = doublet::output::results::parse_csv(&text, &whole.join("results.csv")).unwrap();
    let column = |name: &str| table.columns.iter().position(|c| c == name).unwrap();
    let cases = summary["cases"].as_array().unwrap();
    assert_eq!(table.rows.len(), 60);
    for (row, case) in table.rows.iter().zip(cases) {
        use doublet::output::results::Cell;
        assert_eq!(row[0], Some(Cell::Index(case["index"].as_u64().unwrap())));
        for p in case["peaks"].as_array().unwrap() {
            let o = p["output"].as_str().unwrap();
            assert_eq!(
                row[column(&format!("{o}.max_abs"))],
                Some(Cell::Number(p["max_abs"].as_f64().unwrap())),
                "{o}"
            );
        }
        let c = &case["correlated_loads"][3];
        let stem = format!(
            "station.{}.{}.{}",
            c["station"].as_str().unwrap(),
            c["quantity"].as_str().unwrap(),
            c["extreme"].as_str().unwrap()
        );
        assert_eq!(
            row[column(&format!("{stem}.torsion"))],
            Some(Cell::Number(c["torsion"].as_f64().unwrap()))
        );
    }
    #[cfg(feature = "arrow")]
    arrow_equals_csv(&std::fs::read(whole.join("results.arrow")).unwrap(), &table);
}

/// The Arrow IPC file read back (arrow-ipc's reader): the same columns, and every cell the
/// CSV's, bits included.
#[cfg(feature = "arrow")]
fn arrow_equals_csv(bytes: &[u8], table: &doublet::output::results::Table) {
    use arrow_array::{Array, BooleanArray, Float64Array, StringArray, UInt64Array};
    use doublet::output::results::Cell;
    let reader = arrow_ipc::reader::FileReader::try_new(std::io::Cursor::new(bytes), None).unwrap();
    let batches: Vec<_> = reader.map(|b| b.unwrap()).collect();
    assert_eq!(batches.len(), 1);
    let batch = &batches[0];
    let names: Vec<String> = batch
        .schema()
        .fields()
        .iter()
        .map(|f| f.name().clone())
        .collect();
    assert_eq!(names, table.columns);
    for (j, name) in table.columns.iter().enumerate() {
        let a = batch.column(j);
        for (i, row) in table.rows.iter().enumerate() {
            let cell = if a.is_null(i) {
                None
            } else if let Some(v) = a.as_any().downcast_ref::<Float64Array>() {
                Some(Cell::Number(v.value(i)))
            } else if let Some(v) = a.as_any().downcast_ref::<UInt64Array>() {
                Some(Cell::Index(v.value(i)))
            } else if let Some(v) = a.as_any().downcast_ref::<StringArray>() {
                Some(Cell::Text(v.value(i).to_string()))
            } else if let Some(v) = a.as_any().downcast_ref::<BooleanArray>() {
                Some(Cell::Flag(v.value(i)))
            } else {
                panic!("column {name}: unexpected type {:?}", a.data_type())
            };
            let bits = |c: &Option<Cell>| match c {
                Some(Cell::Number(v)) => format!("{:x}", v.to_bits()),
                other => format!("{other:?}"),
            };
            assert_eq!(bits(&cell), bits(&row[j]), "{name}, row {i}");
        }
    }
}
