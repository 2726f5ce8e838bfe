//! Scenario files (TOML): parsing with unknown keys rejected, then validation into an
//! [`AeroModel`]. Every error names the file, the key and what is allowed.
//!
//! Dimensional input (user length units) is divided by `reference.semichord` here, once.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::aero::gaf::GafLayout;
use crate::aero::{AeroModel, Mode, ModeKind, Reduction};
use crate::geometry::{ControlSurface, FRACTION_TOLERANCE, Mesh, SurfaceSpec, uniform_divisions};
use crate::pipeline::{Case, DEFAULT_WING_FRAME_RATE, LogSettings, RunSetup};
use crate::rfa::settings::{EntryWeight, LagChoice, LagRule, MAX_LAGS, RfaSettings, Weighting};
use crate::sim::command::{Command, CommandError, CommandInput};
use crate::sim::gust::GustInput;
use crate::statespace::Plant;
use crate::statespace::feedback::GainFile;
use crate::statespace::{Actuator, ActuatorDynamics, Flight, GUST_COLUMN};
use crate::structure;
use crate::units::UnitSystem;

/// The largest model accepted: the dense complex AIC of n elements takes 16 n² bytes
/// (1.6 GB at this size), which is what a 24 GB machine handles comfortably.
pub const MAX_ELEMENTS: usize = 10_000;

/// Largest magnitude of a length over the reference semichord b (coordinates, chords, axes,
/// tabulated displacements) and of a tabulated slope. Far beyond any real model; it keeps
/// element areas, the kernel and the solution clear of floating-point overflow, which a
/// finite input could otherwise reach once divided by a small b.
pub const MAX_LENGTH: f64 = 1e6;

/// The largest reduced frequency accepted. Far beyond any subsonic aeroelastic use (flutter
/// and gust work rarely pass k = 2); resolving k = 100 already takes elements shorter than
/// b/200, and the kernel is verified to k = 10 over distances of 200 b
/// (tests/suite/kernel_accuracy.rs).
pub const MAX_REDUCED_FREQUENCY: f64 = 100.0;

/// Smallest root chord and span of a surface, over b: below it elements degenerate (zero
/// width or chord after rounding) and the kernel divides by zero.
pub const MIN_LENGTH: f64 = 1e-6;

/// Smallest gap between consecutive division fractions: elements of zero chord or width are
/// singular, and control-surface limits must match one boundary only, so the gap is kept
/// well above [`FRACTION_TOLERANCE`].
pub const MIN_DIVISION_GAP: f64 = 1e-6;

#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("{file}: cannot read the file: {source}")]
    Io {
        file: PathBuf,
        source: std::io::Error,
    },
    #[error("{file}: {message}")]
    Syntax { file: PathBuf, message: String },
    #[error("{file}: `{key}`: {message}")]
    Invalid {
        file: PathBuf,
        key: String,
        message: String,
    },
}

// ---- The file as written (serde), unknown keys rejected --------------------------------

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Folder name under logs/; defaults to the file stem.
    pub name: Option<String>,
    pub reference: ReferenceInput,
    pub flow: FlowInput,
    #[serde(default)]
    pub surface: Vec<SurfaceInput>,
    #[serde(default)]
    pub control_surface: Vec<ControlSurfaceInput>,
    pub aero: AeroInput,
    /// Options of `doublet fit` (Roger's approximation); defaults when absent.
    pub rfa: Option<RfaInput>,
    /// The structural model of `doublet run` (its `kind` picks the table's keys, see
    /// [`crate::structure`]); with it the aero modes are built from the structure.
    pub structure: Option<toml::Value>,
    /// Control-surface actuators of `doublet run`.
    #[serde(default)]
    pub actuator: Vec<ActuatorInput>,
    /// Flight condition of `doublet run`.
    pub flight: Option<FlightInput>,
    /// Time integration of `doublet run`.
    pub simulation: Option<SimulationInput>,
    /// The gust of `doublet run` ([`crate::sim::gust::GustInput`]).
    pub gust: Option<GustInput>,
    /// Control-surface commands of `doublet run`: `surface` (the actuated control surface)
    /// plus the keys of [`crate::sim::command::CommandInput`].
    #[serde(default)]
    pub command: Vec<toml::Table>,
    /// Closed loop of `doublet run`: a gain file ([`crate::statespace::feedback`]).
    pub feedback: Option<FeedbackInput>,
    /// What the run logs hold beyond the signals ([`crate::log`]).
    pub log: Option<LogInput>,
    /// A parameter sweep of `doublet run`, checked and expanded by [`crate::sweep`]; the
    /// scenario itself is validated without it.
    pub sweep: Option<toml::Value>,
    /// `doublet flutter` ([`crate::flutter`]).
    pub flutter: Option<FlutterInput>,
}

/// `[flutter]`: the airspeeds (TAS, in the scenario's units) and methods of `doublet flutter`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlutterInput {
    pub airspeeds: Option<Vec<f64>>,
    pub airspeed_range: Option<Vec<f64>>,
    pub n_airspeeds: Option<i64>,
    pub method: Option<String>,
    pub k: Option<Vec<f64>>,
}

/// `[log]`: the 3-D wing of the run logs.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogInput {
    /// Log the deformed wing with its pressure colours (default true).
    pub wing: Option<bool>,
    /// Wing frames per second of simulated time (default [`DEFAULT_WING_FRAME_RATE`]).
    pub wing_frame_rate: Option<f64>,
}

/// `[feedback]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeedbackInput {
    /// JSON gain file, relative to the scenario file's folder.
    pub gain_file: String,
}

/// `[[actuator]]`: the dynamics from command to deflection of one control surface.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorInput {
    /// The `[[control_surface]]` it drives.
    pub surface: String,
    /// 1 (δ' = ω (u - δ)) or 2 (δ'' = ω² (u - δ) - 2 ζ ω δ'); default 2.
    pub order: Option<i64>,
    /// ω / 2π, Hz: the bandwidth (order 1) or natural frequency (order 2).
    pub frequency: f64,
    /// ζ (order 2 only), default 0.7.
    pub damping: Option<f64>,
}

/// `[flight]`: true airspeed, in the scenario's units.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightInput {
    /// U, TAS; needed by `doublet run` and `export`, not by `flutter` (its own airspeeds).
    pub airspeed: Option<f64>,
    /// ρ.
    pub density: f64,
    /// The altitude, in the length unit (for the CS-25 gust velocity when `[gust]` gives no amplitude nor altitude); default 0.
    pub altitude: Option<f64>,
}

/// `[simulation]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationInput {
    /// s, > 0.
    pub duration: f64,
    /// s, > 0 and at most the duration.
    pub time_step: f64,
    /// s: when the gust front reaches x = 0 (default 0).
    pub gust_start_time: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceInput {
    /// b: lengths are divided by it and k = ω b / U.
    pub semichord: f64,
    /// The consistent unit system of every dimensional value ([`UnitSystem::NAMES`]);
    /// default "SI".
    pub units: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlowInput {
    pub mach: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceInput {
    pub name: String,
    pub root_le: Vec<f64>,
    pub root_chord: f64,
    pub tip_le: Vec<f64>,
    pub tip_chord: f64,
    pub nchord: Option<i64>,
    pub nspan: Option<i64>,
    pub chord_divisions: Option<Vec<f64>>,
    pub span_divisions: Option<Vec<f64>>,
    #[serde(default)]
    pub mirror: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlSurfaceInput {
    pub name: String,
    pub surface: String,
    pub span: Vec<f64>,
    pub hinge_chord_fraction: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroInput {
    /// The k of `doublet aero`; `doublet fit` and `doublet run` sample the `[rfa]` k list.
    pub k: Vec<f64>,
    #[serde(default)]
    pub moment_axis_x: f64,
    /// "symmetric" (default) or "antisymmetric"; used when every surface is mirrored.
    pub symmetry: Option<String>,
    #[serde(default)]
    pub mode: Vec<ModeInput>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModeInput {
    pub name: String,
    pub kind: String,
    pub axis_x: Option<f64>,
    pub surface: Option<String>,
    pub x_gust: Option<f64>,
    pub h_upwash: Option<Vec<f64>>,
    pub slope_upwash: Option<Vec<f64>>,
    pub h_doublet: Option<Vec<f64>>,
}

/// The `[rfa]` table of `doublet fit` (see [`crate::rfa::settings`] for the meaning and
/// defaults of each key).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RfaInput {
    /// Reduced frequencies to sample (default [`crate::rfa::settings::DEFAULT_K`]).
    pub k: Option<Vec<f64>>,
    /// Explicit lags β_j of the motion columns (or give `n_lags`).
    pub lags: Option<Vec<f64>>,
    pub n_lags: Option<i64>,
    /// "karpel" (default) or "roger": how `n_lags` lags are spread.
    pub lag_rule: Option<String>,
    /// A separate lag set for the gust columns.
    pub gust_lags: Option<Vec<f64>>,
    pub gust_n_lags: Option<i64>,
    #[serde(default)]
    pub optimize_lags: bool,
    /// Q(0) exact (default true).
    pub exact_at_zero: Option<bool>,
    /// One more sampled k where the fit is exact.
    pub exact_at_k: Option<f64>,
    /// A2 = 0 (default false).
    #[serde(default)]
    pub drop_a2: bool,
    /// "relative" (default) or "absolute".
    pub weighting: Option<String>,
    /// One weight per k sample (sorted k order).
    pub k_weights: Option<Vec<f64>>,
    #[serde(default)]
    pub entry_weight: Vec<EntryWeightInput>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EntryWeightInput {
    pub row: String,
    pub column: String,
    pub weight: f64,
}

/// Largest number of time steps of a simulation: every sample is kept in memory and logged
/// (about 200 bytes a step in memory and 400 in timeseries.csv for the section model).
pub const MAX_TIME_STEPS: f64 = 2e6;

/// Reads, parses and validates a scenario file.
pub fn load(path: &Path) -> Result<Case, ScenarioError> {
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    parse(&text, path)
}

/// Parses and validates scenario text; `path` is used in messages and for the default name.
pub fn parse(text: &str, path: &Path) -> Result<Case, ScenarioError> {
    let input: ScenarioFile = toml::from_str(text).map_err(|e| ScenarioError::Syntax {
        file: path.to_path_buf(),
        message: e.to_string().trim_end().to_string(),
    })?;
    let units = match &input.reference.units {
        None => UnitSystem::default(),
        Some(name) => UnitSystem::from_name(name).ok_or_else(|| ScenarioError::Invalid {
            file: path.to_path_buf(),
            key: "reference.units".into(),
            message: format!(
                "unknown unit system `{name}`; allowed: {} (consistent: force = mass x \
                 length / s^2)",
                UnitSystem::NAMES.join(", ")
            ),
        })?,
    };
    Validator { file: path, units }.scenario(input)
}

struct Validator<'a> {
    file: &'a Path,
    /// `[reference] units`, for the units named in messages.
    units: UnitSystem,
}

type Checked<T> = Result<T, ScenarioError>;

impl Validator<'_> {
    fn error(&self, key: impl Into<String>, message: impl Into<String>) -> ScenarioError {
        ScenarioError::Invalid {
            file: self.file.to_path_buf(),
            key: key.into(),
            message: message.into(),
        }
    }

    fn finite(&self, key: &str, value: f64) -> Checked<f64> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.error(key, format!("must be a finite number, got {value}")))
        }
    }

    /// A length in the user's unit, returned over b; finite and at most MAX_LENGTH
    /// semichords in magnitude once divided.
    fn length(&self, key: &str, value: f64, b: f64) -> Checked<f64> {
        let scaled = self.finite(key, value)? / b;
        if scaled.abs() <= MAX_LENGTH {
            Ok(scaled)
        } else {
            Err(self.error(
                key,
                format!(
                    "{value:?} is {scaled:e} reference semichords (reference.semichord = {b:?}); \
                     lengths must be within +-{MAX_LENGTH:e} semichords"
                ),
            ))
        }
    }

    /// A dimensionless amplitude (a tabulated slope): finite, at most MAX_LENGTH.
    fn amplitude(&self, key: &str, value: f64) -> Checked<f64> {
        let value = self.finite(key, value)?;
        if value.abs() <= MAX_LENGTH {
            Ok(value)
        } else {
            Err(self.error(
                key,
                format!("must be within +-{MAX_LENGTH:e}, got {value:?}"),
            ))
        }
    }

    /// A point [x, y] in the user's unit, returned over b.
    fn point(&self, key: &str, value: &[f64], b: f64) -> Checked<[f64; 2]> {
        match value {
            [x, y] => Ok([self.length(key, *x, b)?, self.length(key, *y, b)?]),
            _ => Err(self.error(key, format!("must be [x, y], got {} numbers", value.len()))),
        }
    }

    fn scenario(&self, input: ScenarioFile) -> Checked<Case> {
        let name = match &input.name {
            Some(n) => self.run_name(n)?,
            None => {
                let stem = self
                    .file
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default();
                self.run_name(&stem)
                    .map_err(|_| self.error("name", format!("the file name `{stem}` is not a usable run name; set `name` (letters, digits, '-', '_', '.')")))?
            }
        };
        let b = self.finite("reference.semichord", input.reference.semichord)?;
        if b <= 0.0 {
            return Err(self.error("reference.semichord", format!("must be > 0, got {b}")));
        }
        let mach = self.finite("flow.mach", input.flow.mach)?;
        if !(0.0..1.0).contains(&mach) {
            return Err(self.error(
                "flow.mach",
                format!("must be in [0, 1) (subsonic flow), got {mach}"),
            ));
        }
        let mesh = self.mesh(&input.surface, b)?;
        let control_surfaces = self.control_surfaces(&input.control_surface, &mesh)?;
        let reduced_frequencies = self.reduced_frequencies(&input.aero.k)?;
        let moment_axis_x = self.length("aero.moment_axis_x", input.aero.moment_axis_x, b)?;
        let reduction = self.reduction(input.aero.symmetry.as_deref(), &mesh)?;
        let (modes, plant) = match &input.structure {
            Some(table) => {
                let (modes, plant) =
                    self.structural_modes(&input, table, &mesh, &control_surfaces, b)?;
                (modes, Some(plant))
            }
            None => (self.aero_modes(&input, &mesh, &control_surfaces, b)?, None),
        };
        let model = AeroModel {
            mesh,
            control_surfaces,
            mach,
            modes,
            moment_axis_x,
            reduction,
        };
        let rfa = match &input.rfa {
            Some(r) => self.rfa(r, &model)?,
            None => RfaSettings::default(),
        };
        let (air_density, run, run_missing) = match &plant {
            Some(p) => self.run_tables(&input, p)?,
            None => (None, None, None),
        };
        let flutter = match &input.flutter {
            Some(f) => {
                if plant.is_none() {
                    return Err(self.error(
                        "flutter",
                        "needs a [structure] table (and [flight] for the density)",
                    ));
                }
                Some(self.flutter(f)?)
            }
            None => None,
        };
        Ok(Case {
            name,
            file: self.file.to_path_buf(),
            units: self.units,
            semichord: b,
            reduced_frequencies,
            model,
            rfa,
            plant,
            air_density,
            run,
            run_missing,
            flutter,
        })
    }

    /// `[[surface]]`: the surfaces (lengths over `b`), distinct names, the element limit.
    fn mesh(&self, input: &[SurfaceInput], b: f64) -> Checked<Mesh> {
        if input.is_empty() {
            return Err(self.error("surface", "at least one [[surface]] is required"));
        }
        let mut names = HashSet::new();
        let mut surfaces = Vec::new();
        for (i, s) in input.iter().enumerate() {
            let key = format!("surface[{i}]");
            if !names.insert(s.name.clone()) {
                return Err(self.error(
                    format!("{key}.name"),
                    format!("duplicate surface name `{}`", s.name),
                ));
            }
            surfaces.push(self.surface(&key, s, b)?);
        }
        let count: usize = surfaces
            .iter()
            .map(|s| {
                (s.chord_divisions.len() - 1)
                    * (s.span_divisions.len() - 1)
                    * (1 + s.mirror as usize)
            })
            .sum();
        if count > MAX_ELEMENTS {
            return Err(self.error(
                "surface",
                format!("{count} elements in all; at most {MAX_ELEMENTS} are allowed"),
            ));
        }
        Ok(Mesh::new(surfaces))
    }

    /// `[[control_surface]]`: distinct names, limits on the mesh's element boundaries.
    fn control_surfaces(
        &self,
        input: &[ControlSurfaceInput],
        mesh: &Mesh,
    ) -> Checked<Vec<ControlSurface>> {
        let mut control_surfaces = Vec::new();
        let mut cs_names = HashSet::new();
        for (i, c) in input.iter().enumerate() {
            let key = format!("control_surface[{i}]");
            if !cs_names.insert(c.name.clone()) {
                return Err(self.error(
                    format!("{key}.name"),
                    format!("duplicate control surface name `{}`", c.name),
                ));
            }
            control_surfaces.push(self.control_surface(&key, c, mesh)?);
        }
        Ok(control_surfaces)
    }

    /// `aero.symmetry`: the reduction of Eqs. (28)-(29), for a model whose surfaces are all
    /// mirrored.
    fn reduction(&self, symmetry: Option<&str>, mesh: &Mesh) -> Checked<Reduction> {
        Ok(match (symmetry, mesh.is_half_model()) {
            (None | Some("symmetric"), true) => Reduction::Symmetric,
            (Some("antisymmetric"), true) => Reduction::Antisymmetric,
            (None, false) => Reduction::Full,
            (Some("symmetric" | "antisymmetric"), false) => {
                return Err(self.error(
                    "aero.symmetry",
                    "applies only when every surface has mirror = true",
                ));
            }
            (Some(other), _) => {
                return Err(self.error(
                    "aero.symmetry",
                    format!("unknown value `{other}`; allowed: \"symmetric\", \"antisymmetric\""),
                ));
            }
        })
    }

    /// The modes of a scenario with a `[structure]` table: the structure's coordinates, the
    /// actuated control surfaces, the gust; and the plant they form.
    fn structural_modes(
        &self,
        input: &ScenarioFile,
        table: &toml::Value,
        mesh: &Mesh,
        control_surfaces: &[ControlSurface],
        b: f64,
    ) -> Checked<(Vec<Mode>, Plant)> {
        let mut modes = Vec::new();
        if !input.aero.mode.is_empty() {
            return Err(self.error(
                "aero.mode",
                "with a [structure] table the aero modes are built from the structure, its \
                 actuated control surfaces and the gust; remove the [[aero.mode]] tables",
            ));
        }
        let structure = structure::build(
            table,
            mesh,
            b,
            self.file.parent().unwrap_or(Path::new(".")),
            self.units,
        )
        .map_err(|e| self.error(e.key, e.message))?;
        let actuators = self.actuators(&input.actuator, control_surfaces)?;
        let mut scales = Vec::new();
        let mut names = HashSet::new();
        for (name, shape) in structure.names.iter().zip(&structure.shapes) {
            let (kind, scale) = structure::aero_mode(shape, b);
            names.insert(name.clone());
            modes.push(Mode {
                name: name.clone(),
                kind,
            });
            scales.push(scale);
        }
        for a in &actuators {
            let c = control_surfaces
                .iter()
                .position(|c| c.name == a.surface)
                .unwrap_or_default();
            if !names.insert(a.surface.clone()) || a.surface == GUST_COLUMN {
                return Err(self.error(
                    "control_surface",
                    format!(
                        "the actuated control surface `{}` has the name of a structural \
                     coordinate or of the gust ({}, {GUST_COLUMN}); rename it",
                        a.surface,
                        structure.names.join(", ")
                    ),
                ));
            }
            modes.push(Mode {
                name: a.surface.clone(),
                kind: ModeKind::Control { control_surface: c },
            });
        }
        modes.push(Mode {
            name: GUST_COLUMN.into(),
            kind: ModeKind::Gust { x_gust: 0.0 },
        });
        Ok((
            modes,
            Plant {
                structure,
                scales,
                actuators,
            },
        ))
    }

    /// The `[[aero.mode]]` tables of a scenario without a structure (which then has no run
    /// tables either).
    fn aero_modes(
        &self,
        input: &ScenarioFile,
        mesh: &Mesh,
        control_surfaces: &[ControlSurface],
        b: f64,
    ) -> Checked<Vec<Mode>> {
        let mut modes = Vec::new();
        for (present, key) in [
            (!input.actuator.is_empty(), "actuator"),
            (input.flight.is_some(), "flight"),
            (input.simulation.is_some(), "simulation"),
            (input.gust.is_some(), "gust"),
            (!input.command.is_empty(), "command"),
            (input.feedback.is_some(), "feedback"),
            (input.log.is_some(), "log"),
            (input.sweep.is_some(), "sweep"),
        ] {
            if present {
                return Err(self.error(
                    key,
                    "is a `doublet run` table and needs a [structure] table (kind = \"section\")",
                ));
            }
        }
        if input.aero.mode.is_empty() {
            return Err(self.error("aero.mode", "at least one [[aero.mode]] is required"));
        }
        let mut mode_names = HashSet::new();
        for (i, m) in input.aero.mode.iter().enumerate() {
            let key = format!("aero.mode[{i}]");
            if !mode_names.insert(m.name.clone()) {
                return Err(self.error(
                    format!("{key}.name"),
                    format!("duplicate mode name `{}`", m.name),
                ));
            }
            modes.push(self.mode(&key, m, mesh, control_surfaces, b)?);
        }
        Ok(modes)
    }

    /// `[[actuator]]`: one per actuated control surface, in file order.
    fn actuators(
        &self,
        input: &[ActuatorInput],
        controls: &[ControlSurface],
    ) -> Checked<Vec<Actuator>> {
        let mut out: Vec<Actuator> = Vec::new();
        for (i, a) in input.iter().enumerate() {
            let key = format!("actuator[{i}]");
            if !controls.iter().any(|c| c.name == a.surface) {
                let known: Vec<_> = controls.iter().map(|c| format!("`{}`", c.name)).collect();
                return Err(self.error(
                    format!("{key}.surface"),
                    format!(
                        "unknown control surface `{}`; defined: {}",
                        a.surface,
                        if known.is_empty() {
                            "none".into()
                        } else {
                            known.join(", ")
                        }
                    ),
                ));
            }
            if out.iter().any(|o| o.surface == a.surface) {
                return Err(self.error(
                    format!("{key}.surface"),
                    format!("control surface `{}` has two actuators", a.surface),
                ));
            }
            let f = self.finite(&format!("{key}.frequency"), a.frequency)?;
            if !(f > 0.0) {
                return Err(self.error(
                    format!("{key}.frequency"),
                    format!("must be > 0 (Hz), got {f}"),
                ));
            }
            let omega = 2.0 * std::f64::consts::PI * f;
            let dynamics = match a.order.unwrap_or(2) {
                1 => {
                    if a.damping.is_some() {
                        return Err(
                            self.error(format!("{key}.damping"), "applies to order = 2 only")
                        );
                    }
                    ActuatorDynamics::FirstOrder { bandwidth: omega }
                }
                2 => {
                    let zeta = self.finite(&format!("{key}.damping"), a.damping.unwrap_or(0.7))?;
                    if !(zeta > 0.0 && zeta <= 10.0) {
                        return Err(self.error(
                            format!("{key}.damping"),
                            format!("must be in (0, 10], got {zeta}"),
                        ));
                    }
                    ActuatorDynamics::SecondOrder {
                        frequency: omega,
                        damping: zeta,
                    }
                }
                other => {
                    return Err(self.error(
                        format!("{key}.order"),
                        format!("must be 1 or 2, got {other}"),
                    ));
                }
            };
            out.push(Actuator {
                surface: a.surface.clone(),
                dynamics,
            });
        }
        Ok(out)
    }

    /// `[flight]` and, when the file asks for a run, `[simulation]`, `[gust]` and
    /// `[[command]]` of a scenario with a structure: the air density, the run tables (or why
    /// there are none). A file with none of the run tables ([simulation], [gust], [[command]],
    /// [feedback], [log], [sweep]) is a `fit` / `flutter` case: it needs no airspeed.
    #[allow(clippy::type_complexity)]
    fn run_tables(
        &self,
        input: &ScenarioFile,
        plant: &Plant,
    ) -> Checked<(Option<f64>, Option<RunSetup>, Option<(String, String)>)> {
        let Some(f) = &input.flight else {
            return Err(self.error(
                "flight",
                format!(
                    "missing: a [structure] needs [flight] with density ({}) and, for `doublet \
                     run`, airspeed ({} TAS)",
                    self.units.density(),
                    self.units.speed()
                ),
            ));
        };
        let density = self.finite("flight.density", f.density)?;
        if !(density > 0.0) {
            return Err(self.error(
                "flight.density",
                format!("must be > 0 ({}), got {density}", self.units.density()),
            ));
        }
        let asks_for_run = input.simulation.is_some()
            || input.gust.is_some()
            || !input.command.is_empty()
            || input.feedback.is_some()
            || input.log.is_some()
            || input.sweep.is_some();
        if !asks_for_run {
            // Not a run: what `doublet run` would miss, checking an airspeed that is given.
            let missing = match f.airspeed {
                Some(u) => {
                    self.airspeed(u)?;
                    (
                        "simulation".to_string(),
                        "missing: [simulation] with duration and time_step (s)".to_string(),
                    )
                }
                None => (
                    "flight.airspeed".to_string(),
                    format!(
                        "missing: the true airspeed ({} TAS) of the run, and [simulation] with \
                         duration and time_step (s)",
                        self.units.speed()
                    ),
                ),
            };
            return Ok((Some(density), None, Some(missing)));
        }
        let Some(airspeed) = f.airspeed else {
            return Err(self.error(
                "flight.airspeed",
                format!(
                    "missing: a run needs the true airspeed ({} TAS)",
                    self.units.speed()
                ),
            ));
        };
        let airspeed = self.airspeed(airspeed)?;
        let altitude = self.finite("flight.altitude", f.altitude.unwrap_or(0.0))?;
        let Some(sim) = &input.simulation else {
            return Err(self.error(
                "simulation",
                "missing: a run needs [simulation] with duration and time_step (s)",
            ));
        };
        let duration = self.finite("simulation.duration", sim.duration)?;
        if !(duration > 0.0) {
            return Err(self.error(
                "simulation.duration",
                format!("must be > 0 (s), got {duration}"),
            ));
        }
        let time_step = self.finite("simulation.time_step", sim.time_step)?;
        if !(time_step > 0.0) {
            return Err(self.error(
                "simulation.time_step",
                format!("must be > 0 (s), got {time_step}"),
            ));
        }
        if time_step > duration {
            return Err(self.error(
                "simulation.time_step",
                format!("{time_step} s exceeds the duration {duration} s"),
            ));
        }
        if duration / time_step > MAX_TIME_STEPS {
            return Err(self.error(
                "simulation.time_step",
                format!(
                    "{duration} s in steps of {time_step} s is {:.3e} steps; at most {MAX_TIME_STEPS:e}",
                    duration / time_step
                ),
            ));
        }
        let gust_start_time = self.finite(
            "simulation.gust_start_time",
            sim.gust_start_time.unwrap_or(0.0),
        )?;
        let gust = match &input.gust {
            Some(g) => {
                let mut g = g.clone();
                // The CS-25 design velocity takes [flight] altitude unless [gust] gives one.
                if g.kind == "one_minus_cosine" && g.amplitude.is_none() && g.altitude.is_none() {
                    g.altitude = Some(altitude);
                }
                let gust = g
                    .validate_in(self.file, "gust", self.units.metre())
                    .map_err(|e| self.error(e.key, e.message))?;
                Some(gust)
            }
            None => None,
        };
        let commands = self.commands(&input.command, &plant.actuators)?;
        let feedback = match &input.feedback {
            Some(f) => {
                let dir = self.file.parent().unwrap_or(Path::new("."));
                let path = crate::files::resolve_inside(dir, &f.gain_file)
                    .map_err(|m| self.error("feedback.gain_file", m))?;
                Some(GainFile::read(&path).map_err(|m| self.error("feedback.gain_file", m))?)
            }
            None => None,
        };
        let log = self.log(input.log.as_ref(), time_step)?;
        let run = RunSetup {
            flight: Flight {
                airspeed,
                density,
                altitude,
            },
            duration,
            time_step,
            gust_start_time,
            gust,
            commands,
            feedback,
            log,
        };
        Ok((Some(density), Some(run), None))
    }

    /// A true airspeed: finite and > 0.
    fn airspeed(&self, airspeed: f64) -> Checked<f64> {
        let airspeed = self.finite("flight.airspeed", airspeed)?;
        if !(airspeed > 0.0) {
            return Err(self.error(
                "flight.airspeed",
                format!(
                    "must be > 0 ({}, true airspeed), got {airspeed}",
                    self.units.speed()
                ),
            ));
        }
        Ok(airspeed)
    }

    /// `[log]`: the wing frame rate must be finite, > 0 and at most one frame per time step.
    fn log(&self, input: Option<&LogInput>, time_step: f64) -> Checked<LogSettings> {
        let wing = input.and_then(|l| l.wing).unwrap_or(true);
        let rate = match input.and_then(|l| l.wing_frame_rate) {
            Some(r) => {
                let r = self.finite("log.wing_frame_rate", r)?;
                if !(r > 0.0 && r <= 1.0 / time_step * (1.0 + 1e-9)) {
                    return Err(self.error(
                        "log.wing_frame_rate",
                        format!(
                            "must be > 0 and at most one frame per time step ({} 1/s), got {r}",
                            1.0 / time_step
                        ),
                    ));
                }
                r
            }
            None => DEFAULT_WING_FRAME_RATE.min(1.0 / time_step),
        };
        Ok(LogSettings {
            wing,
            wing_frame_rate: rate,
        })
    }

    /// `[[command]]`: `surface` names an actuated control surface, the other keys are the
    /// signal's ([`CommandInput`]); the commands of one surface add up.
    fn commands(
        &self,
        input: &[toml::Table],
        actuators: &[Actuator],
    ) -> Checked<Vec<(usize, Command)>> {
        let mut out = Vec::new();
        for (i, table) in input.iter().enumerate() {
            let key = format!("command[{i}]");
            let mut table = table.clone();
            let names: Vec<String> = actuators
                .iter()
                .map(|a| format!("`{}`", a.surface))
                .collect();
            let allowed = if names.is_empty() {
                "none: add an [[actuator]] for the control surface".to_string()
            } else {
                names.join(", ")
            };
            let surface = match table.remove("surface") {
                Some(toml::Value::String(s)) => s,
                Some(other) => {
                    return Err(self.error(
                        format!("{key}.surface"),
                        format!("must be a control-surface name (a string), got {other}"),
                    ));
                }
                None => {
                    return Err(self.error(
                        format!("{key}.surface"),
                        format!("missing: name the actuated control surface; allowed: {allowed}"),
                    ));
                }
            };
            let Some(a) = actuators.iter().position(|a| a.surface == surface) else {
                return Err(self.error(
                    format!("{key}.surface"),
                    format!("`{surface}` has no [[actuator]]; allowed: {allowed}"),
                ));
            };
            let signal: CommandInput = toml::Value::Table(table)
                .try_into()
                .map_err(|e| self.error(key.clone(), e.to_string().trim_end().to_string()))?;
            let command = signal.validate(self.file, &key).map_err(|e| match e {
                CommandError::Invalid { key, message, .. } => self.error(key, message),
                other => self.error(key.clone(), other.to_string()),
            })?;
            out.push((a, command));
        }
        Ok(out)
    }

    /// The `[rfa]` table: types and choices here, the rest in [`RfaSettings::check`] (whose
    /// errors name the key too), against the model's rows and columns of Q.
    fn rfa(&self, r: &RfaInput, model: &AeroModel) -> Checked<RfaSettings> {
        let lag_choice = |list_key: &str,
                          count_key: &str,
                          list: &Option<Vec<f64>>,
                          count: Option<i64>|
         -> Checked<Option<LagChoice>> {
            match (list, count) {
                (Some(_), Some(_)) => Err(self.error(
                    format!("rfa.{count_key}"),
                    format!("give either {list_key} or {count_key}, not both"),
                )),
                (Some(v), None) => Ok(Some(LagChoice::Given(v.clone()))),
                (None, Some(n)) if (0..=MAX_LAGS as i64).contains(&n) => {
                    Ok(Some(LagChoice::Count(n as usize)))
                }
                (None, Some(n)) => Err(self.error(
                    format!("rfa.{count_key}"),
                    format!("must be an integer from 0 to {MAX_LAGS}, got {n}"),
                )),
                (None, None) => Ok(None),
            }
        };
        let defaults = RfaSettings::default();
        let lags = lag_choice("lags", "n_lags", &r.lags, r.n_lags)?.unwrap_or(defaults.lags);
        let gust_lags = lag_choice("gust_lags", "gust_n_lags", &r.gust_lags, r.gust_n_lags)?;
        let lag_rule = match r.lag_rule.as_deref() {
            None | Some("karpel") => LagRule::Karpel,
            Some("roger") => LagRule::Roger,
            Some(other) => {
                return Err(self.error(
                    "rfa.lag_rule",
                    format!("unknown rule `{other}`; allowed: \"karpel\" (1.7 k_max (j/(n+1))^2), \"roger\" (k_max/j)"),
                ));
            }
        };
        if r.lag_rule.is_some()
            && r.lags.is_some()
            && !matches!(gust_lags, Some(LagChoice::Count(_)))
        {
            return Err(self.error(
                "rfa.lag_rule",
                "spreads `n_lags` lags; it does not apply to explicit `lags`",
            ));
        }
        let weighting = match r.weighting.as_deref() {
            None | Some("relative") => Weighting::Relative,
            Some("absolute") => Weighting::Absolute,
            Some(other) => {
                return Err(self.error(
                    "rfa.weighting",
                    format!("unknown weighting `{other}`; allowed: \"relative\", \"absolute\""),
                ));
            }
        };
        let entry_weights = r
            .entry_weight
            .iter()
            .map(|e| EntryWeight {
                row: e.row.clone(),
                column: e.column.clone(),
                weight: e.weight,
            })
            .collect();
        let settings = RfaSettings {
            k: r.k.clone(),
            lags,
            lag_rule,
            gust_lags,
            optimize_lags: r.optimize_lags,
            exact_at_zero: r.exact_at_zero.unwrap_or(defaults.exact_at_zero),
            exact_at_k: r.exact_at_k,
            drop_a2: r.drop_a2,
            weighting,
            k_weights: r.k_weights.clone(),
            entry_weights,
        };
        if settings.gust_lags.is_some()
            && !model
                .modes
                .iter()
                .any(|m| matches!(m.kind, ModeKind::Gust { .. }))
        {
            let key = if r.gust_lags.is_some() {
                "rfa.gust_lags"
            } else {
                "rfa.gust_n_lags"
            };
            return Err(self.error(
                key,
                "the scenario has no gust mode (kind = \"gust\") to use it",
            ));
        }
        let layout = GafLayout::new(model);
        settings
            .check(
                &settings.k_samples(),
                Some((&layout.row_names(), &layout.column_names())),
            )
            .map_err(|e| self.error(e.key, e.message))?;
        Ok(settings)
    }

    /// A run name becomes a folder under logs/: plain characters only, so no path can escape.
    fn run_name(&self, name: &str) -> Checked<String> {
        let ok = !name.is_empty()
            && name.len() <= 100
            && !name.starts_with('.')
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
        if ok {
            Ok(name.to_string())
        } else {
            Err(self.error(
                "name",
                format!("`{name}` is not allowed: use 1-100 letters, digits, '-', '_' or '.', not starting with '.'"),
            ))
        }
    }

    fn surface(&self, key: &str, s: &SurfaceInput, b: f64) -> Checked<SurfaceSpec> {
        // Lengths over b from here on.
        let root_le = self.point(&format!("{key}.root_le"), &s.root_le, b)?;
        let tip_le = self.point(&format!("{key}.tip_le"), &s.tip_le, b)?;
        let root_chord = self.length(&format!("{key}.root_chord"), s.root_chord, b)?;
        let tip_chord = self.length(&format!("{key}.tip_chord"), s.tip_chord, b)?;
        if root_chord <= 0.0 {
            return Err(self.error(
                format!("{key}.root_chord"),
                format!("must be > 0, got {}", s.root_chord),
            ));
        }
        if root_chord < MIN_LENGTH {
            return Err(self.error(
                format!("{key}.root_chord"),
                format!(
                    "{:?} is {root_chord:e} reference semichords; must be at least {MIN_LENGTH:e}",
                    s.root_chord
                ),
            ));
        }
        if tip_chord < 0.0 {
            return Err(self.error(
                format!("{key}.tip_chord"),
                format!("must be >= 0 (0 is a pointed tip), got {}", s.tip_chord),
            ));
        }
        if (tip_le[1] - root_le[1]).abs() < MIN_LENGTH {
            return Err(self.error(
                format!("{key}.tip_le"),
                format!(
                    "must differ from root_le in y: a surface needs a span (of at least \
                     {MIN_LENGTH:e} reference semichords)"
                ),
            ));
        }
        if s.mirror && (root_le[1] < 0.0 || tip_le[1] < 0.0) {
            return Err(self.error(
                format!("{key}.mirror"),
                "a mirrored surface must lie at y >= 0 (its image is added at y <= 0)",
            ));
        }
        let chord_divisions = self.divisions(
            key,
            "nchord",
            "chord_divisions",
            s.nchord,
            &s.chord_divisions,
        )?;
        let span_divisions =
            self.divisions(key, "nspan", "span_divisions", s.nspan, &s.span_divisions)?;
        Ok(SurfaceSpec {
            name: s.name.clone(),
            root_le,
            root_chord,
            tip_le,
            tip_chord,
            chord_divisions,
            span_divisions,
            mirror: s.mirror,
        })
    }

    /// A count (`nchord`) or an explicit fraction list (`chord_divisions`, like AEFACT).
    fn divisions(
        &self,
        key: &str,
        count_key: &str,
        list_key: &str,
        count: Option<i64>,
        list: &Option<Vec<f64>>,
    ) -> Checked<Vec<f64>> {
        match (count, list) {
            (Some(_), Some(_)) => Err(self.error(
                format!("{key}.{count_key}"),
                format!("give either {count_key} or {list_key}, not both"),
            )),
            (None, None) => Err(self.error(
                format!("{key}.{count_key}"),
                format!(
                    "missing: give {count_key} (a count >= 1) or {list_key} (fractions from 0 to 1)"
                ),
            )),
            (Some(n), None) => {
                if !(1..=MAX_ELEMENTS as i64).contains(&n) {
                    Err(self.error(
                        format!("{key}.{count_key}"),
                        format!("must be an integer from 1 to {MAX_ELEMENTS}, got {n}"),
                    ))
                } else {
                    Ok(uniform_divisions(n as usize))
                }
            }
            (None, Some(list)) => {
                let k = format!("{key}.{list_key}");
                for &f in list {
                    self.finite(&k, f)?;
                }
                let sorted = list.windows(2).all(|w| w[0] < w[1]);
                if list.len() < 2 || list[0] != 0.0 || list[list.len() - 1] != 1.0 || !sorted {
                    let got = if list.len() <= 12 {
                        format!("{list:?}")
                    } else {
                        format!(
                            "{} values from {} to {}",
                            list.len(),
                            list[0],
                            list[list.len() - 1]
                        )
                    };
                    return Err(self.error(
                        k,
                        format!(
                            "must be strictly increasing fractions starting at 0 and ending at 1, \
                             e.g. [0.0, 0.5, 1.0]; got {got}"
                        ),
                    ));
                }
                if list.len() > MAX_ELEMENTS + 1 {
                    return Err(self.error(k, format!("at most {MAX_ELEMENTS} divisions")));
                }
                if let Some(w) = list.windows(2).find(|w| w[1] - w[0] < MIN_DIVISION_GAP) {
                    return Err(self.error(
                        k,
                        format!(
                            "{:?} and {:?} are too close: consecutive divisions must differ by at least {MIN_DIVISION_GAP:e}",
                            w[0], w[1]
                        ),
                    ));
                }
                Ok(list.clone())
            }
        }
    }

    fn control_surface(
        &self,
        key: &str,
        c: &ControlSurfaceInput,
        mesh: &Mesh,
    ) -> Checked<ControlSurface> {
        let Some(surface) = mesh.surfaces.iter().position(|s| s.name == c.surface) else {
            let known: Vec<_> = mesh
                .surfaces
                .iter()
                .map(|s| format!("`{}`", s.name))
                .collect();
            return Err(self.error(
                format!("{key}.surface"),
                format!(
                    "unknown surface `{}`; defined: {}",
                    c.surface,
                    known.join(", ")
                ),
            ));
        };
        let spec = &mesh.surfaces[surface];
        let span_key = format!("{key}.span");
        let span = match c.span[..] {
            [a, b] => [self.finite(&span_key, a)?, self.finite(&span_key, b)?],
            _ => return Err(self.error(span_key, "must be [inboard, outboard] span fractions")),
        };
        if !(0.0 <= span[0] && span[0] < span[1] && span[1] <= 1.0) {
            return Err(self.error(
                span_key,
                format!("must satisfy 0 <= inboard < outboard <= 1 (fractions of the surface span), got {span:?}"),
            ));
        }
        let on_edge =
            |f: f64, list: &[f64]| list.iter().any(|d| (d - f).abs() <= FRACTION_TOLERANCE);
        for f in span {
            if !on_edge(f, &spec.span_divisions) {
                return Err(self.error(
                    span_key,
                    format!(
                        "span fraction {f} is not on an element boundary of surface `{}`; the boundaries are {:?}",
                        spec.name, spec.span_divisions
                    ),
                ));
            }
        }
        let hinge_key = format!("{key}.hinge_chord_fraction");
        let hinge = self.finite(&hinge_key, c.hinge_chord_fraction)?;
        let inner: Vec<f64> = spec.chord_divisions[1..spec.chord_divisions.len() - 1].to_vec();
        if !(hinge > 0.0 && hinge < 1.0) || !on_edge(hinge, &inner) {
            let allowed = if inner.is_empty() {
                "none: the surface has one chordwise element; raise nchord or add chord_divisions"
                    .to_string()
            } else {
                format!("{inner:?}")
            };
            return Err(self.error(
                hinge_key,
                format!(
                    "{hinge} is not an inner chordwise element boundary of surface `{}`; allowed: {allowed}",
                    spec.name
                ),
            ));
        }
        Ok(ControlSurface::new(mesh, &c.name, surface, span, hinge))
    }

    /// `[flutter]`: airspeeds (a list, or a range and a count), method and GAF k samples.
    fn flutter(&self, f: &FlutterInput) -> Checked<crate::flutter::FlutterSettings> {
        use crate::flutter::{FlutterSettings, MAX_AIRSPEEDS, Method};
        let airspeeds = match (&f.airspeeds, &f.airspeed_range, f.n_airspeeds) {
            (Some(_), Some(_), _) | (Some(_), None, Some(_)) => {
                return Err(self.error(
                    "flutter.airspeeds",
                    "give either airspeeds = [..] or airspeed_range = [lo, hi] with n_airspeeds, not both",
                ));
            }
            (Some(v), None, None) => {
                if v.len() < 2 {
                    return Err(self.error(
                        "flutter.airspeeds",
                        format!(
                            "give at least 2 airspeeds ({} TAS), got {}",
                            self.units.speed(),
                            v.len()
                        ),
                    ));
                }
                v.clone()
            }
            (None, Some(r), n) => {
                let [lo, hi] = r[..] else {
                    return Err(self.error(
                        "flutter.airspeed_range",
                        format!(
                            "must be [lo, hi] ({} TAS), got {} numbers",
                            self.units.speed(),
                            r.len()
                        ),
                    ));
                };
                let n = n.unwrap_or(41);
                if !(2..=MAX_AIRSPEEDS as i64).contains(&n) {
                    return Err(self.error(
                        "flutter.n_airspeeds",
                        format!("must be an integer from 2 to {MAX_AIRSPEEDS}, got {n}"),
                    ));
                }
                for v in [lo, hi] {
                    self.finite("flutter.airspeed_range", v)?;
                }
                if !(hi > lo) {
                    return Err(self.error(
                        "flutter.airspeed_range",
                        format!("must be [lo, hi] with hi > lo, got [{lo}, {hi}]"),
                    ));
                }
                (0..n)
                    .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
                    .collect()
            }
            (None, None, Some(_)) => {
                return Err(self.error(
                    "flutter.n_airspeeds",
                    "applies with airspeed_range = [lo, hi] only",
                ));
            }
            (None, None, None) => {
                return Err(self.error(
                    "flutter.airspeeds",
                    "missing: give airspeeds = [..] or airspeed_range = [lo, hi] (true airspeeds)",
                ));
            }
        };
        let key = if f.airspeeds.is_some() {
            "flutter.airspeeds"
        } else {
            "flutter.airspeed_range"
        };
        if airspeeds.len() > MAX_AIRSPEEDS {
            return Err(self.error(
                key,
                format!("{} airspeeds; at most {MAX_AIRSPEEDS}", airspeeds.len()),
            ));
        }
        for (i, &u) in airspeeds.iter().enumerate() {
            self.finite(key, u)?;
            if !(u > 0.0) {
                return Err(self.error(
                    key,
                    format!(
                        "airspeeds must be > 0 ({} TAS), got {u}",
                        self.units.speed()
                    ),
                ));
            }
            if i > 0 && !(u > airspeeds[i - 1]) {
                return Err(self.error(
                    key,
                    format!("airspeeds must increase, got {} then {u}", airspeeds[i - 1]),
                ));
            }
        }
        let method = match f.method.as_deref() {
            None | Some("both") => Method::Both,
            Some("eigen") => Method::Eigen,
            Some("pk") => Method::Pk,
            Some(other) => {
                return Err(self.error(
                    "flutter.method",
                    format!("unknown method `{other}`; allowed: \"both\", \"eigen\", \"pk\""),
                ));
            }
        };
        let k = match &f.k {
            Some(ks) => {
                let mut ks = ks.clone();
                for &k in &ks {
                    self.finite("flutter.k", k)?;
                    if !(0.0..=MAX_REDUCED_FREQUENCY).contains(&k) {
                        return Err(self.error(
                            "flutter.k",
                            format!("reduced frequencies must be in [0, {MAX_REDUCED_FREQUENCY}], got {k}"),
                        ));
                    }
                }
                ks.sort_by(f64::total_cmp);
                ks.dedup();
                if ks.iter().filter(|k| **k > 0.0).count() < 2 {
                    return Err(self.error(
                        "flutter.k",
                        "give at least 2 distinct reduced frequencies > 0",
                    ));
                }
                Some(ks)
            }
            None => None,
        };
        Ok(FlutterSettings {
            airspeeds,
            method,
            k,
        })
    }

    fn reduced_frequencies(&self, ks: &[f64]) -> Checked<Vec<f64>> {
        if ks.is_empty() {
            return Err(self.error("aero.k", "give at least one reduced frequency"));
        }
        for &k in ks {
            self.finite("aero.k", k)?;
            if !(0.0..=MAX_REDUCED_FREQUENCY).contains(&k) {
                return Err(self.error(
                    "aero.k",
                    format!("reduced frequencies must be in [0, {MAX_REDUCED_FREQUENCY}], got {k}"),
                ));
            }
        }
        Ok(ks.to_vec())
    }

    fn mode(
        &self,
        key: &str,
        m: &ModeInput,
        mesh: &Mesh,
        controls: &[ControlSurface],
        b: f64,
    ) -> Checked<Mode> {
        let not_for = |field: &str, present: bool| -> Checked<()> {
            if present {
                Err(self.error(
                    format!("{key}.{field}"),
                    format!("does not apply to kind = \"{}\"", m.kind),
                ))
            } else {
                Ok(())
            }
        };
        const KINDS: [&str; 5] = ["heave", "pitch", "control", "gust", "tabulated"];
        if !KINDS.contains(&m.kind.as_str()) {
            // Checked first: a misspelt kind is the error, not the keys that go with it.
            return Err(self.error(
                format!("{key}.kind"),
                format!("unknown kind `{}`; allowed: {}", m.kind, KINDS.join(", ")),
            ));
        }
        if m.kind != "pitch" {
            not_for("axis_x", m.axis_x.is_some())?;
        }
        if m.kind != "control" {
            not_for("surface", m.surface.is_some())?;
        }
        if m.kind != "gust" {
            not_for("x_gust", m.x_gust.is_some())?;
        }
        if m.kind != "tabulated" {
            not_for("h_upwash", m.h_upwash.is_some())?;
            not_for("slope_upwash", m.slope_upwash.is_some())?;
            not_for("h_doublet", m.h_doublet.is_some())?;
        }
        let kind = match m.kind.as_str() {
            "heave" => ModeKind::Heave,
            "pitch" => {
                let Some(axis) = m.axis_x else {
                    return Err(self.error(
                        format!("{key}.axis_x"),
                        "missing: a pitch mode needs its axis x",
                    ));
                };
                ModeKind::Pitch {
                    axis_x: self.length(&format!("{key}.axis_x"), axis, b)?,
                }
            }
            "control" => {
                let Some(name) = &m.surface else {
                    return Err(self.error(
                        format!("{key}.surface"),
                        "missing: name the [[control_surface]] to rotate",
                    ));
                };
                let Some(c) = controls.iter().position(|c| &c.name == name) else {
                    let known: Vec<_> = controls.iter().map(|c| format!("`{}`", c.name)).collect();
                    return Err(self.error(
                        format!("{key}.surface"),
                        format!(
                            "unknown control surface `{name}`; defined: {}",
                            if known.is_empty() {
                                "none".into()
                            } else {
                                known.join(", ")
                            }
                        ),
                    ));
                };
                ModeKind::Control { control_surface: c }
            }
            "gust" => ModeKind::Gust {
                x_gust: self.length(&format!("{key}.x_gust"), m.x_gust.unwrap_or(0.0), b)?,
            },
            "tabulated" => {
                let n = mesh.n_primary;
                // `length`: h over b; otherwise a dimensionless slope.
                let get = |field: &str, v: &Option<Vec<f64>>, length: bool| -> Checked<Vec<f64>> {
                    let k = format!("{key}.{field}");
                    let Some(v) = v else {
                        return Err(self.error(k, format!("missing: {n} values, one per element")));
                    };
                    if v.len() != n {
                        return Err(self.error(
                            k,
                            format!(
                                "needs {n} values (one per primary element), got {}",
                                v.len()
                            ),
                        ));
                    }
                    v.iter()
                        .map(|&x| {
                            if length {
                                self.length(&k, x, b)
                            } else {
                                self.amplitude(&k, x)
                            }
                        })
                        .collect()
                };
                ModeKind::Tabulated {
                    // h is a length (over b); the slope ∂h/∂x is dimensionless.
                    h_upwash: get("h_upwash", &m.h_upwash, true)?,
                    slope_upwash: get("slope_upwash", &m.slope_upwash, false)?,
                    h_doublet: get("h_doublet", &m.h_doublet, true)?,
                }
            }
            other => {
                return Err(self.error(
                    format!("{key}.kind"),
                    format!("unknown kind `{other}`; allowed: {}", KINDS.join(", ")),
                ));
            }
        };
        Ok(Mode {
            name: m.name.clone(),
            kind,
        })
    }
}
