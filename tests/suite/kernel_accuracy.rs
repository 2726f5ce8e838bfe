//! Accuracy of `doublet::kernel` against the mpmath table of `tools/kernel_reference.py`
//! (contour integration at 32 digits, independent of the paper's series), exact identities,
//! continuity across the regime switches and the steady limits.
//!
//! The requirement for B (Eq. 9) is `|B - B_exact| <= 1e-10 (|B_exact| + 1/(X² + r²))`; the
//! kernel checks use the bound it implies for Eq. (3).

use std::f64::consts::PI;

use doublet::kernel::{
    ASYMPTOTIC_LIMIT, QUADRATURE_Q_EDGES, QUADRATURE_SIN_PSI_EDGES, SERIES_LIMIT, b_integral,
    bessel_k1, bessel_k1_scaled, kernel, kernel_discrete, kernel_mangler, x_parameter,
};
use num_complex::Complex64;
use proptest::prelude::*;

/// Relative accuracy asked of B.
const B_TOLERANCE: f64 = 1e-10;
/// Relative accuracy asked of K1.
const K1_TOLERANCE: f64 = 1e-15;
const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// The error bound for B at (r, X) given the exact value.
fn b_bound(exact: Complex64, r: f64, x: f64) -> f64 {
    B_TOLERANCE * (exact.norm() + 1.0 / (x * x + r * r))
}

struct Table {
    b: Vec<[f64; 5]>,
    k1: Vec<[f64; 3]>,
    kernel: Vec<[f64; 6]>,
}

fn read_table() -> Table {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/kernel_reference.csv"
    );
    let text =
        std::fs::read_to_string(path).expect("reference table (run tools/kernel_reference.py)");
    let mut table = Table {
        b: Vec::new(),
        k1: Vec::new(),
        kernel: Vec::new(),
    };
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
    {
        let mut fields = line.split(',');
        let kind = fields.next().expect("row kind");
        let values: Vec<f64> = fields.map(|f| f.parse().expect("number")).collect();
        match kind {
            "B" => table
                .b
                .push(values.try_into().expect("6 fields in a B row")),
            "K1" => table
                .k1
                .push(values.try_into().expect("4 fields in a K1 row")),
            "K" => table
                .kernel
                .push(values.try_into().expect("7 fields in a K row")),
            other => panic!("unknown row kind {other}"),
        }
    }
    table
}

#[test]
fn b_integral_matches_reference_table() {
    let table = read_table();
    assert!(table.b.len() > 2000, "only {} B rows", table.b.len());
    let mut worst = (0.0, [0.0; 3]);
    let mut failures = Vec::new();
    for &[k, r, x, re, im] in &table.b {
        let exact = Complex64::new(re, im);
        let value = b_integral(k, r, x);
        let ratio = (value - exact).norm() / b_bound(exact, r, x);
        if ratio.is_nan() || ratio > 1.0 {
            failures.push(format!(
                "k={k} r={r} X={x}: {value} vs {exact}, ratio {ratio:.3}"
            ));
        }
        if ratio > worst.0 {
            worst = (ratio, [k, r, x]);
        }
    }
    println!(
        "B: {} points, worst error / bound = {:.3e} at (k, r, X) = {:?}",
        table.b.len(),
        worst.0,
        worst.1
    );
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn bessel_k1_matches_reference_table() {
    let table = read_table();
    assert!(table.k1.len() > 100);
    let mut worst: f64 = 0.0;
    for &[x, k1, scaled] in &table.k1 {
        let scaled_error = (bessel_k1_scaled(x) / scaled - 1.0).abs();
        assert!(
            scaled_error <= K1_TOLERANCE,
            "e^x K1({x}): rel. error {scaled_error:.2e}"
        );
        worst = worst.max(scaled_error);
        if k1 > 1e-300 {
            let error = (bessel_k1(x) / k1 - 1.0).abs();
            assert!(error <= K1_TOLERANCE, "K1({x}): rel. error {error:.2e}");
            worst = worst.max(error);
        }
    }
    println!(
        "K1: {} points, worst relative error {worst:.2e}",
        table.k1.len()
    );
}

#[test]
fn kernel_matches_reference_table() {
    let table = read_table();
    assert!(table.kernel.len() > 100);
    let mut worst: f64 = 0.0;
    for &[k, mach, x0, r, re, im] in &table.kernel {
        let exact = Complex64::new(re, im);
        let value = kernel(k, mach, x0, r);
        // |B| <= |K| + M/(Rρ), so the B requirement bounds the kernel error by this.
        let beta2 = 1.0 - mach * mach;
        let big_r = (x0 * x0 + beta2 * r * r).sqrt();
        let x = x_parameter(mach, x0, r);
        let rho2 = x * x + r * r;
        let bound = B_TOLERANCE * (exact.norm() + mach / (big_r * rho2.sqrt()) + 1.0 / rho2);
        let ratio = (value - exact).norm() / bound;
        assert!(
            ratio <= 1.0,
            "K(k={k}, M={mach}, x0={x0}, r={r}) = {value}, exact {exact}"
        );
        worst = worst.max(ratio);
    }
    println!(
        "K: {} points, worst error / bound = {worst:.3e}",
        table.kernel.len()
    );
}

proptest! {
    /// Eq. (21), `B_R(X) + B_R(-X) = 2 (k/r) K1(kr)`, and `B_I(X) = B_I(-X)`.
    #[test]
    fn reflection_identities(
        k in 0.0..10.0f64,
        log_r in -6.0..2.3f64,
        x in 0.0..200.0f64,
    ) {
        let r = 10f64.powf(log_r);
        let (plus, minus) = (b_integral(k, r, x), b_integral(k, r, -x));
        let full = if k == 0.0 { 2.0 / (r * r) } else { 2.0 * k / r * bessel_k1(k * r) };
        let bound = b_bound(plus, r, x) + b_bound(minus, r, x) + K1_TOLERANCE * full;
        prop_assert!((plus.re + minus.re - full).abs() <= bound,
            "B_R: {} + {} vs {}", plus.re, minus.re, full);
        prop_assert!((plus.im - minus.im).abs() <= bound, "B_I: {} vs {}", plus.im, minus.im);
    }

    /// The same in the series regime alone, where both signs of X are summed directly.
    #[test]
    fn reflection_identities_series_regime(
        q in 0.0..SERIES_LIMIT,
        psi in 0.0..1.5f64,
        log_k in -3.0..1.0f64,
    ) {
        let k = 10f64.powf(log_k);
        let rho = q / k;
        let (r, x) = (rho * psi.cos(), rho * psi.sin());
        let (plus, minus) = (b_integral(k, r, x), b_integral(k, r, -x));
        let full = 2.0 * k / r * bessel_k1(k * r);
        let bound = b_bound(plus, r, x) + b_bound(minus, r, x) + K1_TOLERANCE * full;
        prop_assert!((plus.re + minus.re - full).abs() <= bound);
        prop_assert!((plus.im - minus.im).abs() <= bound);
    }
}

#[test]
fn steady_closed_form() {
    for &r in &[0.0f64, 1e-6, 0.3, 2.0, 200.0] {
        for &x in &[-200.0f64, -3.0, -1e-8, 0.0, 1e-8, 0.5, 200.0] {
            if r == 0.0 && x >= 0.0 {
                continue;
            }
            let rho = (x * x + r * r).sqrt();
            // U_0 = 1/(ρ(ρ - X)) = (1 + X/ρ)/r².
            let exact = if x <= 0.0 {
                1.0 / (rho * (rho - x))
            } else {
                (rho + x) / (rho * r * r)
            };
            let value = b_integral(0.0, r, x);
            assert_eq!(value.im, 0.0);
            assert!(
                (value.re / exact - 1.0).abs() <= 1e-15,
                "B(0, {r}, {x}) = {value}"
            );
            // No ln k blow-up as k -> 0: B = U_0 + i U_1 + O(k² ln k), U_1 = -k/ρ (Eq. A6).
            let k = 1e-9;
            let near = b_integral(k, r, x);
            let exact = Complex64::new(exact, -k / rho);
            assert!(
                (near - exact).norm() <= b_bound(exact, r, x),
                "B({k}, {r}, {x}) = {near}"
            );
        }
    }
}

#[test]
fn steady_kernel_is_classical() {
    // At k = 0, K r² = 1 + x0/R (the steady compressible kernel).
    for &mach in &[0.0f64, 0.5, 0.9] {
        for &x0 in &[-50.0, -2.0, -0.1, 0.0, 0.1, 0.3, 2.0, 50.0] {
            for &r in &[1e-3, 0.2, 1.0, 7.0, 150.0] {
                let beta2 = 1.0 - mach * mach;
                let big_r = (x0 * x0 + beta2 * r * r).sqrt();
                // 1 + x0/R, written without cancellation for x0 < 0.
                let exact = if x0 < 0.0 {
                    beta2 / (big_r * (big_r - x0))
                } else {
                    (1.0 + x0 / big_r) / (r * r)
                };
                let value = kernel(0.0, mach, x0, r);
                let x = x_parameter(mach, x0, r);
                let rho2 = x * x + r * r;
                let bound = B_TOLERANCE * (exact + mach / (big_r * rho2.sqrt()) + 1.0 / rho2);
                assert!(
                    value.im.abs() <= bound && (value.re - exact).abs() <= bound,
                    "K(0, {mach}, {x0}, {r}) = {value}, expected {exact}"
                );
            }
        }
    }
}

#[test]
fn x_parameter_is_eq_8() {
    for &mach in &[0.0f64, 0.3, 0.9] {
        for &x0 in &[-20.0, -1.0, 0.0, 0.5, 3.0] {
            for &r in &[0.0, 0.5, 4.0] {
                let beta2 = 1.0 - mach * mach;
                let big_r = (x0 * x0 + beta2 * r * r).sqrt();
                let exact = (x0 - mach * big_r) / beta2;
                let x = x_parameter(mach, x0, r);
                assert!(
                    (x - exact).abs() <= 1e-14 * (x0.abs() + r),
                    "X({mach}, {x0}, {r}) = {x}"
                );
            }
        }
        // X = 0 exactly where x0 = M r.
        assert_eq!(x_parameter(mach, mach * 2.0, 2.0), 0.0);
    }
}

/// B just below and just above the distance `rho` (direction `sin ψ`, sign of X) agree.
fn assert_continuous(k: f64, rho: f64, sin_psi: f64, sign: f64, what: &str) {
    let at = |rho: f64| {
        let r = rho * (1.0 - sin_psi * sin_psi).sqrt();
        let x = sign * rho * sin_psi;
        (b_integral(k, r, x), r, x)
    };
    let (below, r, x) = at(rho * (1.0 - 1e-13));
    let (above, _, _) = at(rho * (1.0 + 1e-13));
    assert!(
        (below - above).norm() <= b_bound(above, r, x),
        "{what}: k={k} r={r} X={x}: {below} vs {above}"
    );
}

#[test]
fn continuous_across_regime_switches() {
    let directions = [0.0, 0.02, 0.1, 0.25, 0.45, 0.65, 0.85, 0.99, 1.0];
    let q_edges = std::iter::once(SERIES_LIMIT)
        .chain(QUADRATURE_Q_EDGES)
        .chain(std::iter::once(ASYMPTOTIC_LIMIT));
    for q in q_edges {
        for &k in &[0.3, 2.0, 10.0] {
            for &s in &directions {
                for sign in [-1.0, 1.0] {
                    if s == 1.0 && sign > 0.0 {
                        continue; // r = 0, X > 0
                    }
                    assert_continuous(k, q / k, s, sign, &format!("q = {q}"));
                }
            }
        }
    }
    // Switches in the direction sin ψ = |X|/ρ, inside each q band.
    for pair in QUADRATURE_Q_EDGES.windows(2) {
        let q = 0.5 * (pair[0] + pair[1]);
        for &s in &QUADRATURE_SIN_PSI_EDGES[1..QUADRATURE_SIN_PSI_EDGES.len() - 1] {
            for sign in [-1.0, 1.0] {
                let k = 1.3;
                let rho = q / k;
                let at = |s: f64| {
                    let (r, x) = (rho * (1.0 - s * s).sqrt(), sign * rho * s);
                    (b_integral(k, r, x), r, x)
                };
                let (below, r, x) = at(s * (1.0 - 1e-13));
                let (above, _, _) = at(s * (1.0 + 1e-13));
                assert!(
                    (below - above).norm() <= b_bound(above, r, x),
                    "sin psi = {s}, q = {q}: {below} vs {above}"
                );
            }
        }
    }
    // K1: series up to x = 1, Chebyshev expansion above. One ulp apart there the exact
    // values differ by |K1'/K1| Δx ≈ 1.7 × 2.2e-16 (DLMF 10.29.3: K1' = -K0 - K1/x).
    let (below, above) = (bessel_k1(1.0), bessel_k1(1.0 + f64::EPSILON));
    assert!((below / above - 1.0).abs() <= 2.0 * K1_TOLERANCE + 1.8 * f64::EPSILON);
}

#[test]
fn mangler_steady_replacement() {
    // At k = 0: B_R -> -B_R(0, 0, -X) - π²/(6σ²) with B_R(0, 0, -X) = 1/(2X²), B_I = 0.
    for &mach in &[0.0f64, 0.5, 0.9] {
        for &x0 in &[0.06, 0.5, 4.0] {
            for &r in &[0.0, 0.01, 0.05] {
                let sigma = 0.1;
                let beta2 = 1.0 - mach * mach;
                let big_r = (x0 * x0 + beta2 * r * r).sqrt();
                let x = x_parameter(mach, x0, r);
                assert!(x > 0.0);
                let rho = (x * x + r * r).sqrt();
                let exact =
                    mach / (big_r * rho) - 1.0 / (2.0 * x * x) - PI * PI / (6.0 * sigma * sigma);
                let value = kernel_mangler(0.0, mach, x0, r, sigma);
                assert_eq!(value.im, 0.0);
                assert!(
                    (value.re / exact - 1.0).abs() <= 1e-14,
                    "{value} vs {exact}"
                );
                // A lifting element induces a downwash on the points just behind it.
                assert!(value.re < 0.0);
                assert_eq!(kernel_discrete(0.0, mach, x0, r, sigma), value);
            }
        }
    }
}

#[test]
fn mangler_unsteady_replacement() {
    for &k in &[1e-6f64, 0.3, 2.0, 9.0] {
        for &mach in &[0.0f64, 0.7] {
            for &(x0, r) in &[(0.05, 0.0), (0.5, 0.02), (3.0, 0.09), (60.0, 0.05)] {
                let sigma = 0.1;
                let beta2 = 1.0 - mach * mach;
                let big_r = (x0 * x0 + beta2 * r * r).sqrt();
                let x = x_parameter(mach, x0, r);
                let rho = (x * x + r * r).sqrt();
                let on_axis = b_integral(k, 0.0, -x);
                let b_real = -on_axis.re - PI * PI / (6.0 * sigma * sigma)
                    + k * k * ((k * sigma / 2.0).ln() + EULER_GAMMA - 1.5);
                let b_imag = if r > 0.0 {
                    b_integral(k, r, x).im
                } else {
                    on_axis.im
                };
                let b = Complex64::new(b_real, b_imag);
                let wave = mach / (big_r * rho);
                let exact =
                    Complex64::from_polar(1.0, -k * x0) * (Complex64::from_polar(wave, k * x) + b);
                let value = kernel_mangler(k, mach, x0, r, sigma);
                let bound = B_TOLERANCE * (b.norm() + wave + 1.0 / (rho * rho) + 1.0 / (x * x));
                assert!(
                    (value - exact).norm() <= bound,
                    "k={k} M={mach} x0={x0} r={r}: {value} vs {exact}"
                );
                assert_eq!(kernel_discrete(k, mach, x0, r, sigma), value);
            }
        }
    }
    // Outside the strip behind the doublet point, the plain kernel.
    for &(x0, r) in &[(-0.5, 0.02), (0.5, 0.2), (0.5, 0.1)] {
        assert_eq!(
            kernel_discrete(0.4, 0.5, x0, r, 0.1),
            kernel(0.4, 0.5, x0, r)
        );
    }
}

#[test]
fn edge_cases_are_finite() {
    let ks = [0.0, 5e-324, 1e-310, 1e-12, 1e-6, 1.0, 10.0];
    let rs = [0.0, 1e-9, 1e-6, 1.0, 200.0];
    let xs = [-1e4, -200.0, -1.0, -1e-8, -0.0, 0.0, 1e-8, 1.0, 200.0, 1e4];
    for &k in &ks {
        for &r in &rs {
            for &x in &xs {
                let b = b_integral(k, r, x);
                if r == 0.0 && x > 0.0 {
                    assert_eq!(b.re, f64::INFINITY, "B({k}, 0, {x})");
                    assert!(b.im.is_finite());
                } else if r == 0.0 && x == 0.0 {
                    assert_eq!(b.re, f64::INFINITY, "B({k}, 0, {x})");
                } else {
                    assert!(
                        b.re.is_finite() && b.im.is_finite(),
                        "B({k}, {r}, {x}) = {b}"
                    );
                }
                for &mach in &[0.0, 0.6] {
                    if r > 0.0 || x < 0.0 {
                        let value = kernel(k, mach, x, r);
                        assert!(value.re.is_finite() && value.im.is_finite(), "K = {value}");
                    }
                    if r < 0.1 && x_parameter(mach, x, r) > 0.0 {
                        let value = kernel_discrete(k, mach, x, r, 0.1);
                        assert!(value.re.is_finite() && value.im.is_finite(), "K = {value}");
                    }
                }
            }
        }
    }
    for &x in &[1e-300, 1e-12, 1.0, 2.0, 700.0, 2000.0, 1e10] {
        assert!(bessel_k1(x).is_finite() && bessel_k1_scaled(x).is_finite());
    }
    // A negative k gives the complex conjugate.
    assert_eq!(
        b_integral(-2.0, 1.5, -0.7),
        b_integral(2.0, 1.5, -0.7).conj()
    );
}
