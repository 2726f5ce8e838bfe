//! Control-surface commands as functions of time: step, doublet, sine, chirp (linear or
//! logarithmic sweep) and a table read from a two-column CSV file, plus their scenario input.
//!
//! Every command is 0 before its `start` (s). Amplitudes are in the unit of the commanded
//! quantity (e.g. rad of surface deflection); phases in rad.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::key_error::KeyError;

/// The frequency sweep of a chirp.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChirpKind {
    /// f(τ) = f0 + (f1 - f0) τ/T.
    Linear,
    /// f(τ) = f0 (f1/f0)^(τ/T) (exponential in time, linear in log f); f0, f1 > 0.
    Logarithmic,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// `amplitude` for t >= start.
    Step { amplitude: f64, start: f64 },
    /// +`amplitude` over [start, start + width/2), -`amplitude` over
    /// [start + width/2, start + width): `width` is the whole doublet's duration.
    Doublet {
        amplitude: f64,
        start: f64,
        width: f64,
    },
    /// amplitude sin(2π f (t - start) + phase) for t >= start.
    Sine {
        amplitude: f64,
        frequency_hz: f64,
        start: f64,
        phase: f64,
    },
    /// amplitude sin(φ(τ)), τ = t - start in [0, duration], φ = 2π ∫_0^τ f dτ' (exact), 0
    /// outside: the sweep starts at phase 0 and stops after `duration`.
    Chirp {
        amplitude: f64,
        f0_hz: f64,
        f1_hz: f64,
        start: f64,
        duration: f64,
        kind: ChirpKind,
    },
    /// Linear interpolation in (times, values), held at both ends (times strictly increasing).
    Table { times: Vec<f64>, values: Vec<f64> },
}

impl Command {
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Command::Step { amplitude, start } => step(*amplitude, *start, t),
            Command::Doublet {
                amplitude,
                start,
                width,
            } => doublet(*amplitude, *start, *width, t),
            Command::Sine {
                amplitude,
                frequency_hz,
                start,
                phase,
            } => {
                if t < *start {
                    0.0
                } else {
                    amplitude * (2.0 * PI * frequency_hz * (t - start) + phase).sin()
                }
            }
            Command::Chirp {
                amplitude,
                f0_hz,
                f1_hz,
                start,
                duration,
                kind,
            } => {
                let tau = t - start;
                if !(0.0..=*duration).contains(&tau) {
                    return 0.0;
                }
                amplitude * chirp_phase(*f0_hz, *f1_hz, *duration, *kind, tau).sin()
            }
            Command::Table { times, values } => interpolate(times, values, t),
        }
    }

    /// Reads a table command from a two-column CSV file `time,value` (s, command unit). A
    /// first line with a field that is not a number is taken as a header; blank lines and lines starting
    /// with `#` are skipped. Times must be finite and strictly increasing, values finite, and
    /// at least two rows are needed.
    pub fn from_csv(path: &Path) -> Result<Command, CommandError> {
        let text = std::fs::read_to_string(path).map_err(|source| CommandError::Io {
            file: path.to_path_buf(),
            source,
        })?;
        parse_csv(&text, path)
    }
}

fn step(amplitude: f64, start: f64, t: f64) -> f64 {
    if t >= start { amplitude } else { 0.0 }
}

fn doublet(amplitude: f64, start: f64, width: f64, t: f64) -> f64 {
    let tau = t - start;
    if tau < 0.0 || tau >= width {
        0.0
    } else if tau < 0.5 * width {
        amplitude
    } else {
        -amplitude
    }
}

/// φ(τ) = 2π ∫_0^τ f(τ') dτ':
/// linear 2π (f0 τ + (f1 - f0) τ²/(2T)); logarithmic 2π f0 T (r^(τ/T) - 1)/ln r, r = f1/f0
/// (the linear formula's limit when r = 1).
pub fn chirp_phase(f0: f64, f1: f64, duration: f64, kind: ChirpKind, tau: f64) -> f64 {
    match kind {
        ChirpKind::Linear => 2.0 * PI * (f0 * tau + (f1 - f0) * tau * tau / (2.0 * duration)),
        ChirpKind::Logarithmic => {
            let ln_r = (f1 / f0).ln();
            if ln_r.abs() < 1e-12 {
                return 2.0 * PI * f0 * tau;
            }
            // exp_m1 keeps accuracy for small ln r τ/T.
            2.0 * PI * f0 * duration * (ln_r * tau / duration).exp_m1() / ln_r
        }
    }
}

/// Linear interpolation held at the ends; `times` strictly increasing and non-empty.
fn interpolate(times: &[f64], values: &[f64], t: f64) -> f64 {
    let n = times.len();
    if n == 0 {
        return 0.0;
    }
    if t <= times[0] {
        return values[0];
    }
    if t >= times[n - 1] {
        return values[n - 1];
    }
    let i = times.partition_point(|&x| x <= t);
    let (t0, t1) = (times[i - 1], times[i]);
    values[i - 1] + (values[i] - values[i - 1]) * (t - t0) / (t1 - t0)
}

#[derive(Debug, thiserror::Error)]
pub enum CommandError {
    #[error("{}: cannot read the file: {source}", file.display())]
    Io {
        file: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: line {line}: {message}", file.display())]
    Csv {
        file: PathBuf,
        line: usize,
        message: String,
    },
    /// A key of the command's table (its path under the scenario).
    #[error("{0}")]
    Key(KeyError),
}

const CSV_ALLOWED: &str = "each row must be `time,value` with finite numbers and strictly \
                           increasing times (a header line is allowed first)";

fn parse_csv(text: &str, path: &Path) -> Result<Command, CommandError> {
    let csv_err = |line: usize, message: String| CommandError::Csv {
        file: path.to_path_buf(),
        line,
        message,
    };
    let (mut times, mut values) = (Vec::new(), Vec::new());
    let mut first_content = true;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let parsed = parse_row(line);
        let header = first_content && is_header(line);
        first_content = false;
        if header {
            continue;
        }
        let (t, v) = parsed.ok_or_else(|| {
            csv_err(
                i + 1,
                format!("cannot read \"{line}\" as two numbers; {CSV_ALLOWED}"),
            )
        })?;
        check_row(&times, t, v).map_err(|m| csv_err(i + 1, format!("{m}; {CSV_ALLOWED}")))?;
        times.push(t);
        values.push(v);
    }
    if times.len() < 2 {
        return Err(csv_err(
            text.lines().count(),
            format!("a table needs at least two rows, found {}", times.len()),
        ));
    }
    Ok(Command::Table { times, values })
}

/// A header line has a field that is not a number (a first line of numbers is data, even if
/// malformed).
fn is_header(line: &str) -> bool {
    line.split(',').any(|f| f.trim().parse::<f64>().is_err())
}

fn parse_row(line: &str) -> Option<(f64, f64)> {
    let mut fields = line.split(',').map(str::trim);
    let t = fields.next()?.parse::<f64>().ok()?;
    let v = fields.next()?.parse::<f64>().ok()?;
    match fields.next() {
        None => Some((t, v)),
        Some(_) => None,
    }
}

fn check_row(times: &[f64], t: f64, v: f64) -> Result<(), String> {
    if !t.is_finite() || !v.is_finite() {
        return Err(format!("time {t} and value {v} must be finite"));
    }
    match times.last() {
        Some(&prev) if t <= prev => {
            Err(format!("time {t} does not increase (previous row {prev})"))
        }
        _ => Ok(()),
    }
}

// ---- Scenario input ---------------------------------------------------------------------

/// A command as written in a scenario file (TOML), unknown keys rejected.
///
/// ```toml
/// [command]
/// kind = "chirp"        # "step" | "doublet" | "sine" | "chirp" | "table"
/// amplitude = 0.02      # step, doublet, sine, chirp
/// start = 1.0           # s, default 0 (all but table)
/// # doublet: width (s, > 0, whole duration)
/// # sine: frequency_hz (>= 0), phase (rad, default 0)
/// f0_hz = 0.1           # chirp: f0_hz, f1_hz (>= 0; > 0 for logarithmic), duration (s, > 0)
/// f1_hz = 10.0
/// duration = 20.0
/// sweep = "logarithmic" # chirp: "linear" (default) | "logarithmic"
/// # table: file = "cmd.csv" (relative to the scenario file's folder), or times = [..] and
/// #   values = [..]
/// ```
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommandInput {
    pub kind: String,
    pub amplitude: Option<f64>,
    pub start: Option<f64>,
    pub width: Option<f64>,
    pub frequency_hz: Option<f64>,
    pub phase: Option<f64>,
    pub f0_hz: Option<f64>,
    pub f1_hz: Option<f64>,
    pub duration: Option<f64>,
    pub sweep: Option<String>,
    pub file: Option<PathBuf>,
    pub times: Option<Vec<f64>>,
    pub values: Option<Vec<f64>>,
}

/// Largest magnitude accepted for times, frequencies and amplitudes: beyond any use, it keeps
/// the phase and interpolation arithmetic finite.
const MAX_MAGNITUDE: f64 = 1e9;

impl CommandInput {
    fn given_keys(&self) -> Vec<&'static str> {
        [
            ("amplitude", self.amplitude.is_some()),
            ("start", self.start.is_some()),
            ("width", self.width.is_some()),
            ("frequency_hz", self.frequency_hz.is_some()),
            ("phase", self.phase.is_some()),
            ("f0_hz", self.f0_hz.is_some()),
            ("f1_hz", self.f1_hz.is_some()),
            ("duration", self.duration.is_some()),
            ("sweep", self.sweep.is_some()),
            ("file", self.file.is_some()),
            ("times", self.times.is_some()),
            ("values", self.values.is_some()),
        ]
        .iter()
        .filter(|p| p.1)
        .map(|p| p.0)
        .collect()
    }

    /// Checks keys and values and returns the command. `file` is the scenario file (a table
    /// `file` is resolved relative to its folder) and `key` the table's path (e.g. "command");
    /// errors name `key.name`. A CSV error is returned as [`CommandError::Csv`] naming the CSV
    /// file and line.
    pub fn validate(&self, file: &Path, key: &str) -> Result<Command, CommandError> {
        let err = |e: KeyError| CommandError::Key(e.under(key));
        super::kind_keys(
            "command",
            &[
                ("step", &["amplitude", "start"]),
                ("doublet", &["amplitude", "start", "width"]),
                ("sine", &["amplitude", "start", "frequency_hz", "phase"]),
                (
                    "chirp",
                    &["amplitude", "start", "f0_hz", "f1_hz", "duration", "sweep"],
                ),
                ("table", &["file", "times", "values"]),
            ],
            &self.kind,
            &self.given_keys(),
        )
        .map_err(err)?;
        if self.kind == "table" {
            return self.table(file, &err);
        }
        self.analytic().map_err(err)
    }

    fn analytic(&self) -> Result<Command, KeyError> {
        let amplitude = finite("amplitude", required("amplitude", self.amplitude)?)?;
        let start = finite("start", self.start.unwrap_or(0.0))?;
        Ok(match self.kind.as_str() {
            "step" => Command::Step { amplitude, start },
            "doublet" => Command::Doublet {
                amplitude,
                start,
                width: positive("width", required("width", self.width)?)?,
            },
            "sine" => Command::Sine {
                amplitude,
                start,
                frequency_hz: non_negative(
                    "frequency_hz",
                    required("frequency_hz", self.frequency_hz)?,
                )?,
                phase: finite("phase", self.phase.unwrap_or(0.0))?,
            },
            _ => self.chirp(amplitude, start)?,
        })
    }

    fn chirp(&self, amplitude: f64, start: f64) -> Result<Command, KeyError> {
        let kind = match self.sweep.as_deref() {
            None | Some("linear") => ChirpKind::Linear,
            Some("logarithmic") => ChirpKind::Logarithmic,
            Some(other) => {
                return Err(KeyError::new(
                    "sweep",
                    format!("unknown sweep \"{other}\"; allowed: \"linear\", \"logarithmic\""),
                ));
            }
        };
        let f0 = non_negative("f0_hz", required("f0_hz", self.f0_hz)?)?;
        let f1 = non_negative("f1_hz", required("f1_hz", self.f1_hz)?)?;
        if kind == ChirpKind::Logarithmic && (f0 == 0.0 || f1 == 0.0) {
            let name = if f0 == 0.0 { "f0_hz" } else { "f1_hz" };
            return Err(KeyError::new(
                name,
                "must be > 0 for a logarithmic sweep".to_string(),
            ));
        }
        Ok(Command::Chirp {
            amplitude,
            f0_hz: f0,
            f1_hz: f1,
            start,
            duration: positive("duration", required("duration", self.duration)?)?,
            kind,
        })
    }

    fn table(
        &self,
        scenario: &Path,
        err: &dyn Fn(KeyError) -> CommandError,
    ) -> Result<Command, CommandError> {
        match (&self.file, &self.times, &self.values) {
            (Some(csv), None, None) => {
                let dir = scenario.parent().unwrap_or(Path::new(""));
                let path = crate::files::resolve_inside(dir, &csv.to_string_lossy())
                    .map_err(|m| err(KeyError::new("file", m)))?;
                Command::from_csv(&path)
            }
            (None, Some(times), Some(values)) => inline_table(times, values).map_err(err),
            _ => Err(err(KeyError::new(
                "file",
                "a table needs either `file` (a time,value CSV) or both `times` and `values`",
            ))),
        }
    }
}

fn inline_table(times: &[f64], values: &[f64]) -> Result<Command, KeyError> {
    if times.len() != values.len() {
        return Err(KeyError::new(
            "values",
            format!(
                "has {} entries but `times` has {}",
                values.len(),
                times.len()
            ),
        ));
    }
    if times.len() < 2 {
        return Err(KeyError::new(
            "times",
            "a table needs at least two rows".to_string(),
        ));
    }
    let mut seen: Vec<f64> = Vec::with_capacity(times.len());
    for (&t, &v) in times.iter().zip(values) {
        check_row(&seen, t, v)
            .map_err(|m| KeyError::new("times", format!("{m}; {CSV_ALLOWED}")))?;
        seen.push(t);
    }
    Ok(Command::Table {
        times: times.to_vec(),
        values: values.to_vec(),
    })
}

fn required(name: &'static str, v: Option<f64>) -> Result<f64, KeyError> {
    v.ok_or(KeyError::new(name, "required for this kind".to_string()))
}

fn finite(name: &'static str, v: f64) -> Result<f64, KeyError> {
    if v.is_finite() && v.abs() <= MAX_MAGNITUDE {
        Ok(v)
    } else {
        Err(KeyError::new(
            name,
            format!("{v} must be finite, magnitude at most {MAX_MAGNITUDE:e}"),
        ))
    }
}

fn positive(name: &'static str, v: f64) -> Result<f64, KeyError> {
    let v = finite(name, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(KeyError::new(name, format!("{v} must be > 0")))
    }
}

fn non_negative(name: &'static str, v: f64) -> Result<f64, KeyError> {
    let v = finite(name, v)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(KeyError::new(name, format!("{v} must be >= 0")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_phase_small_ratio_limit() {
        let a = chirp_phase(2.0, 2.0 * (1.0 + 1e-14), 10.0, ChirpKind::Logarithmic, 3.0);
        assert!((a - 2.0 * PI * 2.0 * 3.0).abs() < 1e-9);
    }

    #[test]
    fn csv_header_and_comments() {
        let c = parse_csv("# cmd\ntime,value\n0,0\n1, 2\n\n", Path::new("x.csv")).unwrap();
        assert_eq!(c.value(0.5), 1.0);
    }
}
