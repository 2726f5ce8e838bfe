//! What the commands write and print, from results computed elsewhere: the JSON contracts,
//! the readable tables and the SVG plots of `doublet aero` ([`aero`]), `doublet fit`
//! ([`fit`]) and `doublet flutter` ([`flutter`]). Nothing here solves anything.

pub mod aero;
pub mod fit;
pub mod flutter;
