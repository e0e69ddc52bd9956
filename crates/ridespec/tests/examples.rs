//! The example programs say what they compute; these tests hold them to it. `cargo test` also
//! builds every program in `examples/`, so an example that no longer compiles fails the suite.
//!
//! `psd_one_speed` is included here as it is, and its RMS is compared with the paper study's
//! (`Study::run`, the numbers `ridespec study paper` writes to rms.csv) for case 1, the car the
//! example uses.

#[allow(dead_code)] // the example's `main` and the fields only `main` reads
#[path = "../examples/psd_one_speed.rs"]
mod psd_one_speed;

use ridespec::spectral::{rms, trapezoid_weights};
use ridespec::study::{PsdSpeeds, Study};

#[test]
fn psd_one_speed_gives_the_paper_study_rms_of_case_1() {
    let study = Study::paper()
        .run(PsdSpeeds::Report, &|_| {})
        .expect("the paper study runs");
    for (name, speed_mps) in [
        ("seat_acc_m_s2", 20.0),
        ("seat_acc_m_s2", 3.0),
        ("heave_m", 20.0),
        ("pitch_rad", 40.0),
    ] {
        let column = study.column(name).expect("a quantity of the paper study");
        let speed = study
            .speeds_mps
            .iter()
            .position(|&v| v == speed_mps)
            .expect("a speed of the paper study");
        let expected = study.cases[0].rms[speed][column];

        let got = psd_one_speed::psd_one_speed(name, speed_mps).expect("a catalogue quantity");
        assert!(
            (got.rms - expected).abs() <= 1e-12 * expected,
            "{name} at {speed_mps} m/s: example {} against study {expected}",
            got.rms
        );
        // Its RMS is the integral of the PSD it writes.
        let integral = rms(&got.psd, &trapezoid_weights(&got.freqs_hz, None));
        assert!(
            (integral - got.rms).abs() <= 1e-9 * got.rms,
            "{name} at {speed_mps} m/s: ∫PSD df = {integral}² against RMS {}",
            got.rms
        );
    }
    // The value the example's documentation quotes.
    let seat = psd_one_speed::psd_one_speed("seat_acc_m_s2", 20.0).unwrap();
    assert!((seat.rms - 0.182702).abs() < 5e-7, "{}", seat.rms);
}

#[test]
fn psd_one_speed_names_the_known_quantities_for_an_unknown_one() {
    let Err(e) = psd_one_speed::psd_one_speed("seat_jerk", 20.0) else {
        panic!("an unknown quantity is an error");
    };
    let message = e.to_string();
    assert!(
        message.contains("seat_jerk") && message.contains("seat_acc_m_s2"),
        "{message}"
    );
}
