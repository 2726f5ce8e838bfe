//! Pressure recovery: every element's Δp_e(ik)/q fitted with the lags of the GAF fit, so a
//! time-domain model gives the pressure distribution and not only its integrals (the wing's
//! colours in the run logs, [`crate::log::wing`]).
//!
//! One entry's fit ([`super::problem`]) is a weighted least-squares problem with linear
//! equality constraints, so its coefficients are a linear function of its data, the same
//! function for every entry with the same lags and k. That map is found once per lag set by
//! solving for unit data (the real and imaginary part at each k, Clarabel as for the GAF),
//! then applied to every element. Linearity makes the fit of a GAF row the weighted sum of
//! the element fits, `A_row = Σ_e weights[e] P_e`, to the solver's tolerance: the recovered
//! pressures integrate to the loads of the state space. Under the minimum-state form each
//! element gets one D step with the fit's lags and E instead
//! ([`super::minimum_state::fit_element_pressures`]; they then integrate to the loads to
//! within the fit's error only, the GAF rows being weighted by entry).

use num_complex::Complex64;
use rayon::prelude::*;

use super::problem::EntryProblem;
use super::solve;
use super::{Fit, RfaError};

/// Roger coefficients of every element's Δp/q.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct PressureFit {
    /// `[element][column][term]`: P0, P1, P2, then one per lag of the column's lag set.
    pub coefficients: Vec<Vec<Vec<f64>>>,
    /// The fitted samples, `[k][element][column]` (k as in the fit's samples).
    pub samples: Vec<Vec<Vec<Complex64>>>,
    /// Under the minimum-state form, every element's row of D (`coefficients` then hold P0,
    /// P1, P2 only).
    pub minimum_state_d: Option<nalgebra::DMatrix<f64>>,
}

impl PressureFit {
    pub fn n_elements(&self) -> usize {
        self.coefficients.len()
    }
}

/// The map from one entry's data to its coefficients for `lags`: `map[m]` holds the
/// coefficients of unit data m, m running over (k, re) and (k, im) for k > 0.
fn solution_map(fit: &Fit, lags: &[f64]) -> Result<Vec<(usize, bool, Vec<f64>)>, RfaError> {
    let k = &fit.samples.k;
    let units: Vec<(usize, bool)> = (0..k.len())
        .flat_map(|l| {
            let im = (k[l] != 0.0).then_some((l, true));
            std::iter::once((l, false)).chain(im)
        })
        .collect();
    units
        .par_iter()
        .map(|&(l, imaginary)| {
            let mut q = vec![Complex64::new(0.0, 0.0); k.len()];
            q[l] = if imaginary {
                Complex64::new(0.0, 1.0)
            } else {
                Complex64::new(1.0, 0.0)
            };
            let problem = EntryProblem::new(k, &q, lags, 1.0, &fit.settings);
            solve::solve(&problem)
                .map(|c| (l, imaginary, c))
                .map_err(|failure| RfaError::Solver {
                    row: "pressure".into(),
                    column: "unit data".into(),
                    k_min: k[0],
                    k_max: k[k.len() - 1],
                    lags: lags.to_vec(),
                    reason: failure.to_string(),
                })
        })
        .collect()
}

/// Fits `pressure[k][column][element]` (the GAF table's Δp/q, k in the order of the fit's
/// samples) with the fit's lags and settings.
pub fn fit_pressures(fit: &Fit, pressure: &[Vec<Vec<Complex64>>]) -> Result<PressureFit, RfaError> {
    if let Some(ms) = &fit.minimum_state {
        let (terms, d) =
            super::minimum_state::fit_element_pressures(ms, &fit.samples, &fit.settings, pressure)?;
        return Ok(PressureFit {
            coefficients: terms
                .iter()
                .map(|row| row.iter().map(|t| t.to_vec()).collect())
                .collect(),
            samples: element_samples(pressure),
            minimum_state_d: Some(d),
        });
    }
    let n_columns = fit.samples.columns.len();
    let n_elements = pressure.first().and_then(|p| p.first()).map_or(0, Vec::len);
    let motion = solution_map(fit, &fit.lags)?;
    let gust = match &fit.gust_lags {
        Some(g) => Some(solution_map(fit, g)?),
        None => None,
    };
    let coefficients = (0..n_elements)
        .into_par_iter()
        .map(|e| {
            (0..n_columns)
                .map(|c| {
                    let map = match &gust {
                        Some(g) if fit.samples.gust[c] => g,
                        _ => &motion,
                    };
                    let mut out = vec![0.0; 3 + fit.lags_of(c).len()];
                    for (l, imaginary, unit) in map {
                        let d = pressure[*l][c][e];
                        let d = if *imaginary { d.im } else { d.re };
                        for (o, u) in out.iter_mut().zip(unit) {
                            *o += d * u;
                        }
                    }
                    out
                })
                .collect()
        })
        .collect();
    Ok(PressureFit {
        coefficients,
        samples: element_samples(pressure),
        minimum_state_d: None,
    })
}

/// `pressure[k][column][element]` as `[k][element][column]`.
fn element_samples(pressure: &[Vec<Vec<Complex64>>]) -> Vec<Vec<Vec<Complex64>>> {
    let n_elements = pressure.first().and_then(|p| p.first()).map_or(0, Vec::len);
    pressure
        .iter()
        .map(|p| {
            (0..n_elements)
                .map(|e| p.iter().map(|column| column[e]).collect())
                .collect()
        })
        .collect()
}

/// Name of the state-space output of element `e`'s pressure difference (Pa).
pub fn pressure_output(e: usize) -> String {
    format!("pressure.{e}")
}

impl Fit {
    /// The fit with one more output row per element, `pressure.<e>` (Δp/q, so the state
    /// space gives Δp in Pa), after the existing rows; `None` without a pressure fit. Its
    /// `errors` and summaries stay those of the GAF entries.
    pub fn with_pressure_rows(&self) -> Option<Fit> {
        let p = self.pressure.as_ref()?;
        let mut fit = self.clone();
        fit.pressure = None;
        for e in 0..p.n_elements() {
            fit.samples.rows.push(pressure_output(e));
        }
        for (l, q) in fit.samples.q.iter_mut().enumerate() {
            q.extend(p.samples[l].iter().cloned());
        }
        fit.coefficients.extend(p.coefficients.iter().cloned());
        if let (Some(ms), Some(d)) = (fit.minimum_state.as_mut(), &p.minimum_state_d) {
            let (rows, m) = (ms.d.nrows(), ms.d.ncols());
            let mut stacked = nalgebra::DMatrix::zeros(rows + d.nrows(), m);
            stacked.rows_mut(0, rows).copy_from(&ms.d);
            stacked.rows_mut(rows, d.nrows()).copy_from(d);
            ms.d = stacked;
        }
        Some(fit)
    }
}
