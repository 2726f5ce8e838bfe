//! `doublet`: unsteady subsonic aerodynamics by the Doublet Point Method of Ueda & Dowell
//! (AIAA J. 20(3), 1982), for aeroelastic time-domain simulation.
//!
//! The pipeline, one module per step: [`geometry`] (planform -> element surfaces) ->
//! [`kernel`] (the pressure kernel, Eqs. 3-10 and 27) -> [`aero`] (AIC, solution, loads),
//! with [`scenario`] (TOML input) and the `doublet` binary at the edge. [`aero::gaf`] forms the
//! generalized aerodynamic forces over k and [`rfa`] fits them with Roger's approximation.
//! [`structure`] (structural models), [`statespace`] (the coupled aeroelastic model), [`sim`]
//! (gusts, commands, integration) and [`run`] (`doublet run`) make the time simulation.

pub mod aero;
pub mod export;
pub mod files;
pub mod flutter;
pub mod geometry;
pub mod kernel;
pub mod log;
pub mod numerics;
pub mod output;
pub mod plot;
pub mod rfa;
pub mod run;
pub mod scenario;
pub mod sim;
pub mod statespace;
pub mod structure;
pub mod sweep;
pub mod units;
