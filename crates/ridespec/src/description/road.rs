//! A road as a user describes it: an ISO 8608 class, a power law in cycles/m or in rad/m, or a
//! measured profile; the spatial band and the left/right coherence.

use super::reason_of;
use crate::error::{Error, Result};
use crate::road::io::ChannelOrder;
use crate::road::iso8608::ISO_N0_CPM;
use crate::road::smoothed::SmoothedOptions;
use crate::road::welch::RoadPsd;
use crate::road::{
    ClassBound, Coherence, IsoClass, Profile, ProfileEstimator, ProfileSpectrumOptions,
    RoadSpectrum, TrackPsd, DEFAULT_BAND_CPM,
};

/// The `[road]` table of a study. At most one of `iso8608_class`, `gd_n0_m3` and
/// `phi_omega0_m3`, or a measured `profile`; with none of them the road is ISO 8608 class A.
/// Both tracks get the same PSD.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(expecting = "a `[road]` table of road parameters", deny_unknown_fields)]
pub struct RoadDescription {
    /// ISO 8608 class, `A` … `H`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iso8608_class: Option<String>,
    /// Which value of the class's range (default the mean).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bound: Option<ClassBound>,
    /// Power law `Gd(n0)`, m³ (cycles/m form).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gd_n0_m3: Option<f64>,
    /// Reference spatial frequency of `gd_n0_m3`, cycles/m (default 0.1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n0_cpm: Option<f64>,
    /// Power law `Φ(Ω0)`, m³ (angular form).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub phi_omega0_m3: Option<f64>,
    /// Reference angular spatial frequency of `phi_omega0_m3`, rad/m (default 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub omega0_rad_per_m: Option<f64>,
    /// Waviness w of a power law (default 2; an ISO class has w = 2).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub waviness: Option<f64>,
    /// Spatial band `[n_min, n_max]`, cycles/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub band_cpm: Option<[f64; 2]>,
    /// Left/right coherence (default isotropic; required for a profile of one track, refused
    /// for a profile of two).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coherence: Option<CoherenceDescription>,
    /// Track spacing of the isotropic coherence, m (default the vehicle's track width).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub track_spacing_m: Option<f64>,
    /// Waviness of the isotropic coherence (default the PSD's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coherence_waviness: Option<f64>,
    /// A measured profile (ERD or CSV) the road's spectra are estimated from, as the user names
    /// it; the caller resolves and loads it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<String>,
    /// How a profile's spectra are estimated: `periodogram` (the default: the whole-profile
    /// tapered periodogram smoothed over constant relative bandwidth) or `welch`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub estimator: Option<String>,
    /// Smoothing bands per octave of the periodogram estimate (default 12).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bands_per_octave: Option<f64>,
    /// Fraction of the profile the periodogram's Tukey taper covers, half at each end (default
    /// 0.1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub taper_fraction: Option<f64>,
    /// Welch segment length for a profile, m (with `estimator = "welch"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub segment_m: Option<f64>,
    /// Welch segment overlap for a profile, a fraction in [0, 1) (with `estimator = "welch"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub overlap: Option<f64>,
    /// Channel order of an ERD profile whose labels do not name the sides: `left-right`
    /// (the default) or `right-left`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub channels: Option<String>,
}

/// The left/right coherence as written: a model's name (`independent`, `identical`,
/// `isotropic`) or a constant ρ in [−1, 1].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    untagged,
    expecting = "a coherence: `independent`, `identical`, `isotropic` or a number in [−1, 1]"
)]
pub enum CoherenceDescription {
    /// A coherence model by name.
    Named(String),
    /// A constant real coherence.
    Constant(f64),
}

/// The profile file a road description names, for the caller to load.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ProfileSource<'a> {
    /// The file as the description names it (`road.profile`).
    pub file: &'a str,
    /// How to read the channels of an ERD file whose labels do not say (`road.channels`).
    pub channels: ChannelOrder,
}

/// A profile the caller loaded for a road description.
#[derive(Debug, Clone, Copy)]
pub struct MeasuredProfile<'a> {
    /// The profile.
    pub profile: &'a Profile,
    /// How error messages name it (usually its path).
    pub name: &'a str,
}

impl RoadDescription {
    /// The profile file this road is measured on, if it names one, with its channel order.
    ///
    /// # Errors
    /// `road.profile` when a formula key is given too; `road.channels` for an unknown order.
    pub fn profile_source(&self) -> Result<Option<ProfileSource<'_>>> {
        let Some(file) = &self.profile else {
            return Ok(None);
        };
        let channels = self.checked_channels()?;
        Ok(Some(ProfileSource { file, channels }))
    }

    /// The checks of a measured road made before its profile is needed.
    fn checked_channels(&self) -> Result<ChannelOrder> {
        if self.iso8608_class.is_some() || self.gd_n0_m3.is_some() || self.phi_omega0_m3.is_some() {
            return Err(Error::invalid(
                "road.profile",
                "give either a profile or a formula (iso8608_class, gd_n0_m3, phi_omega0_m3), not both",
            ));
        }
        match self.channels.as_deref() {
            None | Some("left-right") => Ok(ChannelOrder::LeftRight),
            Some("right-left") => Ok(ChannelOrder::RightLeft),
            Some(other) => Err(Error::invalid(
                "road.channels",
                format!("unknown channel order `{other}`; use `left-right` or `right-left`"),
            )),
        }
    }

    /// The estimate's options: the estimator and its keys (a key of the other estimator is
    /// refused, naming it).
    fn estimate_options(&self) -> Result<ProfileSpectrumOptions> {
        let defaults = ProfileSpectrumOptions::default();
        let estimator = match self.estimator.as_deref() {
            None | Some("periodogram") => ProfileEstimator::SmoothedPeriodogram,
            Some("welch") => ProfileEstimator::Welch,
            Some(other) => {
                return Err(Error::invalid(
                    "road.estimator",
                    format!(
                        "unknown estimator `{other}`; use `periodogram` (the default) or `welch`"
                    ),
                ))
            }
        };
        let (theirs, mine): (&[(&str, bool)], &str) = match estimator {
            ProfileEstimator::SmoothedPeriodogram => (
                &[
                    ("segment_m", self.segment_m.is_some()),
                    ("overlap", self.overlap.is_some()),
                ],
                "estimator = \"welch\"",
            ),
            ProfileEstimator::Welch => (
                &[
                    ("bands_per_octave", self.bands_per_octave.is_some()),
                    ("taper_fraction", self.taper_fraction.is_some()),
                ],
                "the default estimator = \"periodogram\"",
            ),
        };
        if let Some((k, _)) = theirs.iter().find(|(_, set)| *set) {
            return Err(Error::invalid(
                format!("road.{k}"),
                format!("only applies with {mine}"),
            ));
        }
        let smoothing = SmoothedOptions {
            bands_per_octave: self
                .bands_per_octave
                .unwrap_or(defaults.smoothing.bands_per_octave),
            taper_fraction: self
                .taper_fraction
                .unwrap_or(defaults.smoothing.taper_fraction),
            ..defaults.smoothing
        };
        Ok(ProfileSpectrumOptions {
            estimator,
            smoothing,
            segment_m: self.segment_m,
            overlap: self.overlap.unwrap_or(defaults.overlap),
            band_cpm: self.band_cpm.map_or(defaults.band_cpm, |b| (b[0], b[1])),
        })
    }

    /// The coherence model a user wrote; `w` is the waviness an isotropic model defaults to.
    fn stated_coherence(
        &self,
        c: &CoherenceDescription,
        track_width_m: f64,
        w: f64,
    ) -> Result<Coherence> {
        match c {
            CoherenceDescription::Constant(r) => Ok(Coherence::Constant(*r)),
            CoherenceDescription::Named(n) => match n.as_str() {
                "independent" => Ok(Coherence::Independent),
                "identical" => Ok(Coherence::Identical),
                "isotropic" => Ok(self.isotropic(track_width_m, w)),
                other => Err(Error::invalid(
                    "road.coherence",
                    format!(
                        "unknown coherence `{other}`; use `independent`, `identical`, `isotropic` or a number in [−1, 1]"
                    ),
                )),
            },
        }
    }

    fn isotropic(&self, track_width_m: f64, w: f64) -> Coherence {
        Coherence::Isotropic {
            track_spacing_m: self.track_spacing_m.unwrap_or(track_width_m),
            waviness: self.coherence_waviness.unwrap_or(w),
        }
    }

    /// The road estimated from the profile `measured`: its auto- and complex cross-spectra
    /// ([`RoadSpectrum::from_profile`]) on `band_cpm`, and the estimate they came from. A
    /// profile of one track serves both sides, with the stated `coherence`; the isotropic
    /// model's track spacing defaults to `track_width_m`.
    ///
    /// # Errors
    /// Those of [`RoadDescription::profile_source`], then `road.estimator` for an unknown one,
    /// `road.segment_m`, `road.overlap` (Welch), `road.bands_per_octave`,
    /// `road.taper_fraction` (periodogram) for a key of the other estimator or an estimate that
    /// cannot be made, `road.band_cpm` for a band the profile cannot resolve (naming the profile),
    /// `road.profile` for a single track without a stated coherence, `road.coherence` for an
    /// invalid one or for one stated for a profile of two tracks.
    pub fn resolve_measured(
        &self,
        measured: &MeasuredProfile,
        track_width_m: f64,
    ) -> Result<(RoadSpectrum, RoadPsd)> {
        self.checked_channels()?;
        let p = measured.profile;
        let name = measured.name;
        let opts = self.estimate_options()?;
        let (mut road, est) = RoadSpectrum::from_profile(p, &opts).map_err(|e| match e {
            Error::InvalidParameter { key, reason } if key == "band_cpm" => {
                Error::invalid("road.band_cpm", format!("{reason} (profile {name})"))
            }
            Error::InvalidParameter { key, reason } => {
                let k = ["overlap", "segment_m", "bands_per_octave", "taper_fraction"]
                    .into_iter()
                    .find(|k| key.contains(k))
                    .unwrap_or("profile");
                Error::invalid(format!("road.{k}"), format!("{reason} (profile {name})"))
            }
            other => Error::invalid("road.profile", other.to_string()),
        })?;
        if p.single_track {
            // One measured track serves both sides; the coherence between them is the user's.
            road.coherence = match &self.coherence {
                None => {
                    return Err(Error::invalid(
                        "road.profile",
                        format!(
                            "{name} has a single track: state the left/right `coherence` (isotropic, independent, identical or a number)"
                        ),
                    ))
                }
                Some(c) => self.stated_coherence(c, track_width_m, 2.0)?,
            };
            road.coherence
                .validate("road.coherence")
                .map_err(|e| Error::invalid("road.coherence", reason_of(e)))?;
        } else if self.coherence.is_some() {
            return Err(Error::invalid(
                "road.coherence",
                "a two-track profile brings its own measured coherence; remove `coherence`",
            ));
        }
        Ok((road, est))
    }

    /// The road of a formula: an ISO 8608 class (class A when nothing is given) or a power law,
    /// on `band_cpm`, with the stated coherence (isotropic by default, its track spacing
    /// defaulting to `track_width_m` and its waviness to the PSD's).
    ///
    /// # Errors
    /// `road.segment_m`, `road.overlap` or `road.channels`, which only apply to a profile;
    /// `road` when more than one formula is given; then the key of the parameter out of range
    /// (`road.iso8608_class`, `road.gd_n0_m3`, `road.track_spacing_m`, `road.band_cpm`, ...).
    /// A description with a `profile` resolves with [`RoadDescription::resolve_measured`].
    pub fn resolve(&self, track_width_m: f64) -> Result<RoadSpectrum> {
        for (k, set) in [
            ("estimator", self.estimator.is_some()),
            ("bands_per_octave", self.bands_per_octave.is_some()),
            ("taper_fraction", self.taper_fraction.is_some()),
            ("segment_m", self.segment_m.is_some()),
            ("overlap", self.overlap.is_some()),
            ("channels", self.channels.is_some()),
        ] {
            if set {
                return Err(Error::invalid(
                    format!("road.{k}"),
                    "only applies to a road from a measured `profile`",
                ));
            }
        }
        let forms = [
            self.iso8608_class.is_some(),
            self.gd_n0_m3.is_some(),
            self.phi_omega0_m3.is_some(),
        ];
        if forms.iter().filter(|&&b| b).count() > 1 {
            return Err(Error::invalid(
                "road",
                "give one of `iso8608_class`, `gd_n0_m3` (cycles/m form) or `phi_omega0_m3` (angular form)",
            ));
        }
        let psd = if let Some(g) = self.gd_n0_m3 {
            TrackPsd::PowerLaw {
                gd_n0_m3: g,
                n0_cpm: self.n0_cpm.unwrap_or(ISO_N0_CPM),
                waviness: self.waviness.unwrap_or(2.0),
            }
        } else if let Some(p) = self.phi_omega0_m3 {
            TrackPsd::power_law_angular(
                p,
                self.omega0_rad_per_m.unwrap_or(1.0),
                self.waviness.unwrap_or(2.0),
            )
        } else {
            let class: IsoClass = self
                .iso8608_class
                .as_deref()
                .unwrap_or("A")
                .parse()
                .map_err(|e| Error::invalid("road.iso8608_class", reason_of(e)))?;
            if self.waviness.is_some_and(|w| w != 2.0) {
                return Err(Error::invalid(
                    "road.waviness",
                    "ISO 8608 classes have w = 2; for another waviness give `gd_n0_m3` and `waviness`",
                ));
            }
            TrackPsd::iso8608(class, self.bound.unwrap_or_default())
        };
        let map_psd = |e: Error| match e {
            Error::InvalidParameter { key, reason } => {
                let leaf = key.rsplit('.').next().unwrap_or("").to_string();
                let k = match leaf.as_str() {
                    "gd_n0_m3" if self.phi_omega0_m3.is_some() => "phi_omega0_m3".to_string(),
                    "n0_cpm" if self.phi_omega0_m3.is_some() => "omega0_rad_per_m".to_string(),
                    other => other.to_string(),
                };
                Error::invalid(format!("road.{k}"), reason)
            }
            other => other,
        };
        psd.validate("road").map_err(map_psd)?;
        let w = psd.waviness().unwrap_or(2.0);
        let coherence = match &self.coherence {
            None => self.isotropic(track_width_m, w),
            Some(c) => self.stated_coherence(c, track_width_m, w)?,
        };
        coherence.validate("road.coherence").map_err(|e| match e {
            Error::InvalidParameter { key, reason } => {
                let k = if key.ends_with("track_spacing_m") {
                    "road.track_spacing_m"
                } else if key.ends_with("waviness") {
                    "road.coherence_waviness"
                } else {
                    "road.coherence"
                };
                Error::invalid(k, reason)
            }
            other => other,
        })?;
        let band = self.band_cpm.map_or(DEFAULT_BAND_CPM, |b| (b[0], b[1]));
        let road = RoadSpectrum {
            right: psd.clone(),
            left: psd,
            coherence,
            band_cpm: band,
        };
        road.validate()?;
        Ok(road)
    }
}
