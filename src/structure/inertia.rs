//! The structure's masses, for the inertial part of the load-station loads
//! ([`crate::aero::station`] defines the cut and the signs).
//!
//! # Force summation
//!
//! A mass element dm at (x, y) whose vertical acceleration is a = Σ_j φ_j(x, y) q_j'' carries
//! the inertial force -a dm. Outboard of a cut (y_s, direction d, torsion axis x_a) the
//! inertial loads are
//!
//! ```text
//! shear   = -Σ_j q_j'' ∫ φ_j dm
//! bending = -Σ_j q_j'' ∫ φ_j d (y - y_s) dm    (- rotary inertia, below)
//! torsion = -Σ_j q_j'' ∫ φ_j (x_a - x) dm
//! ```
//!
//! (Wright & Cooper, *Introduction to Aircraft Aeroelasticity and Loads*, 2nd ed., chapter
//! "Aircraft internal loads"), so each is a fixed row of weights on q''
//! ([`StationInertia`]), which the state space subtracts from the aerodynamic load. From
//! M q'' + C q' + K q = F the result is the structure's elastic and damping internal load:
//! a mode-displacement comparison must count the modal damping's moment too
//! (`tests/suite/load_stations.rs`).
//!
//! - Lumped masses ([`MassPoint`], the modal model's `mass` column): the sums run over the
//!   points on or outboard of the cut that belong to the station's surface (each point
//!   belongs to the surface nearest to it in the planform). Their own rotary inertia is not
//!   modelled: chordwise-spread points carry the pitch inertia.
//! - The beam ([`super::beam`]): the integrals run along the axis from the station where the
//!   axis crosses the cut to the tip, with the element mid-point properties the finite
//!   elements use (so the root shear of a unit acceleration is the model's own mass), the mass
//!   at the centre of gravity e aft of the axis (a = w'' - e θ''), and the rotary inertia
//!   I_cg = I_ea - m e² of each section about its cg, whose moment -I_cg θ'' points along
//!   the axis (its components on x and y enter bending and torsion).

use super::beam::BeamModes;
use crate::geometry::SurfaceSpec;

/// A lumped mass (scenario units) and its vertical displacement per unit of each coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct MassPoint {
    pub x: f64,
    pub y: f64,
    pub mass: f64,
    /// The surface it belongs to (the nearest), if any.
    pub surface: Option<usize>,
    /// φ_j: vertical displacement per unit q_j.
    pub weights: Vec<f64>,
}

/// The masses a structural model knows.
#[derive(Debug, Clone, PartialEq)]
pub enum MassModel {
    /// None given (a modal file without a `mass` column): station loads are aerodynamic only.
    Unknown,
    /// Lumped masses.
    Points(Vec<MassPoint>),
    /// The beam's distributed mass along surface `surface`.
    Beam {
        modes: Box<BeamModes>,
        surface: usize,
    },
}

/// A station's cut in the structure's units (the scenario's length unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cut {
    pub surface: usize,
    pub y: f64,
    /// +1 when the surface's tip lies at larger y, -1 otherwise.
    pub direction: f64,
    pub axis_x: f64,
}

/// The inertial part of a station's loads: `shear = -Σ_j shear[j] q_j''` and likewise.
#[derive(Debug, Clone, PartialEq)]
pub struct StationInertia {
    pub shear: Vec<f64>,
    pub bending: Vec<f64>,
    pub torsion: Vec<f64>,
}

impl StationInertia {
    fn zeros(n: usize) -> StationInertia {
        StationInertia {
            shear: vec![0.0; n],
            bending: vec![0.0; n],
            torsion: vec![0.0; n],
        }
    }

    /// The weights of `quantity`.
    pub fn of(&self, quantity: crate::aero::StationQuantity) -> &[f64] {
        use crate::aero::StationQuantity::*;
        match quantity {
            Shear => &self.shear,
            Bending => &self.bending,
            Torsion => &self.torsion,
        }
    }
}

/// Relative tolerance of "on the cut" for lumped masses.
const ON_CUT: f64 = 1e-9;

impl MassModel {
    /// The inertial weights of a cut for `n` coordinates; `None` when no masses are known.
    pub fn station_inertia(&self, cut: &Cut, n: usize) -> Option<StationInertia> {
        match self {
            MassModel::Unknown => None,
            MassModel::Points(points) => Some(points_inertia(points, cut, n)),
            MassModel::Beam { modes, surface } => Some(if *surface == cut.surface {
                beam_inertia(modes, cut)
            } else {
                StationInertia::zeros(n)
            }),
        }
    }
}

fn points_inertia(points: &[MassPoint], cut: &Cut, n: usize) -> StationInertia {
    let mut out = StationInertia::zeros(n);
    let scale = points
        .iter()
        .fold(cut.y.abs(), |a, p| a.max(p.y.abs()))
        .max(1.0);
    for p in points {
        let arm = cut.direction * (p.y - cut.y);
        if p.surface != Some(cut.surface) || arm < -ON_CUT * scale {
            continue;
        }
        for j in 0..n {
            let f = p.mass * p.weights[j];
            out.shear[j] += f;
            out.bending[j] += f * arm;
            out.torsion[j] += f * (cut.axis_x - p.x);
        }
    }
    out
}

/// Gauss-Legendre nodes and weights on [0, 1], 3 points: exact to degree 5, above the
/// degree-4 integrands of a beam element with its constant mid-point properties.
const GAUSS_3: [(f64, f64); 3] = [
    (0.112_701_665_379_258_3, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.887_298_334_620_741_7, 5.0 / 18.0),
];

fn beam_inertia(modes: &BeamModes, cut: &Cut) -> StationInertia {
    let beam = &modes.beam;
    let n_modes = modes.frequencies.len();
    let mut out = StationInertia::zeros(n_modes);
    let (e, normal) = beam.frame();
    let length = beam.length();
    // Where the axis crosses the cut (e_y != 0 for an axis along a surface).
    let s_cut = ((cut.y - beam.root[1]) / e[1]).clamp(0.0, length);
    let n = beam.n_elements;
    let l = length / n as f64;
    // The rotary inertia's moment points along the axis, nose up: ê = sign(e_y) e.
    let nose_up = [e[0] * e[1].signum(), e[1].abs()];
    for el in 0..n {
        let (s0, s1) = ((el as f64 * l).max(s_cut), (el as f64 + 1.0) * l);
        if s1 <= s0 {
            continue;
        }
        // The element's mid-point properties, as in its matrices.
        let eta = (el as f64 + 0.5) / n as f64;
        let (m, offset) = (beam.mass.at(eta), beam.cg_offset.at(eta));
        let inertia_cg = beam.inertia_ea.at(eta) - m * offset * offset;
        for (xi, w) in GAUSS_3 {
            let s = s0 + xi * (s1 - s0);
            let ds = w * (s1 - s0);
            let x_cg = beam.root[0] + s * e[0] + offset * normal[0];
            let y_cg = beam.root[1] + s * e[1] + offset * normal[1];
            let arm = cut.direction * (y_cg - cut.y);
            for j in 0..n_modes {
                let [w_j, _, theta, _] = modes.at_station(j, s);
                let f = m * (w_j - offset * theta) * ds;
                let rotary = inertia_cg * theta * ds;
                out.shear[j] += f;
                out.bending[j] += f * arm + cut.direction * rotary * nose_up[0];
                out.torsion[j] += f * (cut.axis_x - x_cg) + rotary * nose_up[1];
            }
        }
    }
    out
}

/// The index of the surface among `candidates` nearest to (x, y) in the planform (zero
/// inside it), lengths of `surfaces` over `b`, the point in the length unit; the first of
/// equals.
pub fn nearest_surface(
    surfaces: &[SurfaceSpec],
    candidates: &[usize],
    b: f64,
    x: f64,
    y: f64,
) -> Option<usize> {
    let distance = |s: &SurfaceSpec| {
        let (y0, y1) = (s.span_y(0.0) * b, s.span_y(1.0) * b);
        let eta = ((y - y0) / (y1 - y0)).clamp(0.0, 1.0);
        let (x_le, chord) = s.section(eta);
        let (x_le, x_te) = (x_le * b, (x_le + chord) * b);
        let dx = (x_le - x).max(x - x_te).max(0.0);
        let dy = (y0.min(y1) - y).max(y - y0.max(y1)).max(0.0);
        dx.hypot(dy)
    };
    candidates
        .iter()
        .copied()
        .min_by(|&a, &b| distance(&surfaces[a]).total_cmp(&distance(&surfaces[b])))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(x: f64, y: f64, mass: f64, weights: Vec<f64>) -> MassPoint {
        MassPoint {
            x,
            y,
            mass,
            surface: Some(0),
            weights,
        }
    }

    /// Sums by hand: two points outboard, one on the cut (counted), one inboard, one on
    /// another surface.
    #[test]
    fn lumped_masses_sum_outboard() {
        let mut other = point(0.0, 5.0, 100.0, vec![1.0]);
        other.surface = Some(1);
        let masses = MassModel::Points(vec![
            point(0.0, 1.0, 7.0, vec![1.0]),
            point(1.0, 2.0, 2.0, vec![1.0]),
            point(2.0, 4.0, 3.0, vec![-0.5]),
            point(0.5, 2.0 + 1e-12, 1.0, vec![2.0]),
            other,
        ]);
        let cut = Cut {
            surface: 0,
            y: 2.0,
            direction: 1.0,
            axis_x: 0.5,
        };
        let s = masses.station_inertia(&cut, 1).unwrap();
        assert_eq!(s.shear[0], 2.0 - 1.5 + 2.0);
        assert!((s.bending[0] - (-1.5 * 2.0 + 2.0 * 1e-12)).abs() < 1e-15);
        assert_eq!(s.torsion[0], 2.0 * -0.5 + -1.5 * -1.5);
        assert_eq!(MassModel::Unknown.station_inertia(&cut, 1), None);
    }

    #[test]
    fn nearest_surface_of_a_point() {
        let spec = |y0: f64, y1: f64, x: f64| SurfaceSpec {
            name: String::new(),
            root_le: [x, y0],
            root_chord: 1.0,
            tip_le: [x, y1],
            tip_chord: 1.0,
            chord_divisions: vec![0.0, 1.0],
            span_divisions: vec![0.0, 1.0],
            mirror: false,
        };
        // A wing from y = 0 to 5 at x in [0, 1], a tail from y = 0 to 2 at x in [6, 7].
        let surfaces = [spec(0.0, 5.0, 0.0), spec(0.0, 2.0, 6.0)];
        let near = |x, y| nearest_surface(&surfaces, &[0, 1], 2.0, x, y);
        assert_eq!(near(0.5, 1.0), Some(0));
        assert_eq!(near(13.0, 1.0), Some(1));
        assert_eq!(near(5.0, 1.0), Some(0));
        assert_eq!(near(9.0, 1.0), Some(1));
        assert_eq!(nearest_surface(&surfaces, &[1], 2.0, 0.5, 1.0), Some(1));
    }
}
