//! Files: results written without ever leaving a half-written file (a temporary sibling,
//! then renamed over the target: atomic on one file system), a scenario's file references
//! resolved inside its folder, and the line rule of the CSV files doublet reads.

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
///
/// The temporary name is unique (`tempfile`: random, created with O_EXCL), not the process id:
/// the pods of a Kubernetes Indexed Job often all run as pid 1 and share one volume (the fit
/// cache), so several writers of the same target must never share a temporary file. After the
/// rename the folder is synced, so a file reported written survives a crash.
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
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    // tempfile's default 0600 would make the result unreadable to the other users of a shared
    // volume; 0666 under the umask is what File::create gives.
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let tmp = builder
        .tempfile_in(dir)
        .map_err(|e| {
            failed(format!(
                "cannot create a temporary file in {}: {e}",
                dir.display()
            ))
        })?
        .into_temp_path();
    // On an error `tmp` is dropped, which removes the temporary file.
    write(&tmp).map_err(|e| failed(e.to_string()))?;
    tmp.persist(path).map_err(|e| failed(e.error.to_string()))?;
    sync_folder(dir).map_err(|e| failed(format!("cannot sync folder {}: {e}", dir.display())))
}

/// Files written together, each atomically, with one sync for all of them (a sweep's summary,
/// results table and envelope): [`Staged::write`] fills a temporary sibling of each target
/// (not synced), [`Staged::commit`] makes them durable at once (Linux: one `syncfs` of their
/// file system; elsewhere one fsync per file), renames them into place and syncs each folder
/// once. Dropped without a commit (an error on the way), it removes its temporary files and
/// leaves every target as it was.
#[derive(Default)]
pub struct Staged {
    files: Vec<(PathBuf, tempfile::TempPath)>,
}

impl Staged {
    pub fn new() -> Staged {
        Staged::default()
    }

    /// Writes `bytes` to a temporary sibling of `path` (creating the folder if needed).
    pub fn write(&mut self, path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
        let failed = |cause: String| OutputError::Write {
            path: path.to_path_buf(),
            cause,
        };
        let (dir, builder_prefix) = temp_parts(path);
        std::fs::create_dir_all(&dir)
            .map_err(|e| failed(format!("cannot create folder {}: {e}", dir.display())))?;
        let mut builder = tempfile::Builder::new();
        builder.prefix(&builder_prefix).suffix(".tmp");
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let mut file = builder.tempfile_in(&dir).map_err(|e| {
            failed(format!(
                "cannot create a temporary file in {}: {e}",
                dir.display()
            ))
        })?;
        file.write_all(bytes).map_err(|e| failed(e.to_string()))?;
        self.files.push((path.to_path_buf(), file.into_temp_path()));
        Ok(())
    }

    /// Syncs the staged files, renames each over its target and syncs their folders.
    pub fn commit(self) -> Result<(), OutputError> {
        let Some((first, _)) = self.files.first() else {
            return Ok(());
        };
        let failed = |path: &Path, cause: String| OutputError::Write {
            path: path.to_path_buf(),
            cause,
        };
        #[cfg(target_os = "linux")]
        {
            let (dir, _) = temp_parts(first);
            let folder = std::fs::File::open(&dir)
                .map_err(|e| failed(first, format!("cannot open folder {}: {e}", dir.display())))?;
            rustix::fs::syncfs(&folder).map_err(|e| failed(first, format!("cannot sync: {e}")))?;
        }
        #[cfg(not(target_os = "linux"))]
        for (path, tmp) in &self.files {
            std::fs::OpenOptions::new()
                .write(true)
                .open(tmp)
                .and_then(|f| f.sync_all())
                .map_err(|e| failed(path, format!("cannot sync: {e}")))?;
        }
        let _ = first;
        let mut folders: Vec<PathBuf> = Vec::new();
        for (path, tmp) in self.files {
            tmp.persist(&path)
                .map_err(|e| failed(&path, e.error.to_string()))?;
            let (dir, _) = temp_parts(&path);
            if !folders.contains(&dir) {
                folders.push(dir);
            }
        }
        for dir in folders {
            sync_folder(&dir)
                .map_err(|e| failed(&dir, format!("cannot sync folder {}: {e}", dir.display())))?;
        }
        Ok(())
    }
}

/// The folder of `path` (`.` for a bare name) and the prefix of its temporary siblings.
fn temp_parts(path: &Path) -> (PathBuf, String) {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf();
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    (dir, format!(".{name}."))
}

/// Makes a rename in `dir` durable (fsync of the folder; POSIX leaves a rename in the page
/// cache until then). Elsewhere a folder cannot be opened for syncing, and the rename is all.
fn sync_folder(dir: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    std::fs::File::open(dir)?.sync_all()?;
    #[cfg(not(unix))]
    let _ = dir;
    Ok(())
}

/// The lines of a CSV file doublet reads that carry data, numbered from 1 and trimmed: blank
/// lines and `#` comments are skipped (the first line returned is the header).
pub fn csv_data_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 21, defect 5: 8 threads writing the same target 25 times each, every write a
    /// different complete content of 256 kB, leave one of those contents whole and no
    /// temporary file (with one pid, the old `.name.<pid>.tmp` was shared and torn).
    #[test]
    fn concurrent_writers_of_one_target_leave_one_whole_file() {
        let dir = std::env::temp_dir().join(format!("doublet-atomic-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let target = dir.join("fit.json");
        let content = |writer: usize, round: usize| -> Vec<u8> {
            let tag = format!("{writer:02}-{round:02};");
            tag.as_bytes()
                .iter()
                .copied()
                .cycle()
                .take(256 * 1024)
                .collect()
        };
        std::thread::scope(|s| {
            for writer in 0..8 {
                let target = &target;
                s.spawn(move || {
                    for round in 0..25 {
                        write_atomic(target, &content(writer, round)).unwrap();
                    }
                });
            }
        });
        let bytes = std::fs::read(&target).unwrap();
        let tag = String::from_utf8_lossy(&bytes[..6]).into_owned();
        let (writer, round) = (tag[..2].parse().unwrap(), tag[3..5].parse().unwrap());
        assert_eq!(bytes, content(writer, round), "a torn file");
        let names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["fit.json"]);
        // The same permissions as a file made by File::create (the umask's), not 0600.
        let plain = dir.join("plain");
        std::fs::File::create(&plain).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions();
        assert_eq!(mode(&target), mode(&plain));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A writer that fails leaves the target as it was and no temporary file.
    #[test]
    fn a_failed_write_leaves_the_old_file() {
        let dir = std::env::temp_dir().join(format!("doublet-atomic-fail-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let target = dir.join("summary.json");
        write_atomic(&target, b"old").unwrap();
        let e = write_atomic_with(&target, |mut file| {
            file.write_all(b"half")?;
            Err(OutputError::encode("stopped"))
        })
        .unwrap_err();
        assert!(e.to_string().contains("summary.json: stopped"), "{e}");
        assert_eq!(std::fs::read(&target).unwrap(), b"old");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
