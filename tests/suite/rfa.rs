//! Roger's rational function approximation: recovery of known data, Theodorsen's function
//! against R.T. Jones's classical coefficients, the constraints, a rigid pitch/heave wing, the
//! GAF identities, bad input, and the `doublet fit --json` contract.

use std::path::Path;
use std::process::Command;

use doublet::aero::gaf;
use doublet::input::parse;
use doublet::progress::Silent;
use doublet::rfa::{self, LagChoice, RfaError, RfaSettings, Samples};
use num_complex::Complex64;
use serde_json::Value;

use crate::common::Scenario;

// ---- Helpers ---------------------------------------------------------------------------

/// p/(p + β) and the polynomial terms at p = ik, written out independently of the crate.
fn roger(k: f64, lags: &[f64], c: &[f64]) -> Complex64 {
    let p = Complex64::new(0.0, k);
    let mut q = c[0] + c[1] * p + c[2] * p * p;
    for (j, beta) in lags.iter().enumerate() {
        q += c[3 + j] * p / (p + beta);
    }
    q
}

fn one_entry(k: &[f64], f: impl Fn(f64) -> Complex64) -> Samples {
    Samples {
        k: k.to_vec(),
        rows: vec!["r".into()],
        columns: vec!["c".into()],
        gust: vec![false],
        n_mode_rows: 1,
        q: k.iter().map(|&k| vec![vec![f(k)]]).collect(),
        warnings: Vec::new(),
    }
}

fn settings(lags: &[f64]) -> RfaSettings {
    RfaSettings {
        lags: LagChoice::Given(lags.to_vec()),
        ..Default::default()
    }
}

const EULER: f64 = 0.577_215_664_901_532_9;

/// J0, J1, Y0, Y1 by their power series (accurate to ~1e-14 for x <= 5, Abramowitz & Stegun
/// 9.1.10-9.1.13).
fn bessel(x: f64) -> (f64, f64, f64, f64) {
    let h = x / 2.0;
    let (mut j0, mut j1, mut s0, mut s1) = (0.0, 0.0, 0.0, 0.0);
    let mut term0 = 1.0; // (x/2)^{2m} / (m!)^2
    let mut harmonic = 0.0; // H_m
    for m in 0..60 {
        let mf = m as f64;
        if m > 0 {
            term0 *= -h * h / (mf * mf);
            harmonic += 1.0 / mf;
        }
        let term1 = term0 * h / (mf + 1.0); // (-1)^m (x/2)^{2m+1} / (m! (m+1)!)
        j0 += term0;
        j1 += term1;
        s0 -= harmonic * term0; // Σ (-1)^{m+1} H_m (x/2)^{2m}/(m!)^2
        // ψ(m+1) + ψ(m+2) = 2 H_m + 1/(m+1) - 2γ
        s1 += (2.0 * harmonic + 1.0 / (mf + 1.0) - 2.0 * EULER) * term1;
    }
    let pi = std::f64::consts::PI;
    let y0 = 2.0 / pi * ((h.ln() + EULER) * j0 + s0);
    let y1 = -2.0 / (pi * x) + 2.0 / pi * h.ln() * j1 - s1 / pi;
    (j0, j1, y0, y1)
}

/// Theodorsen's function C(k) = H1(k) / (H1(k) + i H0(k)), Hankel functions of the second kind.
fn theodorsen(k: f64) -> Complex64 {
    if k == 0.0 {
        return Complex64::new(1.0, 0.0);
    }
    let (j0, j1, y0, y1) = bessel(k);
    let h0 = Complex64::new(j0, -y0);
    let h1 = Complex64::new(j1, -y1);
    h1 / (h1 + Complex64::i() * h0)
}

/// The AR 2 rectangular wing of [`Scenario::ar2_wing`] on 4 x 4 elements per half, heave and
/// pitch about mid-chord, steady `[aero] k`, no flap and no `[rfa]`.
fn pitch_heave_wing() -> Scenario {
    Scenario::ar2_wing()
        .remove("name")
        .set("surface[0].nchord", 4)
        .set("surface[0].nspan", 4)
        .remove("control_surface")
        .set("aero.k", vec![0.0])
        .modes(&["heave", "pitch"])
        .remove("rfa")
}

// ---- Tests -------------------------------------------------------------------------------

#[test]
fn bessel_series_match_tabulated_values() {
    let (j0, j1, y0, y1) = bessel(1.0);
    assert!((j0 - 0.765_197_686_557_966_6).abs() < 1e-13);
    assert!((j1 - 0.440_050_585_744_933_5).abs() < 1e-13);
    assert!((y0 - 0.088_256_964_215_676_96).abs() < 1e-13);
    assert!((y1 + 0.781_212_821_300_288_7).abs() < 1e-13);
    // Theodorsen's function as tabulated (F + iG): C(0.1) = 0.8319 - 0.1723i,
    // C(0.5) = 0.5979 - 0.1507i, C(1) = 0.5394 - 0.1003i.
    for (k, f, g) in [
        (0.1, 0.8319, -0.1723),
        (0.5, 0.5979, -0.1507),
        (1.0, 0.5394, -0.1003),
    ] {
        let c = theodorsen(k);
        assert!(
            (c.re - f).abs() < 1e-4 && (c.im - g).abs() < 1e-4,
            "C({k}) = {c}"
        );
    }
}

#[test]
fn synthetic_data_from_known_terms_is_recovered() {
    let lags = [0.08, 0.35, 1.1];
    let truth = [
        [1.3, -0.4, 0.25, -0.7, 2.1, 0.9],
        [-0.02, 0.6, -0.15, 0.33, -1.2, 0.05],
    ];
    let k = doublet::rfa::settings::DEFAULT_K.to_vec();
    let samples = Samples {
        k: k.clone(),
        rows: vec!["a".into(), "b".into()],
        columns: vec!["x".into()],
        gust: vec![false],
        n_mode_rows: 2,
        q: k.iter()
            .map(|&k| truth.iter().map(|c| vec![roger(k, &lags, c)]).collect())
            .collect(),
        warnings: Vec::new(),
    };
    let fit = rfa::fit(&samples, &settings(&lags)).unwrap();
    let worst = truth
        .iter()
        .enumerate()
        .flat_map(|(row, c)| {
            c.iter()
                .zip(&fit.coefficients[row][0])
                .map(|(a, b)| (a - b).abs())
        })
        .fold(0.0, f64::max);
    println!("synthetic recovery: largest coefficient error {worst:.2e}");
    for (row, c) in truth.iter().enumerate() {
        for (t, (a, b)) in fit.coefficients[row][0].iter().zip(c).enumerate() {
            assert!((a - b).abs() < 1e-8, "row {row} term {t}: {a} vs {b}");
        }
    }
    assert!(fit.overall.max_rel < 1e-9, "{}", fit.overall.max_rel);
}

/// R.T. Jones approximated Wagner's function by φ(s) = 1 - 0.165 e^{-0.0455 s} - 0.335 e^{-0.3 s},
/// i.e. C(k) ≈ 1 - 0.165 ik/(ik + 0.0455) - 0.335 ik/(ik + 0.3) over all k (C(∞) = 0.5 exactly,
/// no apparent-mass term). A fit with his lags over a wide k range and A2 = 0 gives his numbers.
#[test]
fn theodorsen_with_jones_lags_gives_the_wagner_coefficients() {
    let wide: Vec<f64> = (0..=200).map(|i| 0.05 * i as f64).collect();
    let s = RfaSettings {
        drop_a2: true,
        ..settings(&[0.0455, 0.3])
    };
    let fit = rfa::fit(&one_entry(&wide, theodorsen), &s).unwrap();
    let c = &fit.coefficients[0][0];
    println!(
        "C(k), k in [0, 10], Jones's lags, A2 = 0: A0..A4 = {c:?}, max rel error {:.4}",
        fit.overall.max_rel
    );
    assert!((c[0] - 1.0).abs() < 1e-8, "exact at k = 0: {}", c[0]);
    assert!(c[1].abs() < 0.01, "A1 {}", c[1]);
    assert!((c[3] + 0.165).abs() < 0.005, "{}", c[3]);
    assert!((c[4] + 0.335).abs() < 0.005, "{}", c[4]);
    // Over k in [0, 2] with A2 free the fit trades the high-k limit for the range: still near.
    let k: Vec<f64> = (0..=40).map(|i| 0.05 * i as f64).collect();
    let samples = one_entry(&k, theodorsen);
    let fit = rfa::fit(&samples, &settings(&[0.0455, 0.3])).unwrap();
    let c = &fit.coefficients[0][0];
    println!(
        "C(k), k in [0, 2], Jones's lags: A0..A4 = {c:?}, max rel error {:.4}",
        fit.overall.max_rel
    );
    assert!(
        (c[3] + 0.165).abs() < 0.03 && (c[4] + 0.335).abs() < 0.03,
        "{c:?}"
    );
    // The error falls as lags are added (nested lag sets).
    let sets: [&[f64]; 4] = [
        &[0.1],
        &[0.0455, 0.3],
        &[0.0455, 0.3, 1.0],
        &[0.02, 0.0455, 0.3, 1.0],
    ];
    let errors: Vec<f64> = sets
        .iter()
        .map(|l| rfa::fit(&samples, &settings(l)).unwrap().overall.rms_rel)
        .collect();
    println!("rms rel error with 1..4 lags: {errors:?}");
    for w in errors.windows(2) {
        assert!(w[1] < w[0], "{errors:?}");
    }
    // And with the default rule for 1..4 lags.
    let errors: Vec<f64> = (1..=4)
        .map(|n| {
            let s = RfaSettings {
                lags: LagChoice::Count(n),
                ..Default::default()
            };
            rfa::fit(&samples, &s).unwrap().overall.max_rel
        })
        .collect();
    println!("max rel error with 1..4 default lags: {errors:?}");
    for w in errors.windows(2) {
        assert!(w[1] < w[0], "{errors:?}");
    }
}

#[test]
fn optimize_lags_reduces_the_error_and_reports_it() {
    let k: Vec<f64> = (0..=40).map(|i| 0.05 * i as f64).collect();
    let samples = one_entry(&k, theodorsen);
    let s = RfaSettings {
        lags: LagChoice::Count(2),
        optimize_lags: true,
        ..Default::default()
    };
    let fit = rfa::fit(&samples, &s).unwrap();
    let o = &fit.optimizations[0];
    println!(
        "optimize_lags on C(k): lags {:?} -> {:?}, max rel {:.5} -> {:.5}, objective {:.3e} -> {:.3e}, {} evaluations",
        o.initial_lags,
        o.lags,
        o.max_rel_before,
        o.max_rel_after,
        o.objective_before,
        o.objective_after,
        o.evaluations
    );
    assert!(o.objective_after < 0.5 * o.objective_before);
    assert!((fit.overall.max_rel - o.max_rel_after).abs() < 1e-12);
    assert_eq!(fit.lags, o.lags);
}

/// An entry weight scales that entry's share of the total error the lag search minimises
/// (squared), and relative weighting divides by the entry's size.
#[test]
fn entry_weights_and_weighting_enter_the_objective() {
    let k: Vec<f64> = (0..=20).map(|i| 0.1 * i as f64).collect();
    let samples = one_entry(&k, |k| theodorsen(k) * 3.0);
    let base = RfaSettings {
        lags: LagChoice::Count(2),
        optimize_lags: true,
        ..Default::default()
    };
    let objective =
        |s: &RfaSettings| rfa::fit(&samples, s).unwrap().optimizations[0].objective_before;
    let plain = objective(&base);
    let weighted = objective(&RfaSettings {
        entry_weights: vec![rfa::settings::EntryWeight {
            row: "r".into(),
            column: "c".into(),
            weight: 2.0,
        }],
        ..base.clone()
    });
    let absolute = objective(&RfaSettings {
        weighting: rfa::Weighting::Absolute,
        ..base.clone()
    });
    assert!(
        (weighted / plain - 4.0).abs() < 1e-9,
        "{weighted} vs {plain}"
    );
    assert!(
        (absolute / plain - 9.0).abs() < 1e-9,
        "{absolute} vs {plain}: scale 3"
    );
}

#[test]
fn exact_at_zero_and_drop_a2_hold() {
    let k: Vec<f64> = (0..=30).map(|i| 0.05 * i as f64).collect();
    // Data no Roger form reproduces: the fit has to compromise somewhere.
    let f = |k: f64| {
        theodorsen(k) * Complex64::from_polar(1.0, -1.3 * k) + Complex64::new(0.3 * k * k, 0.0)
    };
    let samples = one_entry(&k, f);
    let s = RfaSettings {
        drop_a2: true,
        exact_at_k: Some(0.5),
        ..settings(&[0.1, 0.5])
    };
    let fit = rfa::fit(&samples, &s).unwrap();
    let c = &fit.coefficients[0][0];
    assert_eq!(c[2], 0.0, "A2 = 0 exactly");
    let q0 = f(0.0);
    assert!(
        (c[0] - q0.re).abs() < 1e-9,
        "A0 = Q(0): {} vs {}",
        c[0],
        q0.re
    );
    let at = fit.evaluate(0.5)[0][0];
    assert!(
        (at - f(0.5)).norm() < 1e-8,
        "exact at k = 0.5: {at} vs {}",
        f(0.5)
    );
    assert!(
        fit.overall.max_rel > 1e-4,
        "the data are not representable, so the fit errs elsewhere"
    );
    // Without the constraint A0 drifts.
    let free = RfaSettings {
        exact_at_zero: false,
        ..settings(&[0.1, 0.5])
    };
    let fit = rfa::fit(&samples, &free).unwrap();
    assert!((fit.coefficients[0][0][0] - q0.re).abs() > 1e-6);
}

/// The AR 2 rectangular wing (4 x 4 elements per half, mirrored), heave and pitch about
/// mid-chord, k in [0, 1.5] (the default sampling cut at 1.5), 4 lags.
#[test]
fn rigid_pitch_heave_wing_fits_within_two_percent_with_four_lags() {
    let s = parse(&pitch_heave_wing().text(), Path::new("pitch_heave.toml")).unwrap();
    let k = [0.0, 0.01, 0.03, 0.06, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5];
    let table = gaf::sample(&s.model, &k, &Silent);
    let samples = Samples::from_gaf(&table);
    let report = |what: &str, fit: &rfa::Fit| {
        println!(
            "rigid AR 2 wing, {what} lags {:.4?}, k in [0, 1.5]: max rel {:.3} %, rms rel {:.3} %",
            fit.lags,
            100.0 * fit.overall.max_rel,
            100.0 * fit.overall.rms_rel
        );
    };
    let default = rfa::fit(&samples, &RfaSettings::default()).unwrap();
    report("default (Karpel rule)", &default);
    assert_eq!(default.lags.len(), 4);
    assert!(default.overall.max_rel < 0.03);
    let roger = rfa::fit(
        &samples,
        &RfaSettings {
            lag_rule: rfa::LagRule::Roger,
            ..Default::default()
        },
    )
    .unwrap();
    report("Roger rule", &roger);
    assert!(roger.overall.max_rel < 0.02);
    let optimized = rfa::fit(
        &samples,
        &RfaSettings {
            optimize_lags: true,
            ..Default::default()
        },
    )
    .unwrap();
    report("optimized", &optimized);
    assert_eq!(optimized.lags.len(), 4);
    assert!(optimized.overall.max_rel < 0.02);
    assert!(optimized.overall.max_rel < default.overall.max_rel);
    assert!(optimized.warnings.is_empty(), "{:?}", optimized.warnings);
}

#[test]
fn heave_and_pitch_rows_are_the_half_wings_lift_and_moment() {
    let s = parse(&pitch_heave_wing().text(), Path::new("pitch_heave.toml")).unwrap();
    let area = s.model.mesh.total_area();
    let layout = gaf::GafLayout::new(&s.model);
    assert_eq!(
        layout.row_names(),
        [
            "heave",
            "pitch",
            "lift",
            "pitching_moment",
            "root_bending_moment",
            "root_shear"
        ]
    );
    for k in [0.0, 0.3, 1.2] {
        let r = s.model.solve(k);
        let q = layout.evaluate(&r);
        for j in 0..2 {
            // The modelled half of the mirrored wing (src/aero/gaf.rs): half of the whole
            // wing's CL S and CM S b of `doublet aero`.
            let (cl, cm) = (0.5 * r.loads[j].cl * area, 0.5 * r.loads[j].cm * area);
            let tol = 1e-12 * cl.norm().max(1.0);
            assert!(
                (q[0][j] - cl).norm() < tol,
                "k {k} column {j}: heave row {} vs CL S {cl}",
                q[0][j]
            );
            assert!(
                (q[1][j] - cm).norm() < tol,
                "pitch row {} vs CM S {cm}",
                q[1][j]
            );
            assert!((q[2][j] - cl).norm() < tol && (q[3][j] - cm).norm() < tol);
        }
    }
}

// ---- Bad input ---------------------------------------------------------------------------

/// The error of [`pitch_heave_wing`] with the `[rfa]` table `rfa`.
fn scenario_error(rfa: &str) -> String {
    let text = pitch_heave_wing().add_table("rfa", rfa).text();
    match parse(&text, Path::new("cases/bad_fit.toml")) {
        Ok(_) => panic!("expected an error for [rfa] {rfa}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_rfa_tables_are_clear_errors() {
    for (rfa, key, says) in [
        ("k = [0.0, 0.5, 1.0]\nn_lags = 4", "rfa.k", "unknowns"),
        ("lags = [0.1, 0.0]", "rfa.lags", "> 0"),
        ("lags = [0.1, -0.3]", "rfa.lags", "> 0"),
        ("lags = [0.2, 0.2]", "rfa.lags", "distinct"),
        ("k = [0.1, 0.2, 0.5, 0.8, 1.0]", "rfa.k", "k = 0"),
        ("k = [0.0, 0.1, 0.1, 0.5]", "rfa.k", "twice"),
        ("n_lags = 40", "rfa.n_lags", "0 to 16"),
        ("lags = [0.1]\nn_lags = 1", "rfa.n_lags", "either"),
        ("gust_n_lags = 3", "rfa.gust_n_lags", "no gust mode"),
        ("exact_at_k = 0.25", "rfa.exact_at_k", "allowed"),
        ("lag_rule = \"fancy\"", "rfa.lag_rule", "karpel"),
        ("weighting = \"loud\"", "rfa.weighting", "relative"),
        (
            "k_weights = [1.0, 2.0]",
            "rfa.k_weights",
            "one weight per k",
        ),
        (
            "[[entry_weight]]\nrow = \"lift\"\ncolumn = \"nose\"\nweight = 2.0",
            "rfa.entry_weight[0].column",
            "heave",
        ),
    ] {
        let message = scenario_error(rfa);
        assert!(message.starts_with("cases/bad_fit.toml: "), "{message}");
        assert!(
            message.contains(&format!("`{key}`")),
            "[rfa] {rfa}: {message}"
        );
        assert!(message.contains(says), "[rfa] {rfa}: {message}");
    }
    let message = scenario_error("n_lag = 4");
    assert!(message.contains("n_lag"), "{message}");
}

#[test]
fn the_library_checks_its_input_too() {
    let k = [0.0, 0.5, 1.0];
    let samples = one_entry(&k, theodorsen);
    // 5 equations, 6 unknowns.
    match rfa::fit(&samples, &settings(&[0.1, 0.3, 0.9])) {
        Err(RfaError::Settings(e)) => assert_eq!(e.key, "rfa.k"),
        other => panic!("{other:?}"),
    }
    let mut nan = one_entry(&doublet::rfa::settings::DEFAULT_K, theodorsen);
    nan.q[3][0][0] = Complex64::new(f64::NAN, 0.0);
    let e = rfa::fit(&nan, &RfaSettings::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("not finite") && e.contains("`r`"), "{e}");
    let e = RfaError::Solver {
        row: "heave".into(),
        column: "gust".into(),
        k_min: 0.0,
        k_max: 2.0,
        lags: vec![0.1],
        reason: "solver status MaxIterations (not Solved)".into(),
    };
    let m = e.to_string();
    assert!(
        m.contains("row `heave`, column `gust`")
            && m.contains("[0, 2]")
            && m.contains("MaxIterations"),
        "{m}"
    );
}

// ---- The command line contract -----------------------------------------------------------

/// The contract's wing: [`Scenario::ar2_wing`] on 5 x 4 elements per half, the modes pitch,
/// heave, flap and gust, and 4 lags over 8 values of k.
fn contract() -> Scenario {
    Scenario::ar2_wing()
        .remove("name")
        .set("surface[0].nspan", 4)
        .modes(&["pitch", "heave", "flap", "gust"])
        .set("rfa.k", vec![0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0])
        .remove("rfa.optimize_lags")
}

fn run_fit(case: Scenario, name: &str) -> Value {
    let dir = std::env::temp_dir().join(format!("doublet_rfa_{}_{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = case.named(name).write(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_doublet"))
        .args(["fit", file.to_str().unwrap(), "--json", "--out"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("one JSON object on stdout");
    assert!(dir.join("out/fit.json").exists());
    assert!(dir.join("out/fit_heave_gust.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
    v
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Rebuilds Q̃(ik) from the printed terms and lags and recomputes max_rel by the documented rule.
fn rebuilt_max_rel(v: &Value) -> f64 {
    let rows = v["rows"].as_array().unwrap().len();
    let columns: Vec<&str> = v["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    let gust_columns: Vec<&str> = v["gust_columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    let lags = numbers(&v["lags"]);
    let term = |t: &Value, i: usize, j: usize| t[i][j].as_f64().unwrap();
    let samples = v["samples"].as_array().unwrap();
    let q = |l: usize, i: usize, j: usize| {
        let c = &samples[l]["Q"][i][j];
        Complex64::new(c[0].as_f64().unwrap(), c[1].as_f64().unwrap())
    };
    let n_columns = columns.len();
    let global = (0..samples.len())
        .flat_map(|l| (0..rows).flat_map(move |i| (0..n_columns).map(move |j| (l, i, j))))
        .map(|(l, i, j)| q(l, i, j).norm())
        .fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for i in 0..rows {
        for j in 0..columns.len() {
            let own = v.get("gust_lags").is_some() && gust_columns.contains(&columns[j]);
            let (terms, lags, jj) = if own {
                let g = gust_columns.iter().position(|c| *c == columns[j]).unwrap();
                (&v["gust_terms"], numbers(&v["gust_lags"]), g)
            } else {
                (&v["terms"], lags.clone(), j)
            };
            let c: Vec<f64> = terms
                .as_array()
                .unwrap()
                .iter()
                .map(|t| term(t, i, jj))
                .collect();
            let scale = (0..samples.len())
                .map(|l| q(l, i, j).norm())
                .fold(0.0, f64::max)
                .max(1e-12 * global);
            for (l, s) in samples.iter().enumerate() {
                let k = s["k"].as_f64().unwrap();
                worst = worst.max((roger(k, &lags, &c) - q(l, i, j)).norm() / scale);
            }
        }
    }
    worst
}

#[test]
fn fit_json_contract_and_rebuilt_error() {
    let v = run_fit(contract(), "contract");
    for key in ["k", "lags", "rows", "columns", "terms", "samples", "error"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let (rows, columns) = (
        v["rows"].as_array().unwrap().len(),
        v["columns"].as_array().unwrap().len(),
    );
    assert_eq!(columns, 4);
    assert_eq!(
        rows,
        3 + 5,
        "3 mode rows, lift, moment, root bending, hinge, root shear"
    );
    let terms = v["terms"].as_array().unwrap();
    assert_eq!(terms.len(), 3 + v["lags"].as_array().unwrap().len());
    for t in terms {
        let t = t.as_array().unwrap();
        assert_eq!(t.len(), rows);
        assert!(t.iter().all(|r| r.as_array().unwrap().len() == columns));
    }
    assert_eq!(v["samples"].as_array().unwrap().len(), 8);
    let max_rel = v["error"]["max_rel"].as_f64().unwrap();
    let rebuilt = rebuilt_max_rel(&v);
    println!(
        "contract wing, 4 lags: max rel {max_rel:.6}, rebuilt {rebuilt:.6}, gust {}",
        v["error"]["gust"]["max_rel"]
    );
    assert!((rebuilt - max_rel).abs() < 1e-9, "{rebuilt} vs {max_rel}");
    assert!(v.get("gust_lags").is_none());
}

#[test]
fn separate_gust_lags_are_reported_and_rebuilt() {
    let case = contract()
        .insert("rfa.gust_n_lags", 2)
        .insert("rfa.exact_at_k", 0.5)
        .insert("rfa.drop_a2", true);
    let v = run_fit(case, "gust");
    assert_eq!(v["gust_lags"].as_array().unwrap().len(), 2);
    let g = v["gust_terms"].as_array().unwrap();
    assert_eq!(g.len(), 5);
    assert!(g.iter().all(|t| {
        t.as_array()
            .unwrap()
            .iter()
            .all(|r| r.as_array().unwrap().len() == 1)
    }));
    // A2 dropped: all zero.
    assert!(
        v["terms"][2]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(numbers)
            .all(|x| x == 0.0)
    );
    let max_rel = v["error"]["max_rel"].as_f64().unwrap();
    assert!((rebuilt_max_rel(&v) - max_rel).abs() < 1e-9);
    assert!(v["error"]["gust"]["max_rel"].is_number());
}
