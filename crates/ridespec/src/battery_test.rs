//! Battery vibration against a vibration test profile.
//!
//! Battery packs are qualified on shakers against a random-vibration profile: a table of
//! acceleration PSD breakpoints in g²/Hz, with log–log (straight line on log axes) interpolation
//! between them, as vibration test tables are specified. [`compare`] puts the study's battery
//! acceleration PSD next to such a profile band by band.
//!
//! Conventions:
//!
//! - `g = 9.80665 m/s²` ([`STANDARD_GRAVITY_M_S2`]); a PSD in (m/s²)²/Hz is divided by g² to give
//!   g²/Hz.
//! - In each band `[f_lo, f_hi]` the vehicle RMS is `√∫ G df` of the piecewise-linear interpolant
//!   of the vehicle PSD on its grid (the trapezoidal rule, with the band edges interpolated), the
//!   test RMS is `√∫ G df` of the profile's log–log interpolant (integrated in closed form), and
//!   `ratio = vehicle RMS / test RMS`. A ratio above 1 means the vehicle puts more vibration into
//!   the band than the test does.
//! - Bands must lie inside the table's frequency range and inside the vehicle grid: nothing is
//!   extrapolated. [`octave_bands`] gives the full octave bands inside a range.
//!
//! The project ships no standard's table; the example under `examples/battery_test/` is
//! illustrative only.

use crate::error::{Error, Result};

/// Standard gravity, m/s², for converting accelerations to g.
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

/// The header line a test-profile CSV file must start with.
pub const PROFILE_HEADER: &str = "freq_hz,psd_g2_per_hz";

/// A random-vibration test profile: PSD breakpoints, log–log interpolated.
#[derive(Debug, Clone, PartialEq)]
pub struct TestProfile {
    /// Breakpoint frequencies, Hz, strictly increasing, positive.
    pub freq_hz: Vec<f64>,
    /// Acceleration PSD at each breakpoint, g²/Hz, positive.
    pub psd_g2_per_hz: Vec<f64>,
}

/// One band of a comparison (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandRatio {
    /// Lower band edge, Hz.
    pub f_lo_hz: f64,
    /// Upper band edge, Hz.
    pub f_hi_hz: f64,
    /// Vehicle (battery) acceleration RMS in the band, g.
    pub vehicle_g_rms: f64,
    /// Test-profile RMS in the band, g.
    pub test_g_rms: f64,
    /// `vehicle_g_rms / test_g_rms`.
    pub ratio: f64,
}

impl TestProfile {
    /// Parses CSV text: the header [`PROFILE_HEADER`] on the first non-blank line, then one
    /// `freq_hz,psd_g2_per_hz` row per breakpoint (at least two). Values must be finite and
    /// positive, frequencies strictly increasing. Blank lines and a leading byte-order mark are
    /// skipped.
    ///
    /// # Errors
    ///
    /// [`Error::Parse`] with the 1-based line and column (in characters) for a missing or wrong
    /// header, a row without exactly two values, a value that is not a positive finite number, a
    /// frequency that does not increase, or fewer than two breakpoints (placed on the line
    /// after the last row).
    pub fn parse_csv(text: &str) -> Result<TestProfile> {
        use crate::error::{column_of, parse_number_at};
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l))
            .filter(|(_, l)| !l.trim().is_empty());
        let mut last_line = match lines.next() {
            Some((n, l)) if l.trim().replace(' ', "") == PROFILE_HEADER => n,
            Some((n, l)) => {
                return Err(Error::parse_at(
                    n,
                    column_of(l, l.trim_start()),
                    format!(
                        "expected the header `{PROFILE_HEADER}`, found `{}`",
                        crate::error::shorten(l.trim())
                    ),
                ))
            }
            None => {
                return Err(Error::parse_at(
                    1,
                    1,
                    format!("the table is empty: expected the header `{PROFILE_HEADER}`"),
                ))
            }
        };
        let (mut freq_hz, mut psd_g2_per_hz) = (Vec::new(), Vec::new());
        for (n, l) in lines {
            last_line = n;
            let fields: Vec<&str> = l.split(',').map(str::trim).collect();
            if fields.len() != 2 {
                let at = fields
                    .get(2)
                    .map_or(l.chars().count() + 1, |f| column_of(l, f));
                return Err(Error::parse_at(
                    n,
                    at,
                    format!(
                        "expected 2 values (freq_hz,psd_g2_per_hz), found {}",
                        fields.len()
                    ),
                ));
            }
            let value = |s: &str, what: &str| -> Result<f64> {
                let at = column_of(l, s);
                let v = parse_number_at(s, n, at, what)?;
                if v > 0.0 {
                    Ok(v)
                } else {
                    Err(Error::parse_at(
                        n,
                        at,
                        format!("{what} must be positive, got {s}"),
                    ))
                }
            };
            let f = value(fields[0], "freq_hz")?;
            let g = value(fields[1], "psd_g2_per_hz")?;
            if let Some(&prev) = freq_hz.last() {
                if f <= prev {
                    return Err(Error::parse_at(
                        n,
                        column_of(l, fields[0]),
                        format!("frequencies must increase: {f} Hz follows {prev} Hz"),
                    ));
                }
            }
            freq_hz.push(f);
            psd_g2_per_hz.push(g);
        }
        if freq_hz.len() < 2 {
            return Err(Error::parse_at(
                last_line + 1,
                1,
                format!("need at least 2 breakpoints, found {}", freq_hz.len()),
            ));
        }
        Ok(TestProfile {
            freq_hz,
            psd_g2_per_hz,
        })
    }

    /// The table's frequency range `(first, last)`, Hz.
    ///
    /// # Panics
    ///
    /// When the table has no breakpoints (a table from [`TestProfile::parse_csv`] has at least
    /// two).
    pub fn range_hz(&self) -> (f64, f64) {
        (self.freq_hz[0], self.freq_hz[self.freq_hz.len() - 1])
    }

    /// Log–log interpolated PSD at `f_hz`, g²/Hz; `None` outside the table's range.
    ///
    /// # Panics
    ///
    /// When the table has no breakpoints, or one and `f_hz` equals it.
    pub fn psd_at(&self, f_hz: f64) -> Option<f64> {
        let (lo, hi) = self.range_hz();
        if !(f_hz >= lo && f_hz <= hi) {
            return None;
        }
        let i = self.segment(f_hz);
        let (f1, g1, s) = self.segment_law(i);
        Some(g1 * (f_hz / f1).powf(s))
    }

    /// Index `i` of the segment `[f_i, f_{i+1}]` holding `f` (clamped to the table).
    fn segment(&self, f: f64) -> usize {
        let k = self.freq_hz.partition_point(|&x| x <= f);
        k.clamp(1, self.freq_hz.len() - 1) - 1
    }

    /// `(f_i, G_i, slope)` of segment `i`: `G = G_i (f/f_i)^slope`.
    fn segment_law(&self, i: usize) -> (f64, f64, f64) {
        let (f1, f2) = (self.freq_hz[i], self.freq_hz[i + 1]);
        let (g1, g2) = (self.psd_g2_per_hz[i], self.psd_g2_per_hz[i + 1]);
        (f1, g1, (g2 / g1).ln() / (f2 / f1).ln())
    }

    /// `∫_lo^hi G df` of the log–log interpolant, g², in closed form per segment.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`band_hz`) when `[lo, hi]` is not a valid band or does not
    /// lie inside the table's range: nothing is extrapolated.
    ///
    /// # Panics
    ///
    /// When the table has no breakpoints.
    pub fn band_mean_square(&self, lo: f64, hi: f64) -> Result<f64> {
        let (a, b) = self.range_hz();
        crate::error::band("band_hz", lo, hi)?;
        if lo < a || hi > b {
            return Err(Error::invalid(
                "band_hz",
                format!("[{lo}, {hi}] Hz is outside the test table's range [{a}, {b}] Hz"),
            ));
        }
        let mut total = 0.0;
        for i in 0..self.freq_hz.len() - 1 {
            let (x0, x1) = (self.freq_hz[i].max(lo), self.freq_hz[i + 1].min(hi));
            if x1 <= x0 {
                continue;
            }
            let (f1, g1, s) = self.segment_law(i);
            // ∫ G_i (f/f_i)^s df = G_i f_i/(s+1)·[(x/f_i)^{s+1}] (or G_i f_i ln(x1/x0) at s = −1).
            total += if (s + 1.0).abs() < 1e-12 {
                g1 * f1 * (x1 / x0).ln()
            } else {
                g1 * f1 / (s + 1.0) * ((x1 / f1).powf(s + 1.0) - (x0 / f1).powf(s + 1.0))
            };
        }
        Ok(total)
    }
}

/// Full octave bands inside `[lo, hi]` Hz: exact base-2 centres `f_c = 1000·2^k` Hz (IEC 61260
/// base-2; nominally …, 1, 2, 4, 8, 16, 31.5, 63, 125, … Hz) with edges `f_c·2^{∓1/2}`, keeping
/// the bands whose both edges lie in the range. Empty for an empty or invalid range.
pub fn octave_bands(lo: f64, hi: f64) -> Vec<(f64, f64)> {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Vec::new();
    }
    let half = std::f64::consts::SQRT_2;
    // Smallest k with the lower edge ≥ lo (a relative slack keeps an exact edge in).
    let k0 = ((lo * half / 1000.0).log2() - 1e-9).ceil() as i32;
    let mut bands = Vec::new();
    for k in k0.. {
        let fc = 1000.0 * 2f64.powi(k);
        let (a, b) = (fc / half, fc * half);
        if b > hi * (1.0 + 1e-12) {
            break;
        }
        if a >= lo * (1.0 - 1e-12) {
            bands.push((a, b));
        }
    }
    bands
}

/// `∫_lo^hi G df` of the piecewise-linear interpolant of `psd` on the grid `freqs_hz` (the
/// trapezoidal rule with the band edges interpolated).
///
/// # Errors
///
/// [`Error::Length`] when `psd` and `freqs_hz` differ in length; [`Error::InvalidParameter`]
/// when the grid is empty or `[lo, hi]` is not a valid band inside the grid.
pub fn grid_band_mean_square(freqs_hz: &[f64], psd: &[f64], lo: f64, hi: f64) -> Result<f64> {
    if freqs_hz.len() != psd.len() {
        return Err(Error::Length {
            what: "vehicle PSD".into(),
            expected: freqs_hz.len(),
            found: psd.len(),
        });
    }
    crate::error::band("band_hz", lo, hi)?;
    let (Some(&a), Some(&b)) = (freqs_hz.first(), freqs_hz.last()) else {
        return Err(Error::invalid("freqs_hz", "the grid is empty"));
    };
    if lo < a || hi > b {
        return Err(Error::invalid(
            "band_hz",
            format!("[{lo}, {hi}] Hz is outside the frequency grid [{a}, {b}] Hz"),
        ));
    }
    let lerp = |k: usize, x: f64| -> f64 {
        let t = (x - freqs_hz[k]) / (freqs_hz[k + 1] - freqs_hz[k]);
        psd[k] + t * (psd[k + 1] - psd[k])
    };
    let mut total = 0.0;
    for k in 0..freqs_hz.len() - 1 {
        let (x0, x1) = (freqs_hz[k].max(lo), freqs_hz[k + 1].min(hi));
        if x1 <= x0 {
            continue;
        }
        total += 0.5 * (x1 - x0) * (lerp(k, x0) + lerp(k, x1));
    }
    Ok(total)
}

/// Compares a battery acceleration PSD (m²/s⁴/Hz on `freqs_hz`) with `profile` in each band.
/// See the module docs for the definitions.
///
/// # Errors
///
/// As [`grid_band_mean_square`] and [`TestProfile::band_mean_square`]: every band must lie
/// inside both the grid and the table's range, and the PSD must have one value per frequency.
///
/// # Panics
///
/// When `profile` has no breakpoints.
pub fn compare(
    profile: &TestProfile,
    freqs_hz: &[f64],
    battery_acc_psd_m2_s4_per_hz: &[f64],
    bands: &[(f64, f64)],
) -> Result<Vec<BandRatio>> {
    let g2 = STANDARD_GRAVITY_M_S2 * STANDARD_GRAVITY_M_S2;
    bands
        .iter()
        .map(|&(lo, hi)| {
            let vehicle =
                grid_band_mean_square(freqs_hz, battery_acc_psd_m2_s4_per_hz, lo, hi)? / g2;
            let test = profile.band_mean_square(lo, hi)?;
            let (vehicle_g_rms, test_g_rms) = (vehicle.max(0.0).sqrt(), test.sqrt());
            Ok(BandRatio {
                f_lo_hz: lo,
                f_hi_hz: hi,
                vehicle_g_rms,
                test_g_rms,
                ratio: vehicle_g_rms / test_g_rms,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> TestProfile {
        TestProfile::parse_csv("freq_hz,psd_g2_per_hz\n5,0.01\n20,0.04\n100,0.04\n200,0.01\n")
            .unwrap()
    }

    fn parse_line(text: &str) -> usize {
        match TestProfile::parse_csv(text).unwrap_err() {
            Error::Parse { line, .. } => line,
            e => panic!("not a parse error: {e}"),
        }
    }

    #[test]
    fn parse_errors_name_the_line() {
        assert_eq!(parse_line("f,g\n5,0.01\n10,0.02\n"), 1);
        assert_eq!(parse_line("\nfreq_hz,psd_g2_per_hz\n5,0.01\n10,x\n"), 4);
        assert_eq!(parse_line("freq_hz,psd_g2_per_hz\n5,0.01\n10,-0.02\n"), 3);
        assert_eq!(parse_line("freq_hz,psd_g2_per_hz\n0,0.01\n10,0.02\n"), 2);
        assert_eq!(parse_line("freq_hz,psd_g2_per_hz\n5,0.01\n5,0.02\n"), 3);
        assert_eq!(parse_line("freq_hz,psd_g2_per_hz\n5,0.01,1\n10,0.02\n"), 2);
        // A one-row table is placed after its row, not on line 0.
        assert_eq!(parse_line("freq_hz,psd_g2_per_hz\n5,0.01\n"), 3);
        assert_eq!(parse_line(""), 1);
        // Columns, in characters.
        match TestProfile::parse_csv("freq_hz,psd_g2_per_hz\n5,0.01\n10, -0.02\n").unwrap_err() {
            Error::Parse { line, column, .. } => assert_eq!((line, column), (3, 5)),
            e => panic!("not a parse error: {e}"),
        }
        let e = TestProfile::parse_csv("freq_hz,psd_g2_per_hz\n5,0.01\n4,0.02\n").unwrap_err();
        assert!(e.to_string().starts_with("line 3, column 1:"), "{e}");
        // CRLF, spaces and blank lines are fine.
        let t =
            TestProfile::parse_csv("freq_hz, psd_g2_per_hz\r\n5, 0.01\r\n\r\n10,0.02\r\n").unwrap();
        assert_eq!(t.freq_hz, vec![5.0, 10.0]);
    }

    #[test]
    fn interpolation_is_exact_at_breakpoints_and_on_a_power_law() {
        let t = table();
        for (f, g) in t.freq_hz.iter().zip(&t.psd_g2_per_hz) {
            let got = t.psd_at(*f).unwrap();
            assert!((got - g).abs() <= 1e-14 * g, "{f}: {got} vs {g}");
        }
        assert!(t.psd_at(4.99).is_none() && t.psd_at(200.01).is_none());
        // 5 → 20 Hz is G = 0.01 (f/5)¹: a straight line on log axes.
        for f in [6.0, 7.5, 13.0, 19.9] {
            let want = 0.01 * f / 5.0;
            assert!((t.psd_at(f).unwrap() - want).abs() <= 1e-14);
        }
        // 100 → 200 Hz: G = 0.04 (f/100)⁻², ∫ = 0.04·100·(1 − 100/f)… in closed form.
        let ms = t.band_mean_square(120.0, 180.0).unwrap();
        let want = 0.04 * 100.0 * 100.0 * (1.0 / 120.0 - 1.0 / 180.0);
        assert!((ms - want).abs() <= 1e-12 * want, "{ms} vs {want}");
        // The s = −1 segment integrates to G f ln(b/a).
        let t = TestProfile::parse_csv("freq_hz,psd_g2_per_hz\n10,0.1\n40,0.025\n").unwrap();
        let ms = t.band_mean_square(10.0, 40.0).unwrap();
        assert!((ms - 1.0 * 4f64.ln()).abs() <= 1e-12);
        // Across breakpoints the integral is additive.
        let t = table();
        let whole = t.band_mean_square(5.0, 200.0).unwrap();
        let parts: f64 = [(5.0, 20.0), (20.0, 100.0), (100.0, 200.0)]
            .iter()
            .map(|&(a, b)| t.band_mean_square(a, b).unwrap())
            .sum();
        assert!((whole - parts).abs() <= 1e-12 * whole);
        assert!(t.band_mean_square(4.0, 10.0).is_err());
    }

    #[test]
    fn band_rms_of_a_flat_psd_is_sqrt_g_df() {
        let g_test = 0.02;
        let t = TestProfile::parse_csv(&format!(
            "freq_hz,psd_g2_per_hz\n1,{g_test}\n500,{g_test}\n"
        ))
        .unwrap();
        // A flat vehicle PSD of 0.5 g²/Hz on an uneven grid.
        let freqs: Vec<f64> = (0..300).map(|k| 0.5 * 1.02f64.powi(k)).collect();
        let g_vehicle = 0.5;
        let psd = vec![g_vehicle * STANDARD_GRAVITY_M_S2.powi(2); freqs.len()];
        let bands = octave_bands(1.0, 150.0);
        assert_eq!(bands.len(), 6, "{bands:?}");
        let r = compare(&t, &freqs, &psd, &bands).unwrap();
        for b in &r {
            let df = b.f_hi_hz - b.f_lo_hz;
            assert!((b.vehicle_g_rms - (g_vehicle * df).sqrt()).abs() <= 1e-12 * b.vehicle_g_rms);
            assert!((b.test_g_rms - (g_test * df).sqrt()).abs() <= 1e-12 * b.test_g_rms);
            assert!((b.ratio - 5.0).abs() <= 1e-12);
        }
        // Octave bands: each twice the one below, edges in the range.
        for w in bands.windows(2) {
            assert!((w[1].0 - w[0].1).abs() < 1e-12 && (w[1].1 / w[0].1 - 2.0).abs() < 1e-12);
        }
        assert!(bands[0].0 >= 1.0 && bands[5].1 <= 150.0);
        // Bands outside the grid or the table are errors, not extrapolation.
        assert!(compare(&t, &freqs, &psd, &[(0.3, 0.6)]).is_err());
        assert!(compare(&t, &freqs, &psd, &[(400.0, 600.0)]).is_err());
    }
}
