//! The time loop of a state space: x_{k+1} = Φ x_k + Γ u_k (inputs held over each step,
//! [`super::integrate::zero_order_hold`]), y_k = C x_k + D u_k, with an optional sampled
//! feedback u_k += K y_k (or K x_k, [`Feedback`]) at every step.

use std::sync::atomic::{AtomicBool, Ordering};

use nalgebra::DVector;

use super::integrate::zero_order_hold;
use crate::progress::Progress;
use crate::statespace::StateSpace;
use crate::statespace::feedback::Feedback;

/// The time grid: t_k = k Δt for k = 0 ..= round(duration / Δt).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeGrid {
    /// Δt (s).
    pub time_step: f64,
    /// Simulated time (s).
    pub duration: f64,
}

impl TimeGrid {
    /// The number of steps after t = 0.
    pub fn steps(&self) -> usize {
        (self.duration / self.time_step).round() as usize
    }
}

/// What the loop produced, one entry per time t_k.
#[derive(Debug, Clone, Default)]
pub struct Trajectory {
    pub times: Vec<f64>,
    /// The inputs fed (feedback included).
    pub inputs: Vec<DVector<f64>>,
    pub outputs: Vec<DVector<f64>>,
    /// x(t_k): the outputs are C x + D u of these.
    pub states: Vec<DVector<f64>>,
    /// `stop` ended the loop early; the samples so far are kept.
    pub interrupted: bool,
}

/// Integrates `model` from x = 0 over `grid` with the open-loop input `input(k, t_k)`. The loop
/// ends early, keeping what it has, when `stop` becomes true (Ctrl-C).
pub fn simulate(
    model: &StateSpace,
    input: impl Fn(usize, f64) -> DVector<f64>,
    feedback: Option<&Feedback>,
    grid: TimeGrid,
    progress: &dyn Progress,
    stop: &AtomicBool,
) -> Trajectory {
    let dt = grid.time_step;
    let discrete = zero_order_hold(&model.a, &model.b, dt);
    let steps = grid.steps();
    progress.start(
        &format!("simulating {} s", grid.duration),
        steps as u64,
        "steps",
    );
    let mut x = DVector::<f64>::zeros(model.states.len());
    let mut run = Trajectory::default();
    for k in 0..=steps {
        let t = k as f64 * dt;
        let mut u = input(k, t);
        if let Some(f) = feedback {
            f.apply(&x, &mut u);
        }
        run.outputs.push(&model.c * &x + &model.d * &u);
        run.times.push(t);
        run.states.push(x.clone());
        if stop.load(Ordering::SeqCst) {
            run.interrupted = true;
            run.inputs.push(u);
            break;
        }
        if k < steps {
            x = discrete.step(&x, &u);
        }
        run.inputs.push(u);
        if k % 64 == 0 && k > 0 {
            progress.advance(64);
        }
    }
    progress.finish();
    run
}
