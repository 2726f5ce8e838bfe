//! File references in scenarios (command table `file`, `feedback.gain_file`, modal
//! `structure.file`) stay inside the scenario's folder: absolute paths and `..` are refused
//! with the file and key named.

use std::path::{Path, PathBuf};

use doublet::files::resolve_inside;
use doublet::input::parse;

use crate::common::Scenario;

#[test]
fn resolve_inside_accepts_relative_paths_only() {
    let base = Path::new("/data/scenarios");
    assert_eq!(
        resolve_inside(base, "cmd.csv").unwrap(),
        PathBuf::from("/data/scenarios/cmd.csv")
    );
    assert_eq!(
        resolve_inside(base, "./inputs/./cmd.csv").unwrap(),
        PathBuf::from("/data/scenarios/inputs/cmd.csv")
    );
    // A file name that merely contains dots is fine.
    assert_eq!(
        resolve_inside(base, "a..b.csv").unwrap(),
        PathBuf::from("/data/scenarios/a..b.csv")
    );
    // A bare scenario file name has an empty folder: the reference stays relative.
    assert_eq!(
        resolve_inside(Path::new(""), "cmd.csv").unwrap(),
        PathBuf::from("cmd.csv")
    );
    for bad in ["../x.csv", "inputs/../../x.csv", "inputs/..", ".."] {
        let m = resolve_inside(base, bad).unwrap_err();
        assert!(
            m.contains("leaves the scenario's folder") && m.contains(bad),
            "{bad}: {m}"
        );
        assert!(m.contains("allowed: a path relative"), "{m}");
    }
    for bad in ["/etc/passwd", "/data/scenarios/cmd.csv"] {
        let m = resolve_inside(base, bad).unwrap_err();
        assert!(m.contains("absolute path"), "{bad}: {m}");
    }
    assert!(resolve_inside(base, "").is_err());
    assert!(resolve_inside(base, ".").is_err());
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir()
        .join(format!("doublet_paths_{tag}_{}", std::process::id()))
        .join("scenarios");
    let _ = std::fs::remove_dir_all(d.parent().unwrap());
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The bundled section with a `[[command]]` table reading `file`, as text.
fn with_command_file(file: &str) -> String {
    Scenario::bundled("bact_section_gust")
        .push(
            "command",
            &format!("surface = \"flap\"\nkind = \"table\"\nfile = \"{file}\""),
        )
        .text()
}

fn error_of(text: &str, file: &Path) -> String {
    match parse(text, file) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_command_table_outside_the_folder_is_refused() {
    let dir = scratch("command");
    // The file exists, one folder up: still refused.
    std::fs::write(dir.parent().unwrap().join("x.csv"), "0,0\n1,0.01\n").unwrap();
    let file = dir.join("s.toml");
    let m = error_of(&with_command_file("../x.csv"), &file);
    assert!(m.starts_with(&format!("{}: ", file.display())), "{m}");
    assert!(m.contains("`command[0].file`"), "{m}");
    assert!(m.contains("`../x.csv` leaves the scenario's folder"), "{m}");
    let outside = dir.parent().unwrap().join("x.csv");
    let m = error_of(&with_command_file(&outside.display().to_string()), &file);
    assert!(
        m.contains("`command[0].file`") && m.contains("absolute path"),
        "{m}"
    );
    // Inside the folder it is read.
    std::fs::write(dir.join("x.csv"), "0,0\n1,0.01\n").unwrap();
    parse(&with_command_file("./x.csv"), &file).unwrap();
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}

#[test]
fn a_gain_file_outside_the_folder_is_refused() {
    let dir = scratch("gain");
    let file = dir.join("s.toml");
    for bad in ["../gains.json", "/etc/passwd"] {
        let text = Scenario::bundled("bact_section_gust")
            .add_table("feedback", &format!("gain_file = \"{bad}\""))
            .text();
        let m = error_of(&text, &file);
        assert!(m.starts_with(&format!("{}: ", file.display())), "{m}");
        assert!(m.contains("`feedback.gain_file`") && m.contains(bad), "{m}");
        assert!(m.contains("allowed: a path relative"), "{m}");
    }
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}

#[test]
fn a_mode_file_outside_the_folder_is_refused() {
    let dir = scratch("modal");
    let file = dir.join("s.toml");
    for bad in ["../modes.csv", "sub/../../modes.csv", "/tmp/modes.csv"] {
        let t = Scenario::bundled("bact_section_gust")
            .remove("structure")
            .add_table(
                "structure",
                &format!("kind = \"modal\"\nfile = \"{bad}\"\nstiffness = [1.0, 2.0]"),
            )
            .text();
        let m = error_of(&t, &file);
        assert!(m.starts_with(&format!("{}: ", file.display())), "{m}");
        assert!(m.contains("`structure.file`") && m.contains(bad), "{m}");
    }
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}
