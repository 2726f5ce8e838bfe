//! `doublet run`: GAF sweep -> Roger fit -> state space -> time simulation -> logs.
//!
//! Writes to `logs/<scenario name>/` (or `--out`), each file atomically:
//! - `model.json`: the continuous model x' = A x + B u, y = C x + D u (`A`, `B`, `C`, `D` as
//!   nested lists, `states`, `inputs`, `outputs` as name lists, `units` name -> unit), plus the
//!   fit's lags, the flight condition and the time step;
//! - `timeseries.csv`: `time` (s), then one column per input and per output, named as in
//!   model.json. The inputs are the values actually fed, held constant over each step
//!   (zero-order hold) from the sample at the step's start, so integrating model.json on them
//!   reproduces the outputs;
//! - `response_<output>.svg`: every output against time;
//! - `states.csv`: `time`, then the state vector x(t) (names as model.json's `states`), the
//!   state the outputs of the same row are C x + D u of;
//! - `summary.json`: peaks (max, min, largest magnitude and their times) of every output,
//!   the settings, the fit error and the stability margin.
//! - `run.mcap`: the same inputs, outputs and lag states, events, metadata and the deformed
//!   wing for Foxglove / Lichtblick ([`crate::log::mcap`]);
//! - `run.rrd`: the same for the Rerun viewer (cargo feature `rerun`, `crate::log::rerun`).
//!
//! Ctrl-C stops the time loop; the files then hold the time simulated so far.

use std::fmt::Write as _;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::DVector;
use serde_json::{Map, Value, json};

use crate::aero::gaf;
use crate::files::write_atomic;
use crate::output::fit::file_part;
use crate::plot::{Figure, Series};
use crate::rfa::{self, Samples};
use crate::scenario::{Plant, RunSetup, Scenario};
use crate::sim::gust::Gust;
use crate::sim::integrate::zero_order_hold;
use crate::sim::turbulence::{dryden_filter, von_karman_filter, white_noise};
use crate::statespace::feedback::Feedback;
use crate::statespace::gust_filter::with_turbulence;
use crate::statespace::{self, StateSpace};

/// ISA speed of sound (m/s): T = 288.15 - 0.0065 h up to 11 km, 216.65 K above (ICAO Doc
/// 7488), a = sqrt(γ R T) with γ = 1.4, R = 287.053 J/(kg K).
pub fn isa_speed_of_sound(altitude: f64) -> f64 {
    let t = (288.15 - 0.0065 * altitude.min(11_000.0)).max(1.0);
    (1.4 * 287.053 * t).sqrt()
}

/// The input vector u(t) of the state space: gust w, w', w'' (m/s, m/s², m/s³ in SI) then one
/// command (rad) per actuator. The gust reaches x = 0 at `gust_start_time`, its penetration
/// is s = U (t - t0), so w' = U dw/ds and w'' = U² d²w/ds² (exact derivatives of the shape).
///
/// Under continuous turbulence the model's first input is the white noise instead
/// ([`crate::statespace::gust_filter`]): see [`turbulence_inputs_at`].
pub fn inputs_at(plant: &Plant, setup: &RunSetup, t: f64) -> DVector<f64> {
    let u = setup.flight.airspeed;
    let s = u * (t - setup.gust_start_time);
    let (w, dw, ddw) = match &setup.gust {
        Some(Gust::OneMinusCosine(g)) => g.velocity(s),
        Some(Gust::SharpEdged(g)) => g.velocity(s),
        _ => (0.0, 0.0, 0.0),
    };
    let mut v = vec![w, u * dw, u * u * ddw];
    v.extend(commands_at(plant, setup, t));
    DVector::from_vec(v)
}

/// The input vector under continuous turbulence: the noise sample, then the commands.
pub fn turbulence_inputs_at(plant: &Plant, setup: &RunSetup, t: f64, noise: f64) -> DVector<f64> {
    let mut v = vec![noise];
    v.extend(commands_at(plant, setup, t));
    DVector::from_vec(v)
}

/// The open-loop command (rad) of every actuator at t: the sum of its `[[command]]` signals.
fn commands_at(plant: &Plant, setup: &RunSetup, t: f64) -> Vec<f64> {
    let mut v = Vec::new();
    for a in 0..plant.actuators.len() {
        v.push(
            setup
                .commands
                .iter()
                .filter(|(i, _)| *i == a)
                .fold(0.0, |sum, (_, c)| sum + c.value(t)),
        );
    }
    v
}

/// How the warning of a model unstable at the flight condition begins (the logs turn it into
/// a flutter-warning event).
pub const UNSTABLE_WARNING: &str = "the aeroelastic model is unstable at this flight condition";

/// Everything a run produced.
pub struct RunResult {
    pub model: StateSpace,
    pub fit: rfa::Fit,
    pub times: Vec<f64>,
    /// Per time: the inputs fed, then the outputs.
    pub inputs: Vec<DVector<f64>>,
    pub outputs: Vec<DVector<f64>>,
    /// Per time: the state vector x(t_k) (the outputs are C x + D u of these).
    pub states: Vec<DVector<f64>>,
    pub interrupted: bool,
    pub max_real_eigenvalue: f64,
    /// With `[feedback]`: of the continuous closed loop.
    pub closed_loop_max_real_eigenvalue: Option<f64>,
    pub warnings: Vec<String>,
    /// With `[flutter]`: its solution on the run's own fit, or why there is none.
    pub flutter: Option<Result<crate::flutter::FlutterResult, String>>,
}

impl RunResult {
    /// The value of output `i` of largest magnitude and its time (0 and t = 0 when none).
    pub fn largest(&self, i: usize) -> (f64, f64) {
        self.times
            .iter()
            .zip(&self.outputs)
            .map(|(t, y)| (y[i], *t))
            .fold(
                (0.0f64, 0.0),
                |a, b| if b.0.abs() > a.0.abs() { b } else { a },
            )
    }
}

/// Builds the model of a scenario with a `[structure]` table (sweep, fit, state space).
pub fn build_model(scenario: &Scenario, progress: bool) -> anyhow::Result<(StateSpace, rfa::Fit)> {
    scenario.run_setup("run")?;
    let fit = fit_aero(scenario, progress)?;
    let model = model_from_fit(scenario, &fit)?;
    Ok((model, fit))
}

/// The GAF sweep over the `[rfa]` k list and Roger's fit: what depends on the aerodynamic
/// model (mesh, modes, Mach) only, not on the flight condition, gust or commands.
pub fn fit_aero(scenario: &Scenario, progress: bool) -> anyhow::Result<rfa::Fit> {
    let ks = scenario.rfa.k_samples();
    let table = gaf::sweep(&scenario.model, &ks, progress);
    let samples = Samples::from_gaf(&table);
    let context = || format!("{}", scenario.file.display());
    let mut fit = rfa::fit(&samples, &scenario.rfa).with_context(context)?;
    // The mesh's warnings travel with the fit to every command built on it.
    fit.warnings.splice(0..0, table.warnings.iter().cloned());
    // The wing of the logs needs every element's pressure in time: fit it with the same lags.
    if scenario.run.as_ref().is_some_and(|s| s.log.wing) {
        let mut by_k: Vec<_> = table.samples.iter().collect();
        by_k.sort_by(|a, b| a.k.total_cmp(&b.k));
        let pressure: Vec<_> = by_k.iter().map(|s| s.pressure.clone()).collect();
        fit.pressure = Some(rfa::pressure::fit_pressures(&fit, &pressure).with_context(context)?);
    }
    Ok(fit)
}

/// The state space of a scenario with a `[structure]` table from an existing fit (the one
/// [`fit_aero`] gives for the same aerodynamic model).
pub fn model_from_fit(scenario: &Scenario, fit: &rfa::Fit) -> anyhow::Result<StateSpace> {
    let (plant, setup) = scenario.run_setup("run")?;
    let model = statespace::assemble(
        &plant.structure,
        &plant.actuators,
        fit,
        scenario.semichord,
        &plant.scales,
        &setup.flight,
        scenario.units,
    )
    .map_err(|e| anyhow::anyhow!("{}: {e}", scenario.file.display()))?;
    let u = setup.flight.airspeed;
    let filter = match setup.gust {
        Some(Gust::Dryden {
            intensity, scale, ..
        }) => Some(dryden_filter(intensity, scale, u)),
        Some(Gust::VonKarman {
            intensity, scale, ..
        }) => Some(von_karman_filter(intensity, scale, u)),
        _ => None,
    };
    let model = match filter {
        Some(f) => with_turbulence(&model, &f)
            .map_err(|e| anyhow::anyhow!("{}: {e}", scenario.file.display()))?,
        None => model,
    };
    Ok(model)
}

/// Runs the simulation of a scenario (the files are written by [`write_files`]). The loop
/// stops when `stop` becomes true (Ctrl-C), keeping the samples simulated so far.
pub fn simulate(
    scenario: &Scenario,
    progress: bool,
    stop: &AtomicBool,
) -> anyhow::Result<RunResult> {
    simulate_with_fit(scenario, None, progress, stop)
}

/// [`simulate`] reusing `fit` (from [`fit_aero`] on the same aerodynamic model) when given,
/// so that cases differing only in flight condition, gust or commands share one GAF sweep.
pub fn simulate_with_fit(
    scenario: &Scenario,
    fit: Option<&rfa::Fit>,
    progress: bool,
    stop: &AtomicBool,
) -> anyhow::Result<RunResult> {
    let (model, fit) = match fit {
        Some(f) => (model_from_fit(scenario, f)?, f.clone()),
        None => build_model(scenario, progress)?,
    };
    let (plant, setup) = scenario.run_setup("run")?;
    let mut warnings = fit.warnings.clone();
    // The aerodynamics use flow.mach; the airspeed and altitude imply their own Mach number.
    // ISA is in SI: the airspeed and altitude are taken to metres.
    let metre = scenario.units.metre();
    let implied = setup.flight.airspeed * metre / isa_speed_of_sound(setup.flight.altitude * metre);
    if (implied - scenario.model.mach).abs() > 0.05 {
        warnings.push(format!(
            "flow.mach = {} but flight.airspeed {} {} at {} {} (ISA) is M = {implied:.3}; the \
             aerodynamics use flow.mach",
            scenario.model.mach,
            setup.flight.airspeed,
            scenario.units.speed(),
            setup.flight.altitude,
            scenario.units.length()
        ));
    }
    let max_re = model.max_real_eigenvalue();
    if max_re > 0.0 {
        warnings.push(format!(
            "{UNSTABLE_WARNING} (largest eigenvalue real part {max_re:.4} 1/s): flutter or \
             divergence; the response grows"
        ));
    }
    let feedback = match &setup.feedback {
        Some(g) => Some(Feedback::resolve(g, &model).map_err(|e| {
            anyhow::anyhow!("{}: `feedback.gain_file`: {e}", scenario.file.display())
        })?),
        None => None,
    };
    let closed_loop_max_re = feedback
        .as_ref()
        .map(|f| statespace::max_real_part(&f.closed_loop_a(&model)));
    if let Some(re) = closed_loop_max_re.filter(|re| *re > 0.0) {
        warnings.push(format!(
            "the closed loop is unstable (largest eigenvalue real part {re:.4} 1/s)"
        ));
    }
    let dt = setup.time_step;
    let discrete = zero_order_hold(&model.a, &model.b, dt);
    let steps = (setup.duration / dt).round() as usize;
    // Continuous turbulence: seeded white noise of variance 1/dt held over each step.
    let noise = match setup.gust {
        Some(Gust::Dryden { seed, .. } | Gust::VonKarman { seed, .. }) => {
            Some(white_noise(seed, steps + 1, dt))
        }
        _ => None,
    };
    let bar = if progress {
        ProgressBar::new(steps as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} steps, {elapsed}, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(format!("simulating {} s", setup.duration));
    let mut x = DVector::<f64>::zeros(model.states.len());
    let (mut times, mut inputs, mut outputs) = (Vec::new(), Vec::new(), Vec::new());
    let mut states = Vec::new();
    let mut interrupted = false;
    for k in 0..=steps {
        let t = k as f64 * dt;
        let mut u = match &noise {
            Some(n) => turbulence_inputs_at(plant, setup, t, n[k]),
            None => inputs_at(plant, setup, t),
        };
        if let Some(f) = &feedback {
            f.apply(&x, &mut u);
        }
        let y = &model.c * &x + &model.d * &u;
        times.push(t);
        outputs.push(y);
        states.push(x.clone());
        if stop.load(Ordering::SeqCst) {
            interrupted = true;
            inputs.push(u);
            break;
        }
        if k < steps {
            x = discrete.step(&x, &u);
        }
        inputs.push(u);
        if k % 64 == 0 {
            bar.set_position(k as u64);
        }
    }
    bar.finish_and_clear();
    if interrupted {
        warnings.push(format!(
            "interrupted (Ctrl-C) at t = {} s of {} s",
            times.last().copied().unwrap_or(0.0),
            setup.duration
        ));
    }
    // The flutter of [flutter] from this run's GAF samples and fit: no second DPM sweep.
    let flutter = scenario
        .flutter
        .as_ref()
        .map(|_| crate::flutter::analyse_fitted(scenario, &fit).map_err(|e| format!("{e:#}")));
    Ok(RunResult {
        flutter,
        model,
        fit,
        times,
        inputs,
        outputs,
        states,
        interrupted,
        max_real_eigenvalue: max_re,
        closed_loop_max_real_eigenvalue: closed_loop_max_re,
        warnings,
    })
}

fn matrix_json(m: &nalgebra::DMatrix<f64>) -> Value {
    json!(
        (0..m.nrows())
            .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<f64>>())
            .collect::<Vec<_>>()
    )
}

/// model.json (see the module documentation).
pub fn model_json(scenario: &Scenario, result: &RunResult) -> Value {
    model_value(scenario, &result.model, &result.fit)
}

/// The model.json object of a state space `m` built from `fit` for `scenario`, without a time
/// simulation (`doublet export` writes it as is, or for a reduced `m`).
pub fn model_value(scenario: &Scenario, m: &StateSpace, fit: &rfa::Fit) -> Value {
    let names = |s: &[statespace::Signal]| s.iter().map(|s| s.name.clone()).collect::<Vec<_>>();
    let mut units = Map::new();
    for s in m.states.iter().chain(&m.inputs).chain(&m.outputs) {
        units.insert(s.name.clone(), json!(s.unit));
    }
    let setup = scenario.run.as_ref();
    json!({
        "A": matrix_json(&m.a),
        "B": matrix_json(&m.b),
        "C": matrix_json(&m.c),
        "D": matrix_json(&m.d),
        "states": names(&m.states),
        "inputs": names(&m.inputs),
        "outputs": names(&m.outputs),
        "units": units,
        "equations": "x' = A x + B u, y = C x + D u (in `unit_system`); timeseries.csv holds u constant over each step",
        "unit_system": scenario.units.name(),
        "time_step": setup.map(|s| s.time_step),
        "semichord": scenario.semichord,
        "mach": scenario.model.mach,
        "flight": setup.map(|s| json!({
            "airspeed": s.flight.airspeed,
            "density": s.flight.density,
            "altitude": s.flight.altitude,
            "dynamic_pressure": s.flight.dynamic_pressure(),
        })),
        "lags": fit.lags,
        "gust_lags": fit.gust_lags,
        "feedback": setup.and_then(|s| s.feedback.as_ref()).map(|g| json!({
            "inputs": g.inputs, "outputs": g.outputs, "states": g.states, "K": g.k,
            "note": "open-loop A, B, C, D; the logged command inputs include K y"})),
    })
}

/// Peak values and times of one signal.
fn peaks(times: &[f64], values: impl Iterator<Item = f64>) -> Value {
    let (mut max, mut min, mut abs) = ((f64::NEG_INFINITY, 0.0), (f64::INFINITY, 0.0), (0.0, 0.0));
    for (t, v) in times.iter().zip(values) {
        if v > max.0 {
            max = (v, *t);
        }
        if v < min.0 {
            min = (v, *t);
        }
        if v.abs() > abs.0 {
            abs = (v.abs(), *t);
        }
    }
    json!({"max": max.0, "time_of_max": max.1, "min": min.0, "time_of_min": min.1,
           "max_abs": abs.0, "time_of_max_abs": abs.1})
}

/// summary.json (see the module documentation).
pub fn summary_json(scenario: &Scenario, result: &RunResult) -> Value {
    let m = &result.model;
    let mut out_peaks = Map::new();
    for (i, s) in m.outputs.iter().enumerate() {
        let mut p = peaks(&result.times, result.outputs.iter().map(|y| y[i]));
        p["unit"] = json!(s.unit);
        out_peaks.insert(s.name.clone(), p);
    }
    let mut in_peaks = Map::new();
    for (i, s) in m.inputs.iter().enumerate() {
        let mut p = peaks(&result.times, result.inputs.iter().map(|u| u[i]));
        p["unit"] = json!(s.unit);
        in_peaks.insert(s.name.clone(), p);
    }
    let setup = scenario.run.as_ref();
    json!({
        "scenario": scenario.name,
        "file": scenario.file.display().to_string(),
        "unit_system": scenario.units.name(),
        "structure": scenario.plant.as_ref().map(|p| p.structure.kind.clone()),
        "flight": setup.map(|s| json!({
            "airspeed": s.flight.airspeed, "density": s.flight.density,
            "altitude": s.flight.altitude, "dynamic_pressure": s.flight.dynamic_pressure(),
            "mach": scenario.model.mach,
        })),
        "simulation": setup.map(|s| json!({
            "duration": s.duration, "time_step": s.time_step,
            "gust_start_time": s.gust_start_time,
            "samples": result.times.len(),
            "simulated_time": result.times.last().copied().unwrap_or(0.0),
            "interrupted": result.interrupted,
            "integration": "exact zero-order hold: exp([[A, B], [0, 0]] dt)",
        })),
        "gust": setup.and_then(|s| s.gust.as_ref()).map(|g| match g {
            Gust::OneMinusCosine(d) => json!({"kind": "one_minus_cosine",
                "gradient": d.gradient, "amplitude": d.amplitude}),
            Gust::SharpEdged(e) => json!({"kind": "sharp_edged",
                "amplitude": e.amplitude, "ramp": e.ramp}),
            Gust::Dryden { intensity, scale, seed } => json!({"kind": "dryden",
                "intensity": intensity, "scale": scale, "seed": seed}),
            Gust::VonKarman { intensity, scale, seed } => json!({"kind": "von_karman",
                "intensity": intensity, "scale": scale, "seed": seed}),
        }),
        "commands": setup.zip(scenario.plant.as_ref()).map(|(s, p)| s.commands.iter()
            .map(|(a, c)| json!({"surface": p.actuators[*a].surface, "command": format!("{c:?}")}))
            .collect::<Vec<_>>()),
        "model": {"states": m.states.len(), "inputs": m.inputs.len(), "outputs": m.outputs.len(),
                  "max_real_eigenvalue": result.max_real_eigenvalue,
                  "stable": result.max_real_eigenvalue < 0.0,
                  "closed_loop_max_real_eigenvalue": result.closed_loop_max_real_eigenvalue},
        "feedback": setup.and_then(|s| s.feedback.as_ref()).map(|g| json!({
            "inputs": g.inputs, "outputs": g.outputs, "states": g.states, "K": g.k})),
        "fit": {"k": result.fit.samples.k, "lags": result.fit.lags, "gust_lags": result.fit.gust_lags,
                "max_rel_error": result.fit.overall.max_rel, "rms_rel_error": result.fit.overall.rms_rel},
        "peaks": out_peaks,
        "input_peaks": in_peaks,
        "warnings": result.warnings,
        // `[flutter]`: the `doublet flutter` result without the per-mode curves.
        "flutter": result.flutter.as_ref().map(|f| crate::output::flutter::summary_value(scenario, f)),
    })
}

/// timeseries.csv (see the module documentation); values in Rust's shortest round-trip
/// scientific form (`{:e}`), so they read back bit-exact.
pub fn timeseries_csv(result: &RunResult) -> String {
    let m = &result.model;
    let mut s = String::from("time");
    for sig in m.inputs.iter().chain(&m.outputs) {
        s.push(',');
        s.push_str(&sig.name);
    }
    s.push('\n');
    for ((t, u), y) in result.times.iter().zip(&result.inputs).zip(&result.outputs) {
        let _ = write!(s, "{t}");
        for v in u.iter().chain(y.iter()) {
            let _ = write!(s, ",{v:e}");
        }
        s.push('\n');
    }
    s
}

/// states.csv: `time` (s), then every state of model.json in its order, in the same number
/// format as timeseries.csv.
pub fn states_csv(result: &RunResult) -> String {
    let mut s = String::from("time");
    for sig in &result.model.states {
        s.push(',');
        s.push_str(&sig.name);
    }
    s.push('\n');
    for (t, x) in result.times.iter().zip(&result.states) {
        let _ = write!(s, "{t}");
        for v in x.iter() {
            let _ = write!(s, ",{v:e}");
        }
        s.push('\n');
    }
    s
}

/// Largest number of points drawn per curve (the plots thin a long log; the CSV keeps all).
pub const PLOT_POINTS: usize = 4000;

/// `response_<output>.svg`: every output against time.
fn write_plots(dir: &Path, scenario: &Scenario, result: &RunResult) -> anyhow::Result<()> {
    let stride = result.times.len().div_ceil(PLOT_POINTS).max(1);
    for (i, s) in result.model.outputs.iter().enumerate() {
        let points: Vec<(f64, f64)> = result
            .times
            .iter()
            .zip(&result.outputs)
            .step_by(stride)
            .map(|(t, y)| (*t, y[i]))
            .collect();
        let y_label = format!("{} ({})", s.name, s.unit);
        let figure = Figure {
            title: format!("{}: {}", scenario.name, s.name),
            x_label: "time (s)",
            y_label: &y_label,
            series: vec![Series {
                label: s.name.clone(),
                points,
                dashed: false,
                colour: 0,
                markers: false,
            }],
        };
        let file = dir.join(format!("response_{}.svg", file_part(&s.name)));
        write_atomic(&file, figure.render()?.as_bytes())?;
    }
    Ok(())
}

/// Writes model.json, timeseries.csv, states.csv, summary.json, run.mcap, run.rrd (cargo
/// feature `rerun`, [`crate::log::rerun`]) ([`crate::log::mcap`]) and the
/// response plots to `dir`.
pub fn write_files(
    dir: &Path,
    scenario: &Scenario,
    result: &RunResult,
) -> anyhow::Result<Vec<String>> {
    write_files_to(dir, scenario, result, false)
}

/// [`write_files`]; with `spawn` the Rerun recording streams to a viewer (a running one, or
/// `rerun` started from PATH) instead of `run.rrd`, which is written when none can be had.
/// Returns the warnings of what was not written as asked (the viewer, the plots).
pub fn write_files_to(
    dir: &Path,
    scenario: &Scenario,
    result: &RunResult,
    spawn: bool,
) -> anyhow::Result<Vec<String>> {
    let mut warnings = Vec::new();
    let model = serde_json::to_string_pretty(&model_json(scenario, result))?;
    write_atomic(&dir.join("model.json"), model.as_bytes())?;
    write_atomic(
        &dir.join("timeseries.csv"),
        timeseries_csv(result).as_bytes(),
    )?;
    write_atomic(&dir.join("states.csv"), states_csv(result).as_bytes())?;
    write_atomic(
        &dir.join("summary.json"),
        serde_json::to_string_pretty(&summary_json(scenario, result))?.as_bytes(),
    )?;
    let wing = crate::log::wing::frames(scenario, result)?;
    crate::log::mcap::write_mcap(
        &dir.join("run.mcap"),
        scenario,
        result,
        wing.as_ref(),
        &model,
    )?;
    #[cfg(feature = "rerun")]
    {
        use crate::log::rerun::{RerunTarget, record};
        let file = RerunTarget::File(dir.join("run.rrd"));
        let streamed = spawn
            && match record(&RerunTarget::Spawn, scenario, result, wing.as_ref()) {
                Ok(()) => true,
                Err(e) => {
                    warnings.push(format!(
                        "{e:#}; writing {} instead",
                        dir.join("run.rrd").display()
                    ));
                    false
                }
            };
        if !streamed {
            record(&file, scenario, result, wing.as_ref())?;
        }
    }
    #[cfg(not(feature = "rerun"))]
    if spawn {
        anyhow::bail!("--spawn: this doublet was built without the `rerun` cargo feature");
    }
    // The plots are a convenience: a failure (e.g. a diverged, non-finite response) is
    // reported but does not fail the run, whose data files are written.
    if let Err(e) = write_plots(dir, scenario, result) {
        warnings.push(format!("plots not written: {e:#}"));
    }
    Ok(warnings)
}
