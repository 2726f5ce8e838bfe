//! Dense linear algebra the domain modules share: the symmetric generalized eigenproblem of
//! structural dynamics (beam modes, modal models, the in-vacuo frequencies of flutter).

use nalgebra::{DMatrix, SymmetricEigen};

/// Solves K φ = λ M φ for symmetric K and positive definite M: eigenvalues ascending and
/// M-orthonormal eigenvectors (φᵀ M φ = I) as columns; `None` when M is not positive definite.
///
/// The symmetric standard form comes from a Cholesky factor (Bathe, *Finite Element
/// Procedures*, 1996, ch. 10). SymmetricEigen's error is a multiple of ε times the largest
/// eigenvalue, and a fine beam mesh has ω²_max/ω²_1 of 10¹⁰ or more, so when K is positive
/// definite (a clamped structure) the inverse form is solved: K = L Lᵀ, B = L⁻¹ M L⁻ᵀ,
/// B y = μ y with μ = 1/λ, whose largest μ (the lowest modes) are then accurate to ε
/// relative; φ = L⁻ᵀ y / sqrt(μ). Otherwise (rigid-body modes: K singular) M = L Lᵀ,
/// A = L⁻¹ K L⁻ᵀ, A y = λ y, φ = L⁻ᵀ y.
pub fn generalized_eigen(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Option<(Vec<f64>, DMatrix<f64>)> {
    m.clone().cholesky()?;
    if let Some(out) = inverse_form(k, m) {
        return Some(out);
    }
    let (values, y, l) = standard_form(m, k)?;
    let phi = l.transpose().solve_upper_triangular(&y)?;
    Some((values, phi))
}

/// Eigenvalues (ascending) and eigenvectors of L⁻¹ A L⁻ᵀ, with B = L Lᵀ, and L.
fn standard_form(
    b: &DMatrix<f64>,
    a: &DMatrix<f64>,
) -> Option<(Vec<f64>, DMatrix<f64>, DMatrix<f64>)> {
    let l = b.clone().cholesky()?.l();
    let l_inv_a = l.solve_lower_triangular(a)?;
    let s = l.solve_lower_triangular(&l_inv_a.transpose())?;
    let s = (&s + s.transpose()) * 0.5;
    let eigen = SymmetricEigen::new(s);
    let mut order: Vec<usize> = (0..eigen.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
    let values = order.iter().map(|&i| eigen.eigenvalues[i]).collect();
    let y = DMatrix::from_fn(a.nrows(), order.len(), |r, c| {
        eigen.eigenvectors[(r, order[c])]
    });
    Some((values, y, l))
}

/// K positive definite: M φ = μ K φ, λ = 1/μ, the largest μ first.
fn inverse_form(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Option<(Vec<f64>, DMatrix<f64>)> {
    let (mu, y, l) = standard_form(k, m)?;
    if mu.iter().any(|&v| v <= 0.0) {
        return None;
    }
    let n = mu.len();
    let phi_k = l.transpose().solve_upper_triangular(&y)?;
    // Descending μ is ascending λ; φᵀ M φ = yᵀ B y = μ.
    let values = (0..n).map(|c| 1.0 / mu[n - 1 - c]).collect();
    let phi = DMatrix::from_fn(k.nrows(), n, |r, c| {
        phi_k[(r, n - 1 - c)] / mu[n - 1 - c].sqrt()
    });
    Some((values, phi))
}
