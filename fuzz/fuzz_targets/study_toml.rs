//! Feeds arbitrary bytes (as lossy UTF-8) to the study reader the CLI uses: TOML into a
//! `StudyDescription`, then `profile_source` and `resolve` through `Study::validate`, with a
//! small two-track or one-track profile handed in when the study names one. Nothing may
//! panic; a study that resolves must validate again, and its quantity names must be unique.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ridespec::description::{MeasuredProfile, StudyDescription};
use ridespec::road::Profile;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let Ok(description) = toml::from_str::<StudyDescription>(&text) else {
        return;
    };
    let source = match description.profile_source() {
        Ok(s) => s,
        Err(_) => return,
    };
    // A profile long enough for the default Welch segment.
    let n = 4096;
    let right: Vec<f64> = (0..n).map(|i| 1e-3 * (0.37 * i as f64).sin()).collect();
    let left: Vec<f64> = (0..n).map(|i| 1e-3 * (0.23 * i as f64).cos()).collect();
    let profile = match data.first() {
        Some(b) if b % 2 == 0 => Profile::single_track(0.1, right).unwrap(),
        _ => Profile::two_track(0.1, right, left).unwrap(),
    };
    let measured = MeasuredProfile {
        profile: &profile,
        name: "fuzz.erd",
    };
    let given = source.map(|_| &measured);
    if let Ok((study, _)) = description.resolve("fuzz", given) {
        study.validate().expect("a resolved study validates");
        let names = study.quantity_names().expect("a valid study names its quantities");
        let mut sorted = names.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), names.len(), "duplicate quantity names: {names:?}");
    }
});
