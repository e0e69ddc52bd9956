//! Feeds arbitrary bytes to the command line's own readers, compiled in unchanged from
//! `crates/ridespec-cli/src` (as the Python package compiles them): the UTF-8 check, the study
//! and vehicle readers with their TOML error locator, and the map's speed tables
//! (`speed_mps,weight` histograms and `time_s,speed_mps` drive cycles). None may panic, and
//! every error must be located, `FILE:LINE:COL: …` (a study's error about the profile it names
//! is placed at `road.profile`).
#![no_main]
#![allow(dead_code, unused_imports)]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

#[path = "../../crates/ridespec-cli/src/config.rs"]
mod config;
#[path = "../../crates/ridespec-cli/src/error.rs"]
mod error;
#[path = "../../crates/ridespec-cli/src/family_file.rs"]
mod family_file;
#[path = "../../crates/ridespec-cli/src/road_file.rs"]
mod road_file;
#[path = "../../crates/ridespec-cli/src/speed_csv.rs"]
mod speed_csv;

/// Whether `message` starts `FILE:LINE:COL: ` for `file`.
fn located_in(message: &str, file: &Path) -> bool {
    let Some(rest) = message.strip_prefix(&format!("{}:", file.display())) else {
        return false;
    };
    let mut parts = rest.splitn(3, ':');
    let digits =
        |s: Option<&str>| s.is_some_and(|s| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()));
    digits(parts.next()) && digits(parts.next()) && parts.next().is_some_and(|r| r.starts_with(' '))
}

fuzz_target!(|data: &[u8]| {
    // A folder that does not exist: a profile the study names is not found.
    let path = Path::new("/nonexistent-ridespec-fuzz/in.toml");
    let text = match config::utf8(path, data.to_vec()) {
        Ok(t) => t,
        Err(e) => {
            assert!(located_in(&e.0, path), "unlocated: {}", e.0);
            String::from_utf8_lossy(data).into_owned()
        }
    };
    if let Err(e) = config::study_from_str(path, &text) {
        assert!(
            located_in(&e.0, path) || e.0.contains("`road.profile`"),
            "unlocated study error: {}",
            e.0
        );
    }
    if let Err(e) = config::vehicle_from_str(path, &text) {
        assert!(located_in(&e.0, path), "unlocated vehicle error: {}", e.0);
    }
    let csv = Path::new("/nonexistent-ridespec-fuzz/speeds.csv");
    for header in [speed_csv::HISTOGRAM_HEADER, speed_csv::DRIVE_CYCLE_HEADER] {
        // The bytes as they are, and their rows under the right header, so that rows are read.
        let body = text.split_once('\n').map_or("", |(_, b)| b);
        for t in [text.clone(), format!("{}\n{body}", header.join(","))] {
            match speed_csv::parse(csv, &t, header) {
                Ok(table) => {
                    assert_eq!(table.x.len(), table.y.len());
                    if !table.x.is_empty() {
                        let e = table.error_at(table.x.len() - 1, 1, "m");
                        assert!(located_in(&e.0, csv), "{}", e.0);
                    }
                }
                Err(e) => assert!(located_in(&e.0, csv), "unlocated table error: {}", e.0),
            }
        }
    }
});
