//! Road input (docs/conventions.md#road): track spectra, the spatial band, left/right coherence.
//!
//! A road is two parallel tracks, right and left. [`RoadSpectrum`] gives, at spatial frequency
//! n [cycles/m], the one-sided spatial auto-spectra `Gd_RR(n)`, `Gd_LL(n)` \[m³\] and the complex
//! cross-spectrum `Gd_LR(n) = ρ(n)·√(Gd_LL·Gd_RR)`, with `Gd_LR ∝ E[L·R*]`
//! (docs/conventions.md#cross-spectra). At speed v the temporal spectra are `G(f) = Gd(f/v)/v`.

pub mod coherence;
mod from_profile;
pub mod io;
pub mod iri;
pub mod iso8608;
pub mod profile;
pub mod psd;
pub mod smoothed;
mod symmetry;
pub mod synth;
pub mod welch;

pub use coherence::Coherence;
pub use from_profile::{
    BandSummary, Coverage, EstimateSummary, ProfileEstimator, ProfileSpectrumOptions,
    PROFILE_SEGMENT_M,
};
pub use iso8608::{ClassBound, IsoClass};
pub use profile::Profile;
pub use psd::TrackPsd;
pub use symmetry::RoadSymmetry;

use crate::error::{self, Result};
use crate::linalg::C64;

/// Default spatial band of the paper study, cycles/m.
pub const DEFAULT_BAND_CPM: (f64, f64) = (0.011, 2.83);

/// Spatial auto- and cross-spectra of a two-track road at one spatial frequency, m³.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoTrackSpectra {
    /// Right track auto-PSD.
    pub rr: f64,
    /// Left track auto-PSD.
    pub ll: f64,
    /// Cross-PSD `G_LR ∝ E[L·R*]`; `G_RL = conj(G_LR)`.
    pub lr: C64,
}

impl TwoTrackSpectra {
    /// All zero.
    pub const ZERO: TwoTrackSpectra = TwoTrackSpectra {
        rr: 0.0,
        ll: 0.0,
        lr: C64 { re: 0.0, im: 0.0 },
    };

    /// The same spectra scaled by `s` (for example `1/v` to go from spatial to temporal).
    pub fn scaled(self, s: f64) -> Self {
        TwoTrackSpectra {
            rr: self.rr * s,
            ll: self.ll * s,
            lr: self.lr * s,
        }
    }
}

/// A two-track road described by spectra.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadSpectrum {
    /// Right track spatial PSD.
    pub right: TrackPsd,
    /// Left track spatial PSD.
    pub left: TrackPsd,
    /// Left/right coherence ρ(n).
    pub coherence: Coherence,
    /// Spatial band `[n_min, n_max]`, cycles/m; the PSDs are zero outside it.
    pub band_cpm: (f64, f64),
}

impl RoadSpectrum {
    /// Both tracks with the same PSD.
    pub fn new(psd: TrackPsd, coherence: Coherence, band_cpm: (f64, f64)) -> Result<Self> {
        let road = RoadSpectrum {
            right: psd.clone(),
            left: psd,
            coherence,
            band_cpm,
        };
        road.validate()?;
        Ok(road)
    }

    /// The paper study's embedded default: ISO 8608 class A (mean), band 0.011–2.83 cycles/m,
    /// isotropic coherence with track spacing `track_width_m` (B = c + d).
    pub fn paper_default(track_width_m: f64) -> Result<Self> {
        RoadSpectrum::new(
            TrackPsd::iso8608(IsoClass::A, ClassBound::Mean),
            Coherence::Isotropic {
                track_spacing_m: track_width_m,
                waviness: 2.0,
            },
            DEFAULT_BAND_CPM,
        )
    }

    /// Checks every parameter.
    pub fn validate(&self) -> Result<()> {
        error::band("road.band_cpm", self.band_cpm.0, self.band_cpm.1)?;
        self.right.validate("road.right")?;
        self.left.validate("road.left")?;
        self.coherence.validate("road.coherence")?;
        Ok(())
    }

    /// What holds for this road's spectra at every frequency: equal tracks, a real or a zero
    /// cross-spectrum. The spectral engine merges terms with it
    /// ([`crate::spectral::InputMatrix::for_road`]).
    pub fn symmetry(&self) -> RoadSymmetry {
        let (real_cross, uncorrelated) = match &self.coherence {
            Coherence::Independent => (true, true),
            Coherence::Constant(r) => (true, *r == 0.0),
            Coherence::Identical | Coherence::Isotropic { .. } => (true, false),
            Coherence::Table { rho, .. } => (
                rho.iter().all(|r| r.im == 0.0),
                rho.iter().all(|r| r.re == 0.0 && r.im == 0.0),
            ),
        };
        RoadSymmetry {
            equal_tracks: self.right == self.left,
            real_cross,
            uncorrelated,
        }
    }

    /// Spatial spectra at n cycles/m (zero outside the band).
    pub fn spatial(&self, n_cpm: f64) -> TwoTrackSpectra {
        let (lo, hi) = self.band_cpm;
        if !(n_cpm >= lo && n_cpm <= hi) || n_cpm <= 0.0 {
            return TwoTrackSpectra::ZERO;
        }
        // Both tracks are evaluated: comparing two tabulated PSDs for equality would cost more
        // than a second lookup.
        let rr = self.right.gd(n_cpm);
        let ll = self.left.gd(n_cpm);
        let rho = self.coherence.rho(n_cpm);
        TwoTrackSpectra {
            rr,
            ll,
            lr: rho * (rr * ll).sqrt(),
        }
    }

    /// Temporal spectra \[m²/Hz\] at frequency f \[Hz\] and speed v \[m/s\]: `G(f) = Gd(f/v)/v`.
    pub fn temporal(&self, f_hz: f64, speed_mps: f64) -> TwoTrackSpectra {
        self.spatial(f_hz / speed_mps).scaled(1.0 / speed_mps)
    }
}
