//! Karpel's minimum-state fit (`rfa::minimum_state`) against the targets of issue 13:
//! Theodorsen's C(k) with 4 optimised lags, and the Goland wing's GAF with at most half the
//! aerodynamic states Roger's form needs for the same error.

use std::path::Path;

use num_complex::Complex64;

use doublet::input::load;
use doublet::progress::Silent;
use doublet::rfa::lags::default_lags;
use doublet::rfa::minimum_state::fit_minimum_state;
use doublet::rfa::settings::{LagChoice, LagRule, RfaSettings};
use doublet::rfa::{self, Samples};

use crate::common::theodorsen;

/// Theodorsen's C(k) (exact, Hankel functions) on 41 points over k in [0, 2], fitted with 4
/// optimised lags (A0 exact at k = 0, A1 and A2 free): max relative error (over max |C| = 1)
/// 0.153 % measured (lags 0.027, 0.137, 0.419, 4.0); with A2 dropped 0.047 %. The issue's
/// target, reached by an independent fit at 0.19 %, is 0.2 %: asserted for both. (A single
/// entry has no shared states to gain: this checks the lag search and the constrained steps.)
#[test]
fn theodorsen_function_with_four_optimised_lags() {
    let ks: Vec<f64> = (0..=40).map(|i| 0.05 * i as f64).collect();
    let samples = Samples {
        k: ks.clone(),
        rows: vec!["C".into()],
        columns: vec!["C".into()],
        gust: vec![false],
        n_mode_rows: 1,
        q: ks
            .iter()
            .map(|&k| {
                vec![vec![if k == 0.0 {
                    Complex64::new(1.0, 0.0)
                } else {
                    theodorsen(k)
                }]]
            })
            .collect(),
        warnings: Vec::new(),
    };
    for drop_a2 in [false, true] {
        let settings = RfaSettings {
            optimize_lags: true,
            drop_a2,
            ..RfaSettings::default()
        };
        let fit =
            fit_minimum_state(&samples, &settings, &default_lags(LagRule::Karpel, 4, 2.0)).unwrap();
        eprintln!(
            "drop_a2 {drop_a2}: max rel {:.4} %, lags {:?} ({} evaluations)",
            100.0 * fit.overall.max_rel,
            fit.lags,
            fit.lag_evaluations
        );
        assert!(
            fit.overall.max_rel <= 0.002,
            "drop_a2 {drop_a2}: {:?}",
            fit.overall
        );
        assert!(
            (fit.evaluate(0.0)[0][0] - 1.0).norm() < 1e-9,
            "C(0) = 1 exactly"
        );
    }
}

/// The bundled Goland wing (12 x 40 elements per half, 4 beam modes + gust, 16 k samples up to
/// 2), error over the mode rows (the aeroelastic loop) relative to each entry's largest
/// |Q|. Roger's form (Karpel lag rule, as bundled) needs 7 lags, 35 states, for 1 %
/// (measured: 6 lags 1.34 %, 7 lags 0.89 %); the minimum-state form with 16 states and
/// optimised lags reaches 0.84 % (output rows, fitted afterwards with the same E: 0.97 %).
/// Asserted: Roger's count for 1 % is 7 lags, and 16 states (<= half of 35) reach 1 %.
#[test]
fn goland_wing_with_half_of_rogers_states() {
    let case =
        load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/goland_flutter.toml")).unwrap();
    let samples = Samples::from_gaf(&case.gaf(&Silent));
    let modes = samples.n_mode_rows;
    assert_eq!(modes, 4);
    let mode_rows = |errors: &[rfa::accuracy::EntryError]| {
        errors
            .iter()
            .filter(|e| e.row < modes)
            .map(|e| e.max_rel)
            .fold(0.0, f64::max)
    };
    let roger = |n: usize| {
        let settings = RfaSettings {
            lags: LagChoice::Count(n),
            ..case.rfa.clone()
        };
        mode_rows(&rfa::fit(&samples, &settings).unwrap().errors)
    };
    let (six, seven) = (roger(6), roger(7));
    assert!(
        six > 0.01 && seven <= 0.01,
        "Roger: 6 lags {six}, 7 lags {seven}"
    );
    let roger_states = 7 * samples.columns.len();
    let m = 16;
    assert!(2 * m <= roger_states);
    let settings = RfaSettings {
        optimize_lags: true,
        ..case.rfa.clone()
    };
    let k_max = samples.k[samples.k.len() - 1];
    let fit = fit_minimum_state(
        &samples,
        &settings,
        &default_lags(LagRule::Karpel, m, k_max),
    )
    .unwrap();
    let worst = mode_rows(&fit.errors);
    eprintln!(
        "Roger 6 / 7 lags: {:.3} % / {:.3} % ({roger_states} states for 1 %); minimum state, \
         {m} states: {:.3} % (all rows {:.3} %), {} iterations, {} lag evaluations",
        100.0 * six,
        100.0 * seven,
        100.0 * worst,
        100.0 * fit.overall.max_rel,
        fit.iterations,
        fit.lag_evaluations
    );
    assert!(worst <= 0.01, "{m} states: {worst}");
    // Q(0) exact on every entry.
    let q0 = fit.evaluate(0.0);
    for (r, row) in samples.q[0].iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            assert!(
                (q0[r][c] - v).norm() <= 1e-8 * v.norm().max(1e-12),
                "({r}, {c})"
            );
        }
    }
}
