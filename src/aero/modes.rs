//! Motions and inputs that drive the lifting surface, and the upwash they demand (Eq. 16).
//!
//! Conventions: time dependence e^{iωt}; h is the vertical displacement amplitude, positive up,
//! divided by b; x is divided by b; the non-dimensional upwash is w = ∂h/∂x + i k h (Eq. 16),
//! the normal velocity (over U) that the induced flow must produce at the upwash points.

use num_complex::Complex64;

use crate::geometry::{ControlSurface, Mesh};

/// What a column of the aerodynamic solution is driven by.
#[derive(Debug, Clone, PartialEq)]
pub enum ModeKind {
    /// Plunge h = 1.
    Heave,
    /// Rotation nose up about x = axis_x: h = -(x - axis_x).
    Pitch { axis_x: f64 },
    /// Rotation of the control surface with this index about its hinge, trailing edge down.
    Control { control_surface: usize },
    /// Sinusoidal vertical gust frozen in the flow, per unit gust angle w_g/U, reaching
    /// x = x_gust at phase 0. An upward gust gives lift, so the induced flow must cancel it:
    /// w = -exp(-i k (x - x_gust)).
    Gust { x_gust: f64 },
    /// A shape given per primary element: h and ∂h/∂x at the upwash point, h at the doublet
    /// point (images take the primary's values, with the reduction's sign).
    Tabulated {
        h_upwash: Vec<f64>,
        slope_upwash: Vec<f64>,
        h_doublet: Vec<f64>,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    pub name: String,
    pub kind: ModeKind,
}

impl Mode {
    /// Displacement h and slope ∂h/∂x of a displacement mode at point (x, y) of element `e`
    /// (for the image of element e, pass e's primary and the image's own point).
    /// `None` for a gust, which moves the air, not the wing.
    fn shape(
        &self,
        mesh: &Mesh,
        controls: &[ControlSurface],
        e: usize,
        point: [f64; 2],
        at_upwash: bool,
    ) -> Option<(f64, f64)> {
        let primary = mesh.elements[e].image_of.unwrap_or(e);
        match &self.kind {
            ModeKind::Heave => Some((1.0, 0.0)),
            ModeKind::Pitch { axis_x } => Some((-(point[0] - axis_x), -1.0)),
            ModeKind::Control { control_surface } => {
                let cs = &controls[*control_surface];
                if cs.elements.contains(&e) {
                    // The image deflects like its primary: evaluate at the mirrored point.
                    let y = if primary == e { point[1] } else { -point[1] };
                    Some(cs.displacement(mesh, point[0], y))
                } else {
                    Some((0.0, 0.0))
                }
            }
            ModeKind::Gust { .. } => None,
            ModeKind::Tabulated {
                h_upwash,
                slope_upwash,
                h_doublet,
            } => Some(if at_upwash {
                (h_upwash[primary], slope_upwash[primary])
            } else {
                (h_doublet[primary], 0.0)
            }),
        }
    }

    /// Displacement h (over b) at a point of element `e`, for drawing the deformed wing: the
    /// exact shape for heave, pitch and control modes; for a tabulated shape the element's
    /// linear field through its upwash point, h_u + ∂h/∂x (x - x_u). `None` for a gust.
    pub fn displacement_at(
        &self,
        mesh: &Mesh,
        controls: &[ControlSurface],
        e: usize,
        point: [f64; 2],
    ) -> Option<f64> {
        let (h, slope) = self.shape(mesh, controls, e, point, true)?;
        Some(match self.kind {
            ModeKind::Tabulated { .. } => h + slope * (point[0] - mesh.elements[e].upwash_point[0]),
            _ => h,
        })
    }

    /// Upwash w_i at every element's upwash point, images included (Eq. 16).
    pub fn upwash(&self, mesh: &Mesh, controls: &[ControlSurface], k: f64) -> Vec<Complex64> {
        (0..mesh.elements.len())
            .map(|e| {
                let point = mesh.elements[e].upwash_point;
                if let ModeKind::Gust { x_gust } = self.kind {
                    return -Complex64::from_polar(1.0, -k * (point[0] - x_gust));
                }
                let (h, slope) = self
                    .shape(mesh, controls, e, point, true)
                    .unwrap_or((0.0, 0.0));
                Complex64::new(slope, k * h)
            })
            .collect()
    }

    /// Displacement h at every doublet point (where the concentrated lift acts), images
    /// included; `None` for a gust. Used for generalized forces and hinge moments.
    pub fn displacement_at_doublets(
        &self,
        mesh: &Mesh,
        controls: &[ControlSurface],
    ) -> Option<Vec<f64>> {
        (0..mesh.elements.len())
            .map(|e| {
                let point = mesh.elements[e].doublet_point;
                self.shape(mesh, controls, e, point, false).map(|(h, _)| h)
            })
            .collect()
    }
}
