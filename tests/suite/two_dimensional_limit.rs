//! The high aspect ratio limit: the mid-span strip of a long rectangular wing against
//! Theodorsen's exact 2-D thin-airfoil theory.
//!
//! Theodorsen (NACA Report 496), for h positive up, pitch α nose up about x = a (in semichords
//! from mid-chord), time dependence e^{iωt}, and c_l = L / (q 2b):
//!   heave (h/b = 1):  c_l = π k² - 2π i k C(k)
//!   pitch (α = 1):    c_l = π (i k + a k²) + 2π C(k) (1 + (1/2 - a) i k)
//! with C(k) = H1⁽²⁾(k) / (H1⁽²⁾(k) + i H0⁽²⁾(k)).

use std::f64::consts::PI;
use std::path::Path;

use doublet::input::parse;
use num_complex::Complex64;

use crate::common::*;

#[test]
fn theodorsen_function_matches_its_table() {
    // Theodorsen's function as tabulated (e.g. Bisplinghoff, Ashley & Halfman, Table 5-1).
    for (k, f, g) in [
        (0.1, 0.8319, -0.1723),
        (0.5, 0.5979, -0.1507),
        (1.0, 0.5394, -0.1003),
    ] {
        let c = theodorsen(k);
        assert!(
            (c.re - f).abs() < 6e-5 && (c.im - g).abs() < 6e-5,
            "C({k}) = {c}"
        );
    }
}

/// c_l of the mid-span strip of a rectangular wing of aspect ratio `ar` (chord 2b, `nchord`
/// chordwise elements, square elements), heave and pitch about the quarter chord
/// (a = -1/2). The DPM wants elements no wider than long: a point doublet stands for its
/// strip only while the strip is narrow compared with the chordwise spacing (Eq. 26's
/// discrete sum of the neighbouring strips assumes it).
fn midspan_cl(ar: usize, nchord: usize, k: f64) -> (Complex64, Complex64) {
    let text = Scenario::long_rectangular_wing(ar, nchord)
        .set("aero.k", vec![k])
        .push("aero.mode", "name = \"heave\"\nkind = \"heave\"")
        .push(
            "aero.mode",
            "name = \"pitch\"\nkind = \"pitch\"\naxis_x = 0.5",
        )
        .text();
    let s = parse(&text, Path::new("high_ar.toml")).unwrap();
    let r = s.model.solve(k);
    (r.loads[0].strips[0].cl, r.loads[1].strips[0].cl)
}

/// The mid-span strip differs from the 2-D airfoil by a 3-D correction falling like 1/AR and
/// by the DPM's chordwise discretisation error, first order in the element length (measured:
/// at k = 1 the error halves from 4 to 8 to 16 elements). Modelling c_l(AR, Nx) = c_2D + a/AR
/// + b/Nx, the runs (AR, Nx) = (20, 8), (40, 8), (20, 16) give c_2D = 2 c(40,8) + 2 c(20,16)
/// - 3 c(20,8). What remains is second order in both; the bound, 1 % of |c_l|, is about the
/// size of the first-order terms' own change between the two finest meshes.
#[test]
fn long_wing_midspan_approaches_theodorsen() {
    for k in [0.2, 0.5, 1.0] {
        let c = theodorsen(k);
        let heave_2d = PI * k * k - 2.0 * PI * Complex64::i() * k * c;
        let a = -0.5;
        let pitch_2d = PI * (Complex64::i() * k + a * k * k)
            + 2.0 * PI * c * (1.0 + (0.5 - a) * Complex64::i() * k);
        let (h_a, p_a) = midspan_cl(20, 8, k);
        let (h_b, p_b) = midspan_cl(40, 8, k);
        let (h_c, p_c) = midspan_cl(20, 16, k);
        let h = 2.0 * h_b + 2.0 * h_c - 3.0 * h_a;
        let p = 2.0 * p_b + 2.0 * p_c - 3.0 * p_a;
        let (eh, ep) = (
            (h - heave_2d).norm() / heave_2d.norm(),
            (p - pitch_2d).norm() / pitch_2d.norm(),
        );
        let raw = (h_a - heave_2d).norm() / heave_2d.norm();
        println!(
            "k = {k}: heave {h:.4} vs 2-D {heave_2d:.4} ({eh:.4}, raw AR 20 {raw:.4}); pitch {p:.4} vs {pitch_2d:.4} ({ep:.4})"
        );
        // Each refinement moves towards 2-D.
        assert!((h_b - heave_2d).norm() < (h_a - heave_2d).norm());
        assert!((h_c - heave_2d).norm() < (h_a - heave_2d).norm());
        assert!(eh < 0.01 && ep < 0.01, "k = {k}: {eh} {ep}");
    }
}
