//! The model family's cost (issue 16): the paper study on the 10-DoF mounted-battery car
//! (`paper-ev-mounted`) against the same study on the 7-DoF car (`paper-ev`): 9 cases × 46
//! speeds × 2048 frequencies, the same quantities (the paper and battery-comfort index sets),
//! computation only. The target is at most 2× the 7-DoF time.
//!
//! Run both in one sitting with `cargo bench -p ridespec --bench family` and quote the ratio.

use ridespec::model::FullCar;
use ridespec::study::{PsdSpeeds, Study};

fn main() {
    divan::main();
}

/// The paper study, 7 DoF (battery a rigid point mass).
#[divan::bench(sample_count = 30)]
fn paper_study_7_dof(bencher: divan::Bencher) {
    let study = Study::paper();
    bencher.bench(|| study.run(PsdSpeeds::Report, &|_| {}).unwrap());
}

/// The paper study, 10 DoF (the battery a pack on four elastic mounts), the cases moving the
/// pack with its mounts.
#[divan::bench(sample_count = 30)]
fn paper_study_10_dof_mounted(bencher: divan::Bencher) {
    let mut study = Study::paper();
    study.vehicle = FullCar::paper_ev_mounted();
    bencher.bench(|| study.run(PsdSpeeds::Report, &|_| {}).unwrap());
}

/// The 10-DoF study also computing the pack's and the mounts' quantities (pack acceleration,
/// corners, mount deflections and forces): what a mounted-battery study reports.
#[divan::bench(sample_count = 30)]
fn paper_study_10_dof_mounted_with_pack_outputs(bencher: divan::Bencher) {
    let mut study = Study::paper();
    study.vehicle = FullCar::paper_ev_mounted();
    let names = ridespec::model::full_car::outputs::pack_quantities(&study.vehicle)
        .into_iter()
        .map(|r| r.name)
        .collect();
    study.outputs = Some(names);
    bencher.bench(|| study.run(PsdSpeeds::Report, &|_| {}).unwrap());
}
