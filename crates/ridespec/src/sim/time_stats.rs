//! Statistics of the outputs over a run, kept as running sums so memory does not grow with
//! the run: whole-run [`TimeStats`] and the sliding-window [`RunningRms`].

use crate::error::{Error, Result};

/// Running statistics of each output over a whole run: mean, RMS about static equilibrium,
/// standard deviation about the mean, peak |y|, crest factor and vibration dose value.
#[derive(Debug, Clone)]
pub struct TimeStats {
    h: f64,
    n: u64,
    sum: Vec<f64>,
    sum2: Vec<f64>,
    sum4: Vec<f64>,
    peak: Vec<f64>,
}

/// The statistics of one output over a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuantityTimeStats {
    /// Time mean.
    pub mean: f64,
    /// RMS about static equilibrium, `√(mean y²)`.
    pub rms: f64,
    /// Standard deviation about the time mean.
    pub std: f64,
    /// Largest |y|.
    pub peak: f64,
    /// `peak / rms`.
    pub crest_factor: f64,
    /// Vibration dose value `(∫ y⁴ dt)^{1/4}` (unweighted; for an acceleration in m/s^1.75).
    pub vdv: f64,
}

impl TimeStats {
    /// Statistics of `r` outputs sampled every `h_s` seconds.
    pub fn new(r: usize, h_s: f64) -> Self {
        TimeStats {
            h: h_s,
            n: 0,
            sum: vec![0.0; r],
            sum2: vec![0.0; r],
            sum4: vec![0.0; r],
            peak: vec![0.0; r],
        }
    }

    /// Adds one sample of every output.
    pub fn push(&mut self, y: &[f64]) {
        self.n += 1;
        for (i, &v) in y.iter().enumerate().take(self.sum.len()) {
            let v2 = v * v;
            self.sum[i] += v;
            self.sum2[i] += v2;
            self.sum4[i] += v2 * v2;
            self.peak[i] = self.peak[i].max(v.abs());
        }
    }

    /// Number of samples so far.
    pub fn samples(&self) -> u64 {
        self.n
    }

    /// The statistics of every output.
    pub fn finish(&self) -> Vec<QuantityTimeStats> {
        let n = self.n.max(1) as f64;
        (0..self.sum.len())
            .map(|i| {
                let mean = self.sum[i] / n;
                let ms = self.sum2[i] / n;
                let rms = ms.sqrt();
                QuantityTimeStats {
                    mean,
                    rms,
                    std: (ms - mean * mean).max(0.0).sqrt(),
                    peak: self.peak[i],
                    crest_factor: if rms > 0.0 { self.peak[i] / rms } else { 0.0 },
                    vdv: (self.sum4[i] * self.h).powf(0.25),
                }
            })
            .collect()
    }
}

/// The RMS of each output over a sliding window, updated once per block: the window is
/// `blocks` blocks of `block_len` samples, its mean square the mean of the blocks' (summed
/// afresh each time, so nothing drifts). Memory: `blocks × r` values, whatever the run.
#[derive(Debug, Clone)]
pub struct RunningRms {
    block_len: usize,
    blocks: usize,
    r: usize,
    ring: Vec<f64>,
    current: Vec<f64>,
    in_block: usize,
    done_blocks: usize,
    just_completed: bool,
}

impl RunningRms {
    /// A window of `blocks × block_len` samples of `r` outputs.
    ///
    /// # Errors
    /// When `block_len` or `blocks` is zero.
    pub fn new(r: usize, block_len: usize, blocks: usize) -> Result<Self> {
        if block_len == 0 || blocks == 0 {
            return Err(Error::invalid(
                "window_s",
                "the running-RMS window needs at least one block of one sample",
            ));
        }
        Ok(RunningRms {
            block_len,
            blocks,
            r,
            ring: vec![0.0; r * blocks],
            current: vec![0.0; r],
            in_block: 0,
            done_blocks: 0,
            just_completed: false,
        })
    }

    /// Samples per window.
    pub fn window_len(&self) -> usize {
        self.block_len * self.blocks
    }

    /// Whether the last [`RunningRms::push`] completed a block.
    pub fn block_done(&self) -> bool {
        self.just_completed
    }

    /// Adds one sample; when it completes a block and the window is full, returns the RMS of
    /// every output over the window that ends with it.
    pub fn push(&mut self, y: &[f64]) -> Option<Vec<f64>> {
        for (c, &v) in self.current.iter_mut().zip(y) {
            *c += v * v;
        }
        self.in_block += 1;
        self.just_completed = self.in_block == self.block_len;
        if !self.just_completed {
            return None;
        }
        let slot = self.done_blocks % self.blocks;
        self.ring[slot * self.r..(slot + 1) * self.r].copy_from_slice(&self.current);
        self.current.iter_mut().for_each(|c| *c = 0.0);
        self.in_block = 0;
        self.done_blocks += 1;
        if self.done_blocks < self.blocks {
            return None;
        }
        let n = self.window_len() as f64;
        Some(
            (0..self.r)
                .map(|i| {
                    let s: f64 = (0..self.blocks).map(|b| self.ring[b * self.r + i]).sum();
                    (s / n).sqrt()
                })
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The block-wise running RMS against a brute-force mean over the last `blocks·block_len`
    /// samples; relative tolerance 1e-12.
    #[test]
    fn running_rms_matches_brute_force_window() {
        let (block, blocks) = (7, 5);
        let mut r = RunningRms::new(2, block, blocks).unwrap();
        let y: Vec<[f64; 2]> = (0..400)
            .map(|k| {
                let t = k as f64;
                [(0.37 * t).sin() + 0.1, (0.05 * t).cos() * t]
            })
            .collect();
        let mut seen = 0;
        for (k, s) in y.iter().enumerate() {
            if let Some(rms) = r.push(s) {
                seen += 1;
                assert!(r.block_done());
                assert_eq!((k + 1) % block, 0);
                let w = &y[k + 1 - block * blocks..=k];
                for i in 0..2 {
                    let ms: f64 = w.iter().map(|v| v[i] * v[i]).sum::<f64>() / w.len() as f64;
                    assert!((rms[i] - ms.sqrt()).abs() <= 1e-12 * ms.sqrt(), "{k} {i}");
                }
            }
        }
        assert_eq!(seen, 400 / block - blocks + 1);
        assert!(RunningRms::new(1, 0, 3).is_err());
    }
}
