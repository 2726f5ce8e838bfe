//! What the commands write and print, from results computed elsewhere: the JSON contracts,
//! the readable tables and the SVG plots of `doublet aero` ([`aero`]), `doublet fit`
//! ([`fit`]) and `doublet flutter` ([`flutter`]), the files of a `doublet run` ([`run`]) and
//! the summary and results table of a sweep ([`sweep`], [`results`]) and the model files of `doublet export` ([`export`]). Nothing here solves anything.

pub mod aero;
pub mod correlated;
pub mod envelope;
pub mod export;
pub mod fit;
pub mod flutter;
pub mod frequency;
pub mod results;
pub mod run;
pub mod sweep;
pub mod trim;

pub use crate::files::OutputError;
