//! Stage 4, the time simulation of a case: the inputs of its gust and commands, the feedback,
//! the time loop ([`crate::sim::simulate`]) and what the run tells about itself
//! ([`RunWarning`]), gathered in a [`RunResult`].

use std::fmt;
use std::sync::atomic::AtomicBool;

use nalgebra::{DMatrix, DVector};

use super::{Case, PipelineError, RunSetup};
use crate::flutter::FlutterResult;
use crate::progress::Progress;
use crate::rfa;
use crate::sim::gust::Gust;
use crate::sim::simulate::{TimeGrid, simulate};
use crate::sim::turbulence::white_noise;
use crate::statespace::feedback::Feedback;
use crate::statespace::{self, Plant, StateSpace};

/// ISA speed of sound (m/s) at `altitude` (m), [`crate::atmosphere`].
pub fn isa_speed_of_sound(altitude: f64) -> f64 {
    crate::atmosphere::Atmosphere::at(altitude).speed_of_sound
}

/// The input vector u(t) of the state space: gust w, w', w'' (m/s, m/s², m/s³ in SI) then one
/// command (rad) per actuator. The gust reaches its phase reference x0 (`[gust] x0`, the gust
/// column's x_gust) at `gust_start_time`, its penetration is s = U (t - t0), so w' = U dw/ds
/// and w'' = U² d²w/ds² (exact derivatives of the shape); a tabulated history is in time.
///
/// Under continuous turbulence the model's first input is the white noise instead
/// ([`crate::sim::gust_filter`]): see [`turbulence_inputs_at`].
pub fn inputs_at(plant: &Plant, setup: &RunSetup, t: f64) -> DVector<f64> {
    let mut v = vec![0.0; 3 + plant.actuators.len()];
    write_inputs_at(plant, setup, t, &mut v);
    DVector::from_vec(v)
}

/// [`inputs_at`] into `out` (3 + one per actuator), without allocating: the batched time loop
/// of a campaign ([`super::campaign`]) fills its input columns with it.
pub fn write_inputs_at(plant: &Plant, setup: &RunSetup, t: f64, out: &mut [f64]) {
    let u = setup.flight.airspeed;
    let tau = t - setup.gust_start_time;
    // Shapes in penetration s = U τ: d/dt = U d/ds.
    let in_time = |(w, dw, ddw): (f64, f64, f64)| (w, u * dw, u * u * ddw);
    let (w, dw, ddw) = match &setup.gust {
        Some(Gust::OneMinusCosine(g)) => in_time(g.velocity(u * tau)),
        Some(Gust::SharpEdged(g)) => in_time(g.velocity(u * tau)),
        Some(Gust::Tabulated(g)) => g.velocity(tau),
        _ => (0.0, 0.0, 0.0),
    };
    out[..3].copy_from_slice(&[w, dw, ddw]);
    write_commands_at(plant, setup, t, &mut out[3..]);
}

/// The input vector under continuous turbulence: the noise sample, then the commands.
pub fn turbulence_inputs_at(plant: &Plant, setup: &RunSetup, t: f64, noise: f64) -> DVector<f64> {
    let mut v = vec![0.0; 1 + plant.actuators.len()];
    v[0] = noise;
    write_commands_at(plant, setup, t, &mut v[1..]);
    DVector::from_vec(v)
}

/// The open-loop command (rad) of every actuator at t: the sum of its `[[command]]` signals.
fn write_commands_at(plant: &Plant, setup: &RunSetup, t: f64, out: &mut [f64]) {
    for (a, slot) in out.iter_mut().enumerate().take(plant.actuators.len()) {
        *slot = setup
            .commands
            .iter()
            .filter(|(i, _)| *i == a)
            .fold(0.0, |sum, (_, c)| sum + c.value(t));
    }
}

/// What a run tells about itself; the binary prints these, the logs carry them.
#[derive(Debug, Clone, PartialEq)]
pub enum RunWarning {
    /// From the mesh and the fit (resolution, fit error), as they word it.
    Aerodynamics(String),
    /// The flight condition implies a Mach number other than the aerodynamics'.
    MachMismatch {
        mach: f64,
        airspeed: f64,
        speed_unit: String,
        altitude: f64,
        length_unit: String,
        implied: f64,
    },
    /// The open-loop model has an eigenvalue with a positive real part (1/s).
    Unstable { max_real: f64 },
    /// The closed loop of `[feedback]` does (1/s).
    ClosedLoopUnstable { max_real: f64 },
    /// Ctrl-C stopped the time loop at `at` (s) of `duration`.
    Interrupted { at: f64, duration: f64 },
}

impl fmt::Display for RunWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunWarning::Aerodynamics(w) => f.write_str(w),
            RunWarning::MachMismatch {
                mach,
                airspeed,
                speed_unit,
                altitude,
                length_unit,
                implied,
            } => write!(
                f,
                "flow.mach = {mach} but flight.airspeed {airspeed} {speed_unit} at {altitude} \
                 {length_unit} (ISA) is M = {implied:.3}; the aerodynamics use flow.mach"
            ),
            RunWarning::Unstable { max_real } => write!(
                f,
                "the aeroelastic model is unstable at this flight condition (largest \
                 eigenvalue real part {max_real:.4} 1/s): flutter or divergence; the response \
                 grows"
            ),
            RunWarning::ClosedLoopUnstable { max_real } => write!(
                f,
                "the closed loop is unstable (largest eigenvalue real part {max_real:.4} 1/s)"
            ),
            RunWarning::Interrupted { at, duration } => {
                write!(f, "interrupted (Ctrl-C) at t = {at} s of {duration} s")
            }
        }
    }
}

/// (C_p, D_p): the element pressures as rows of a run's state space.
pub type PressureRows = (DMatrix<f64>, DMatrix<f64>);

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
    /// With feedback: of the continuous closed loop.
    pub closed_loop_max_real_eigenvalue: Option<f64>,
    pub warnings: Vec<RunWarning>,
    /// With flutter settings: their solution on the run's own fit, or why there is none.
    pub flutter: Option<Result<FlutterResult, String>>,
    /// With the wing logged: Δp = C_p x + D_p u, each element's pressure coefficient as rows
    /// of the same state space (element order of the mesh).
    pub pressure_rows: Option<PressureRows>,
    /// With `[trim]` and load stations: the stations' 1 g trimmed loads under the increments
    /// ([`super::correlated::steady_loads`]), or why the trim does not solve; empty without.
    pub steady_loads: Result<Vec<super::correlated::SteadyLoads>, String>,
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

impl Case {
    /// Stage 4: the time simulation, on `fit` when given (from [`Case::fit_aero`] of the same
    /// aerodynamic model: cases differing only in flight condition, gust or commands share
    /// one GAF table), else on its own. The loop stops when `stop` becomes true, keeping the
    /// samples simulated so far.
    pub fn simulate(
        &self,
        fit: Option<&rfa::Fit>,
        progress: &dyn Progress,
        stop: &AtomicBool,
    ) -> Result<RunResult, PipelineError> {
        let (model, fit) = match fit {
            Some(f) => (self.state_space(f)?, f.clone()),
            None => self.build_model(progress)?,
        };
        let (plant, setup) = self.run_setup("run")?;
        let max_re = model.max_real_eigenvalue();
        let mut warnings = self.open_loop_warnings(&fit, setup, max_re);
        let feedback = match &setup.feedback {
            Some(g) => {
                Some(
                    Feedback::resolve(g, &model).map_err(|error| PipelineError::Feedback {
                        file: self.file.clone(),
                        error,
                    })?,
                )
            }
            None => None,
        };
        let closed_loop_max_re = feedback
            .as_ref()
            .map(|f| statespace::max_real_part(&f.closed_loop_a(&model)));
        if let Some(re) = closed_loop_max_re.filter(|re| *re > 0.0) {
            warnings.push(RunWarning::ClosedLoopUnstable { max_real: re });
        }
        let grid = TimeGrid {
            time_step: setup.time_step,
            duration: setup.duration,
        };
        // Continuous turbulence: seeded white noise of variance 1/dt held over each step.
        let noise = match setup.gust {
            Some(Gust::Dryden { seed, .. } | Gust::VonKarman { seed, .. }) => {
                Some(white_noise(seed, grid.steps() + 1, grid.time_step))
            }
            _ => None,
        };
        let input = |k: usize, t: f64| match &noise {
            Some(n) => turbulence_inputs_at(plant, setup, t, n[k]),
            None => inputs_at(plant, setup, t),
        };
        let run = simulate(&model, input, feedback.as_ref(), grid, progress, stop);
        if run.interrupted {
            warnings.push(RunWarning::Interrupted {
                at: run.times.last().copied().unwrap_or(0.0),
                duration: setup.duration,
            });
        }
        // The flutter of the case from this run's GAF samples and fit: no second DPM sweep.
        let flutter = self.flutter.as_ref().map(|settings| {
            let case = self.flutter_case().map_err(|e| e.to_string())?;
            crate::flutter::analyse_fitted(&case, settings, &fit)
                .map_err(|e| format!("{}: {e}", self.file.display()))
        });
        let pressure_rows = self.pressure_rows(&fit)?;
        let steady_loads = super::correlated::steady_loads(self).map_err(|e| e.to_string());
        Ok(RunResult {
            steady_loads,
            flutter,
            model,
            fit,
            times: run.times,
            inputs: run.inputs,
            outputs: run.outputs,
            states: run.states,
            interrupted: run.interrupted,
            max_real_eigenvalue: max_re,
            closed_loop_max_real_eigenvalue: closed_loop_max_re,
            warnings,
            pressure_rows,
        })
    }

    /// The aerodynamics use the Mach number of the flow; the airspeed and altitude imply
    /// their own (ISA, in SI: the airspeed and altitude are taken to metres).
    /// A run's warnings before its time loop: the fit's, a flight point whose Mach differs
    /// from the aerodynamics' ([`Self::mach_mismatch`]), and an unstable open loop
    /// (`max_real_eigenvalue` > 0), in that order.
    pub(crate) fn open_loop_warnings(
        &self,
        fit: &rfa::Fit,
        setup: &RunSetup,
        max_real_eigenvalue: f64,
    ) -> Vec<RunWarning> {
        let mut warnings: Vec<RunWarning> = fit
            .warnings
            .iter()
            .cloned()
            .map(RunWarning::Aerodynamics)
            .collect();
        warnings.extend(self.mach_mismatch(setup));
        if max_real_eigenvalue > 0.0 {
            warnings.push(RunWarning::Unstable {
                max_real: max_real_eigenvalue,
            });
        }
        warnings
    }

    pub(crate) fn mach_mismatch(&self, setup: &RunSetup) -> Option<RunWarning> {
        let metre = self.units.metre();
        let implied =
            setup.flight.airspeed * metre / isa_speed_of_sound(setup.flight.altitude * metre);
        ((implied - self.model.mach).abs() > 0.05).then(|| RunWarning::MachMismatch {
            mach: self.model.mach,
            airspeed: setup.flight.airspeed,
            speed_unit: self.units.speed(),
            altitude: setup.flight.altitude,
            length_unit: self.units.length().to_string(),
            implied,
        })
    }

    /// With the wing logged, the element pressures as rows of the state space of the fit's
    /// pressure entries (the same lags and states).
    fn pressure_rows(&self, fit: &rfa::Fit) -> Result<Option<PressureRows>, PipelineError> {
        if !self.run.as_ref().is_some_and(|s| s.log.wing) {
            return Ok(None);
        }
        let Some(pressure_fit) = fit.with_pressure_rows() else {
            return Ok(None);
        };
        let with_pressure = self.state_space(&pressure_fit)?;
        let n = self.model.mesh.elements.len();
        let mut rows = Vec::with_capacity(n);
        for e in 0..n {
            let name = rfa::pressure::pressure_output(e);
            rows.push(
                with_pressure
                    .output_index(&name)
                    .ok_or_else(|| PipelineError::Model {
                        file: self.file.clone(),
                        error: format!(
                            "the state space with the element pressures: no output {name}"
                        )
                        .into(),
                    })?,
            );
        }
        let c = DMatrix::from_fn(n, with_pressure.c.ncols(), |i, j| {
            with_pressure.c[(rows[i], j)]
        });
        let d = DMatrix::from_fn(n, with_pressure.d.ncols(), |i, j| {
            with_pressure.d[(rows[i], j)]
        });
        Ok(Some((c, d)))
    }
}
