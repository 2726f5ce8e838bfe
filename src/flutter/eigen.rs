//! Flutter from the eigenvalues of the state-space matrix A(U) ([`crate::statespace`], built
//! from the structure and Roger's fit exactly as `doublet run` builds it) at the scenario's
//! density and Mach.
//!
//! Mode tracking: the branch of structural mode j starts at its in-vacuo root i ω_j at a low
//! airspeed (5 % of the first airspeed, where the aerodynamic forces are ~0.3 % of those at
//! the first) and is followed by continuity: at every step the roots with Im λ > 0 are
//! assigned to the branches by increasing distance from each branch's linear prediction
//! (greedy assignment), in small airspeed steps (8 between the starting point and the first
//! airspeed, 4 between consecutive airspeeds). A crossing of Re λ through zero is bisected
//! by tracking from the stable side.

use num_complex::Complex64;

use super::FlutterCase;
use super::{Branch, Crossing, MethodResult, bisect, damping_of, substeps};
use crate::rfa::Fit;
use crate::statespace::{AssemblyError, Flight};

/// The eigenvalues of A at airspeed u (1/s).
pub fn roots_at(case: &FlutterCase, fit: &Fit, u: f64) -> Result<Vec<Complex64>, AssemblyError> {
    let plant = case.plant;
    // The altitude only sets the CS-25 gust velocity and the logs; A does not depend on it.
    let flight = Flight {
        airspeed: u,
        density: case.density,
        altitude: 0.0,
    };
    let model = plant.state_space(fit, case.semichord, &flight, case.units)?;
    Ok(model.a.complex_eigenvalues().iter().copied().collect())
}

/// Assigns the roots (Im > 0, and real roots as candidates too) to the predicted branch
/// roots, greedily by distance.
pub(crate) fn assign(roots: &[Complex64], predicted: &[Complex64]) -> Vec<Complex64> {
    let candidates: Vec<Complex64> = roots.iter().copied().filter(|r| r.im >= 0.0).collect();
    let mut pairs = Vec::new();
    for (j, p) in predicted.iter().enumerate() {
        for (c, r) in candidates.iter().enumerate() {
            pairs.push(((r - p).norm(), j, c));
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = predicted.to_vec();
    let (mut done, mut used) = (vec![false; predicted.len()], vec![false; candidates.len()]);
    for (_, j, c) in pairs {
        if !done[j] && !used[c] {
            out[j] = candidates[c];
            done[j] = true;
            used[c] = true;
        }
    }
    out
}

/// The tracker's state: the branch roots at the last two airspeeds.
#[derive(Clone)]
struct Track {
    u: f64,
    roots: Vec<Complex64>,
    previous: Option<(f64, Vec<Complex64>)>,
}

impl Track {
    fn predict(&self, u: f64) -> Vec<Complex64> {
        match &self.previous {
            Some((u0, r0)) if (self.u - u0).abs() > 0.0 => {
                let t = (u - self.u) / (self.u - u0);
                self.roots
                    .iter()
                    .zip(r0)
                    .map(|(r, r0)| r + (r - r0) * t)
                    .collect()
            }
            _ => self.roots.clone(),
        }
    }
}

fn step<E>(
    track: &Track,
    u: f64,
    solve: &impl Fn(f64) -> Result<Vec<Complex64>, E>,
) -> Result<Track, E> {
    let roots = assign(&solve(u)?, &track.predict(u));
    Ok(Track {
        u,
        roots,
        previous: Some((track.u, track.roots.clone())),
    })
}

fn advance<E>(
    track: &Track,
    u: f64,
    steps: usize,
    solve: &impl Fn(f64) -> Result<Vec<Complex64>, E>,
) -> Result<Track, E> {
    let mut t = track.clone();
    for v in substeps(track.u, u, steps) {
        t = step(&t, v, solve)?;
    }
    Ok(t)
}

/// Tracks the structural branches over the airspeeds and finds the crossings.
pub fn solve(
    case: &FlutterCase,
    fit: &Fit,
    airspeeds: &[f64],
    in_vacuo: &[f64],
) -> Result<MethodResult, AssemblyError> {
    let solve = |u: f64| roots_at(case, fit, u);
    track_branches(&solve, airspeeds, in_vacuo, &case.plant.structure.names)
}

/// The tracking and bisection of [`solve`], for any root solver (also used by [`super::pk`]'s
/// tests for comparison).
pub fn track_branches<E: std::fmt::Display>(
    solve: &impl Fn(f64) -> Result<Vec<Complex64>, E>,
    airspeeds: &[f64],
    in_vacuo: &[f64],
    names: &[String],
) -> Result<MethodResult, E> {
    let u0 = 0.05 * airspeeds[0];
    let start = Track {
        u: u0,
        roots: assign(
            &solve(u0)?,
            &in_vacuo
                .iter()
                .map(|w| Complex64::new(0.0, *w))
                .collect::<Vec<_>>(),
        ),
        previous: None,
    };
    let mut track = advance(&start, airspeeds[0], 8, solve)?;
    let mut tracks = vec![track.clone()];
    for &u in &airspeeds[1..] {
        track = advance(&track, u, 4, solve)?;
        tracks.push(track.clone());
    }
    let n = in_vacuo.len();
    let mut branches: Vec<Branch> = (0..n)
        .map(|j| Branch {
            name: names[j].clone(),
            airspeed: airspeeds.to_vec(),
            damping: tracks.iter().map(|t| damping_of(t.roots[j])).collect(),
            frequency: tracks.iter().map(|t| t.roots[j].im).collect(),
            roots: tracks.iter().map(|t| t.roots[j]).collect(),
        })
        .collect();
    let mut crossings = Vec::new();
    let mut warnings = Vec::new();
    for (j, branch) in branches.iter_mut().enumerate() {
        for i in 0..airspeeds.len() - 1 {
            let (a, b) = (branch.roots[i].re, branch.roots[i + 1].re);
            if a <= 0.0 && b > 0.0 {
                let failed = std::cell::Cell::new(None);
                let (u, w) = bisect(
                    (airspeeds[i], tracks[i].clone()),
                    (airspeeds[i + 1], branch.roots[i + 1].im),
                    |u, from: &Track, _| match advance(from, u, 2, solve) {
                        Ok(t) => (t.roots[j].re, t.roots[j].im, t),
                        Err(e) => {
                            failed.set(Some(e));
                            (1.0, f64::NAN, from.clone())
                        }
                    },
                );
                if let Some(e) = failed.take() {
                    warnings.push(format!("eigen: bisection of {}: {e}", branch.name));
                }
                crossings.push(Crossing {
                    mode: branch.name.clone(),
                    airspeed: u,
                    frequency: w,
                });
            }
        }
    }
    crossings.sort_by(|a, b| a.airspeed.total_cmp(&b.airspeed));
    Ok(MethodResult {
        branches,
        crossings,
        warnings,
    })
}
