//! A sweep of cases ([`crate::input::sweep`] reads the `[sweep]` table): the cases that share a Mach
//! number share one GAF table and Roger fit (the fit is in reduced frequency; airspeed,
//! density, gust and commands enter only the state space and its inputs). The fits are made
//! one after the other (the DPM assembly is itself parallel and each holds its AIC matrix);
//! the time simulations, which need little memory, run in parallel (rayon), each handed to
//! the caller's `write_case` as soon as it ends, so memory holds a few runs, not all.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::correlated::{CorrelatedLoads, station_peaks};
use super::fit_cache::FitCache;
use super::{Case, PipelineError, RunResult};
use crate::progress::{Progress, Silent};
use crate::rfa;

/// One case of a sweep: the scenario with the parameter set.
#[derive(Debug, Clone)]
pub struct SweepCase {
    /// 0-based position in `values` (a grid: in the Cartesian product, last parameter
    /// fastest).
    pub index: usize,
    /// The folder name, `<parameter>=<value>` (sanitized; a grid's joined by `__`).
    pub name: String,
    /// The first parameter's value; `values`: every parameter's, in `Sweep::parameters` order.
    pub value: f64,
    pub values: Vec<f64>,
    pub case: Case,
}

/// A validated sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The scenario name (the sweep's folder under logs/).
    pub name: String,
    pub file: PathBuf,
    /// The parameters joined by `,` (one for a `parameter`/`values` sweep).
    pub parameter: String,
    pub parameters: Vec<String>,
    pub cases: Vec<SweepCase>,
    /// How many cases the sweep has: `cases.len()`, or more when only a shard's cases were
    /// kept ([`crate::input::sweep::parse_selected`]).
    pub cases_total: usize,
    /// CRC-32 (hex) of the scenario text: shards of one sweep carry the same, and
    /// `sweep-summary` refuses to merge others.
    pub scenario_hash: String,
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

    /// `shard-i-of-n`, the part of the shard's file names.
    pub fn suffix(&self) -> String {
        format!("shard-{}-of-{}", self.index, self.count)
    }
}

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
    /// Every parameter's value (a grid), in the sweep's `parameters` order.
    #[serde(default)]
    pub values: Vec<f64>,
    pub max_real_eigenvalue: f64,
    pub interrupted: bool,
    pub peaks: Vec<OutputPeak>,
    /// The load stations' correlated loads ([`super::correlated`]); none without stations.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub correlated_loads: Vec<CorrelatedLoads>,
    /// The stations' 1 g trimmed loads when the case has `[trim]` ([`super::correlated`]):
    /// the level its correlated loads (increments) add to.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub steady_loads: Vec<super::correlated::SteadyLoads>,
}

impl CaseRow {
    /// The row of a case's run: the peak |value| of every output and its time.
    pub fn of(case: &SweepCase, result: &RunResult) -> CaseRow {
        let peaks = result
            .model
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
        CaseRow {
            index: case.index,
            name: case.name.clone(),
            value: case.value,
            folder: case.name.clone(),
            values: case.values.clone(),
            max_real_eigenvalue: result.max_real_eigenvalue,
            interrupted: result.interrupted,
            peaks,
            correlated_loads: station_peaks(&case.case, result),
            // A trim that fails is the case's warning (the sweep's run).
            steady_loads: result.steady_loads.clone().unwrap_or_default(),
        }
    }
}

/// What a sweep (or one shard of it) produced.
#[derive(Debug, Clone)]
pub struct SweepRun {
    /// The rows of the cases that ran, in the order they ended.
    pub rows: Vec<CaseRow>,
    /// Per case that ran (and `sweep` for the sweep itself): its warnings.
    pub warnings: Vec<(String, Vec<String>)>,
    /// The cases that failed: `case <name>: <why>`.
    pub errors: Vec<String>,
    /// The cases the shard selected.
    pub selected: usize,
    /// The GAF tables and fits used (made here or read from the cache).
    pub fits: usize,
    /// Of them, read from the `--fit-cache` folder.
    pub fits_from_cache: usize,
    /// The cases advanced together ([`super::campaign`]) and their groups of one state
    /// space; 0 on the plain path.
    pub batched: usize,
    pub groups: usize,
    /// Wall time of each phase of the run after the fits, in order (a campaign's: state
    /// spaces and groups, Φ and Γ, batched time loops, plain cases).
    pub phases: Vec<(&'static str, std::time::Duration)>,
}

/// Per case: its row and warnings, or None when skipped after Ctrl-C, or why it failed.
pub(super) type Outcome = Result<Option<(CaseRow, Vec<String>)>, String>;

/// Runs the cases of `sweep` selected by `shard`; each finished run goes to `write_case`,
/// which returns its warnings. `stop` (Ctrl-C) ends every running time loop early and skips
/// the cases not yet started. (A campaign of cases without files of their own goes faster
/// through [`super::campaign::run`].)
pub fn run<E: std::fmt::Display>(
    sweep: &Sweep,
    shard: Option<Shard>,
    cache: Option<&FitCache>,
    progress: &dyn Progress,
    stop: &AtomicBool,
    write_case: impl Fn(&SweepCase, &RunResult) -> Result<Vec<String>, E> + Sync,
) -> Result<SweepRun, PipelineError> {
    let (selected, fits, cache_warnings, cache_hits) = start(sweep, shard, cache, progress)?;
    let results: Vec<Outcome> = selected
        .par_iter()
        .map(|case| simulate_case(case, &fits, progress, stop, &write_case))
        .collect();
    progress.finish();
    Ok(gather(
        selected.len(),
        fits.len(),
        cache_hits,
        cache_warnings,
        results,
    ))
}

/// What a sweep's run does before its cases ([`run`], [`super::campaign::run`]): the cases
/// `shard` selects, their fits ([`fits_by_mach`], with the cache's warnings and hits), and the
/// case counter started.
#[allow(clippy::type_complexity)]
pub(super) fn start<'a>(
    sweep: &'a Sweep,
    shard: Option<Shard>,
    cache: Option<&FitCache>,
    progress: &dyn Progress,
) -> Result<(Vec<&'a SweepCase>, Vec<(u64, rfa::Fit)>, Vec<String>, usize), PipelineError> {
    let selected = selected_cases(sweep, shard);
    let (fits, cache_warnings, cache_hits) = fits_by_mach(&selected, cache, progress)?;
    progress.start(
        &format!("sweep {}", sweep.parameter),
        selected.len() as u64,
        "cases",
    );
    Ok((selected, fits, cache_warnings, cache_hits))
}

/// The cases of `sweep` that `shard` selects, in order.
pub(super) fn selected_cases(sweep: &Sweep, shard: Option<Shard>) -> Vec<&SweepCase> {
    sweep
        .cases
        .iter()
        .filter(|c| shard.is_none_or(|s| s.selects(c.index)))
        .collect()
}

/// One case the plain way: [`Case::simulate`] on its Mach number's fit, then `write_case`.
pub(super) fn simulate_case<E: std::fmt::Display>(
    case: &SweepCase,
    fits: &[(u64, rfa::Fit)],
    progress: &dyn Progress,
    stop: &AtomicBool,
    write_case: &(impl Fn(&SweepCase, &RunResult) -> Result<Vec<String>, E> + Sync),
) -> Outcome {
    if stop.load(Ordering::SeqCst) {
        return Ok(None);
    }
    let failed = |e: &dyn std::fmt::Display| format!("case {}: {e}", case.name);
    let result = case
        .case
        .simulate(fit_of(fits, &case.case), &Silent, stop)
        .map_err(|e| failed(&e))?;
    let written = write_case(case, &result).map_err(|e| failed(&e))?;
    progress.advance(1);
    let mut warnings: Vec<String> = result.warnings.iter().map(ToString::to_string).collect();
    if let Err(e) = &result.steady_loads {
        warnings.push(steady_loads_warning(e));
    }
    Ok(Some((
        CaseRow::of(case, &result),
        warnings.into_iter().chain(written).collect(),
    )))
}

/// The fit of the case's Mach number among `fits` ([`fits_by_mach`]).
pub(super) fn fit_of<'a>(fits: &'a [(u64, rfa::Fit)], case: &Case) -> Option<&'a rfa::Fit> {
    fits.iter()
        .find(|(m, _)| *m == case.model.mach.to_bits())
        .map(|(_, f)| f)
}

/// The warning of a case whose `[trim]` does not solve.
pub(super) fn steady_loads_warning(e: &str) -> String {
    format!(
        "the [trim] of this case does not solve, so its envelope points have no 1 g totals: {e}"
    )
}

/// The [`SweepRun`] of the outcomes of the selected cases (in their order).
pub(super) fn gather(
    selected: usize,
    fits: usize,
    fits_from_cache: usize,
    cache_warnings: Vec<String>,
    results: Vec<Outcome>,
) -> SweepRun {
    let mut out = SweepRun {
        rows: Vec::new(),
        warnings: Vec::new(),
        errors: Vec::new(),
        selected,
        fits,
        fits_from_cache,
        batched: 0,
        groups: 0,
        phases: Vec::new(),
    };
    if !cache_warnings.is_empty() {
        out.warnings.push(("sweep".to_string(), cache_warnings));
    }
    let mut skipped = 0;
    for r in results {
        match r {
            Ok(Some((row, w))) => {
                out.warnings.push((row.name.clone(), w));
                out.rows.push(row);
            }
            Ok(None) => skipped += 1,
            Err(e) => out.errors.push(e),
        }
    }
    if skipped > 0 {
        out.warnings.push((
            "sweep".to_string(),
            vec![format!(
                "interrupted (Ctrl-C): {skipped} of {selected} cases not run"
            )],
        ));
    }
    out
}

/// One fit per distinct Mach number (bit-equal) of the cases, in order, one at a time, read
/// from `cache` when it has them; the cache's warnings and how many it gave.
#[allow(clippy::type_complexity)]
pub(super) fn fits_by_mach(
    cases: &[&SweepCase],
    cache: Option<&FitCache>,
    progress: &dyn Progress,
) -> Result<(Vec<(u64, rfa::Fit)>, Vec<String>, usize), PipelineError> {
    let (mut warnings, mut hits) = (Vec::new(), 0);
    let mut machs: Vec<u64> = Vec::new();
    for c in cases {
        let m = c.case.model.mach.to_bits();
        if !machs.contains(&m) {
            machs.push(m);
        }
    }
    let mut fits = Vec::new();
    for (i, m) in machs.iter().enumerate() {
        let case = cases
            .iter()
            .find(|c| c.case.model.mach.to_bits() == *m)
            .expect("a case of this Mach");
        if machs.len() > 1 {
            progress.stage(&format!(
                "fit {}/{}: M = {}",
                i + 1,
                machs.len(),
                f64::from_bits(*m)
            ));
        }
        let fit = match cache {
            Some(cache) => {
                let (fit, used) = cache.fit(&case.case, progress)?;
                hits += used.hit as usize;
                warnings.extend(used.warnings);
                fit
            }
            None => case.case.fit_aero(progress)?,
        };
        fits.push((*m, fit));
    }
    Ok((fits, warnings, hits))
}
