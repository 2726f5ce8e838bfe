//! Indicial responses in the 2-D limit: a rigid rectangular wing of aspect ratio 20 (square
//! elements, see the README's mesh advice) at M = 0, its lift after a step in angle of attack
//! against Wagner's function φ(s) and after entering a sharp-edged gust against Küssner's
//! function ψ(s), s = U t / b.
//!
//! The 3-D responses come from Roger's approximation fitted (`rfa::fit`, as `doublet fit` and
//! `doublet run` do) to direct DPM samples: the time-domain model is
//! F = q b³ [A0 ξ + A1 (b/U) ξ' + A2 (b/U)² ξ'' + Σ_j A_{2+j} x_j], x_j' = -(U/b) β_j x_j + ξ'
//! (`src/statespace`). For a unit step of ξ at s = 0 the lag states jump to x_j(0+) = 1 (the
//! impulse of ξ') and then decay exactly as x_j = e^{-β_j s}; A1 and A2 give impulses at s = 0
//! only. So for s > 0 the state space's lift is L(s) = q b² (A0 + Σ_j A_{2+j} e^{-β_j s}) and
//! its steady value q b² A0 (the fit is exact at k = 0). The test compares L(s)/L(∞) with the
//! 2-D functions.
//!
//! The references are computed here: Wagner's φ(s) = (2/π) ∫_0^∞ F(k)/k sin(ks) dk from
//! Theodorsen's C(k) = F + iG, and Küssner's ψ(s) = (2/π) ∫_0^∞ Re[S(k) e^{-ik}]/k sin(ks) dk
//! from Sears's function S(k) = (J0 - i J1) C + i J1 (gust referred to mid-chord; e^{-ik}
//! refers it to the leading edge, where the gust front is at s = 0), both by quadrature, and
//! checked against R.T. Jones's and Sears & Sparks's exponential approximations.

use std::f64::consts::PI;
use std::path::Path;

use num_complex::Complex64;

use doublet::aero::gaf;
use doublet::input::parse;
use doublet::rfa::{self, Samples};

use crate::common::*;

/// Upper limit and step of the reference quadratures.
const K_MAX: f64 = 20.0;
const DK: f64 = 0.001;

/// f(k) on the Simpson grid over [0, K_MAX] (f(0) given separately: the integrands' limits).
fn grid(f: impl Fn(f64) -> f64, at_zero: f64) -> Vec<f64> {
    let n = (K_MAX / DK).round() as usize;
    (0..=n)
        .map(|i| if i == 0 { at_zero } else { f(i as f64 * DK) })
        .collect()
}

/// (2/π) ∫_0^K_MAX g(k) sin(ks)/k dk by Simpson's rule, g on the grid (g(0) sin(ks)/k -> g(0) s).
fn sine_integral(g: &[f64], s: f64) -> f64 {
    let n = g.len() - 1;
    let mut sum = 0.0;
    for (i, gi) in g.iter().enumerate() {
        let k = i as f64 * DK;
        let v = if i == 0 {
            gi * s
        } else {
            gi * (k * s).sin() / k
        };
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        sum += w * v;
    }
    2.0 / PI * sum * DK / 3.0
}

/// Wagner's φ(s) = 1/2 + (2/π) ∫ (F(k) - 1/2)/k sin(ks) dk (∫_0^∞ sin(ks)/k dk = π/2 takes
/// F(∞) = 1/2 out). F - 1/2 = O(k⁻²), so the part beyond K_MAX = 20 is below 1e-4.
fn wagner_table(s: &[f64]) -> Vec<f64> {
    let g = grid(|k| theodorsen_sears(k).0.re - 0.5, 0.5);
    s.iter().map(|&s| 0.5 + sine_integral(&g, s)).collect()
}

/// Küssner's ψ(s) = (2/π) ∫ Re[S(k) e^{-ik}]/k sin(ks) dk. Re[S e^{-ik}] falls like
/// 0.28 k^{-1/2}: the oscillating tail beyond K_MAX = 20 is about 0.28 K^{-3/2} (2/π)/s,
/// 2e-3/s, a tenth of the tolerance at s = 1 and less later.
fn kussner_table(s: &[f64]) -> Vec<f64> {
    let g = grid(
        |k| (theodorsen_sears(k).1 * Complex64::from_polar(1.0, -k)).re,
        1.0,
    );
    s.iter().map(|&s| sine_integral(&g, s)).collect()
}

fn jones_wagner(s: f64) -> f64 {
    1.0 - 0.165 * (-0.0455 * s).exp() - 0.335 * (-0.3 * s).exp()
}

fn sears_sparks_kussner(s: f64) -> f64 {
    1.0 - 0.5 * (-0.13 * s).exp() - 0.5 * (-s).exp()
}

/// The three-term fit of Küssner's function in Bisplinghoff, Ashley & Halfman,
/// "Aeroelasticity" (1955), Eq. (5-392).
fn bah_kussner(s: f64) -> f64 {
    1.0 - 0.236 * (-0.058 * s).exp() - 0.513 * (-0.364 * s).exp() - 0.171 * (-2.42 * s).exp()
}

/// The reference functions against their tables and approximations: Jones's two-exponential
/// Wagner function is within 0.01 of the quadrature for s >= 1 (measured 0.0066), the
/// three-term Küssner fit of Bisplinghoff, Ashley & Halfman within 0.015 (measured 0.010, at
/// s = 1); Sears & Sparks's cruder two-term form is printed (0.039 at s = 1).
#[test]
fn wagner_and_kussner_references() {
    let (c, _) = theodorsen_sears(0.5);
    assert!((c.re - 0.5979).abs() < 6e-5 && (c.im + 0.1507).abs() < 6e-5);
    let s: Vec<f64> = (0..=40).map(|i| 0.5 * i as f64).collect();
    let (phi, psi) = (wagner_table(&s), kussner_table(&s));
    let (mut dw, mut dk, mut ds) = (0.0f64, 0.0f64, 0.0f64);
    for ((s, p), q) in s.iter().zip(&phi).zip(&psi) {
        if *s >= 1.0 {
            dw = dw.max((p - jones_wagner(*s)).abs());
            dk = dk.max((q - bah_kussner(*s)).abs());
            ds = ds.max((q - sears_sparks_kussner(*s)).abs());
        }
    }
    eprintln!(
        "φ(0) = {:.4}, φ(1) = {:.4}, φ(5) = {:.4}, φ(20) = {:.4}; ψ(0) = {:.4}, ψ(1) = {:.4}, \
         ψ(5) = {:.4}, ψ(20) = {:.4}; s in [1, 20]: |φ - Jones| <= {dw:.4}, |ψ - BAH| <= \
         {dk:.4}, |ψ - Sears-Sparks| <= {ds:.4}",
        phi[0], phi[2], phi[10], phi[40], psi[0], psi[2], psi[10], psi[40]
    );
    assert!((phi[0] - 0.5).abs() < 1e-12);
    assert!(psi[0].abs() < 1e-12);
    assert!((phi[40] - 0.9366).abs() < 1e-3 && (psi[40] - 0.9312).abs() < 1e-3);
    assert!(dw < 0.01 && dk < 0.015, "{dw} {dk}");
}

/// A rigid rectangular wing of aspect ratio `ar` (chord 2b, b = 1, 4 chordwise elements and
/// square elements), M = 0, with a pure angle-of-attack mode (`tabulated`: h = 0, ∂h/∂x = -1,
/// so the upwash is w = -1 at every k: a unit change of incidence, no motion) and a gust
/// reaching the leading edge x = 0 at s = 0.
fn wing(ar: usize) -> String {
    let nchord = 4;
    let n = nchord * nchord * ar / 2;
    let zeros = vec!["0.0"; n].join(", ");
    let slopes = vec!["-1.0"; n].join(", ");
    Scenario::long_rectangular_wing(ar, nchord)
        .push(
            "aero.mode",
            &format!(
                "name = \"alpha\"\nkind = \"tabulated\"\nh_upwash = [{zeros}]\n\
                 slope_upwash = [{slopes}]\nh_doublet = [{zeros}]"
            ),
        )
        .push(
            "aero.mode",
            "name = \"gust\"\nkind = \"gust\"\nx_gust = 0.0",
        )
        .add_table(
            "rfa",
            "k = [0.0, 0.01, 0.02, 0.04, 0.07, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.7, 1.0, 1.3, 1.5]\n\
             n_lags = 4\ngust_n_lags = 6\noptimize_lags = true",
        )
        .text()
}

/// The indicial lifts, normalised by their steady values, of a wing of aspect ratio `ar`:
/// `[total lift, mid-span strip lift][alpha, gust]` at the times `times`, with the fits' worst
/// relative errors.
fn indicial_responses(ar: usize, times: &[f64]) -> ([[Vec<f64>; 2]; 2], [f64; 2]) {
    let s = parse(&wing(ar), Path::new("indicial.toml")).unwrap();
    let layout = gaf::GafLayout::new(&s.model);
    let lift = layout.row_names().iter().position(|r| r == "lift").unwrap();
    let ks = s.rfa.k_samples();
    let mut q = Vec::new();
    for &k in &ks {
        let r = s.model.solve(k);
        let total = layout.evaluate(&r);
        let strip = |m: usize| {
            let st = &r.loads[m].strips;
            // The innermost strip, next to y = 0.
            let i = (0..st.len())
                .min_by(|&a, &b| st[a].y.abs().total_cmp(&st[b].y.abs()))
                .unwrap();
            st[i].cl
        };
        q.push(vec![
            vec![total[lift][0], total[lift][1]],
            vec![strip(0), strip(1)],
        ]);
    }
    let samples = Samples {
        k: ks.clone(),
        rows: vec!["lift".into(), "midspan".into()],
        columns: vec!["alpha".into(), "gust".into()],
        gust: vec![false, true],
        n_mode_rows: 0,
        q,
        warnings: Vec::new(),
    };
    let fit = rfa::fit(&samples, &s.rfa).unwrap();
    let response = |row: usize, col: usize| -> Vec<f64> {
        let c = &fit.coefficients[row][col];
        let lags = fit.lags_of(col);
        times
            .iter()
            .map(|&t| {
                let mut v = c[0];
                for (j, beta) in lags.iter().enumerate() {
                    v += c[3 + j] * (-beta * t).exp();
                }
                v / c[0]
            })
            .collect()
    };
    (
        [
            [response(0, 0), response(0, 1)],
            [response(1, 0), response(1, 1)],
        ],
        [
            fit.motion_error.as_ref().map_or(0.0, |e| e.max_rel),
            fit.gust_error.as_ref().map_or(0.0, |e| e.max_rel),
        ],
    )
}

/// The indicial lift of the mid-span strip of AR 20 and AR 40 wings (4 x 40 and 4 x 80 square
/// elements per half wing, M = 0), each normalised by its own steady value, against Wagner's
/// φ(s) and Küssner's ψ(s).
///
/// What is measured (s in [1, 20]): the 3-D wing approaches its steady lift sooner than the
/// airfoil (its wake's trailing vorticity takes over from the shed vorticity), so φ_3D - φ and
/// ψ_3D - ψ are positive: 0.047 and 0.046 at most for the AR 20 mid-span strip from s = 2 on,
/// 0.026 and 0.026 for AR 40 (the total lift of the AR 20 wing: 0.068 and 0.067) — more than
/// the 0.03 one might expect of AR 20, so the raw AR 20 value is reported, not asserted
/// against 0.03. The excess falls like 1/AR (the AR 40 excess is 0.54-0.62 of the AR 20 one
/// for s in [4, 20], asserted in [0.45, 0.7]), so as in `tests/suite/two_dimensional_limit.rs` the
/// 2-D limit is extrapolated, φ_2D ≈ 2 φ_40 - φ_20, and that is compared:
/// - Küssner, s in [1, 20]: |ψ_2D - ψ| <= 0.008 measured, asserted < 0.015;
/// - Wagner, s in [2.5, 20]: |φ_2D - φ| <= 0.0083 measured, asserted < 0.015; s in [1, 2.5):
///   0.037 measured (at s = 1), asserted < 0.05. Early times depend on the response at
///   k ~ 1/s and above, where the fit (sampled up to k = 1.5, the mesh's limit k Δx < π/4 with
///   Δx = 0.5) extrapolates, and where the non-circulatory (apparent-mass) part, an impulse at
///   s = 0 in 2-D, is smeared by the rational fit: φ_3D overshoots at s = 1 and dips at 1.5.
///
/// The tolerances are about twice what is measured and leave the second-order remainder of
/// the extrapolation and the DPM's chordwise discretisation (4 elements) inside them; the fits'
/// own error is 0.49 % (alpha) and 0.02 % (gust) of the sampled entries.
#[test]
fn high_aspect_ratio_wing_follows_wagner_and_kussner() {
    let times: Vec<f64> = (0..=80).map(|i| 0.25 * i as f64).collect();
    let (phi, psi) = (wagner_table(&times), kussner_table(&times));
    let (r20, e20) = indicial_responses(20, &times);
    let (r40, e40) = indicial_responses(40, &times);
    eprintln!(
        "fit max rel (alpha, gust): AR 20 {:.3} %, {:.3} %; AR 40 {:.3} %, {:.3} %",
        100.0 * e20[0],
        100.0 * e20[1],
        100.0 * e40[0],
        100.0 * e40[1]
    );
    let reference = [&phi, &psi];
    let names = ["Wagner φ", "Küssner ψ"];
    // [function]: worst |φ_2D - φ| on [1, 2.5) and [2.5, 20]; raw AR 20 excess (mid-span,
    // total) from s = 2 on.
    for f in 0..2 {
        let (mut early, mut late) = ((0.0f64, 0.0), (0.0f64, 0.0));
        let (mut raw_mid, mut raw_total) = (0.0f64, 0.0f64);
        let (mut ratio_min, mut ratio_max) = (f64::INFINITY, 0.0f64);
        for (i, &t) in times.iter().enumerate() {
            if t < 1.0 {
                continue;
            }
            let r = reference[f][i];
            let extrapolated = 2.0 * r40[1][f][i] - r20[1][f][i];
            let d = (extrapolated - r).abs();
            if t < 2.5 {
                if d > early.0 {
                    early = (d, t);
                }
            } else if d > late.0 {
                late = (d, t);
            }
            if t >= 2.0 {
                raw_mid = raw_mid.max(r20[1][f][i] - r);
                raw_total = raw_total.max(r20[0][f][i] - r);
            }
            if t >= 4.0 {
                let ratio = (r40[1][f][i] - r) / (r20[1][f][i] - r);
                ratio_min = ratio_min.min(ratio);
                ratio_max = ratio_max.max(ratio);
            }
        }
        eprintln!(
            "{}: 2-D extrapolation of the mid-span strip off by {:.4} at most on s in [1, 2.5) \
             (s = {}), {:.4} on [2.5, 20] (s = {}); AR 20 excess (s >= 2): mid-span {:.4}, \
             total lift {:.4}; AR 40 / AR 20 excess on [4, 20]: {:.3}..{:.3}",
            names[f], early.0, early.1, late.0, late.1, raw_mid, raw_total, ratio_min, ratio_max
        );
        assert!(
            (0.45..0.7).contains(&ratio_min) && (0.45..0.7).contains(&ratio_max),
            "{}: the 3-D excess does not fall like 1/AR: {ratio_min}..{ratio_max}",
            names[f]
        );
        assert!(late.0 < 0.015, "{}: {late:?}", names[f]);
        let early_tol = if f == 0 { 0.05 } else { 0.015 };
        assert!(early.0 < early_tol, "{}: {early:?}", names[f]);
    }
}
