//! The structure of the input spectral matrix `G_uu` (docs/conventions.md#input-matrix): which
//! spectrum and which lag each entry carries, grouped into the few [`CrossTerm`]s the engine
//! evaluates.

use crate::conventions::Track;
use crate::error::{Error, Result};
use crate::linalg::C64;
use crate::model::{Formulation, RoadInput};
use crate::road::{RoadSymmetry, TwoTrackSpectra};
use std::f64::consts::PI;

/// Which of the road's spectra an entry of `G_uu` uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SpectrumKind {
    /// `G_RR`.
    RightRight,
    /// `G_LL`.
    LeftLeft,
    /// `G_LR ∝ E[L·R*]`.
    LeftRight,
    /// `G_RL = conj(G_LR)`.
    RightLeft,
}

impl SpectrumKind {
    fn of(a: Track, b: Track) -> Self {
        match (a, b) {
            (Track::Right, Track::Right) => SpectrumKind::RightRight,
            (Track::Left, Track::Left) => SpectrumKind::LeftLeft,
            (Track::Left, Track::Right) => SpectrumKind::LeftRight,
            (Track::Right, Track::Left) => SpectrumKind::RightLeft,
        }
    }

    /// The value of this spectrum from a set of two-track spectra.
    pub fn value(self, s: &TwoTrackSpectra) -> C64 {
        match self {
            SpectrumKind::RightRight => C64::new(s.rr, 0.0),
            SpectrumKind::LeftLeft => C64::new(s.ll, 0.0),
            SpectrumKind::LeftRight => s.lr,
            SpectrumKind::RightLeft => s.lr.conj(),
        }
    }
}

/// One group of terms of the quadratic form `h G_uu hᴴ`: every pair (i, j) whose `G_uu[i][j]`
/// carries the same spectrum and the same lag. The group contributes
/// `Re(C·Q)`, `C = Σ w·h_i h_j*` over its pairs, `Q = G_kind·e^{−j2πf·lag/v}`.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossTerm {
    /// The spectrum.
    pub kind: SpectrumKind,
    /// The lag, m: the entry carries `e^{−j2πf·lag/v}`.
    pub lag_m: f64,
    /// The `(i, j, w)` index pairs of the group with their weights: 2 for a pair that stands for
    /// itself and its Hermitian mirror, else 1.
    pub pairs: Vec<(usize, usize, f64)>,
    /// `Q` is real at every frequency (zero lag and a real spectrum): the group needs one
    /// column instead of two.
    pub real: bool,
}

impl CrossTerm {
    /// Number of real columns the group takes in the engine's flat layout.
    pub fn width(&self) -> usize {
        if self.real {
            1
        } else {
            2
        }
    }
}

/// The structure of the input spectral matrix for a set of road inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct InputMatrix {
    pub(super) n_inputs: usize,
    pub(super) terms: Vec<CrossTerm>,
    /// What the grouping takes for granted about the road.
    assumes: RoadSymmetry,
}

impl InputMatrix {
    /// The layout for `inputs` in the chosen formulation, valid for any road.
    ///
    /// - `Consistent`: `G_uu[i][j] = G_{track(i),track(j)}·e^{−j2πf(x_j − x_i)/v}`
    ///   (docs/conventions.md#input-matrix). The matrix is Hermitian, so only i ≤ j is kept, the
    ///   i < j terms with weight 2.
    /// - `PaperAsPrinted`: the printed Eq. 15 for the four inputs FR, FL, RR, RL. It uses `S_LR`
    ///   where `S_RL` belongs, and it puts `e^{−jωσ}` on the (front, rear) entries, i.e. lag
    ///   `x_i − x_j` (docs/conventions.md#inconsistencies, item 3). All 16 entries are kept and
    ///   the real part of the form is taken. Eq. 15's L/R letters are read through the paper's
    ///   own Eqs. 16–17, which compute "S_LL" from u1 (the front-right input): each input keeps
    ///   its own track's auto-spectrum.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`formulation`) for `PaperAsPrinted` with other than four
    /// inputs.
    pub fn new(inputs: &[RoadInput], formulation: Formulation) -> Result<Self> {
        let m = inputs.len();
        let mut entries: Vec<(SpectrumKind, f64, (usize, usize, f64))> = Vec::new();
        match formulation {
            Formulation::Consistent => {
                for i in 0..m {
                    for j in i..m {
                        let kind = SpectrumKind::of(inputs[i].track, inputs[j].track);
                        let lag = inputs[j].x_m - inputs[i].x_m;
                        let weight = if i == j { 1.0 } else { 2.0 };
                        entries.push((kind, lag, (i, j, weight)));
                    }
                }
            }
            Formulation::PaperAsPrinted => {
                if m != 4 {
                    return Err(Error::invalid(
                        "formulation",
                        format!("paper-as-printed Eq. 15 needs the full car's four inputs, the model has {m}"),
                    ));
                }
                for i in 0..4 {
                    for j in 0..4 {
                        let kind = match SpectrumKind::of(inputs[i].track, inputs[j].track) {
                            SpectrumKind::RightLeft => SpectrumKind::LeftRight,
                            k => k,
                        };
                        let lag = inputs[i].x_m - inputs[j].x_m;
                        entries.push((kind, lag, (i, j, 1.0)));
                    }
                }
            }
        }
        Ok(Self::group(m, entries, RoadSymmetry::NONE))
    }

    /// The layout for `inputs` with the terms merged that are equal for `road` (see
    /// [`InputMatrix::simplified`]). Use it only with factors of that road.
    ///
    /// # Errors
    ///
    /// As [`InputMatrix::new`].
    pub fn for_road(
        inputs: &[RoadInput],
        formulation: Formulation,
        road: &crate::road::RoadSpectrum,
    ) -> Result<Self> {
        Ok(Self::new(inputs, formulation)?.simplified(road.symmetry()))
    }

    /// The same quadratic form with fewer columns for roads that have the properties `sym`:
    /// equal tracks make `G_LL` the same term as `G_RR`, a real cross-spectrum makes `G_RL` the
    /// same as `G_LR` (and real at zero lag), and independent tracks drop the cross terms.
    /// [`InputSpectra`](super::InputSpectra) refuses spectra that lack an assumed property.
    pub fn simplified(&self, sym: RoadSymmetry) -> InputMatrix {
        let mut entries = Vec::new();
        for t in &self.terms {
            let kind = match t.kind {
                SpectrumKind::LeftLeft if sym.equal_tracks => SpectrumKind::RightRight,
                SpectrumKind::RightLeft if sym.real_cross => SpectrumKind::LeftRight,
                k => k,
            };
            let cross = matches!(kind, SpectrumKind::LeftRight | SpectrumKind::RightLeft);
            if cross && sym.uncorrelated {
                continue;
            }
            for &p in &t.pairs {
                entries.push((kind, t.lag_m, p));
            }
        }
        let assumes = RoadSymmetry {
            equal_tracks: sym.equal_tracks || self.assumes.equal_tracks,
            real_cross: sym.real_cross || self.assumes.real_cross,
            uncorrelated: sym.uncorrelated || self.assumes.uncorrelated,
        };
        Self::group(self.n_inputs, entries, assumes)
    }

    fn group(
        n_inputs: usize,
        entries: Vec<(SpectrumKind, f64, (usize, usize, f64))>,
        assumes: RoadSymmetry,
    ) -> Self {
        let mut terms: Vec<CrossTerm> = Vec::new();
        for (kind, lag_m, pair) in entries {
            // Lags are differences of the same few positions: compare with a tolerance.
            if let Some(t) = terms
                .iter_mut()
                .find(|t| t.kind == kind && (t.lag_m - lag_m).abs() < 1e-12)
            {
                t.pairs.push(pair);
            } else {
                let auto = matches!(kind, SpectrumKind::RightRight | SpectrumKind::LeftLeft);
                terms.push(CrossTerm {
                    kind,
                    lag_m,
                    pairs: vec![pair],
                    real: lag_m == 0.0 && (auto || assumes.real_cross),
                });
            }
        }
        InputMatrix {
            n_inputs,
            terms,
            assumes,
        }
    }

    /// The groups of terms.
    pub fn terms(&self) -> &[CrossTerm] {
        &self.terms
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// What the grouping takes for granted about the road's spectra.
    pub fn assumes(&self) -> RoadSymmetry {
        self.assumes
    }

    /// Number of real values per frequency in the engine's flat layout (one per real group,
    /// two per complex group).
    pub fn columns(&self) -> usize {
        self.terms.iter().map(CrossTerm::width).sum()
    }

    /// The full `m × m` matrix `G_uu(f)`, row-major, from temporal two-track spectra at `f` and
    /// speed `v`. For reports and tests; the engine does not use it.
    pub fn matrix(&self, spectra: &TwoTrackSpectra, f_hz: f64, speed_mps: f64) -> Vec<C64> {
        let m = self.n_inputs;
        let mut g = vec![C64::new(0.0, 0.0); m * m];
        for t in &self.terms {
            let q = t.kind.value(spectra) * phasor(f_hz, t.lag_m, speed_mps);
            for &(i, j, w) in &t.pairs {
                g[i * m + j] = q;
                if w == 2.0 {
                    g[j * m + i] = q.conj();
                }
            }
        }
        g
    }
}

/// `e^{−j2πf·lag/v}`.
pub(super) fn phasor(f_hz: f64, lag_m: f64, speed_mps: f64) -> C64 {
    C64::from_polar(1.0, -2.0 * PI * f_hz * lag_m / speed_mps)
}

/// Fails unless spectra with the properties `actual` satisfy what `layout` was simplified for.
pub(super) fn check_symmetry(layout: &InputMatrix, actual: RoadSymmetry) -> Result<()> {
    if actual.satisfies(layout.assumes) {
        Ok(())
    } else {
        Err(Error::invalid(
            "road",
            format!(
                "the spectra lack a property the input layout was simplified for ({:?}); build the layout for this road",
                layout.assumes
            ),
        ))
    }
}
