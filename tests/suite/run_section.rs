//! `doublet run` on the `section` structure: the logged model reproduces the logged outputs,
//! the zero-order-hold integration converges like RK4 towards it, a control step settles on
//! the static aeroelastic solution, and bad input gives clear errors.

use std::path::Path;
use std::process::Command;
use std::sync::atomic::AtomicBool;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use doublet::aero::gaf::GafLayout;
use doublet::input::{InputError, parse};
use doublet::output::run::write_files;
use doublet::pipeline::inputs_at;
use doublet::progress::Silent;
use doublet::sim::integrate::{rk4_step, zero_order_hold};

use crate::common;
use crate::common::Scenario;

/// A small BACT-like section ([`Scenario::bact_section`]: 4 x 8 elements per half wing) with the
/// flap over the outer half span, 3 lags, the cg at 0.21 m, damping ratios `zeta` and no
/// [simulation] or [gust].
fn section(zeta: f64) -> Scenario {
    Scenario::bact_section()
        .set("name", "test_section")
        .set("control_surface[0].span", vec![0.5, 1.0])
        .set("rfa.n_lags", 3)
        .set("structure.cg_x", 0.21)
        .set("structure.plunge_damping_ratio", zeta)
        .set("structure.pitch_damping_ratio", zeta)
        .remove("simulation")
        .remove("gust")
}

/// The section of the tests: 2 % damping, a 0.6 s run, a 1-cos gust and a flap doublet.
fn gust_section() -> Scenario {
    section(0.02)
        .add_table(
            "simulation",
            "duration = 0.6\ntime_step = 0.0005\ngust_start_time = 0.02",
        )
        .add_table(
            "gust",
            "kind = \"one_minus_cosine\"\ngradient = 9.0\namplitude = 10.0",
        )
        .push(
            "command",
            "surface = \"flap\"\nkind = \"doublet\"\namplitude = 0.02\nstart = 0.3\nwidth = 0.1",
        )
}

fn matrix(v: &serde_json::Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = serde_json::from_value(v.clone()).unwrap();
    let n = rows.len();
    let m = rows.first().map_or(0, Vec::len);
    DMatrix::from_fn(n, m, |i, j| rows[i][j])
}

fn names(v: &serde_json::Value) -> Vec<String> {
    serde_json::from_value(v.clone()).unwrap()
}

/// The CLI's files: integrating model.json with an independent RK4 (10 substeps per logged
/// step, the logged input held over each step as the log says) reproduces every logged
/// output. RK4's local error is ~(λ h)⁵/120 with |λ h| <= 0.06 here (the fastest lag pole,
/// (U/b) β ≈ 1000 1/s, times h = 5e-5 s), so 1e-6 of each output's peak is a safe bound.
fn check_consistency(tag: &str, text: &str, samples: usize, files: &[(&str, &str)]) {
    let dir = common::temp_dir("run", tag);
    let file = dir.join("case.toml");
    std::fs::write(&file, text).unwrap();
    for (name, content) in files {
        std::fs::write(dir.join(name), content).unwrap();
    }
    let out = dir.join("out");
    common::doublet_ok([
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let model: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("model.json")).unwrap()).unwrap();
    for key in ["A", "B", "C", "D", "states", "inputs", "outputs", "units"] {
        assert!(model.get(key).is_some(), "model.json lacks {key}");
    }
    let (a, b, c, d) = (
        matrix(&model["A"]),
        matrix(&model["B"]),
        matrix(&model["C"]),
        matrix(&model["D"]),
    );
    let (states, inputs, outputs) = (
        names(&model["states"]),
        names(&model["inputs"]),
        names(&model["outputs"]),
    );
    assert_eq!(a.nrows(), states.len());
    assert_eq!(b.ncols(), inputs.len());
    assert_eq!(c.nrows(), outputs.len());
    for n in states.iter().chain(&inputs).chain(&outputs) {
        assert!(model["units"].get(n).is_some(), "no unit for {n}");
    }
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "time");
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let in_cols: Vec<usize> = inputs.iter().map(|n| col(n)).collect();
    let out_cols: Vec<usize> = outputs.iter().map(|n| col(n)).collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), samples);
    let peak: Vec<f64> = out_cols
        .iter()
        .map(|&j| rows.iter().map(|r| r[j].abs()).fold(0.0, f64::max))
        .collect();
    assert!(
        peak[col("lift") - 1 - inputs.len()] > 100.0,
        "the gust lifts"
    );
    let mut x = DVector::<f64>::zeros(states.len());
    let mut worst = 0.0f64;
    for (i, r) in rows.iter().enumerate() {
        let u = DVector::from_iterator(inputs.len(), in_cols.iter().map(|&j| r[j]));
        let y = &c * &x + &d * &u;
        for (o, &j) in out_cols.iter().enumerate() {
            let err = (y[o] - r[j]).abs() / (peak[o] + 1e-300);
            worst = worst.max(if peak[o] > 0.0 { err } else { 0.0 });
        }
        if i + 1 < rows.len() {
            let h = (rows[i + 1][0] - r[0]) / 10.0;
            for _ in 0..10 {
                x = rk4_step(&a, &b, &x, &u, h);
            }
        }
    }
    eprintln!("{tag}: model.json vs timeseries.csv: worst output error {worst:e} of its peak");
    assert!(worst < 1e-6, "worst output error {worst:e} of its peak");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for n in &outputs {
        assert!(
            summary["peaks"][n]["time_of_max_abs"].is_number(),
            "no peak of {n}"
        );
    }
    assert_eq!(summary["simulation"]["interrupted"], false);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn model_json_reproduces_the_timeseries() {
    check_consistency("consistency", &gust_section().text(), 1201, &[]);
}

/// The same with a first-order actuator (no δ'' term) and a ramped sharp-edged gust.
#[test]
fn first_order_actuator_and_sharp_gust_are_consistent() {
    let text = gust_section()
        .set("actuator[0].order", 1)
        .remove("actuator[0].damping")
        .remove("gust")
        .add_table(
            "gust",
            "kind = \"sharp_edged\"\namplitude = 5.0\nramp = 0.5",
        )
        .text();
    assert!(text.contains("sharp_edged") && text.contains("order = 1"));
    check_consistency("first_order", &text, 1201, &[]);
}

/// Continuous Dryden turbulence: the filter states and the white-noise input in model.json
/// reproduce the log too, and the filtered gust velocity is an output.
#[test]
fn dryden_turbulence_is_consistent() {
    let text = gust_section()
        .remove("gust")
        .add_table(
            "gust",
            "kind = \"dryden\"\nintensity = 3.0\nscale = 50.0\nseed = 7",
        )
        .text();
    assert!(text.contains("dryden"));
    check_consistency("dryden", &text, 1201, &[]);
    let s = parse(&text, Path::new("case.toml")).unwrap();
    let result = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    let m = &result.model;
    assert_eq!(m.inputs[0].name, "turbulence.noise");
    assert!(m.states.iter().any(|x| x.name == "turbulence.2"));
    let w = m.output_index("gust.w").unwrap();
    let rms = (result.outputs.iter().map(|y| y[w] * y[w]).sum::<f64>()
        / result.outputs.len() as f64)
        .sqrt();
    eprintln!("dryden: gust.w rms over 0.6 s = {rms} m/s (sigma 3, L/U = 0.51 s)");
    assert!(rms > 0.3 && rms < 10.0, "{rms}");
}

/// Closed loop: pitch rate fed back to the flap (trailing edge down for nose-up rate, a
/// nose-down moment) damps the pitch mode, and the log, whose command column holds the fed
/// K y, is still reproduced by the open-loop model.json.
#[test]
fn pitch_rate_feedback_damps_and_stays_consistent() {
    let gains = r#"{"inputs": ["command.flap"], "outputs": ["pitch_rate"], "K": [[0.05]]}"#;
    let text = gust_section()
        .add_table("feedback", "gain_file = \"gains.json\"")
        .text();
    check_consistency("feedback", &text, 1201, &[("gains.json", gains)]);
    let dir = common::temp_dir("run", "feedback_margin");
    std::fs::write(dir.join("gains.json"), gains).unwrap();
    let file = dir.join("case.toml");
    let s = parse(&text, &file).unwrap();
    let result = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    let closed = result.closed_loop_max_real_eigenvalue.unwrap();
    eprintln!(
        "pitch-rate feedback: largest eigenvalue real part {} open, {closed} closed",
        result.max_real_eigenvalue
    );
    assert!(closed < result.max_real_eigenvalue);
    // A gain on an output with command feedthrough is refused.
    std::fs::write(
        dir.join("gains.json"),
        r#"{"inputs": ["command.flap"], "outputs": ["lift"], "K": [[0.001]]}"#,
    )
    .unwrap();
    let s = parse(&text, &file).unwrap();
    let e = s
        .simulate(None, &Silent, &AtomicBool::new(false))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("algebraic loop"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A stop request (what Ctrl-C sets) ends the loop and the files are still complete: here
/// set before the first step, so one sample is kept.
#[test]
fn a_stopped_run_still_writes_complete_files() {
    let s = parse(&gust_section().text(), Path::new("case.toml")).unwrap();
    let result = s.simulate(None, &Silent, &AtomicBool::new(true)).unwrap();
    assert!(result.interrupted);
    assert_eq!(result.times.len(), 1);
    let dir = common::temp_dir("run", "stopped");
    write_files(&dir, &s, &result).unwrap();
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    assert_eq!(csv.lines().count(), 2);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["simulation"]["interrupted"], true);
    assert!(summary["warnings"].to_string().contains("interrupted"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The exact ZOH step against RK4 on the same held inputs: RK4's error falls like h⁴ as its
/// step is halved, towards the ZOH answer.
#[test]
fn zero_order_hold_is_the_limit_of_rk4() {
    let s = parse(&gust_section().text(), Path::new("case.toml")).unwrap();
    let (plant, setup) = s.run_setup("run").unwrap();
    let (model, _) = s.build_model(&Silent).unwrap();
    let dt = setup.time_step;
    let zoh = zero_order_hold(&model.a, &model.b, dt);
    let steps = 400;
    let mut x = DVector::<f64>::zeros(model.states.len());
    for k in 0..steps {
        x = zoh.step(&x, &inputs_at(plant, setup, k as f64 * dt));
    }
    let mut errors = Vec::new();
    for sub in [2usize, 4, 8] {
        let mut y = DVector::<f64>::zeros(model.states.len());
        for k in 0..steps {
            let u = inputs_at(plant, setup, k as f64 * dt);
            for _ in 0..sub {
                y = rk4_step(&model.a, &model.b, &y, &u, dt / sub as f64);
            }
        }
        errors.push((&y - &x).amax() / x.amax());
    }
    eprintln!("RK4 (dt/2, dt/4, dt/8) vs ZOH, max state error / max state: {errors:?}");
    // 2^4 = 16 per halving in the asymptotic range.
    assert!(errors[0] / errors[1] > 10.0, "{errors:?}");
    assert!(errors[1] / errors[2] > 12.0, "{errors:?}");
    assert!(errors[2] < 1e-6, "{errors:?}");
}

/// A flap step of δ0 settles on the static aeroelastic solution
/// q = (K - q∞ b³ Tᵀ Q_ss(0) T)⁻¹ q∞ b³ Tᵀ Q_sδ(0) δ0, with Q(0) from a steady DPM solution and
/// K from the section's frequencies, both formed here independently of the state space.
#[test]
fn a_control_step_settles_on_the_static_solution() {
    let delta0 = 0.01;
    let case = section(0.6)
        .add_table("simulation", "duration = 3.0\ntime_step = 0.001")
        .push(
            "command",
            &format!("surface = \"flap\"\nkind = \"step\"\namplitude = {delta0}\nstart = 0.0"),
        );
    let s = parse(&case.text(), Path::new("case.toml")).unwrap();
    let result = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    let last = result.outputs.last().unwrap();
    let out = |n: &str| last[result.model.output_index(n).unwrap()];

    // Independent static solution.
    let b = 0.2032;
    let q_dyn = 0.5 * 0.909 * 98.6f64.powi(2);
    let qb3 = q_dyn * b * b * b;
    let r0 = s.model.solve(0.0);
    let q0: Vec<Vec<Complex64>> = GafLayout::new(&s.model).evaluate(&r0);
    // Columns: plunge (h/b), pitch, flap, gust; rows: plunge, pitch, flap, lift, moment, ...
    let t = [1.0 / b, 1.0];
    let w = 2.0 * std::f64::consts::PI;
    let k = [88.0 * (3.33 * w).powi(2), 3.8 * (5.2 * w).powi(2)];
    let mut ks = DMatrix::<f64>::zeros(2, 2);
    let mut f = DVector::<f64>::zeros(2);
    for i in 0..2 {
        ks[(i, i)] = k[i];
        for j in 0..2 {
            ks[(i, j)] -= qb3 * t[i] * q0[i][j].re * t[j];
        }
        f[i] = qb3 * t[i] * q0[i][2].re * delta0;
    }
    let q = ks.lu().solve(&f).unwrap();
    let lift =
        q_dyn * b * b * (q0[3][0].re * t[0] * q[0] + q0[3][1].re * q[1] + q0[3][2].re * delta0);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    eprintln!(
        "static limit: plunge {:e} m (rel {:e}), pitch {:e} rad (rel {:e}), lift {:e} N (rel {:e})",
        q[0],
        rel(out("plunge"), q[0]),
        q[1],
        rel(out("pitch"), q[1]),
        lift,
        rel(out("lift"), lift)
    );
    assert!(
        rel(out("plunge"), q[0]) < 1e-5,
        "{} vs {}",
        out("plunge"),
        q[0]
    );
    assert!(
        rel(out("pitch"), q[1]) < 1e-5,
        "{} vs {}",
        out("pitch"),
        q[1]
    );
    assert!(rel(out("lift"), lift) < 1e-5, "{} vs {lift}", out("lift"));
    assert!(rel(out("flap.deflection"), delta0) < 1e-9);
    assert!(out("plunge_rate").abs() < 1e-9 && out("cg.acceleration").abs() < 1e-6);
}

fn error_of(text: &str) -> String {
    match parse(text, Path::new("case.toml")) {
        Ok(_) => panic!("expected an error"),
        Err(e @ InputError::Invalid { .. }) | Err(e @ InputError::Syntax { .. }) => e.to_string(),
        Err(e) => panic!("unexpected {e}"),
    }
}

/// The section with 2 % damping and a run of `duration` in steps of `step` (TOML numbers).
fn sim(duration: &str, step: &str) -> Scenario {
    section(0.02).add_table(
        "simulation",
        &format!("duration = {duration}\ntime_step = {step}"),
    )
}

#[test]
fn bad_input_is_named() {
    let cases: Vec<(Scenario, &str, &str)> = vec![
        (sim("-1.0", "0.001"), "`simulation.duration`", "> 0"),
        (sim("1.0", "0.0"), "`simulation.time_step`", "> 0"),
        (sim("1.0", "-0.001"), "`simulation.time_step`", "> 0"),
        (sim("1.0", "2.0"), "`simulation.time_step`", "exceeds"),
        (sim("1.0", "1e-9"), "`simulation.time_step`", "at most"),
        (
            sim("1.0", "0.001").set("flow.mach", 1.2),
            "`flow.mach`",
            "subsonic",
        ),
        (
            sim("1.0", "0.001").remove("structure.mass"),
            "`structure.mass`",
            "missing field `mass`",
        ),
        (
            sim("1.0", "0.001").set("structure.kind", "sectoin"),
            "`structure.kind`",
            "allowed: section",
        ),
        (
            sim("1.0", "0.001").insert("structure.spring", 1),
            "`structure.spring`",
            "unknown field",
        ),
        (
            sim("1.0", "0.001").set("flight.density", -1.0),
            "`flight.density`",
            "> 0",
        ),
        (
            sim("1.0", "0.001").push(
                "command",
                "surface = \"aileron\"\nkind = \"step\"\namplitude = 0.1",
            ),
            "`command[0].surface`",
            "allowed: `flap`",
        ),
        (
            sim("1.0", "0.001").set("actuator[0].order", 3),
            "`actuator[0].order`",
            "1 or 2",
        ),
    ];
    for (case, key, words) in cases {
        let message = error_of(&case.text());
        assert!(message.contains("case.toml"), "file not named: {message}");
        assert!(message.contains(key), "{key} not named: {message}");
        assert!(message.contains(words), "`{words}` missing: {message}");
    }
    // Without [simulation] the file is a fit / flutter case; `doublet run` names the table.
    let s = parse(&section(0.02).text(), Path::new("case.toml")).unwrap();
    let message = s.run_setup("run").unwrap_err().to_string();
    for words in ["case.toml", "`simulation`", "missing", "doublet run"] {
        assert!(message.contains(words), "`{words}` missing: {message}");
    }
    // A run table without a structure.
    let message = error_of(&gust_section().remove("structure").text());
    assert!(message.contains("[structure]"), "{message}");
}

/// The CLI reports a bad scenario on stderr with a failure exit code.
#[test]
fn the_cli_rejects_a_bad_scenario() {
    let dir = common::temp_dir("run", "bad");
    let file = dir.join("case.toml");
    std::fs::write(&file, sim("1.0", "0.0").text()).unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_doublet"))
        .args([
            "run",
            file.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.contains("simulation.time_step"), "{err}");
    assert!(!dir.join("model.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The realisation against the frequency domain: the state space's response of `lift` and
/// `pitch` to a flap command at s = iω equals the aeroelastic equations solved with the
/// fitted Q̃(ik) directly, [−ω² M + iω C + K − q∞ b³ Tᵀ Q̃_ss T] q = q∞ b³ Tᵀ Q̃_sδ δ,
/// δ = ω_a²/(ω_a² − ω² + 2iζω_aω) u: this checks the lag states, the A1/A2 terms and the
/// mass-matrix rearrangement of `statespace::assemble` at once.
#[test]
fn the_state_space_matches_the_fitted_frequency_response() {
    let s = parse(&gust_section().text(), Path::new("case.toml")).unwrap();
    let (plant, setup) = s.run_setup("run").unwrap();
    let (model, fit) = s.build_model(&Silent).unwrap();
    let (b, u): (f64, f64) = (0.2032, setup.flight.airspeed);
    let qb3 = setup.flight.dynamic_pressure() * b.powi(3);
    let st = &plant.structure;
    let t = [1.0 / b, 1.0];
    let command = model
        .inputs
        .iter()
        .position(|i| i.name == "command.flap")
        .unwrap();
    let j = Complex64::new(0.0, 1.0);
    for f_hz in [0.5, 3.0, 4.5, 12.0] {
        let w = 2.0 * std::f64::consts::PI * f_hz;
        let k = w * b / u;
        let q = fit.evaluate(k);
        // State space: C (iω - A)⁻¹ B + D on the command column.
        let n = model.states.len();
        let a_c = DMatrix::from_fn(n, n, |r, c| {
            let d = if r == c {
                j * w
            } else {
                Complex64::new(0.0, 0.0)
            };
            d - model.a[(r, c)]
        });
        let b_c = DMatrix::from_fn(n, 1, |r, _| Complex64::new(model.b[(r, command)], 0.0));
        let x = a_c.lu().solve(&b_c).unwrap();
        let response = |name: &str| {
            let o = model.output_index(name).unwrap();
            (0..n)
                .map(|c| x[(c, 0)] * model.c[(o, c)])
                .sum::<Complex64>()
                + model.d[(o, command)]
        };
        // Frequency domain, independently.
        let (wa, za) = (2.0 * std::f64::consts::PI * 30.0, 0.7);
        let delta = wa * wa / (wa * wa - w * w + 2.0 * j * za * wa * w);
        let mut z = DMatrix::<Complex64>::zeros(2, 2);
        let mut f = DMatrix::<Complex64>::zeros(2, 1);
        for r in 0..2 {
            for c in 0..2 {
                z[(r, c)] =
                    -w * w * st.mass[(r, c)] + j * w * st.damping[(r, c)] + st.stiffness[(r, c)]
                        - qb3 * t[r] * q[r][c] * t[c];
            }
            f[(r, 0)] = qb3 * t[r] * q[r][2] * delta;
        }
        let qs = z.lu().solve(&f).unwrap();
        let lift = setup.flight.dynamic_pressure()
            * b
            * b
            * (q[3][0] * t[0] * qs[(0, 0)] + q[3][1] * qs[(1, 0)] + q[3][2] * delta);
        let rel = |a: Complex64, b: Complex64| (a - b).norm() / b.norm();
        eprintln!(
            "{f_hz} Hz: pitch rel {:e}, lift rel {:e}",
            rel(response("pitch"), qs[(1, 0)]),
            rel(response("lift"), lift)
        );
        assert!(rel(response("pitch"), qs[(1, 0)]) < 1e-9, "{f_hz} Hz pitch");
        assert!(
            rel(response("plunge"), qs[(0, 0)]) < 1e-9,
            "{f_hz} Hz plunge"
        );
        assert!(rel(response("lift"), lift) < 1e-9, "{f_hz} Hz lift");
    }
}
