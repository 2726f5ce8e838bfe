//! A campaign: the cases of a sweep that write no file of their own (`[output] files` without
//! `summary`, `csv`, `mcap`, `rrd`, `svg`, e.g. `files = ["table"]`), advanced in groups that
//! share one state space, their summary rows formed while they run ([`crate::sim::batch`]).
//!
//! A group is the cases whose continuous model (A, B, C, D and the signal names) is the same
//! bit for bit and whose time grid (Δt and step count) is the same: then Φ and Γ are the same,
//! so they are formed once (one matrix exponential per group, not per case) and the cases'
//! states advance as the columns of one matrix. The key is the built matrices, not the
//! inputs they come from (Mach, airspeed, density, the structure, units, ...): whatever a sweep
//! parameter changes, cases are grouped exactly when their recursion is the same, and a
//! future parameter that enters the model cannot be missed. Building the state space is cheap
//! next to its exponential and time loop.
//!
//! Every number of a row equals [`super::sweep::run`]'s bit for bit: the model and its Φ, Γ
//! are the same bits, the kernel forms each product in nalgebra's order
//! ([`crate::sim::batch`]), the inputs come from the same function
//! ([`super::run::write_inputs_at`]), and the peaks and correlated loads keep the first
//! extreme with the same comparisons as [`CaseRow::of`] and [`super::correlated`]
//! (tests/suite/campaign.rs compares every field).
//!
//! Cases that cannot be batched run the plain way ([`super::sweep::simulate_case`]):
//! those with per-case files, `[feedback]` (the loop closes on each case's own outputs) or
//! continuous turbulence (each case's shaping filter and noise). A batched case forms no
//! element pressures (they feed the wing logs only, and none is written) and no flutter
//! solution (a case's summary.json holds it; the sweep rows do not).

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use rayon::prelude::*;

use super::correlated::{CorrelatedLoads, EXTREMES, steady_loads};
use super::fit_cache::FitCache;
use super::run::write_inputs_at;
use super::sweep::{
    CaseRow, Outcome, OutputPeak, Shard, Sweep, SweepCase, SweepRun, fit_of, gather, simulate_case,
    start, steady_loads_warning,
};
use super::{Case, PipelineError, RunResult, RunWarning};
use crate::aero::StationQuantity;
use crate::aero::station::station_output_name;
use crate::progress::Progress;
use crate::sim::batch::{BLOCK, Peaks, Rows, Stacked, run_block};
use crate::sim::gust::Gust;
use crate::sim::integrate::zero_order_hold;
use crate::sim::simulate::TimeGrid;
use crate::statespace::StateSpace;

/// Whether a case goes through the batched loop: it writes no file of its own and its inputs
/// do not depend on its own outputs or filter (see the module doc).
pub fn batchable(case: &Case) -> bool {
    let (Some(_), Some(setup)) = (&case.plant, &case.run) else {
        return false;
    };
    let f = setup.files;
    !(f.summary || f.csv || f.mcap || f.rrd || f.svg)
        && setup.feedback.is_none()
        && !matches!(
            setup.gust,
            Some(Gust::Dryden { .. } | Gust::VonKarman { .. })
        )
}

/// [`super::sweep::run`] with the batchable cases ([`batchable`]) advanced in groups; the
/// others go through `write_case` as there. The rows, warnings and errors are the same, in
/// the same order.
pub fn run<E: std::fmt::Display>(
    sweep: &Sweep,
    shard: Option<Shard>,
    cache: Option<&FitCache>,
    progress: &dyn Progress,
    stop: &AtomicBool,
    write_case: impl Fn(&SweepCase, &RunResult) -> Result<Vec<String>, E> + Sync,
) -> Result<SweepRun, PipelineError> {
    let (selected, fits, cache_warnings, cache_hits) = start(sweep, shard, cache, progress)?;
    let mut clock = Instant::now();
    let mut phases = Vec::new();
    let mut lap = |name: &'static str| {
        let now = Instant::now();
        phases.push((name, now - clock));
        clock = now;
    };
    let mut results: Vec<Option<Outcome>> = (0..selected.len()).map(|_| None).collect();
    // The batched cases' state spaces, in parallel: (position, model or why not).
    let built: Vec<(usize, Result<StateSpace, String>)> = selected
        .par_iter()
        .enumerate()
        .filter(|(_, c)| batchable(&c.case) && fit_of(&fits, &c.case).is_some())
        .map(|(i, c)| {
            let fit = fit_of(&fits, &c.case).expect("filtered");
            let model = c
                .case
                .state_space(fit)
                .map_err(|e| format!("case {}: {e}", c.name));
            (i, model)
        })
        .collect();
    let mut groups: Vec<Group> = Vec::new();
    let mut by_key: HashMap<Vec<u64>, Vec<usize>> = HashMap::new();
    for (i, model) in built {
        let model = match model {
            Ok(m) => m,
            Err(e) => {
                results[i] = Some(Err(e));
                continue;
            }
        };
        let case = &selected[i].case;
        let (plant, setup) = case.run_setup("run").expect("batchable");
        if model.inputs.len() != 3 + plant.actuators.len() {
            continue; // not the gust-and-commands input vector: the plain path
        }
        let grid = TimeGrid {
            time_step: setup.time_step,
            duration: setup.duration,
        };
        let key = group_key(&model, grid);
        let same = by_key.entry(key).or_default();
        match same
            .iter()
            .find(|&&g| same_signals(&groups[g].model, &model))
        {
            Some(&g) => groups[g].members.push(i),
            None => {
                same.push(groups.len());
                groups.push(Group {
                    model,
                    grid,
                    members: vec![i],
                });
            }
        }
    }
    lap("state spaces and groups");
    // Φ, Γ and the eigenvalues once per group.
    let prepared: Vec<Prepared> = groups
        .par_iter()
        .map(|g| Prepared {
            stacked: Stacked::new(
                &zero_order_hold(&g.model.a, &g.model.b, g.grid.time_step),
                &g.model.c,
                &g.model.d,
            ),
            max_real_eigenvalue: g.model.max_real_eigenvalue(),
        })
        .collect();
    lap("Φ, Γ and eigenvalues, once per group");
    let blocks: Vec<(usize, &[usize])> = groups
        .iter()
        .enumerate()
        .flat_map(|(g, group)| group.members.chunks(BLOCK).map(move |c| (g, c)))
        .collect();
    let batched: Vec<Vec<(usize, Outcome)>> = blocks
        .par_iter()
        .map(|&(g, members)| {
            let cases: Vec<&SweepCase> = members.iter().map(|&i| selected[i]).collect();
            let rows = run_cases(&groups[g], &prepared[g], &cases, &fits, stop);
            progress.advance(members.len() as u64);
            members.iter().copied().zip(rows).collect()
        })
        .collect();
    for (i, outcome) in batched.into_iter().flatten() {
        results[i] = Some(outcome);
    }
    lap("batched time loops and rows");
    // The rest the plain way.
    let rest: Vec<usize> = (0..selected.len())
        .filter(|&i| results[i].is_none())
        .collect();
    let plain: Vec<(usize, Outcome)> = rest
        .par_iter()
        .map(|&i| {
            let outcome = simulate_case(selected[i], &fits, progress, stop, &write_case);
            (i, outcome)
        })
        .collect();
    for (i, outcome) in plain {
        results[i] = Some(outcome);
    }
    lap("plain cases");
    progress.finish();
    let mut out = gather(
        selected.len(),
        fits.len(),
        cache_hits,
        cache_warnings,
        results
            .into_iter()
            .map(|r| r.expect("every case ran"))
            .collect(),
    );
    out.batched = groups.iter().map(|g| g.members.len()).sum();
    out.groups = groups.len();
    out.phases = phases;
    Ok(out)
}

/// Cases of one model and time grid.
struct Group {
    /// The first member's model (every member's is the same bits).
    model: StateSpace,
    grid: TimeGrid,
    /// Positions among the selected cases.
    members: Vec<usize>,
}

/// What a group's blocks share.
struct Prepared {
    stacked: Stacked,
    max_real_eigenvalue: f64,
}

/// The bits of A, B, C, D (with their shapes), Δt and the step count.
fn group_key(m: &StateSpace, grid: TimeGrid) -> Vec<u64> {
    let mut key = vec![
        grid.time_step.to_bits(),
        grid.steps() as u64,
        m.a.nrows() as u64,
        m.b.ncols() as u64,
        m.c.nrows() as u64,
    ];
    for x in [&m.a, &m.b, &m.c, &m.d] {
        key.extend(x.iter().map(|v| v.to_bits()));
    }
    key
}

/// The same state, input and output names and units.
fn same_signals(a: &StateSpace, b: &StateSpace) -> bool {
    let same = |x: &[crate::statespace::Signal], y: &[crate::statespace::Signal]| {
        x.len() == y.len()
            && x.iter()
                .zip(y)
                .all(|(s, t)| s.name == t.name && s.unit == t.unit)
    };
    same(&a.states, &b.states) && same(&a.inputs, &b.inputs) && same(&a.outputs, &b.outputs)
}

/// One station's correlated-loads point while the loop runs: the first step at the extreme.
#[derive(Clone, Copy)]
struct Extreme {
    /// Output rows of shear, bending, torsion; which of them this extreme is of; max or min.
    columns: [usize; 3],
    quantity: usize,
    max: bool,
    /// (step, shear, bending, torsion) at the best value so far.
    best: Option<(usize, f64, [f64; 3])>,
}

/// Runs `cases` (at most [`BLOCK`], members of `group`) as one block and forms their rows.
fn run_cases(
    group: &Group,
    prepared: &Prepared,
    cases: &[&SweepCase],
    fits: &[(u64, crate::rfa::Fit)],
    stop: &AtomicBool,
) -> Vec<Outcome> {
    if stop.load(Ordering::SeqCst) {
        return cases.iter().map(|_| Ok(None)).collect();
    }
    let model = &group.model;
    let (m, p) = (model.inputs.len(), model.outputs.len());
    let dt = group.grid.time_step;
    let steps = group.grid.steps();
    let setups: Vec<_> = cases
        .iter()
        .map(|c| c.case.run_setup("run").expect("batchable"))
        .collect();
    // Per case: the extremes in the order of `station_peaks` (station, quantity, max/min).
    let mut extremes: Vec<Vec<(String, Extreme)>> = cases
        .iter()
        .map(|c| {
            let mut out = Vec::new();
            for s in &c.case.model.load_stations {
                let Some(columns) = StationQuantity::ALL
                    .iter()
                    .map(|&q| model.output_index(&station_output_name(&s.name, q)))
                    .collect::<Option<Vec<usize>>>()
                else {
                    continue;
                };
                for q in 0..StationQuantity::ALL.len() {
                    for extreme in EXTREMES {
                        out.push((
                            s.name.clone(),
                            Extreme {
                                columns: [columns[0], columns[1], columns[2]],
                                quantity: q,
                                max: extreme == "max",
                                best: None,
                            },
                        ));
                    }
                }
            }
            out
        })
        .collect();
    let mut peaks = Peaks::new(p);
    let mut interrupted = false;
    let mut buffer = vec![0.0; m];
    let last = run_block(
        &prepared.stacked,
        steps,
        &mut |k, u: &mut Rows| {
            let t = k as f64 * dt;
            for (w, (plant, setup)) in setups.iter().enumerate() {
                write_inputs_at(plant, setup, t, &mut buffer);
                for (row, v) in u.iter_mut().zip(&buffer) {
                    row[w] = *v;
                }
            }
        },
        &mut peaks,
        &mut |k, y: &Rows| {
            // station_peaks: the first step of the largest (smallest) finite value.
            for (w, case) in extremes.iter_mut().enumerate() {
                for (_, e) in case.iter_mut() {
                    let v = y[e.columns[e.quantity]][w];
                    let better = e
                        .best
                        .is_none_or(|(_, b, _)| if e.max { v > b } else { v < b });
                    if v.is_finite() && better {
                        let loads = [y[e.columns[0]][w], y[e.columns[1]][w], y[e.columns[2]][w]];
                        e.best = Some((k, v, loads));
                    }
                }
            }
            if stop.load(Ordering::SeqCst) {
                interrupted = true;
                return false;
            }
            true
        },
    );
    let max_re = prepared.max_real_eigenvalue;
    cases
        .iter()
        .enumerate()
        .map(|(w, case)| {
            let (_, setup) = setups[w];
            let fit = fit_of(fits, &case.case).expect("batched cases have their fit");
            let mut warnings = case.case.open_loop_warnings(fit, setup, max_re);
            if interrupted {
                warnings.push(RunWarning::Interrupted {
                    at: last as f64 * dt,
                    duration: setup.duration,
                });
            }
            let steady = steady_loads(&case.case).map_err(|e| e.to_string());
            let mut warnings: Vec<String> = warnings.iter().map(ToString::to_string).collect();
            if let Err(e) = &steady {
                warnings.push(steady_loads_warning(e));
            }
            let peaks = model
                .outputs
                .iter()
                .enumerate()
                .map(|(i, s)| OutputPeak {
                    output: s.name.clone(),
                    unit: s.unit.clone(),
                    max_abs: peaks.max_abs[i][w],
                    time_of_max_abs: peaks.step[i][w] as f64 * dt,
                })
                .collect();
            let correlated_loads = extremes[w]
                .iter()
                .filter_map(|(station, e)| {
                    let (k, _, loads) = e.best?;
                    Some(CorrelatedLoads {
                        station: station.clone(),
                        quantity: StationQuantity::ALL[e.quantity].name().into(),
                        extreme: if e.max { "max" } else { "min" }.into(),
                        time: k as f64 * dt,
                        shear: loads[0],
                        bending: loads[1],
                        torsion: loads[2],
                    })
                })
                .collect();
            Ok(Some((
                CaseRow {
                    index: case.index,
                    name: case.name.clone(),
                    value: case.value,
                    folder: case.name.clone(),
                    values: case.values.clone(),
                    max_real_eigenvalue: max_re,
                    interrupted,
                    peaks,
                    correlated_loads,
                    steady_loads: steady.unwrap_or_default(),
                },
                warnings,
            )))
        })
        .collect()
}
