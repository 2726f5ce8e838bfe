//! The Clarabel call for one entry's problem, and its status check.

use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus};

use super::problem::{EntryProblem, least_squares_data, scale_columns};

/// Solver options: quiet, and tighter than the defaults (1e-8) since the problem has only
/// equality (zero-cone) rows and converges in a few iterations; the residual variables keep it
/// well conditioned, so these tolerances are reached.
pub fn solver_settings() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        tol_gap_abs: 1e-11,
        tol_gap_rel: 1e-11,
        tol_feas: 1e-11,
        max_iter: 100,
        ..DefaultSettings::default()
    }
}

/// What went wrong in one solve (the caller adds the entry and the k range).
#[derive(Debug, Clone, PartialEq)]
pub enum SolveFailure {
    /// The problem data were refused (dimensions or settings).
    Setup(String),
    /// The solver stopped with a status other than `Solved`.
    Status(SolverStatus),
}

impl std::fmt::Display for SolveFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolveFailure::Setup(m) => write!(f, "the solver refused the problem: {m}"),
            SolveFailure::Status(s) => write!(f, "solver status {s:?} (not Solved)"),
        }
    }
}

/// Solves the problem and returns the entry's coefficients (all 3 + nL terms, in Q's units).
pub fn solve(problem: &EntryProblem) -> Result<Vec<f64>, SolveFailure> {
    let (p, q, a, b, cones) = problem.clarabel_data();
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, solver_settings())
        .map_err(|e| SolveFailure::Setup(e.to_string()))?;
    solver.solve();
    let solution = &solver.solution;
    if solution.status != SolverStatus::Solved {
        return Err(SolveFailure::Status(solution.status));
    }
    let x = &solution.x[..problem.n_unknowns()];
    if x.iter().any(|v| !v.is_finite()) {
        return Err(SolveFailure::Status(SolverStatus::NumericalError));
    }
    Ok(problem.coefficients(x))
}

/// min |M x - d|² subject to M_e x = d_e (`rows` M, `exact_rows` M_e), by Clarabel in the
/// form of [`super::problem`]: the columns scaled to unit norm and the data to unit size first,
/// so that the solver's tolerances mean the same for every problem. Used by the iterations of
/// [`super::minimum_state`].
pub fn least_squares(
    mut rows: Vec<Vec<f64>>,
    rhs: &[f64],
    mut exact_rows: Vec<Vec<f64>>,
    exact_rhs: &[f64],
) -> Result<Vec<f64>, SolveFailure> {
    let nx = rows.first().or(exact_rows.first()).map_or(0, Vec::len);
    let column_scale = scale_columns(nx, &mut rows, &mut exact_rows);
    let size = rhs
        .iter()
        .chain(exact_rhs)
        .fold(0.0f64, |a, v| a.max(v.abs()));
    let size = if size > 0.0 { size } else { 1.0 };
    let rhs: Vec<f64> = rhs.iter().map(|v| v / size).collect();
    let exact_rhs: Vec<f64> = exact_rhs.iter().map(|v| v / size).collect();
    let (p, q, a, b, cones) = least_squares_data(nx, &rows, &rhs, &exact_rows, &exact_rhs);
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, solver_settings())
        .map_err(|e| SolveFailure::Setup(e.to_string()))?;
    solver.solve();
    let solution = &solver.solution;
    // AlmostSolved (the reduced tolerances, 1e-5 relative) is close enough for one step of
    // an iteration that the next step corrects; the entry fits keep to Solved.
    if !matches!(
        solution.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    ) {
        return Err(SolveFailure::Status(solution.status));
    }
    let x = &solution.x[..nx];
    if x.iter().any(|v| !v.is_finite()) {
        return Err(SolveFailure::Status(SolverStatus::NumericalError));
    }
    Ok(x.iter()
        .zip(&column_scale)
        .map(|(x, s)| x * s * size)
        .collect())
}
