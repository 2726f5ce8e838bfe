//! `doublet aero FILE [--json] [--out DIR] [--no-files]`.

use std::path::{Path, PathBuf};

use doublet::aero::resolution;
use doublet::output::aero as report;
use doublet::scenario;

pub fn command(
    file: &Path,
    json: bool,
    out: Option<PathBuf>,
    no_files: bool,
) -> anyhow::Result<()> {
    let scenario = scenario::load(file)?;
    for w in resolution::mesh_warnings(&scenario.model.mesh, &scenario.reduced_frequencies) {
        eprintln!("warning: {}: {w}", scenario.file.display());
    }
    let results = report::sweep(&scenario);
    let summary = report::AeroReport::new(&scenario, &results);
    if !no_files {
        let dir = super::output_dir(out, &scenario.name);
        report::write_files(&dir, &scenario, &results, &summary)?;
        if !json {
            println!("wrote {}", dir.display());
        }
    }
    if json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        print!("{}", summary.table());
    }
    Ok(())
}
