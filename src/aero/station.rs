//! Load stations: streamwise cuts of a lifting surface at which the internal loads (shear,
//! bending, torsion) are summed over everything outboard, by force summation.
//!
//! # Definition and signs (stated once here)
//!
//! A station cuts surface `surface` along the streamwise line y = y_s at span fraction `eta`
//! (0 = root side). "Outboard" is the side of the tip: the surface's primary elements whose
//! span fractions lie above `eta` (the cut lies on an element boundary, so no element is
//! split; images carry no load, as in [`super::gaf`]). With each element's lift acting at its
//! doublet point (ξ_e, η_e) (paper, text after Eq. 10) and `d` = +1 for a surface whose tip
//! lies at larger y, -1 otherwise:
//!
//! ```text
//! shear   = Σ_out F_e                      (N, up positive)
//! bending = Σ_out F_e d (η_e - y_s)        (N m, positive for upward load outboard)
//! torsion = Σ_out F_e (x_axis - ξ_e)       (N m, nose up positive, about the line x = x_axis)
//! ```
//!
//! The aerodynamic part of each is a row of Q (`station.<name>.<quantity>`, after
//! `root_shear`): F_e = q Δp̂_e Δ_e b², so shear is q b² Q and the moments q b³ Q, like `lift`
//! and `root_bending_moment`. The inertial part (the structure's masses outboard, times
//! their accelerations) is added in the state space ([`crate::structure::inertia`]).

/// What a station measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StationQuantity {
    Shear,
    Bending,
    Torsion,
}

impl StationQuantity {
    pub const ALL: [StationQuantity; 3] = [
        StationQuantity::Shear,
        StationQuantity::Bending,
        StationQuantity::Torsion,
    ];

    pub fn name(self) -> &'static str {
        match self {
            StationQuantity::Shear => "shear",
            StationQuantity::Bending => "bending",
            StationQuantity::Torsion => "torsion",
        }
    }
}

/// A load station (lengths over the reference semichord b).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadStation {
    pub name: String,
    /// Index of the surface cut.
    pub surface: usize,
    /// Span fraction of the cut, on an element boundary of the surface, in [0, 1).
    pub eta: f64,
    /// y of the cut.
    pub y: f64,
    /// +1 when the surface's tip lies at larger y than its root, -1 otherwise.
    pub direction: f64,
    /// x of the torsion axis.
    pub axis_x: f64,
}

/// Name of a station's output (and GAF row): `station.<name>.<quantity>`.
pub fn station_output_name(station: &str, quantity: StationQuantity) -> String {
    format!("station.{station}.{}", quantity.name())
}

impl LoadStation {
    /// Whether element `e` of the mesh is outboard of the cut (primary elements of the
    /// station's surface only).
    pub fn is_outboard(&self, element: &crate::geometry::Element) -> bool {
        element.surface == self.surface
            && element.image_of.is_none()
            && 0.5 * (element.span_fraction[0] + element.span_fraction[1]) > self.eta
    }

    /// The weight of every element's Δp/q in the row of `quantity` (module documentation).
    pub fn weights(&self, mesh: &crate::geometry::Mesh, quantity: StationQuantity) -> Vec<f64> {
        mesh.elements
            .iter()
            .map(|e| {
                if !self.is_outboard(e) {
                    return 0.0;
                }
                let [xi, eta] = e.doublet_point;
                e.area
                    * match quantity {
                        StationQuantity::Shear => 1.0,
                        StationQuantity::Bending => self.direction * (eta - self.y),
                        StationQuantity::Torsion => self.axis_x - xi,
                    }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Mesh, SurfaceSpec, uniform_divisions};

    fn wing(mirror: bool, tip_y: f64) -> Mesh {
        Mesh::new(vec![SurfaceSpec {
            name: "wing".into(),
            root_le: [0.0, 0.0],
            root_chord: 2.0,
            tip_le: [1.0, tip_y],
            tip_chord: 1.0,
            chord_divisions: uniform_divisions(3),
            span_divisions: uniform_divisions(4),
            mirror,
        }])
    }

    /// At the root, shear and bending are the root loads of the GAF rows' definition (lift
    /// of the y > 0 side and its moment about y = 0), and the torsion the pitching moment.
    #[test]
    fn root_station_weights_are_the_root_loads() {
        let mesh = wing(true, 4.0);
        let root = LoadStation {
            name: "root".into(),
            surface: 0,
            eta: 0.0,
            y: 0.0,
            direction: 1.0,
            axis_x: 0.7,
        };
        for (e, element) in mesh.elements.iter().enumerate() {
            let modelled = element.image_of.is_none();
            let a = if modelled { element.area } else { 0.0 };
            let [xi, eta] = element.doublet_point;
            let w: Vec<f64> = StationQuantity::ALL
                .iter()
                .map(|&q| root.weights(&mesh, q)[e])
                .collect();
            assert_eq!(w, vec![a, a * eta, a * (0.7 - xi)]);
        }
    }

    /// A surface running to -y: the outboard elements are those beyond the cut towards the
    /// tip, and their bending is positive for upward load.
    #[test]
    fn left_surface_bends_positive_for_upward_load() {
        let mesh = wing(false, -4.0);
        let station = LoadStation {
            name: "mid".into(),
            surface: 0,
            eta: 0.5,
            y: -2.0,
            direction: -1.0,
            axis_x: 0.0,
        };
        let shear = station.weights(&mesh, StationQuantity::Shear);
        let bending = station.weights(&mesh, StationQuantity::Bending);
        let outboard: Vec<usize> = (0..mesh.elements.len())
            .filter(|&e| shear[e] > 0.0)
            .collect();
        // Two of the four strips, three elements each.
        assert_eq!(outboard.len(), 6);
        for e in outboard {
            assert!(mesh.elements[e].doublet_point[1] < -2.0);
            assert!(bending[e] > 0.0);
        }
    }
}
