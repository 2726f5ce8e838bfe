//! A load-case campaign at scale (issue 11 § 4, issue 24 item 1): 1000 discrete-gust cases,
//! 10 gradients x 2 signs x 50 airspeeds in one `[sweep.grid]` on the bundled BACT section
//! (benches/scenarios/bact_campaign_1000.toml), timed three ways side by side in one run
//! (A B C, A B C, A B C; medians of the three, with min and max):
//!
//! - old: every case the plain way, writing its folder (`files = ["summary"]`: summary.json +
//!   model.json, each synced), as before issue 24;
//! - plain, no files: the same per-case path writing nothing (`files = ["table"]` through
//!   `sweep::run`), which separates what batching saves from what the writes cost;
//! - new: `pipeline::campaign::run`, the cases of each airspeed advanced together, then the
//!   sweep summary and the shard's results table.
//!
//! Then the command line, `doublet run` as a process on the same scenario with
//! `files = ["summary"]` (old) and `files = ["table"]` (new), three pairs. Every phase of each
//! is printed, the campaign's inner phases (state spaces, Φ/Γ, time loops) too. The baseline
//! in the same run: one plain run of the first case, fit included, and its time loop alone.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use doublet::input::sweep;
use doublet::output::run::write_files;
use doublet::output::sweep::{summary_json, write_summary_and_table};
use doublet::pipeline::campaign;
use doublet::pipeline::sweep::{SweepRun, run};
use doublet::progress::{Progress, Silent};

fn scenario() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/scenarios/bact_campaign_1000.toml")
}

/// The campaign's text, with `files` instead of its `["table"]`.
fn campaign_text(files: &str) -> String {
    let text = std::fs::read_to_string(scenario()).expect("the bench scenario");
    assert!(text.contains("files = [\"table\"]"));
    text.replace("files = [\"table\"]", &format!("files = {files}"))
}

/// Notes when the case loop starts (after the shared fits).
struct Phases {
    cases_started: Mutex<Option<Instant>>,
}

impl Progress for Phases {
    fn start(&self, message: &str, _len: u64, _unit: &str) {
        if message.starts_with("sweep") {
            *self.cases_started.lock().unwrap() = Some(Instant::now());
        }
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Way {
    Old,
    PlainNoFiles,
    New,
}

/// One campaign's phases: expand, fit, cases, writes summed over threads, summary (and
/// table), total; and the run's inner phases.
struct Timed {
    phases: [Duration; 6],
    inner: Vec<(&'static str, Duration)>,
}

fn campaign(text: &str, dir: &Path, way: Way) -> Timed {
    let file = dir.join("campaign.toml");
    let begin = Instant::now();
    let sweep = sweep::parse(text, &file).unwrap().unwrap();
    let expanded = Instant::now();
    assert_eq!(sweep.cases.len(), 1000);
    let phases = Phases {
        cases_started: Mutex::new(None),
    };
    let writes = Mutex::new(Duration::ZERO);
    let stop = AtomicBool::new(false);
    let write_case = |case: &doublet::pipeline::sweep::SweepCase,
                      result: &doublet::pipeline::RunResult| {
        let t = Instant::now();
        let w = write_files(&dir.join(&case.name), &case.case, result);
        *writes.lock().unwrap() += t.elapsed();
        w
    };
    let out: SweepRun = match way {
        Way::Old | Way::PlainNoFiles => run(&sweep, None, None, &phases, &stop, write_case),
        Way::New => campaign::run(&sweep, None, None, &phases, &stop, write_case),
    }
    .unwrap();
    assert!(out.errors.is_empty() && out.rows.len() == 1000 && out.fits == 1);
    assert_eq!(out.batched, if way == Way::New { 1000 } else { 0 });
    let cases_done = Instant::now();
    let summary = summary_json(
        &sweep.name,
        &file.display().to_string(),
        &sweep.parameters,
        &sweep.scenario_hash,
        sweep.cases.len(),
        None,
        &out.rows,
    );
    // The table layout writes its results table with the summary (one sync).
    write_summary_and_table(dir, "sweep_summary", &summary, &out.rows, way != Way::Old).unwrap();
    let end = Instant::now();
    let started = phases
        .cases_started
        .lock()
        .unwrap()
        .expect("the case loop ran");
    Timed {
        phases: [
            expanded - begin,
            started - expanded,
            cases_done - started,
            *writes.lock().unwrap(),
            end - cases_done,
            end - begin,
        ],
        inner: out.phases,
    }
}

fn median(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2], v[v.len() - 1])
}

/// `doublet run FILE --out DIR` as a process: its wall seconds.
fn command_line(file: &Path, dir: &Path) -> f64 {
    let _ = std::fs::remove_dir_all(dir);
    let t = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_doublet"))
        .args([
            "run",
            file.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let wall = t.elapsed().as_secs_f64();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    wall
}

fn main() {
    let dir = std::env::temp_dir().join(format!("doublet_campaign_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let old_text = campaign_text("[\"summary\"]");
    let new_text = campaign_text("[\"table\"]");

    // Baseline: one plain run of the first case (fit included) and its time loop alone.
    let sweep = sweep::parse(&new_text, &dir.join("campaign.toml"))
        .unwrap()
        .unwrap();
    let first = &sweep.cases[0].case;
    let stop = AtomicBool::new(false);
    let mut single = Vec::new();
    let mut time_loop = Vec::new();
    let fit = first.fit_aero(&Silent).unwrap();
    for _ in 0..3 {
        let t = Instant::now();
        first.simulate(None, &Silent, &stop).unwrap();
        single.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        first.simulate(Some(&fit), &Silent, &stop).unwrap();
        time_loop.push(t.elapsed().as_secs_f64());
    }

    let ways = [
        (Way::Old, &old_text, "old: per case, folders (summary)"),
        (Way::PlainNoFiles, &new_text, "plain per case, no files"),
        (Way::New, &new_text, "new: batched campaign, table"),
    ];
    let mut runs: Vec<Vec<Timed>> = vec![Vec::new(), Vec::new(), Vec::new()];
    for i in 0..3 {
        for (w, (way, text, _)) in ways.iter().enumerate() {
            let d = dir.join(format!("run{i}_{w}"));
            std::fs::create_dir_all(&d).unwrap();
            runs[w].push(campaign(text, &d, *way));
            let _ = std::fs::remove_dir_all(&d);
        }
    }
    // The command line, old and new, in pairs.
    let old_file = dir.join("campaign_old.toml");
    std::fs::write(&old_file, &old_text).unwrap();
    let (mut cli_old, mut cli_new) = (Vec::new(), Vec::new());
    for _ in 0..3 {
        cli_old.push(command_line(&old_file, &dir.join("cli_old")));
        cli_new.push(command_line(&scenario(), &dir.join("cli_new")));
    }

    println!(
        "campaign: 1000 cases (10 gradients x 2 signs x 50 airspeeds) on {} threads, \
         medians of 3 (min .. max)",
        rayon::current_num_threads()
    );
    let phase =
        |w: usize, k: usize| median(runs[w].iter().map(|r| r.phases[k].as_secs_f64()).collect());
    println!(
        "  {:<42} {:>24} {:>24} {:>24}",
        "phase", ways[0].2, ways[1].2, ways[2].2
    );
    for (name, k) in [
        ("whole campaign", 5),
        ("expand and validate the cases", 0),
        ("GAF sweep and fit (one, shared)", 1),
        ("time simulations + writes", 2),
        ("per-case writes (summed over threads)", 3),
        ("sweep summary (and table)", 4),
    ] {
        let cell = |w: usize| {
            let (lo, med, hi) = phase(w, k);
            format!("{med:.3} ({lo:.3} .. {hi:.3})")
        };
        println!(
            "  {name:<42} {:>24} {:>24} {:>24}",
            cell(0),
            cell(1),
            cell(2)
        );
    }
    let total = |w: usize| phase(w, 5).1;
    println!(
        "  ratios, whole campaign: old / new {:.2}x, plain no files / new {:.2}x, old / plain \
         no files {:.2}x",
        total(0) / total(2),
        total(1) / total(2),
        total(0) / total(1)
    );
    println!("  the new campaign's inner phases (medians):");
    for (j, (name, _)) in runs[2][0].inner.iter().enumerate() {
        let (lo, med, hi) = median(runs[2].iter().map(|r| r.inner[j].1.as_secs_f64()).collect());
        println!("    {name:<44} {med:.3} s ({lo:.3} .. {hi:.3})");
    }
    let (old_lo, old_med, old_hi) = median(cli_old);
    let (new_lo, new_med, new_hi) = median(cli_new);
    println!(
        "  command line `doublet run`: old (files = [\"summary\"]) {old_med:.3} s ({old_lo:.3} .. \
         {old_hi:.3}), new (files = [\"table\"]) {new_med:.3} s ({new_lo:.3} .. {new_hi:.3}): \
         {:.2}x",
        old_med / new_med
    );
    let (single_min, single_med, _) = median(single);
    let (loop_min, loop_med, _) = median(time_loop);
    println!(
        "  baseline, same run: one plain run {single_med:.4} s (min {single_min:.4}), its time \
         loop alone {loop_med:.4} s (min {loop_min:.4})"
    );
    for (w, (_, _, name)) in ways.iter().enumerate() {
        println!(
            "  per case, {name}: {:.4} s = {:.3} x a plain run, {:.3} x its time loop",
            total(w) / 1000.0,
            total(w) / 1000.0 / single_med,
            total(w) / 1000.0 / loop_med
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
