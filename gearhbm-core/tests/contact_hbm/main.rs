//! Integration tests of the backlash model's nonlinear harmonic balance
//! (docs/contact.md): an independent time-domain reference ([`rk4`]), the comparisons
//! against it ([`reference`]) and the convergence with the order ([`convergence`]).
//! The heavy ones run in `--release` only.

#[path = "../common/mod.rs"]
mod common;
mod convergence;
mod fixtures;
mod reference;
mod rk4;
