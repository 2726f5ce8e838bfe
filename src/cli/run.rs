//! `doublet run FILE [--out DIR] [--shard i/n] [--spawn]` and `doublet sweep-summary DIR`.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::bail;
use doublet::output::run::write_files_to;
use doublet::run::simulate;
use doublet::scenario;
use doublet::sweep::{Shard, load, merge, run_sweep, summary_text};

/// `doublet run FILE [--out DIR] [--shard i/n] [--spawn]`: a sweep when the file has
/// `[sweep]`, else one run.
pub fn command(
    file: &Path,
    out: Option<PathBuf>,
    shard: Option<Shard>,
    spawn: bool,
) -> anyhow::Result<()> {
    let Some(sweep) = load(file)? else {
        if let Some(s) = shard {
            bail!(
                "--shard {}/{}: {} has no [sweep] table; --shard splits the cases of a sweep",
                s.index,
                s.count,
                file.display()
            );
        }
        return single(file, out, spawn);
    };
    if spawn {
        bail!(
            "--spawn streams one run to a Rerun viewer; {} has a [sweep], whose cases each \
             write their run.rrd",
            file.display()
        );
    }
    let stop = super::interrupt_flag();
    let dir = super::output_dir(out, &sweep.name);
    let outcome = run_sweep(&sweep, &dir, shard, true, stop)?;
    for (case, ws) in &outcome.warnings {
        for w in ws {
            eprintln!("warning: {case}: {w}");
        }
    }
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{}: sweep of {} over {} cases{}, {} ran ({} GAF fit{})",
        sweep.name,
        sweep.parameter,
        sweep.cases.len(),
        shard
            .map(|s| format!(" (shard {}/{})", s.index, s.count))
            .unwrap_or_default(),
        outcome.rows.len(),
        outcome.fits,
        if outcome.fits == 1 { "" } else { "s" }
    );
    text.push_str(&summary_text(&outcome.summary));
    let _ = writeln!(text, "wrote {}", dir.display());
    let _ = std::io::Write::write_all(&mut std::io::stdout(), text.as_bytes());
    Ok(())
}

/// `doublet sweep-summary DIR`.
pub fn merge_command(dir: &Path) -> anyhow::Result<()> {
    let summary = merge(dir)?;
    let mut text = format!(
        "{}: merged {} cases of {}\n",
        summary["scenario"].as_str().unwrap_or(""),
        summary["cases_run"],
        summary["parameter"].as_str().unwrap_or("")
    );
    text.push_str(&summary_text(&summary));
    let _ = writeln!(text, "wrote {}", dir.join("sweep_summary.json").display());
    let _ = std::io::Write::write_all(&mut std::io::stdout(), text.as_bytes());
    Ok(())
}

/// One run; `spawn` streams the Rerun recording to a viewer.
fn single(file: &Path, out: Option<PathBuf>, spawn: bool) -> anyhow::Result<()> {
    // Installed first, so that Ctrl-C during the sweep and fit stops before the first step and
    // still writes the files.
    let stop = super::interrupt_flag();
    let scenario = scenario::load(file)?;
    let result = simulate(&scenario, true, stop)?;
    super::warn(&result.warnings);
    let dir = super::output_dir(out, &scenario.name);
    super::warn(&write_files_to(&dir, &scenario, &result, spawn)?);
    let m = &result.model;
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{}: {} states, {} inputs, {} outputs; largest eigenvalue real part {:.4} 1/s; \
         simulated {} s{}",
        scenario.name,
        m.states.len(),
        m.inputs.len(),
        m.outputs.len(),
        result.max_real_eigenvalue,
        result.times.last().copied().unwrap_or(0.0),
        if result.interrupted {
            " (interrupted)"
        } else {
            ""
        }
    );
    for name in m.outputs.iter().map(|s| s.name.as_str()) {
        if name.ends_with("load_factor") || name == "lift" || name == "root_bending_moment" {
            if let Some(i) = m.output_index(name) {
                let (v, t) = result.largest(i);
                let _ = writeln!(
                    text,
                    "  peak {name} = {v:.6e} {} at t = {t:.4} s",
                    m.outputs[i].unit
                );
            }
        }
    }
    let _ = writeln!(text, "wrote {}", dir.display());
    // A closed stdout (e.g. piped into `head`) is not an error of the run: the files are written.
    let _ = std::io::stdout().write_all(text.as_bytes());
    Ok(())
}
