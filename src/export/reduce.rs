//! Reduced-order models of the continuous state space x' = A x + B u, y = C x + D u for
//! control-law design: balanced truncation and modal truncation, with their error bounds
//! and the error measured on a frequency grid.
//!
//! - Lyapunov equations A X + X Aᵀ + Q = 0 by the Bartels-Stewart method (Bartels & Stewart,
//!   "Solution of the matrix equation AX + XB = C", CACM 15(9), 1972, Algorithm 432) on the
//!   complex Schur form A = U T Uᴴ (T upper triangular): T Y + Y Tᴴ = -Uᴴ Q U is solved by
//!   back substitution, X = U Y Uᴴ. [`lyapunov_residual`] measures the result.
//! - Balanced truncation by the square-root method (Laub, Heath, Paige & Ward, IEEE TAC 32(2),
//!   1987; Tombs & Postlethwaite, Int. J. Control 46(4), 1987): P = Lc Lcᵀ, Q = Lo Loᵀ,
//!   Loᵀ Lc = U Σ Vᵀ, T_r = Lc V_r Σ_r^(-1/2), W_r = Lo U_r Σ_r^(-1/2), (A, B, C, D)_r =
//!   (W_rᵀ A T_r, W_rᵀ B, C T_r, D). Its a-priori bound ||G - G_r||∞ <= 2 Σ_{i>r} σ_i (Enns,
//!   IEEE CDC 1984; Glover, Int. J. Control 39(6), 1984). It needs a stable A: an A with
//!   eigenvalues of Re >= 0 is refused (the error names them); nothing is balanced partially.
//!   The states of a balanced model are `balanced.1..r` (unit "mixed"), in decreasing Hankel
//!   singular value.
//! - Modal truncation: the eigenmodes of A with |λ| <= band are kept in a real modal basis
//!   (a real eigenvector, or [Re v, Im v] of a complex pair, giving the 2 x 2 block
//!   [[σ, ω], [-ω, σ]]); states `mode.1..r` (unit "mixed") in increasing |λ|, a complex
//!   pair taking two consecutive names. With A = V Λ V⁻¹ diagonalizable, G - G_r =
//!   Σ_dropped C v_i w_iᵀ B / (s - λ_i) (w_iᵀ the rows of V⁻¹), so
//!   ||G - G_r||∞ <= Σ_dropped ||C v_i|| ||w_iᵀ B|| / |Re λ_i| (each term's peak over s = iω is
//!   at ω = Im λ_i; e.g. Skogestad & Postlethwaite, "Multivariable Feedback Control", 2nd ed.,
//!   § 11.3). The bound holds at ω = 0 too, so it bounds the DC-gain error. D is kept (no
//!   residualisation).
//!
//! The measured error is max over a log frequency grid of σ_max(G(iω) - G_r(iω)) (the largest
//! singular value: the norm the H∞ bounds are about), a lower estimate of the true H∞ error.

use nalgebra::{DMatrix, SymmetricEigen};
use num_complex::Complex64;
use serde_json::{Value, json};

use crate::statespace::{Signal, StateSpace};

type CMat = DMatrix<Complex64>;

/// Why a model cannot be reduced (or a step of the reduction failed). The messages name the
/// command-line options (`--order`, `--band`, `--reduce`) and what is allowed instead.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReduceError {
    #[error("A must be square and non-empty, got {rows} x {cols}")]
    NotSquare { rows: usize, cols: usize },
    #[error("A has a non-finite entry")]
    NonFinite,
    #[error("the Schur decomposition of A did not converge")]
    SchurNotConverged,
    /// An entry of T below the diagonal above round-off (of `magnitude`).
    #[error("the complex Schur form of A is not triangular (|T[{row},{col}]| = {magnitude:.3e})")]
    SchurNotTriangular {
        row: usize,
        col: usize,
        magnitude: f64,
    },
    #[error("Q must be {n} x {n}, got {rows} x {cols}")]
    LyapunovShape { n: usize, rows: usize, cols: usize },
    /// λ_i + conj(λ_j) = 0 for these two eigenvalues of A.
    #[error(
        "the Lyapunov equation is singular: eigenvalues {} and {} of A satisfy \
         λ_i + conj(λ_j) = 0 (an eigenvalue on the imaginary axis or a pair \
         mirrored about it)",
        fmt_eig(*first),
        fmt_eig(*second)
    )]
    SingularLyapunov { first: Complex64, second: Complex64 },
    /// iω I - A is singular at this ω (rad/s).
    #[error("iω I - A is singular at ω = {omega} rad/s (a pole on the axis)")]
    PoleOnTheAxis { omega: f64 },
    #[error(
        "`--order` must be between 1 and {states} (the number of states of the model), got \
         {order}"
    )]
    OrderOutOfRange { order: usize, states: usize },
    /// Balanced truncation of an A with these eigenvalues of Re >= 0.
    #[error(
        "`--reduce balanced` needs a stable A (the gramians exist only then), but A has \
         eigenvalues with Re >= 0: {} (1/s); allowed: a flight condition below the flutter \
         and divergence speeds, or `--reduce modal --band RAD_PER_S`",
        eigenvalues.iter().map(|l| fmt_eig(*l)).collect::<Vec<_>>().join(", ")
    )]
    Unstable { eigenvalues: Vec<Complex64> },
    #[error("the SVD of Loᵀ Lc failed")]
    SvdFailed,
    /// `order` Hankel singular values are not above round-off of the largest; `minimal` are.
    #[error(
        "`--order` {order} exceeds the numerically minimal order {minimal} of the model \
         (Hankel singular values below {:.1e} of the largest); allowed: 1..={minimal}",
        f64::EPSILON
    )]
    OrderAboveMinimal { order: usize, minimal: usize },
    #[error(
        "`--band` must be a positive, finite frequency in rad/s (the modes with |λ| <= band \
         are kept), got {band}"
    )]
    InvalidBand { band: f64 },
    /// Modal truncation of an A whose eigenvector matrix has this condition number.
    #[error(
        "`--reduce modal` needs a diagonalizable A, but its eigenvector matrix has condition \
         number {condition:.3e} (a defective or nearly defective eigenvalue); allowed: \
         `--reduce balanced --order N`"
    )]
    Defective { condition: f64 },
    #[error("the eigenvector matrix of A is singular")]
    SingularEigenvectors,
    #[error("the eigenvalue {} of A has no conjugate partner", fmt_eig(*eigenvalue))]
    NoConjugatePartner { eigenvalue: Complex64 },
    /// The band would drop this eigenvalue of Re >= 0.
    #[error(
        "`--band` {band} rad/s would drop the eigenvalue {} with Re >= 0, whose \
         truncation error is unbounded; allowed: a band >= {:.6} rad/s (its |λ|)",
        fmt_eig(*eigenvalue),
        eigenvalue.norm()
    )]
    DropsUnstable { band: f64, eigenvalue: Complex64 },
    /// The band is below the slowest eigenmode's |λ| (rad/s).
    #[error(
        "`--band` {band} rad/s keeps no eigenmode: the slowest has |λ| = {slowest:.6} rad/s; \
         allowed: a band >= that"
    )]
    KeepsNothing { band: f64, slowest: f64 },
    #[error("the real modal basis of A is singular")]
    SingularModalBasis,
}

fn complex(m: &DMatrix<f64>) -> CMat {
    m.map(|v| Complex64::new(v, 0.0))
}

/// The complex Schur form A = U T Uᴴ (U unitary, T upper triangular).
pub struct ComplexSchur {
    pub u: CMat,
    pub t: CMat,
}

/// Complex Schur form of a real matrix (nalgebra's Francis QR on the complex matrix, which
/// splits every 2 x 2 block, so T is triangular; entries below the diagonal are checked to be
/// at round-off level and set to zero).
pub fn complex_schur(a: &DMatrix<f64>) -> Result<ComplexSchur, ReduceError> {
    let n = a.nrows();
    if n == 0 || a.ncols() != n {
        return Err(ReduceError::NotSquare {
            rows: n,
            cols: a.ncols(),
        });
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(ReduceError::NonFinite);
    }
    let schur = nalgebra::Schur::try_new(complex(a), f64::EPSILON, 1000 * n.max(10))
        .ok_or(ReduceError::SchurNotConverged)?;
    let (u, mut t) = schur.unpack();
    let scale = a.norm().max(f64::MIN_POSITIVE);
    for j in 0..n {
        for i in j + 1..n {
            if t[(i, j)].norm() > 1e-8 * scale {
                return Err(ReduceError::SchurNotTriangular {
                    row: i,
                    col: j,
                    magnitude: t[(i, j)].norm(),
                });
            }
            t[(i, j)] = Complex64::new(0.0, 0.0);
        }
    }
    Ok(ComplexSchur { u, t })
}

/// Eigenvalues of A (from its complex Schur form).
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex64>, ReduceError> {
    let s = complex_schur(a)?;
    Ok((0..a.nrows()).map(|i| s.t[(i, i)]).collect())
}

/// Solves the Lyapunov equation A X + X Aᵀ + Q = 0 (Q symmetric) by Bartels-Stewart on the
/// complex Schur form (module documentation). Refuses when λ_i + conj(λ_j) vanishes for some
/// pair of eigenvalues (then the equation has no unique solution).
pub fn lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, ReduceError> {
    let n = a.nrows();
    if q.nrows() != n || q.ncols() != n {
        return Err(ReduceError::LyapunovShape {
            n,
            rows: q.nrows(),
            cols: q.ncols(),
        });
    }
    let ComplexSchur { u, t } = complex_schur(a)?;
    // Y = Uᴴ X U solves T Y + Y Tᴴ = F, F = -Uᴴ Q U. Entry (i, j), T upper triangular:
    // (T_ii + conj T_jj) Y_ij = F_ij - Σ_{k>i} T_ik Y_kj - Σ_{k>j} Y_ik conj(T_jk),
    // so columns go from the last and, within a column, rows from the last.
    let f = -(u.adjoint() * complex(q) * &u);
    let mut y = CMat::zeros(n, n);
    let tiny = 1e-13 * a.norm().max(f64::MIN_POSITIVE);
    for j in (0..n).rev() {
        for i in (0..n).rev() {
            let mut s = f[(i, j)];
            for k in i + 1..n {
                s -= t[(i, k)] * y[(k, j)];
            }
            for k in j + 1..n {
                s -= y[(i, k)] * t[(j, k)].conj();
            }
            let d = t[(i, i)] + t[(j, j)].conj();
            if d.norm() <= tiny {
                return Err(ReduceError::SingularLyapunov {
                    first: t[(i, i)],
                    second: t[(j, j)],
                });
            }
            y[(i, j)] = s / d;
        }
    }
    let x = (&u * y * u.adjoint()).map(|c| c.re);
    Ok((&x + x.transpose()) * 0.5)
}

/// Relative residual of A X + X Aᵀ + Q = 0:
/// ||A X + X Aᵀ + Q||_F / (2 ||A||_F ||X||_F + ||Q||_F) (round-off level for a backward-stable
/// solver: a few times 1e-16 times n).
pub fn lyapunov_residual(a: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    let r = a * x + x * a.transpose() + q;
    r.norm() / (2.0 * a.norm() * x.norm() + q.norm()).max(f64::MIN_POSITIVE)
}

/// A factor L with L Lᵀ = X of a symmetric positive semi-definite X, from its eigenvalues
/// (negative round-off eigenvalues clipped to 0): the square-root method needs any such
/// factor, not a triangular one (Laub et al. 1987, § II).
fn psd_factor(x: &DMatrix<f64>) -> DMatrix<f64> {
    let e = SymmetricEigen::new(x.clone());
    let mut l = e.eigenvectors.clone();
    for (j, &v) in e.eigenvalues.iter().enumerate() {
        let s = v.max(0.0).sqrt();
        l.column_mut(j).scale_mut(s);
    }
    l
}

/// The controllability and observability gramians P and Q (A P + P Aᵀ + B Bᵀ = 0,
/// Aᵀ Q + Q A + Cᵀ C = 0) and their relative residuals.
pub struct Gramians {
    pub p: DMatrix<f64>,
    pub q: DMatrix<f64>,
    pub residual_p: f64,
    pub residual_q: f64,
}

pub fn gramians(ss: &StateSpace) -> Result<Gramians, ReduceError> {
    let bb = &ss.b * ss.b.transpose();
    let cc = ss.c.transpose() * &ss.c;
    let at = ss.a.transpose();
    let p = lyapunov(&ss.a, &bb)?;
    let q = lyapunov(&at, &cc)?;
    Ok(Gramians {
        residual_p: lyapunov_residual(&ss.a, &bb, &p),
        residual_q: lyapunov_residual(&at, &cc, &q),
        p,
        q,
    })
}

/// G(iω) = C (iω I - A)⁻¹ B + D ([`StateSpace::frequency_response`]).
pub fn frequency_response(ss: &StateSpace, omega: f64) -> Result<CMat, ReduceError> {
    ss.frequency_response(omega)
        .map_err(|p| ReduceError::PoleOnTheAxis { omega: p.omega })
}

/// Largest singular value of a complex matrix.
pub fn sigma_max(m: &CMat) -> f64 {
    if m.is_empty() {
        return 0.0;
    }
    m.clone()
        .svd(false, false)
        .singular_values
        .iter()
        .fold(0.0, |a, &b| a.max(b))
}

/// The comparison grid: ω = 0, 60 log-spaced points per decade from 0.01 min |λ| to 100 max |λ|
/// (nonzero eigenvalues of both models), and every |Im λ| and |λ| (where lightly damped
/// peaks sit).
pub fn frequency_grid(eigs: &[Complex64]) -> Vec<f64> {
    let mags: Vec<f64> = eigs
        .iter()
        .map(|l| l.norm())
        .filter(|m| *m > 0.0 && m.is_finite())
        .collect();
    let lo = mags.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = mags.iter().copied().fold(0.0, f64::max);
    let (lo, hi) = if mags.is_empty() {
        (1e-2, 1e2)
    } else {
        (0.01 * lo, 100.0 * hi)
    };
    let decades = (hi / lo).log10();
    let count = (60.0 * decades).ceil().max(2.0) as usize;
    let mut w: Vec<f64> = (0..=count)
        .map(|i| lo * 10f64.powf(decades * i as f64 / count as f64))
        .collect();
    w.push(0.0);
    for l in eigs {
        w.push(l.im.abs());
        w.push(l.norm());
    }
    w.retain(|x| x.is_finite());
    w.sort_by(f64::total_cmp);
    w.dedup();
    w
}

/// The error of a reduced model measured on a grid.
#[derive(Debug, Clone)]
pub struct Measured {
    /// max over the grid of σ_max(G(iω) - G_r(iω)).
    pub max_error: f64,
    /// The ω (rad/s) of that maximum.
    pub at: f64,
    /// σ_max(G(0) - G_r(0)).
    pub dc_error: f64,
    /// max over the grid of σ_max(G(iω)) (an estimate of ||G||∞).
    pub max_gain: f64,
    /// The largest grid ω up to which σ_max(G - G_r) <= 1 % of `max_gain` at every grid
    /// point.
    pub band_1_percent: f64,
    pub points: usize,
    pub range: [f64; 2],
}

/// Compares G and G_r on `grid` (ascending, from 0).
pub fn measure(
    full: &StateSpace,
    reduced: &StateSpace,
    grid: &[f64],
) -> Result<Measured, ReduceError> {
    let mut m = Measured {
        max_error: 0.0,
        at: 0.0,
        dc_error: 0.0,
        max_gain: 0.0,
        band_1_percent: 0.0,
        points: grid.len(),
        range: [
            grid.first().copied().unwrap_or(0.0),
            grid.last().copied().unwrap_or(0.0),
        ],
    };
    let mut errors = Vec::with_capacity(grid.len());
    for &w in grid {
        let g = frequency_response(full, w)?;
        let e = sigma_max(&(&g - frequency_response(reduced, w)?));
        if w == 0.0 {
            m.dc_error = e;
        }
        if e > m.max_error {
            m.max_error = e;
            m.at = w;
        }
        m.max_gain = m.max_gain.max(sigma_max(&g));
        errors.push(e);
    }
    for (&w, &e) in grid.iter().zip(&errors) {
        if e > 0.01 * m.max_gain {
            break;
        }
        m.band_1_percent = w;
    }
    Ok(m)
}

/// The reduction asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Truncation {
    /// Balanced truncation to `order` states.
    Balanced { order: usize },
    /// Modal truncation keeping the eigenmodes with |λ| <= band (rad/s).
    Modal { band: f64 },
}

/// A reduced model with what the export reports about it.
#[derive(Debug, Clone)]
pub struct ReducedModel {
    pub method: Truncation,
    pub model: StateSpace,
    pub original_order: usize,
    pub order: usize,
    /// The frequency band (rad/s) the reduction preserves, and how it is defined.
    pub band: [f64; 2],
    pub band_rule: String,
    pub error_bound: f64,
    pub error_bound_formula: &'static str,
    pub measured: Measured,
    /// Balanced: the Hankel singular values of the full model, decreasing.
    pub hankel_singular_values: Option<Vec<f64>>,
    /// Balanced: relative residuals of the two Lyapunov equations.
    pub lyapunov_residuals: Option<[f64; 2]>,
    /// Modal: condition number of the (unit-column) eigenvector matrix.
    pub eigenvector_condition: Option<f64>,
    pub kept_eigenvalues: Vec<Complex64>,
    pub dropped_eigenvalues: Vec<Complex64>,
}

impl ReducedModel {
    pub fn method_name(&self) -> &'static str {
        match self.method {
            Truncation::Balanced { .. } => "balanced",
            Truncation::Modal { .. } => "modal",
        }
    }

    /// The `reduction` object of the exported model.json.
    pub fn to_json(&self) -> Value {
        let eig = |v: &[Complex64]| v.iter().map(|l| [l.re, l.im]).collect::<Vec<_>>();
        json!({
            "method": self.method_name(),
            "original_order": self.original_order,
            "order": self.order,
            "band_rad_per_s": self.band,
            "band_rule": self.band_rule,
            "error_bound": self.error_bound,
            "error_bound_formula": self.error_bound_formula,
            "measured_max_error": self.measured.max_error,
            "measured_at_rad_per_s": self.measured.at,
            "measured_dc_error": self.measured.dc_error,
            "measured_max_gain": self.measured.max_gain,
            "measured_band_1_percent_rad_per_s": self.measured.band_1_percent,
            "frequency_grid": {"points": self.measured.points, "min": self.measured.range[0],
                               "max": self.measured.range[1],
                               "norm": "largest singular value of G(iω) - G_r(iω)"},
            "hankel_singular_values": self.hankel_singular_values,
            "lyapunov_residuals": self.lyapunov_residuals
                .map(|r| json!({"controllability": r[0], "observability": r[1]})),
            "eigenvector_condition": self.eigenvector_condition,
            "kept_eigenvalues": eig(&self.kept_eigenvalues),
            "dropped_eigenvalues": eig(&self.dropped_eigenvalues),
            "states_note": match self.method {
                Truncation::Balanced { .. } => "balanced.1..r: balanced coordinates in decreasing Hankel singular value (unit mixed)",
                Truncation::Modal { .. } => "mode.1..r: real modal coordinates in increasing |λ|; a complex pair takes two consecutive names (Re v, Im v) (unit mixed)",
            },
        })
    }
}

fn fmt_eig(l: Complex64) -> String {
    format!(
        "{:.6} {} {:.6}i",
        l.re,
        if l.im < 0.0 { '-' } else { '+' },
        l.im.abs()
    )
}

fn reduced_model(
    full: &StateSpace,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    prefix: &str,
) -> StateSpace {
    let states = (1..=a.nrows())
        .map(|i| Signal {
            name: format!("{prefix}.{i}"),
            unit: "mixed".into(),
        })
        .collect();
    StateSpace {
        a,
        b,
        c,
        d: full.d.clone(),
        states,
        inputs: full.inputs.clone(),
        outputs: full.outputs.clone(),
    }
}

fn check_order(order: usize, n: usize) -> Result<(), ReduceError> {
    if order == 0 || order > n {
        return Err(ReduceError::OrderOutOfRange { order, states: n });
    }
    Ok(())
}

/// Balanced truncation to `order` states (module documentation).
pub fn balanced_truncation(ss: &StateSpace, order: usize) -> Result<ReducedModel, ReduceError> {
    let n = ss.a.nrows();
    check_order(order, n)?;
    let eigs = eigenvalues(&ss.a)?;
    let unstable: Vec<Complex64> = eigs.iter().copied().filter(|l| l.re >= 0.0).collect();
    if !unstable.is_empty() {
        return Err(ReduceError::Unstable {
            eigenvalues: unstable,
        });
    }
    let g = gramians(ss)?;
    let (model, hsv) = square_root_balancing(ss, &g, order)?;
    // Enns / Glover: ||G - G_r||∞ <= 2 Σ_{i>r} σ_i.
    let bound = 2.0 * hsv[order..].iter().sum::<f64>();
    let kept = eigenvalues(&model.a)?;
    let measured = measure_reduced(ss, &model, &eigs, &kept)?;
    Ok(ReducedModel {
        method: Truncation::Balanced { order },
        original_order: n,
        order,
        band: [0.0, measured.band_1_percent],
        band_rule: "measured: from 0 to the largest grid frequency below which \
                    σ_max(G - G_r) <= 1 % of max σ_max(G) at every grid point"
            .into(),
        error_bound: bound,
        error_bound_formula: "2 Σ discarded Hankel singular values (Enns 1984, Glover 1984)",
        measured,
        hankel_singular_values: Some(hsv),
        lyapunov_residuals: Some([g.residual_p, g.residual_q]),
        eigenvector_condition: None,
        dropped_eigenvalues: Vec::new(),
        kept_eigenvalues: kept,
        model,
    })
}

/// The balanced model of `order` states by the square-root method (module documentation),
/// and the Hankel singular values σ_i of the full model (decreasing).
fn square_root_balancing(
    ss: &StateSpace,
    g: &Gramians,
    order: usize,
) -> Result<(StateSpace, Vec<f64>), ReduceError> {
    let lc = psd_factor(&g.p);
    let lo = psd_factor(&g.q);
    // Loᵀ Lc = U Σ Vᵀ; σ_i are the Hankel singular values (sorted decreasing by nalgebra).
    let svd = (lo.transpose() * &lc).svd(true, true);
    let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
        return Err(ReduceError::SvdFailed);
    };
    let hsv: Vec<f64> = svd.singular_values.iter().copied().collect();
    if hsv[order - 1] <= f64::EPSILON * hsv[0] {
        let minimal = hsv.iter().filter(|s| **s > f64::EPSILON * hsv[0]).count();
        return Err(ReduceError::OrderAboveMinimal { order, minimal });
    }
    // T_r = Lc V_r Σ_r^(-1/2), W_r = Lo U_r Σ_r^(-1/2): W_rᵀ T_r = I.
    let s = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
        order,
        hsv[..order].iter().map(|v| 1.0 / v.sqrt()),
    ));
    let tr = &lc * vt.rows(0, order).transpose() * &s;
    let wr = &lo * u.columns(0, order) * &s;
    // (W_rᵀ A T_r, W_rᵀ B, C T_r, D).
    let ar = wr.transpose() * &ss.a * &tr;
    let br = wr.transpose() * &ss.b;
    let cr = &ss.c * &tr;
    Ok((reduced_model(ss, ar, br, cr, "balanced"), hsv))
}

/// Right eigenvectors of A (unit columns) with its eigenvalues, from the complex Schur form:
/// T y = λ_k y is solved by back substitution with y_k = 1 (as LAPACK's xTREVC), v = U y.
fn eigenvectors(a: &DMatrix<f64>) -> Result<(Vec<Complex64>, CMat), ReduceError> {
    let n = a.nrows();
    let ComplexSchur { u, t } = complex_schur(a)?;
    let small = f64::EPSILON * a.norm().max(f64::MIN_POSITIVE);
    let mut y = CMat::zeros(n, n);
    for k in 0..n {
        let l = t[(k, k)];
        y[(k, k)] = Complex64::new(1.0, 0.0);
        for i in (0..k).rev() {
            let mut s = Complex64::new(0.0, 0.0);
            for j in i + 1..=k {
                s += t[(i, j)] * y[(j, k)];
            }
            let mut d = t[(i, i)] - l;
            if d.norm() < small {
                // A repeated eigenvalue: perturb as xTREVC does (the conditioning check
                // below then tells whether A is diagonalizable).
                d = Complex64::new(small, 0.0);
            }
            y[(i, k)] = -s / d;
        }
    }
    let mut v = &u * y;
    for mut c in v.column_iter_mut() {
        let norm = c.norm();
        c.scale_mut(1.0 / norm);
    }
    Ok(((0..n).map(|i| t[(i, i)]).collect(), v))
}

/// One real mode: a real eigenvalue (one column) or a complex pair (two columns).
struct RealMode {
    /// Index of the eigenvalue (the one with Im > 0 for a pair).
    index: usize,
    /// Index of the conjugate partner of a pair.
    partner: Option<usize>,
}

/// Modal truncation keeping the eigenmodes with |λ| <= band (module documentation).
pub fn modal_truncation(ss: &StateSpace, band: f64) -> Result<ReducedModel, ReduceError> {
    if !(band.is_finite() && band > 0.0) {
        return Err(ReduceError::InvalidBand { band });
    }
    let n = ss.a.nrows();
    let (lambda, v) = eigenvectors(&ss.a)?;
    let cond = condition_number(&v);
    if cond.is_nan() || cond >= 1e10 {
        return Err(ReduceError::Defective { condition: cond });
    }
    // The rows w_iᵀ of V⁻¹ (the left eigenvectors) enter the error bound.
    let vinv = v
        .clone()
        .lu()
        .try_inverse()
        .ok_or(ReduceError::SingularEigenvectors)?;
    let modes = real_modes(&lambda)?;
    let basis = modal_basis(&lambda, &v, &modes, band);
    let bound = modal_bound(ss, &lambda, &v, &vinv, &basis.dropped, band)?;
    if basis.kept_columns == 0 {
        return Err(ReduceError::KeepsNothing {
            band,
            slowest: modes.first().map(|m| lambda[m.index].norm()).unwrap_or(0.0),
        });
    }
    let r = basis.kept_columns;
    let model = modal_model(ss, &basis.t, r)?;
    let measured = measure_reduced(ss, &model, &lambda, &basis.kept)?;
    Ok(ReducedModel {
        method: Truncation::Modal { band },
        original_order: n,
        order: r,
        band: [0.0, band],
        band_rule: "the eigenmodes with |λ| <= band are kept exactly".into(),
        error_bound: bound,
        error_bound_formula: "Σ dropped ||C v_i|| ||w_iᵀ B|| / |Re λ_i| (diagonalizable A)",
        measured,
        hankel_singular_values: None,
        lyapunov_residuals: None,
        eigenvector_condition: Some(cond),
        kept_eigenvalues: basis.kept,
        dropped_eigenvalues: basis.dropped.iter().map(|&i| lambda[i]).collect(),
        model,
    })
}

/// Condition number σ_max / σ_min of the eigenvector matrix V.
fn condition_number(v: &CMat) -> f64 {
    let sv = v.clone().svd(false, false).singular_values;
    let smax = sv.iter().fold(0.0f64, |a, &b| a.max(b));
    let smin = sv.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    smax / smin
}

/// The real modes of the eigenvalues `lambda` of a real A, each complex eigenvalue paired
/// with its conjugate, in increasing |λ|.
fn real_modes(lambda: &[Complex64]) -> Result<Vec<RealMode>, ReduceError> {
    let n = lambda.len();
    let scale = lambda.iter().fold(0.0f64, |a, l| a.max(l.norm()));
    let mut used = vec![false; n];
    let mut modes = Vec::new();
    for i in 0..n {
        if used[i] {
            continue;
        }
        used[i] = true;
        let l = lambda[i];
        if l.im.abs() <= 1e-9 * l.norm().max(1e-300 * scale) {
            modes.push(RealMode {
                index: i,
                partner: None,
            });
            continue;
        }
        let partner = conjugate_partner(lambda, &used, l)?;
        used[partner] = true;
        let (index, partner) = if l.im > 0.0 {
            (i, partner)
        } else {
            (partner, i)
        };
        modes.push(RealMode {
            index,
            partner: Some(partner),
        });
    }
    modes.sort_by(|a, b| lambda[a.index].norm().total_cmp(&lambda[b.index].norm()));
    Ok(modes)
}

/// The unused eigenvalue nearest conj(l), if within 1e-6 |l| of it.
fn conjugate_partner(
    lambda: &[Complex64],
    used: &[bool],
    l: Complex64,
) -> Result<usize, ReduceError> {
    (0..lambda.len())
        .filter(|&j| !used[j])
        .min_by(|&a, &b| {
            (lambda[a] - l.conj())
                .norm()
                .total_cmp(&(lambda[b] - l.conj()).norm())
        })
        .filter(|&j| (lambda[j] - l.conj()).norm() <= 1e-6 * l.norm())
        .ok_or(ReduceError::NoConjugatePartner { eigenvalue: l })
}

/// The real modal basis T (T⁻¹ A T block diagonal) in the order of the modes, and which
/// eigenvalues the band keeps.
struct ModalBasis {
    t: DMatrix<f64>,
    /// The kept modes' columns of T: the leading ones (the modes go in increasing |λ|).
    kept_columns: usize,
    kept: Vec<Complex64>,
    /// Indices of the dropped eigenvalues, in the order of the modes.
    dropped: Vec<usize>,
}

fn modal_basis(lambda: &[Complex64], v: &CMat, modes: &[RealMode], band: f64) -> ModalBasis {
    let n = v.nrows();
    let mut basis = ModalBasis {
        t: DMatrix::zeros(n, n),
        kept_columns: 0,
        kept: Vec::new(),
        dropped: Vec::new(),
    };
    let mut col = 0;
    for m in modes {
        let keep = lambda[m.index].norm() <= band;
        col += real_columns(v, m, &mut basis.t, col);
        for i in std::iter::once(m.index).chain(m.partner) {
            if keep {
                basis.kept.push(lambda[i]);
            } else {
                basis.dropped.push(i);
            }
        }
        if keep {
            basis.kept_columns = col;
        }
    }
    basis
}

/// Writes the real columns of mode `m` into `t` from column `col` on and returns their
/// number: the eigenvector of a real eigenvalue made real, or [Re v, Im v] of a pair.
fn real_columns(v: &CMat, m: &RealMode, t: &mut DMatrix<f64>, col: usize) -> usize {
    let vi = v.column(m.index);
    if m.partner.is_some() {
        for r in 0..v.nrows() {
            t[(r, col)] = vi[r].re;
            t[(r, col + 1)] = vi[r].im;
        }
        return 2;
    }
    // v of a real eigenvalue of a real A is a complex multiple of a real vector: turn its
    // largest component real.
    let big = vi.iter().fold(Complex64::new(0.0, 0.0), |a, &b| {
        if b.norm() > a.norm() { b } else { a }
    });
    let phase = big.conj() / big.norm();
    for r in 0..v.nrows() {
        t[(r, col)] = (vi[r] * phase).re;
    }
    1
}

/// The a-priori bound Σ_dropped ||C v_i|| ||w_iᵀ B|| / |Re λ_i| (module documentation); an
/// eigenvalue of Re >= 0 cannot be dropped (its term is unbounded).
fn modal_bound(
    ss: &StateSpace,
    lambda: &[Complex64],
    v: &CMat,
    vinv: &CMat,
    dropped: &[usize],
    band: f64,
) -> Result<f64, ReduceError> {
    let cc = complex(&ss.c);
    let bc = complex(&ss.b);
    let mut bound = 0.0;
    for &i in dropped {
        let cv = (&cc * v.column(i)).norm();
        let wb = (vinv.row(i) * &bc).norm();
        let re = lambda[i].re;
        if re >= 0.0 {
            return Err(ReduceError::DropsUnstable {
                band,
                eigenvalue: lambda[i],
            });
        }
        bound += cv * wb / re.abs();
    }
    Ok(bound)
}

/// (T⁻¹ A T, T⁻¹ B, C T) on the first r columns of the real modal basis T (the kept modes).
fn modal_model(ss: &StateSpace, t: &DMatrix<f64>, r: usize) -> Result<StateSpace, ReduceError> {
    let tinv = t
        .clone()
        .lu()
        .try_inverse()
        .ok_or(ReduceError::SingularModalBasis)?;
    let am = &tinv * &ss.a * t;
    let bm = &tinv * &ss.b;
    let cm = &ss.c * t;
    Ok(reduced_model(
        ss,
        am.view((0, 0), (r, r)).into_owned(),
        bm.rows(0, r).into_owned(),
        cm.columns(0, r).into_owned(),
        "mode",
    ))
}

/// The error of `reduced` on the frequency grid of the full model's eigenvalues and the
/// reduced one's.
fn measure_reduced(
    full: &StateSpace,
    reduced: &StateSpace,
    full_eigenvalues: &[Complex64],
    reduced_eigenvalues: &[Complex64],
) -> Result<Measured, ReduceError> {
    let mut all = full_eigenvalues.to_vec();
    all.extend(reduced_eigenvalues.iter().copied());
    measure(full, reduced, &frequency_grid(&all))
}

/// Runs `method` on `ss`.
pub fn reduce(ss: &StateSpace, method: Truncation) -> Result<ReducedModel, ReduceError> {
    match method {
        Truncation::Balanced { order } => balanced_truncation(ss, order),
        Truncation::Modal { band } => modal_truncation(ss, band),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toy() -> StateSpace {
        // A stable 4-state system with a complex pair and two real poles.
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                -0.5, 10.0, 0.3, 0.0, -10.0, -0.5, 0.0, 0.1, 0.0, 0.0, -3.0, 0.2, 0.0, 0.0, 0.0,
                -200.0,
            ],
        );
        let b = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 0.5, 2.0, -1.0]);
        let c = DMatrix::from_row_slice(2, 4, &[1.0, 0.0, 1.0, 0.3, 0.0, 1.0, 0.0, 1.0]);
        let d = DMatrix::zeros(2, 2);
        let sig = |n: &str| Signal {
            name: n.into(),
            unit: "1".into(),
        };
        StateSpace {
            a,
            b,
            c,
            d,
            states: (0..4).map(|i| sig(&format!("x{i}"))).collect(),
            inputs: vec![sig("u1"), sig("u2")],
            outputs: vec![sig("y1"), sig("y2")],
        }
    }

    #[test]
    fn export_lyapunov_residual_is_round_off() {
        let ss = toy();
        let g = gramians(&ss).unwrap();
        assert!(
            g.residual_p < 1e-14 && g.residual_q < 1e-14,
            "{} {}",
            g.residual_p,
            g.residual_q
        );
    }

    #[test]
    fn export_balanced_bound_holds() {
        let ss = toy();
        for r in 1..4 {
            let red = balanced_truncation(&ss, r).unwrap();
            assert!(red.measured.max_error <= red.error_bound * (1.0 + 1e-9));
        }
        let full = balanced_truncation(&ss, 4).unwrap();
        assert!(full.measured.max_error <= 1e-10 * full.measured.max_gain);
    }

    #[test]
    fn export_modal_keeps_slow_modes() {
        let ss = toy();
        let red = modal_truncation(&ss, 50.0).unwrap();
        assert_eq!(red.order, 3);
        assert!(red.measured.max_error <= red.error_bound * (1.0 + 1e-9));
        assert!(modal_truncation(&ss, 1.0).is_err());
        assert!(modal_truncation(&ss, -1.0).is_err());
    }

    /// x' = a x + b u, y = c x (one state, input and output).
    fn scalar(a: f64, b: f64, c: f64) -> StateSpace {
        let one = |v: f64| DMatrix::from_element(1, 1, v);
        let sig = |n: &str| Signal {
            name: n.into(),
            unit: "1".into(),
        };
        StateSpace {
            a: one(a),
            b: one(b),
            c: one(c),
            d: one(0.0),
            states: vec![sig("x")],
            inputs: vec![sig("u")],
            outputs: vec![sig("y")],
        }
    }

    fn message<T>(r: Result<T, ReduceError>) -> String {
        r.err().expect("an error").to_string()
    }

    #[test]
    fn export_schur_refuses_empty_and_non_finite_a() {
        assert_eq!(
            message(complex_schur(&DMatrix::zeros(0, 0))),
            "A must be square and non-empty, got 0 x 0"
        );
        assert_eq!(
            message(complex_schur(&DMatrix::from_element(2, 2, f64::NAN))),
            "A has a non-finite entry"
        );
    }

    #[test]
    fn export_lyapunov_refuses_wrong_q_and_singular_equations() {
        let a = DMatrix::from_element(1, 1, 0.0);
        assert_eq!(
            message(lyapunov(&a, &DMatrix::zeros(2, 3))),
            "Q must be 1 x 1, got 2 x 3"
        );
        assert_eq!(
            message(lyapunov(&a, &DMatrix::identity(1, 1))),
            "the Lyapunov equation is singular: eigenvalues 0.000000 + 0.000000i and \
             0.000000 + 0.000000i of A satisfy λ_i + conj(λ_j) = 0 (an eigenvalue on the \
             imaginary axis or a pair mirrored about it)"
        );
    }

    #[test]
    fn export_frequency_response_refuses_a_pole_on_the_axis() {
        assert_eq!(
            message(frequency_response(&scalar(0.0, 1.0, 1.0), 0.0)),
            "iω I - A is singular at ω = 0 rad/s (a pole on the axis)"
        );
    }

    #[test]
    fn export_balanced_refusals_name_the_allowed_orders() {
        assert_eq!(
            message(balanced_truncation(&toy(), 5)),
            "`--order` must be between 1 and 4 (the number of states of the model), got 5"
        );
        assert_eq!(
            message(balanced_truncation(&scalar(1.0, 1.0, 1.0), 1)),
            "`--reduce balanced` needs a stable A (the gramians exist only then), but A has \
             eigenvalues with Re >= 0: 1.000000 + 0.000000i (1/s); allowed: a flight condition \
             below the flutter and divergence speeds, or `--reduce modal --band RAD_PER_S`"
        );
        // The second state is neither controllable nor observable.
        let mut ss = toy();
        ss.a = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-1.0, -2.0]));
        ss.b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
        ss.c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
        ss.d = DMatrix::zeros(1, 1);
        assert_eq!(
            message(balanced_truncation(&ss, 2)),
            "`--order` 2 exceeds the numerically minimal order 1 of the model (Hankel singular \
             values below 2.2e-16 of the largest); allowed: 1..=1"
        );
    }

    #[test]
    fn export_modal_refusals_name_the_allowed_bands() {
        assert_eq!(
            message(modal_truncation(&toy(), f64::NAN)),
            "`--band` must be a positive, finite frequency in rad/s (the modes with |λ| <= band \
             are kept), got NaN"
        );
        assert_eq!(
            message(modal_truncation(&scalar(2.0, 1.0, 1.0), 1.5)),
            "`--band` 1.5 rad/s would drop the eigenvalue 2.000000 + 0.000000i with Re >= 0, \
             whose truncation error is unbounded; allowed: a band >= 2.000000 rad/s (its |λ|)"
        );
        assert_eq!(
            message(modal_truncation(&scalar(-3.0, 1.0, 1.0), 1.0)),
            "`--band` 1 rad/s keeps no eigenmode: the slowest has |λ| = 3.000000 rad/s; \
             allowed: a band >= that"
        );
        // A Jordan block: one eigenvector for the double eigenvalue -1.
        let mut ss = toy();
        ss.a = DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, 0.0, -1.0]);
        ss.b = DMatrix::identity(2, 2);
        ss.c = DMatrix::identity(2, 2);
        let err = modal_truncation(&ss, 10.0).unwrap_err();
        let ReduceError::Defective { condition } = err else {
            panic!("{err}")
        };
        assert_eq!(
            err.to_string(),
            format!(
                "`--reduce modal` needs a diagonalizable A, but its eigenvector matrix has \
                 condition number {condition:.3e} (a defective or nearly defective eigenvalue); \
                 allowed: `--reduce balanced --order N`"
            )
        );
    }
}
