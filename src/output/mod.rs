//! What the commands write and print, from results computed elsewhere: the JSON contracts,
//! the readable tables and the SVG plots of `doublet aero` ([`aero`]), `doublet fit`
//! ([`fit`]) and `doublet flutter` ([`flutter`]), and the files of a `doublet run` ([`run`]).
//! Nothing here solves anything.

pub mod aero;
pub mod fit;
pub mod flutter;
pub mod run;
