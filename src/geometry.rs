//! Planform meshing: trapezoidal lifting surfaces cut into element surfaces (paper Figs. 1-2).
//!
//! Conventions (Nastran CAERO1 / AESURF style):
//! - x points aft, y to starboard, z up. A surface is a plane trapezoid: chords along +x,
//!   strips along the line s from the root to the tip leading edge, which may point anywhere
//!   in the y-z plane (a flat wing along +y, dihedral Γ: s ∝ (·, cos Γ, sin Γ), a fin drawn
//!   upward: s ∝ (·, 0, 1)).
//! - The unit normal is n = e_x × s / |e_x × s| (CAERO1's right-hand rule on points 1-2-4):
//!   +z for a flat wing drawn to +y, -y for a fin drawn upward. Δp > 0 pushes along +n.
//! - Every length stored here is non-dimensional, divided by the reference semichord b
//!   (the paper's choice, so that k = ω b / U).
//! - Each element is a trapezoid whose side edges are streamwise; its doublet point is the
//!   1/4-chord point at mid-span, its upwash point the 3/4-chord point at mid-span (paper, text
//!   after Eq. 10: the 1/4-3/4 chord rule).
//! - `mirror = true` adds the image of a surface about y = 0 (points (x, -y, z), normal
//!   reflected to (n_x, -n_y, n_z), so a symmetric motion loads both halves alike). Images are
//!   stored after all the primary elements, in the same order. A surface lying in the plane
//!   y = 0 (a fin on the centre line) is its own image and is never mirrored.
//! - Element widths, half widths σ and areas are measured in the surface's own plane.

use crate::vector3::{add, cross, dot, norm, sub};

/// A trapezoidal surface, as given by the user (lengths already divided by b).
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceSpec {
    pub name: String,
    /// Leading edge at the root, [x, y, z].
    pub root_le: [f64; 3],
    pub root_chord: f64,
    /// Leading edge at the tip, [x, y, z].
    pub tip_le: [f64; 3],
    pub tip_chord: f64,
    /// Chordwise division points as chord fractions, 0 first and 1 last, increasing.
    pub chord_divisions: Vec<f64>,
    /// Spanwise division points as fractions of the root-to-tip span, 0 first and 1 last.
    pub span_divisions: Vec<f64>,
    pub mirror: bool,
}

impl SurfaceSpec {
    /// Leading-edge x and local chord at span fraction `eta` (straight edges).
    pub fn section(&self, eta: f64) -> (f64, f64) {
        let x_le = self.root_le[0] + eta * (self.tip_le[0] - self.root_le[0]);
        let chord = self.root_chord + eta * (self.tip_chord - self.root_chord);
        (x_le, chord)
    }

    /// y at span fraction `eta`.
    pub fn span_y(&self, eta: f64) -> f64 {
        self.root_le[1] + eta * (self.tip_le[1] - self.root_le[1])
    }

    /// z at span fraction `eta`.
    pub fn span_z(&self, eta: f64) -> f64 {
        self.root_le[2] + eta * (self.tip_le[2] - self.root_le[2])
    }

    /// Length of the span in the y-z plane, |(tip - root)_yz|.
    pub fn span_length(&self) -> f64 {
        distance_yz(
            [self.root_le[1], self.root_le[2]],
            [self.tip_le[1], self.tip_le[2]],
        )
    }

    /// Unit vector along the span in the y-z plane, root to tip: [0, s_y, s_z].
    pub fn span_direction(&self) -> [f64; 3] {
        let length = self.span_length();
        [
            0.0,
            (self.tip_le[1] - self.root_le[1]) / length,
            (self.tip_le[2] - self.root_le[2]) / length,
        ]
    }

    /// Unit normal n = e_x × s = [0, -s_z, s_y] (module docs).
    pub fn normal(&self) -> [f64; 3] {
        let s = self.span_direction();
        [0.0, -s[2], s[1]]
    }

    /// Dihedral angle of the span line, atan2(s_z, s_y) in radians (0 for a flat wing drawn
    /// to +y, π/2 for a fin drawn upward).
    pub fn dihedral(&self) -> f64 {
        (self.tip_le[2] - self.root_le[2]).atan2(self.tip_le[1] - self.root_le[1])
    }

    /// True for a surface in the plane y = 0 (a fin on the centre line): never mirrored.
    pub fn on_centre_plane(&self) -> bool {
        self.root_le[1] == 0.0 && self.tip_le[1] == 0.0
    }

    /// True when the mesh adds an image of this surface.
    pub fn has_image(&self) -> bool {
        self.mirror && !self.on_centre_plane()
    }

    /// Area of one side in the surface's own plane (the image, if any, doubles it).
    pub fn area(&self) -> f64 {
        0.5 * (self.root_chord + self.tip_chord) * self.span_length()
    }
}

/// |a - b| of two (y, z) points; exactly |Δy| when Δz = 0, so that flat surfaces keep the
/// planar code's numbers bit for bit.
fn distance_yz(a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dy, dz) = (b[0] - a[0], b[1] - a[1]);
    if dz == 0.0 {
        dy.abs()
    } else {
        (dy * dy + dz * dz).sqrt()
    }
}

/// One element surface (paper Fig. 2).
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// Index of the surface it belongs to.
    pub surface: usize,
    /// Index of its streamwise strip in `Mesh::strips`.
    pub strip: usize,
    /// Chordwise position in the strip, 0 at the leading edge.
    pub chord_index: usize,
    /// Corners [inboard LE, outboard LE, outboard TE, inboard TE] as [x, y, z]; "inboard" is
    /// the root side of the surface.
    pub corners: [[f64; 3]; 4],
    /// Doublet point (ξ, η, ζ): 1/4 chord at mid-span.
    pub doublet_point: [f64; 3],
    /// Upwash point (x, y, z): 3/4 chord at mid-span.
    pub upwash_point: [f64; 3],
    /// Unit normal n of its surface (images: reflected), [0, n_y, n_z].
    pub normal: [f64; 3],
    /// Area Δ_i (in its own plane).
    pub area: f64,
    /// One-half width σ_i of the element (in its own plane).
    pub half_width: f64,
    /// Chord fractions of the element's leading and trailing edges within its surface.
    pub chord_fraction: [f64; 2],
    /// Span fractions of its side edges within its surface (root side first).
    pub span_fraction: [f64; 2],
    /// For an image element: the primary element it mirrors.
    pub image_of: Option<usize>,
    /// For a primary element of a mirrored surface: its image.
    pub image: Option<usize>,
}

/// A streamwise strip of elements at one span station.
#[derive(Debug, Clone, PartialEq)]
pub struct Strip {
    pub surface: usize,
    /// Mid-span y of the strip.
    pub y: f64,
    /// Mid-span z of the strip.
    pub z: f64,
    pub half_width: f64,
    /// Leading-edge x and chord at mid-span.
    pub x_le: f64,
    pub chord: f64,
    /// Elements of the strip, leading edge first.
    pub elements: std::ops::Range<usize>,
    pub image_of: Option<usize>,
}

/// The element mesh of a whole model.
#[derive(Debug, Clone)]
pub struct Mesh {
    pub surfaces: Vec<SurfaceSpec>,
    pub elements: Vec<Element>,
    pub strips: Vec<Strip>,
    /// Number of primary (non-image) elements; they come first in `elements`.
    pub n_primary: usize,
}

impl Mesh {
    /// Cuts every surface into elements and appends the images of mirrored surfaces.
    pub fn new(surfaces: Vec<SurfaceSpec>) -> Mesh {
        // Sized once (images included): a campaign builds a mesh per case.
        let (mut n_elements, mut n_strips) = (0, 0);
        for s in &surfaces {
            let copies = if s.has_image() { 2 } else { 1 };
            let strips = s.span_divisions.len().saturating_sub(1);
            n_strips += copies * strips;
            n_elements += copies * strips * s.chord_divisions.len().saturating_sub(1);
        }
        let mut elements = Vec::with_capacity(n_elements);
        let mut strips = Vec::with_capacity(n_strips);
        for (s, surface) in surfaces.iter().enumerate() {
            let normal = surface.normal();
            for span in surface.span_divisions.windows(2) {
                let (eta_a, eta_b) = (span[0], span[1]);
                let eta_mid = 0.5 * (eta_a + eta_b);
                let (ya, yb) = (surface.span_y(eta_a), surface.span_y(eta_b));
                let (za, zb) = (surface.span_z(eta_a), surface.span_z(eta_b));
                let (x_le_a, c_a) = surface.section(eta_a);
                let (x_le_b, c_b) = surface.section(eta_b);
                let (x_le_mid, c_mid) = surface.section(eta_mid);
                let y_mid = 0.5 * (ya + yb);
                let z_mid = 0.5 * (za + zb);
                let width = distance_yz([ya, za], [yb, zb]);
                let half_width = 0.5 * width;
                let first = elements.len();
                for (j, cut) in surface.chord_divisions.windows(2).enumerate() {
                    let (f_le, f_te) = (cut[0], cut[1]);
                    let at = |f: f64| x_le_mid + f * c_mid;
                    elements.push(Element {
                        surface: s,
                        strip: strips.len(),
                        chord_index: j,
                        corners: [
                            [x_le_a + f_le * c_a, ya, za],
                            [x_le_b + f_le * c_b, yb, zb],
                            [x_le_b + f_te * c_b, yb, zb],
                            [x_le_a + f_te * c_a, ya, za],
                        ],
                        doublet_point: [at(f_le + 0.25 * (f_te - f_le)), y_mid, z_mid],
                        upwash_point: [at(f_le + 0.75 * (f_te - f_le)), y_mid, z_mid],
                        normal,
                        // Trapezoid with streamwise sides: mean of the two side lengths times width.
                        area: (f_te - f_le) * 0.5 * (c_a + c_b) * width,
                        half_width,
                        chord_fraction: [f_le, f_te],
                        span_fraction: [eta_a, eta_b],
                        image_of: None,
                        image: None,
                    });
                }
                strips.push(Strip {
                    surface: s,
                    y: y_mid,
                    z: z_mid,
                    half_width,
                    x_le: x_le_mid,
                    chord: c_mid,
                    elements: first..elements.len(),
                    image_of: None,
                });
            }
        }
        let n_primary = elements.len();
        let n_primary_strips = strips.len();
        for strip_index in 0..n_primary_strips {
            let strip = strips[strip_index].clone();
            if !surfaces[strip.surface].has_image() {
                continue;
            }
            let first = elements.len();
            let image_strip = strips.len();
            for e in strip.elements.clone() {
                let mut image = elements[e].clone();
                let flip = |p: [f64; 3]| [p[0], -p[1], p[2]];
                image.corners = image.corners.map(flip);
                image.doublet_point = flip(image.doublet_point);
                image.upwash_point = flip(image.upwash_point);
                image.normal = flip(image.normal);
                image.strip = image_strip;
                image.image_of = Some(e);
                elements[e].image = Some(elements.len());
                elements.push(image);
            }
            strips.push(Strip {
                y: -strip.y,
                elements: first..elements.len(),
                image_of: Some(strip_index),
                ..strip
            });
        }
        Mesh {
            surfaces,
            elements,
            strips,
            n_primary,
        }
    }

    /// True when every surface is mirrored or lies on the centre plane y = 0, and at least one
    /// has an image, so that a symmetric or antisymmetric solution can be found on the primary
    /// half alone (paper Eqs. 28-29).
    pub fn is_half_model(&self) -> bool {
        self.surfaces.iter().any(|s| s.has_image())
            && self
                .surfaces
                .iter()
                .all(|s| s.mirror || s.on_centre_plane())
    }

    /// True when every element lies in the plane z = 0 with the normal +z or -z: the planar
    /// model of the paper, whose kernel needs no dihedral terms.
    pub fn is_planar(&self) -> bool {
        self.elements
            .iter()
            .all(|e| e.normal[1] == 0.0 && e.doublet_point[2] == 0.0 && e.upwash_point[2] == 0.0)
    }

    /// The largest ratio of an element's width 2σ to its streamwise length (at mid-span).
    ///
    /// A point doublet stands for its element only while the element is not much wider than
    /// long: Eq. (26)'s discrete sum over the neighbouring strips, which gives the π²/6
    /// factor of Eq. (27), assumes it. Wide, short elements underpredict the lift: measured on
    /// a rectangular AR 20 wing (4 chordwise elements), the lift slope is 0.5 % below the
    /// DLM's converged value with square elements, 9 % below with elements twice as wide as
    /// long, and 29 % below at four times.
    pub fn widest_element_ratio(&self) -> f64 {
        self.elements
            .iter()
            .map(|e| {
                let strip = &self.strips[e.strip];
                let length = (e.chord_fraction[1] - e.chord_fraction[0]) * strip.chord;
                if length > 0.0 {
                    2.0 * e.half_width / length
                } else {
                    0.0
                }
            })
            .fold(0.0, f64::max)
    }

    /// The longest streamwise element length (at mid-span), over b.
    pub fn longest_element(&self) -> f64 {
        self.elements
            .iter()
            .map(|e| (e.chord_fraction[1] - e.chord_fraction[0]) * self.strips[e.strip].chord)
            .fold(0.0, f64::max)
    }

    /// Total planform area S of all elements, images included.
    pub fn total_area(&self) -> f64 {
        self.elements.iter().map(|e| e.area).sum()
    }

    /// Two lifting sheets (a surface, or a mirrored surface's image) that cover the same
    /// planform: a pair of elements of different sheets whose areas overlap by more than
    /// 1e-6 of the smaller (lower index first). Sheets that only share an edge (a wing and its
    /// image at y = 0, a surface split along a line) do not overlap.
    pub fn overlap(&self) -> Option<(usize, usize)> {
        let sheet = |e: &Element| (e.surface, e.image_of.is_some());
        let mut sheets: Vec<(usize, bool)> = self.elements.iter().map(sheet).collect();
        sheets.sort();
        sheets.dedup();
        let members = |s: (usize, bool)| -> Vec<(usize, &Element)> {
            self.elements
                .iter()
                .enumerate()
                .filter(|(_, e)| sheet(e) == s)
                .collect()
        };
        for (i, &a) in sheets.iter().enumerate() {
            for &b in &sheets[i + 1..] {
                let (ma, mb) = (members(a), members(b));
                // Sheets in different planes cross at most along a line: no common area.
                let (first_a, first_b) = (ma[0].1, mb[0].1);
                if !coplanar(first_a, first_b) {
                    continue;
                }
                let plane = |e: &Element| in_plane_corners(e, first_a.normal);
                if apart(&bounding_box(&ma, plane), &bounding_box(&mb, plane)) {
                    continue;
                }
                for &(ia, ea) in &ma {
                    let box_a = bounding_box(&[(ia, ea)], plane);
                    for &(ib, eb) in &mb {
                        if apart(&box_a, &bounding_box(&[(ib, eb)], plane)) {
                            continue;
                        }
                        let common = intersection_area(&plane(ea), &plane(eb));
                        if common > 1e-6 * ea.area.min(eb.area) {
                            return Some((ia.min(ib), ia.max(ib)));
                        }
                    }
                }
            }
        }
        None
    }

    /// The lifting sheets: every surface, and the image of each mirrored one.
    pub fn sheets(&self) -> Vec<Sheet> {
        let mut out = Vec::new();
        for (s, spec) in self.surfaces.iter().enumerate() {
            out.push(Sheet {
                surface: s,
                image: false,
            });
            if spec.has_image() {
                out.push(Sheet {
                    surface: s,
                    image: true,
                });
            }
        }
        out
    }

    /// A sheet's outline [root LE, tip LE, tip TE, root TE] and unit normal (an image's
    /// reflected about y = 0, as its elements').
    pub fn outline(&self, sheet: Sheet) -> ([[f64; 3]; 4], [f64; 3]) {
        let spec = &self.surfaces[sheet.surface];
        let (r, t) = (spec.root_le, spec.tip_le);
        let corners = [
            r,
            t,
            [t[0] + spec.tip_chord, t[1], t[2]],
            [r[0] + spec.root_chord, r[1], r[2]],
        ];
        let n = spec.normal();
        if sheet.image {
            (corners.map(|c| [c[0], -c[1], c[2]]), [n[0], -n[1], n[2]])
        } else {
            (corners, n)
        }
    }

    /// Two sheets in different planes that pass through each other: one has points on both
    /// sides of the other's plane, and the line where it meets that plane runs through the
    /// other's interior (its edges moved in by [`CROSSING_TOLERANCE`] times the model's size,
    /// at least 1) over more than that tolerance, so the line lies inside both. Sheets that
    /// meet along an edge of either do not cross: a fin on a wing's root chord, a winglet on
    /// its tip, a stabilizer on a fin's tip, a pylon ending under a wing, a cruciform tail
    /// (the fin through the stabilizer halves' common root chord). Returns the pair (lower
    /// surface first) and the ends of the crossing line. Coplanar sheets are
    /// [`Mesh::overlap`]'s.
    pub fn crossing(&self) -> Option<(Sheet, Sheet, [[f64; 3]; 2])> {
        let sheets = self.sheets();
        let outlines: Vec<_> = sheets.iter().map(|&s| self.outline(s)).collect();
        let size = outlines
            .iter()
            .flat_map(|(c, _)| c.iter().flatten())
            .fold(1.0_f64, |a, v| a.max(v.abs()));
        let tol = CROSSING_TOLERANCE * size;
        for i in 0..sheets.len() {
            for j in i + 1..sheets.len() {
                let (a, b) = (&outlines[i], &outlines[j]);
                if norm(cross(a.1, b.1)) < 1e-9 {
                    continue; // parallel planes: apart, or coplanar (overlap's)
                }
                let through = passes_through(b, a, tol).or_else(|| passes_through(a, b, tol));
                if let Some(line) = through {
                    return Some((sheets[i], sheets[j], line));
                }
            }
        }
        None
    }
}

/// A lifting sheet of a mesh: surface `surface`, or its mirror image.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sheet {
    pub surface: usize,
    pub image: bool,
}

/// The crossing test's length tolerance, relative to the model's size ([`Mesh::crossing`]):
/// the smallest length the input accepts ([`crate::input`]'s MIN_LENGTH, 1e-6 semichords).
pub const CROSSING_TOLERANCE: f64 = 1e-6;

/// Whether sheet `q` passes through the interior of sheet `p` (outline and normal each):
/// `q` has corners beyond `tol` on both sides of `p`'s plane, and the segment where it meets
/// that plane runs inside `p` (its edges moved in by `tol`) for more than `tol`. Returns
/// that segment's part inside `p`.
fn passes_through(
    q: &([[f64; 3]; 4], [f64; 3]),
    p: &([[f64; 3]; 4], [f64; 3]),
    tol: f64,
) -> Option<[[f64; 3]; 2]> {
    let (corners, n) = (&p.0, p.1);
    let d: Vec<f64> = q.0.iter().map(|c| dot(sub(*c, corners[0]), n)).collect();
    let (lo, hi) = d
        .iter()
        .fold((0.0_f64, 0.0_f64), |(l, h), v| (l.min(*v), h.max(*v)));
    if !(hi > tol && lo < -tol) {
        return None;
    }
    // The points of q's outline on p's plane (q is convex: they lie on one segment).
    let mut points = Vec::new();
    for i in 0..4 {
        let j = (i + 1) % 4;
        if (d[i] > 0.0) != (d[j] > 0.0) && d[i] != d[j] {
            let t = d[i] / (d[i] - d[j]);
            points.push(add(q.0[i], sub(q.0[j], q.0[i]).map(|v| v * t)));
        }
    }
    let (mut a, mut b) = (points[0], points[0]);
    for &x in &points {
        for &y in &points {
            if norm(sub(x, y)) > norm(sub(a, b)) {
                (a, b) = (x, y);
            }
        }
    }
    // In p's plane: [x, t·r] with t = (0, n_z, -n_y), as `in_plane_corners`.
    let flat = |c: [f64; 3]| [c[0], c[1] * n[2] - c[2] * n[1]];
    let polygon = corners.map(flat);
    let area: f64 = (0..4)
        .map(|i| {
            let (u, v) = (polygon[i], polygon[(i + 1) % 4]);
            u[0] * v[1] - v[0] * u[1]
        })
        .sum();
    let (fa, fb) = (flat(a), flat(b));
    let dir = [fb[0] - fa[0], fb[1] - fa[1]];
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for e in 0..4 {
        let (u, v) = (polygon[e], polygon[(e + 1) % 4]);
        let edge = [v[0] - u[0], v[1] - u[1]];
        let length = edge[0].hypot(edge[1]);
        if length <= tol {
            continue; // a pointed tip's collapsed edge
        }
        // Inward unit normal of the edge.
        let m = [
            -edge[1] * area.signum() / length,
            edge[0] * area.signum() / length,
        ];
        let f0 = m[0] * (fa[0] - u[0]) + m[1] * (fa[1] - u[1]) - tol;
        let fd = m[0] * dir[0] + m[1] * dir[1];
        if fd == 0.0 {
            if f0 < 0.0 {
                return None;
            }
        } else if fd > 0.0 {
            t0 = t0.max(-f0 / fd);
        } else {
            t1 = t1.min(-f0 / fd);
        }
    }
    let inside = (t1 - t0) * norm(sub(b, a));
    (inside > tol).then(|| {
        let at = |t: f64| add(a, sub(b, a).map(|v| v * t));
        [at(t0), at(t1)]
    })
}

/// Two elements in one plane: parallel normals (either sense) and b's corner on a's plane.
fn coplanar(a: &Element, b: &Element) -> bool {
    let (na, nb) = (a.normal, b.normal);
    let cross = na[1] * nb[2] - na[2] * nb[1];
    let offset: f64 = (0..3)
        .map(|d| (b.corners[0][d] - a.corners[0][d]) * na[d])
        .sum();
    let scale = a.half_width.max(b.half_width).max(1.0);
    cross.abs() < 1e-9 && offset.abs() < 1e-9 * scale
}

/// Corners as [x, t·p] in the plane of normal n, t = [0, n_z, -n_y] (t·p = y on a flat wing).
fn in_plane_corners(e: &Element, n: [f64; 3]) -> [[f64; 2]; 4] {
    e.corners.map(|c| [c[0], c[1] * n[2] - c[2] * n[1]])
}

/// [[x_min, t_min], [x_max, t_max]] of elements' in-plane corners.
fn bounding_box(
    elements: &[(usize, &Element)],
    plane: impl Fn(&Element) -> [[f64; 2]; 4],
) -> [[f64; 2]; 2] {
    let mut b = [[f64::INFINITY; 2], [f64::NEG_INFINITY; 2]];
    for (_, e) in elements {
        for c in plane(e) {
            for d in 0..2 {
                b[0][d] = b[0][d].min(c[d]);
                b[1][d] = b[1][d].max(c[d]);
            }
        }
    }
    b
}

/// Boxes that share no area (touching counts as apart).
fn apart(a: &[[f64; 2]; 2], b: &[[f64; 2]; 2]) -> bool {
    (0..2).any(|d| a[1][d] <= b[0][d] || b[1][d] <= a[0][d])
}

/// Area of the intersection of two convex quadrilaterals (either orientation; a collapsed
/// side, as in a triangle, is allowed), by clipping `p` with each edge of `q`
/// (Sutherland & Hodgman, "Reentrant polygon clipping", CACM 17(1), 1974).
fn intersection_area(p: &[[f64; 2]; 4], q: &[[f64; 2]; 4]) -> f64 {
    let signed = |poly: &[[f64; 2]]| -> f64 {
        (0..poly.len())
            .map(|i| {
                let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum::<f64>()
            / 2.0
    };
    let orientation = signed(q).signum();
    let mut polygon: Vec<[f64; 2]> = p.to_vec();
    for i in 0..4 {
        let (a, b) = (q[i], q[(i + 1) % 4]);
        if a == b || polygon.is_empty() {
            continue;
        }
        // > 0 on the inner side of the edge a -> b.
        let side = |c: [f64; 2]| {
            orientation * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
        };
        let mut clipped = Vec::with_capacity(polygon.len() + 1);
        for j in 0..polygon.len() {
            let (c, d) = (polygon[j], polygon[(j + 1) % polygon.len()]);
            let (sc, sd) = (side(c), side(d));
            if sc >= 0.0 {
                clipped.push(c);
            }
            if (sc >= 0.0) != (sd >= 0.0) {
                let t = sc / (sc - sd);
                clipped.push([c[0] + t * (d[0] - c[0]), c[1] + t * (d[1] - c[1])]);
            }
        }
        polygon = clipped;
    }
    if polygon.len() < 3 {
        return 0.0;
    }
    signed(&polygon).abs()
}

/// A trailing-edge control surface (Nastran AESURF): the elements of a surface aft of a hinge
/// line at a constant chord fraction, over a range of span fractions. Both limits lie on element
/// boundaries (checked where the scenario is read). On a mirrored surface the image deflects with
/// the same sign as the primary (a symmetric flap).
#[derive(Debug, Clone, PartialEq)]
pub struct ControlSurface {
    pub name: String,
    pub surface: usize,
    /// Span fractions [inboard, outboard] of the surface.
    pub span: [f64; 2],
    pub hinge_chord_fraction: f64,
    /// All elements it moves, images included.
    pub elements: Vec<usize>,
}

impl ControlSurface {
    pub fn new(mesh: &Mesh, name: &str, surface: usize, span: [f64; 2], hinge: f64) -> Self {
        // Element boundaries coincide exactly with the division fractions, so a small
        // tolerance only absorbs rounding in the user's decimal fractions.
        let inside = |e: &Element| {
            e.surface == surface
                && e.span_fraction[0] >= span[0] - FRACTION_TOLERANCE
                && e.span_fraction[1] <= span[1] + FRACTION_TOLERANCE
                && e.chord_fraction[0] >= hinge - FRACTION_TOLERANCE
        };
        let elements = (0..mesh.elements.len())
            .filter(|&i| inside(&mesh.elements[i]))
            .collect();
        ControlSurface {
            name: name.to_string(),
            surface,
            span,
            hinge_chord_fraction: hinge,
            elements,
        }
    }

    /// The hinge line's point at span fraction 0 of the surface, [x, y, z], and its unit
    /// direction (root to tip).
    pub fn hinge_line(&self, mesh: &Mesh) -> ([f64; 3], [f64; 3]) {
        let s = &mesh.surfaces[self.surface];
        let point = |eta: f64| {
            let (x_le, c) = s.section(eta);
            [
                x_le + self.hinge_chord_fraction * c,
                s.span_y(eta),
                s.span_z(eta),
            ]
        };
        let (a, b) = (point(0.0), point(1.0));
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        // hypot(hypot(dx, dy), 0) = hypot(dx, dy) exactly: flat surfaces as before.
        let len = d[0].hypot(d[1]).hypot(d[2]);
        (a, [d[0] / len, d[1] / len, d[2] / len])
    }

    /// Normal displacement h = n·u and slope ∂h/∂x, per unit rotation about the hinge line
    /// (trailing edge down positive), of the point `p` of the primary half.
    ///
    /// A rotation δ about the unit axis e through P0 moves P by u = δ e × (P - P0). The axis
    /// runs root to tip, so that n·(e × x̂) = -e_t < 0: the trailing edge moves against the
    /// normal n (down on a flat wing drawn to +y; to starboard for a rudder on a fin drawn
    /// upward, the right-hand rule about its hinge, as AESURF). On a surface whose normal
    /// points down (a flat wing drawn to -y) the sense is reversed, so that "trailing edge
    /// down" stays down. For an unswept hinge on a flat wing this is h = -(x - x_hinge); for a
    /// hinge swept by Λ it is h = -cos Λ (x - x_hinge(y)), the rotation measured normal to the
    /// hinge (as in AESURF).
    pub fn displacement(&self, mesh: &Mesh, p: [f64; 3]) -> (f64, f64) {
        let (p0, e) = self.hinge_line(mesh);
        let n = mesh.surfaces[self.surface].normal();
        let sense = if n[2] < 0.0 { -1.0 } else { 1.0 };
        let d = [p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]];
        // n·(e × d) = d·(n × e), n = [0, n_y, n_z].
        let n_cross_e = [n[1] * e[2] - n[2] * e[1], n[2] * e[0], -n[1] * e[0]];
        let h = d[0] * n_cross_e[0] + d[1] * n_cross_e[1] + d[2] * n_cross_e[2];
        (sense * h, sense * n_cross_e[0])
    }
}

/// Tolerance on division fractions when matching control-surface limits to element edges.
pub const FRACTION_TOLERANCE: f64 = 1e-9;

/// Division fractions 0 = f_0 < f_1 < ... < f_n = 1 for `n` equal parts.
pub fn uniform_divisions(n: usize) -> Vec<f64> {
    (0..=n).map(|i| i as f64 / n as f64).collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn intersection_areas_of_quadrilaterals() {
        let square = |x: f64, y: f64| [[x, y], [x + 1.0, y], [x + 1.0, y + 1.0], [x, y + 1.0]];
        let a = square(0.0, 0.0);
        assert!((intersection_area(&a, &square(0.5, 0.0)) - 0.5).abs() < 1e-15);
        assert!((intersection_area(&a, &square(0.5, 0.5)) - 0.25).abs() < 1e-15);
        assert_eq!(intersection_area(&a, &square(1.0, 0.0)), 0.0);
        assert_eq!(intersection_area(&a, &square(3.0, 0.0)), 0.0);
        // Clockwise q, and a triangle (collapsed side): the lower-left half of the square.
        let mut clockwise = a;
        clockwise.reverse();
        assert!((intersection_area(&a, &clockwise) - 1.0).abs() < 1e-15);
        let triangle = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 1.0]];
        assert!((intersection_area(&square(0.0, 0.0), &triangle) - 0.5).abs() < 1e-15);
        assert!((intersection_area(&triangle, &square(0.5, 0.0)) - 0.125).abs() < 1e-15);
    }

    use super::*;

    fn wing(mirror: bool) -> SurfaceSpec {
        SurfaceSpec {
            name: "wing".into(),
            root_le: [0.0, 0.0, 0.0],
            root_chord: 2.5,
            tip_le: [2.8, 4.0, 0.0],
            tip_chord: 1.5,
            chord_divisions: uniform_divisions(4),
            span_divisions: uniform_divisions(5),
            mirror,
        }
    }

    #[test]
    fn element_areas_sum_to_planform_area() {
        let mesh = Mesh::new(vec![wing(true)]);
        assert_eq!(mesh.n_primary, 20);
        assert_eq!(mesh.elements.len(), 40);
        let exact = 2.0 * wing(true).area();
        assert!((mesh.total_area() - exact).abs() < 1e-12 * exact);
    }

    #[test]
    fn doublet_and_upwash_points_follow_the_quarter_rule() {
        let mesh = Mesh::new(vec![wing(false)]);
        let e = &mesh.elements[0];
        // First strip: eta in [0, 0.2], mid eta 0.1: x_le = 0.28, chord = 2.4.
        let (x_le, c) = (0.28, 2.4);
        assert!((e.doublet_point[0] - (x_le + 0.25 * 0.25 * c)).abs() < 1e-12);
        assert!((e.upwash_point[0] - (x_le + 0.75 * 0.25 * c)).abs() < 1e-12);
        assert!((e.doublet_point[1] - 0.4).abs() < 1e-12);
        assert!((e.half_width - 0.4).abs() < 1e-12);
    }

    #[test]
    fn images_mirror_their_primaries() {
        let mesh = Mesh::new(vec![wing(true)]);
        for (i, e) in mesh.elements[mesh.n_primary..].iter().enumerate() {
            let p = &mesh.elements[i];
            assert_eq!(e.image_of, Some(i));
            assert_eq!(
                e.doublet_point,
                [p.doublet_point[0], -p.doublet_point[1], p.doublet_point[2]]
            );
            assert_eq!(e.area, p.area);
        }
    }
}
