//! One case through the pipeline, stage by stage on plain typed values:
//!
//! ```text
//! Case --gaf()--> GafTable --fit()--> rfa::Fit --state_space()--> StateSpace --simulate()--> RunResult
//! ```
//!
//! A [`Case`] is what a scenario file says once validated ([`crate::input::load`] makes
//! one), or what a caller builds in code. Each stage returns its result and its warnings as
//! values; none prints. Long stages report to a [`Progress`] observer; the time loop stops
//! when the caller's `stop` flag is set (Ctrl-C in the binary).

pub mod campaign;
pub mod correlated;
mod error;
pub mod fit_cache;
pub mod frequency;
mod run;
pub mod sweep;
mod trim;

use std::path::PathBuf;

pub use error::PipelineError;
pub use run::{
    PressureRows, RunResult, RunWarning, inputs_at, isa_speed_of_sound, turbulence_inputs_at,
};

use crate::aero::AeroModel;
use crate::aero::gaf::{self, GafTable};
use crate::flutter::{FlutterCase, FlutterSettings};
use crate::frequency::settings::{ResponseSettings, TurbulenceSettings};
use crate::progress::Progress;
use crate::rfa::{self, Samples, settings::RfaSettings};
use crate::sim::command::Command;
use crate::sim::gust::Gust;
use crate::sim::gust_filter::with_turbulence;
use crate::sim::turbulence::{dryden_filter, von_karman_filter};
use crate::statespace::feedback::GainFile;
use crate::statespace::{Flight, Plant, StateSpace};
use crate::units::UnitSystem;

/// Default wing frames per simulated second: smooth replay of motions up to ~10 Hz.
pub const DEFAULT_WING_FRAME_RATE: f64 = 30.0;

/// What the run logs show of the wing (`[log]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogSettings {
    /// Log the deformed wing with its pressure colours.
    pub wing: bool,
    /// Frames per simulated second; a frame every round(1 / (rate dt)) steps, at least one.
    pub wing_frame_rate: f64,
}

/// Which files a run writes (`[output] files`): `summary` (summary.json, model.json), `csv`
/// (timeseries.csv, states.csv), `mcap` (run.mcap, run.foxglove-layout.json), `rrd` (run.rrd,
/// with the `rerun` cargo feature), `svg` (the response plots), and for a sweep `table` (one
/// results table per shard, results.csv and, with the `rerun` cargo feature, results.arrow:
/// [`crate::output::results`]). All by default; a campaign of thousands of cases wants
/// `["table"]`: no case folders, and its cases advance together ([`campaign`]) (the sweep
/// summary is written in any case).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OutputFiles {
    pub summary: bool,
    pub csv: bool,
    pub mcap: bool,
    pub rrd: bool,
    pub svg: bool,
    /// A sweep's results table (a single run writes none).
    pub table: bool,
}

impl OutputFiles {
    /// The names `[output] files` accepts, in this order.
    pub const NAMES: [&'static str; 6] = ["summary", "csv", "mcap", "rrd", "svg", "table"];

    /// Every file.
    pub const ALL: OutputFiles = OutputFiles {
        summary: true,
        csv: true,
        mcap: true,
        rrd: true,
        svg: true,
        table: true,
    };

    /// No file.
    pub const NONE: OutputFiles = OutputFiles {
        summary: false,
        csv: false,
        mcap: false,
        rrd: false,
        svg: false,
        table: false,
    };

    /// The flag of the kind `name` (one of [`OutputFiles::NAMES`]).
    pub fn flag_mut(&mut self, name: &str) -> Option<&mut bool> {
        match name {
            "summary" => Some(&mut self.summary),
            "csv" => Some(&mut self.csv),
            "mcap" => Some(&mut self.mcap),
            "rrd" => Some(&mut self.rrd),
            "svg" => Some(&mut self.svg),
            "table" => Some(&mut self.table),
            _ => None,
        }
    }
}

impl Default for OutputFiles {
    fn default() -> Self {
        OutputFiles::ALL
    }
}

/// What a time simulation needs besides the plant (in the case's units).
#[derive(Debug, Clone)]
pub struct RunSetup {
    pub flight: Flight,
    pub duration: f64,
    pub time_step: f64,
    pub gust_start_time: f64,
    pub gust: Option<Gust>,
    /// (actuator index, command).
    pub commands: Vec<(usize, Command)>,
    /// The feedback gains (names resolved against the model at run time).
    pub feedback: Option<GainFile>,
    pub log: LogSettings,
    /// The files the run writes.
    pub files: OutputFiles,
}

/// A validated case: the aerodynamic model and, as far as given, the structure, flight
/// condition, simulation and flutter settings.
#[derive(Debug, Clone)]
pub struct Case {
    /// The run's name (its folder under logs/).
    pub name: String,
    /// The scenario file it came from: named in messages and logs (a case built in code names
    /// one that need not exist).
    pub file: PathBuf,
    /// Every dimensional input and output is in these units.
    pub units: UnitSystem,
    /// b, the reference semichord: the mesh is in lengths over b.
    pub semichord: f64,
    pub model: AeroModel,
    /// The k of `doublet aero` (`[aero] k`).
    pub reduced_frequencies: Vec<f64>,
    /// The sampling and fit of Roger's approximation.
    pub rfa: RfaSettings,
    /// The structure and actuators.
    pub plant: Option<Plant>,
    /// ρ (in `units`), required with a plant.
    pub air_density: Option<f64>,
    /// What `doublet run` needs besides the plant.
    pub run: Option<RunSetup>,
    /// Why `run` is `None` on a case with a plant: (key, message).
    pub run_missing: Option<(String, String)>,
    pub flutter: Option<FlutterSettings>,
    /// The flight condition when `[flight]` gives an airspeed (with a plant).
    pub flight: Option<Flight>,
    /// What `doublet frf` computes.
    pub frequency_response: Option<ResponseSettings>,
    /// What `doublet psd` computes.
    pub turbulence: Option<TurbulenceSettings>,
    /// What `doublet trim` trims (`[trim]`, and the surfaces' incidences).
    pub trim: Option<crate::trim::TrimCondition>,
}

impl Case {
    /// A case of the aerodynamic model alone (default `[rfa]`, no structure).
    pub fn new(
        name: impl Into<String>,
        model: AeroModel,
        semichord: f64,
        units: UnitSystem,
    ) -> Case {
        let name = name.into();
        Case {
            file: PathBuf::from(format!("{name}.toml")),
            name,
            units,
            semichord,
            model,
            reduced_frequencies: Vec::new(),
            rfa: RfaSettings::default(),
            plant: None,
            air_density: None,
            run: None,
            run_missing: None,
            flutter: None,
            flight: None,
            frequency_response: None,
            turbulence: None,
            trim: None,
        }
    }

    fn missing(&self, key: &str, message: String) -> PipelineError {
        PipelineError::Input {
            file: self.file.clone(),
            key: key.into(),
            message,
        }
    }

    /// What flutter solves, as plain values ([`FlutterCase`]).
    pub fn flutter_case(&self) -> Result<FlutterCase<'_>, PipelineError> {
        let (Some(plant), Some(density)) = (&self.plant, self.air_density) else {
            return Err(self.missing(
                "structure",
                "missing: `doublet flutter` needs a [structure] table and [flight] (density)"
                    .into(),
            ));
        };
        Ok(FlutterCase {
            model: &self.model,
            rfa: &self.rfa,
            plant,
            density,
            semichord: self.semichord,
            units: self.units,
        })
    }

    /// The flutter settings, or an error naming the `[flutter]` table.
    pub fn flutter_settings(&self) -> Result<&FlutterSettings, PipelineError> {
        self.flutter.as_ref().ok_or_else(|| {
            self.missing(
                "flutter",
                "missing: add a [flutter] table with airspeeds = [..] or airspeed_range = \
                 [lo, hi]"
                    .into(),
            )
        })
    }

    /// The plant and the run setup, or an error naming the missing key and what the command
    /// needs (`command`: the command's name, for the message).
    pub fn run_setup(&self, command: &str) -> Result<(&Plant, &RunSetup), PipelineError> {
        if let (Some(p), Some(r)) = (&self.plant, &self.run) {
            return Ok((p, r));
        }
        let (key, message) = self.run_missing.clone().unwrap_or_else(|| {
            (
                "structure".into(),
                "missing: a [structure] table (kind = \"section\", \"beam\" or \"modal\"), \
                 [flight] and [simulation]"
                    .into(),
            )
        });
        Err(self.missing(&key, format!("{message}; `doublet {command}` needs them")))
    }

    /// Mode rows and output rows of the GAF must have distinct names (entry weights and plots
    /// use them): checked before `doublet fit`.
    pub fn check_row_names(&self) -> Result<(), PipelineError> {
        let outputs = gaf::output_row_names(&self.model);
        for (i, m) in self.model.modes.iter().enumerate() {
            if outputs.contains(&m.name) {
                return Err(self.missing(
                    &format!("aero.mode[{i}].name"),
                    format!(
                        "`{}` is also the name of an output row of `doublet fit` ({}); rename \
                         the mode",
                        m.name,
                        outputs.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Stage 1: the DPM solved at every `[rfa]` k, as generalized aerodynamic forces.
    pub fn gaf(&self, progress: &dyn Progress) -> GafTable {
        gaf::sample(&self.model, &self.rfa.k_samples(), progress)
    }

    /// Stage 2: Roger's fit of the GAF table; with the wing logged, also every element's
    /// pressure with the same lags (the wing's colours in the logs).
    pub fn fit(&self, table: &GafTable) -> Result<rfa::Fit, PipelineError> {
        let failed = |error| PipelineError::Fit {
            file: self.file.clone(),
            error: Box::new(error),
        };
        let mut fit = self.fit_gaf(table)?;
        if self.run.as_ref().is_some_and(|s| s.log.wing) {
            let mut by_k: Vec<_> = table.samples.iter().collect();
            by_k.sort_by(|a, b| a.k.total_cmp(&b.k));
            let pressure: Vec<_> = by_k.iter().map(|s| s.pressure.clone()).collect();
            let pressures = rfa::pressure::fit_pressures(&fit, &pressure).map_err(failed)?;
            fit.pressure = Some(pressures);
        }
        Ok(fit)
    }

    /// The `[rfa]` fit of the GAF table alone (no element pressures).
    pub fn fit_gaf(&self, table: &GafTable) -> Result<rfa::Fit, PipelineError> {
        let samples = Samples::from_gaf(table);
        let settings = match &self.plant {
            Some(p) => p.fit_settings(&self.rfa, &samples, &self.model),
            None => self.rfa.clone(),
        };
        rfa::fit(&samples, &settings).map_err(|error| PipelineError::Fit {
            file: self.file.clone(),
            error: Box::new(error),
        })
    }

    /// Stages 1 and 2: what depends on the aerodynamic model (mesh, modes, Mach) only, not on
    /// the flight condition, gust or commands.
    pub fn fit_aero(&self, progress: &dyn Progress) -> Result<rfa::Fit, PipelineError> {
        self.fit(&self.gaf(progress))
    }

    /// Stage 3: the aeroelastic state space at the run's flight condition from a fit of this
    /// case's aerodynamic model, with the turbulence shaping filter under continuous
    /// turbulence.
    pub fn state_space(&self, fit: &rfa::Fit) -> Result<StateSpace, PipelineError> {
        let (plant, setup) = self.run_setup("run")?;
        let model_error = |error: Box<dyn std::error::Error + Send + Sync>| PipelineError::Model {
            file: self.file.clone(),
            error,
        };
        let model = plant
            .state_space(fit, self.semichord, &setup.flight, self.units)
            .map_err(|e| model_error(e.into()))?;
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
        match filter {
            Some(f) => with_turbulence(&model, &f).map_err(|e| model_error(e.into())),
            None => Ok(model),
        }
    }

    /// Stages 1 to 3: the fit and the state space.
    pub fn build_model(
        &self,
        progress: &dyn Progress,
    ) -> Result<(StateSpace, rfa::Fit), PipelineError> {
        self.run_setup("run")?;
        let fit = self.fit_aero(progress)?;
        Ok((self.state_space(&fit)?, fit))
    }
}

#[cfg(test)]
mod tests {
    use super::OutputFiles;

    /// Every name of `NAMES` sets its own flag, and setting all of them gives `ALL`.
    #[test]
    fn output_file_names_and_flags_agree() {
        let mut files = OutputFiles::NONE;
        for name in OutputFiles::NAMES {
            let flag = files.flag_mut(name).unwrap();
            assert!(!*flag, "{name} shares a flag");
            *flag = true;
        }
        assert_eq!(files, OutputFiles::ALL);
        assert!(files.flag_mut("pdf").is_none());
    }
}
