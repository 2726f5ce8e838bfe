//! Frequency-domain aerodynamics of the Doublet Point Method: assemble D (Eq. 12), factor it
//! once per (M, k), solve w = D p (Eq. 15) for every mode, and integrate the loads.

pub mod aic;
pub mod dense;
pub mod derivatives;
pub mod gaf;
pub mod krylov;
pub mod loads;
pub mod mirror;
pub mod modes;
pub mod nonplanar;
pub mod resolution;
pub mod station;

use num_complex::Complex64;

use crate::geometry::{ControlSurface, Mesh};
use crate::progress::Progress;
pub use aic::Reduction;
pub use loads::{ModeLoads, StripLoad};
pub use modes::{GustDirection, Mode, ModeKind};
pub use station::{LoadStation, StationQuantity};

/// Everything the frequency-domain solution needs (lengths over b).
#[derive(Debug, Clone)]
pub struct AeroModel {
    pub mesh: Mesh,
    pub control_surfaces: Vec<ControlSurface>,
    pub mach: f64,
    pub modes: Vec<Mode>,
    /// x_m of Eqs. (33)/(35).
    pub moment_axis_x: f64,
    /// `Symmetric` or `Antisymmetric` only for a model whose surfaces are all mirrored.
    pub reduction: Reduction,
    /// Load stations: three GAF output rows each ([`station`]).
    pub load_stations: Vec<LoadStation>,
}

/// The solution at one reduced frequency.
#[derive(Debug, Clone)]
pub struct FrequencyResult {
    pub reduced_frequency: f64,
    /// Δp per element (images included), one vector per mode.
    pub pressure: Vec<Vec<Complex64>>,
    /// Integrated loads, one per mode.
    pub loads: Vec<ModeLoads>,
    /// Hinge-moment coefficient of every control surface, per mode:
    /// C_H = Σ Δp Δ h_δ / (S b), with h_δ the unit hinge rotation (trailing edge down), i.e.
    /// the work of the pressure on a unit flap rotation; positive drives the trailing edge down.
    pub hinge_moments: Vec<Vec<Complex64>>,
}

/// Relative residual ‖w - D Δp‖ / ‖w‖ to which [`AeroModel::solve_sweep`] solves by GMRES:
/// near the round-off of the direct solution (the LU's backward error is some 1e-15 ‖D‖),
/// so the pressures agree with the factored ones to about the condition number times it.
pub const SWEEP_TOLERANCE: f64 = 1e-12;

/// GMRES steps allowed to refine a single-precision factorisation's solution of its own D
/// before [`AeroModel::solve_sweep`] factors in double precision instead (a well-conditioned
/// D needs 2 to 4).
pub const REFINEMENT_STEPS: usize = 12;

/// The order of D from which [`AeroModel::solve`] factors it in single precision
/// ([`solve_mixed`]). At n = 1600 the f32 LU with the refinement's 2-4 GMRES steps (each a
/// product with D and a pair of triangular solves, O(n²)) takes 0.53-0.62 of the f64 LU's
/// time (`cargo bench --bench dpm`, README "Speed"); below some
/// hundreds of unknowns the assembly outweighs the LU, and the small bundled models keep the
/// f64 solution bit for bit.
pub const MIXED_PRECISION_MIN_UNKNOWNS: usize = 1000;

/// Solves D x = w for the columns of `solution` (in place) with D's LU in single precision,
/// the answer refined by GMRES on the double-precision system to [`SWEEP_TOLERANCE`]
/// (mixed-precision iterative refinement: M⁻¹D = I to the f32 round-off times D's condition
/// number, so a few steps; Higham, "Accuracy and Stability of Numerical Algorithms", §12.1),
/// from `start` or zero. Returns the f32 factors and the steps taken; `None` where the
/// refinement did not converge in [`REFINEMENT_STEPS`] (a D too ill-conditioned for f32),
/// and then the solution comes from an f64 LU of D.
pub fn solve_mixed(
    d: dense::ColumnMajor,
    solution: &mut [Vec<Complex64>],
    start: Option<&[Vec<Complex64>]>,
) -> Option<(dense::SingleLuFactors, usize)> {
    let lu = dense::SingleLuFactors::factor(&d);
    // On failure GMRES leaves the right-hand sides as they were.
    match krylov::solve_preconditioned(&d, &lu, solution, start, SWEEP_TOLERANCE, REFINEMENT_STEPS)
    {
        Ok(steps) => Some((lu, steps)),
        Err(_) => {
            dense::solve_in_place(d, solution);
            None
        }
    }
}

/// How [`AeroModel::solve_sweep`] solved one reduced frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SweepStep {
    /// D factored (LU with partial pivoting): in single precision, the solution refined by
    /// GMRES on the double-precision system in `refinement_steps`; in double precision
    /// (`None`) where that does not converge.
    Factored {
        reduced_frequency: f64,
        refinement_steps: Option<usize>,
    },
    /// GMRES preconditioned by an earlier k's factors, in `iterations` steps.
    Iterative {
        reduced_frequency: f64,
        iterations: usize,
    },
}

impl AeroModel {
    /// Solves every reduced frequency one after another, in the order given (`doublet aero`;
    /// [`gaf::sample`] solves them in parallel); `progress` counts them.
    pub fn solve_frequencies(
        &self,
        reduced_frequencies: &[f64],
        progress: &dyn Progress,
    ) -> Vec<FrequencyResult> {
        let message = format!("DPM, {} elements", self.mesh.elements.len());
        progress.start(&message, reduced_frequencies.len() as u64, "k");
        let results = if self.unknowns() > gaf::PARALLEL_K_MAX_UNKNOWNS {
            let mut results = Vec::with_capacity(reduced_frequencies.len());
            self.solve_sweep(reduced_frequencies, |r| {
                results.push(r);
                progress.advance(1);
            });
            results
        } else {
            reduced_frequencies
                .iter()
                .map(|&k| {
                    let r = self.solve(k);
                    progress.advance(1);
                    r
                })
                .collect()
        };
        progress.finish();
        results
    }

    /// The order of D: every element without symmetry, the primaries under a reduction.
    pub fn unknowns(&self) -> usize {
        match self.reduction {
            Reduction::Full => self.mesh.elements.len(),
            _ => self.mesh.n_primary,
        }
    }

    /// Solves Eq. (15) for all modes at one reduced frequency, with one LU factorisation:
    /// in double precision below [`MIXED_PRECISION_MIN_UNKNOWNS`], above it in single
    /// precision with the solution refined to [`SWEEP_TOLERANCE`] ([`solve_mixed`]).
    pub fn solve(&self, reduced_frequency: f64) -> FrequencyResult {
        self.solve_factored(
            reduced_frequency,
            self.unknowns() >= MIXED_PRECISION_MIN_UNKNOWNS,
        )
    }

    /// [`Self::solve`] with D's LU in double precision at any order: the reference the
    /// mixed-precision and iterative solutions are checked and timed against.
    pub fn solve_double_precision(&self, reduced_frequency: f64) -> FrequencyResult {
        self.solve_factored(reduced_frequency, false)
    }

    fn solve_factored(&self, k: f64, mixed: bool) -> FrequencyResult {
        let d = aic::assemble(&self.mesh, self.mach, k, self.reduction);
        let mut solution = self.upwash(k, d.n);
        if mixed {
            solve_mixed(d, &mut solution, None);
        } else {
            dense::solve_in_place(d, &mut solution);
        }
        self.result(k, solution)
    }

    /// Solves every reduced frequency in the order given, one after another, factoring D
    /// only where it must: each k after the first is solved by GMRES preconditioned by the
    /// LU factors of an earlier k ([`krylov`], to [`SWEEP_TOLERANCE`]), and factored itself
    /// (becoming the next preconditioner) when GMRES would cost more than a factorisation.
    /// The factors are single precision (mixed precision: GMRES on the double-precision
    /// system refines the answer to the same tolerance).
    /// For models of thousands of elements, where the 8/3 n³ of an LU outweighs the
    /// assembly; `each` receives the results in order.
    pub fn solve_sweep(
        &self,
        reduced_frequencies: &[f64],
        mut each: impl FnMut(FrequencyResult),
    ) -> Vec<SweepStep> {
        let mut anchor: Option<dense::SingleLuFactors> = None;
        // Set once a D is too ill-conditioned for single-precision factors: f64 LU from then on.
        let mut double_only = false;
        // The previous k's solution starts the next GMRES.
        let mut previous: Option<Vec<Vec<Complex64>>> = None;
        let mut steps = Vec::with_capacity(reduced_frequencies.len());
        for &k in reduced_frequencies {
            let d = aic::assemble(&self.mesh, self.mach, k, self.reduction);
            let mut solution = self.upwash(k, d.n);
            let step = if double_only {
                dense::solve_in_place(d, &mut solution);
                SweepStep::Factored {
                    reduced_frequency: k,
                    refinement_steps: None,
                }
            } else {
                // One LU in GMRES steps: the LU's 8/3 n³ flops run at dense-kernel speed, a step
                // (a triangular solve pair and a product with D per right-hand side) reads both
                // n² matrices from memory: measured at n = 5000 with 4 right-hand sides, an LU
                // costs 37 steps (8.65 s against 0.23 s, f64 factors; f32 ones cost less, so the
                // rule leans towards factoring), n / (33 m). GMRES gets twice that before
                // the factorisation takes over; a k that took more than half of it is factored
                // after its solve, so the next k start near their own preconditioner.
                let lu_in_steps = (d.n / (33 * solution.len().max(1))).max(4);
                let limit = 2 * lu_in_steps;
                // On failure GMRES leaves the right-hand sides as they were.
                let attempt = anchor.as_ref().map(|lu| {
                    let start = previous.as_deref();
                    krylov::solve_preconditioned(
                        &d,
                        lu,
                        &mut solution,
                        start,
                        SWEEP_TOLERANCE,
                        limit,
                    )
                });
                match attempt {
                    Some(Ok(iterations)) => {
                        if iterations > lu_in_steps / 2 {
                            // Converged but slowly: this k's factors precondition the next ones.
                            anchor = Some(dense::SingleLuFactors::factor(&d));
                        }
                        SweepStep::Iterative {
                            reduced_frequency: k,
                            iterations,
                        }
                    }
                    None | Some(Err(_)) => {
                        let refined = solve_mixed(d, &mut solution, previous.as_deref());
                        let refinement_steps = refined.as_ref().map(|(_, steps)| *steps);
                        double_only = refined.is_none();
                        anchor = refined.map(|(lu, _)| lu);
                        SweepStep::Factored {
                            reduced_frequency: k,
                            refinement_steps,
                        }
                    }
                }
            };
            steps.push(step);
            previous = Some(solution.clone());
            each(self.result(k, solution));
        }
        steps
    }

    /// The right-hand sides of Eq. (15): each mode's upwash at the n unknowns' upwash points
    /// (Eq. 16).
    fn upwash(&self, k: f64, n: usize) -> Vec<Vec<Complex64>> {
        self.modes
            .iter()
            .map(|m| {
                let mut w = m.upwash(&self.mesh, &self.control_surfaces, k);
                w.truncate(n);
                w
            })
            .collect()
    }

    /// Δp on every element (images from their primaries), loads and hinge moments from the
    /// solution of Eq. (15).
    fn result(&self, k: f64, solution: Vec<Vec<Complex64>>) -> FrequencyResult {
        let mesh = &self.mesh;
        let sign = self.reduction.image_sign();
        let pressure: Vec<Vec<Complex64>> = solution
            .iter()
            .map(|p| {
                (0..mesh.elements.len())
                    .map(|e| match (self.reduction, mesh.elements[e].image_of) {
                        (Reduction::Full, _) | (_, None) => p[e],
                        (_, Some(primary)) => sign * p[primary],
                    })
                    .collect()
            })
            .collect();
        let area = mesh.total_area();
        let shapes: Vec<Vec<f64>> = self
            .control_surfaces
            .iter()
            .enumerate()
            .map(|(c, _)| {
                let unit = Mode {
                    name: String::new(),
                    kind: ModeKind::Control { control_surface: c },
                };
                let mut h = unit
                    .displacement_at_doublets(mesh, &self.control_surfaces)
                    .unwrap_or_default();
                // Under an antisymmetric reduction the image moves opposite to its primary.
                for (e, element) in mesh.elements.iter().enumerate() {
                    if element.image_of.is_some() && self.reduction != Reduction::Full {
                        h[e] *= sign;
                    }
                }
                h
            })
            .collect();
        FrequencyResult {
            reduced_frequency: k,
            loads: pressure
                .iter()
                .map(|dp| loads::integrate(mesh, dp, self.moment_axis_x))
                .collect(),
            hinge_moments: pressure
                .iter()
                .map(|dp| {
                    shapes
                        .iter()
                        .map(|h| loads::generalized_force(mesh, dp, h) / area)
                        .collect()
                })
                .collect(),
            pressure,
        }
    }
}
