//! Nastran models in: the bulk data reader ([`bulk`]). The import of aerodynamic cards and
//! modes into a scenario (issue 15) builds on it.

pub mod bulk;
