//! The response PSDs of a vehicle's quantities at one speed, stored compactly.

use super::plan::PsdRow;

/// The response PSDs of every quantity of a vehicle at one speed, on the sweep's grid
/// (one-sided, unit²/Hz).
///
/// Stored compactly: a PSD is zero outside the road's band at this speed, so only the band is
/// kept; and a quantity whose FRF is a fixed multiple of another's (a velocity or acceleration
/// of a displacement, a tyre force of a tyre deflection) is kept as that multiple, its values
/// computed when read. [`SpeedPsds::row`] gives any quantity's PSD on the whole grid.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedPsds {
    /// The speed, m/s.
    pub speed_mps: f64,
    n_freqs: usize,
    support: (usize, usize),
    rows: Vec<PsdRow>,
}

impl SpeedPsds {
    pub(super) fn new(
        speed_mps: f64,
        n_freqs: usize,
        support: (usize, usize),
        rows: Vec<PsdRow>,
    ) -> Self {
        SpeedPsds {
            speed_mps,
            n_freqs,
            support,
            rows,
        }
    }

    /// Number of quantities.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no quantities.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The grid index range outside which every PSD at this speed is zero.
    pub fn support(&self) -> std::ops::Range<usize> {
        self.support.0..self.support.1
    }

    /// PSD of quantity `q` at grid index `k` (zero past the grid or the quantities).
    pub fn value(&self, q: usize, k: usize) -> f64 {
        let (k0, k1) = self.support;
        if k < k0 || k >= k1 {
            return 0.0;
        }
        match self.rows.get(q) {
            Some(PsdRow::Stored(v)) => v[k - k0],
            Some(PsdRow::Derived(d)) if d.of < q => d.at(k, self.value(d.of, k)),
            _ => 0.0,
        }
    }

    /// PSD of quantity `q` on the whole grid.
    pub fn row(&self, q: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.n_freqs];
        let (k0, k1) = self.support;
        self.fill_band(q, &mut out[k0..k1]);
        out
    }

    /// Writes quantity `q`'s values on the band into `out` (the same arithmetic as
    /// [`SpeedPsds::value`]).
    fn fill_band(&self, q: usize, out: &mut [f64]) {
        match self.rows.get(q) {
            Some(PsdRow::Stored(v)) => out.copy_from_slice(v),
            Some(PsdRow::Derived(d)) if d.of < q => {
                self.fill_band(d.of, out);
                d.apply(self.support.0, out);
            }
            _ => out.fill(0.0),
        }
    }

    /// Every quantity's PSD on the whole grid, `[quantity][k]`.
    pub fn rows(&self) -> Vec<Vec<f64>> {
        (0..self.rows.len()).map(|q| self.row(q)).collect()
    }

    /// The stored values of quantity `q` on the band, when it is stored rather than derived.
    pub(super) fn stored_band(&self, q: usize) -> Option<&[f64]> {
        match self.rows.get(q) {
            Some(PsdRow::Stored(v)) => Some(v),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::plan::Derived;
    use super::*;

    /// A compact PSD set reads back the same values by `value` and by `row`: stored values on
    /// the band, zeros outside, and derived rows as their multiple of the base.
    #[test]
    fn compact_psds_read_back_consistently() {
        let n = 10;
        let factors: std::sync::Arc<[f64]> = (0..n).map(|k| 1.0 + k as f64).collect();
        let psds = SpeedPsds::new(
            10.0,
            n,
            (2, 7),
            vec![
                PsdRow::Stored(vec![1.0, 2.0, 3.0, 4.0, 5.0]),
                PsdRow::Derived(Derived {
                    of: 0,
                    scale: 1.0,
                    factors: Some(factors.clone()),
                }),
                PsdRow::Derived(Derived {
                    of: 1,
                    scale: 0.5,
                    factors: None,
                }),
            ],
        );
        assert_eq!(psds.len(), 3);
        assert_eq!(psds.support(), 2..7);
        for q in 0..3 {
            let row = psds.row(q);
            assert_eq!(row.len(), n);
            for (k, &x) in row.iter().enumerate() {
                assert_eq!(x.to_bits(), psds.value(q, k).to_bits(), "q {q} k {k}");
                let base = if (2..7).contains(&k) {
                    (k - 1) as f64
                } else {
                    0.0
                };
                let want = match q {
                    0 => base,
                    1 => factors[k] * base,
                    _ => 0.5 * factors[k] * base,
                };
                assert_eq!(x, want, "q {q} k {k}");
            }
        }
        assert_eq!(psds.value(3, 4), 0.0);
        assert_eq!(psds.rows().len(), 3);
    }
}
