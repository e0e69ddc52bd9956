//! Studies: battery cases × speeds on one vehicle and road, and the compound vibration index
//! (docs/conventions.md#paper-study and #vibration-index, paper §3 and Fig. 10).
//!
//! Per case the vehicle is built, its static equilibrium and modes found, and its FRF computed
//! once on the grid. The road's speed-dependent input factors are computed once per speed and
//! shared by every case. A quantity whose FRF is a fixed multiple of another's (a velocity or
//! an acceleration of a displacement, a tyre force of a tyre deflection) reuses that row's
//! quadratic form; the mean squares of every quantity at every speed are then one blocked
//! matrix product per case. The PSDs kept at the report speeds are stored compactly
//! ([`SpeedPsds`]). The spectral work itself is the door's, [`crate::spectral::ResponseSweep`].
//!
//! # Layout
//!
//! - `definition`: [`Study`], [`Case`], [`GridSpec`], [`IndexSet`], the paper's study and its
//!   checks;
//! - `run`: [`Study::run`], orchestration over [`crate::spectral::ResponseSweep`];
//! - `index`: the compound [`VibrationIndex`] and its [`Aggregation`];
//! - `sensitivity`: [`Study::sensitivities`], analytic derivatives of aggregated RMS and
//!   indices with respect to every vehicle [`Parameter`];
//! - `ranking`: [`Study::rank_stability`], how often each case keeps its rank;
//! - `vehicle`: [`FamilyVehicle`], a study on the quarter car, the half car or a general
//!   model ([`Study::family`]): what each case moves, the quantities and index sets;
//! - `results`: [`StudyResult`], [`CaseResult`], [`ComfortRow`], [`RoadHoldingRow`],
//!   [`QuantityStats`].

mod definition;
mod family_map;
mod index;
mod ranking;
mod results;
mod run;
mod sensitivity;
mod vehicle;

pub use crate::frf::GridSpec;
pub use crate::spectral::SpeedPsds;
pub use definition::{
    battery_comfort_index, battery_comfort_index_for, paper_cases, paper_index, Case, IndexSet,
    Study, DEFAULT_REPORT_SPEEDS_MPS,
};
pub use family_map::FamilyMap;
pub use index::{Aggregation, VibrationIndex};
pub use ranking::{CaseStability, RankStability, RankingOptions, SetStability};
pub use results::{
    CaseResult, ComfortRow, QuantityStats, RoadHoldingRow, Spread, StudyResult, ACC_THRESHOLD_M_S2,
    COMFORT_COLUMNS, STATS_EXPOSURE_S,
};
pub use run::PsdSpeeds;
pub use sensitivity::{Parameter, ParameterValue, Sensitivities};
pub use vehicle::{FamilyVehicle, DEFAULT_MOVED_PAYLOAD};
