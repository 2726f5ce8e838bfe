//! A load-case campaign at scale (issue 11 § 4): 1000 discrete-gust cases, 10 gradients x
//! 2 signs x 50 airspeeds in one `[sweep.grid]`, on the bundled BACT section, each case
//! writing its summary only (`[output] files = ["summary"]`), then the sweep summary.
//!
//! `cargo bench --bench campaign` prints the cases per second and where the time goes:
//! expanding and validating the 1000 cases, the one GAF sweep and fit they share (one Mach),
//! the time simulations (in parallel, rayon), the per-case writes (summed over the threads)
//! and the sweep summary. The baseline in the same run: one plain run of the first case, fit
//! included, and its time loop alone; the campaign's time per case is reported against both.
//! Three repetitions; the median is printed (with the minimum and maximum).

use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use doublet::input::sweep;
use doublet::output::run::write_files;
use doublet::output::sweep::{summary_json, write_summary};
use doublet::pipeline::sweep::run;
use doublet::progress::{Progress, Silent};

/// The bundled section with the campaign's grid and summary-only output.
fn campaign_text() -> String {
    let base = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/bact_section_gust.toml"),
    )
    .expect("the bundled scenario");
    let gradients: Vec<String> = (0..10)
        .map(|i| format!("{:.3}", 9.0 + i as f64 * (107.0 - 9.0) / 9.0))
        .collect();
    let airspeeds: Vec<String> = (0..50)
        .map(|i| format!("{:.3}", 60.0 + i as f64 * (140.0 - 60.0) / 49.0))
        .collect();
    format!(
        "{base}\n[output]\nfiles = [\"summary\"]\n\n[sweep.grid]\n\"gust.gradient\" = [{}]\n\
         \"gust.sign\" = [1, -1]\n\"flight.airspeed\" = [{}]\n",
        gradients.join(", "),
        airspeeds.join(", ")
    )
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

/// One campaign: (expand, fit, cases, writes summed over threads, summary, total, cases run).
fn campaign(text: &str, dir: &Path) -> [Duration; 6] {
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
    let out = run(&sweep, None, None, &phases, &stop, |case, result| {
        let t = Instant::now();
        let w = write_files(&dir.join(&case.name), &case.case, result);
        *writes.lock().unwrap() += t.elapsed();
        w
    })
    .unwrap();
    assert!(out.errors.is_empty() && out.rows.len() == 1000 && out.fits == 1);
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
    write_summary(dir, "sweep_summary", &summary, &out.rows).unwrap();
    let end = Instant::now();
    let started = phases
        .cases_started
        .lock()
        .unwrap()
        .expect("the case loop ran");
    [
        expanded - begin,
        started - expanded,
        cases_done - started,
        *writes.lock().unwrap(),
        end - cases_done,
        end - begin,
    ]
}

fn median(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2], v[v.len() - 1])
}

fn main() {
    let text = campaign_text();
    let dir = std::env::temp_dir().join(format!("doublet_campaign_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();

    // Baseline: one plain run of the first case (fit included) and its time loop alone.
    let sweep = sweep::parse(&text, &dir.join("campaign.toml"))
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

    let runs: Vec<[Duration; 6]> = (0..3)
        .map(|i| {
            let d = dir.join(format!("run{i}"));
            std::fs::create_dir_all(&d).unwrap();
            campaign(&text, &d)
        })
        .collect();
    let phase = |k: usize| median(runs.iter().map(|r| r[k].as_secs_f64()).collect());
    let (total_min, total, total_max) = phase(5);
    let (single_min, single_med, _) = median(single);
    let (loop_min, loop_med, _) = median(time_loop);
    println!(
        "campaign: 1000 cases (10 gradients x 2 signs x 50 airspeeds, summary only) on {} threads",
        rayon::current_num_threads()
    );
    println!(
        "  total {total:.3} s (min {total_min:.3}, max {total_max:.3}): {:.0} cases/s",
        1000.0 / total
    );
    for (name, k) in [
        ("expand and validate the cases", 0),
        ("GAF sweep and fit (one, shared)", 1),
        ("time simulations + writes (parallel)", 2),
        ("per-case writes (summed over threads)", 3),
        ("sweep summary", 4),
    ] {
        let (lo, med, hi) = phase(k);
        println!("  {name:<40} {med:8.3} s  ({lo:.3} .. {hi:.3})");
    }
    println!(
        "  baseline, same run: one plain run {single_med:.4} s (min {single_min:.4}), its time \
         loop alone {loop_med:.4} s (min {loop_min:.4})"
    );
    println!(
        "  per case in the campaign: {:.4} s = {:.3} x a plain run, {:.3} x its time loop",
        total / 1000.0,
        total / 1000.0 / single_med,
        total / 1000.0 / loop_med
    );
    let _ = std::fs::remove_dir_all(&dir);
}
