//! The numbers Ueda & Dowell (1982) print, and the steady convergence they describe.

use std::path::Path;

use doublet::input::parse;
use doublet::pipeline::Case;
use num_complex::Complex64;

use crate::common::Scenario;

/// The contract's AR 2 rectangular wing ([`Scenario::ar2_wing`], chord 2 = 2b, semispan 2) on
/// `nchord` x `nspan` elements per half, pitching about mid-chord at `mach`, one `k`.
fn rectangular_ar2(nchord: i64, nspan: i64, mach: f64, k: f64) -> Case {
    let case = Scenario::ar2_wing()
        .remove("name")
        .remove("control_surface")
        .remove("rfa")
        .set("flow.mach", mach)
        .set("surface[0].nchord", nchord)
        .set("surface[0].nspan", nspan)
        .set("aero.k", vec![k])
        .modes(&["pitch"]);
    parse(&case.text(), Path::new("rectangular_ar2.toml")).expect("valid scenario")
}

fn pitch_cl(s: &Case, k: f64) -> Complex64 {
    s.model.solve(k).loads[0].cl
}

/// Paper, text under Fig. 5: "even two spanwise elements give favorable value of
/// CL = 2.4 + 3.2i while for the 10 spanwise elements the total lift coefficient is
/// CL = 2.1 + 3.4i" (k = 1, M = 0, Nx = 5). Printed to one decimal, so each part must round
/// to the printed digit: |error| <= 0.05.
#[test]
fn pitching_rectangular_wing_matches_the_printed_lift() {
    for (nspan, printed) in [
        (2, Complex64::new(2.4, 3.2)),
        (10, Complex64::new(2.1, 3.4)),
    ] {
        let cl = pitch_cl(&rectangular_ar2(5, nspan, 0.0, 1.0), 1.0);
        println!("Ny = {nspan}: CL = {cl:.4} (paper {printed})");
        assert!(
            (cl.re - printed.re).abs() <= 0.05,
            "Re CL {cl} vs {printed}"
        );
        assert!(
            (cl.im - printed.im).abs() <= 0.05,
            "Im CL {cl} vs {printed}"
        );
    }
}

/// Paper Fig. 4b: the steady lift slope falls slowly as strips are refined. The DPM's
/// spanwise error is O(1/Ny), so a Richardson extrapolation of Ny = 40 and 80 estimates the
/// converged value; lifting-surface theory gives 2.47-2.48 per rad for AR 2 (e.g. Lawrence,
/// and the extrapolated DLM of PanelAero in tests/data: 2.4725).
#[test]
fn steady_lift_slope_converges_to_the_lifting_surface_value() {
    let slopes: Vec<f64> = [10, 20, 40, 80]
        .iter()
        .map(|&n| pitch_cl(&rectangular_ar2(5, n, 0.0, 0.0), 0.0).re)
        .collect();
    println!("CL_alpha for Ny = 10, 20, 40, 80: {slopes:?}");
    assert!(
        slopes.windows(2).all(|w| w[1] < w[0]),
        "monotone from above"
    );
    // Successive differences halve for an O(1/N) error.
    let ratios: Vec<f64> = slopes
        .windows(3)
        .map(|w| (w[0] - w[1]) / (w[1] - w[2]))
        .collect();
    assert!(
        ratios.iter().all(|r| (1.6..2.4).contains(r)),
        "first-order convergence: {ratios:?}"
    );
    let extrapolated = 2.0 * slopes[3] - slopes[2];
    println!("extrapolated CL_alpha = {extrapolated:.4}");
    assert!((2.465..=2.485).contains(&extrapolated), "{extrapolated}");
}

/// Göthert's rule, exactly: at k = 0 the compressible kernel of a wing equals β² times the
/// incompressible kernel of the wing with its spans scaled by β (r -> β r, σ -> β σ, and the
/// Mangler term of Eq. 27 scales the same way), so CL(M) = CL(0, span · β) / β to round-off.
#[test]
fn steady_compressible_lift_follows_gotherts_rule() {
    let wing = |mach: f64, semispan: f64| {
        let text = format!(
            r#"
[reference]
semichord = 1.0
[flow]
mach = {mach}
[[surface]]
name = "wing"
root_le = [0.0, 0.0]
root_chord = 2.0
tip_le = [{tip_x}, {semispan}]
tip_chord = 1.2
nchord = 6
nspan = 7
mirror = true
[aero]
k = [0.0]
moment_axis_x = 0.5
[[aero.mode]]
name = "alpha"
kind = "pitch"
axis_x = 0.5
"#,
            tip_x = 0.9
        );
        parse(&text, Path::new("gothert.toml")).unwrap()
    };
    for mach in [0.3, 0.6, 0.85] {
        let beta = (1.0_f64 - mach * mach).sqrt();
        let compressible = wing(mach, 3.0).model.solve(0.0).loads[0].clone();
        let incompressible = wing(0.0, 3.0 * beta).model.solve(0.0).loads[0].clone();
        let cl_rule = incompressible.cl / beta;
        let cm_rule = incompressible.cm / beta;
        println!(
            "M = {mach}: CL = {:.6}, Gothert {:.6}",
            compressible.cl.re, cl_rule.re
        );
        assert!((compressible.cl - cl_rule).norm() < 1e-10 * cl_rule.norm());
        assert!((compressible.cm - cm_rule).norm() < 1e-10 * cm_rule.norm());
        // Prandtl-Glauert's growth of the lift is there (weaker than 1/β for a finite wing).
        assert!(compressible.cl.re > incompressible.cl.re);
    }
}

/// The steady case is the k -> 0 limit of the same kernel (no separate vortex lattice):
/// the solution is continuous at k = 0 and the lift's imaginary part is O(k).
#[test]
fn steady_solution_is_the_limit_of_the_unsteady_one() {
    let s = rectangular_ar2(5, 6, 0.5, 0.0);
    let steady = pitch_cl(&s, 0.0);
    for k in [1e-3, 1e-5, 1e-7] {
        let cl = pitch_cl(&s, k);
        println!("k = {k:e}: CL = {cl:.8}, steady {steady:.8}");
        // Re CL departs as k² ln k, Im CL as k: both bounded by 10 k CLα here.
        assert!((cl - steady).norm() < 10.0 * k * steady.norm(), "k = {k}");
    }
}
