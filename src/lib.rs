//! `doublet`: unsteady subsonic aerodynamics by the Doublet Point Method of Ueda & Dowell
//! (AIAA J. 20(3), 1982), for aeroelastic time-domain simulation.
//!
//! The pipeline, one module per step: [`geometry`] (planform -> element surfaces) ->
//! [`kernel`] (the pressure kernel, Eqs. 3-10 and 27) -> [`aero`] (AIC, solution, loads, and
//! in [`aero::gaf`] the generalized aerodynamic forces over k) -> [`rfa`] (Roger's
//! approximation, fitted with Clarabel) -> [`structure`] and [`statespace`] (the coupled
//! aeroelastic model) -> [`sim`] (gusts, commands, integration) and [`flutter`]. At the edge:
//! [`scenario`] (TOML input), [`run`] and [`sweep`] (the `doublet run` job), [`output`] and
//! [`log`] (what the commands write) and the `doublet` binary. Every stage takes plain typed
//! values; no scenario file is needed:
//!
//! ```
//! use doublet::aero::{AeroModel, Mode, ModeKind, Reduction, gaf};
//! use doublet::geometry::{Mesh, SurfaceSpec, uniform_divisions};
//! use doublet::rfa::{self, Samples, settings::RfaSettings};
//! use doublet::sim::gust::DiscreteGust;
//! use doublet::sim::integrate::zero_order_hold;
//! use doublet::statespace::{self, Flight, GUST_COLUMN};
//! use doublet::structure::{aero_mode, section::Section};
//! use doublet::units::UnitSystem;
//! use nalgebra::DVector;
//!
//! // The BACT-like section of scenarios/bact_section_gust.toml (SI), on a coarse mesh.
//! let b = 0.2032; // semichord, m: the mesh is in lengths over b
//! let wing = SurfaceSpec {
//!     name: "wing".into(),
//!     root_le: [0.0, 0.0],
//!     root_chord: 0.4064 / b,
//!     tip_le: [0.0, 0.8128 / b],
//!     tip_chord: 0.4064 / b,
//!     chord_divisions: uniform_divisions(4),
//!     span_divisions: uniform_divisions(8),
//!     mirror: true, // the tunnel wall: the section is the modelled half
//! };
//! let structure = Section {
//!     mass: 88.0,
//!     inertia: 3.8,
//!     elastic_axis_x: 0.2032,
//!     cg_x: None,
//!     static_moment: None,
//!     plunge_frequency: 3.33,
//!     pitch_frequency: 5.2,
//!     plunge_damping_ratio: 0.02,
//!     pitch_damping_ratio: 0.02,
//! }
//! .model(UnitSystem::Si)
//! .map_err(|e| e.message)?;
//!
//! // The aerodynamic modes are the structure's shapes, then the gust.
//! let (mut modes, mut scales) = (Vec::new(), Vec::new());
//! for (name, shape) in structure.names.iter().zip(&structure.shapes) {
//!     let (kind, scale) = aero_mode(shape, b);
//!     modes.push(Mode { name: name.clone(), kind });
//!     scales.push(scale);
//! }
//! modes.push(Mode { name: GUST_COLUMN.into(), kind: ModeKind::Gust { x_gust: 0.0 } });
//! let model = AeroModel {
//!     mesh: Mesh::new(vec![wing]),
//!     control_surfaces: Vec::new(),
//!     mach: 0.3,
//!     modes,
//!     moment_axis_x: 1.0,
//!     reduction: Reduction::Symmetric,
//! };
//!
//! // GAF over k, Roger's fit, the state space at the flight condition.
//! let settings = RfaSettings::default();
//! let table = gaf::sweep(&model, &settings.k_samples(), false);
//! let fit = rfa::fit(&Samples::from_gaf(&table), &settings)?;
//! let flight = Flight { airspeed: 98.6, density: 0.909, altitude: 3000.0 };
//! let ss = statespace::assemble(&structure, &[], &fit, b, &scales, &flight, UnitSystem::Si)?;
//!
//! // A CS-25 1-cos gust (H = 9 m, U_ds = 11.27 m/s), inputs held over each 0.5 ms step.
//! let gust = DiscreteGust { gradient: 9.0, amplitude: 11.27 };
//! let (dt, u) = (5e-4, flight.airspeed);
//! let step = zero_order_hold(&ss.a, &ss.b, dt);
//! let lift = ss.output_index("lift").unwrap();
//! let (mut x, mut peak) = (DVector::zeros(ss.states.len()), 0.0f64);
//! for k in 0..800 {
//!     let (w, dw, ddw) = gust.velocity(u * k as f64 * dt); // per metre of penetration
//!     let input = DVector::from_vec(vec![w, u * dw, u * u * ddw]); // w, w', w''
//!     peak = peak.max((&ss.c * &x + &ss.d * &input)[lift].abs());
//!     x = step.step(&x, &input);
//! }
//! // The modelled half's peak lift: 739 N; `doublet run` on the bundled 8 x 20 mesh gives
//! // 714 N (coarse meshes lift a few per cent more, README "Mesh advice").
//! assert!((peak - 714.0).abs() < 0.05 * 714.0, "{peak} N");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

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
