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
