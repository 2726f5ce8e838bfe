//! The time domain against the frequency domain: the 1-cos gust response of `doublet run`'s
//! state space (DPM samples -> Roger fit -> state space -> exact zero-order-hold simulation,
//! all through the library calls `doublet run` makes) against the response computed without
//! any rational approximation or time stepping: the aeroelastic equations solved at every
//! frequency of a discrete Fourier grid with Q(ik) from a direct DPM solve at that k, times the
//! analytic spectrum of the 1-cos gust, and an inverse FFT.
//!
//! Both routes share only the DPM and the structural matrices; the frequency route does not
//! use the fit, the lag states, the A1/A2 rearrangement nor the integrator, so an error in any
//! of them (or a fit too coarse for the gust) shows as a difference in lift(t) and the root
//! bending moment(t).

use std::f64::consts::PI;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use nalgebra::DMatrix;
use num_complex::Complex64;

use doublet::aero::gaf::{self, GafLayout};
use doublet::input::parse;
use doublet::progress::Silent;
use doublet::sim::gust::Gust;

use crate::common::Scenario;

/// The bundled `bact_section_gust` (8 x 20 elements per half wing, Roger fit with 4 lags
/// over k <= 2, as bundled), with three changes: structural damping raised from 2 % to 8 %
/// so that the response has decayed within the FFT record (with 2 % the slowest mode decays
/// at 0.42 1/s and would need a 16 s record), the duration set to the record, 4.096 s, and a
/// time step of 50 µs (see the test's documentation).
fn scenario_text() -> String {
    let mut case = Scenario::bundled("bact_section_gust");
    for (key, from, to) in [
        ("structure.plunge_damping_ratio", 0.02, 0.08),
        ("structure.pitch_damping_ratio", 0.02, 0.08),
        ("simulation.duration", 1.5, 4.096),
        ("simulation.time_step", 0.0005, 0.00005),
    ] {
        assert_eq!(
            case.get(key).as_float(),
            Some(from),
            "the bundled scenario changed: `{key}`"
        );
        case = case.set(key, to);
    }
    case.text()
}

/// In-place radix-2 FFT, X[n] = Σ_m x[m] exp(sign 2πi n m / N) (no normalisation),
/// N a power of two.
fn fft(x: &mut [Complex64], sign: f64) {
    let n = x.len();
    assert!(n.is_power_of_two());
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            x.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let w = Complex64::from_polar(1.0, sign * 2.0 * PI / len as f64);
        for start in (0..n).step_by(len) {
            let mut wk = Complex64::new(1.0, 0.0);
            for i in 0..len / 2 {
                let a = x[start + i];
                let b = x[start + i + len / 2] * wk;
                x[start + i] = a + b;
                x[start + i + len / 2] = a - b;
                wk *= w;
            }
        }
        len <<= 1;
    }
}

#[test]
fn fft_matches_the_direct_sum() {
    let n = 16;
    let x: Vec<Complex64> = (0..n)
        .map(|m| Complex64::new((m as f64 * 0.7).sin(), (m as f64 * 0.3).cos()))
        .collect();
    let mut y = x.clone();
    fft(&mut y, 1.0);
    for (k, yk) in y.iter().enumerate() {
        let direct: Complex64 = (0..n)
            .map(|m| x[m] * Complex64::from_polar(1.0, 2.0 * PI * (k * m) as f64 / n as f64))
            .sum();
        assert!((yk - direct).norm() < 1e-12);
    }
}

/// Fourier transform W(ω) = ∫ w(t) e^{-iωt} dt of the 1-cos gust velocity at the reference
/// point x = 0, w = (A/2)(1 - cos(2π (t - t0)/Tg)) for t0 <= t <= t0 + Tg (Tg = 2H/U):
/// W = e^{-iωt0} (A/2)(1 - e^{-iωTg}) i ω0² / (ω (ω² - ω0²)), ω0 = 2π/Tg, with its limits
/// A Tg/2 at ω = 0 and -A Tg/4 e^{-iω0 t0} at ω = ω0.
fn gust_spectrum(omega: f64, amplitude: f64, tg: f64, t0: f64) -> Complex64 {
    let i = Complex64::i();
    let w0 = 2.0 * PI / tg;
    let delay = (-i * omega * t0).exp();
    if omega.abs() < 1e-9 * w0 {
        return delay * amplitude * tg / 2.0;
    }
    if (omega - w0).abs() < 1e-6 * w0 {
        return delay * (-amplitude * tg / 4.0);
    }
    delay * (amplitude / 2.0) * (1.0 - (-i * omega * tg).exp()) * i * w0 * w0
        / (omega * (omega * omega - w0 * w0))
}

#[test]
fn the_gust_spectrum_is_the_transform_of_the_gust() {
    let (a, tg, t0) = (10.0, 0.18, 0.05);
    for omega in [0.0, 3.0, 2.0 * PI / tg, 50.0, 400.0] {
        // Midpoint rule over the gust, 20000 points (error ~1e-8 relative).
        let n = 20000;
        let h = tg / n as f64;
        let num: Complex64 = (0..n)
            .map(|m| {
                let t = t0 + (m as f64 + 0.5) * h;
                let w = 0.5 * a * (1.0 - (2.0 * PI * (t - t0) / tg).cos());
                w * Complex64::from_polar(h, -omega * t)
            })
            .sum();
        let exact = gust_spectrum(omega, a, tg, t0);
        assert!(
            (num - exact).norm() < 1e-6 * (a * tg),
            "ω {omega}: {num} vs {exact}"
        );
    }
}

/// lift(t) and root_bending_moment(t) of the simulated state space against the inverse FFT
/// of the frequency-domain solution with direct DPM solves.
///
/// Frequency route: record T = 4.096 s, N = 4096 samples (1 ms), f_n = n/T; at every
/// f_n <= 80 Hz (k <= 1.04, 328 direct DPM solves, `gaf::sample` at exactly those k: no
/// interpolation) the aeroelastic equations
/// [-ω² M + iω C + K - q∞ b³ Tᵀ Q_ss(ik) T] q = q∞ b³ Tᵀ Q_sg(ik) W(ω)/U are solved (flap
/// held at zero), L = q∞ b² (Q_lift,s T q + Q_lift,g W/U), M_root likewise with q∞ b³, and
/// the inverse FFT gives the T-periodic response. Its own errors: (i) the spectrum is cut at
/// 80 Hz; |W| falls like ω⁻³, and the bound (1/π) ∫_{ω_max}^∞ |Y| dω <= |Y(ω_max)| ω_max / (2π)
/// is asserted below 0.1 % of the peak (measured 3.3e-4); (ii) wrap-around of the response
/// beyond T: with 8 % structural damping the simulated response over the last 0.4 s of the
/// record is asserted below 0.1 % of its peak (measured 1.1e-4).
///
/// Time route: `doublet run`'s `simulate` (the bundled Roger fit, 4 lags over k <= 2, exact
/// ZOH) with Δt = 50 µs: the held inputs lag the gust by about Δt/2.
///
/// The same FFT route fed with the fitted Q̃(ik) instead of the DPM's Q describes the very
/// system the state space realises, so it isolates the FFT route's errors and the time
/// step's: asserted below 0.1 % of the peak (measured 0.028 %). What remains between the state
/// space and the DPM route is then the Roger fit's error (largest relative error over the
/// sampled entries 0.88 %, gust column 0.43 %) weighted by the response spectrum, plus its
/// extrapolation beyond the sampled k. Measured: lift 0.69 %, root bending moment 0.74 % of
/// the peak; the bound, 2 % of the peak, is about twice the fit's own worst entry error, while
/// every other error source is two orders of magnitude below it. On a 4 x 8 mesh with the same
/// fit settings the fit's worst error is 2.9 % (motion columns at k = 1.5) and the difference
/// 2.7 %: the check fails when the fit does, as it should.
#[test]
fn gust_response_of_the_state_space_matches_the_inverse_fft_of_the_dpm_solution() {
    let s = parse(&scenario_text(), Path::new("bact_section_gust.toml")).unwrap();
    let setup = s.run.as_ref().unwrap();
    let b = s.semichord;
    let u = setup.flight.airspeed;
    let q_dyn = setup.flight.dynamic_pressure();
    let qb3 = q_dyn * b.powi(3);
    let plant = s.plant.as_ref().unwrap();
    let st = &plant.structure;
    let t = &plant.scales;

    // ---- time route --------------------------------------------------------------------
    let clock = Instant::now();
    let result = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    let time_sim = clock.elapsed();
    let out = |name: &str| -> Vec<f64> {
        let i = result.model.output_index(name).unwrap();
        result.outputs.iter().map(|y| y[i]).collect()
    };
    let (lift_sim, rbm_sim, shear_sim) =
        (out("lift"), out("root_bending_moment"), out("root_shear"));
    let dt = setup.time_step;

    // ---- frequency route ---------------------------------------------------------------
    let n_fft = 4096usize;
    let record = 4.096;
    let dt_fft = record / n_fft as f64;
    let stride = (dt_fft / dt).round() as usize;
    assert!((stride as f64 * dt - dt_fft).abs() < 1e-12);
    assert!(result.times.len() > (n_fft - 1) * stride);
    let f_max = 80.0;
    let n_max = (f_max * record) as usize;
    let Some(Gust::OneMinusCosine(g)) = setup.gust else {
        panic!("the bundled scenario has a 1-cos gust")
    };
    let tg = 2.0 * g.gradient / u;
    let t0 = setup.gust_start_time;
    let layout = GafLayout::new(&s.model);
    let row = |n: &str| layout.row_names().iter().position(|r| r == n).unwrap();
    let col = |n: &str| layout.column_names().iter().position(|r| r == n).unwrap();
    let (r_lift, r_rbm) = (row("lift"), row("root_bending_moment"));
    let modes = [col("plunge"), col("pitch")];
    let gust = col("gust");
    assert_eq!([row("plunge"), row("pitch")], modes);
    let omegas: Vec<f64> = (0..=n_max).map(|n| 2.0 * PI * n as f64 / record).collect();
    // lift(t), root_bending_moment(t) on the FFT grid and |Y(ω_max)| of both, from Q(ik) given
    // on the grid, `q[n][row][column]`.
    let inverse = |q_of: &[Vec<Vec<Complex64>>]| {
        let j = Complex64::i();
        let mut lift = vec![Complex64::new(0.0, 0.0); n_fft];
        let mut rbm = lift.clone();
        let mut cut = (0.0f64, 0.0f64);
        for (n, (&w, q)) in omegas.iter().zip(q_of).enumerate() {
            let wg = gust_spectrum(w, g.amplitude, tg, t0) / u;
            let mut z = DMatrix::<Complex64>::zeros(2, 2);
            let mut f = DMatrix::<Complex64>::zeros(2, 1);
            for r in 0..2 {
                for c in 0..2 {
                    z[(r, c)] = -w * w * st.mass[(r, c)]
                        + j * w * st.damping[(r, c)]
                        + st.stiffness[(r, c)]
                        - qb3 * t[r] * q[modes[r]][modes[c]] * t[c];
                }
                f[(r, 0)] = qb3 * t[r] * q[modes[r]][gust] * wg;
            }
            let x = z.lu().solve(&f).unwrap();
            let load = |r: usize, scale: f64| {
                scale
                    * (q[r][modes[0]] * t[0] * x[(0, 0)]
                        + q[r][modes[1]] * t[1] * x[(1, 0)]
                        + q[r][gust] * wg)
            };
            let (l, m) = (load(r_lift, q_dyn * b * b), load(r_rbm, qb3));
            if n == n_max {
                cut = (l.norm(), m.norm());
            }
            // y(t_m) = (1/T) Σ_n Y(ω_n) e^{iω_n t_m}, Y(-ω) = conj Y(ω).
            lift[n] = l / record;
            rbm[n] = m / record;
            if n > 0 {
                lift[n_fft - n] = (l / record).conj();
                rbm[n_fft - n] = (m / record).conj();
            }
        }
        fft(&mut lift, 1.0);
        fft(&mut rbm, 1.0);
        for v in lift.iter().chain(&rbm) {
            assert!(v.im.abs() < 1e-9 * v.norm().max(1.0));
        }
        (lift, rbm, cut)
    };
    let clock = Instant::now();
    let ks: Vec<f64> = omegas.iter().map(|w| w * b / u).collect();
    let table = gaf::sample(&s.model, &ks, &Silent);
    let q_dpm: Vec<Vec<Vec<Complex64>>> = table.samples.iter().map(|x| x.q.clone()).collect();
    let time_dpm = clock.elapsed();
    assert!(table.samples.iter().zip(&ks).all(|(x, k)| x.k == *k));
    assert_eq!(table.layout.row_names(), layout.row_names());
    let (lift_dpm, rbm_dpm, cut_dpm) = inverse(&q_dpm);
    // The same route with the fitted Q̃(ik): checks the FFT route itself, since it and the
    // state space then describe the same system.
    let q_fit: Vec<Vec<Vec<Complex64>>> = ks.iter().map(|&k| result.fit.evaluate(k)).collect();
    let (lift_fit, rbm_fit, _) = inverse(&q_fit);

    // ---- comparison ---------------------------------------------------------------------
    let w_max = 2.0 * PI * f_max;
    let compare = |name: &str, sim: &[f64], fft: &[Complex64], y_cut: Option<f64>, tol: f64| {
        let peak = fft.iter().map(|v| v.re.abs()).fold(0.0, f64::max);
        let (mut worst, mut at) = (0.0f64, 0.0);
        for (m, v) in fft.iter().enumerate() {
            let e = (sim[m * stride] - v.re).abs();
            if e > worst {
                (worst, at) = (e, m as f64 * dt_fft);
            }
        }
        let sim_peak = sim.iter().map(|v| v.abs()).fold(0.0, f64::max);
        let tail_from = ((record - 0.4) / dt) as usize;
        let tail = sim[tail_from..].iter().map(|v| v.abs()).fold(0.0, f64::max);
        // (1/π) ∫ |Y| dω with |Y| <= |Y(ω_max)| (ω_max/ω)³: |Y(ω_max)| ω_max / (2π).
        let cut_bound = y_cut.unwrap_or(0.0) * w_max / (2.0 * PI);
        eprintln!(
            "{name}: peak {peak:.6e} (state space {sim_peak:.6e}), worst difference \
             {:.4} % of the peak at t = {at:.3} s; cut-off bound {:.2e} of the peak, \
             tail over the last 0.4 s {:.2e} of the peak",
            100.0 * worst / peak,
            cut_bound / peak,
            tail / sim_peak
        );
        assert!(cut_bound < 1e-3 * peak, "{name}: spectrum cut too early");
        assert!(tail < 1e-3 * sim_peak, "{name}: no decay within the record");
        assert!(
            worst < tol * peak,
            "{name}: state space vs inverse FFT: {} % of the peak",
            100.0 * worst / peak
        );
        worst / peak
    };
    eprintln!(
        "simulation {} steps in {time_sim:?}; {} DPM solves in {time_dpm:?}; Roger fit: \
         max rel {:.3} % (gust columns {:.3} %)",
        result.times.len(),
        n_max + 1,
        100.0 * result.fit.overall.max_rel,
        100.0 * result.fit.gust_error.as_ref().map_or(0.0, |e| e.max_rel)
    );
    let pipeline = [
        compare("lift (fitted Q̃)", &lift_sim, &lift_fit, None, 1e-3),
        compare(
            "root_bending_moment (fitted Q̃)",
            &rbm_sim,
            &rbm_fit,
            None,
            1e-3,
        ),
    ];
    let dpm = [
        compare("lift (DPM)", &lift_sim, &lift_dpm, Some(cut_dpm.0), 0.02),
        compare(
            "root_bending_moment (DPM)",
            &rbm_sim,
            &rbm_dpm,
            Some(cut_dpm.1),
            0.02,
        ),
    ];
    eprintln!("state space vs inverse FFT, of the peak: fitted Q̃ {pipeline:?}, DPM {dpm:?}");
    // `root_shear` is an output in N, and on the mirrored model both it and `lift` are the
    // modelled half's lift, in the time domain too.
    let shear = result.model.output_index("root_shear").unwrap();
    assert_eq!(result.model.outputs[shear].unit, "N");
    for (l, r) in lift_sim.iter().zip(&shear_sim) {
        assert!((r - l).abs() < 1e-9 * lift_sim[0].abs().max(1.0) + 1e-9 * l.abs());
    }
}
