//! The deformed wing of a run, for the 3-D views of the logs (`/wing` in `run.mcap`, `wing`
//! in `run.rrd`): every DPM element drawn as a quad of its own four corners (two triangles),
//! so a control surface shows its hinge kink, coloured by the element's pressure difference.
//!
//! - Frame `wing`: x aft, y to the right (span), z up, metres; the mesh's x and y times b.
//! - Deflection of a corner: z = b Σ_c h_c(corner) ξ_c(t), over the displacement columns of
//!   the GAF (the structural coordinates, ξ_s = scale_s q_s, and the control surfaces,
//!   ξ = δ), with h_c the mode shape over b ([`crate::aero::Mode::displacement_at`]). Images
//!   of a symmetric/antisymmetric reduction take the reduction's sign, as in the GAF.
//! - Pressure of an element: Δp(t) = q∞ (Δp/q)(t) from the Roger fit of every element's
//!   pressure with the GAF's lags ([`crate::rfa::pressure`]), as extra outputs
//!   `pressure.<e>` = C_p x + D_p u of the same state space, evaluated on the logged states
//!   and inputs. Positive Δp is lift (up).
//! - Colours: a diverging map of Δp / max|Δp| over the run: blue (down load), white (zero),
//!   red (lift).
//! - Frames every `round(1 / (wing_frame_rate Δt))` output steps, from t = 0.

use nalgebra::DVector;

use crate::aero::Reduction;
use crate::files::OutputError;
use crate::pipeline::{Case, RunResult};

/// The wing's mesh and its decimated frames.
#[derive(Debug, Clone)]
pub struct WingFrames {
    /// Vertex positions (m) of the undeformed wing in the `wing` frame (x aft, y right, z up).
    pub rest: Vec<[f32; 3]>,
    /// Triangles (indices into the vertices), two per DPM element.
    pub triangles: Vec<[u32; 3]>,
    /// The decimated frames, in time order.
    pub frames: Vec<WingFrame>,
    /// Largest |Δp| over all frames (Pa): the colour scale.
    pub pressure_scale: f64,
}

/// The wing at one output step.
#[derive(Debug, Clone)]
pub struct WingFrame {
    /// s (= `result.times[step]`).
    pub time: f64,
    /// Index into `result.times`.
    pub step: usize,
    /// Deformed vertex positions, m.
    pub positions: Vec<[f32; 3]>,
    /// Δp per vertex, Pa, lift positive.
    pub pressure: Vec<f64>,
    /// RGBA per vertex.
    pub colours: Vec<[u8; 4]>,
}

/// The diverging colour of `v` in [-1, 1]: blue (-1), white (0), red (+1).
pub fn pressure_colour(v: f64) -> [u8; 4] {
    let v = if v.is_finite() {
        v.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let fade = |c: f64| (255.0 * (1.0 - v.abs()) + c * v.abs()).round() as u8;
    if v >= 0.0 {
        [255, fade(40.0), fade(40.0), 255]
    } else {
        [fade(40.0), fade(90.0), 255, 255]
    }
}

/// Output steps of the frames: every `stride` from 0, where stride = round(1 / (rate Δt)).
pub fn frame_steps(n_steps: usize, time_step: f64, rate: f64) -> Vec<usize> {
    let stride = ((1.0 / (rate * time_step)).round() as usize).max(1);
    (0..n_steps).step_by(stride).collect()
}

/// The wing frames of a run, or `None` when the case logs no wing (`[log] wing = false`, or
/// no pressure fit).
pub fn frames(case: &Case, result: &RunResult) -> Result<Option<WingFrames>, OutputError> {
    let (Some(plant), Some(setup)) = (&case.plant, &case.run) else {
        return Ok(None);
    };
    // Δp = C_p x + D_p u: the pressure rows of the same state space.
    let Some((c_p, d_p)) = result.pressure_rows.as_ref().filter(|_| setup.log.wing) else {
        return Ok(None);
    };
    let model = &case.model;
    let mesh = &model.mesh;
    let b = case.semichord;
    let n_elements = mesh.elements.len();

    // ξ_c = scale x_i for each displacement column c: (c, i, scale); q_s scaled, δ of each
    // surface.
    let states = &result.model.states;
    let mut xi: Vec<(usize, usize, f64)> = Vec::new();
    for (s, scale) in plant.scales.iter().enumerate() {
        xi.push((s, s, *scale));
    }
    let n = plant.scales.len();
    for (i, a) in plant.actuators.iter().enumerate() {
        let name = format!("{}.deflection", a.surface);
        let index = states
            .iter()
            .position(|s| s.name == name)
            .ok_or_else(|| OutputError::encode(format!("no state {name}")))?;
        xi.push((n + i, index, 1.0));
    }

    // Corner shapes h_c (over b) of every element, images signed as the reduction's.
    let sign = model.reduction.image_sign();
    let mut rest = Vec::with_capacity(4 * n_elements);
    let mut shapes: Vec<Vec<f64>> = vec![Vec::with_capacity(4 * n_elements); xi.len()];
    for (e, element) in mesh.elements.iter().enumerate() {
        let image = element.image_of.is_some() && model.reduction != Reduction::Full;
        for corner in element.corners {
            rest.push([(corner[0] * b) as f32, (corner[1] * b) as f32, 0.0]);
            for (slot, (column, _, _)) in xi.iter().enumerate() {
                let h = model.modes[*column]
                    .displacement_at(mesh, &model.control_surfaces, e, corner)
                    .unwrap_or(0.0);
                shapes[slot].push(if image { sign * h } else { h });
            }
        }
    }
    let triangles: Vec<[u32; 3]> = (0..n_elements as u32)
        .flat_map(|e| {
            let v = 4 * e;
            [[v, v + 1, v + 2], [v, v + 2, v + 3]]
        })
        .collect();

    let steps = frame_steps(
        result.times.len(),
        setup.time_step,
        setup.log.wing_frame_rate,
    );
    let mut frames = Vec::with_capacity(steps.len());
    let mut pressure_scale = 0.0f64;
    for step in steps {
        let (Some(x), Some(u)) = (result.states.get(step), result.inputs.get(step)) else {
            break;
        };
        let dp: DVector<f64> = c_p * x + d_p * u;
        let coordinates: Vec<f64> = xi.iter().map(|(_, i, scale)| scale * x[*i]).collect();
        let positions = rest
            .iter()
            .enumerate()
            .map(|(v, p)| {
                let z: f64 = shapes
                    .iter()
                    .zip(&coordinates)
                    .map(|(h, xi)| h[v] * xi)
                    .sum();
                [p[0], p[1], (b * z) as f32]
            })
            .collect();
        let pressure: Vec<f64> = (0..4 * n_elements).map(|v| dp[v / 4]).collect();
        pressure_scale = pressure.iter().fold(pressure_scale, |m, p| m.max(p.abs()));
        frames.push(WingFrame {
            time: result.times[step],
            step,
            positions,
            pressure,
            colours: Vec::new(),
        });
    }
    let scale = if pressure_scale > 0.0 {
        pressure_scale
    } else {
        1.0
    };
    for f in &mut frames {
        f.colours = f
            .pressure
            .iter()
            .map(|p| pressure_colour(p / scale))
            .collect();
    }
    Ok(Some(WingFrames {
        rest,
        triangles,
        frames,
        pressure_scale,
    }))
}
