//! `doublet run`'s computation: GAF sweep -> Roger fit -> state space -> time simulation
//! ([`simulate`]), returning a [`RunResult`]; [`crate::output::run`] writes its files.
//!
//! Ctrl-C (the caller's `stop` flag) stops the time loop; the result then holds the time
//! simulated so far.

use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::DVector;

use crate::aero::gaf;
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

/// Runs the simulation of a scenario (the files are written by
/// [`crate::output::run::write_files`]). The loop stops when `stop` becomes true (Ctrl-C),
/// keeping the samples simulated so far.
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
    let flutter = scenario.flutter.as_ref().map(|settings| {
        let case = scenario.flutter_case().map_err(|e| e.to_string())?;
        crate::flutter::analyse_fitted(&case, settings, &fit)
            .map_err(|e| format!("{}: {e:#}", scenario.file.display()))
    });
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
