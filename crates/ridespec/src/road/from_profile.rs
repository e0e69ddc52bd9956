//! A road spectrum from a profile: the spectral estimate of its tracks, on a band.
//!
//! [`RoadSpectrum::from_profile`] is the one place that turns a [`Profile`] into the
//! [`RoadSpectrum`] a study or a simulation's spectral estimate runs on. It holds the policy every
//! front end would otherwise repeat: the estimator (by default the smoothed periodogram of
//! [`super::smoothed`], unbiased for steep spectra down to the band's lower edge; Welch on
//! request, with segments of the shorter of [`PROFILE_SEGMENT_M`] and a quarter of the profile),
//! the band the spectra are kept on, and, for a profile of one track, identical left and right
//! tracks (ρ = 1). [`RoadPsd::coverage`] says how much of the band the estimate resolves.

use super::iso8608::{fit_iso8608, IsoFitOptions, ISO_N0_CPM};
use super::smoothed::{smoothed_periodogram, SmoothedOptions};
use super::welch::{welch, Estimator, RoadPsd, WelchOptions, DEFAULT_OVERLAP};
use super::{Coherence, Profile, RoadSpectrum, TrackPsd, DEFAULT_BAND_CPM};
use crate::error::{self, Error, Result};

/// Which estimator turns a profile into a road spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ProfileEstimator {
    /// The whole-profile tapered periodogram smoothed over constant relative bandwidth
    /// ([`super::smoothed`]). Default.
    #[default]
    SmoothedPeriodogram,
    /// Welch's method with [`ProfileSpectrumOptions::segment_m`] and
    /// [`ProfileSpectrumOptions::overlap`] ([`super::welch`]).
    Welch,
}

/// Longest Welch segment of a road spectrum from a profile, m: long enough to resolve the
/// 0.011 cycles/m edge of the default band (bins 1/409.6 = 0.0024 cycles/m apart).
pub const PROFILE_SEGMENT_M: f64 = 409.6;

/// How a road spectrum is estimated from a profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileSpectrumOptions {
    /// The estimator. Default the smoothed periodogram.
    pub estimator: ProfileEstimator,
    /// The smoothed periodogram's options (used when `estimator` is that).
    pub smoothing: SmoothedOptions,
    /// Welch segment length, m. `None` (the default): the shorter of [`PROFILE_SEGMENT_M`] and a
    /// quarter of the profile's length. Used by [`ProfileEstimator::Welch`] only.
    pub segment_m: Option<f64>,
    /// Overlap of consecutive Welch segments, a fraction in [0, 1). Default
    /// [`DEFAULT_OVERLAP`]. Used by [`ProfileEstimator::Welch`] only.
    pub overlap: f64,
    /// Spatial band `[n_min, n_max]` the road spectrum keeps, cycles/m. Default
    /// [`DEFAULT_BAND_CPM`].
    pub band_cpm: (f64, f64),
}

impl Default for ProfileSpectrumOptions {
    fn default() -> Self {
        ProfileSpectrumOptions {
            estimator: ProfileEstimator::default(),
            smoothing: SmoothedOptions::default(),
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

    /// The estimate of `profile` with these options: the smoothed periodogram over `band_cpm`,
    /// or Welch's (where the band plays no part).
    ///
    /// # Errors
    /// As [`smoothed_periodogram`] (keys `taper_fraction`, `bands_per_octave`, `min_bins`,
    /// `min_cycles`, `band_cpm`) or [`welch`] (`segment_m`, `overlap`), or the profile's own.
    pub fn estimate(&self, profile: &Profile) -> Result<RoadPsd> {
        match self.estimator {
            ProfileEstimator::SmoothedPeriodogram => {
                smoothed_periodogram(profile, self.band_cpm, &self.smoothing)
            }
            ProfileEstimator::Welch => welch(profile, &self.welch_options(profile)),
        }
    }
}

impl RoadSpectrum {
    /// The road spectrum of a profile, and the estimate it was made from.
    ///
    /// The tracks' PSDs and their complex coherence are the estimate's on the points inside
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

/// How much of a band a profile's estimate resolves ([`RoadPsd::coverage`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Coverage {
    /// The band, cycles/m.
    pub band_cpm: (f64, f64),
    /// The lowest spatial frequency the road spectrum carries, cycles/m; it is zero below.
    pub lowest_resolved_cpm: f64,
    /// Waviness of the power law fitted to the estimate over the resolved part of the band
    /// (2 when no fit can be made).
    pub fitted_waviness: f64,
    /// Share of the fitted power law's variance over the band that lies below
    /// `lowest_resolved_cpm`: what the road spectrum lacks.
    pub unresolved_fraction: f64,
}

impl Coverage {
    /// Whether the estimate starts above the band's lower edge.
    pub fn is_short(&self) -> bool {
        self.lowest_resolved_cpm > self.band_cpm.0 * (1.0 + 1e-9)
    }

    /// A warning for the user when the estimate does not reach the band's lower edge.
    pub fn warning(&self) -> Option<String> {
        self.is_short().then(|| {
            format!(
                "the profile's spectrum is resolved from {:.4} cycles/m (wavelengths up to \
                 {:.0} m), above the band's lower edge {} cycles/m; the power law fitted to it \
                 (w = {:.2}) puts {:.1} % of the band's variance below {:.4} cycles/m, which the \
                 road spectrum lacks. Use a longer profile or raise the band's lower edge.",
                self.lowest_resolved_cpm,
                1.0 / self.lowest_resolved_cpm,
                self.band_cpm.0,
                self.fitted_waviness,
                100.0 * self.unresolved_fraction,
                self.lowest_resolved_cpm
            )
        })
    }
}

/// What a profile's spectral estimate is, for a summary file: the estimator and its parameters,
/// its resolution, the coverage of the band and each band's width and degrees of freedom.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EstimateSummary {
    /// The estimator and its parameters.
    pub estimator: Estimator,
    /// The estimator in words.
    pub description: String,
    /// Bin spacing of the underlying transform, cycles/m: `1/(N·dx)` for the whole-profile
    /// periodogram, `1/(M·dx)` for a Welch segment.
    pub bin_spacing_cpm: f64,
    /// The coverage of the band.
    pub coverage: Coverage,
    /// Smallest degrees of freedom of a point inside the band.
    pub min_dof: f64,
    /// Per point inside the band: its centre, edges (the resolution there), bins and degrees of
    /// freedom (for Welch, each bin).
    pub bands: Vec<BandSummary>,
}

/// One point of an [`EstimateSummary`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BandSummary {
    /// Centre, cycles/m.
    pub n_cpm: f64,
    /// Lower edge, cycles/m.
    pub lo_cpm: f64,
    /// Upper edge, cycles/m.
    pub hi_cpm: f64,
    /// Bins averaged.
    pub bins: usize,
    /// Degrees of freedom of each auto-spectrum value.
    pub dof: f64,
}

/// `∫_a^b (n/n0)^−w dn` up to a common factor.
fn power_law_integral(a: f64, b: f64, w: f64) -> f64 {
    if (w - 1.0).abs() < 1e-9 {
        (b / a).ln()
    } else {
        let e = 1.0 - w;
        ((b / ISO_N0_CPM).powf(e) - (a / ISO_N0_CPM).powf(e)) / e
    }
}

impl RoadPsd {
    /// The summary of this estimate on `band_cpm` ([`EstimateSummary`]).
    pub fn summary(&self, band_cpm: (f64, f64)) -> EstimateSummary {
        let bands: Vec<BandSummary> = self
            .n_cpm
            .iter()
            .zip(&self.bands)
            .filter(|(&n, _)| n > 0.0 && n >= band_cpm.0 && n <= band_cpm.1)
            .map(|(&n, b)| BandSummary {
                n_cpm: n,
                lo_cpm: b.lo_cpm,
                hi_cpm: b.hi_cpm,
                bins: b.bins,
                dof: b.dof,
            })
            .collect();
        EstimateSummary {
            estimator: self.estimator,
            description: self.estimator.describe(),
            bin_spacing_cpm: self.dn_cpm,
            coverage: self.coverage(band_cpm),
            min_dof: bands.iter().map(|b| b.dof).fold(f64::INFINITY, f64::min),
            bands,
        }
    }

    /// How much of `band_cpm` this estimate carries into a road spectrum: the lowest resolved
    /// frequency ([`RoadPsd::lowest_resolved_cpm`]; for Welch its first bin inside the band) and
    /// the share of the variance of a power law fitted to the estimate over the resolved part of
    /// the band ([`fit_iso8608`], one point per estimate point) that lies below it.
    pub fn coverage(&self, band_cpm: (f64, f64)) -> Coverage {
        let lowest = match self.estimator {
            Estimator::SmoothedPeriodogram(_) => self.lowest_resolved_cpm.max(band_cpm.0),
            Estimator::Welch { .. } => self
                .n_cpm
                .iter()
                .copied()
                .find(|&n| n > 0.0 && n >= band_cpm.0)
                .unwrap_or(band_cpm.1),
        };
        let fit_band = (lowest, band_cpm.1);
        let w = (lowest < band_cpm.1)
            .then(|| {
                let opts = IsoFitOptions {
                    band_cpm: fit_band,
                    bands_per_octave: 0,
                };
                fit_iso8608(&self.n_cpm, &self.grr_m3, &opts).ok()
            })
            .flatten()
            .map_or(2.0, |f| f.waviness)
            .clamp(0.1, 10.0);
        let (lo, hi) = band_cpm;
        let total = power_law_integral(lo.max(1e-12), hi, w);
        let below = power_law_integral(lo.max(1e-12), lowest.min(hi), w);
        Coverage {
            band_cpm,
            lowest_resolved_cpm: lowest,
            fitted_waviness: w,
            unresolved_fraction: if total > 0.0 {
                (below / total).clamp(0.0, 1.0)
            } else {
                0.0
            },
        }
    }

    /// The estimate as a road spectrum: a `TrackPsd::Table` for each track and a complex
    /// `Coherence::Table` over the points with 0 < n inside `band_cpm` (the table PSDs are zero
    /// outside their range, so the road's PSD is zero outside the band as well). A smoothed
    /// periodogram's table also has its two ends, the lowest resolved frequency and the top of
    /// its last band, continued from the end bands with the n⁻² reference
    /// ([`super::smoothed`]).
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
            let mut n_cpm: Vec<f64> = keep.iter().map(|&k| self.n_cpm[k]).collect();
            let mut gd_m3: Vec<f64> = keep.iter().map(|&k| g[k]).collect();
            if let Estimator::SmoothedPeriodogram(_) = self.estimator {
                let (first, last) = (keep[0], keep[keep.len() - 1]);
                let lo = self.bands[first].lo_cpm.max(band_cpm.0);
                let hi = self.bands[last].hi_cpm.min(band_cpm.1);
                if lo < n_cpm[0] {
                    n_cpm.insert(0, lo);
                    gd_m3.insert(0, g[first] * (lo / self.n_cpm[first]).powi(-2));
                }
                if hi > n_cpm[n_cpm.len() - 1] {
                    n_cpm.push(hi);
                    gd_m3.push(g[last] * (hi / self.n_cpm[last]).powi(-2));
                }
            }
            Ok(TrackPsd::Table { n_cpm, gd_m3 })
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
        let opts = ProfileSpectrumOptions {
            estimator: ProfileEstimator::Welch,
            ..ProfileSpectrumOptions::default()
        };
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
            estimator: ProfileEstimator::Welch,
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
        let d = ProfileSpectrumOptions {
            estimator: ProfileEstimator::Welch,
            ..ProfileSpectrumOptions::default()
        };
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
