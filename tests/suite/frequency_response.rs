//! `doublet frf`: the direct route against the aeroelastic equations written out here, the
//! state-space route against the direct one, and the command's JSON and files.

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::DMatrix;
use num_complex::Complex64;

use doublet::aero::gaf::{self, GafLayout};
use doublet::input::parse;
use doublet::progress::Silent;

use crate::common::{Scenario, read_json, temp_dir};

const FREQUENCY_RESPONSE: &str = r#"
frequencies_hz = [0.0, 0.5, 1.0, 2.0, 3.0, 3.5, 4.0, 4.5, 5.0, 6.0, 8.0, 12.0, 20.0, 30.0]
inputs = ["gust", "command.flap"]
outputs = ["plunge", "pitch", "lift", "root_bending_moment", "hinge_moment.flap", "flap.deflection"]
"#;

/// The bundled BACT section with a `[frequency_response]` table (`coarse`: the tests' 4 x 8
/// mesh).
fn case(coarse: bool) -> Scenario {
    let base = if coarse {
        Scenario::bact_section_with_flap()
    } else {
        Scenario::bundled("bact_section_gust").remove("frequency_response")
    };
    base.add_table("frequency_response", FREQUENCY_RESPONSE)
}

/// The direct route is the aeroelastic system with the DPM's Q(ik), written out here for the
/// pitch-plunge section (2 coordinates, the flap through its second-order actuator, the gust):
///
/// [-ω² M + iω C + K - q∞ b³ Tᵀ Q_ss T] q = q∞ b³ Tᵀ (Q_sf δ + Q_sg w/U),
/// δ = ω_a² / (ω_a² - ω² + 2iζ ω_a ω) u (second-order actuator), w = 1 or u = 1;
/// lift = q∞ b² Q_lift ξ, moments q∞ b³ Q ξ, ξ = [T q, δ, w/U].
///
/// Both solve a 2 x 2 complex system from the same Q, so they agree to round-off: asserted to
/// 1e-10 of each response's peak.
#[test]
fn direct_route_solves_the_aeroelastic_equations_written_out() {
    let s = parse(&case(true).text(), Path::new("frf.toml")).unwrap();
    let r = s.frequency_response(&Silent).unwrap();
    let plant = s.plant.as_ref().unwrap();
    let st = &plant.structure;
    let t = &plant.scales;
    let flight = s.flight.unwrap();
    let (b, u) = (s.semichord, flight.airspeed);
    let q_dyn = flight.dynamic_pressure();
    let layout = GafLayout::new(&s.model);
    let row = |n: &str| layout.row_names().iter().position(|r| r == n).unwrap();
    let col = |n: &str| layout.column_names().iter().position(|r| r == n).unwrap();
    let (flap, gust) = (col("flap"), col("gust"));
    let (w_a, zeta) = (2.0 * PI * 30.0, 0.7);
    let ks: Vec<f64> = r
        .frequencies_hz
        .iter()
        .map(|f| 2.0 * PI * f * b / u)
        .collect();
    assert_eq!(ks, r.reduced_frequencies);
    let table = gaf::sample(&s.model, &ks, &Silent);
    let j = Complex64::i();
    let mut worst = 0.0f64;
    for input in ["gust", "command.flap"] {
        let mut expected: Vec<Vec<Complex64>> = vec![Vec::new(); 6];
        for (n, f) in r.frequencies_hz.iter().enumerate() {
            let w = 2.0 * PI * f;
            let q = &table.samples[n].q;
            let (delta, xi_g) = if input == "gust" {
                (Complex64::new(0.0, 0.0), Complex64::new(1.0 / u, 0.0))
            } else {
                (
                    w_a * w_a / (w_a * w_a - w * w + 2.0 * j * zeta * w_a * w),
                    Complex64::new(0.0, 0.0),
                )
            };
            let mut z = DMatrix::<Complex64>::zeros(2, 2);
            let mut rhs = DMatrix::<Complex64>::zeros(2, 1);
            for a in 0..2 {
                for c in 0..2 {
                    z[(a, c)] = -w * w * st.mass[(a, c)]
                        + j * w * st.damping[(a, c)]
                        + st.stiffness[(a, c)]
                        - q_dyn * b.powi(3) * t[a] * q[a][c] * t[c];
                }
                rhs[(a, 0)] = q_dyn * b.powi(3) * t[a] * (q[a][flap] * delta + q[a][gust] * xi_g);
            }
            let x = z.lu().solve(&rhs).unwrap();
            let xi = [t[0] * x[(0, 0)], t[1] * x[(1, 0)], delta, xi_g];
            let load = |name: &str| -> Complex64 {
                let rr = row(name);
                (0..4).map(|c| q[rr][c] * xi[c]).sum()
            };
            expected[0].push(x[(0, 0)]);
            expected[1].push(x[(1, 0)]);
            expected[2].push(load("lift") * q_dyn * b * b);
            expected[3].push(load("root_bending_moment") * q_dyn * b.powi(3));
            expected[4].push(load("hinge_moment.flap") * q_dyn * b.powi(3));
            expected[5].push(delta);
        }
        let names = [
            "plunge",
            "pitch",
            "lift",
            "root_bending_moment",
            "hinge_moment.flap",
            "flap.deflection",
        ];
        for (o, name) in names.iter().enumerate() {
            let pair = r
                .responses
                .iter()
                .find(|p| p.input == input && &p.output == name)
                .unwrap();
            let peak = expected[o].iter().map(|v| v.norm()).fold(0.0, f64::max);
            if peak == 0.0 {
                assert!(
                    pair.direct.iter().all(|v| v.norm() == 0.0),
                    "{input} -> {name}"
                );
                continue;
            }
            let diff = pair
                .direct
                .iter()
                .zip(&expected[o])
                .map(|(a, e)| (a - e).norm())
                .fold(0.0, f64::max)
                / peak;
            worst = worst.max(diff);
            assert!(
                diff < 1e-10,
                "{input} -> {name}: direct route off by {diff:e} of the peak"
            );
        }
    }
    eprintln!("direct route vs the equations written out: {worst:.2e} of the peak at most");
    // Units: per m/s of gust, per rad of command.
    let unit = |i: &str, o: &str| {
        r.responses
            .iter()
            .find(|p| p.input == i && p.output == o)
            .unwrap()
            .unit
            .clone()
    };
    assert_eq!(unit("gust", "lift"), "N/(m/s)");
    assert_eq!(unit("command.flap", "root_bending_moment"), "(N m)/rad");
}

/// On the bundled mesh (8 x 20 per half wing, Roger fit with 4 lags over k <= 2) the state
/// space follows the direct solution within what the fit's error explains: the fit's worst
/// entry error is 0.9 %, and near the lightly damped resonances (2 % structural damping) a
/// GAF error δQ moves the response by about δQ / (2ζ) relative, so the bound is
/// max entry error / (2 ζ) = 0.009 / 0.04 ≈ 22 % at a resonance peak and the fit's own error
/// (~1 %) away from it. Asserted: the difference relative to the peak below 5 % for every pair
/// (measured in the test output), and below 2 % for the gust and flap to lift, whose peak is
/// not at a resonance.
#[test]
fn state_space_route_follows_the_direct_route_within_the_fit_error() {
    let s = parse(&case(false).text(), Path::new("frf.toml")).unwrap();
    let r = s.frequency_response(&Silent).unwrap();
    let fit_error = r.fit.overall.max_rel;
    for p in &r.responses {
        let d = p.max_rel_difference.unwrap();
        eprintln!(
            "{} -> {}: max rel difference {:.3} %",
            p.input,
            p.output,
            100.0 * d
        );
        assert!(d < 0.05, "{} -> {}: {d}", p.input, p.output);
        if p.output == "lift" {
            assert!(d < 0.02, "{} -> lift: {d}", p.input);
        }
    }
    eprintln!("fit max rel error {:.3} %", 100.0 * fit_error);
}

#[test]
fn frf_command_writes_the_contract() {
    let dir = temp_dir("frf", "contract");
    let file = case(true).named("frf_contract").write(&dir);
    let out = dir.join("out");
    let stdout = crate::common::doublet_ok([
        "frf".as_ref(),
        "--json".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
        file.as_os_str(),
    ]);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let frequencies = v["frequencies_hz"].as_array().unwrap();
    assert_eq!(frequencies.len(), 14);
    let responses = v["responses"].as_array().unwrap();
    assert_eq!(responses.len(), 2 * 6);
    for r in responses {
        for route in ["direct", "state_space"] {
            let values = r[route].as_array().unwrap();
            assert_eq!(values.len(), 14);
            assert!(values.iter().all(|x| x.as_array().unwrap().len() == 2));
        }
        assert!(r["max_rel_difference"].as_f64().unwrap() >= 0.0);
        let name = format!(
            "bode_{}_{}.svg",
            r["input"].as_str().unwrap(),
            r["output"].as_str().unwrap()
        );
        let svg = std::fs::read_to_string(out.join(&name)).unwrap();
        assert!(svg.starts_with("<svg"), "{name}");
    }
    assert_eq!(
        read_json(&out.join("frf.json"))["responses"],
        v["responses"]
    );
}

/// Bad `[frequency_response]` and `[turbulence]` input: each error names the file, the key and
/// what is allowed; frequencies beyond the fit's k range are a warning.
#[test]
fn bad_frequency_input_is_named() {
    let error = |table: &str, body: &str, edit: &dyn Fn(Scenario) -> Scenario| -> String {
        let text = edit(Scenario::bact_section_with_flap().add_table(table, body)).text();
        match parse(&text, Path::new("bad.toml")) {
            Err(e) => e.to_string(),
            Ok(case) => {
                let result = if table == "frequency_response" {
                    case.frequency_response(&Silent).map(|_| ())
                } else {
                    case.turbulence_response(&Silent).map(|_| ())
                };
                result.expect_err("an error").to_string()
            }
        }
    };
    let same = |s: Scenario| s;
    let frf = "frequency_response";
    for (body, key, says) in [
        (
            "frequencies_hz = [1.0, -2.0]",
            "frequencies_hz[1]",
            "must be >= 0",
        ),
        (
            "frequencies_hz = [2.0, 1.0]",
            "frequencies_hz[1]",
            "must increase",
        ),
        ("frequencies_hz = []", "frequencies_hz", "give 1 to"),
        (
            "frequencies_hz = [1.0]\nf_min_hz = 1.0",
            "frequencies_hz",
            "not both",
        ),
        ("inputs = [\"gust\"]", "frequencies_hz", "missing"),
        (
            "f_min_hz = 0.0\nf_max_hz = 1.0\nn = 3",
            "f_min_hz",
            "log spaced",
        ),
        (
            "f_min_hz = 2.0\nf_max_hz = 1.0\nn = 3",
            "f_max_hz",
            "must exceed",
        ),
        ("f_min_hz = 1.0\nf_max_hz = 2.0\nn = 1", "n", "must be 2 to"),
        (
            "frequencies_hz = [1.0]\ninputs = [\"command.aileron\"]",
            "inputs[0]",
            "allowed: gust, command.flap",
        ),
        (
            "frequencies_hz = [1.0]\ninputs = [\"gust\", \"gust\"]",
            "inputs[1]",
            "twice",
        ),
        (
            "frequencies_hz = [1.0]\noutputs = [\"lift\", \"wing_root_torque\"]",
            "outputs[1]",
            "unknown output `wing_root_torque`; the model's outputs: plunge,",
        ),
        (
            "frequencies_hz = [1.0]\nspeed = 3",
            "",
            "unknown field `speed`",
        ),
    ] {
        let e = error(frf, body, &same);
        assert!(e.contains("bad.toml"), "{e}");
        assert!(
            e.contains(&format!("`{frf}.{key}`")) || key.is_empty(),
            "{body}: {e}"
        );
        assert!(e.contains(says), "{body}: {e}");
    }
    let e = error(frf, "frequencies_hz = [1.0]", &|s: Scenario| {
        s.remove("flight.airspeed")
            .remove("simulation")
            .remove("gust")
    });
    assert!(
        e.contains("`flight.airspeed`") && e.contains("[frequency_response] needs"),
        "{e}"
    );

    let turbulence = "turbulence";
    for (body, key, says) in [
        (
            "f_max_hz = 50.0\nalleviation_factor = 1.0\nmodel = \"kaimal\"",
            "model",
            "allowed: \"von_karman\", \"dryden\"",
        ),
        (
            "f_max_hz = -1.0\nalleviation_factor = 1.0",
            "f_max_hz",
            "must be > 0 Hz",
        ),
        (
            "f_max_hz = 50.0\nalleviation_factor = 1.0\nscale = 0.0",
            "scale",
            "must be > 0",
        ),
        (
            "f_max_hz = 50.0\nalleviation_factor = 1.0\ntolerance = 0.5",
            "tolerance",
            "[1e-10, 0.1]",
        ),
        ("f_max_hz = 50.0", "alleviation_factor", "needs F_g"),
        (
            "f_max_hz = 50.0\nalleviation_factor = 1.2",
            "alleviation_factor",
            "(0, 1]",
        ),
        (
            "f_max_hz = 50.0\nalleviation_factor = 1.0\ndesign_speed = \"VB\"",
            "design_speed",
            "\"VC\"",
        ),
        (
            "f_max_hz = 50.0\nalleviation_factor = 1.0\noutputs = [\"torque\"]",
            "outputs[0]",
            "unknown output `torque`",
        ),
    ] {
        let e = error(turbulence, body, &same);
        assert!(e.contains(&format!("`{turbulence}.{key}`")), "{body}: {e}");
        assert!(e.contains(says), "{body}: {e}");
    }
    let e = error(
        turbulence,
        "f_max_hz = 50.0\nalleviation_factor = 1.0",
        &|s: Scenario| s.remove("gust").set("flight.altitude", 20000.0),
    );
    assert!(
        e.contains("`flight.altitude`") && e.contains("CS 25.341(b)(3)"),
        "{e}"
    );

    // Beyond the fit's largest k (2.0: 155 Hz here) the state-space route extrapolates.
    let text = Scenario::bact_section_with_flap()
        .add_table(frf, "frequencies_hz = [1.0, 300.0]\noutputs = [\"lift\"]")
        .text();
    let r = parse(&text, Path::new("far.toml"))
        .unwrap()
        .frequency_response(&Silent)
        .unwrap();
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("extrapolates the fit")),
        "{:?}",
        r.warnings
    );
}
