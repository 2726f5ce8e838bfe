//! What `doublet fit` reports: the JSON contract, the readable summary, and the files
//! (fit.json and one SVG per fitted entry, samples as points and the fit as a curve).
//!
//! The JSON object: `k` (samples), `lags` (motion columns), `rows` and `columns` (names; the
//! first `n_mode_rows` rows are modes, the rest load outputs), `terms` (A0, A1, A2, A3, ... as
//! rows × columns nested lists), `samples` (`{"k", "Q": [[[re, im], ...], ...]}` per k),
//! `error` (`max_rel`, `rms_rel`, per part and per entry, see [`crate::rfa::accuracy`]). With a
//! separate gust lag set also `gust_lags`, `gust_columns` and `gust_terms` (A0, A1, A2, Ag1, ...
//! rows × gust columns); the gust columns' lag terms in `terms` are then zero. Rebuilding
//! `Q̃(ik) = Σ_t terms[t] basis_t(ik)` with those lags gives the reported errors. Every fit also
//! gives `method` ("roger" or "minimum_state") and `aero_states` (the lag states it adds to
//! the state space); a minimum-state fit gives `terms` A0, A1, A2 only and `lags` (β), `R`
//! (the diagonal -β), `D` (rows x m) and `E` (m x columns): Q̃ = A0 + A1 p + A2 p² +
//! D (pI - R)⁻¹ E p.

use std::fmt::Write as _;
use std::path::Path;

use num_complex::Complex64;
use serde_json::{Map, Value, json};

use crate::files::{OutputError, write_atomic};
use crate::pipeline::Case;
use crate::plot::{Corner, Figure, Series};
use crate::rfa::accuracy::ErrorSummary;
use crate::rfa::{Fit, Weighting, settings::WARN_REL_ERROR};

/// The scaling of Q, stated in the report once (see [`crate::aero::gaf`]).
pub const SCALING: &str = "Q_ij = sum_e dp_e^(j) A_e h_i(e): dp over q, areas over b^2, h over b; \
generalized force F_i = q b^3 sum_j Q_ij xi_j (coordinates: heave h/b, angles in rad, gust w_g/U); \
lift L = q b^2 Q_lift = q S CL; moments (pitch, root bending, hinge) = q b^3 Q; p = s b / U";

/// The time-domain model the terms define, stated in the report once (see [`super`]).
pub const TIME_DOMAIN: &str = "F(t) = q b^3 [A0 xi + A1 (b/U) xi' + A2 (b/U)^2 xi'' + sum_j A_{2+j} x_j], \
x_j' = -(U/b) beta_j x_j + xi'; inputs per column: xi, xi', xi'' (gust: w_g/U and its derivatives; \
control: delta, delta', delta''); gust columns with gust_lags use their own lag states";

fn pair(c: Complex64) -> [f64; 2] {
    [c.re, c.im]
}

fn summary_json(fit: &Fit, s: &ErrorSummary) -> Value {
    let worst = s.worst.map(
        |(i, j, k)| json!({"row": fit.samples.rows[i], "column": fit.samples.columns[j], "k": k}),
    );
    json!({"max_rel": s.max_rel, "rms_rel": s.rms_rel, "worst": worst})
}

/// The `doublet fit --json` object for a fit; `header` entries (scenario, mach, ...) come first.
pub fn fit_json(fit: &Fit, header: Map<String, Value>) -> Value {
    let s = &fit.samples;
    let settings = &fit.settings;
    let mut out = header;
    out.insert("k".into(), json!(s.k));
    out.insert("lags".into(), json!(fit.lags));
    out.insert("lag_rule".into(), json!(settings.lag_rule.name()));
    out.insert("rows".into(), json!(s.rows));
    out.insert("n_mode_rows".into(), json!(s.n_mode_rows));
    out.insert("columns".into(), json!(s.columns));
    out.insert(
        "gust_columns".into(),
        json!(
            fit.gust_columns()
                .iter()
                .map(|&j| &s.columns[j])
                .collect::<Vec<_>>()
        ),
    );
    out.insert("terms".into(), json!(fit.terms()));
    out.insert("method".into(), json!(settings.method.name()));
    out.insert("aero_states".into(), json!(fit.aero_states()));
    if let Some(ms) = &fit.minimum_state {
        // Q̃ = A0 + A1 p + A2 p² + D (pI - R)⁻¹ E p, R = diag(R).
        let rows = |m: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
            (0..m.nrows())
                .map(|i| m.row(i).iter().copied().collect())
                .collect()
        };
        out.insert("lags".into(), json!(ms.lags));
        out.insert(
            "R".into(),
            json!(ms.lags.iter().map(|b| -b).collect::<Vec<_>>()),
        );
        out.insert("D".into(), json!(rows(&ms.d)));
        out.insert("E".into(), json!(rows(&ms.e)));
        out.insert(
            "minimum_state".into(),
            json!({"iterations": ms.iterations, "converged": ms.converged,
                   "solver": ms.solver, "objective": ms.objective,
                   "regularization": fit.settings.regularization,
                   "lag_evaluations": ms.lag_evaluations}),
        );
    }
    if let (Some(lags), Some(terms)) = (&fit.gust_lags, fit.gust_terms()) {
        out.insert("gust_lags".into(), json!(lags));
        out.insert("gust_terms".into(), json!(terms));
    }
    let samples: Vec<Value> =
        s.k.iter()
            .zip(&s.q)
            .map(|(k, q)| {
                let q: Vec<Vec<[f64; 2]>> = q
                    .iter()
                    .map(|r| r.iter().map(|c| pair(*c)).collect())
                    .collect();
                json!({"k": k, "Q": q})
            })
            .collect();
    out.insert("samples".into(), json!(samples));
    let entries: Vec<Value> = fit
        .errors
        .iter()
        .map(|e| {
            json!({"row": s.rows[e.row], "column": s.columns[e.column], "scale": e.scale,
                   "max_rel": e.max_rel, "rms_rel": e.rms_rel, "worst_k": e.worst_k})
        })
        .collect();
    let mut error = Map::new();
    error.insert("max_rel".into(), json!(fit.overall.max_rel));
    error.insert("rms_rel".into(), json!(fit.overall.rms_rel));
    error.insert("warn_above".into(), json!(WARN_REL_ERROR));
    error.insert(
        "worst".into(),
        summary_json(fit, &fit.overall)["worst"].clone(),
    );
    if let Some(m) = &fit.motion_error {
        error.insert("motion".into(), summary_json(fit, m));
    }
    if let Some(g) = &fit.gust_error {
        error.insert("gust".into(), summary_json(fit, g));
    }
    error.insert("entries".into(), json!(entries));
    out.insert("error".into(), Value::Object(error));
    out.insert(
        "constraints".into(),
        json!({
            "exact_at_zero": settings.exact_at_zero,
            "exact_at_k": settings.exact_at_k,
            "drop_a2": settings.drop_a2,
        }),
    );
    out.insert(
        "weighting".into(),
        json!({
            "entries": match settings.weighting { Weighting::Relative => "relative", Weighting::Absolute => "absolute" },
            "k_weights": settings.k_weights,
        }),
    );
    let optimization: Vec<Value> = fit
        .optimizations
        .iter()
        .map(|o| {
            json!({
                "set": o.set,
                "initial_lags": o.initial_lags,
                "lags": o.lags,
                "objective_before": o.objective_before,
                "objective_after": o.objective_after,
                "max_rel_before": o.max_rel_before,
                "max_rel_after": o.max_rel_after,
                "rms_rel_before": o.rms_rel_before,
                "rms_rel_after": o.rms_rel_after,
                "evaluations": o.evaluations,
            })
        })
        .collect();
    out.insert("optimization".into(), json!(optimization));
    out.insert("warnings".into(), json!(fit.warnings));
    out.insert("scaling".into(), json!(SCALING));
    out.insert("time_domain".into(), json!(TIME_DOMAIN));
    Value::Object(out)
}

/// The readable summary: lags, then the error of every entry.
pub fn table(fit: &Fit, title: &str) -> String {
    let s = &fit.samples;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{title}: Roger fit of {} x {} entries over {} k in [{}, {}]",
        s.rows.len(),
        s.columns.len(),
        s.k.len(),
        s.k[0],
        s.k[s.k.len() - 1]
    );
    let _ = writeln!(out, "lags: {:?}", fit.lags);
    if let Some(g) = &fit.gust_lags {
        let _ = writeln!(out, "gust lags: {g:?}");
    }
    for o in &fit.optimizations {
        let _ = writeln!(
            out,
            "optimize_lags ({}): objective {:.4e} -> {:.4e}, max rel {:.3} % -> {:.3} %, {} evaluations",
            o.set,
            o.objective_before,
            o.objective_after,
            100.0 * o.max_rel_before,
            100.0 * o.max_rel_after,
            o.evaluations
        );
    }
    let _ = writeln!(
        out,
        "{:<24} {:<16} {:>12} {:>10} {:>10}",
        "row", "column", "max |Q|", "max rel", "rms rel"
    );
    for e in &fit.errors {
        let _ = writeln!(
            out,
            "{:<24} {:<16} {:>12.5e} {:>9.3}% {:>9.3}%",
            s.rows[e.row],
            s.columns[e.column],
            e.scale,
            100.0 * e.max_rel,
            100.0 * e.rms_rel
        );
    }
    let _ = writeln!(
        out,
        "overall: max rel {:.3} %, rms rel {:.3} %",
        100.0 * fit.overall.max_rel,
        100.0 * fit.overall.rms_rel
    );
    if let Some(g) = &fit.gust_error {
        let _ = writeln!(
            out,
            "gust columns: max rel {:.3} %, rms rel {:.3} %",
            100.0 * g.max_rel,
            100.0 * g.rms_rel
        );
    }
    out
}

/// A name usable in a file name: letters, digits, '-', '_' and '.' kept, the rest '_'.
pub fn file_part(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    s.trim_start_matches('.').to_string()
}

/// The plot of one entry: samples as points, the fit as a curve, real and imaginary parts.
pub fn entry_figure(fit: &Fit, row: usize, column: usize) -> Vec<Series> {
    let s = &fit.samples;
    let q = s.entry(row, column);
    let k_max = s.k[s.k.len() - 1];
    let n = 200;
    let curve: Vec<(f64, Complex64)> = (0..=n)
        .map(|i| {
            let k = k_max * i as f64 / n as f64;
            (k, fit.evaluate_entry(row, column, k))
        })
        .collect();
    vec![
        Series {
            label: "Re Q (DPM)".into(),
            points: s.k.iter().zip(&q).map(|(k, q)| (*k, q.re)).collect(),
            dashed: false,
            colour: 0,
            markers: true,
        },
        Series {
            label: "Re Q (fit)".into(),
            points: curve.iter().map(|(k, c)| (*k, c.re)).collect(),
            dashed: false,
            colour: 0,
            markers: false,
        },
        Series {
            label: "Im Q (DPM)".into(),
            points: s.k.iter().zip(&q).map(|(k, q)| (*k, q.im)).collect(),
            dashed: false,
            colour: 1,
            markers: true,
        },
        Series {
            label: "Im Q (fit)".into(),
            points: curve.iter().map(|(k, c)| (*k, c.im)).collect(),
            dashed: true,
            colour: 1,
            markers: false,
        },
    ]
}

/// Writes fit.json (`report`) and `fit_<row>_<column>.svg` for every entry into `dir` (names
/// reduced to file-name characters; a name that two entries would share gets a numeric suffix).
pub fn write_files(dir: &Path, fit: &Fit, report: &Value) -> Result<(), OutputError> {
    write_atomic(
        &dir.join("fit.json"),
        serde_json::to_string_pretty(report)?.as_bytes(),
    )?;
    let s = &fit.samples;
    let mut used = std::collections::HashSet::new();
    for e in &fit.errors {
        let (i, j) = (e.row, e.column);
        let title = format!(
            "Q[{}, {}]: Roger fit, max rel. error {:.2} %",
            s.rows[i],
            s.columns[j],
            100.0 * e.max_rel
        );
        let y_label = format!("Q[{}, {}]", s.rows[i], s.columns[j]);
        let figure = Figure {
            title,
            x_label: "reduced frequency k",
            y_label: &y_label,
            series: entry_figure(fit, i, j),
            legend: Corner::UpperRight,
        };
        let stem = format!("fit_{}_{}", file_part(&s.rows[i]), file_part(&s.columns[j]));
        let mut name = format!("{stem}.svg");
        let mut n = 1;
        while !used.insert(name.clone()) {
            n += 1;
            name = format!("{stem}_{n}.svg");
        }
        figure.write(&dir.join(name))?;
    }
    Ok(())
}

/// Header of the report for a scenario.
pub fn header(case: &Case) -> Map<String, Value> {
    let b = case.semichord;
    let mut m = Map::new();
    m.insert("scenario".into(), json!(case.name));
    m.insert("mach".into(), json!(case.model.mach));
    m.insert("semichord".into(), json!(b));
    m.insert(
        "reference_area".into(),
        json!(case.model.mesh.total_area() * b * b),
    );
    m.insert("elements".into(), json!(case.model.mesh.elements.len()));
    m
}
