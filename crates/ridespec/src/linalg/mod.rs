//! Dense linear algebra for ridespec, behind one small interface.
//!
//! Every use of `faer` lives in this module, because faer's API moves between minor versions,
//! and every faer call holds the [`crate::cpu::SettleSimd`] guard. The rest of the crate sees
//! [`Matrix`] (real, row-major), [`C64`] and the solvers below; only `Matrix` and `C64` are
//! public, re-exported at the crate root.
//!
//! - `dense.rs`: [`Matrix`], [`C64`], the faer-backed solve, inverse, determinant and
//!   eigen-analysis, and small kernels on square row-major slices;
//! - `condensed.rs`: the frequency-response solve with static condensation;
//! - `products.rs`: the blocked product `A·Bᵀ`;
//! - `expm.rs`: the matrix exponential.

mod condensed;
mod dense;
mod expm;
mod products;

pub(crate) use condensed::DynamicStiffnessSolver;
pub(crate) use dense::eigen;
pub use dense::{Matrix, C64};
pub(crate) use expm::expm;
pub(crate) use products::mul_transposed_blocks;
