//! Exact time-domain simulation of the linear model, and driving it over a road profile.
//!
//! The model is `M q̈ + C q̇ + K q = F_k u + F_c u̇ + W`. Everything here works in deviation
//! coordinates from the static equilibrium, so the outputs are comparable with the RMS values of
//! the spectral engine. The pieces, each in its own file:
//!
//! ```text
//! LinearModel ─► StateSpace ─► FohDiscretisation ─► Simulator   state_space, discretise, simulator
//! SpeedProfile ─► Kinematics ─┐                         │        speed
//! Profile ─► RoadSampler ─────┴──────► Drive ◄──────────┘        sampler, drive
//!                                        │
//!                           TimeStats, RunningRms                time_stats
//! ```
//!
//! [`Simulator::step`] takes one input sample, [`Simulator::step_many`] a slice of samples,
//! [`Simulator::run`] any iterator of samples; [`simulate`] collects whole series; [`Drive`]
//! drives the model over a two-track profile at a constant or changing speed.

mod discretise;
mod drive;
mod sampler;
mod simulator;
mod speed;
mod state_space;
mod time_stats;

pub use discretise::{default_step, FohDiscretisation};
pub use drive::{spectral_rms, spectral_rms_of, Drive, DriveStep, QuasiStationary, Stop};
pub use sampler::RoadSampler;
pub use simulator::{simulate, static_outputs, Outputs, Simulator};
pub use speed::{Kinematics, SpeedProfile};
pub(crate) use state_space::state_matrix_from_inverse;
pub use state_space::StateSpace;
pub use time_stats::{QuantityTimeStats, RunningRms, TimeStats};
