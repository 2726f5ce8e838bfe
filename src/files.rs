//! Files: results written without ever leaving a half-written file (a temporary sibling,
//! then renamed over the target: atomic on one file system), and a scenario's file references
//! resolved inside its folder.

use std::io::Write;
use std::path::{Path, PathBuf};

/// What can stop the writing of an output: its message reads as the whole cause, such as
/// `cannot write logs/x/model.json: cannot create folder logs/x: Permission denied`.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file could not be written; `cause` says why.
    #[error("cannot write {}: {cause}", path.display())]
    Write { path: PathBuf, cause: String },
    /// The file system refused (inside a writer, before the file is named).
    #[error("{0}")]
    Io(std::io::Error),
    /// The shard summaries to merge do not form one complete sweep, or cannot be read.
    #[error("{0}")]
    Merge(String),
    /// The content could not be encoded (a plot, a MAT or NPY element, JSON, a recording).
    #[error("{0}")]
    Encode(String),
}

// By hand, not `#[from]`: the cause is the message, not a second link of a chain.
impl From<std::io::Error> for OutputError {
    fn from(e: std::io::Error) -> Self {
        OutputError::Io(e)
    }
}

impl From<serde_json::Error> for OutputError {
    fn from(e: serde_json::Error) -> Self {
        OutputError::Encode(e.to_string())
    }
}

impl From<mcap::McapError> for OutputError {
    fn from(e: mcap::McapError) -> Self {
        OutputError::Encode(e.to_string())
    }
}

impl OutputError {
    /// An encoding error from any message.
    pub fn encode(message: impl std::fmt::Display) -> Self {
        OutputError::Encode(message.to_string())
    }
}

/// Writes `bytes` to `path` atomically, creating the parent folder if needed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    write_atomic_with(path, |mut file| {
        file.write_all(bytes)?;
        Ok(file)
    })
}

/// Like [`write_atomic`], for a writer that streams into the file: `write` gets the open
/// temporary file and hands it back when done; it is then synced and renamed over `path`.
/// On any error the temporary file is removed and `path` is left as it was.
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(std::fs::File) -> Result<std::fs::File, OutputError>,
) -> Result<(), OutputError> {
    write_atomic_at(path, |tmp| {
        let file = write(std::fs::File::create(tmp)?)?;
        file.sync_all()?;
        Ok(())
    })
}

/// The mechanism under both: `write` creates and fills the temporary sibling at the path it
/// is given (for writers that open their file themselves, like Rerun's); it is renamed over
/// `path` when `write` succeeds and removed when it fails.
pub fn write_atomic_at(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), OutputError>,
) -> Result<(), OutputError> {
    let failed = |cause: String| OutputError::Write {
        path: path.to_path_buf(),
        cause,
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)
        .map_err(|e| failed(format!("cannot create folder {}: {e}", dir.display())))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = write(&tmp).and_then(|()| Ok(std::fs::rename(&tmp, path)?));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(|e| failed(e.to_string()))
}

/// Resolves a file reference of a scenario (`reference`, as written) against the scenario's
/// folder `base_dir`, refusing anything that could leave it: an absolute path (or a Windows
/// drive/UNC prefix) and any `..` component. `.` components are dropped. The message says
/// what is allowed; callers prefix the file and key.
pub fn resolve_inside(base_dir: &Path, reference: &str) -> Result<PathBuf, String> {
    use std::path::Component;
    if reference.trim().is_empty() {
        return Err("must name a file (a path relative to the scenario's folder), got \"\"".into());
    }
    let path = Path::new(reference);
    let mut out = base_dir.to_path_buf();
    for c in path.components() {
        match c {
            Component::Normal(part) => out.push(part),
            Component::CurDir => {}
            Component::ParentDir => {
                return Err(format!(
                    "`{reference}` leaves the scenario's folder (a `..` component); allowed: a \
                     path relative to the scenario's folder, without `..`"
                ));
            }
            Component::RootDir | Component::Prefix(_) => {
                return Err(format!(
                    "`{reference}` is an absolute path; allowed: a path relative to the \
                     scenario's folder, without `..`"
                ));
            }
        }
    }
    if out == base_dir {
        return Err(format!(
            "`{reference}` names the scenario's folder itself, not a file"
        ));
    }
    Ok(out)
}
