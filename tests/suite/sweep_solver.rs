//! `AeroModel::solve_sweep` (issue 24, aircraft-size meshes): each reduced frequency after
//! the first solved by GMRES preconditioned by an earlier k's single-precision LU factors
//! (and the factored ones refined by GMRES from their own) must give the pressures of the
//! double-precision factorisation, planar and non-planar (junction terms), to the tolerance
//! the solver promises, and must actually iterate (not factor every k). `solve_mixed` (one
//! D's f32 LU refined by GMRES, which `AeroModel::solve` uses on large models) is checked on
//! matrices of known singular values: refined where f32 suffices, the f64 LU where not.

use std::path::Path;

use doublet::aero::dense::{ColumnMajor, solve_in_place};
use doublet::aero::{
    AeroModel, MIXED_PRECISION_MIN_UNKNOWNS, SWEEP_TOLERANCE, SweepStep, solve_mixed,
};
use doublet::input::parse;
use num_complex::Complex64;

const KS: [f64; 8] = [0.0, 0.02, 0.1, 0.2, 0.4, 0.7, 1.0, 1.5];

fn model(surfaces: &str) -> AeroModel {
    let text = format!(
        "[reference]\nsemichord = 1.0\n[flow]\nmach = 0.5\n{surfaces}\
         [aero]\nk = [0.3]\nmoment_axis_x = 0.5\n\
         [[aero.mode]]\nname = \"heave\"\nkind = \"heave\"\n\
         [[aero.mode]]\nname = \"roll\"\nkind = \"roll\"\n\
         [[aero.mode]]\nname = \"gust\"\nkind = \"gust\"\nx_gust = 0.0\n"
    );
    parse(&text, Path::new("sweep_solver.toml"))
        .unwrap_or_else(|e| panic!("{e}"))
        .model
}

fn surface(
    name: &str,
    root: [f64; 3],
    chord: f64,
    tip: [f64; 3],
    nchord: usize,
    nspan: usize,
) -> String {
    format!(
        "[[surface]]\nname = \"{name}\"\nroot_le = {root:?}\nroot_chord = {chord}\n\
         tip_le = {tip:?}\ntip_chord = {}\nnchord = {nchord}\nnspan = {nspan}\n",
        0.6 * chord
    )
}

/// max |a - b| and max |b| over the elements.
fn largest_difference(a: &[Complex64], b: &[Complex64]) -> (f64, f64) {
    let scale = b.iter().map(|p| p.norm()).fold(0.0, f64::max);
    let e = a
        .iter()
        .zip(b)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    (e, scale)
}

fn check(model: &AeroModel) {
    let mut swept = Vec::new();
    let steps = model.solve_sweep(&KS, |r| swept.push(r));
    // The first k: its own single-precision factors, refined by GMRES (a few steps).
    assert!(
        matches!(
            steps[0],
            SweepStep::Factored {
                reduced_frequency: 0.0,
                refinement_steps: Some(1..=4)
            }
        ),
        "{steps:?}"
    );
    let iterative = steps
        .iter()
        .filter(|s| matches!(s, SweepStep::Iterative { .. }))
        .count();
    // A model this small factors where GMRES would take more than two LUs' worth of steps
    // (n / 33 m each): the low k at least go by GMRES.
    assert!(iterative >= 3, "{steps:?}");
    for (s, &k) in swept.iter().zip(&KS) {
        let direct = model.solve_double_precision(k);
        assert_eq!(s.reduced_frequency, k);
        for mode in 0..direct.pressure.len() {
            let (e, scale) = largest_difference(&s.pressure[mode], &direct.pressure[mode]);
            // GMRES stops at a relative residual of 1e-12 (SWEEP_TOLERANCE); the pressures
            // then agree to the condition number times that (measured 1e-14 .. 2e-12).
            assert!(e <= 1e-10 * scale, "k {k}: {e:e} of {scale:e} ({steps:?})");
            // CL is an area-weighted mean of Δp: within the same bound of max |Δp| (the roll
            // mode's CL is zero by symmetry, so relative to itself it is round-off).
            let (cl_s, cl_d) = (s.loads[mode].total.cl, direct.loads[mode].total.cl);
            assert!(
                (cl_s - cl_d).norm() <= 1e-10 * scale,
                "k {k}: CL {cl_s} vs {cl_d}"
            );
        }
    }
}

#[test]
fn a_swept_planar_wing_gives_each_factorisations_pressures() {
    // Both halves explicit (no symmetry): 2 x 8 x 40 = 640 unknowns.
    let wing = surface("right", [0.0, 0.0, 0.0], 2.0, [1.0, 6.0, 0.0], 8, 40)
        + &surface("left", [0.0, 0.0, 0.0], 2.0, [1.0, -6.0, 0.0], 8, 40);
    check(&model(&wing));
}

#[test]
fn a_swept_t_tail_gives_each_factorisations_pressures() {
    // A fin with a stabilizer on its tip, both halves explicit: junction terms in every D.
    let t_tail = surface("fin", [0.0, 0.0, 0.0], 2.0, [1.0, 0.0, 3.0], 8, 16)
        + &surface("right", [1.0, 0.0, 3.0], 1.2, [1.6, 3.0, 3.0], 8, 16)
        + &surface("left", [1.0, 0.0, 3.0], 1.2, [1.6, -3.0, 3.0], 8, 16);
    check(&model(&t_tail));
}

/// D = U diag(σ) V with U, V unitary (products of Householder reflections of fixed pseudo-
/// random vectors): a test matrix of known singular values.
fn with_singular_values(sigma: &[f64]) -> ColumnMajor {
    let n = sigma.len();
    // A deterministic sequence in (-1, 1) (a linear congruential generator: reproducible).
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    };
    let mut reflector = || {
        let v: Vec<Complex64> = (0..n).map(|_| Complex64::new(next(), next())).collect();
        let norm2: f64 = v.iter().map(|c| c.norm_sqr()).sum();
        (v, norm2)
    };
    // H = I - 2 v v^H / (v^H v), applied to the columns (left) or rows (right) of a.
    let reflect_left = |a: &mut [Complex64], (v, norm2): &(Vec<Complex64>, f64)| {
        for column in a.chunks_mut(n) {
            let dot: Complex64 = v.iter().zip(column.iter()).map(|(v, c)| v.conj() * c).sum();
            for (c, v) in column.iter_mut().zip(v) {
                *c -= v * (2.0 * dot / norm2);
            }
        }
    };
    let reflect_right = |a: &mut [Complex64], (v, norm2): &(Vec<Complex64>, f64)| {
        for i in 0..n {
            let dot: Complex64 = (0..n).map(|j| a[j * n + i] * v[j]).sum();
            for j in 0..n {
                a[j * n + i] -= dot * v[j].conj() * (2.0 / norm2);
            }
        }
    };
    let mut data = vec![Complex64::new(0.0, 0.0); n * n];
    for (i, s) in sigma.iter().enumerate() {
        data[i * n + i] = Complex64::new(*s, 0.0);
    }
    for _ in 0..2 {
        let (u, v) = (reflector(), reflector());
        reflect_left(&mut data, &u);
        reflect_right(&mut data, &v);
    }
    ColumnMajor { n, data }
}

fn residual(d: &ColumnMajor, x: &[Complex64], w: &[Complex64]) -> f64 {
    let n = d.n;
    (0..n)
        .map(|i| {
            let dx: Complex64 = (0..n).map(|j| d.get(i, j) * x[j]).sum();
            (w[i] - dx).norm_sqr()
        })
        .sum::<f64>()
        .sqrt()
}

fn frobenius(d: &ColumnMajor) -> f64 {
    d.data.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt()
}

fn copy(d: &ColumnMajor) -> ColumnMajor {
    ColumnMajor {
        n: d.n,
        data: d.data.clone(),
    }
}

#[test]
fn mixed_precision_refines_a_well_conditioned_system_to_the_sweep_tolerance() {
    // Condition number 2: M⁻¹D = I to the f32 round-off, so GMRES converges in a few steps.
    let sigma: Vec<f64> = (0..80).map(|i| 1.0 - 0.5 * i as f64 / 79.0).collect();
    let d = with_singular_values(&sigma);
    let w: Vec<Complex64> = (0..80)
        .map(|i| Complex64::new(1.0, 0.01 * i as f64))
        .collect();
    let mut mixed = vec![w.clone()];
    let refined = solve_mixed(copy(&d), &mut mixed, None);
    let steps = refined.map(|(_, s)| s);
    assert!(matches!(steps, Some(1..=4)), "{steps:?}");
    let norm_w = w.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
    assert!(residual(&d, &mixed[0], &w) <= SWEEP_TOLERANCE * norm_w);
    // Against the f64 LU: the error is at most the condition number (2) times the residual.
    let mut direct = vec![w.clone()];
    solve_in_place(copy(&d), &mut direct);
    let (e, scale) = largest_difference(&mixed[0], &direct[0]);
    assert!(e <= 4.0 * SWEEP_TOLERANCE * scale * 80f64.sqrt(), "{e:e}");
}

#[test]
fn mixed_precision_falls_back_to_the_double_precision_lu_when_f32_cannot_refine() {
    // Ten singular values of 1 and fifty of 1e-10: D rounded to f32 (relative 6e-8) loses
    // the small ones entirely, so its factors leave some fifty scattered eigenvalues in
    // M⁻¹D, more than REFINEMENT_STEPS GMRES steps can resolve; the f64 LU must take over.
    let sigma: Vec<f64> = (0..60).map(|i| if i < 10 { 1.0 } else { 1e-10 }).collect();
    let d = with_singular_values(&sigma);
    let w: Vec<Complex64> = (0..60)
        .map(|i| Complex64::new((i % 7) as f64, 1.0))
        .collect();
    let mut mixed = vec![w.clone()];
    assert!(solve_mixed(copy(&d), &mut mixed, None).is_none());
    // Exactly the f64 LU's solution (GMRES leaves the right-hand side as it was on failure).
    let mut direct = vec![w.clone()];
    solve_in_place(copy(&d), &mut direct);
    assert_eq!(mixed, direct);
    // Backward stable: the residual is round-off relative to ‖D‖ ‖x‖ (Higham, Thm. 9.4).
    let norm_x = mixed[0].iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
    let r = residual(&d, &mixed[0], &w);
    assert!(r <= 1e-12 * frobenius(&d) * norm_x, "{r:e}");
}

#[test]
fn a_single_solve_above_the_mixed_precision_order_gives_the_f64_pressures() {
    // Both halves explicit: 2 x 10 x 60 = 1200 unknowns, above MIXED_PRECISION_MIN_UNKNOWNS,
    // so `AeroModel::solve` factors in f32 and refines; against the f64 LU of the same D.
    let wing = surface("right", [0.0, 0.0, 0.0], 2.0, [1.0, 6.0, 0.0], 10, 60)
        + &surface("left", [0.0, 0.0, 0.0], 2.0, [1.0, -6.0, 0.0], 10, 60);
    let model = model(&wing);
    assert!(model.unknowns() >= MIXED_PRECISION_MIN_UNKNOWNS);
    let k = 0.7;
    let mixed = model.solve(k);
    let direct = model.solve_double_precision(k);
    for (ps, pd) in mixed.pressure.iter().zip(&direct.pressure) {
        let (e, scale) = largest_difference(ps, pd);
        // As in `check`: residual 1e-12, pressures to the condition number times it.
        assert!(e <= 1e-10 * scale, "{e:e} of {scale:e}");
        assert!(e > 0.0, "the f32 route was not taken");
    }
}
