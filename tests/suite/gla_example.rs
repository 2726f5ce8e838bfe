//! The gust-load-alleviation example (`examples/gla/`): `design_gla.py` designs the static
//! output feedback command.flap = K [plunge_rate, pitch_rate] with python-control on the
//! state space of the Python package (`import doublet`), runs the open and closed loop with it
//! and plots them. Runs only when `DOUBLET_PYTHON` names a python with numpy, control,
//! matplotlib and the package (`.ci/run` installs them); otherwise it says clearly that it was
//! skipped.
//!
//! Checked on the script's fresh output: the closed loop is stable (continuous and sampled,
//! gain margin), the peak root bending moment of the CS-25 design gust drops by at least 10 %,
//! the flap stays within the 10 deg budget, the design's prediction is what `doublet run`
//! measures, the logged command is K times the logged sensors at every step, the fresh gain
//! is the committed `examples/gla/gla_gain.json` and the committed closed-loop scenario gives
//! the same response.

use doublet::progress::Silent;
use std::path::PathBuf;
use std::process::Command;
use std::sync::atomic::AtomicBool;

use serde_json::Value;

use crate::common;
use crate::common::external::{run_checked, tool_or_skip};

/// The flap budget the design uses (`--flap-limit-deg` default), deg.
const FLAP_LIMIT_DEG: f64 = 10.0;
/// Peak root-bending-moment reduction required. The design predicts 17.8 % on this section:
/// the flap (25 % chord over 30 % of the span) is a weak lift device next to a gust over the
/// whole wing (cancelling the quasi-steady gust lift of U_ds/U = 0.11 rad would take of the
/// order of 40 deg of flap), so 10 deg buys tens of percent at best. 10 % fails a loop that does
/// little (or a wrong sign, which raises the peak) and leaves room for model refinements.
const MIN_REDUCTION_PERCENT: f64 = 10.0;
/// Fresh vs committed gain, relative to the largest entry: the design is deterministic
/// (scan, golden section to 1e-9 rad, root find to 1e-12); this leaves room for rounding in a
/// different BLAS, not for a changed model.
const GAIN_RTOL: f64 = 1e-6;

fn manifest() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` is not a number in {v}"))
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column `{name}` in {header:?}"))
}

fn gain_of(v: &Value) -> (Vec<String>, Vec<String>, Vec<f64>) {
    let names = |k: &str| -> Vec<String> {
        v[k].as_array()
            .unwrap_or_else(|| panic!("`{k}` missing in {v}"))
            .iter()
            .map(|s| s.as_str().unwrap().to_string())
            .collect()
    };
    let k = v["K"].as_array().expect("K");
    assert_eq!(k.len(), 1, "one command row: {v}");
    let row = k[0]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    (names("inputs"), names("outputs"), row)
}

#[test]
fn gla_example_designs_and_alleviates() {
    let Some(python) = tool_or_skip(
        "DOUBLET_PYTHON",
        "gla_example",
        "a python with numpy, control, matplotlib and the package (pip install ./python): examples/gla/design_gla.py",
    ) else {
        return;
    };
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("gla_example_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    run_checked(
        Command::new(&python)
            .arg(manifest().join("examples/gla/design_gla.py"))
            .arg("--out")
            .arg(&dir),
        "design_gla.py",
        "GLA: K = ",
    );

    let result = common::read_json(&dir.join("gla_result.json"));
    let design = common::read_json(&dir.join("gla_design.json"));
    let summary = common::read_json(&dir.join("closed_loop/summary.json"));
    let open_summary = common::read_json(&dir.join("open_loop/summary.json"));

    // Stable: the continuous closed loop (doublet's own eigenvalues), no slower than the open
    // loop's slowest mode (the design bound), the sampled loop, and a gain margin of 2 at least.
    let re_cl = num(&summary["model"], "closed_loop_max_real_eigenvalue");
    let re_ol = num(&open_summary["model"], "max_real_eigenvalue");
    assert!(re_cl < 0.0, "closed loop unstable: max Re {re_cl}");
    assert!(
        re_cl <= re_ol + 1e-9 * re_ol.abs(),
        "closed loop decays slower than the open loop: {re_cl} vs {re_ol}"
    );
    let rho = num(&design, "closed_loop_discrete_spectral_radius");
    assert!(
        rho < 1.0,
        "sampled closed loop unstable: spectral radius {rho}"
    );
    let gm = num(&design, "gain_margin_factor");
    assert!(gm >= 2.0, "gain margin {gm} < 2");

    // The loads, measured from the two logs.
    let (h_ol, ol) = common::read_csv(&dir.join("open_loop/timeseries.csv"));
    let (h_cl, cl) = common::read_csv(&dir.join("closed_loop/timeseries.csv"));
    let peak = |rows: &[Vec<f64>], c: usize| rows.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
    let peak_ol = peak(&ol, column(&h_ol, "root_bending_moment"));
    let peak_cl = peak(&cl, column(&h_cl, "root_bending_moment"));
    let reduction = 100.0 * (1.0 - peak_cl / peak_ol);
    println!(
        "gla_example: peak |root bending moment| {peak_ol:.3} -> {peak_cl:.3} N m ({reduction:.2} % lower)"
    );
    assert!(
        reduction >= MIN_REDUCTION_PERCENT,
        "peak root bending moment reduced by {reduction:.2} % only ({peak_ol} -> {peak_cl})"
    );
    assert!((num(&result, "reduction_percent") - reduction).abs() < 1e-9);
    // The design's sampled-loop prediction is what doublet measured.
    let predicted = num(&design["predicted"], "closed_loop_peak_rbm");
    assert!(
        (predicted - peak_cl).abs() <= 1e-9 * peak_cl,
        "predicted {predicted} vs measured {peak_cl}"
    );
    assert!(num(&result, "predicted_vs_measured_rbm") < 1e-9);

    // The flap budget, on the logged surface deflection and command.
    let flap_deg = peak(&cl, column(&h_cl, "flap.deflection")).to_degrees();
    let command_deg = peak(&cl, column(&h_cl, "command.flap")).to_degrees();
    println!("gla_example: peak flap deflection {flap_deg:.4} deg, command {command_deg:.4} deg");
    assert!(
        flap_deg <= FLAP_LIMIT_DEG * (1.0 + 1e-9),
        "flap {flap_deg} deg"
    );
    assert!(
        command_deg <= FLAP_LIMIT_DEG * (1.0 + 1e-9),
        "command {command_deg} deg"
    );
    // The budget is used (the gain is as large as the flap allows): a loop far below it
    // would mean the search stopped early.
    assert!(flap_deg > 0.99 * FLAP_LIMIT_DEG, "flap {flap_deg} deg");

    // The fresh gain is the committed one.
    let fresh = gain_of(&common::read_json(&dir.join("gla_gain.json")));
    let committed = gain_of(&common::read_json(
        &manifest().join("examples/gla/gla_gain.json"),
    ));
    assert_eq!(fresh.0, committed.0, "gain inputs");
    assert_eq!(fresh.1, committed.1, "gain outputs");
    let scale = committed.2.iter().fold(0.0f64, |m, k| m.max(k.abs()));
    for (f, c) in fresh.2.iter().zip(&committed.2) {
        assert!(
            (f - c).abs() <= GAIN_RTOL * scale,
            "fresh gain {:?} differs from the committed examples/gla/gla_gain.json {:?} \
             (rerun `design_gla.py --update-repo`)",
            fresh.2,
            committed.2
        );
    }

    // The logged command is the control law applied to the logged sensors, every step.
    let (inputs, sensors, k) = &fresh;
    assert_eq!(inputs, &["command.flap".to_string()]);
    let c_cmd = column(&h_cl, "command.flap");
    let c_sens: Vec<usize> = sensors.iter().map(|s| column(&h_cl, s)).collect();
    let mut worst = 0.0f64;
    let mut nonzero = 0;
    for row in &cl {
        let law: f64 = k.iter().zip(&c_sens).map(|(g, &c)| g * row[c]).sum();
        let scale: f64 = k
            .iter()
            .zip(&c_sens)
            .map(|(g, &c)| (g * row[c]).abs())
            .sum();
        let err = (row[c_cmd] - law).abs();
        if scale == 0.0 {
            assert_eq!(row[c_cmd], 0.0, "command without a sensor signal");
            continue;
        }
        nonzero += 1;
        worst = worst.max(err / scale);
    }
    println!("gla_example: command vs K y over {nonzero} steps: worst relative error {worst:.3e}");
    assert!(nonzero > cl.len() / 2, "the loop was mostly idle");
    assert!(worst <= 1e-9, "command.flap != K y: {worst:e}");

    // The committed closed-loop scenario (committed gain) gives the same response.
    let s = doublet::input::load(&manifest().join("examples/gla/gla_closed_loop.toml")).unwrap();
    let r = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    let i = r.model.output_index("root_bending_moment").unwrap();
    let committed_peak = r.outputs.iter().map(|y| y[i].abs()).fold(0.0, f64::max);
    assert!(
        (committed_peak - peak_cl).abs() <= 1e-6 * peak_cl,
        "committed scenario: peak {committed_peak} vs fresh design {peak_cl}"
    );
    assert_eq!(
        r.closed_loop_max_real_eigenvalue.map(|v| v < 0.0),
        Some(true)
    );

    let svg = std::fs::read_to_string(dir.join("gla_root_bending_moment.svg")).unwrap();
    assert!(
        svg.contains("<svg") && svg.len() > 10_000,
        "plot not written"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
