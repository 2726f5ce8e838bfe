//! The mesh advice (`src/aero/resolution.rs`) reaches every command that solves the DPM, not
//! only `doublet aero`: elements four times wider than long on the bundled BACT section
//! (40 chordwise elements instead of 8) give the wide-element warning from `aero`, `fit`,
//! `run`, `flutter`, `export` and a sweep, and the bundled mesh gives none.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common;
use crate::common::Scenario;

const WIDE: &str = "times wider than long";

/// The bundled scenario `name` with nchord = 40 (elements 0.010 m long, 0.041 m wide) when
/// `wide`, written into `dir`.
fn scenario(dir: &Path, name: &str, wide: bool) -> PathBuf {
    let case = Scenario::bundled(name);
    assert_eq!(case.get("surface[0].nchord").as_integer(), Some(8));
    let case = if wide {
        case.set("surface[0].nchord", 40)
    } else {
        case
    };
    case.add_table("flutter", "airspeeds = [20.0, 40.0]")
        .write(dir)
}

fn stderr_of(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_doublet"))
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "doublet {args:?}: {stderr}");
    stderr
}

#[test]
fn every_command_that_solves_the_dpm_warns_about_wide_elements() {
    let dir = common::temp_dir("mesh_warnings", "wide");
    for (wide, expect) in [(true, true), (false, false)] {
        let file = scenario(&dir, "bact_section_gust", wide);
        let sweep = scenario(&dir, "section_gust_length_sweep", wide);
        let (f, s) = (file.to_str().unwrap(), sweep.to_str().unwrap());
        let out = dir.join("out");
        let o = out.to_str().unwrap();
        for args in [
            vec!["aero", f, "--no-files"],
            vec!["fit", f, "--no-files"],
            vec!["flutter", f, "--no-files"],
            vec!["run", f, "--out", o],
            vec!["export", f, "--format", "json", "--out", o],
            vec!["run", s, "--out", o],
        ] {
            let stderr = stderr_of(&args);
            assert_eq!(
                stderr.contains(WIDE),
                expect,
                "doublet {} (nchord 40: {wide}): {stderr}",
                args[0]
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
