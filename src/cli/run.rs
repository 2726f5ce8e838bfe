//! `doublet run FILE [--out DIR] [--shard i/n] [--spawn] [--fit-cache DIR]` and
//! `doublet sweep-summary DIR`.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::bail;
use doublet::input;
use doublet::input::sweep::load_selected;
use doublet::output::run::{write_files, write_files_to};
use doublet::output::sweep::{merge, summary_json, summary_text, write_summary_and_table};
use doublet::pipeline::fit_cache::FitCache;
use doublet::pipeline::sweep::Shard;

/// `doublet run FILE [--out DIR] [--shard i/n] [--spawn] [--fit-cache DIR]`: a sweep when
/// the file has `[sweep]`, else one run.
pub fn command(
    file: &Path,
    out: Option<PathBuf>,
    shard: Option<Shard>,
    spawn: bool,
    fit_cache: Option<PathBuf>,
) -> anyhow::Result<()> {
    let cache = fit_cache.map(FitCache::new);
    // A shard keeps (and validates in full) its own cases only.
    let Some(sweep) = load_selected(file, shard)? else {
        if let Some(s) = shard {
            bail!(
                "--shard {}/{}: {} has no [sweep] table; --shard splits the cases of a sweep",
                s.index,
                s.count,
                file.display()
            );
        }
        return single(file, out, spawn, cache.as_ref());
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
    // Cases without files of their own advance in groups (pipeline::campaign); the others
    // write their folders as each ends.
    let run = doublet::pipeline::campaign::run(
        &sweep,
        shard,
        cache.as_ref(),
        &super::progress::Bars::default(),
        stop,
        |case, result| write_files(&dir.join(&case.name), &case.case, result),
    )?;
    let summary = summary_json(
        &sweep.name,
        &sweep.file.display().to_string(),
        &sweep.parameters,
        &sweep.scenario_hash,
        sweep.cases_total,
        shard,
        &run.rows,
    );
    let stem = match shard {
        Some(s) => format!("sweep_summary.{}", s.suffix()),
        None => "sweep_summary".to_string(),
    };
    // `[output] files` is the scenario's, the same in every case.
    let table = sweep
        .cases
        .first()
        .and_then(|c| c.case.run.as_ref())
        .is_some_and(|r| r.files.table);
    write_summary_and_table(&dir, &stem, &summary, &run.rows, table)?;
    if !run.errors.is_empty() {
        bail!(
            "{} of {} cases failed (the others are written):\n{}",
            run.errors.len(),
            run.selected,
            run.errors.join("\n")
        );
    }
    for (case, ws) in &run.warnings {
        for w in ws {
            eprintln!("warning: {case}: {w}");
        }
    }
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{}: sweep of {} over {} cases{}, {} ran ({} GAF fit{}{})",
        sweep.name,
        sweep.parameter,
        sweep.cases_total,
        shard
            .map(|s| format!(" (shard {}/{})", s.index, s.count))
            .unwrap_or_default(),
        run.rows.len(),
        run.fits,
        if run.fits == 1 { "" } else { "s" },
        if run.fits_from_cache > 0 {
            format!(", {} from the fit cache", run.fits_from_cache)
        } else {
            String::new()
        }
    );
    text.push_str(&summary_text(&summary));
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
fn single(
    file: &Path,
    out: Option<PathBuf>,
    spawn: bool,
    cache: Option<&FitCache>,
) -> anyhow::Result<()> {
    // Installed first, so that Ctrl-C during the sweep and fit stops before the first step and
    // still writes the files.
    let stop = super::interrupt_flag();
    let case = input::load(file)?;
    let bars = super::progress::Bars::default();
    let fit = match cache {
        Some(cache) => {
            case.run_setup("run")?;
            let (fit, used) = cache.fit(&case, &bars)?;
            super::warn(&used.warnings);
            let verb = if used.hit { "reused" } else { "stored" };
            eprintln!("fit cache: {verb} {}", used.path.display());
            Some(fit)
        }
        None => None,
    };
    let result = case.simulate(fit.as_ref(), &bars, stop)?;
    super::warn(&result.warnings);
    let dir = super::output_dir(out, &case.name);
    super::warn(&write_files_to(&dir, &case, &result, spawn)?);
    let m = &result.model;
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{}: {} states, {} inputs, {} outputs; largest eigenvalue real part {:.4} 1/s; \
         simulated {} s{}",
        case.name,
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
