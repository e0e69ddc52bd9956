//! What is known about a road's two-track spectra at every frequency and speed.

use super::TwoTrackSpectra;

/// What is known about a road's spectra at every frequency and speed. Each property lets terms
/// of the quadratic form merge (docs/conventions.md#input-matrix is the general form; these are
/// exact special cases).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RoadSymmetry {
    /// `G_RR = G_LL` everywhere (both tracks have the same PSD).
    pub equal_tracks: bool,
    /// `G_LR` is real everywhere (a real coherence).
    pub real_cross: bool,
    /// `G_LR = 0` everywhere (independent tracks).
    pub uncorrelated: bool,
}

impl RoadSymmetry {
    /// Nothing known: the general form.
    pub const NONE: RoadSymmetry = RoadSymmetry {
        equal_tracks: false,
        real_cross: false,
        uncorrelated: false,
    };

    /// The properties that a set of spectra actually has (exact comparisons).
    pub fn of_spectra(spectra: &[TwoTrackSpectra]) -> Self {
        RoadSymmetry {
            equal_tracks: spectra.iter().all(|s| s.rr == s.ll),
            real_cross: spectra.iter().all(|s| s.lr.im == 0.0),
            uncorrelated: spectra.iter().all(|s| s.lr.re == 0.0 && s.lr.im == 0.0),
        }
    }

    /// Whether spectra with the properties `self` satisfy everything `assumed` takes for granted.
    pub fn satisfies(self, assumed: RoadSymmetry) -> bool {
        (self.equal_tracks || !assumed.equal_tracks)
            && (self.real_cross || !assumed.real_cross)
            && (self.uncorrelated || !assumed.uncorrelated)
    }
}
