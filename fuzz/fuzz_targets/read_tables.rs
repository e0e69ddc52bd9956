//! Feeds arbitrary bytes (as lossy UTF-8) to the small CSV readers: the battery test profile
//! (`freq_hz,psd_g2_per_hz`) and the simulator's speed profile (`time_s,speed_mps` or
//! `distance_m,speed_mps`). Neither may panic, and what they accept must be usable: the test
//! profile interpolates and integrates over its octave bands, the speed profile reports its
//! range and advances its kinematics.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ridespec::battery_test::{octave_bands, TestProfile};
use ridespec::sim::SpeedProfile;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(t) = TestProfile::parse_csv(&text) {
        let (lo, hi) = t.range_hz();
        assert!(t.psd_at(lo).is_some() && t.psd_at(hi).is_some());
        for (a, b) in octave_bands(lo, hi) {
            let _ = t.band_mean_square(a, b);
        }
    }
    if let Ok(p) = SpeedProfile::parse_csv(&text) {
        let (v_lo, v_hi) = p.speed_range();
        assert!(v_lo <= v_hi, "{v_lo} > {v_hi}");
        let mut k = p.kinematics();
        k.advance_to(10.0);
        assert!(k.distance_m() >= 0.0, "{}", k.distance_m());
        let _ = p.time_to_distance(100.0);
    }
});
