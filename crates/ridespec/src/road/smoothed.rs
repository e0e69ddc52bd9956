//! The default spectral estimate of a profile: an end-matched whole-profile periodogram, smoothed
//! over bands of constant relative bandwidth (docs/conventions.md#estimator).
//!
//! # Why not Welch
//!
//! A Welch estimate with segments of M·dx metres only has bins `1/(M·dx)` apart, and its Hann
//! window smears each bin over about three of them. A road spectrum falls as n⁻², so the few bins
//! at the band's lower edge carry most of the variance that heave responds to, and that is where
//! Welch loses it: its first bin above the band edge starts the table late, and the window's
//! curvature bias of a steep spectrum is of order (Δn/n)². A study on a 2 km class B profile read
//! heave 10–14 % low that way.
//!
//! # Estimator
//!
//! 1. The whole profile (N samples at dx) is **end-matched**: the straight line through its first
//!    and last samples is removed (then the mean). Its periodic continuation is then continuous,
//!    so the periodogram's leakage falls as the fourth power of the distance in bins (it is the
//!    jump between the two ends, not the record's length, that makes a plain periodogram leak a
//!    steep spectrum's long waves into the band; a least-squares line leaves that jump). An
//!    optional Tukey (split cosine bell) taper over `taper_fraction·N/2` samples at each end
//!    (default none) damps the remaining slope discontinuity further, at the price of mixing
//!    neighbouring bins. With `w` the taper and `U = Σ_j w_j²` the one-sided periodogram at bin k
//!    is `P_k = 2·dx/U·X_k·Y_k*` (`X`, `Y` the transforms of the tracks; `G_LR ∝ E[L·R*]`,
//!    docs/conventions.md#cross-spectra), at `n_k = k/(N·dx)`: the periodogram's resolution is
//!    the record's, `1/(N·dx)`.
//! 2. The bins from the lowest resolved frequency `n_lo` (below) to the band's upper edge (or the
//!    Nyquist frequency) are grouped into bands of constant relative width `2^(1/b)` (b =
//!    `bands_per_octave`), the first starting at `n_lo`, each holding at least `min_bins` bins
//!    (a band too narrow for that is widened; a remainder too small joins the last band).
//! 3. Each band's value is a ratio estimate against an n⁻² reference `R_k = (n_k/n0)⁻²`,
//!    n0 = 0.1 cycles/m: `r = Σ P_k / Σ R_k`, placed at the reference-weighted log centre
//!    `n_b = exp(Σ R_k·ln n_k / Σ R_k)` as `G(n_b) = r·R(n_b)`. For a spectrum proportional to n⁻²
//!    this is unbiased at every n, whatever the band's width (the band's shape is the
//!    reference's); for another slope w the error is of order `(w − 2)²·var(ln n)/2` inside a
//!    band, below 10⁻³ at 12 bands per octave. The auto-spectra, the cross-spectrum and so the
//!    complex coherence `ρ = Σ P_LR/√(Σ P_LL·Σ P_RR)` are all estimated this way.
//! 4. As a road spectrum the bands become a table from `n_lo` to the band's upper edge,
//!    interpolated linearly in log–log between the band centres (exact for n⁻², whose log–log
//!    graph is a line) and continued with the n⁻² reference over the half bands at the ends;
//!    the coherence table is linear between the centres and held at the ends.
//!
//! **Lowest resolved frequency.** A record of length L = N·dx has lost, to the end-matching, the
//! wavelengths comparable with itself: the removed line correlates with bin k as O(1/k). ridespec takes
//! `n_res = min_cycles/L` (default 8 cycles per record, a bias below 1 %) as the lowest frequency
//! the estimate resolves, and `n_lo = max(n_min, n_res)`. When `n_res` is above the band's lower
//! edge the spectrum is zero below it, and [`RoadPsd::coverage`] says how much of the variance of
//! the fitted power law lies there.
//!
//! **Degrees of freedom.** A tapered periodogram's bins are correlated: for a white spectrum the
//! correlation of the power at bins k and l is `c(k − l) = |Σ_j w_j²·e^{−j2π(k−l)j/N}|²/U²`. A
//! band sum `Σ P_k` with weights `R_k` (the spectrum's shape) then has
//! `ν = 2·(Σ R_k)²/Σ_{k,l} R_k·R_l·c(k − l)` degrees of freedom (2 per bin without a taper;
//! slightly fewer with it). The band's resolution is its width.

use realfft::RealFftPlanner;

use super::welch::{Estimator, RoadPsd, SpectralBand};
use super::Profile;
use crate::error::{self, Error, Result};
use crate::linalg::C64;

/// Default Tukey taper: the fraction of the record tapered, half at each end.
pub const DEFAULT_TAPER_FRACTION: f64 = 0.0;
/// Default smoothing bands per octave.
pub const DEFAULT_BANDS_PER_OCTAVE: f64 = 12.0;
/// Default least number of periodogram bins in a band.
pub const DEFAULT_MIN_BINS: usize = 4;
/// Default number of cycles per record at the lowest resolved frequency.
pub const DEFAULT_MIN_CYCLES: f64 = 8.0;

/// Reference frequency of the n⁻² reference spectrum, cycles/m.
const N0: f64 = 0.1;
/// Lags of the taper's bin correlation that the degrees of freedom count.
const MAX_LAG: usize = 64;

/// Options of the smoothed periodogram.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SmoothedOptions {
    /// Fraction of the record tapered by a Tukey window, half at each end, in [0, 1]. Default 0:
    /// the end-matched record needs none (module documentation); 1 is a Hann window over the
    /// whole record.
    pub taper_fraction: f64,
    /// Smoothing bands per octave (> 0). Default 12.
    pub bands_per_octave: f64,
    /// Least number of periodogram bins a band holds (≥ 1). Default 4.
    pub min_bins: usize,
    /// Cycles per record at the lowest resolved frequency, `n_res = min_cycles/(N·dx)` (≥ 1).
    /// Default 8.
    pub min_cycles: f64,
}

impl Default for SmoothedOptions {
    fn default() -> Self {
        SmoothedOptions {
            taper_fraction: DEFAULT_TAPER_FRACTION,
            bands_per_octave: DEFAULT_BANDS_PER_OCTAVE,
            min_bins: DEFAULT_MIN_BINS,
            min_cycles: DEFAULT_MIN_CYCLES,
        }
    }
}

impl SmoothedOptions {
    fn validate(&self) -> Result<()> {
        error::finite("taper_fraction", self.taper_fraction)?;
        if !(0.0..=1.0).contains(&self.taper_fraction) {
            return Err(Error::invalid(
                "taper_fraction",
                format!("must be a fraction in [0, 1], got {}", self.taper_fraction),
            ));
        }
        error::positive("bands_per_octave", self.bands_per_octave)?;
        if self.min_bins == 0 {
            return Err(Error::invalid("min_bins", "must be at least 1"));
        }
        error::finite("min_cycles", self.min_cycles)?;
        if self.min_cycles < 1.0 {
            return Err(Error::invalid(
                "min_cycles",
                format!("must be at least 1, got {}", self.min_cycles),
            ));
        }
        Ok(())
    }
}

/// The Tukey (split cosine bell) taper of `m` samples tapering `fraction` of them.
fn tukey(m: usize, fraction: f64) -> Vec<f64> {
    let t = ((fraction * m as f64) / 2.0).round() as usize;
    let t = t.min(m / 2);
    let mut w = vec![1.0; m];
    for j in 0..t {
        let v = 0.5 * (1.0 - (std::f64::consts::PI * (j as f64 + 0.5) / t as f64).cos());
        w[j] = v;
        w[m - 1 - j] = v;
    }
    w
}

/// The track `x` end-matched (the chord through its first and last samples removed, then its
/// mean), multiplied by `w`.
fn end_matched_tapered(x: &[f64], w: &[f64]) -> Vec<f64> {
    let m = x.len();
    let (first, last) = (x[0], x[m - 1]);
    let step = if m > 1 {
        (last - first) / (m - 1) as f64
    } else {
        0.0
    };
    let d: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(j, v)| v - first - step * j as f64)
        .collect();
    let mean = d.iter().sum::<f64>() / m as f64;
    d.iter().zip(w).map(|(v, w)| (v - mean) * w).collect()
}

/// The smoothed-periodogram estimate of a profile's spectra over `band_cpm` (module
/// documentation). The returned [`RoadPsd`] has one point per band, at the band's centre.
///
/// # Errors
/// Invalid options (keys `taper_fraction`, `bands_per_octave`, `min_bins`, `min_cycles`), an
/// invalid band (`band_cpm`), a profile too short to resolve anything of the band, or fewer than
/// two bands (`band_cpm`, naming the lengths); an invalid profile.
pub fn smoothed_periodogram(
    profile: &Profile,
    band_cpm: (f64, f64),
    opts: &SmoothedOptions,
) -> Result<RoadPsd> {
    profile.validate()?;
    opts.validate()?;
    let (n_min, n_max) = error::band("band_cpm", band_cpm.0, band_cpm.1)?;
    let dx = profile.dx_m;
    let n = profile.len();
    let record_m = n as f64 * dx;
    let dn = 1.0 / record_m;
    let nyquist = 0.5 / dx;
    let n_res = opts.min_cycles * dn;
    let n_lo = n_min.max(n_res);
    let n_hi = n_max.min(nyquist);
    // Bins strictly inside (0, Nyquist) within [n_lo, n_hi] (a relative tolerance keeps a bin
    // that lands on an edge up to rounding).
    let k_first = ((n_lo / dn) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
    let k_last = (((n_hi / dn) * (1.0 + 1e-12)).floor() as usize).min((n - 1) / 2);
    let too_short = || {
        Error::invalid(
            "band_cpm",
            format!(
                "the profile ({} m at {} m) resolves spatial frequencies from {} cycles/m \
                 ({} cycles per record) to {} cycles/m; that leaves fewer than {} bins of the \
                 band [{n_min}, {n_max}] cycles/m for two smoothing bands: use a longer profile \
                 or a wider band",
                round9(record_m),
                dx,
                round9(n_res),
                opts.min_cycles,
                round9(nyquist),
                2 * opts.min_bins
            ),
        )
    };
    if n_lo >= n_hi || k_first > k_last || k_last + 1 - k_first < 2 * opts.min_bins {
        return Err(too_short());
    }

    let w = tukey(n, opts.taper_fraction);
    let u: f64 = w.iter().map(|x| x * x).sum();
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let transform = |x: &[f64]| -> Vec<C64> {
        let mut input = end_matched_tapered(x, &w);
        let mut out = fft.make_output_vec();
        fft.process(&mut input, &mut out)
            .expect("buffer lengths match the plan");
        out
    };
    let single = profile.single_track || profile.right_m == profile.left_m;
    let xr = transform(&profile.right_m);
    let xl = if single {
        xr.clone()
    } else {
        transform(&profile.left_m)
    };
    // The taper's bin correlation c(m), m = 0 … MAX_LAG, from the transform of w².
    let corr: Vec<f64> = {
        let mut w2: Vec<f64> = w.iter().map(|x| x * x).collect();
        let mut out = fft.make_output_vec();
        fft.process(&mut w2, &mut out)
            .expect("buffer lengths match the plan");
        (0..=MAX_LAG.min(out.len() - 1))
            .map(|m| out[m].norm_sqr() / (u * u))
            .collect()
    };
    let scale = 2.0 * dx / u;

    // Bands of bins [start, end], inclusive.
    let ratio = 2f64.powf(1.0 / opts.bands_per_octave);
    let n_of = |k: usize| k as f64 * dn;
    let mut groups: Vec<(usize, usize)> = Vec::new();
    let mut start = k_first;
    let mut lo_edge = n_lo;
    while start <= k_last {
        let upper = lo_edge * ratio;
        let mut end = start;
        while end < k_last && n_of(end + 1) < upper {
            end += 1;
        }
        end = end.max(start + opts.min_bins - 1).min(k_last);
        if k_last - end < opts.min_bins {
            end = k_last;
        }
        groups.push((start, end));
        lo_edge = if end < k_last {
            0.5 * (n_of(end) + n_of(end + 1))
        } else {
            n_hi
        };
        start = end + 1;
    }

    let reference = |nk: f64| (nk / N0).powi(-2);
    let mut out = RoadPsd {
        n_cpm: Vec::with_capacity(groups.len()),
        grr_m3: Vec::with_capacity(groups.len()),
        gll_m3: Vec::with_capacity(groups.len()),
        glr_m3: Vec::with_capacity(groups.len()),
        coherence: Vec::with_capacity(groups.len()),
        msc: Vec::with_capacity(groups.len()),
        dn_cpm: dn,
        dx_m: dx,
        segment_samples: n,
        step_samples: n,
        segments: 1,
        dof: f64::INFINITY,
        single_track: single,
        estimator: Estimator::SmoothedPeriodogram(*opts),
        bands: Vec::with_capacity(groups.len()),
        lowest_resolved_cpm: n_lo,
    };
    let mut edge = n_lo;
    for (gi, &(a, b)) in groups.iter().enumerate() {
        let (mut srr, mut sll, mut slr) = (0.0, 0.0, C64::new(0.0, 0.0));
        let (mut sref, mut slog) = (0.0, 0.0);
        for k in a..=b {
            let nk = n_of(k);
            let r = reference(nk);
            srr += xr[k].norm_sqr();
            sll += xl[k].norm_sqr();
            slr += xl[k] * xr[k].conj();
            sref += r;
            slog += r * nk.ln();
        }
        // Degrees of freedom with the reference as the band's shape.
        let mut cross = 0.0;
        for k in a..=b {
            let rk = reference(n_of(k));
            for l in a..=b {
                let lag = k.abs_diff(l);
                if lag < corr.len() {
                    cross += rk * reference(n_of(l)) * corr[lag];
                }
            }
        }
        let dof = 2.0 * sref * sref / cross;
        let centre = (slog / sref).exp();
        let at = reference(centre) / sref * scale;
        let (grr, gll, glr) = (srr * at, sll * at, slr * at);
        let d = grr * gll;
        let mut rho = if d > 0.0 {
            glr / d.sqrt()
        } else {
            C64::new(0.0, 0.0)
        };
        if rho.norm() > 1.0 {
            rho /= rho.norm();
        }
        let hi_edge = if gi + 1 == groups.len() {
            n_hi
        } else {
            0.5 * (n_of(b) + n_of(b + 1))
        };
        out.n_cpm.push(centre);
        out.grr_m3.push(grr);
        out.gll_m3.push(if single { grr } else { gll });
        out.glr_m3
            .push(if single { C64::new(grr, 0.0) } else { glr });
        out.coherence
            .push(if single { C64::new(1.0, 0.0) } else { rho });
        out.msc.push(if single { 1.0 } else { rho.norm_sqr() });
        out.bands.push(SpectralBand {
            lo_cpm: edge,
            hi_cpm: hi_edge,
            bins: b + 1 - a,
            dof,
        });
        out.dof = out.dof.min(dof);
        edge = hi_edge;
    }
    Ok(out)
}

/// `x` rounded to 9 decimals, for messages.
fn round9(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::synth::{synthesize, Realisation, SynthesisOptions};
    use crate::road::{ClassBound, Coherence, IsoClass, RoadSpectrum, TrackPsd};

    fn class_b() -> RoadSpectrum {
        RoadSpectrum::new(
            TrackPsd::iso8608(IsoClass::B, ClassBound::Mean),
            Coherence::Isotropic {
                track_spacing_m: 1.6,
                waviness: 2.0,
            },
            (0.011, 2.83),
        )
        .unwrap()
    }

    #[test]
    fn an_exact_power_law_is_recovered_band_by_band() {
        // A 2 km exact class B synthesis: every line has the target amplitude, so the only error
        // is the taper's leakage between neighbouring lines.
        let road = class_b();
        let mut o = SynthesisOptions::new(2000.0, 0.1, 3);
        o.realisation = Realisation::Exact;
        let p = synthesize(&road, &o).unwrap();
        let est = smoothed_periodogram(&p, road.band_cpm, &SmoothedOptions::default()).unwrap();
        assert_eq!(est.lowest_resolved_cpm, 0.011);
        // The synthesis is periodic: end-matching removes only the ramp of one sample step (the
        // last sample precedes the first of the next period), and the periodogram of its lines
        // is exact up to that, a few 10⁻³ at the lowest bands.
        for (k, &nk) in est.n_cpm.iter().enumerate() {
            let t = road.spatial(nk);
            assert!(
                (est.grr_m3[k] / t.rr - 1.0).abs() < 5e-3,
                "band {k}: {}",
                est.grr_m3[k] / t.rr - 1.0
            );
            assert!(
                (est.gll_m3[k] / t.ll - 1.0).abs() < 5e-3,
                "band {k}: {}",
                est.gll_m3[k] / t.ll - 1.0
            );
            // Two degrees of freedom per bin without a taper, a little fewer for the unequal
            // weights of a steep spectrum's bins.
            let b = &est.bands[k];
            let two_b = 2.0 * b.bins as f64;
            assert!(
                b.dof <= two_b * (1.0 + 1e-12) && b.dof > 0.95 * two_b,
                "{b:?}"
            );
        }
        // Bands: contiguous, from the band edge, constant relative width above the low end.
        assert_eq!(est.bands[0].lo_cpm, 0.011);
        for b in est.bands.windows(2) {
            assert_eq!(b[0].hi_cpm, b[1].lo_cpm);
        }
        assert!(est.bands.iter().all(|b| b.bins >= DEFAULT_MIN_BINS));
        // A taper mixes neighbouring lines (random phases): fewer degrees of freedom, and band
        // values that scatter about the target.
        let tapered = SmoothedOptions {
            taper_fraction: 0.1,
            ..SmoothedOptions::default()
        };
        let est = smoothed_periodogram(&p, road.band_cpm, &tapered).unwrap();
        for (k, &nk) in est.n_cpm.iter().enumerate() {
            let b = &est.bands[k];
            assert!(b.dof < 2.0 * b.bins as f64, "{b:?}");
            let t = road.spatial(nk);
            assert!((est.grr_m3[k] / t.rr - 1.0).abs() < 0.5, "band {k}");
        }
    }

    #[test]
    fn band_dof_matches_the_scatter_of_gaussian_realisations() {
        // Independent reference: the sample scatter of each band's value over many Gaussian
        // (random-amplitude) realisations of an n⁻² road, against √(2/ν).
        let road = class_b();
        let opts = SmoothedOptions {
            bands_per_octave: 3.0,
            min_bins: 8,
            ..SmoothedOptions::default()
        };
        let runs = 200;
        let mut vals: Vec<Vec<f64>> = Vec::new();
        let mut dofs = Vec::new();
        for seed in 0..runs {
            let mut o = SynthesisOptions::new(2048.0, 0.5, seed);
            o.realisation = Realisation::Gaussian;
            let p = synthesize(&road, &o).unwrap();
            let single = Profile::single_track(p.dx_m, p.right_m).unwrap();
            let est = smoothed_periodogram(&single, (0.011, 0.9), &opts).unwrap();
            dofs = est.bands.iter().map(|b| b.dof).collect();
            vals.push(est.grr_m3.clone());
        }
        for (b, dof) in dofs.iter().enumerate() {
            let v: Vec<f64> = vals.iter().map(|r| r[b]).collect();
            let mean = v.iter().sum::<f64>() / runs as f64;
            let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (runs - 1) as f64;
            let cv = var.sqrt() / mean;
            let want = (2.0 / dof).sqrt();
            // The sample CV of 200 draws scatters by about 1/√400 = 5 %; allow 20 %.
            assert!(
                (cv / want - 1.0).abs() < 0.2,
                "band {b}: cv {cv:.4}, √(2/ν) {want:.4}"
            );
        }
    }

    #[test]
    fn a_short_profile_resolves_from_eight_cycles_per_record() {
        let road = class_b();
        let p = synthesize(&road, &SynthesisOptions::new(500.0, 0.1, 1)).unwrap();
        let est = smoothed_periodogram(&p, road.band_cpm, &SmoothedOptions::default()).unwrap();
        assert!((est.lowest_resolved_cpm - 8.0 / 500.0).abs() < 1e-12);
        assert_eq!(est.bands[0].lo_cpm, est.lowest_resolved_cpm);
        // 20 m: resolved from 0.4 cycles/m, three bins to 0.5 cycles/m.
        let tiny = synthesize(&road, &SynthesisOptions::new(20.0, 0.1, 1)).unwrap();
        let e = smoothed_periodogram(&tiny, (0.011, 0.5), &SmoothedOptions::default()).unwrap_err();
        assert_eq!(e.key(), Some("band_cpm"));
    }

    #[test]
    fn options_are_checked() {
        let p = synthesize(&class_b(), &SynthesisOptions::new(500.0, 0.1, 1)).unwrap();
        let d = SmoothedOptions::default();
        for (o, key) in [
            (
                SmoothedOptions {
                    taper_fraction: 1.5,
                    ..d
                },
                "taper_fraction",
            ),
            (
                SmoothedOptions {
                    bands_per_octave: 0.0,
                    ..d
                },
                "bands_per_octave",
            ),
            (SmoothedOptions { min_bins: 0, ..d }, "min_bins"),
            (
                SmoothedOptions {
                    min_cycles: 0.5,
                    ..d
                },
                "min_cycles",
            ),
        ] {
            let e = smoothed_periodogram(&p, (0.011, 2.83), &o).unwrap_err();
            assert_eq!(e.key(), Some(key));
        }
    }
}
