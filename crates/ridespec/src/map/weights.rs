//! The driving that matters: speed weights from a speed histogram or a drive cycle, and a mix of
//! roads with occurrence weights (docs/maps.md).
//!
//! Both speed-weight functions put each speed they are given on the *nearest* speed of the
//! study's sweep (a tie goes to the lower sweep speed) and return one weight per sweep speed,
//! normalised to sum 1; they are what [`Study::speed_weights`](crate::study::Study) takes for
//! [`Aggregation::WeightedMean`].

use crate::error::{self, Error, Result};
use crate::road::RoadSpectrum;
use crate::study::Aggregation;

/// The index of the sweep speed nearest to `v` (ties to the lower one).
fn nearest(speeds_mps: &[f64], v: f64) -> usize {
    let mut best = 0;
    for (i, &s) in speeds_mps.iter().enumerate() {
        if (s - v).abs() < (speeds_mps[best] - v).abs() {
            best = i;
        }
    }
    best
}

/// Checks a sweep: non-empty, finite, positive.
fn check_sweep(speeds_mps: &[f64]) -> Result<()> {
    if speeds_mps.is_empty() {
        return Err(Error::invalid("speeds.list_mps", "the speed list is empty"));
    }
    for (i, &v) in speeds_mps.iter().enumerate() {
        error::positive(&format!("speeds.list_mps[{i}]"), v)?;
    }
    Ok(())
}

/// The sweep's range with a relative tolerance of 1e-9.
fn sweep_range(speeds_mps: &[f64]) -> (f64, f64) {
    let lo = speeds_mps.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = speeds_mps.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo * (1.0 - 1e-9), hi * (1.0 + 1e-9))
}

/// Normalises to sum 1, refusing a zero total.
fn normalised(key: &str, mut w: Vec<f64>) -> Result<Vec<f64>> {
    let total: f64 = w.iter().sum();
    if !(total > 0.0 && total.is_finite()) {
        return Err(Error::invalid(key, "the weights must not all be zero"));
    }
    for x in &mut w {
        *x /= total;
    }
    Ok(w)
}

/// Speed weights on the sweep `speeds_mps` from a speed histogram: `bins[i] = (speed_mps,
/// weight)` (a `speed_mps,weight` table, any positive scale). Each bin's weight goes to the
/// sweep speed nearest to its speed; the result has one weight per sweep speed and sums to 1.
///
/// # Errors
///
/// [`Error::InvalidParameter`] with key `{key}[i].speed_mps` or `{key}[i].weight` (`i` the
/// 0-based row of the table) for a value that is not finite, a negative weight, or a speed
/// outside the sweep's range; `{key}` for an empty table or weights that are all zero;
/// `speeds.list_mps[i]` for a bad sweep.
pub fn speed_weights_from_histogram(
    key: &str,
    speeds_mps: &[f64],
    bins: &[(f64, f64)],
) -> Result<Vec<f64>> {
    check_sweep(speeds_mps)?;
    if bins.is_empty() {
        return Err(Error::invalid(key, "the speed histogram has no rows"));
    }
    let (lo, hi) = sweep_range(speeds_mps);
    let mut w = vec![0.0; speeds_mps.len()];
    for (i, &(v, x)) in bins.iter().enumerate() {
        let kv = format!("{key}[{i}].speed_mps");
        error::finite(&kv, v)?;
        error::non_negative(&format!("{key}[{i}].weight"), x)?;
        if v < lo || v > hi {
            return Err(Error::invalid(
                kv,
                format!(
                    "speed {v} m/s is outside the sweep's {}–{} m/s",
                    lo / (1.0 - 1e-9),
                    hi / (1.0 + 1e-9)
                ),
            ));
        }
        w[nearest(speeds_mps, v)] += x;
    }
    normalised(key, w)
}

/// Speed weights on the sweep `speeds_mps` from a drive cycle: `samples[i] = (time_s,
/// speed_mps)` with strictly increasing times. The time spent at each sweep speed, with the
/// speed of a sample *held* until the next sample (sample-and-hold: interval i, from `time_s[i]`
/// to `time_s[i+1]`, counts at `speed_mps[i]`; the last sample carries no time), each interval
/// counted at the sweep speed nearest to its speed. Intervals at a speed below half the sweep's
/// lowest speed are standstill (a car at rest is not excited by the road) and are not counted.
/// The result has one weight per sweep speed and sums to 1 (the fraction of moving time).
///
/// # Errors
///
/// [`Error::InvalidParameter`] with key `{key}[i].time_s` or `{key}[i].speed_mps` (`i` the
/// 0-based row) for a value that is not finite, a time that does not increase, a negative
/// speed, or a speed above the sweep's highest (by more than half the last step); `{key}` for
/// fewer than 2 samples or no moving time; `speeds.list_mps[i]` for a bad sweep.
pub fn speed_weights_from_drive_cycle(
    key: &str,
    speeds_mps: &[f64],
    samples: &[(f64, f64)],
) -> Result<Vec<f64>> {
    check_sweep(speeds_mps)?;
    if samples.len() < 2 {
        return Err(Error::invalid(
            key,
            format!(
                "a drive cycle needs at least 2 samples, got {}",
                samples.len()
            ),
        ));
    }
    let mut sorted = speeds_mps.to_vec();
    sorted.sort_by(f64::total_cmp);
    let lowest = sorted[0];
    let top = sorted[sorted.len() - 1];
    let step = if sorted.len() > 1 {
        top - sorted[sorted.len() - 2]
    } else {
        top
    };
    let highest = top + 0.5 * step;
    for (i, &(t, v)) in samples.iter().enumerate() {
        error::finite(&format!("{key}[{i}].time_s"), t)?;
        let kv = format!("{key}[{i}].speed_mps");
        error::non_negative(&kv, v)?;
        if v > highest * (1.0 + 1e-9) {
            return Err(Error::invalid(
                kv,
                format!("speed {v} m/s is above the sweep's highest speed, {top} m/s"),
            ));
        }
        if i > 0 && t <= samples[i - 1].0 {
            return Err(Error::invalid(
                format!("{key}[{i}].time_s"),
                format!("times must increase: {t} s follows {} s", samples[i - 1].0),
            ));
        }
    }
    let mut w = vec![0.0; speeds_mps.len()];
    for pair in samples.windows(2) {
        let ((t0, v), (t1, _)) = (pair[0], pair[1]);
        if v < 0.5 * lowest {
            continue;
        }
        w[nearest(speeds_mps, v)] += t1 - t0;
    }
    normalised(key, w).map_err(|_| Error::invalid(key, "the drive cycle never moves"))
}

/// One road of a [`RoadMix`].
#[derive(Debug, Clone, PartialEq)]
pub struct MixRoad {
    /// A label for reports (`class-a`, `urban`).
    pub label: String,
    /// The road.
    pub road: RoadSpectrum,
    /// How often it is driven, any positive scale.
    pub weight: f64,
}

/// Roads with occurrence weights. A map over a mix aggregates each quantity over speeds on each
/// road (the study's aggregation), then takes the occurrence-weighted mean over the roads
/// (docs/maps.md: the RMS values are aggregated, and the mean squares are aggregated the same way
/// for the mean-square columns).
#[derive(Debug, Clone, PartialEq)]
pub struct RoadMix {
    roads: Vec<MixRoad>,
}

impl RoadMix {
    /// The mix, checked.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `map.roads` (no roads, or weights all zero),
    /// `map.roads[i].weight` (not finite or negative), `map.roads[i].label` (empty or repeated),
    /// or the road's own key (`map.roads[i].…`).
    pub fn new(roads: Vec<MixRoad>) -> Result<Self> {
        if roads.is_empty() {
            return Err(Error::invalid("map.roads", "the road mix has no roads"));
        }
        for (i, r) in roads.iter().enumerate() {
            error::non_negative(&format!("map.roads[{i}].weight"), r.weight)?;
            if r.label.is_empty() || roads[..i].iter().any(|o| o.label == r.label) {
                return Err(Error::invalid(
                    format!("map.roads[{i}].label"),
                    format!("the label `{}` is empty or used twice", r.label),
                ));
            }
            r.road.validate().map_err(|e| match e {
                Error::InvalidParameter { key, reason } => Error::InvalidParameter {
                    key: format!("map.roads[{i}].{key}"),
                    reason,
                },
                other => other,
            })?;
        }
        if roads.iter().map(|r| r.weight).sum::<f64>() <= 0.0 {
            return Err(Error::invalid(
                "map.roads",
                "the occurrence weights must not all be zero",
            ));
        }
        Ok(RoadMix { roads })
    }

    /// The study's road alone, weight 1.
    pub fn single(label: &str, road: RoadSpectrum) -> Self {
        RoadMix {
            roads: vec![MixRoad {
                label: label.to_string(),
                road,
                weight: 1.0,
            }],
        }
    }

    /// The roads.
    pub fn roads(&self) -> &[MixRoad] {
        &self.roads
    }

    /// The occurrence weights normalised to sum 1.
    pub fn fractions(&self) -> Vec<f64> {
        let total: f64 = self.roads.iter().map(|r| r.weight).sum();
        self.roads.iter().map(|r| r.weight / total).collect()
    }
}

/// A quantity's values over the speed sweep reduced to one number, exactly as the study's
/// vibration index reduces them: the mean, the maximum, or `Σ xᵢwᵢ / Σ wᵢ`.
pub(crate) fn over_speeds(
    aggregation: Aggregation,
    values: impl Iterator<Item = f64>,
    weights: Option<&[f64]>,
) -> f64 {
    match aggregation {
        Aggregation::Mean => {
            let (mut s, mut n) = (0.0, 0usize);
            for x in values {
                s += x;
                n += 1;
            }
            s / n as f64
        }
        Aggregation::Max => values.fold(f64::NEG_INFINITY, f64::max),
        Aggregation::WeightedMean => {
            let w = weights.unwrap_or(&[]);
            let sw: f64 = w.iter().sum();
            values.zip(w).map(|(x, w)| x * w).sum::<f64>() / sw
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SWEEP: [f64; 4] = [5.0, 10.0, 15.0, 20.0];

    /// By hand: 9.0 and 11.0 m/s go to 10, 12.5 (a tie) to 10, 20 to 20; total 8.
    #[test]
    fn histogram_weights_by_hand() {
        let w = speed_weights_from_histogram(
            "hist",
            &SWEEP,
            &[(9.0, 1.0), (11.0, 2.0), (12.5, 1.0), (20.0, 4.0)],
        )
        .unwrap();
        let want = [0.0, 4.0 / 8.0, 0.0, 4.0 / 8.0];
        for (a, b) in w.iter().zip(want) {
            assert!((a - b).abs() < 1e-15, "{w:?}");
        }
    }

    #[test]
    fn bad_histograms_name_the_row() {
        let cases: [(&[(f64, f64)], &str); 5] = [
            (&[(10.0, -1.0)], "hist[0].weight"),
            (&[(10.0, 1.0), (25.0, 1.0)], "hist[1].speed_mps"),
            (&[(4.0, 1.0)], "hist[0].speed_mps"),
            (&[(10.0, 0.0), (15.0, 0.0)], "hist"),
            (&[(f64::NAN, 1.0)], "hist[0].speed_mps"),
        ];
        for (bins, key) in cases {
            let err = speed_weights_from_histogram("hist", &SWEEP, bins).unwrap_err();
            assert_eq!(err.key(), Some(key), "{bins:?}");
        }
    }

    /// By hand, sample-and-hold: 0–10 s at 0 m/s (standstill, not counted), 10–15 s at 9.8
    /// (→ 10), 15–25 s at 14 (→ 15), 25–28 s at 21 (→ 20); the last sample carries no time.
    /// Moving time 5 + 10 + 3 = 18 s.
    #[test]
    fn drive_cycle_weights_by_hand() {
        let w = speed_weights_from_drive_cycle(
            "cycle",
            &SWEEP,
            &[
                (0.0, 0.0),
                (10.0, 9.8),
                (15.0, 14.0),
                (25.0, 21.0),
                (28.0, 3.0),
            ],
        )
        .unwrap();
        let want = [0.0, 5.0 / 18.0, 10.0 / 18.0, 3.0 / 18.0];
        for (a, b) in w.iter().zip(want) {
            assert!((a - b).abs() < 1e-15, "{w:?}");
        }
        for (samples, key) in [
            (vec![(0.0, 5.0), (0.0, 6.0)], "cycle[1].time_s"),
            (vec![(0.0, 5.0), (1.0, -6.0)], "cycle[1].speed_mps"),
            (vec![(0.0, 5.0), (1.0, 26.0)], "cycle[1].speed_mps"),
            (vec![(0.0, 5.0)], "cycle"),
            (vec![(0.0, 0.0), (5.0, 1.0)], "cycle"),
        ] {
            let err = speed_weights_from_drive_cycle("cycle", &SWEEP, &samples).unwrap_err();
            assert_eq!(err.key(), Some(key), "{samples:?}");
        }
    }

    #[test]
    fn road_mixes_are_checked() {
        let road = RoadSpectrum::paper_default(1.6).unwrap();
        let mix = |w: f64, label: &str| MixRoad {
            label: label.into(),
            road: road.clone(),
            weight: w,
        };
        assert_eq!(
            RoadMix::new(vec![mix(-1.0, "a")]).unwrap_err().key(),
            Some("map.roads[0].weight")
        );
        assert_eq!(
            RoadMix::new(vec![mix(1.0, "a"), mix(1.0, "a")])
                .unwrap_err()
                .key(),
            Some("map.roads[1].label")
        );
        assert_eq!(
            RoadMix::new(vec![mix(0.0, "a")]).unwrap_err().key(),
            Some("map.roads")
        );
        let m = RoadMix::new(vec![mix(1.0, "a"), mix(3.0, "b")]).unwrap();
        assert_eq!(m.fractions(), vec![0.25, 0.75]);
    }
}
