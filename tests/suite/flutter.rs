//! `doublet flutter`: the eigen (state space, Roger fit) and p-k (sampled GAF) methods agree,
//! tend to the in-vacuo structure at low airspeed, the p-k root solves the flutter
//! determinant, bad `[flutter]` input is refused with the key named, and the CLI contract.

use std::path::Path;
use std::process::Command;

use doublet::aero::gaf;
use doublet::flutter::{self, pk::PkModel};
use doublet::input;
use doublet::pipeline::Case;
use doublet::progress::Silent;
use num_complex::Complex64;

use crate::common;
use crate::common::Scenario;

/// The BACT-like section ([`Scenario::bact_section`]: 4 x 8 elements per half wing) without the
/// flap, actuator and gust, cg moved aft to 0.26 m (28 % of the chord behind the elastic axis
/// at mid-chord), no structural damping, dense k samples below 0.6 (flutter at k ≈ 0.06) and
/// a short run at 50 m/s: it flutters in pitch near 103 m/s.
fn section() -> Scenario {
    Scenario::bact_section()
        .named("section_flutter")
        .set("name", "section_flutter")
        .remove("control_surface")
        .remove("actuator")
        .remove("gust")
        .set(
            "rfa.k",
            vec![
                0.0, 0.01, 0.02, 0.04, 0.06, 0.08, 0.1, 0.13, 0.16, 0.2, 0.3, 0.4, 0.6,
            ],
        )
        .set("structure.cg_x", 0.26)
        .set("structure.plunge_damping_ratio", 0.0)
        .set("structure.pitch_damping_ratio", 0.0)
        .set("flight.airspeed", 50.0)
        .remove("flight.altitude")
        .set("simulation.duration", 0.1)
        .set("simulation.time_step", 0.001)
        .remove("simulation.gust_start_time")
}

/// The `[flutter]` table of the tests.
const FLUTTER: &str = "airspeed_range = [20.0, 300.0]\nn_airspeeds = 29";

fn parse(case: &Scenario) -> Result<Case, input::InputError> {
    doublet::input::parse(&case.text(), Path::new("section_flutter.toml"))
}

/// [`section`] with its `[flutter]` table, parsed.
fn flutter_section() -> Case {
    parse(&section().add_table("flutter", FLUTTER)).unwrap()
}

#[test]
fn eigen_and_pk_agree_on_the_flutter_point() {
    let s = flutter_section();
    let r = common::flutter(&s, None).unwrap();
    let e = r
        .eigen
        .as_ref()
        .unwrap()
        .flutter()
        .expect("eigen flutter")
        .clone();
    let p =
        r.pk.as_ref()
            .unwrap()
            .flutter()
            .expect("p-k flutter")
            .clone();
    assert_eq!(e.mode, "pitch");
    assert_eq!(p.mode, "pitch");
    assert!(
        common::relative(e.airspeed, p.airspeed) < 0.02,
        "{e:?} vs {p:?}"
    );
    assert!(
        common::relative(e.frequency, p.frequency) < 0.02,
        "{e:?} vs {p:?}"
    );
    // Within the range, between the two uncoupled frequencies.
    assert!(p.airspeed > 40.0 && p.airspeed < 120.0, "{p:?}");
    assert!(
        p.frequency > r.in_vacuo[0] && p.frequency < r.in_vacuo[1],
        "{p:?}"
    );
    // Up to 1.3 times the flutter speed, both methods' frequencies and damping of each mode
    // stay close (beyond it the plunge branch becomes heavily damped, then a real root).
    let (eb, pb) = (
        &r.eigen.as_ref().unwrap().branches,
        &r.pk.as_ref().unwrap().branches,
    );
    for (a, b) in eb.iter().zip(pb) {
        for i in (0..a.airspeed.len()).filter(|i| a.airspeed[*i] <= 1.3 * p.airspeed) {
            assert!(
                common::relative(a.frequency[i], b.frequency[i]) < 0.02,
                "{} at {}",
                a.name,
                a.airspeed[i]
            );
            assert!(
                (a.damping[i] - b.damping[i]).abs() < 0.01,
                "{} at {}",
                a.name,
                a.airspeed[i]
            );
        }
    }
    // The reported point (p-k) crosses: the damping changes sign around it.
    let branch = pb.iter().find(|b| b.name == "pitch").unwrap();
    let i = branch
        .airspeed
        .iter()
        .position(|u| *u > p.airspeed)
        .unwrap();
    assert!(branch.damping[i - 1] <= 0.0 && branch.damping[i] > 0.0);
}

#[test]
fn low_airspeed_tends_to_the_in_vacuo_structure() {
    let s = flutter_section();
    let settings = flutter::FlutterSettings {
        airspeeds: vec![0.5, 1.0],
        method: flutter::Method::Both,
        k: None,
    };
    let r = common::flutter(&s, Some(&settings)).unwrap();
    let (e, p) = (r.eigen.unwrap(), r.pk.unwrap());
    for j in 0..2 {
        let (we, wp) = (e.branches[j].frequency[0], p.branches[j].frequency[0]);
        assert!(
            common::relative(we, r.in_vacuo[j]) < 2e-3,
            "eigen {we} vs {}",
            r.in_vacuo[j]
        );
        assert!(
            common::relative(wp, r.in_vacuo[j]) < 2e-3,
            "p-k {wp} vs {}",
            r.in_vacuo[j]
        );
        assert!(common::relative(we, wp) < 1e-3, "{we} vs {wp}");
        assert!(e.branches[j].damping[0].abs() < 1e-2);
        assert!(p.branches[j].damping[0].abs() < 1e-2);
    }
    assert!(e.crossings.is_empty() && p.crossings.is_empty());
}

#[test]
fn pk_root_solves_the_flutter_determinant() {
    let s = flutter_section();
    let plant = s.plant.as_ref().unwrap();
    let table = gaf::sample(&s.model, &s.rfa.k_samples(), &Silent);
    let model = PkModel::new(
        &s.flutter_case().unwrap(),
        &doublet::rfa::Samples::from_gaf(&table),
    )
    .unwrap();
    let u = 60.0;
    let (w, _) = flutter::in_vacuo(&plant.structure.mass, &plant.structure.stiffness).unwrap();
    for &w0 in &w {
        let root = model.root(u, Complex64::new(0.0, w0));
        assert!(root.converged);
        assert!((root.k - s.semichord * root.p.im / u).abs() < 1e-9);
        // The determinant at the root, against its size at nearby p.
        let det = |p: Complex64| model.flutter_matrix(p, u).determinant().norm();
        let scale = det(root.p * Complex64::new(1.0, 0.01));
        assert!(det(root.p) < 1e-8 * scale, "{} vs {scale}", det(root.p));
        // The matrix uses Q at k = b Im(p)/U: at a sample k it is the sampled Q itself.
        let q = model.q_at(0.1);
        let i = model.k.iter().position(|k| *k == 0.1).unwrap();
        assert!((q - &model.q[i]).norm() < 1e-12 * model.q[i].norm());
    }
    // The root at u is the one the sweep tracked.
    let settings = flutter::FlutterSettings {
        airspeeds: vec![40.0, u],
        method: flutter::Method::Pk,
        k: None,
    };
    let r = common::flutter(&s, Some(&settings)).unwrap();
    for b in &r.pk.unwrap().branches {
        let root = model.root(u, b.roots[1]);
        assert!((root.p - b.roots[1]).norm() < 1e-8 * root.p.norm());
    }
}

#[test]
fn bad_flutter_input_is_refused() {
    let cases = [
        ("airspeeds = []", "flutter.airspeeds", "at least 2"),
        ("airspeeds = [-10.0, 20.0]", "flutter.airspeeds", "> 0"),
        ("airspeeds = [30.0, 20.0]", "flutter.airspeeds", "increase"),
        (
            "airspeed_range = [50.0, 10.0]",
            "flutter.airspeed_range",
            "hi > lo",
        ),
        (
            "airspeed_range = [10.0, 50.0]\nn_airspeeds = 1",
            "flutter.n_airspeeds",
            "from 2",
        ),
        (
            "airspeeds = [10.0, 20.0]\nmethod = \"fast\"",
            "flutter.method",
            "allowed",
        ),
        (
            "airspeeds = [10.0, 20.0]\nk = [0.1]",
            "flutter.k",
            "at least 2",
        ),
        ("", "flutter.airspeeds", "missing"),
    ];
    for (table, key, words) in cases {
        let e = parse(&section().add_table("flutter", table))
            .unwrap_err()
            .to_string();
        assert!(e.contains("section_flutter.toml"), "{e}");
        assert!(e.contains(&format!("`{key}`")), "{table}: {e}");
        assert!(e.contains(words), "{table}: {e}");
    }
    let e = parse(&section().add_table("flutter", "airspeeds = [10.0, 20.0]\nspeed = 3"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("speed") && e.contains("unknown field"), "{e}");
    // No [structure]: the aero-only scenario with a [flutter] table.
    let aero_only = section()
        .remove("structure")
        .remove("flight")
        .remove("simulation")
        .push("aero.mode", "name = \"heave\"\nkind = \"heave\"")
        .add_table("flutter", "airspeeds = [10.0, 20.0]");
    let e = parse(&aero_only).unwrap_err().to_string();
    assert!(e.contains("`flutter`") && e.contains("[structure]"), "{e}");
    // No [flutter] table: analyse says what to add.
    let s = parse(&section()).unwrap();
    let e = common::flutter(&s, None).unwrap_err().to_string();
    assert!(e.contains("`flutter`") && e.contains("airspeeds"), "{e}");
}

#[test]
fn cli_flutter_json_keys() {
    let dir = std::env::temp_dir().join(format!("doublet_flutter_cli_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = section().add_table("flutter", FLUTTER).write(&dir);
    let stdout = crate::common::doublet_ok([
        "flutter",
        file.to_str().unwrap(),
        "--json",
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let speed = v["flutter_speed"].as_f64().unwrap();
    let freq = v["flutter_frequency"].as_f64().unwrap();
    assert!(
        speed > 40.0 && speed < 120.0 && freq > 20.0 && freq < 35.0,
        "{v}"
    );
    assert_eq!(v["method"], "both");
    for m in ["eigen", "pk"] {
        assert!(v[m]["flutter_speed"].as_f64().is_some(), "{m}");
        assert!(v[m]["flutter_frequency"].as_f64().is_some(), "{m}");
    }
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 2);
    for m in modes {
        let n = m["airspeed"].as_array().unwrap().len();
        assert_eq!(n, 29);
        assert!(m["name"].is_string());
        assert_eq!(m["damping"].as_array().unwrap().len(), n);
        assert_eq!(m["frequency"].as_array().unwrap().len(), n);
    }
    for f in ["flutter.json", "flutter_vg.svg", "flutter_vf.svg"] {
        assert!(dir.join("out").join(f).is_file(), "{f}");
    }
    // The readable table.
    let out = Command::new(env!("CARGO_BIN_EXE_doublet"))
        .args(["flutter", file.to_str().unwrap(), "--no-files"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("p-k: flutter at") && text.contains("eigen: flutter at"),
        "{text}"
    );
    // `doublet run` adds the flutter result to summary.json.
    crate::common::doublet_ok([
        "run",
        file.to_str().unwrap(),
        "--out",
        dir.join("run").to_str().unwrap(),
    ]);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run/summary.json")).unwrap())
            .unwrap();
    assert!((summary["flutter"]["flutter_speed"].as_f64().unwrap() - speed).abs() < 1e-9);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The bundled Goland wing on the 6 x 20 mesh (0.3048 m square elements): both methods agree
/// within 2 % (README convergence table: eigen 166.2 m/s, 70.48 rad/s; p-k 166.3, 70.76;
/// PanelAero's DLM on the same mesh 166.4, 70.48, tests/suite/goland_reference.rs).
#[test]
fn goland_coarse_mesh_both_methods_agree() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/goland_flutter.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let text = text
        .lines()
        .map(|l| {
            if l.starts_with("nchord =") {
                "nchord = 6".to_string()
            } else if l.starts_with("nspan =") {
                "nspan = 20".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let s = input::parse(&text, Path::new(path)).unwrap();
    let r = common::flutter(&s, None).unwrap();
    let e = r.eigen.as_ref().unwrap().flutter().unwrap().clone();
    let p = r.pk.as_ref().unwrap().flutter().unwrap().clone();
    assert_eq!((e.mode.as_str(), p.mode.as_str()), ("mode2", "mode2"));
    assert!(
        common::relative(e.airspeed, p.airspeed) < 0.02,
        "{e:?} vs {p:?}"
    );
    assert!(
        common::relative(e.frequency, p.frequency) < 0.02,
        "{e:?} vs {p:?}"
    );
    assert!(common::relative(p.airspeed, 166.3) < 0.01, "{p:?}");
    assert!(common::relative(p.frequency, 70.76) < 0.01, "{p:?}");
}

/// `doublet flutter` needs the structure, `[flight] density` and `[flutter]`, not the run's
/// airspeed or `[simulation]`: the same section without them flutters at the same speed,
/// and `doublet run` on it names what it lacks. A file that asks for a run ([gust] here)
/// still needs both at parse time.
#[test]
fn flutter_needs_no_simulation_nor_airspeed() {
    let without = section().remove("flight.airspeed").remove("simulation");
    let text = without.text();
    assert!(!text.contains("airspeed = ") && !text.contains("[simulation]"));
    let s = parse(&without.clone().add_table("flutter", FLUTTER)).unwrap();
    assert!(s.run.is_none() && s.plant.is_some());
    let r = common::flutter(&s, None).unwrap();
    let full = common::flutter(&flutter_section(), None).unwrap();
    assert_eq!(r.flutter(), full.flutter());
    assert!(r.flutter().is_some());
    let err = s.run_setup("run").unwrap_err().to_string();
    assert!(
        err.contains("`flight.airspeed`")
            && err.contains("[simulation]")
            && err.contains("doublet run"),
        "{err}"
    );
    let with_airspeed = parse(
        &without
            .clone()
            .insert("flight.airspeed", 50.0)
            .add_table("flutter", FLUTTER),
    )
    .unwrap();
    let err = with_airspeed.run_setup("export").unwrap_err().to_string();
    assert!(
        err.contains("`simulation`") && err.contains("doublet export"),
        "{err}"
    );
    // The CLI: flutter runs, run refuses with the key.
    let dir = std::env::temp_dir().join(format!("doublet_flutter_only_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = without
        .clone()
        .add_table("flutter", FLUTTER)
        .named("flutter_only")
        .write(&dir);
    let bin = env!("CARGO_BIN_EXE_doublet");
    let flutter = Command::new(bin)
        .args(["flutter", file.to_str().unwrap(), "--json", "--no-files"])
        .output()
        .unwrap();
    assert!(
        flutter.status.success(),
        "{}",
        String::from_utf8_lossy(&flutter.stderr)
    );
    let run = Command::new(bin)
        .args([
            "run",
            file.to_str().unwrap(),
            "--out",
            dir.join("run").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        !run.status.success() && stderr.contains("`flight.airspeed`"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    // A [gust] asks for a run: without [simulation] the file is refused.
    let err = parse(
        &without
            .insert("flight.airspeed", 50.0)
            .add_table("gust", "kind = \"sharp_edged\"\namplitude = 1.0"),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(err.contains("`simulation`"), "{err}");
}
