//! # ridespec
//!
//! Random-vibration analysis of road vehicles: a vehicle and a road go in; natural frequencies,
//! frequency responses, response spectra and RMS levels over a speed sweep come out, and a
//! ranking of battery positions by the compound vibration index of H. Bal (2026).
//!
//! The conventions are those of `docs/conventions.md` in the repository: ISO 8855 axes (x forward,
//! y left, z up; roll right side down positive, pitch nose down positive), corners 1 FR, 2 FL,
//! 3 RR, 4 RL, one-sided PSDs in Hz with `RMS² = ∫ G(f) df`, road spatial PSDs in m³ against
//! cycles/m, cross-spectra `G_xy ∝ E[X·Y*]` so that `G_yy = H G_uu Hᴴ`, and every response about
//! the static equilibrium. [`conventions`] encodes them once. The output quantities, with their
//! units and signs, are listed in `docs/quantities.md`.
//!
//! The library takes and returns values: it never prints, reads or writes files.
//!
//! # Data flows one way
//!
//! ```text
//! model::FullCar ──► LinearModel (M, C, K, F, W) ──► statics: δ_st = K⁻¹W;  modal: modes
//!                         │
//! FrequencyGrid ──► frf::Frf   H(f) = (K − ω²M + jωC)⁻¹ F          once per vehicle and grid
//!                         │
//! road::RoadSpectrum ──► spectral::ResponseSweep   G_y = h G_uu hᴴ, RMS = √∫G_y df, per speed
//!                         │                         (stats, comfort: moments, peaks, ISO 2631-1)
//!                  study::Study   cases × speeds, vibration index
//!
//! road::Profile ──► sim::Drive (StateSpace → Simulator) ──► TimeStats     the time domain
//! ```
//!
//! The imports go the same way. A module uses only modules of lower layers:
//!
//! ```text
//! layer  module       uses                              gives
//!   0    conventions                                    axes, corners, tracks, PSD forms
//!        error                                          the one error type
//!        stats                                          moments, rates and peaks of a PSD
//!        battery_test                                   a test profile against a vehicle PSD
//!   1    model        conventions                       vehicles → LinearModel, output rows
//!        road         conventions                       RoadSpectrum; profiles, files, Welch,
//!                                                       synthesis, IRI
//!   2    statics      model                             the static equilibrium
//!        frf          model                             grids, H(f), response-quantity FRFs
//!   3    comfort      frf                               ISO 2631-1 weightings
//!        spectral     model, frf, road, stats           the response-spectra door
//!   4    sim          model, statics, frf, road,        state space, exact discretisation,
//!                     spectral                          simulator, drives, time statistics
//!   5    modal        model, sim (the state matrix)     modes, characteristic polynomial
//!   6    study        the modules above                 cases × speeds, vibration index
//!   7    map          study, spectral, statics, frf     battery-position maps, optima
//!        fatigue      stats, spectral, study            spectral fatigue, rainflow
//! ```
//!
//! Dense linear algebra (`linalg`, the only user of faer) and the SIMD dispatch (`cpu`) are
//! internal.
//!
//! # Where each convention lives
//!
//! Each section of `docs/conventions.md` is implemented in one module:
//!
//! | `docs/conventions.md` | module |
//! |---|---|
//! | `#axes`, `#corners`, `#spectra`, `#cross-spectra` | [`conventions`] |
//! | `#coordinates`, `#battery`, `#model`, `#formulations` | [`model::full_car`] |
//! | `#static-equilibrium` | [`statics`] |
//! | `#modes` | [`modal`] |
//! | `#frf` | [`frf`] (the quantities: [`model::full_car::outputs`]) |
//! | `#road` | [`road`] ([`road::psd`], [`road::iso8608`]) |
//! | `#coherence` | [`road::coherence`] |
//! | `#input-matrix` | [`spectral`] (`spectral/input_matrix.rs`) |
//! | `#rms` | [`spectral`] ([`spectral::ResponseSweep`]) |
//! | `#paper-study`, `#vibration-index` | [`study`] |
//! | `#profiles` | [`road::profile`] |
//! | `#erd`, `#csv` | [`road::io`] |
//! | `#estimator` | [`road::smoothed`]; the road spectrum of a profile in `road/from_profile.rs` |
//! | `#welch` | [`road::welch`] |
//! | `#synthesis` | [`road::synth`] |
//! | `#iri` | [`road::iri`] |
//! | `#simulation` | [`sim`] |
//! | `#verification` | the test suite (`crates/ridespec/tests/verify/`) |
//!
//! Beside them: [`comfort`] (ISO 2631-1 weightings and comfort categories), [`stats`] (spectral
//! moments, crossing rates, exceedance, expected peaks), [`battery_test`] (battery acceleration
//! against a shaker test profile), [`fatigue`] (spectral fatigue: narrow-band, Dirlik,
//! Tovo–Benasciutti; rainflow counting; `docs/fatigue.md`) and [`error`].
//!
//! # The paper's study
//!
//! Nine battery positions of the paper's `paper-ev` car, 1…46 m/s, on the embedded ISO 8608
//! class A road with isotropic coherence:
//!
//! ```
//! use ridespec::study::{PsdSpeeds, Study};
//!
//! let result = Study::paper().run(PsdSpeeds::Report, &|_| {})?;
//! let index = result.index(); // the paper's index over heave, roll and pitch RMS
//! let best = index.rank.iter().position(|&r| r == 1).unwrap();
//! println!("least vibration: case {} ({})", best + 1, result.cases[best].case.name);
//!
//! // Mean heave RMS of case 1 over the speed sweep, m (about static equilibrium).
//! let heave = result.column("heave_m").unwrap();
//! let rms = &result.cases[0].rms; // [speed][quantity]
//! let mean = rms.iter().map(|at_speed| at_speed[heave]).sum::<f64>() / rms.len() as f64;
//! assert!(mean > 0.004 && mean < 0.005);
//! # Ok::<(), ridespec::Error>(())
//! ```
//!
//! # A frequency response
//!
//! The FRF of heave to each of the four road inputs, with the battery front right:
//!
//! ```
//! use ridespec::frf::{FrequencyGrid, Frf, Spacing};
//! use ridespec::model::{Formulation, FullCar};
//!
//! let car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
//! let model = car.linear_model(Formulation::Consistent)?;
//! let grid = FrequencyGrid::new(0.1, 20.0, 400, Spacing::Log)?;
//! let frf = Frf::compute(&model, &grid)?;
//! let heave = frf.output(&model.dof_output("heave")?)?;
//! // At 0.1 Hz the body follows the road: each input lifts the CG by its static share.
//! let total: f64 = heave.at(0).iter().map(|h| h.re).sum();
//! assert!((total - 1.0).abs() < 0.01);
//! # Ok::<(), ridespec::Error>(())
//! ```
//!
//! # The PSD and RMS of one quantity at one speed
//!
//! The seat's vertical acceleration at 20 m/s on the default road, through the response-spectra
//! door [`spectral::ResponseSweep`] (a sweep of one speed and one quantity here; give it every
//! speed and quantity at once and it shares the work between them):
//!
//! ```
//! use ridespec::frf::GridSpec;
//! use ridespec::model::{full_car::outputs, Formulation, FullCar};
//! use ridespec::road::RoadSpectrum;
//! use ridespec::spectral::ResponseSweep;
//!
//! let car = FullCar::paper_ev();
//! let formulation = Formulation::Consistent;
//! let model = car.linear_model(formulation)?;
//! let road = RoadSpectrum::paper_default(car.track_width_m())?;
//! let grid = GridSpec::default().build()?; // 2048 points, log-spaced, 0.01–200 Hz
//! let seat_acc = outputs::body_point_motion(&outputs::default_seat()).swap_remove(2);
//! assert_eq!(seat_acc.name, "seat_acc_m_s2");
//!
//! let speeds = [20.0];
//! let sweep = ResponseSweep::new(&model, formulation, &road, &grid, &speeds, &[seat_acc], None)?;
//! let psd = sweep.psd(0, 0)?; // quantity 0 at speed 0: (m/s²)²/Hz, one-sided, on the grid
//! let rms = sweep.rms()[0][0]; // m/s², √∫G df over the whole grid
//! assert_eq!(psd.len(), grid.freqs_hz().len());
//! assert!(rms > 0.1 && rms < 0.3);
//! # Ok::<(), ridespec::Error>(())
//! ```
//!
//! # A simulation
//!
//! Ten seconds at 20 m/s over a synthesised, seeded ISO 8608 class B road:
//!
//! ```
//! use ridespec::model::{full_car::outputs, Formulation, FullCar};
//! use ridespec::road::synth::{synthesize, SynthesisOptions};
//! use ridespec::road::{ClassBound, Coherence, IsoClass, RoadSpectrum, TrackPsd, DEFAULT_BAND_CPM};
//! use ridespec::sim::{default_step, Drive, RoadSampler, SpeedProfile, Stop, TimeStats};
//!
//! let car = FullCar::paper_ev();
//! let model = car.linear_model(Formulation::Consistent)?;
//! let road = RoadSpectrum::new(
//!     TrackPsd::iso8608(IsoClass::B, ClassBound::Mean),
//!     Coherence::Isotropic { track_spacing_m: car.track_width_m(), waviness: 2.0 },
//!     DEFAULT_BAND_CPM,
//! )?;
//! let profile = synthesize(&road, &SynthesisOptions::new(4000.0, 0.05, 1))?;
//!
//! let rows = outputs::body_displacements(); // heave_m, roll_rad, pitch_rad
//! let speed = SpeedProfile::Constant(20.0);
//! let h = default_step(&model, profile.dx_m, 20.0)?;
//! let sampler = RoadSampler::new(&model, &profile, true)?; // periodic: the run wraps around
//! let mut drive = Drive::new(&model, &rows, sampler, &speed, h, Stop::Duration(10.0))?;
//! let mut stats = TimeStats::new(rows.len(), h);
//! drive.run(|step| {
//!     stats.push(step.outputs); // about static equilibrium
//!     true
//! })?;
//! let heave = stats.finish()[0];
//! assert!(heave.rms > 0.0 && heave.peak >= heave.rms);
//! # Ok::<(), ridespec::Error>(())
//! ```
//!
//! [`sim::Simulator`] steps the same exact discretisation one input sample at a time, for inputs
//! that do not come from a road profile.
//!
//! The `examples/` folder of the crate holds the same four as small programs
//! (`cargo run --release -p ridespec --example paper_study`, `frf_one_car`, `psd_one_speed`,
//! `simulate_class_b`).

// Index loops read like the equations they implement; iterator chains would not.
#![allow(clippy::needless_range_loop)]

pub mod battery_test;
pub mod comfort;
pub mod conventions;
mod cpu;
pub mod description;
pub mod error;
pub mod fatigue;
pub mod frf;
pub(crate) mod linalg;
pub mod map;
pub mod modal;
pub mod model;
pub mod road;
pub mod sim;
pub mod spectral;
pub mod statics;
pub mod stats;
pub mod study;
#[cfg(test)]
mod testing;

pub use error::{Error, Result};
pub use linalg::{Matrix, C64};
