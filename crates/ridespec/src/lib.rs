//! # ridespec
//!
//! Random-vibration analysis of road vehicles: a vehicle and a road in; natural frequencies,
//! frequency responses, response spectra and RMS levels over a speed sweep out.
//!
//! Data flows one way:
//!
//! ```text
//! vehicle (model::FullCar) ──► LinearModel (M, C, K, F, W)
//!                                   │
//!        statics::static_equilibrium, modal::modal_analysis
//!                                   │
//! FrequencyGrid ──► frf::Frf  H(f) = (K − ω²M + jωC)⁻¹ F    (once per vehicle and grid)
//!                                   │
//! road::RoadSpectrum ──► spectral:  G_yy = H G_uu Hᴴ, RMS = √∫G_yy df   (per speed)
//!                                   │
//!                         study: cases × speeds, vibration index
//! ```
//!
//! Conventions (SPEC §1) live in [`conventions`]: ISO 8855 axes, corners 1 FR, 2 FL, 3 RR, 4 RL,
//! one-sided PSDs in Hz, cross-spectra `G_xy ∝ E[X·Y*]`.
//!
//! The library takes and returns values: it never prints, reads or writes files.

// Index loops read like the equations they implement; iterator chains would not.
#![allow(clippy::needless_range_loop)]

pub mod battery_test;
pub mod comfort;
pub mod conventions;
mod cpu;
pub mod description;
pub mod error;
pub(crate) mod linalg;
pub mod model;
pub mod sim;
pub mod statics;

pub use error::{Error, Result};
pub use linalg::{Matrix, C64};
pub mod frf;
pub mod modal;
pub mod road;
pub mod spectral;
pub mod stats;
pub mod study;
