//! File references in scenarios (command table `file`, `feedback.gain_file`, modal
//! `structure.file`) stay inside the scenario's folder: absolute paths and `..` are refused
//! with the file and key named.

use std::path::{Path, PathBuf};

use doublet::files::resolve_inside;
use doublet::input::parse;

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

fn section() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/bact_section_gust.toml"),
    )
    .unwrap()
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
    let text = format!(
        "{}\n[[command]]\nsurface = \"flap\"\nkind = \"table\"\nfile = \"../x.csv\"\n",
        section()
    );
    let m = error_of(&text, &file);
    assert!(m.starts_with(&format!("{}: ", file.display())), "{m}");
    assert!(m.contains("`command[0].file`"), "{m}");
    assert!(m.contains("`../x.csv` leaves the scenario's folder"), "{m}");
    let text = format!(
        "{}\n[[command]]\nsurface = \"flap\"\nkind = \"table\"\nfile = \"{}\"\n",
        section(),
        dir.parent().unwrap().join("x.csv").display()
    );
    let m = error_of(&text, &file);
    assert!(
        m.contains("`command[0].file`") && m.contains("absolute path"),
        "{m}"
    );
    // Inside the folder it is read.
    std::fs::write(dir.join("x.csv"), "0,0\n1,0.01\n").unwrap();
    let text = format!(
        "{}\n[[command]]\nsurface = \"flap\"\nkind = \"table\"\nfile = \"./x.csv\"\n",
        section()
    );
    parse(&text, &file).unwrap();
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}

#[test]
fn a_gain_file_outside_the_folder_is_refused() {
    let dir = scratch("gain");
    let file = dir.join("s.toml");
    for bad in ["../gains.json", "/etc/passwd"] {
        let text = format!("{}\n[feedback]\ngain_file = \"{bad}\"\n", section());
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
    let text = section();
    let start = text.find("[structure]").unwrap();
    let end = text.find("[[actuator]]").unwrap();
    for bad in ["../modes.csv", "sub/../../modes.csv", "/tmp/modes.csv"] {
        let modal =
            format!("[structure]\nkind = \"modal\"\nfile = \"{bad}\"\nstiffness = [1.0, 2.0]\n\n");
        let t = format!("{}{modal}{}", &text[..start], &text[end..]);
        let m = error_of(&t, &file);
        assert!(m.starts_with(&format!("{}: ", file.display())), "{m}");
        assert!(m.contains("`structure.file`") && m.contains(bad), "{m}");
    }
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}
