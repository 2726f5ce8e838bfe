//! Gust, turbulence and command inputs of the time simulation (src/sim/gust.rs,
//! src/sim/turbulence.rs, src/sim/command.rs).

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use doublet::sim::command::{ChirpKind, Command, CommandError, CommandInput, chirp_phase};
use doublet::sim::gust::{
    DiscreteGust, Gust, GustInput, SharpEdged, alleviation_factor_at, design_gust_velocity,
    flight_profile_alleviation_factor, isa_density_ratio, reference_gust_velocity_eas,
};
use doublet::sim::turbulence::{
    DEFAULT_DRYDEN_SCALE, DEFAULT_VON_KARMAN_SCALE, ShapingFilter, Xoshiro256, discretize_zoh,
    dryden_filter, dryden_spectrum, von_karman_approximation_error, von_karman_filter,
    von_karman_spectrum, white_noise,
};
use nalgebra::DMatrix;

// ---- Discrete gusts and CS-25 -----------------------------------------------------------

#[test]
fn one_minus_cosine_derivatives_match_finite_differences() {
    let g = DiscreteGust {
        gradient: 40.0,
        amplitude: 12.0,
    };
    let h = 1e-4;
    for &s in &[3.0, 20.0, 39.0, 55.0, 79.0] {
        let (w, dw, d2w) = g.velocity(s);
        let (wp, dwp, _) = g.velocity(s + h);
        let (wm, dwm, _) = g.velocity(s - h);
        assert!((dw - (wp - wm) / (2.0 * h)).abs() < 1e-7, "s = {s}");
        assert!((d2w - (dwp - dwm) / (2.0 * h)).abs() < 1e-7, "s = {s}");
        assert!((w - 6.0 * (1.0 - (PI * s / 40.0).cos())).abs() < 1e-12);
    }
    assert_eq!(g.velocity(80.0 + 1e-9), (0.0, 0.0, 0.0));
}

#[test]
fn sharp_edged_ramp_reaches_the_step() {
    let r = SharpEdged::ramp(4.0, 8.0);
    assert_eq!(r.velocity(-1.0), (0.0, 0.0, 0.0));
    assert_eq!(r.velocity(2.0), (1.0, 0.5, 0.0));
    assert_eq!(r.velocity(8.0), (4.0, 0.0, 0.0));
    assert_eq!(SharpEdged::step(4.0).velocity(1e-9), (4.0, 0.0, 0.0));
}

#[test]
fn cs25_design_gust_velocity_hand_numbers() {
    // H = 107 m at sea level: U_ds = 17.07 F_g (m/s, EAS = TAS at ρ0).
    for f_g in [0.5, 0.8, 1.0] {
        let u = design_gust_velocity(107.0, 0.0, f_g, 1.0).unwrap();
        assert!((u - 17.07 * f_g).abs() < 1e-12);
    }
    // H = 50 m at 6000 m, F_g = 0.9, ISA: U_ref = 13.41 - 7.05 (1428/13716) = 12.676 010 m/s
    // EAS; U_ds = 12.676 01 * 0.9 * (50/107)^(1/6) / sqrt(0.538 528) = 13.694 68 m/s TAS.
    assert!((reference_gust_velocity_eas(6000.0) - 12.676_010_5).abs() < 1e-6);
    let u = design_gust_velocity(50.0, 6000.0, 0.9, isa_density_ratio(6000.0)).unwrap();
    assert!((u - 13.694_683).abs() < 1e-5, "{u}");
    for bad in [
        (8.0, 0.0),
        (110.0, 0.0),
        (50.0, -1.0),
        (50.0, 18300.0),
        (f64::NAN, 0.0),
    ] {
        assert!(
            design_gust_velocity(bad.0, bad.1, 1.0, 1.0).is_err(),
            "{bad:?}"
        );
    }
    assert!(design_gust_velocity(50.0, 0.0, 1.0, 0.0).is_err());
    assert!(design_gust_velocity(50.0, 0.0, 1.2, 1.0).is_err());
}

#[test]
fn cs25_alleviation_factor_hand_numbers() {
    // MLW/MTOW = 0.85, MZFW/MTOW = 0.75, Z_mo = 12 497 m (41 000 ft):
    // F_gm = sqrt(0.75 tan(0.2125 π)) = sqrt(0.75 * 0.788 336) = 0.768 929,
    // F_gz = 1 - 12497/76200 = 0.835 997, F_g(0) = 0.802 463; halfway up (F_g(0) + 1)/2.
    let f0 = flight_profile_alleviation_factor(85.0, 100.0, 75.0, 12497.0);
    let f_gm = (0.75 * (0.2125 * PI).tan()).sqrt();
    assert!((f_gm - 0.768_929).abs() < 1e-6, "{f_gm}");
    assert!((f0 - 0.802_463).abs() < 1e-6, "{f0}");
    assert!((f0 - 0.5 * (f_gm + 1.0 - 12497.0 / 76200.0)).abs() < 1e-12);
    let mid = alleviation_factor_at(6248.5, 85.0, 100.0, 75.0, 12497.0);
    assert!((mid - 0.5 * (f0 + 1.0)).abs() < 1e-12);
    assert_eq!(
        alleviation_factor_at(13000.0, 85.0, 100.0, 75.0, 12497.0),
        1.0
    );
}

fn gust_from_toml(text: &str) -> Result<Gust, String> {
    let input: GustInput = toml::from_str(text).map_err(|e| e.to_string())?;
    input.validate("gust").map_err(|e| e.to_string())
}

#[test]
fn gust_input_kinds() {
    let g =
        gust_from_toml("kind = \"one_minus_cosine\"\ngradient = 30.0\namplitude = 7.5").unwrap();
    assert_eq!(
        g,
        Gust::OneMinusCosine(DiscreteGust {
            gradient: 30.0,
            amplitude: 7.5
        })
    );
    // CS-25 amplitude from the weights at sea level with ρ/ρ0 = 1: H = 107 -> 17.07 F_g.
    let g = gust_from_toml(
        "kind = \"one_minus_cosine\"\ngradient = 107.0\naltitude = 0.0\n\
         max_landing_weight = 85.0\nmax_takeoff_weight = 100.0\nmax_zero_fuel_weight = 75.0\n\
         max_operating_altitude = 12497.0",
    )
    .unwrap();
    let f0 = flight_profile_alleviation_factor(85.0, 100.0, 75.0, 12497.0);
    match g {
        Gust::OneMinusCosine(d) => assert!((d.amplitude - 17.07 * f0).abs() < 1e-12),
        other => panic!("{other:?}"),
    }
    let g = gust_from_toml("kind = \"dryden\"\nintensity = 3.0").unwrap();
    assert_eq!(
        g,
        Gust::Dryden {
            intensity: 3.0,
            scale: DEFAULT_DRYDEN_SCALE,
            seed: 0
        }
    );
    let g = gust_from_toml("kind = \"von_karman\"\nintensity = 3.0\nseed = 9").unwrap();
    assert_eq!(
        g,
        Gust::VonKarman {
            intensity: 3.0,
            scale: DEFAULT_VON_KARMAN_SCALE,
            seed: 9
        }
    );
    let g = gust_from_toml("kind = \"sharp_edged\"\namplitude = 5.0\nramp = 2.0").unwrap();
    assert_eq!(g, Gust::SharpEdged(SharpEdged::ramp(5.0, 2.0)));
}

#[test]
fn gust_input_errors_name_the_key() {
    let cases = [
        ("kind = \"cosine\"", "gust.kind"),
        (
            "kind = \"one_minus_cosine\"\ngradient = 120.0\namplitude = 1.0",
            "gust.gradient",
        ),
        (
            "kind = \"one_minus_cosine\"\ngradient = 50.0",
            "gust.altitude",
        ),
        (
            "kind = \"one_minus_cosine\"\ngradient = 50.0\naltitude = 1000.0",
            "gust.alleviation_factor",
        ),
        (
            "kind = \"one_minus_cosine\"\ngradient = 50.0\namplitude = 1.0\nintensity = 2.0",
            "gust.intensity",
        ),
        (
            "kind = \"one_minus_cosine\"\ngradient = 50.0\namplitude = 1.0\naltitude = 10.0",
            "gust.altitude",
        ),
        ("kind = \"dryden\"", "gust.intensity"),
        (
            "kind = \"von_karman\"\nintensity = 1.0\nscale = -5.0",
            "gust.scale",
        ),
        ("kind = \"sharp_edged\"\namplitude = inf", "gust.amplitude"),
    ];
    for (text, key) in cases {
        let e = gust_from_toml(text).unwrap_err();
        // The table's own error names the key; the scenario parser adds the file.
        assert!(e.starts_with(&format!("`{key}`: ")), "{text}: {e}");
    }
    let e = gust_from_toml("kind = \"dryden\"\nintensity = 1.0\nsigma = 2.0").unwrap_err();
    assert!(e.contains("sigma"), "{e}");
}

// ---- Turbulence -------------------------------------------------------------------------

const STEPS: usize = 1 << 18;

/// Simulates `STEPS` seeded steps and checks the rms against the stationary value of the
/// sampled filter within 4 standard deviations of the rms estimate, sqrt(T_c/(2 T_record))
/// (T_c the correlation time; Bendat & Piersol §8.2.1). Returns (rms, stationary rms, sd).
fn check_rms(filter: &ShapingFilter, dt: f64, seed: u64) -> (f64, f64, f64) {
    let d = filter.discretize(dt);
    let y = d.simulate(&white_noise(seed, STEPS, dt));
    let rms = (y.iter().map(|v| v[0] * v[0]).sum::<f64>() / STEPS as f64).sqrt();
    let expected = d.stationary_variance().sqrt();
    let sd = (d.correlation_time() / (2.0 * STEPS as f64 * dt)).sqrt();
    assert!(
        (rms / expected - 1.0).abs() < 4.0 * sd,
        "rms {rms}, expected {expected}, relative sd {sd}"
    );
    (rms, expected, sd)
}

#[test]
fn dryden_record_rms_equals_sigma() {
    // U = 100 m/s, L = 533.4 m: L/U = 5.33 s; dt = 0.05 s, record 13 107 s = 2458 L/U.
    let sigma = 2.0;
    let filter = dryden_filter(sigma, 533.4, 100.0);
    assert!((filter.output_variance() / (sigma * sigma) - 1.0).abs() < 1e-12);
    for seed in [1, 2026] {
        let (rms, expected, sd) = check_rms(&filter, 0.05, seed);
        // ZOH loss of the held input at dt = L/(107 U): below 1e-4.
        assert!((expected / sigma - 1.0).abs() < 1e-4, "{expected}");
        println!(
            "dryden seed {seed}: rms/σ - 1 = {:+.4} (sd {sd:.4})",
            rms / sigma - 1.0
        );
    }
}

#[test]
fn von_karman_record_rms_equals_filter_sigma() {
    // The rational filter's variance is 0.9623 σ² (rms 1.90 % low: its spectrum falls as
    // ω^-2 where von Kármán's falls as ω^-5/3, and is up to 4.4 % low for 3 < Lω/U < 10).
    let sigma = 2.0;
    let filter = von_karman_filter(sigma, 762.0, 100.0);
    let ratio = filter.output_variance().sqrt() / sigma;
    assert!((ratio - 0.981).abs() < 5e-4, "{ratio}");
    for seed in [1, 2026] {
        let (rms, expected, sd) = check_rms(&filter, 0.05, seed);
        assert!(
            (expected / (ratio * sigma) - 1.0).abs() < 1e-4,
            "{expected}"
        );
        println!(
            "von Kármán seed {seed}: rms/σ - 1 = {:+.4} (sd {sd:.4})",
            rms / sigma - 1.0
        );
    }
}

#[test]
fn dryden_filter_spectrum_is_exact() {
    let (sigma, scale, u) = (1.5, 533.4, 180.0);
    let filter = dryden_filter(sigma, scale, u);
    for i in 0..200 {
        let omega = 1e-4 * 10f64.powf(i as f64 / 30.0);
        let exact = dryden_spectrum(omega, sigma, scale, u);
        let rel = filter.one_sided_psd(omega) / exact - 1.0;
        assert!(rel.abs() < 1e-9, "ω = {omega}: {rel}");
    }
    // One-sided normalisation: ∫_0^∞ Φ dω = σ² (trapezoid in log ω).
    let mut integral = 0.0;
    let (lo, hi, n) = (-6.0f64, 6.0f64, 24_000);
    for i in 0..n {
        let (a, b) = (
            lo + (hi - lo) * i as f64 / n as f64,
            lo + (hi - lo) * (i + 1) as f64 / n as f64,
        );
        let f =
            |x: f64| dryden_spectrum(10f64.powf(x), sigma, scale, u) * 10f64.powf(x) * 10f64.ln();
        integral += 0.5 * (b - a) * (f(a) + f(b));
    }
    assert!(
        (integral / (sigma * sigma) - 1.0).abs() < 1e-3,
        "{integral}"
    );
}

#[test]
fn von_karman_approximation_error_bands() {
    // |Φ_approx/Φ - 1| over L ω/U from 1e-3 to: 1 -> 0.91 %, 3 -> 1.65 %, 10 -> 4.51 %,
    // 30 -> 10.4 % (the ω^-2 against ω^-5/3 tail).
    let bands = [(1.0, 0.0095), (3.0, 0.0170), (10.0, 0.0455), (30.0, 0.105)];
    for (top, bound) in bands {
        let e = von_karman_approximation_error(1e-3, top, 4001);
        assert!(e < bound, "band to {top}: {e}");
        println!(
            "von Kármán approximation error up to Lω/U = {top}: {:.2} %",
            100.0 * e
        );
    }
    // The error depends on L ω / U only.
    let f = von_karman_filter(3.0, 762.0, 200.0);
    let omega = 0.5;
    let ratio = f.one_sided_psd(omega) / von_karman_spectrum(omega, 3.0, 762.0, 200.0);
    let g = von_karman_filter(1.0, 1.0, 1.0);
    let x = 762.0 * omega / 200.0;
    let ratio1 = g.one_sided_psd(x) / von_karman_spectrum(x, 1.0, 1.0, 1.0);
    assert!((ratio - ratio1).abs() < 1e-9);
}

#[test]
fn white_noise_is_seeded_and_scaled() {
    let a = white_noise(42, 10_001, 0.01);
    assert_eq!(a, white_noise(42, 10_001, 0.01));
    assert_ne!(a, white_noise(43, 10_001, 0.01));
    assert_eq!(a.len(), 10_001);
    // Golden values (xoshiro256** seeded by SplitMix64, polar method): a change of algorithm
    // shows here. The first u64 from seed 0 is checked against the reference C code.
    assert_eq!(Xoshiro256::new(0).next_u64(), 0x99ec_5f36_cb75_f2b4);
    let g = white_noise(2026, 4, 1.0);
    let golden = [
        0.570_913_812_304_103_2,
        -1.675_001_584_606_775_6,
        0.591_052_782_941_923_5,
        0.547_008_950_490_993_4,
    ];
    for (x, y) in g.iter().zip(golden) {
        assert!((x - y).abs() < 1e-14, "{x} {y}");
    }
    // Variance 1/dt and zero mean within 5 standard errors of n = 2^18 samples.
    let n = 1 << 18;
    let dt = 0.02;
    let w = white_noise(7, n, dt);
    let mean = w.iter().sum::<f64>() / n as f64;
    let var = w.iter().map(|x| x * x).sum::<f64>() / n as f64;
    assert!(mean.abs() < 5.0 * (1.0 / dt / n as f64).sqrt(), "{mean}");
    assert!(
        (var * dt - 1.0).abs() < 5.0 * (2.0 / n as f64).sqrt(),
        "{var}"
    );
}

#[test]
fn zoh_of_a_first_order_system() {
    let a = DMatrix::from_element(1, 1, -2.0);
    let b = DMatrix::from_element(1, 1, 3.0);
    let (ad, bd) = discretize_zoh(&a, &b, 0.1);
    assert!((ad[(0, 0)] - (-0.2f64).exp()).abs() < 1e-14);
    assert!((bd[(0, 0)] - 1.5 * (1.0 - (-0.2f64).exp())).abs() < 1e-14);
}

#[test]
fn derivative_output_is_the_rate_of_w() {
    // For a constant input (after the first step) w is smooth: the trapezoid of dw/dt over a
    // step gives the increment of w.
    let dt = 0.01;
    let d = von_karman_filter(1.0, 762.0, 150.0).discretize(dt);
    let y = d.simulate(&vec![1.0; 400]);
    // The trapezoid's error is dt³ w'''/12 per step: relative 1e-4 here.
    let mut worst: f64 = 0.0;
    for k in 1..399 {
        let inc = y[k + 1][0] - y[k][0];
        let trap = 0.5 * dt * (y[k][1] + y[k + 1][1]);
        worst = worst.max((inc - trap).abs() / inc.abs());
    }
    assert!(worst < 1e-4, "{worst}");
}

// ---- Commands ---------------------------------------------------------------------------

#[test]
fn step_doublet_sine_values() {
    let s = Command::Step {
        amplitude: 2.0,
        start: 1.0,
    };
    assert_eq!((s.value(0.99), s.value(1.0), s.value(9.0)), (0.0, 2.0, 2.0));
    let d = Command::Doublet {
        amplitude: 0.1,
        start: 1.0,
        width: 2.0,
    };
    let v: Vec<f64> = [0.5, 1.0, 1.99, 2.0, 2.99, 3.0]
        .iter()
        .map(|&t| d.value(t))
        .collect();
    assert_eq!(v, [0.0, 0.1, 0.1, -0.1, -0.1, 0.0]);
    let sine = Command::Sine {
        amplitude: 3.0,
        frequency_hz: 2.0,
        start: 0.5,
        phase: PI / 2.0,
    };
    assert_eq!(sine.value(0.4), 0.0);
    assert!((sine.value(0.5) - 3.0).abs() < 1e-12);
    assert!((sine.value(0.625) - 0.0).abs() < 1e-12);
}

#[test]
fn chirp_phase_is_the_integral_of_frequency() {
    for kind in [ChirpKind::Linear, ChirpKind::Logarithmic] {
        let (f0, f1, duration) = (0.2, 8.0, 10.0);
        let freq = |tau: f64| match kind {
            ChirpKind::Linear => f0 + (f1 - f0) * tau / duration,
            ChirpKind::Logarithmic => f0 * (f1 / f0).powf(tau / duration),
        };
        // Simpson's rule on 2π f.
        let n = 2000;
        let h = duration / n as f64;
        let mut integral = 0.0;
        for i in 0..n {
            let (a, b) = (i as f64 * h, (i + 1) as f64 * h);
            integral += h / 6.0 * (freq(a) + 4.0 * freq(0.5 * (a + b)) + freq(b));
            let phase = chirp_phase(f0, f1, duration, kind, b);
            assert!(
                (phase - 2.0 * PI * integral).abs() < 1e-9,
                "{kind:?} τ = {b}"
            );
        }
        let c = Command::Chirp {
            amplitude: 0.5,
            f0_hz: f0,
            f1_hz: f1,
            start: 2.0,
            duration,
            kind,
        };
        assert_eq!((c.value(1.9), c.value(2.0), c.value(12.1)), (0.0, 0.0, 0.0));
        let t = 7.3;
        let expected = 0.5 * chirp_phase(f0, f1, duration, kind, t - 2.0).sin();
        assert_eq!(c.value(t), expected);
    }
}

fn temp_file(name: &str, contents: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("doublet_gust_inputs_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

#[test]
fn table_from_csv() {
    let path = temp_file(
        "cmd.csv",
        "time, value\n0.0, 0.0\n1.0, 2.0\n# pause\n3.0, 2.0\n4.0, -1.0\n",
    );
    let c = Command::from_csv(&path).unwrap();
    let cases = [
        (-1.0, 0.0),
        (0.5, 1.0),
        (2.0, 2.0),
        (3.5, 0.5),
        (10.0, -1.0),
    ];
    for (t, v) in cases {
        assert!((c.value(t) - v).abs() < 1e-12, "t = {t}");
    }
}

#[test]
fn table_csv_errors_name_file_and_line() {
    let cases = [
        (
            "bad_order.csv",
            "t,v\n0,0\n1,1\n1,2\n",
            "line 4",
            "increase",
        ),
        ("bad_value.csv", "0,0\n1,nan\n", "line 2", "finite"),
        ("bad_text.csv", "t,v\n0,0\n1;2\n", "line 3", "two numbers"),
        ("three.csv", "0,0,0\n1,1\n", "line 1", "two numbers"),
        ("one_row.csv", "t,v\n0,0\n", "line", "at least two rows"),
    ];
    for (name, text, line, what) in cases {
        let path = temp_file(name, text);
        let e = Command::from_csv(&path).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, CommandError::Csv { .. }), "{msg}");
        assert!(
            msg.contains(name) && msg.contains(line) && msg.contains(what),
            "{msg}"
        );
    }
    let e = Command::from_csv(Path::new("/nonexistent/cmd.csv")).unwrap_err();
    assert!(matches!(e, CommandError::Io { .. }) && e.to_string().contains("cmd.csv"));
}

fn command_from_toml(text: &str, scenario: &Path) -> Result<Command, String> {
    let input: CommandInput = toml::from_str(text).map_err(|e| e.to_string())?;
    input
        .validate(scenario, "command")
        .map_err(|e| e.to_string())
}

#[test]
fn command_input_kinds() {
    let here = Path::new("case.toml");
    assert_eq!(
        command_from_toml("kind = \"step\"\namplitude = 0.1", here).unwrap(),
        Command::Step {
            amplitude: 0.1,
            start: 0.0
        }
    );
    assert_eq!(
        command_from_toml(
            "kind = \"doublet\"\namplitude = 0.1\nstart = 1.0\nwidth = 0.5",
            here
        )
        .unwrap(),
        Command::Doublet {
            amplitude: 0.1,
            start: 1.0,
            width: 0.5
        }
    );
    assert_eq!(
        command_from_toml("kind = \"sine\"\namplitude = 1.0\nfrequency_hz = 3.0", here).unwrap(),
        Command::Sine {
            amplitude: 1.0,
            frequency_hz: 3.0,
            start: 0.0,
            phase: 0.0
        }
    );
    let chirp = "kind = \"chirp\"\namplitude = 1.0\nf0_hz = 0.1\nf1_hz = 5.0\nduration = 20.0\n\
                 sweep = \"logarithmic\"";
    assert!(matches!(
        command_from_toml(chirp, here).unwrap(),
        Command::Chirp {
            kind: ChirpKind::Logarithmic,
            ..
        }
    ));
    let inline = "kind = \"table\"\ntimes = [0.0, 1.0]\nvalues = [0.0, 4.0]";
    assert_eq!(command_from_toml(inline, here).unwrap().value(0.25), 1.0);
    // A table file is found next to the scenario file.
    let csv = temp_file("table_cmd.csv", "0,1\n2,3\n");
    let scenario = csv.with_file_name("scenario.toml");
    let c = command_from_toml("kind = \"table\"\nfile = \"table_cmd.csv\"", &scenario).unwrap();
    assert_eq!(c.value(1.0), 2.0);
}

#[test]
fn command_input_errors_name_the_key() {
    let here = Path::new("case.toml");
    let cases = [
        ("kind = \"ramp\"", "command.kind"),
        ("kind = \"step\"", "command.amplitude"),
        (
            "kind = \"step\"\namplitude = 1.0\nwidth = 1.0",
            "command.width",
        ),
        (
            "kind = \"doublet\"\namplitude = 1.0\nwidth = 0.0",
            "command.width",
        ),
        (
            "kind = \"sine\"\namplitude = 1.0\nfrequency_hz = -1.0",
            "command.frequency_hz",
        ),
        (
            "kind = \"chirp\"\namplitude = 1.0\nf0_hz = 0.0\nf1_hz = 5.0\nduration = 2.0\n\
             sweep = \"logarithmic\"",
            "command.f0_hz",
        ),
        (
            "kind = \"chirp\"\namplitude = 1.0\nf0_hz = 1.0\nf1_hz = 5.0\nduration = 2.0\n\
             sweep = \"cubic\"",
            "command.sweep",
        ),
        ("kind = \"table\"", "command.file"),
        (
            "kind = \"table\"\ntimes = [0.0, 1.0]\nvalues = [1.0]",
            "command.values",
        ),
        (
            "kind = \"table\"\ntimes = [1.0, 0.0]\nvalues = [1.0, 2.0]",
            "command.times",
        ),
    ];
    for (text, key) in cases {
        let e = command_from_toml(text, here).unwrap_err();
        // The table's own error names the key; the scenario parser adds the file.
        assert!(e.starts_with(&format!("`{key}`: ")), "{text}: {e}");
    }
    let e = command_from_toml("kind = \"step\"\namplitud = 1.0", here).unwrap_err();
    assert!(e.contains("amplitud"), "{e}");
    // A missing table file names the CSV path.
    let e = command_from_toml("kind = \"table\"\nfile = \"missing.csv\"", here).unwrap_err();
    assert!(
        e.contains("missing.csv") && e.contains("cannot read"),
        "{e}"
    );
}
