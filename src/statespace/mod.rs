//! The continuous aeroelastic state space x' = A x + B u, y = C x + D u of a structural model
//! ([`crate::structure`]), its control-surface actuators and Roger's approximation of the
//! generalized aerodynamic forces ([`crate::rfa`]), in dimensional units: those of the scenario
//! ([`crate::units`], SI by default).
//!
//! # Equations
//!
//! Aerodynamic coordinates ξ (the GAF columns, [`crate::aero::gaf`]): ξ_s = T q for the
//! structural coordinates (T = diag(scale_j), [`crate::structure::aero_mode`]), ξ_c = δ_c
//! (rad) for each actuated control surface, ξ_g = w_g/U for the gust. With Roger's
//! approximation (Roger 1977, AGARD CP-228), p = s b/U, the force of GAF row r is
//!
//! ```text
//! F_r = q∞ b³ [A0 ξ + A1 (b/U) ξ' + A2 (b/U)² ξ'' + Σ_c Σ_j A_{2+j} x_{c,j}]
//! x_{c,j}' = -(U/b) β_{c,j} x_{c,j} + ξ_c'          (one lag state per column and lag)
//! ```
//!
//! the standard Roger realisation (Karpel, J. Aircraft 19(3), 1982, Eq. 7, with E = I: one
//! lag state per aerodynamic coordinate and lag; β_{c,j} the lags of column c, the gust
//! column's own set when fitted with `gust_lags`). The structure (Wright & Cooper, 2nd ed.,
//! §§ 13-14) is `M q'' + C q' + K q = Tᵀ F_modes`; moving the A2 q'' term to the left,
//!
//! ```text
//! [M - q∞ b³ (b/U)² Tᵀ A2_ss T] q'' = -C q' - K q + Tᵀ F_modes(without the q'' term),
//! ```
//!
//! which is linear in the states and inputs. Actuators: second order
//! δ'' = ω² (u - δ) - 2 ζ ω δ' (states δ, δ'), or first order δ' = ω (u - δ) (state δ; its
//! δ'' is not finite at a command step, so the A2 δ'' apparent-mass term is left out for it).
//!
//! States x = [q, q', lag states, actuator states] (then the turbulence filter's, appended
//! by [`gust_filter`]; [`feedback`] closes a loop on the commands). Inputs u = [gust.w (m/s), gust.w_dot
//! (m/s²), gust.w_ddot (m/s³), command.<surface> (rad) ...]: the gust enters through
//! ξ_g = w/U, ξ_g' = w'/U, ξ_g'' = w''/U. Outputs: q, q', q'' per coordinate, deflection, rate
//! (and acceleration, second order) per control surface, acceleration (m/s²) and load-factor
//! increment (g) per structural point, and the aerodynamic load rows of Q: `lift` (N,
//! L = q∞ b² Q), `pitching_moment`, `root_bending_moment`, `hinge_moment.<surface>` (N m,
//! q∞ b³ Q) and `root_shear` (N, q∞ b² Q: the lift of the half wing at y > 0). Loads are
//! aerodynamic only (no inertia relief).

pub mod feedback;
pub mod gust_filter;

use nalgebra::DMatrix;

use crate::rfa::Fit;
use crate::structure::StructuralModel;
use crate::units::UnitSystem;

/// The flight condition (in the scenario's [`UnitSystem`], true airspeed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flight {
    /// U, TAS (m/s in SI).
    pub airspeed: f64,
    /// ρ (kg/m³ in SI).
    pub density: f64,
    /// For the gust rules and the ISA Mach check (m in SI).
    pub altitude: f64,
}

impl Flight {
    /// q∞ = ½ ρ U² (Pa in SI).
    pub fn dynamic_pressure(&self) -> f64 {
        0.5 * self.density * self.airspeed * self.airspeed
    }
}

/// Actuator dynamics from command u to deflection δ (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ActuatorDynamics {
    /// δ' = ω (u - δ), ω in rad/s.
    FirstOrder { bandwidth: f64 },
    /// δ'' = ω² (u - δ) - 2 ζ ω δ', ω in rad/s.
    SecondOrder { frequency: f64, damping: f64 },
}

/// The actuator of one control surface (named as in `[[control_surface]]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator {
    pub surface: String,
    pub dynamics: ActuatorDynamics,
}

/// A named state, input or output with its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    pub name: String,
    pub unit: String,
}

fn signal(name: impl Into<String>, unit: impl Into<String>) -> Signal {
    Signal {
        name: name.into(),
        unit: unit.into(),
    }
}

/// x' = A x + B u, y = C x + D u.
#[derive(Debug, Clone)]
pub struct StateSpace {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub d: DMatrix<f64>,
    pub states: Vec<Signal>,
    pub inputs: Vec<Signal>,
    pub outputs: Vec<Signal>,
}

/// The aeroelastic plant: the structure and the actuated control surfaces whose generalized
/// forces the GAF columns give (in the scenario's units).
#[derive(Debug, Clone)]
pub struct Plant {
    pub structure: StructuralModel,
    /// `ξ_j = scales[j] q_j`: the aero coordinate of each structural coordinate.
    pub scales: Vec<f64>,
    /// In the order of the aero control modes (after the structural modes).
    pub actuators: Vec<Actuator>,
}

/// Names of the gust inputs (first in the input vector).
pub const GUST_INPUTS: [&str; 3] = ["gust.w", "gust.w_dot", "gust.w_ddot"];

/// Name of the command input of a control surface.
pub fn command_input(surface: &str) -> String {
    format!("command.{surface}")
}

/// Name of the GAF column of the gust.
pub const GUST_COLUMN: &str = "gust";

/// The state vector [q, q', lag states, actuator states] and the input vector [gust w, w',
/// w'', commands] with their names and units; each lag state's (column, lag, β); the index
/// of each actuator's δ.
struct Layout {
    states: Vec<Signal>,
    inputs: Vec<Signal>,
    lags: Vec<(usize, usize, f64)>,
    act_index: Vec<usize>,
}

fn layout(
    structure: &StructuralModel,
    actuators: &[Actuator],
    fit: &Fit,
    expected: &[String],
    units: UnitSystem,
) -> Layout {
    let (n, nc) = (structure.len(), actuators.len());
    let mut states = Vec::new();
    for (name, unit) in structure.names.iter().zip(&structure.units) {
        states.push(signal(name.clone(), unit.clone()));
    }
    for (name, unit) in structure.names.iter().zip(&structure.units) {
        states.push(signal(format!("{name}_rate"), format!("{unit}/s")));
    }
    // Lag states (c, j) with their pole -(U/b) β.
    let column_unit = |c: usize| -> &str {
        if c < n {
            // ξ_s = scale q: h/b is dimensionless, an angle stays in rad.
            if structure.units[c] == "rad" {
                "rad"
            } else {
                "1"
            }
        } else if c < n + nc {
            "rad"
        } else {
            "1"
        }
    };
    let mut lags: Vec<(usize, usize, f64)> = Vec::new();
    for (c, column) in expected.iter().enumerate() {
        for (j, &beta) in fit.lags_of(c).iter().enumerate() {
            lags.push((c, j, beta));
            states.push(signal(format!("lag.{column}.{}", j + 1), column_unit(c)));
        }
    }
    // Index of δ (and δ') of each actuator.
    let mut act_index = Vec::new();
    for a in actuators {
        let i = states.len();
        states.push(signal(format!("{}.deflection", a.surface), "rad"));
        if matches!(a.dynamics, ActuatorDynamics::SecondOrder { .. }) {
            states.push(signal(format!("{}.rate", a.surface), "rad/s"));
        }
        act_index.push(i);
    }
    let mut inputs = vec![
        signal(GUST_INPUTS[0], units.speed()),
        signal(GUST_INPUTS[1], units.acceleration()),
        signal(GUST_INPUTS[2], format!("{}/s^3", units.length())),
    ];
    for a in actuators {
        inputs.push(signal(command_input(&a.surface), "rad"));
    }
    Layout {
        states,
        inputs,
        lags,
        act_index,
    }
}

/// Why [`assemble`] cannot build the state space.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AssemblyError {
    /// The fit is of another plant: its columns are not the structure's coordinates, the
    /// actuated surfaces and the gust, or its mode rows not the coordinates and surfaces.
    #[error(
        "the fitted GAF columns {columns:?} (mode rows {mode_rows}) do not match the structure \
         and actuators {expected:?}"
    )]
    ColumnsMismatch {
        columns: Vec<String>,
        mode_rows: usize,
        expected: Vec<String>,
    },
    /// The apparent mass (A2) cancels the structural mass: q'' is not determined.
    #[error("the aeroelastic mass matrix M - q b^3 (b/U)^2 T' A2 T is singular")]
    SingularMass,
}

/// Builds the state space. The fit's columns must be the structure's coordinates, then the
/// actuated surfaces, then the gust; its first rows the structure's coordinates.
pub fn assemble(
    structure: &StructuralModel,
    actuators: &[Actuator],
    fit: &Fit,
    semichord: f64,
    scales: &[f64],
    flight: &Flight,
    units: UnitSystem,
) -> Result<StateSpace, AssemblyError> {
    let n = structure.len();
    let nc = actuators.len();
    let samples = &fit.samples;
    let mut expected: Vec<String> = structure.names.clone();
    expected.extend(actuators.iter().map(|a| a.surface.clone()));
    expected.push(GUST_COLUMN.to_string());
    // Mode rows: the structure's coordinates, then the control surfaces' (their hinge
    // moments, repeated among the output rows as `hinge_moment.<surface>`).
    let n_mode_rows = n + nc;
    if samples.columns != expected
        || samples.n_mode_rows != n_mode_rows
        || samples.rows[..n_mode_rows] != expected[..n_mode_rows]
    {
        return Err(AssemblyError::ColumnsMismatch {
            columns: samples.columns.clone(),
            mode_rows: samples.n_mode_rows,
            expected,
        });
    }
    let (u, b) = (flight.airspeed, semichord);
    let qb3 = flight.dynamic_pressure() * b.powi(3);
    let ncol = expected.len();
    let gust = ncol - 1;

    // ---- the state and input vectors --------------------------------------------------
    let Layout {
        states,
        inputs,
        lags,
        act_index,
    } = layout(structure, actuators, fit, &expected, units);
    let nx = states.len();
    let lag0 = 2 * n;
    let act0 = lag0 + lags.len();
    let nu = inputs.len();
    let nz = nx + nu;
    let (iw, iwd, iwdd) = (nx, nx + 1, nx + 2);
    let command = |i: usize| nx + 3 + i;

    // ---- ξ, ξ' and ξ'' (without q'') as linear forms on z = [x; u] -------------------
    let mut xi0 = DMatrix::<f64>::zeros(ncol, nz);
    let mut xi1 = DMatrix::<f64>::zeros(ncol, nz);
    let mut xi2 = DMatrix::<f64>::zeros(ncol, nz);
    for s in 0..n {
        xi0[(s, s)] = scales[s];
        xi1[(s, n + s)] = scales[s];
    }
    // The actuators' δ', δ'' and their own state derivatives.
    let mut act_rows: Vec<(usize, DMatrix<f64>)> = Vec::new();
    for (i, a) in actuators.iter().enumerate() {
        let c = n + i;
        let d = act_index[i];
        xi0[(c, d)] = 1.0;
        match a.dynamics {
            ActuatorDynamics::FirstOrder { bandwidth: w } => {
                let mut rate = DMatrix::zeros(1, nz);
                rate[(0, d)] = -w;
                rate[(0, command(i))] = w;
                xi1.row_mut(c).copy_from(&rate);
                act_rows.push((d, rate));
            }
            ActuatorDynamics::SecondOrder {
                frequency: w,
                damping: zeta,
            } => {
                xi1[(c, d + 1)] = 1.0;
                let mut acc = DMatrix::zeros(1, nz);
                acc[(0, d)] = -w * w;
                acc[(0, d + 1)] = -2.0 * zeta * w;
                acc[(0, command(i))] = w * w;
                xi2.row_mut(c).copy_from(&acc);
                let mut rate = DMatrix::zeros(1, nz);
                rate[(0, d + 1)] = 1.0;
                act_rows.push((d, rate));
                act_rows.push((d + 1, acc));
            }
        }
    }
    xi0[(gust, iw)] = 1.0 / u;
    xi1[(gust, iwd)] = 1.0 / u;
    xi2[(gust, iwdd)] = 1.0 / u;

    // Term t of row r, column c.
    let coef = |r: usize, c: usize, t: usize| fit.coefficients[r][c][t];
    // F_r without the q'' term, as a form on z (one row).
    let force = |r: usize| -> DMatrix<f64> {
        let mut f = DMatrix::zeros(1, nz);
        for c in 0..ncol {
            let row0 = xi0.row(c) * coef(r, c, 0);
            let row1 = xi1.row(c) * (coef(r, c, 1) * b / u);
            let row2 = xi2.row(c) * (coef(r, c, 2) * (b / u).powi(2));
            f += row0 + row1 + row2;
        }
        for (l, &(c, j, _)) in lags.iter().enumerate() {
            f[(0, lag0 + l)] += coef(r, c, 3 + j);
        }
        f * qb3
    };
    // The q'' coefficients of F_r: q∞ b³ (b/U)² A2[r][s] scale_s.
    let force_acc = |r: usize| -> DMatrix<f64> {
        DMatrix::from_fn(1, n, |_, s| {
            qb3 * (b / u).powi(2) * coef(r, s, 2) * scales[s]
        })
    };

    // ---- the structural accelerations q'' = Acc z --------------------------------------
    let mut m_bar = structure.mass.clone();
    let mut rhs = DMatrix::<f64>::zeros(n, nz);
    for i in 0..n {
        let fa = force_acc(i);
        for s in 0..n {
            m_bar[(i, s)] -= scales[i] * fa[(0, s)];
        }
        let mut row = force(i) * scales[i];
        for s in 0..n {
            row[(0, s)] -= structure.stiffness[(i, s)];
            row[(0, n + s)] -= structure.damping[(i, s)];
        }
        rhs.row_mut(i).copy_from(&row);
    }
    let acc = m_bar
        .clone()
        .lu()
        .solve(&rhs)
        .ok_or(AssemblyError::SingularMass)?;

    // ---- x' = [A B] z ------------------------------------------------------------------
    let mut ab = DMatrix::<f64>::zeros(nx, nz);
    for s in 0..n {
        ab[(s, n + s)] = 1.0;
        ab.row_mut(n + s).copy_from(&acc.row(s));
    }
    for (l, &(c, _, beta)) in lags.iter().enumerate() {
        let mut row = xi1.row(c).into_owned();
        row[(0, lag0 + l)] -= u / b * beta;
        ab.row_mut(lag0 + l).copy_from(&row);
    }
    for (i, row) in &act_rows {
        ab.row_mut(*i).copy_from(row);
    }
    debug_assert!(act0 <= nx);

    // ---- y = [C D] z -------------------------------------------------------------------
    let mut outputs = Vec::new();
    let mut rows: Vec<DMatrix<f64>> = Vec::new();
    let unit_row = |i: usize| {
        let mut r = DMatrix::zeros(1, nz);
        r[(0, i)] = 1.0;
        r
    };
    for (s, (name, unit)) in structure.names.iter().zip(&structure.units).enumerate() {
        outputs.push(signal(name.clone(), unit.clone()));
        rows.push(unit_row(s));
        outputs.push(signal(format!("{name}_rate"), format!("{unit}/s")));
        rows.push(unit_row(n + s));
        outputs.push(signal(
            format!("{name}_acceleration"),
            format!("{unit}/s^2"),
        ));
        rows.push(acc.rows(s, 1).into_owned());
    }
    for (i, a) in actuators.iter().enumerate() {
        let c = n + i;
        outputs.push(signal(format!("{}.deflection", a.surface), "rad"));
        rows.push(xi0.rows(c, 1).into_owned());
        outputs.push(signal(format!("{}.rate", a.surface), "rad/s"));
        rows.push(xi1.rows(c, 1).into_owned());
        if matches!(a.dynamics, ActuatorDynamics::SecondOrder { .. }) {
            outputs.push(signal(format!("{}.acceleration", a.surface), "rad/s^2"));
            rows.push(xi2.rows(c, 1).into_owned());
        }
    }
    // Σ_j w_j q_j as an output row over the state vector z.
    let coordinate_sum = |weights: &[f64]| {
        let mut r = DMatrix::zeros(1, nz);
        for (j, w) in weights.iter().enumerate() {
            r[(0, j)] = *w;
        }
        r
    };
    for a in &structure.angles {
        outputs.push(signal(a.name.clone(), "rad"));
        rows.push(coordinate_sum(&a.weights));
    }
    for p in &structure.points {
        outputs.push(signal(format!("{}.deflection", p.name), units.length()));
        rows.push(coordinate_sum(&p.weights));
        let w = DMatrix::from_row_slice(1, n, &p.weights);
        let point_acc = &w * &acc;
        outputs.push(signal(
            format!("{}.acceleration", p.name),
            units.acceleration(),
        ));
        rows.push(point_acc.clone());
        outputs.push(signal(format!("{}.load_factor", p.name), "g"));
        rows.push(point_acc / units.standard_gravity());
    }
    for r in n_mode_rows..samples.rows.len() {
        let name = &samples.rows[r];
        // L = q b² Q_lift (and the half wing's lift, `root_shear`); the moments are q b³ Q.
        let (scale, unit) = if name == "lift" || name == crate::aero::gaf::ROOT_SHEAR {
            (1.0 / b, units.force().to_string())
        } else if name.starts_with("pressure.") {
            // Δp = q Δp̂ (the rows of [`crate::rfa::pressure`]).
            (1.0 / b.powi(3), units.pressure().to_string())
        } else {
            (1.0, units.moment())
        };
        let row = (force(r) + force_acc(r) * &acc) * scale;
        outputs.push(signal(name.clone(), unit));
        rows.push(row);
    }
    let mut cd = DMatrix::<f64>::zeros(rows.len(), nz);
    for (i, r) in rows.iter().enumerate() {
        cd.row_mut(i).copy_from(r);
    }
    Ok(StateSpace {
        a: ab.columns(0, nx).into_owned(),
        b: ab.columns(nx, nu).into_owned(),
        c: cd.columns(0, nx).into_owned(),
        d: cd.columns(nx, nu).into_owned(),
        states,
        inputs,
        outputs,
    })
}

/// Largest real part of the eigenvalues of `a` (1/s for a state matrix).
pub fn max_real_part(a: &DMatrix<f64>) -> f64 {
    a.complex_eigenvalues()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

impl StateSpace {
    /// Largest real part of the eigenvalues of A (1/s): > 0 means the model is unstable
    /// (flutter or divergence at this flight condition).
    pub fn max_real_eigenvalue(&self) -> f64 {
        max_real_part(&self.a)
    }

    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|s| s.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rfa::accuracy::ErrorSummary;
    use crate::rfa::{RfaSettings, Samples};
    use crate::structure::ModeShape;

    /// A section plunging in one coordinate `h` (M = 1, K = 1, C = 0) and a fit of the GAF
    /// columns `columns` without lags whose only term is the apparent mass Q_hh = A2 p².
    fn plunge(a2: f64, columns: &[&str]) -> (StructuralModel, Fit) {
        let one = |v: f64| DMatrix::from_element(1, 1, v);
        let structure = StructuralModel {
            kind: "test".into(),
            names: vec!["h".into()],
            units: vec!["m".into()],
            mass: one(1.0),
            damping: one(0.0),
            stiffness: one(1.0),
            shapes: vec![ModeShape::Heave],
            points: Vec::new(),
            angles: Vec::new(),
        };
        let mut coefficients = vec![vec![vec![0.0; 3]; columns.len()]];
        coefficients[0][0][2] = a2;
        let fit = Fit {
            samples: Samples {
                k: vec![0.0],
                rows: vec!["h".into()],
                columns: columns.iter().map(|c| c.to_string()).collect(),
                gust: columns.iter().map(|c| *c == GUST_COLUMN).collect(),
                n_mode_rows: 1,
                q: Vec::new(),
                warnings: Vec::new(),
            },
            settings: RfaSettings::default(),
            lags: Vec::new(),
            gust_lags: None,
            coefficients,
            errors: Vec::new(),
            overall: ErrorSummary::default(),
            motion_error: None,
            gust_error: None,
            optimizations: Vec::new(),
            warnings: Vec::new(),
            pressure: None,
        };
        (structure, fit)
    }

    /// b = 1, U = 1 and ρ = 2 (q∞ = 1): the apparent mass q∞ b³ (b/U)² A2 is A2.
    fn build(structure: &StructuralModel, fit: &Fit) -> Result<StateSpace, AssemblyError> {
        let flight = Flight {
            airspeed: 1.0,
            density: 2.0,
            altitude: 0.0,
        };
        assemble(structure, &[], fit, 1.0, &[1.0], &flight, UnitSystem::Si)
    }

    #[test]
    fn statespace_without_aerodynamic_forces_is_the_oscillator() {
        let (structure, fit) = plunge(0.0, &["h", GUST_COLUMN]);
        let ss = build(&structure, &fit).unwrap();
        assert_eq!(ss.a, DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]));
        assert_eq!(ss.b, DMatrix::zeros(2, 3));
    }

    #[test]
    fn statespace_fit_of_another_plant_is_refused() {
        let (structure, fit) = plunge(0.0, &["h"]);
        let err = build(&structure, &fit).unwrap_err();
        assert_eq!(
            err.to_string(),
            "the fitted GAF columns [\"h\"] (mode rows 1) do not match the structure and \
             actuators [\"h\", \"gust\"]"
        );
    }

    #[test]
    fn statespace_apparent_mass_cancelling_the_mass_is_refused() {
        let (structure, fit) = plunge(1.0, &["h", GUST_COLUMN]);
        let err = build(&structure, &fit).unwrap_err();
        assert_eq!(err, AssemblyError::SingularMass);
        assert_eq!(
            err.to_string(),
            "the aeroelastic mass matrix M - q b^3 (b/U)^2 T' A2 T is singular"
        );
    }
}
