//! Input spectral matrix, response PSD and RMS (docs/conventions.md#input-matrix and #rms, paper
//! Eqs. 12, 15, 20).
//!
//! For a response quantity with FRF row `h` (one entry per road input) the response PSD is the
//! quadratic form
//!
//! ```text
//! G_y(f) = h(f) · G_uu(f) · h(f)ᴴ          (one-sided, Hz; cross-spectra G_xy ∝ E[X·Y*])
//! ```
//!
//! with the `m × m` input spectral matrix of docs/conventions.md#input-matrix,
//! `G_uu[i][j] = G_{track(i),track(j)}(f) · e^{−j2πf·lag_ij/v}`. The lag of a pair is a distance:
//! `lag_ij = x_j − x_i` for the consistent form, so a front input i and a rear input j (x_j − x_i =
//! −L) carry `e^{+j2πfL/v}`, as docs/conventions.md#input-matrix requires.
//!
//! The engine never forms `G_uu`. It groups the terms of the quadratic form by (cross-spectrum,
//! lag) into a few [`CrossTerm`]s `g`. Per vehicle and grid it stores, for each output and group,
//! the coefficient `C_g(f) = Σ_{(i,j)∈g} w_ij·h_i h_j*` (`w_ij = 2` for a pair that stands for
//! itself and its Hermitian mirror, else 1); per speed and grid, shared by every vehicle of a
//! study, it stores `Q_g(f) = G_kind(f, v)·e^{−j2πf·lag_g/v}`. Then
//!
//! ```text
//! G_y(f) = Σ_g Re(C_g(f) · Q_g(f))
//! ```
//!
//! A group whose `Q_g` is real (zero lag, real spectrum) needs only `Re C_g`. For the paper's
//! car the general layout has 7 groups in 12 real columns. A road with equal tracks and a real
//! coherence (the embedded default) lets `G_LL` join `G_RR` and `G_RL` join `G_LR`
//! ([`InputMatrix::for_road`]): 4 groups in 6 columns, about 12 flops per frequency, speed and
//! output.
//!
//! # Layout
//!
//! - [`sweep`]: the door, [`ResponseSweep`] (PSD, mean square, RMS and spectral statistics of a
//!   vehicle's quantities over a speed sweep), its road side [`RoadSweep`] and [`Workspace`],
//!   [`SweepBlock`] (the mean squares of many vehicles as one product),
//!   and the verbs [`response_psd`] and [`response_rms`];
//! - `input_matrix`: the structure of `G_uu` ([`InputMatrix`], [`CrossTerm`], [`SpectrumKind`]);
//! - `speed_factors`: the road factors `Q_g` at one speed ([`InputSpectra`]) or a sweep of them;
//! - `kernel`: the coefficients `C_g` of a vehicle and the loops that evaluate the form
//!   ([`SpectralKernel`]);
//! - `plan`: which quantity is a fixed multiple of another, and what follows from it;
//! - `psds`: the compact PSDs of a vehicle at one speed ([`SpeedPsds`]);
//! - `quadrature`: the trapezoidal weights of mean squares ([`trapezoid_weights`], [`rms`]).

mod input_matrix;
mod kernel;
mod plan;
mod psds;
mod quadrature;
mod speed_factors;
pub mod sweep;

pub use input_matrix::{CrossTerm, InputMatrix, SpectrumKind};
pub use kernel::SpectralKernel;
pub use psds::SpeedPsds;
pub use quadrature::{rms, trapezoid_weights};
pub use speed_factors::InputSpectra;
pub use sweep::{
    response_psd, response_rms, ResponseSweep, RoadSweep, SweepBlock, WeightedQuantity,
    WeightedSum, Workspace,
};
