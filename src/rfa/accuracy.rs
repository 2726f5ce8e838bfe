//! Fit errors, per entry and overall, relative to the entry's own size:
//!
//! ```text
//! e_ij(k) = |Q̃_ij(ik) - Q_ij(ik)| / s_ij,   s_ij = max_k |Q_ij(ik)|,
//! max_rel = max_k e_ij(k),   rms_rel = sqrt(mean_k e_ij(k)²),
//! ```
//!
//! with Q̃ the fit rebuilt from its terms. An entry that is zero to round-off (s_ij below
//! [`SCALE_FLOOR`] times the largest |Q| of the whole matrix) is measured against that floor
//! instead, so noise is not reported as a 100 % error. Overall: the largest max_rel and the
//! RMS over every entry and k.

use num_complex::Complex64;

/// Smallest entry scale, relative to the largest |Q| anywhere.
pub const SCALE_FLOOR: f64 = 1e-12;

/// Error of one entry.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct EntryError {
    pub row: usize,
    pub column: usize,
    /// s_ij, the denominator.
    pub scale: f64,
    pub max_rel: f64,
    pub rms_rel: f64,
    /// The k of the largest error.
    pub worst_k: f64,
}

/// Error over a set of entries.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct ErrorSummary {
    pub max_rel: f64,
    pub rms_rel: f64,
    /// (row, column, k) of the largest error.
    pub worst: Option<(usize, usize, f64)>,
}

/// s_ij for samples `q[l][i][j]`.
pub fn entry_scales(q: &[Vec<Vec<Complex64>>]) -> Vec<Vec<f64>> {
    let (rows, columns) = (q[0].len(), q[0].first().map_or(0, Vec::len));
    let raw: Vec<Vec<f64>> = (0..rows)
        .map(|i| {
            (0..columns)
                .map(|j| q.iter().map(|s| s[i][j].norm()).fold(0.0, f64::max))
                .collect()
        })
        .collect();
    let global = raw.iter().flatten().copied().fold(0.0, f64::max);
    let floor = if global > 0.0 {
        SCALE_FLOOR * global
    } else {
        1.0
    };
    raw.into_iter()
        .map(|r| r.into_iter().map(|s| s.max(floor)).collect())
        .collect()
}

/// The error of entry (row, column) with samples `q[l]` at `k[l]` and the fit `fitted`.
pub fn entry_error(
    (row, column): (usize, usize),
    k: &[f64],
    q: &[Complex64],
    scale: f64,
    fitted: impl Fn(f64) -> Complex64,
) -> EntryError {
    let mut max_rel = 0.0;
    let mut worst_k = k[0];
    let mut sum = 0.0;
    for (&k, &q) in k.iter().zip(q) {
        let e = (fitted(k) - q).norm() / scale;
        sum += e * e;
        if e > max_rel {
            max_rel = e;
            worst_k = k;
        }
    }
    EntryError {
        row,
        column,
        scale,
        max_rel,
        rms_rel: (sum / k.len() as f64).sqrt(),
        worst_k,
    }
}

/// Largest max_rel and overall RMS (every entry has the same number of samples).
pub fn summarize<'a>(entries: impl IntoIterator<Item = &'a EntryError>) -> ErrorSummary {
    let mut summary = ErrorSummary::default();
    let (mut sum, mut n) = (0.0, 0usize);
    for e in entries {
        sum += e.rms_rel * e.rms_rel;
        n += 1;
        if summary.worst.is_none() || e.max_rel > summary.max_rel {
            summary.max_rel = e.max_rel;
            summary.worst = Some((e.row, e.column, e.worst_k));
        }
    }
    if n > 0 {
        summary.rms_rel = (sum / n as f64).sqrt();
    }
    summary
}
