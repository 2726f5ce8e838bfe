//! A folder of fits (`--fit-cache DIR`), keyed by everything a fit depends on, so that runs
//! and the shards of a sweep on other machines (a shared filesystem) reuse one GAF sweep and
//! fit instead of repeating them.
//!
//! The key is the SHA-256 (FIPS 180-4) of the doublet version, the aerodynamic model (mesh,
//! control surfaces, Mach, modes with their shapes, moment axis, reduction, load stations),
//! the fit settings, the k samples, and whether the element pressures are fitted (a wing
//! log), each in its Debug form, which prints every number in its shortest round-trip form.
//! The file is `<DIR>/fit-<key>.json`, the [`rfa::Fit`] as JSON (numbers round-trip
//! exactly), written atomically: a reader never sees half a file, and two shards storing the
//! same fit write the same bytes. An unreadable or foreign file is a miss, refitted and
//! replaced, with a warning.

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use super::{Case, PipelineError};
use crate::progress::Progress;
use crate::rfa;

/// The cache folder.
#[derive(Debug, Clone, PartialEq)]
pub struct FitCache {
    pub dir: PathBuf,
}

/// What the cache did for one fit.
#[derive(Debug, Clone, PartialEq)]
pub struct CacheUse {
    pub path: PathBuf,
    /// Read from the cache (else fitted here, and stored unless `warnings` say otherwise).
    pub hit: bool,
    pub warnings: Vec<String>,
}

/// The cache key of a case's fit (module documentation), 64 hex digits.
pub fn key(case: &Case) -> String {
    let wing = case.run.as_ref().is_some_and(|s| s.log.wing);
    let text = format!(
        "doublet {}\n{:?}\n{:?}\n{:?}\nelement pressures: {wing}\n",
        env!("CARGO_PKG_VERSION"),
        case.model,
        case.rfa,
        case.rfa.k_samples(),
    );
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl FitCache {
    pub fn new(dir: impl Into<PathBuf>) -> FitCache {
        FitCache { dir: dir.into() }
    }

    /// Where the fit of `case` is kept.
    pub fn path(&self, case: &Case) -> PathBuf {
        self.dir.join(format!("fit-{}.json", key(case)))
    }

    /// The fit of `case`: read from the cache, else fitted ([`Case::fit_aero`]) and stored.
    pub fn fit(
        &self,
        case: &Case,
        progress: &dyn Progress,
    ) -> Result<(rfa::Fit, CacheUse), PipelineError> {
        let path = self.path(case);
        let mut warnings = Vec::new();
        match read(&path) {
            Ok(Some(fit)) => {
                return Ok((
                    fit,
                    CacheUse {
                        path,
                        hit: true,
                        warnings,
                    },
                ));
            }
            Ok(None) => {}
            Err(why) => warnings.push(format!(
                "fit cache: {} is unusable ({why}); fitting again and replacing it",
                path.display()
            )),
        }
        let fit = case.fit_aero(progress)?;
        if let Err(why) = store(&self.dir, &path, &fit) {
            warnings.push(format!(
                "fit cache: cannot store {} ({why}); the run goes on without it",
                path.display()
            ));
        }
        Ok((
            fit,
            CacheUse {
                path,
                hit: false,
                warnings,
            },
        ))
    }
}

/// The cached fit at `path`: `None` when there is none.
fn read(path: &Path) -> Result<Option<rfa::Fit>, String> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e.to_string()),
    };
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| format!("not a fit of this doublet: {e}"))
}

fn store(dir: &Path, path: &Path, fit: &rfa::Fit) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    let text = serde_json::to_string(fit).map_err(|e| e.to_string())?;
    crate::files::write_atomic(path, text.as_bytes()).map_err(|e| e.to_string())
}
