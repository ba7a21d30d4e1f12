//! Analyses of results: spectra (and, with their issues, ride comfort and alignment).

pub mod spectrum;
