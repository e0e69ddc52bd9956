//! A road spectrum from a measured profile: the Welch estimate of its tracks, clipped to a band.
//!
//! [`RoadSpectrum::from_profile`] is the one place that turns a [`Profile`] into the
//! [`RoadSpectrum`] a study or a simulation's spectral estimate runs on. It holds the policy every
//! front end would otherwise repeat: the segment length (the shorter of [`PROFILE_SEGMENT_M`] and a
//! quarter of the profile, so that a short profile still averages seven segments at the default
//! 50 % overlap), a linear detrend, the band the spectra are kept on, and, for a profile of one
//! track, identical left and right tracks (ρ = 1).

use super::welch::{welch, RoadPsd, WelchOptions, DEFAULT_OVERLAP};
use super::{Coherence, Profile, RoadSpectrum, TrackPsd, DEFAULT_BAND_CPM};
use crate::error::{self, Error, Result};

/// Longest Welch segment of a road spectrum from a profile, m: long enough to resolve the
/// 0.011 cycles/m edge of the default band (bins 1/409.6 = 0.0024 cycles/m apart).
pub const PROFILE_SEGMENT_M: f64 = 409.6;

/// How a road spectrum is estimated from a profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileSpectrumOptions {
    /// Welch segment length, m. `None` (the default): the shorter of [`PROFILE_SEGMENT_M`] and a
    /// quarter of the profile's length.
    pub segment_m: Option<f64>,
    /// Overlap of consecutive segments, a fraction in [0, 1). Default [`DEFAULT_OVERLAP`].
    pub overlap: f64,
    /// Spatial band `[n_min, n_max]` the road spectrum keeps, cycles/m. Default
    /// [`DEFAULT_BAND_CPM`].
    pub band_cpm: (f64, f64),
}

impl Default for ProfileSpectrumOptions {
    fn default() -> Self {
        ProfileSpectrumOptions {
            segment_m: None,
            overlap: DEFAULT_OVERLAP,
            band_cpm: DEFAULT_BAND_CPM,
        }
    }
}

impl ProfileSpectrumOptions {
    /// The segment length used on `profile`, m (see [`ProfileSpectrumOptions::segment_m`]).
    pub fn segment_m_for(&self, profile: &Profile) -> f64 {
        self.segment_m
            .unwrap_or(PROFILE_SEGMENT_M.min(profile.length_m() / 4.0))
    }

    /// The Welch options used on `profile`: its segment length, this overlap, a linear detrend.
    pub fn welch_options(&self, profile: &Profile) -> WelchOptions {
        WelchOptions {
            segment_m: self.segment_m_for(profile),
            overlap: self.overlap,
            ..WelchOptions::default()
        }
    }

    /// The Welch estimate of `profile` with these options (the band plays no part).
    ///
    /// # Errors
    /// As [`welch`]: the keys are `segment_m` and `overlap`, or the profile's own.
    pub fn estimate(&self, profile: &Profile) -> Result<RoadPsd> {
        welch(profile, &self.welch_options(profile))
    }
}

impl RoadSpectrum {
    /// The road spectrum of a measured profile, and the Welch estimate it was made from.
    ///
    /// The tracks' PSDs and their complex coherence are the estimate's on the bins inside
    /// `opts.band_cpm` ([`RoadPsd::to_road_spectrum`]). A profile of one track gives two identical
    /// tracks and [`Coherence::Identical`]; a caller that knows better replaces the coherence.
    ///
    /// # Errors
    /// The estimate's errors ([`ProfileSpectrumOptions::estimate`], keys `segment_m`, `overlap` or
    /// the profile's), then every error of the band under the key `band_cpm`: an invalid band, or
    /// fewer than two positive bins inside it.
    pub fn from_profile(
        profile: &Profile,
        opts: &ProfileSpectrumOptions,
    ) -> Result<(RoadSpectrum, RoadPsd)> {
        let est = opts.estimate(profile)?;
        let road = est.to_road_spectrum(opts.band_cpm).map_err(|e| {
            let reason = match e {
                Error::InvalidParameter { reason, .. } => reason,
                other => other.to_string(),
            };
            Error::invalid("band_cpm", reason)
        })?;
        Ok((road, est))
    }
}

impl RoadPsd {
    /// The estimate as a road spectrum: a `TrackPsd::Table` for each track and a complex
    /// `Coherence::Table` over the bins with 0 < n inside `band_cpm` (the table PSDs are zero
    /// outside their range, so the road's PSD is zero outside the band as well).
    ///
    /// `TrackPsd::Table` interpolates in log–log, which needs positive values: bins where a track's
    /// estimate is exactly zero are dropped from that track's table (interpolation then bridges
    /// them). For a single-track profile the coherence is [`Coherence::Identical`]; replace it with
    /// the model the user states.
    ///
    /// # Errors
    /// An invalid band, or fewer than two usable bins inside it.
    pub fn to_road_spectrum(&self, band_cpm: (f64, f64)) -> Result<RoadSpectrum> {
        error::band("band_cpm", band_cpm.0, band_cpm.1)?;
        let in_band: Vec<usize> = (0..self.n_cpm.len())
            .filter(|&k| self.n_cpm[k] > 0.0 && self.n_cpm[k] >= band_cpm.0)
            .filter(|&k| self.n_cpm[k] <= band_cpm.1)
            .collect();
        let table = |g: &[f64], name: &str| -> Result<TrackPsd> {
            let keep: Vec<usize> = in_band.iter().copied().filter(|&k| g[k] > 0.0).collect();
            if keep.len() < 2 {
                return Err(Error::invalid(
                    "band_cpm",
                    format!(
                        "the {name} track has {} positive PSD bins in [{}, {}] cycles/m (bin \
                         spacing {} cycles/m); at least 2 are needed: widen the band or use \
                         longer segments",
                        keep.len(),
                        band_cpm.0,
                        band_cpm.1,
                        self.dn_cpm
                    ),
                ));
            }
            Ok(TrackPsd::Table {
                n_cpm: keep.iter().map(|&k| self.n_cpm[k]).collect(),
                gd_m3: keep.iter().map(|&k| g[k]).collect(),
            })
        };
        let right = table(&self.grr_m3, "right")?;
        let left = if self.single_track {
            right.clone()
        } else {
            table(&self.gll_m3, "left")?
        };
        let coherence = if self.single_track {
            Coherence::Identical
        } else {
            Coherence::Table {
                n_cpm: in_band.iter().map(|&k| self.n_cpm[k]).collect(),
                rho: in_band.iter().map(|&k| self.coherence[k]).collect(),
            }
        };
        let road = RoadSpectrum {
            right,
            left,
            coherence,
            band_cpm,
        };
        road.validate()?;
        Ok(road)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::synth::{synthesize, SynthesisOptions};
    use crate::road::{ClassBound, IsoClass};

    #[test]
    fn to_road_spectrum_round_trips_the_estimate() {
        let road = RoadSpectrum::new(
            TrackPsd::iso8608(IsoClass::A, ClassBound::Mean),
            Coherence::Isotropic {
                track_spacing_m: 1.6,
                waviness: 2.0,
            },
            (0.011, 2.83),
        )
        .unwrap();
        let p = synthesize(&road, &SynthesisOptions::new(4_000.0, 0.25, 9)).unwrap();
        let est = welch(&p, &WelchOptions::default()).unwrap();
        let r = est.to_road_spectrum((0.02, 1.5)).unwrap();
        for k in 1..est.n_cpm.len() {
            let n = est.n_cpm[k];
            let s = r.spatial(n);
            if (0.02..=1.5).contains(&n) {
                assert!((s.rr / est.grr_m3[k] - 1.0).abs() < 1e-12);
                assert!((s.ll / est.gll_m3[k] - 1.0).abs() < 1e-12);
                let want = est.coherence[k] * (est.grr_m3[k] * est.gll_m3[k]).sqrt();
                assert!((s.lr - want).norm() < 1e-12 * s.rr);
            } else {
                assert_eq!(s.rr, 0.0);
            }
        }
        // Between bins: log–log interpolation stays between the neighbours.
        let n = 0.5 * (est.n_cpm[10] + est.n_cpm[11]);
        let g = r.right.gd(n);
        let (a, b) = (est.grr_m3[10], est.grr_m3[11]);
        assert!(g >= a.min(b) && g <= a.max(b));
        let e = est.to_road_spectrum((0.0001, 0.005)).unwrap_err();
        assert_eq!(e.key(), Some("band_cpm"));
        // A single track gives identical tracks.
        let single = Profile::single_track(0.25, p.right_m.clone()).unwrap();
        let r1 = welch(&single, &WelchOptions::default())
            .unwrap()
            .to_road_spectrum((0.02, 1.5))
            .unwrap();
        assert_eq!(r1.coherence, Coherence::Identical);
        assert_eq!(r1.left, r1.right);
    }

    /// A synthesised ISO A two-track profile of about `length_m` at dx = 0.1 m.
    fn iso_a_profile(length_m: f64, seed: u64) -> Profile {
        let road = RoadSpectrum::new(
            TrackPsd::iso8608(IsoClass::A, ClassBound::Mean),
            Coherence::Isotropic {
                track_spacing_m: 1.6,
                waviness: 2.0,
            },
            DEFAULT_BAND_CPM,
        )
        .unwrap();
        synthesize(&road, &SynthesisOptions::new(length_m, 0.1, seed)).unwrap()
    }

    #[test]
    fn segments_are_a_quarter_of_a_short_profile_and_at_most_profile_segment_m() {
        let opts = ProfileSpectrumOptions::default();
        let short = iso_a_profile(1000.0, 1);
        let (_, est) = RoadSpectrum::from_profile(&short, &opts).unwrap();
        let quarter = short.length_m() / 4.0;
        assert!(quarter < PROFILE_SEGMENT_M);
        assert_eq!(est.segment_samples, (quarter / short.dx_m).round() as usize);
        // A quarter of the profile at 50 % overlap: seven segments.
        assert_eq!(est.segments, 7);
        let long = iso_a_profile(5000.0, 2);
        let (_, est) = RoadSpectrum::from_profile(&long, &opts).unwrap();
        assert_eq!(est.segment_samples, 4096);
        assert_eq!(opts.segment_m_for(&long), PROFILE_SEGMENT_M);
        // A stated segment length is used as it is.
        let stated = ProfileSpectrumOptions {
            segment_m: Some(102.4),
            ..opts
        };
        let (_, est) = RoadSpectrum::from_profile(&long, &stated).unwrap();
        assert_eq!(est.segment_samples, 1024);
        assert_eq!(est.step_samples, 512);
    }

    #[test]
    fn the_spectrum_is_the_welch_estimate_on_the_band_and_zero_outside() {
        let p = iso_a_profile(1500.0, 3);
        let opts = ProfileSpectrumOptions {
            band_cpm: (0.02, 1.5),
            ..ProfileSpectrumOptions::default()
        };
        let (road, est) = RoadSpectrum::from_profile(&p, &opts).unwrap();
        // The estimate is Welch's own with the stated options.
        let direct = welch(
            &p,
            &WelchOptions {
                segment_m: p.length_m() / 4.0,
                ..WelchOptions::default()
            },
        )
        .unwrap();
        assert!(est == direct, "the estimate differs from Welch's");
        assert_eq!(road.band_cpm, (0.02, 1.5));
        assert!(matches!(road.coherence, Coherence::Table { .. }));
        let mut inside = 0;
        for k in 0..est.n_cpm.len() {
            let n = est.n_cpm[k];
            let s = road.spatial(n);
            if n > 0.0 && (0.02..=1.5).contains(&n) {
                inside += 1;
                assert!((s.rr / est.grr_m3[k] - 1.0).abs() < 1e-12, "bin {k}");
                assert!((s.ll / est.gll_m3[k] - 1.0).abs() < 1e-12, "bin {k}");
                let want = est.coherence[k] * (est.grr_m3[k] * est.gll_m3[k]).sqrt();
                assert!((s.lr - want).norm() < 1e-12 * s.rr, "bin {k}");
            } else {
                assert_eq!(s, crate::road::TwoTrackSpectra::ZERO, "bin {k}");
            }
        }
        assert!(inside > 100, "{inside}");
    }

    #[test]
    fn a_single_track_gives_identical_tracks_and_coherence() {
        let two = iso_a_profile(2000.0, 4);
        let single = Profile::single_track(two.dx_m, two.left_m.clone()).unwrap();
        let (road, est) =
            RoadSpectrum::from_profile(&single, &ProfileSpectrumOptions::default()).unwrap();
        assert!(est.single_track);
        assert_eq!(road.coherence, Coherence::Identical);
        assert_eq!(road.left, road.right);
        // The one track's PSD is the left track's of the two-track estimate.
        let (road2, _) =
            RoadSpectrum::from_profile(&two, &ProfileSpectrumOptions::default()).unwrap();
        assert_eq!(road.right, road2.left);
    }

    #[test]
    fn errors_name_the_option_at_fault() {
        let p = iso_a_profile(500.0, 5);
        let d = ProfileSpectrumOptions::default();
        let key = |opts: ProfileSpectrumOptions| {
            RoadSpectrum::from_profile(&p, &opts)
                .unwrap_err()
                .key()
                .map(str::to_string)
        };
        let long = ProfileSpectrumOptions {
            segment_m: Some(1000.0),
            ..d
        };
        assert_eq!(key(long).as_deref(), Some("segment_m"));
        let overlap = ProfileSpectrumOptions { overlap: 1.0, ..d };
        assert_eq!(key(overlap).as_deref(), Some("overlap"));
        for band_cpm in [(1e-4, 5e-3), (2.0, 1.0), (-1.0, 1.0)] {
            let band = ProfileSpectrumOptions { band_cpm, ..d };
            assert_eq!(key(band).as_deref(), Some("band_cpm"), "{band_cpm:?}");
        }
    }
}
