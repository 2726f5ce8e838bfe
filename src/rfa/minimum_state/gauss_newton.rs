//! Variable projection with Levenberg-Marquardt steps: the minimum-state fit at fixed lags,
//! D and E moved together.
//!
//! The alternating steps move D or E with the other held, and crawl along the valley where the
//! two trade off (Tiffany & Adams, NASA TP-2776, § 3, note the slow convergence: 2000
//! alternating iterations on the Goland wing still had not settled). Here the unknowns of
//! each fitted row (its free polynomial terms and its row of D), in which the model is linear,
//! are eliminated: for any E they are the least-squares values (one linear solve per row), and
//! the outer iteration moves E only (Golub & Pereyra, SIAM J. Numer. Anal. 10, 1973). Its step
//! is the Gauss-Newton step of the whole problem with the row unknowns undamped, which is
//! Kaufman's approximation of the projected Jacobian (BIT 15, 1975; Ruhe & Wedin, SIAM Rev.
//! 22, 1980); E is damped as Marquardt (1963) does, scaled by the diagonal, with Nielsen's
//! update of the damping (Madsen, Nielsen & Tingleff, "Methods for non-linear least squares
//! problems", 2004, § 3.2). The normal equations have the block-arrow structure of bundle
//! adjustment (row blocks couple only to E), so the rows are eliminated block by block and only
//! the Schur complement on E (m x columns) is factored densely.
//!
//! The equality constraints (exact at k = 0, `exact_at_k`) are eliminated through each
//! entry's polynomial terms. With M the exact samples' rows of [1, p, p²] (real and imaginary
//! parts), H the same rows of the lag terms g_j and q* the entry's exact values,
//!
//! ```text
//! A = M⁺ (q* - H d) + N a,   d_j = D_rj E_jc,   N an orthonormal basis of M's null space,
//! ```
//!
//! so every iterate satisfies them exactly, and entry (r, c) becomes
//! o(k) + P̃(k) a + Σ_j g̃_j(k) D_rj E_jc with o = [1 p p²] M⁺ q*, P̃ = [1 p p²] N and
//! g̃_j = g_j - [1 p p²] M⁺ H_:j: the same bilinear form, now without constraints. This needs
//! the constraints to fit in the polynomial terms (at most `n_poly` exact real equations per
//! entry, M of full rank); [`Reduced::new`] returns `None` otherwise and the fit keeps to the
//! alternating steps.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use rayon::prelude::*;

use super::{Data, Partial, lag_terms};

/// The constraint-free form of the problem at one set of lags (module documentation).
pub(super) struct Reduced {
    n_poly: usize,
    /// Free polynomial terms per entry: n_poly minus the exact real equations.
    n_free: usize,
    /// `[l][t]`: P̃_t(k_l).
    poly: Vec<Vec<Complex64>>,
    /// `[l][j]`: g̃_j(k_l).
    lag: Vec<Vec<Complex64>>,
    /// `[l][s]`: [1, p, p²] at k_l (the first n_poly).
    monomials: Vec<Vec<Complex64>>,
    /// M⁺ (n_poly x exact equations), M⁺ H (n_poly x m), N (n_poly x n_free).
    right_inverse: DMatrix<f64>,
    right_inverse_lag: DMatrix<f64>,
    null: DMatrix<f64>,
    /// The exact equations: sample index and whether it is the imaginary part.
    exact: Vec<(usize, bool)>,
}

impl Reduced {
    pub(super) fn new(data: &Data, lags: &[f64]) -> Option<Reduced> {
        let np = data.n_poly;
        let m = lags.len();
        let k = &data.samples.k;
        let monomials: Vec<Vec<Complex64>> = k
            .iter()
            .map(|&k| {
                let p = Complex64::new(0.0, k);
                [Complex64::new(1.0, 0.0), p, p * p][..np].to_vec()
            })
            .collect();
        let g: Vec<Vec<Complex64>> = k.iter().map(|&k| lag_terms(k, lags)).collect();
        let mut exact = Vec::new();
        for (l, &kl) in k.iter().enumerate() {
            if data.exact(kl) {
                exact.push((l, false));
                if kl != 0.0 {
                    exact.push((l, true));
                }
            }
        }
        let ne = exact.len();
        if ne > np {
            return None;
        }
        let part = |z: Complex64, imaginary: bool| if imaginary { z.im } else { z.re };
        let mm = DMatrix::from_fn(ne, np, |i, s| part(monomials[exact[i].0][s], exact[i].1));
        let h = DMatrix::from_fn(ne, m, |i, j| part(g[exact[i].0][j], exact[i].1));
        // M⁺ = Mᵀ (M Mᵀ)⁻¹ (M has full row rank, else None).
        let right_inverse = if ne == 0 {
            DMatrix::zeros(np, 0)
        } else {
            let gram = (&mm * mm.transpose()).cholesky()?;
            mm.transpose() * gram.inverse()
        };
        let null = if ne == 0 {
            DMatrix::identity(np, np)
        } else {
            // Columns of I - M⁺ M (a projector) span the null space: its left singular
            // vectors of singular value 1 are an orthonormal basis.
            let projector = DMatrix::identity(np, np) - &right_inverse * &mm;
            let svd = projector.svd(true, false);
            let u = svd.u?;
            let keep: Vec<usize> = (0..np).filter(|&i| svd.singular_values[i] > 0.5).collect();
            if keep.len() != np - ne {
                return None;
            }
            DMatrix::from_fn(np, keep.len(), |s, t| u[(s, keep[t])])
        };
        let right_inverse_lag = &right_inverse * &h;
        let n_free = np - ne;
        let poly = monomials
            .iter()
            .map(|row| {
                (0..n_free)
                    .map(|t| (0..np).map(|s| row[s] * null[(s, t)]).sum())
                    .collect()
            })
            .collect();
        let lag = monomials
            .iter()
            .zip(&g)
            .map(|(row, g)| {
                (0..m)
                    .map(|j| {
                        g[j] - (0..np)
                            .map(|s| row[s] * right_inverse_lag[(s, j)])
                            .sum::<Complex64>()
                    })
                    .collect()
            })
            .collect();
        Some(Reduced {
            n_poly: np,
            n_free,
            poly,
            lag,
            monomials,
            right_inverse,
            right_inverse_lag,
            null,
            exact,
        })
    }

    /// The exact values q* of entry (r, c).
    fn exact_values(&self, data: &Data, r: usize, c: usize) -> DVector<f64> {
        DVector::from_iterator(
            self.exact.len(),
            self.exact.iter().map(|&(l, imaginary)| {
                let q = data.samples.q[l][r][c];
                if imaginary { q.im } else { q.re }
            }),
        )
    }

    /// a = Nᵀ (A - M⁺ (q* - H d)) of entry (r, c) of a fit (A projected onto the constraints).
    fn free_terms(&self, data: &Data, fit: &Partial, r: usize, c: usize) -> Vec<f64> {
        let particular = self.particular(data, fit, r, c);
        (0..self.n_free)
            .map(|t| {
                (0..self.n_poly)
                    .map(|s| self.null[(s, t)] * (fit.terms[r][c][s] - particular[s]))
                    .sum()
            })
            .collect()
    }

    /// M⁺ (q* - H d) of entry (r, c).
    fn particular(&self, data: &Data, fit: &Partial, r: usize, c: usize) -> DVector<f64> {
        let m = fit.lags.len();
        let d = DVector::from_fn(m, |j, _| fit.d[(r, j)] * fit.e[(j, c)]);
        &self.right_inverse * self.exact_values(data, r, c) - &self.right_inverse_lag * d
    }

    /// A of entry (r, c) from its free terms and the fit's D and E.
    fn terms(&self, data: &Data, fit: &Partial, r: usize, c: usize, free: &[f64]) -> [f64; 3] {
        let particular = self.particular(data, fit, r, c);
        let mut a = [0.0; 3];
        for (s, value) in a.iter_mut().enumerate().take(self.n_poly) {
            *value = particular[s]
                + (0..self.n_free)
                    .map(|t| self.null[(s, t)] * free[t])
                    .sum::<f64>();
        }
        a
    }

    /// o(k_l) of an entry, from its M⁺ q* (`particular`).
    fn offset(&self, particular: &DVector<f64>, l: usize) -> Complex64 {
        (0..self.n_poly)
            .map(|s| self.monomials[l][s] * particular[s])
            .sum()
    }
}

/// The unknowns: per fitted row its free terms (column-major by column) and its row of D;
/// E by column.
struct Unknowns {
    rows: Vec<DVector<f64>>,
    e: DVector<f64>,
}

/// What an iteration of [`refine`] needs per entry: weights per sample and the offsets.
struct Entry {
    column: usize,
    /// `[l]`: w_rc times the k weight.
    weight: Vec<f64>,
    /// `[l]`: q(k_l) - o(k_l).
    target: Vec<Complex64>,
    /// √λ w_rc: the weight of the size penalty on each lag's contribution D_rj E_jc.
    penalty: f64,
}

/// The entries and the sizes every evaluation shares: fitted rows, columns, states (m) and
/// free polynomial terms per entry.
#[derive(Clone, Copy)]
struct Problem<'a> {
    reduced: &'a Reduced,
    entries: &'a [Entry],
    n_rows: usize,
    nc: usize,
    m: usize,
    nf: usize,
}

/// Outcome of [`refine`].
pub(super) struct Refined {
    pub fit: Partial,
    pub objective: f64,
    pub iterations: usize,
    pub converged: bool,
}

/// Variable projection from `fit` at its lags (its A projected onto the constraints, its rows
/// re-solved for its E), Levenberg-Marquardt steps on E until an accepted step lowers the objective by less than `tolerance`
/// of itself or no step can lower it at all (the gradient is zero to round-off); at most
/// `max_iterations` steps.
pub(super) fn refine(
    data: &Data,
    reduced: &Reduced,
    fitted: &[usize],
    fit: Partial,
    tolerance: f64,
    max_iterations: usize,
) -> Refined {
    let (nc, m, nf) = (data.samples.columns.len(), fit.lags.len(), reduced.n_free);
    let nx = nc * nf + m;
    let entries: Vec<Entry> = fitted
        .iter()
        .flat_map(|&r| (0..nc).map(move |c| (r, c)))
        .map(|(r, c)| {
            let particular = &reduced.right_inverse * reduced.exact_values(data, r, c);
            Entry {
                column: c,
                weight: (0..data.samples.k.len())
                    .map(|l| data.weights[r][c] * data.k_weight(l))
                    .collect(),
                target: (0..data.samples.k.len())
                    .map(|l| data.samples.q[l][r][c] - reduced.offset(&particular, l))
                    .collect(),
                penalty: data.penalty_weight(r, c),
            }
        })
        .collect();
    let mut x = Unknowns {
        rows: fitted
            .iter()
            .map(|&r| {
                let mut v = DVector::zeros(nx);
                for c in 0..nc {
                    for (t, a) in reduced.free_terms(data, &fit, r, c).into_iter().enumerate() {
                        v[c * nf + t] = a;
                    }
                }
                for j in 0..m {
                    v[nc * nf + j] = fit.d[(r, j)];
                }
                v
            })
            .collect(),
        e: DVector::from_fn(nc * m, |i, _| fit.e[(i % m, i / m)]),
    };
    let problem = Problem {
        reduced,
        entries: &entries,
        n_rows: fitted.len(),
        nc,
        m,
        nf,
    };
    x = eliminate_rows(&problem, x);
    let mut objective = objective_of(&problem, &x);
    // Marquardt's damping, relative to the diagonal (Madsen et al.'s τ = 1e-3), and its growth.
    let (mut mu, mut nu) = (1e-3, 2.0);
    let (mut iterations, mut converged) = (0, false);
    while iterations < max_iterations {
        iterations += 1;
        let normal = normal_equations(&problem, &x);
        let damping = mu;
        let Some(step) = normal.solve(damping) else {
            mu = damping * nu;
            nu *= 2.0;
            continue;
        };
        let trial = Unknowns {
            rows: x.rows.iter().zip(&step.rows).map(|(a, b)| a + b).collect(),
            e: &x.e + &step.e,
        };
        let trial = eliminate_rows(&problem, trial);
        let value = objective_of(&problem, &trial);
        let predicted = normal.predicted_decrease(&step, damping);
        if value.is_finite() && value < objective && predicted > 0.0 {
            let decrease = objective - value;
            let rho = decrease / predicted;
            mu = (damping * (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3))).max(1e-12);
            nu = 2.0;
            x = trial;
            objective = value;
            if decrease <= tolerance * (objective + decrease) {
                converged = true;
                break;
            }
        } else {
            mu = damping * nu;
            nu *= 2.0;
            // No step of any length lowers the objective: a stationary point to round-off.
            if damping > 1e20 {
                converged = true;
                break;
            }
        }
    }
    // Back to A, D, E, with E's rows at unit largest magnitude.
    let mut out = Partial {
        lags: fit.lags.clone(),
        d: fit.d.clone(),
        e: DMatrix::from_fn(m, nc, |j, c| x.e[c * m + j]),
        terms: fit.terms.clone(),
    };
    for (i, &r) in fitted.iter().enumerate() {
        for j in 0..m {
            out.d[(r, j)] = x.rows[i][nc * nf + j];
        }
    }
    for (i, &r) in fitted.iter().enumerate() {
        for c in 0..nc {
            let free: Vec<f64> = (0..nf).map(|t| x.rows[i][c * nf + t]).collect();
            out.terms[r][c] = reduced.terms(data, &out, r, c, &free);
        }
    }
    super::normalise(&mut out);
    Refined {
        objective: data.objective(&out, fitted),
        fit: out,
        iterations,
        converged,
    }
}

/// The row unknowns (free terms, D) at their least-squares values for the given E: the model
/// is linear in them, so one undamped Newton step from anywhere reaches them.
fn eliminate_rows(problem: &Problem, x: Unknowns) -> Unknowns {
    let normal = normal_equations(problem, &x);
    let floor = normal.floor();
    let rows = x
        .rows
        .iter()
        .enumerate()
        .map(|(i, row)| match normal.row_factor(i, floor) {
            Some(c) => row - c.solve(&normal.row_gradient[i]),
            None => row.clone(),
        })
        .collect();
    Unknowns { rows, e: x.e }
}

/// Σ w² |model - q|² over the entries.
fn objective_of(problem: &Problem, x: &Unknowns) -> f64 {
    let Problem {
        reduced,
        entries,
        nc,
        m,
        nf,
        ..
    } = *problem;
    entries
        .par_iter()
        .enumerate()
        .map(|(n, entry)| {
            let (i, c) = (n / nc, entry.column);
            let row = &x.rows[i];
            (0..entry.weight.len())
                .map(|l| {
                    let mut model: Complex64 =
                        (0..nf).map(|t| reduced.poly[l][t] * row[c * nf + t]).sum();
                    for j in 0..m {
                        model += reduced.lag[l][j] * (row[nc * nf + j] * x.e[c * m + j]);
                    }
                    (entry.weight[l] * (model - entry.target[l])).norm_sqr()
                })
                .sum::<f64>()
                + (0..m)
                    .map(|j| (entry.penalty * row[nc * nf + j] * x.e[c * m + j]).powi(2))
                    .sum::<f64>()
        })
        .sum()
}

/// JᵀJ and Jᵀr in blocks: per fitted row (its free terms and D row) and for E.
struct NormalEquations {
    row_blocks: Vec<DMatrix<f64>>,
    /// Row unknowns x E coupling, per fitted row.
    coupling: Vec<DMatrix<f64>>,
    /// E x E: block diagonal, m x m per column.
    e_blocks: Vec<DMatrix<f64>>,
    row_gradient: Vec<DVector<f64>>,
    e_gradient: DVector<f64>,
    m: usize,
}

/// A step of the unknowns.
struct Step {
    rows: Vec<DVector<f64>>,
    e: DVector<f64>,
}

fn normal_equations(problem: &Problem, x: &Unknowns) -> NormalEquations {
    let Problem {
        reduced,
        entries,
        n_rows,
        nc,
        m,
        nf,
    } = *problem;
    let nx = nc * nf + m;
    // Per entry, its local Jacobian over (free terms, D row, E column): 2 real rows per k.
    let local: Vec<(DMatrix<f64>, DVector<f64>)> = entries
        .par_iter()
        .enumerate()
        .map(|(n, entry)| {
            let (i, c) = (n / nc, entry.column);
            let row = &x.rows[i];
            let nk = entry.weight.len();
            let width = nf + 2 * m;
            let mut jacobian = DMatrix::zeros(2 * nk + m, width);
            let mut residual = DVector::zeros(2 * nk + m);
            for j in 0..m {
                let (d, e) = (row[nc * nf + j], x.e[c * m + j]);
                jacobian[(2 * nk + j, nf + j)] = entry.penalty * e;
                jacobian[(2 * nk + j, nf + m + j)] = entry.penalty * d;
                residual[2 * nk + j] = entry.penalty * d * e;
            }
            for l in 0..nk {
                let w = entry.weight[l];
                let mut model: Complex64 = Complex64::new(0.0, 0.0);
                let mut columns = vec![Complex64::new(0.0, 0.0); width];
                for t in 0..nf {
                    columns[t] = w * reduced.poly[l][t];
                    model += reduced.poly[l][t] * row[c * nf + t];
                }
                for j in 0..m {
                    let (d, e) = (row[nc * nf + j], x.e[c * m + j]);
                    let g = reduced.lag[l][j];
                    columns[nf + j] = w * g * e;
                    columns[nf + m + j] = w * g * d;
                    model += g * (d * e);
                }
                let r = w * (model - entry.target[l]);
                residual[2 * l] = r.re;
                residual[2 * l + 1] = r.im;
                for (v, z) in columns.iter().enumerate() {
                    jacobian[(2 * l, v)] = z.re;
                    jacobian[(2 * l + 1, v)] = z.im;
                }
            }
            (
                jacobian.transpose() * &jacobian,
                jacobian.transpose() * residual,
            )
        })
        .collect();
    let mut normal = NormalEquations {
        row_blocks: vec![DMatrix::zeros(nx, nx); n_rows],
        coupling: vec![DMatrix::zeros(nx, nc * m); n_rows],
        e_blocks: vec![DMatrix::zeros(m, m); nc],
        row_gradient: vec![DVector::zeros(nx); n_rows],
        e_gradient: DVector::zeros(nc * m),
        m,
    };
    // Local index -> (row-block index or E index).
    for (n, (h, g)) in local.iter().enumerate() {
        let (i, c) = (n / nc, entries[n].column);
        let row_index = |v: usize| {
            if v < nf {
                c * nf + v
            } else {
                nc * nf + (v - nf)
            }
        };
        let width = nf + 2 * m;
        for a in 0..width {
            for b in 0..width {
                match (a < nf + m, b < nf + m) {
                    (true, true) => normal.row_blocks[i][(row_index(a), row_index(b))] += h[(a, b)],
                    (true, false) => {
                        normal.coupling[i][(row_index(a), c * m + (b - nf - m))] += h[(a, b)]
                    }
                    (false, false) => normal.e_blocks[c][(a - nf - m, b - nf - m)] += h[(a, b)],
                    (false, true) => {}
                }
            }
            if a < nf + m {
                normal.row_gradient[i][row_index(a)] += g[a];
            } else {
                normal.e_gradient[c * m + (a - nf - m)] += g[a];
            }
        }
    }
    normal
}

/// Added to every diagonal (relative to the largest): keeps the blocks positive definite along
/// the directions the objective does not see (the D S, S⁻¹ E scaling, an unused lag).
const DIAGONAL_FLOOR: f64 = 1e-15;

impl NormalEquations {
    /// [`DIAGONAL_FLOOR`] times the largest diagonal.
    fn floor(&self) -> f64 {
        DIAGONAL_FLOOR * self.largest_diagonal()
    }

    /// The Cholesky factor of row block `i` with `floor` on its diagonal (rows are undamped:
    /// they are re-solved exactly after each step).
    fn row_factor(&self, i: usize, floor: f64) -> Option<nalgebra::Cholesky<f64, nalgebra::Dyn>> {
        let mut block = self.row_blocks[i].clone();
        for v in 0..block.nrows() {
            block[(v, v)] += floor;
        }
        block.cholesky()
    }

    fn largest_diagonal(&self) -> f64 {
        let rows = self
            .row_blocks
            .iter()
            .flat_map(|b| b.diagonal().iter().copied().collect::<Vec<_>>());
        let e = self
            .e_blocks
            .iter()
            .flat_map(|b| b.diagonal().iter().copied().collect::<Vec<_>>());
        rows.chain(e).fold(0.0, f64::max)
    }

    /// (JᵀJ + μ I) δ = -Jᵀr by the Schur complement on E; `None` if a block is not positive
    /// definite (the damping is then raised).
    fn solve(&self, mu: f64) -> Option<Step> {
        let ne = self.e_gradient.len();
        let mut schur = DMatrix::zeros(ne, ne);
        for (c, block) in self.e_blocks.iter().enumerate() {
            schur
                .view_mut((c * self.m, c * self.m), (self.m, self.m))
                .copy_from(block);
        }
        let floor = self.floor();
        for i in 0..ne {
            schur[(i, i)] += mu * schur[(i, i)].max(floor);
        }
        let mut rhs = -&self.e_gradient;
        let mut factors = Vec::with_capacity(self.row_blocks.len());
        for i in 0..self.row_blocks.len() {
            let cholesky = self.row_factor(i, floor)?;
            // K⁻¹ H_xe and K⁻¹ g_x.
            let solved_coupling = cholesky.solve(&self.coupling[i]);
            let solved_gradient = cholesky.solve(&self.row_gradient[i]);
            schur -= self.coupling[i].transpose() * &solved_coupling;
            rhs += self.coupling[i].transpose() * &solved_gradient;
            factors.push((cholesky, solved_gradient));
        }
        let e = schur.cholesky()?.solve(&rhs);
        let rows = factors
            .iter()
            .enumerate()
            .map(|(i, (cholesky, solved_gradient))| {
                -solved_gradient - cholesky.solve(&(&self.coupling[i] * &e))
            })
            .collect();
        Some(Step { rows, e })
    }

    /// The decrease the damped Gauss-Newton model promises for a step: δᵀ(μ δ - g) (with the
    /// objective |r|², g = Jᵀr; Madsen, Nielsen & Tingleff Eq. 3.14, doubled).
    fn predicted_decrease(&self, step: &Step, mu: f64) -> f64 {
        let floor = self.floor();
        let m = self.m;
        let damped = |delta: f64, diagonal: f64| mu * diagonal.max(floor) * delta;
        let mut sum: f64 = (0..step.e.len())
            .map(|i| {
                let diagonal = self.e_blocks[i / m][(i % m, i % m)];
                step.e[i] * (damped(step.e[i], diagonal) - self.e_gradient[i])
            })
            .sum();
        for (d, g) in step.rows.iter().zip(&self.row_gradient) {
            sum += (0..d.len())
                .map(|v| d[v] * (floor * d[v] - g[v]))
                .sum::<f64>();
        }
        sum
    }
}
