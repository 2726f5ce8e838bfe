//! Continuous turbulence in the state space: a shaping filter
//! ([`crate::sim::turbulence::ShapingFilter`], x_f' = A_f x_f + B_f n, [w; w'] = C_f x_f + D_f n,
//! n unit-intensity white noise) connected in series with the gust inputs of an aeroelastic
//! model (Hoblit, "Gust Loads on Aircraft", AIAA 1988, ch. 3; Wright & Cooper, 2nd ed., ch. 16):
//!
//! ```text
//! [x ]'   [A  B_g C_g] [x ]   [B_g D_g  B_c] [n  ]
//! [x_f] = [0  A_f    ] [x_f] + [B_f      0  ] [u_c]
//! ```
//!
//! with C_g = [C_f; 0] and D_g = [D_f; 0] feeding w, w' and (no) w'': the filters have relative
//! degree 1, so w'' would contain the derivative of the white noise; Roger's A2 gust term (the
//! gust's apparent mass) is therefore left out under turbulence. The filter states are named
//! `turbulence.<i>`, the noise input `turbulence.noise`, and w, w' become the outputs
//! `gust.w`, `gust.w_dot`.

use nalgebra::DMatrix;

use super::turbulence::ShapingFilter;
use crate::statespace::{GUST_INPUTS, Signal, StateSpace};

/// Name of the white-noise input.
pub const NOISE_INPUT: &str = "turbulence.noise";

/// The model has no gust inputs to put the filter on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("the model's first inputs are not the gust inputs")]
pub struct NoGustInputs;

/// The model with the filter in series on its gust inputs (the first three inputs).
pub fn with_turbulence(
    model: &StateSpace,
    filter: &ShapingFilter,
) -> Result<StateSpace, NoGustInputs> {
    if model.inputs.len() < 3
        || model.inputs[..3]
            .iter()
            .zip(GUST_INPUTS)
            .any(|(s, n)| s.name != n)
    {
        return Err(NoGustInputs);
    }
    let (nx, nu, ny) = (model.states.len(), model.inputs.len(), model.outputs.len());
    let m = filter.a.nrows();
    let nc = nu - 3;
    // [w; w'; w''] = cg x_f + dg n.
    let mut cg = DMatrix::<f64>::zeros(3, m);
    cg.rows_mut(0, 2).copy_from(&filter.c);
    let mut dg = DMatrix::<f64>::zeros(3, 1);
    dg.rows_mut(0, 2).copy_from(&filter.d);
    let bg = model.b.columns(0, 3);
    let bc = model.b.columns(3, nc);
    let dgm = model.d.columns(0, 3);
    let dc = model.d.columns(3, nc);

    let mut a = DMatrix::<f64>::zeros(nx + m, nx + m);
    a.view_mut((0, 0), (nx, nx)).copy_from(&model.a);
    a.view_mut((0, nx), (nx, m)).copy_from(&(bg * &cg));
    a.view_mut((nx, nx), (m, m)).copy_from(&filter.a);
    let mut b = DMatrix::<f64>::zeros(nx + m, 1 + nc);
    b.view_mut((0, 0), (nx, 1)).copy_from(&(bg * &dg));
    b.view_mut((0, 1), (nx, nc)).copy_from(&bc);
    b.view_mut((nx, 0), (m, 1)).copy_from(&filter.b);
    let mut c = DMatrix::<f64>::zeros(ny + 2, nx + m);
    c.view_mut((0, 0), (ny, nx)).copy_from(&model.c);
    c.view_mut((0, nx), (ny, m)).copy_from(&(dgm * &cg));
    c.view_mut((ny, nx), (2, m)).copy_from(&filter.c);
    let mut d = DMatrix::<f64>::zeros(ny + 2, 1 + nc);
    d.view_mut((0, 0), (ny, 1)).copy_from(&(dgm * &dg));
    d.view_mut((0, 1), (ny, nc)).copy_from(&dc);
    d.view_mut((ny, 0), (2, 1)).copy_from(&filter.d);

    let mut states = model.states.clone();
    states.extend((1..=m).map(|i| Signal {
        name: format!("turbulence.{i}"),
        unit: "filter state".into(),
    }));
    let mut inputs = vec![Signal {
        name: NOISE_INPUT.into(),
        unit: "s^-1/2".into(),
    }];
    inputs.extend(model.inputs[3..].iter().cloned());
    let mut outputs = model.outputs.clone();
    outputs.push(model.inputs[0].clone());
    outputs.push(model.inputs[1].clone());
    Ok(StateSpace {
        a,
        b,
        c,
        d,
        states,
        inputs,
        outputs,
    })
}
