//! The response-spectra door: the PSD, mean square, RMS and spectral statistics of a vehicle's
//! quantities over a speed sweep on one road.
//!
//! Two layers, as in faer: [`ResponseSweep::new`] (or the verbs [`response_psd`] and
//! [`response_rms`]) for one vehicle, and underneath [`RoadSweep`] (the road side, shared by
//! every vehicle with the same road inputs) with [`ResponseSweep::new_in`] and
//! [`ResponseSweep::from_frf_in`], which take an explicit [`Workspace`] so that a sweep over many
//! vehicles reuses its buffers.
//!
//! ```
//! use ridespec::frf::FrequencyGrid;
//! use ridespec::model::full_car::outputs;
//! use ridespec::model::{Formulation, FullCar};
//! use ridespec::road::RoadSpectrum;
//! use ridespec::spectral::ResponseSweep;
//!
//! let car = FullCar::paper_ev();
//! let model = car.linear_model(Formulation::Consistent)?;
//! let road = RoadSpectrum::paper_default(car.track_width_m())?;
//! let grid = FrequencyGrid::new(0.1, 50.0, 512, Default::default())?;
//! let heave = outputs::body_displacements().swap_remove(0);
//! let sweep = ResponseSweep::new(
//!     &model, Formulation::Consistent, &road, &grid, &[10.0, 20.0], &[heave], None,
//! )?;
//! let rms = sweep.rms(); // [speed][quantity], m
//! assert!(rms[1][0] > rms[0][0]);
//! let psd = sweep.psds(0)?.row(0); // m²/Hz on the grid at 10 m/s
//! assert_eq!(psd.len(), 512);
//! # Ok::<(), ridespec::Error>(())
//! ```

use super::input_matrix::InputMatrix;
use super::kernel::SpectralKernel;
use super::plan::RowPlan;
use super::psds::SpeedPsds;
use super::quadrature::trapezoid_weights;
use super::speed_factors::{InputSpectra, SpectraTable, SpeedSweep};
use crate::error::{self, Error, Result};
use crate::frf::{FrequencyGrid, Frf};
use crate::model::{Formulation, LinearModel, OutputRow, RoadInput};
use crate::road::RoadSpectrum;
use crate::stats::SpectralStats;
use std::borrow::Cow;

/// Reusable storage of a [`ResponseSweep`]: the kernel coefficients (a few MB with every
/// quantity) and the system FRF. A caller that builds many sweeps (one per vehicle of a study,
/// one workspace per worker thread) passes the same workspace each time, so the buffers' pages
/// are reused instead of faulted in afresh.
#[derive(Debug, Default)]
pub struct Workspace {
    coefficients: Vec<f64>,
    frf: Vec<f64>,
}

impl Workspace {
    /// An empty workspace; the buffers grow on first use.
    pub fn new() -> Self {
        Self::default()
    }

    /// The FRF of `model` on `grid`, stored in the workspace's FRF buffer
    /// ([`Frf::compute_in`]); give it back with [`Workspace::recycle_frf`].
    ///
    /// # Errors
    ///
    /// As [`Frf::compute`]: a singular dynamic stiffness.
    pub fn frf(&mut self, model: &LinearModel, grid: &FrequencyGrid) -> Result<Frf> {
        Frf::compute_in(model, grid, std::mem::take(&mut self.frf))
    }

    /// Keeps an FRF's storage for the next [`Workspace::frf`].
    pub fn recycle_frf(&mut self, frf: Frf) {
        self.frf = frf.into_buffer();
    }
}

/// A quantity weighted in frequency: its PSD is `|W(f)|²` times the quantity's (an ISO 2631-1
/// comfort weighting, for example).
#[derive(Debug, Clone, PartialEq)]
pub struct WeightedQuantity {
    /// The unweighted quantity.
    pub quantity: OutputRow,
    /// `|W(f_k)|²` at every frequency of the sweep's grid.
    pub gain_sq: Vec<f64>,
}

/// A sum of weighted quantities, reported as one mean square `Σᵢ ∫ |Wᵢ(f)|²·Gᵢ(f) df`: the
/// square of ISO 2631-1's vibration total value `√(Σᵢ kᵢ²·a_wᵢ²)` when each term's `gain_sq`
/// is `kᵢ²·|Wᵢ|²`. It costs one row of the sweep's matrix product however many terms it has.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightedSum {
    /// The terms, each a quantity with its `|W(f_k)|²` (any constant factor folded in).
    pub terms: Vec<WeightedQuantity>,
}

/// The road side of a response sweep: the input layout, the grid with its quadrature weights,
/// the speeds and the road's input factors at every speed. It depends on the road inputs'
/// positions and tracks but not on the vehicle's dynamics, so one serves every vehicle of a
/// study.
#[derive(Debug, Clone)]
pub struct RoadSweep {
    layout: InputMatrix,
    road: RoadSpectrum,
    grid: FrequencyGrid,
    weights: Vec<f64>,
    speeds_mps: Vec<f64>,
    sweep: SpeedSweep,
    /// The road's spectra at every speed, shared with [`RoadSweep::for_inputs`].
    table: std::sync::Arc<SpectraTable>,
    formulation: Formulation,
    /// Per-speed factors kept for PSDs ([`RoadSweep::keep_psds_at`]).
    psd_factors: Vec<Option<InputSpectra>>,
}

impl RoadSweep {
    /// The road side for vehicles with road inputs `inputs` in `formulation`, on `grid`, at
    /// `speeds_mps`; mean squares integrate over `band_hz` (inclusive; `None`: the whole grid)
    /// with trapezoidal weights.
    ///
    /// # Errors
    /// An invalid road, a speed that is not positive, a band that is not an interval, or a paper-as-printed
    /// formulation for inputs other than the full car's four.
    pub fn new(
        inputs: &[RoadInput],
        formulation: Formulation,
        road: &RoadSpectrum,
        grid: &FrequencyGrid,
        speeds_mps: &[f64],
        band_hz: Option<(f64, f64)>,
    ) -> Result<Self> {
        road.validate()?;
        if let Some((lo, hi)) = band_hz {
            error::band("band_hz", lo, hi)?;
        }
        let freqs = grid.freqs_hz();
        let weights = trapezoid_weights(freqs, band_hz);
        let layout = InputMatrix::for_road(inputs, formulation, road)?;
        let table = SpectraTable::new(road, freqs, speeds_mps)?;
        let sweep = SpeedSweep::from_table(&layout, road, &table, freqs, speeds_mps, &weights)?;
        Ok(RoadSweep {
            layout,
            road: road.clone(),
            grid: grid.clone(),
            weights,
            speeds_mps: speeds_mps.to_vec(),
            sweep,
            table: std::sync::Arc::new(table),
            formulation,
            psd_factors: vec![None; speeds_mps.len()],
        })
    }

    /// The same road, grid, speeds and band for vehicles with other road inputs (another
    /// wheelbase): the road's spectra are reused, only the lags and the factors are new. The
    /// numbers are those of [`RoadSweep::new`] for `inputs`.
    ///
    /// # Errors
    /// As [`RoadSweep::new`].
    pub fn for_inputs(&self, inputs: &[RoadInput]) -> Result<Self> {
        let layout = InputMatrix::for_road(inputs, self.formulation, &self.road)?;
        let sweep = SpeedSweep::from_table(
            &layout,
            &self.road,
            &self.table,
            self.grid.freqs_hz(),
            &self.speeds_mps,
            &self.weights,
        )?;
        Ok(RoadSweep {
            layout,
            road: self.road.clone(),
            grid: self.grid.clone(),
            weights: self.weights.clone(),
            speeds_mps: self.speeds_mps.clone(),
            sweep,
            table: self.table.clone(),
            formulation: self.formulation,
            psd_factors: vec![None; self.speeds_mps.len()],
        })
    }

    /// Computes the per-speed factors of the speeds at `speed_indices` once (in parallel), so
    /// that [`ResponseSweep::psds`] at those speeds shares them across vehicles.
    ///
    /// # Errors
    /// An index past the speeds.
    pub fn keep_psds_at(&mut self, speed_indices: &[usize]) -> Result<()> {
        use rayon::prelude::*;
        let n = self.speeds_mps.len();
        if let Some(&s) = speed_indices.iter().find(|&&s| s >= n) {
            return Err(Error::invalid(
                "speed",
                format!("speed index {s} is past the sweep's {n} speeds"),
            ));
        }
        let factors: Vec<InputSpectra> = speed_indices
            .par_iter()
            .map(|&s| self.factors_at(s))
            .collect::<Result<_>>()?;
        for (&s, f) in speed_indices.iter().zip(factors) {
            self.psd_factors[s] = Some(f);
        }
        Ok(())
    }

    fn factors_at(&self, s: usize) -> Result<InputSpectra> {
        InputSpectra::new(
            &self.layout,
            &self.road,
            self.grid.freqs_hz(),
            self.speeds_mps[s],
            &self.weights,
        )
    }

    /// The speeds, m/s.
    pub fn speeds_mps(&self) -> &[f64] {
        &self.speeds_mps
    }

    /// The grid, Hz.
    pub fn freqs_hz(&self) -> &[f64] {
        self.grid.freqs_hz()
    }

    /// The grid.
    pub fn grid(&self) -> &FrequencyGrid {
        &self.grid
    }

    /// The quadrature weights of the mean squares (zero outside the integration band).
    pub fn quad_weights(&self) -> &[f64] {
        &self.weights
    }

    /// The inputs' layout of the quadratic form (what the road factors were built for).
    pub fn layout(&self) -> &InputMatrix {
        &self.layout
    }

    /// Cross mean squares of pairs of FRF rows, `[speed][pair]`:
    /// `∫ Re(a G_uu bᴴ + b G_uu aᴴ)/2 df` over the integration band, with each row given
    /// frequency-major on this road side's grid (`h_j(f_k)` at `k·n_inputs + j`). For `a = b`
    /// it is the mean square of that row; for `a = ∂h/∂p`, `b = h` twice it is `∂(∫G_y df)/∂p`
    /// at fixed road factors (docs/conventions.md#rms). One matrix product, as
    /// [`ResponseSweep::mean_squares`].
    ///
    /// # Errors
    /// [`Error::Length`] when a row does not have one value per grid frequency and input.
    pub fn cross_mean_squares(
        &self,
        pairs: &[(&[crate::linalg::C64], &[crate::linalg::C64])],
    ) -> Result<Vec<Vec<f64>>> {
        let kernel =
            SpectralKernel::from_cross_pairs(&self.layout, self.grid.freqs_hz().len(), pairs)?;
        Ok(kernel.mean_squares(&self.sweep))
    }
}

/// The response spectra of one vehicle's quantities over a speed sweep on one road:
/// `G_y = h G_uu hᴴ` for every quantity (one-sided, unit²/Hz, cross-spectra `∝ E[X·Y*]`; see
/// docs/conventions.md), with mean squares `∫ G_y df` over the integration band.
///
/// The quantities are indexed in order, followed by the weighted quantities.
#[derive(Debug, Clone)]
pub struct ResponseSweep<'r> {
    road: Cow<'r, RoadSweep>,
    plan: RowPlan,
    kernel: SpectralKernel,
    n_quantities: usize,
    n_weighted: usize,
}

impl ResponseSweep<'static> {
    /// The sweep of `quantities` of `model` on `road`, on `grid`, at `speeds_mps`, integrated
    /// over `band_hz` (`None`: the whole grid), with a workspace of its own.
    ///
    /// # Errors
    /// As [`RoadSweep::new`] and [`ResponseSweep::from_frf_in`]; a singular dynamic stiffness.
    pub fn new(
        model: &LinearModel,
        formulation: Formulation,
        road: &RoadSpectrum,
        grid: &FrequencyGrid,
        speeds_mps: &[f64],
        quantities: &[OutputRow],
        band_hz: Option<(f64, f64)>,
    ) -> Result<Self> {
        let road = RoadSweep::new(&model.inputs, formulation, road, grid, speeds_mps, band_hz)?;
        let mut ws = Workspace::new();
        let frf = ws.frf(model, grid)?;
        let s = ResponseSweep::build(Cow::Owned(road), &frf, quantities, &[], &mut ws)?;
        Ok(s)
    }
}

impl<'r> ResponseSweep<'r> {
    /// [`ResponseSweep::new`] on a shared road side, computing the FRF in `ws`.
    ///
    /// # Errors
    /// As [`ResponseSweep::from_frf_in`]; a singular dynamic stiffness.
    pub fn new_in(
        road: &'r RoadSweep,
        model: &LinearModel,
        quantities: &[OutputRow],
        weighted: &[WeightedQuantity],
        ws: &mut Workspace,
    ) -> Result<Self> {
        let frf = ws.frf(model, &road.grid)?;
        let s = Self::from_frf_in(road, &frf, quantities, weighted, ws);
        ws.recycle_frf(frf);
        s
    }

    /// The sweep from a system FRF on the road side's grid, storing the kernel coefficients in
    /// `ws` (give them back with [`ResponseSweep::recycle`]).
    ///
    /// # Errors
    /// An FRF on another grid or with other inputs than the road side's, a quantity of other
    /// dimensions than the FRF, or weights of the wrong length.
    pub fn from_frf_in(
        road: &'r RoadSweep,
        frf: &Frf,
        quantities: &[OutputRow],
        weighted: &[WeightedQuantity],
        ws: &mut Workspace,
    ) -> Result<Self> {
        Self::build(Cow::Borrowed(road), frf, quantities, weighted, ws)
    }

    fn build(
        road: Cow<'r, RoadSweep>,
        frf: &Frf,
        quantities: &[OutputRow],
        weighted: &[WeightedQuantity],
        ws: &mut Workspace,
    ) -> Result<Self> {
        check_sweep_inputs(&road, frf, weighted)?;
        let omega: Vec<f64> = road
            .freqs_hz()
            .iter()
            .map(|f| 2.0 * std::f64::consts::PI * f)
            .collect();
        let plan = RowPlan::new(quantities, weighted, &omega);
        let kernel = SpectralKernel::from_rows_in(
            &road.layout,
            &plan.kernel_rows(frf),
            std::mem::take(&mut ws.coefficients),
        )?;
        Ok(ResponseSweep {
            road,
            plan,
            kernel,
            n_quantities: quantities.len(),
            n_weighted: weighted.len(),
        })
    }

    /// Gives the kernel's storage back to `ws` for the next sweep.
    pub fn recycle(self, ws: &mut Workspace) {
        ws.coefficients = self.kernel.into_buffer();
    }

    /// The road side.
    pub fn road(&self) -> &RoadSweep {
        &self.road
    }

    /// Mean squares `∫ G_y df` over the integration band, `[speed][quantity]` (the quantities,
    /// then the weighted quantities), as one matrix product.
    pub fn mean_squares(&self) -> Vec<Vec<f64>> {
        let (nq, nw) = (self.n_quantities, self.n_weighted);
        let weighted_at = self.plan.len() - nw;
        self.kernel
            .mean_squares(&self.road.sweep)
            .into_iter()
            .map(|row| {
                let mut out = Vec::with_capacity(nq + nw);
                out.extend_from_slice(&row[..nq]);
                out.extend_from_slice(&row[weighted_at..]);
                out
            })
            .collect()
    }

    /// RMS values `√(∫ G_y df)` about the static equilibrium, `[speed][quantity]` as
    /// [`ResponseSweep::mean_squares`].
    pub fn rms(&self) -> Vec<Vec<f64>> {
        self.mean_squares()
            .into_iter()
            .map(|row| row.into_iter().map(|ms| ms.max(0.0).sqrt()).collect())
            .collect()
    }

    /// The PSDs of the (unweighted) quantities at the speed of index `speed`, on the grid.
    ///
    /// # Errors
    /// An index past the speeds.
    pub fn psds(&self, speed: usize) -> Result<SpeedPsds> {
        let road = &self.road;
        let Some(&v) = road.speeds_mps.get(speed) else {
            return Err(Error::invalid(
                "speed",
                format!(
                    "speed index {speed} is past the sweep's {} speeds",
                    road.speeds_mps.len()
                ),
            ));
        };
        let fresh;
        let factors = match &road.psd_factors[speed] {
            Some(f) => f,
            None => {
                fresh = road.factors_at(speed)?;
                &fresh
            }
        };
        Ok(self.plan.psds(
            &self.kernel,
            factors,
            v,
            self.n_quantities,
            road.freqs_hz().len(),
        ))
    }

    /// The PSD of quantity `q` at the speed of index `speed`, on the whole grid.
    ///
    /// # Errors
    /// An index past the speeds or the quantities.
    pub fn psd(&self, q: usize, speed: usize) -> Result<Vec<f64>> {
        if q >= self.n_quantities {
            return Err(Error::invalid(
                "quantity",
                format!(
                    "quantity index {q} is past the {} quantities",
                    self.n_quantities
                ),
            ));
        }
        Ok(self.psds(speed)?.row(q))
    }

    /// The spectral moments and derived statistics of every quantity from its PSDs `psds` (from
    /// [`ResponseSweep::psds`]), with the integration band's quadrature weights.
    pub fn spectral_stats(&self, psds: &SpeedPsds) -> Vec<SpectralStats> {
        self.plan
            .spectral_stats(psds, self.road.freqs_hz(), &self.road.weights)
    }
}

/// The mean squares of many vehicles on one road side at once: each vehicle's kernel rows are
/// appended ([`SweepBlock::push`]), then one matrix product gives every vehicle's mean squares
/// at every speed ([`SweepBlock::mean_squares`]). The numbers are those of
/// [`ResponseSweep::mean_squares`] for each vehicle alone; a map of battery positions uses it a
/// block of positions at a time, so the product is large enough to run at the kernel's speed.
#[derive(Debug)]
pub struct SweepBlock<'r> {
    road: &'r RoadSweep,
    omega: Vec<f64>,
    kernel: SpectralKernel,
    /// Per vehicle: (first kernel output, outputs, quantities, weighted quantities and sums).
    vehicles: Vec<(usize, usize, usize, usize)>,
}

impl<'r> SweepBlock<'r> {
    /// An empty block on `road`, storing its coefficients in `ws` (give them back with
    /// [`SweepBlock::recycle`]).
    pub fn new(road: &'r RoadSweep, ws: &mut Workspace) -> Self {
        let omega = road
            .freqs_hz()
            .iter()
            .map(|f| 2.0 * std::f64::consts::PI * f)
            .collect();
        SweepBlock {
            road,
            omega,
            kernel: SpectralKernel::empty_in(&road.layout, std::mem::take(&mut ws.coefficients)),
            vehicles: Vec::new(),
        }
    }

    /// Adds a vehicle: its system FRF on the road side's grid, its quantities and weighted
    /// quantities (as [`ResponseSweep::from_frf_in`]).
    ///
    /// # Errors
    /// As [`ResponseSweep::from_frf_in`].
    pub fn push(
        &mut self,
        frf: &Frf,
        quantities: &[OutputRow],
        weighted: &[WeightedQuantity],
    ) -> Result<()> {
        self.push_with_sums(frf, quantities, weighted, &[])
    }

    /// [`SweepBlock::push`] with sums of weighted quantities after the weighted quantities,
    /// one mean square each.
    ///
    /// # Errors
    /// As [`SweepBlock::push`], and [`Error::Length`] for a term's `gain_sq` off the grid.
    pub fn push_with_sums(
        &mut self,
        frf: &Frf,
        quantities: &[OutputRow],
        weighted: &[WeightedQuantity],
        sums: &[WeightedSum],
    ) -> Result<()> {
        check_sweep_inputs(self.road, frf, weighted)?;
        for s in sums {
            check_sweep_inputs(self.road, frf, &s.terms)?;
        }
        let plan = RowPlan::with_sums(quantities, weighted, sums, &self.omega);
        let first = self.kernel.n_outputs();
        self.kernel
            .append_rows(&self.road.layout, &plan.kernel_rows(frf))?;
        self.vehicles.push((
            first,
            plan.len(),
            quantities.len(),
            weighted.len() + sums.len(),
        ));
        Ok(())
    }

    /// Number of vehicles in the block.
    pub fn len(&self) -> usize {
        self.vehicles.len()
    }

    /// Whether the block has no vehicle.
    pub fn is_empty(&self) -> bool {
        self.vehicles.is_empty()
    }

    /// Mean squares `[vehicle][speed][quantity]` (each vehicle's quantities, then its weighted
    /// quantities, then its sums), as one matrix product.
    pub fn mean_squares(&self) -> Vec<Vec<Vec<f64>>> {
        let all = self.kernel.mean_squares(&self.road.sweep);
        self.vehicles
            .iter()
            .map(|&(first, len, nq, nw)| {
                all.iter()
                    .map(|row| {
                        let mut out = Vec::with_capacity(nq + nw);
                        out.extend_from_slice(&row[first..first + nq]);
                        out.extend_from_slice(&row[first + len - nw..first + len]);
                        out
                    })
                    .collect()
            })
            .collect()
    }

    /// Empties the block, keeping its storage.
    pub fn clear(&mut self) {
        let buffer = std::mem::replace(
            &mut self.kernel,
            SpectralKernel::empty_in(&self.road.layout, Vec::new()),
        )
        .into_buffer();
        self.kernel = SpectralKernel::empty_in(&self.road.layout, buffer);
        self.vehicles.clear();
    }

    /// Gives the kernel's storage back to `ws`.
    pub fn recycle(self, ws: &mut Workspace) {
        ws.coefficients = self.kernel.into_buffer();
    }
}

/// The checks of a vehicle's FRF and weighted quantities against a road side.
fn check_sweep_inputs(road: &RoadSweep, frf: &Frf, weighted: &[WeightedQuantity]) -> Result<()> {
    if frf.freqs_hz() != road.freqs_hz() {
        return Err(Error::invalid(
            "frf",
            "the FRF is not on the road sweep's frequency grid",
        ));
    }
    for (i, w) in weighted.iter().enumerate() {
        if w.gain_sq.len() != road.freqs_hz().len() {
            return Err(Error::Length {
                what: format!("gain_sq of weighted quantity {i}"),
                expected: road.freqs_hz().len(),
                found: w.gain_sq.len(),
            });
        }
    }
    Ok(())
}

/// The response PSD of `quantity` of `model` on `road` at `speed_mps`, on `grid` (one-sided,
/// unit²/Hz).
///
/// # Errors
/// As [`ResponseSweep::new`].
pub fn response_psd(
    model: &LinearModel,
    formulation: Formulation,
    road: &RoadSpectrum,
    grid: &FrequencyGrid,
    speed_mps: f64,
    quantity: &OutputRow,
) -> Result<Vec<f64>> {
    let sweep = ResponseSweep::new(
        model,
        formulation,
        road,
        grid,
        &[speed_mps],
        std::slice::from_ref(quantity),
        None,
    )?;
    sweep.psd(0, 0)
}

/// The RMS of `quantities` of `model` on `road` at every speed, `[speed][quantity]`, from their
/// PSDs on `grid` integrated over `band_hz` (`None`: the whole grid).
///
/// # Errors
/// As [`ResponseSweep::new`].
pub fn response_rms(
    model: &LinearModel,
    formulation: Formulation,
    road: &RoadSpectrum,
    grid: &FrequencyGrid,
    speeds_mps: &[f64],
    quantities: &[OutputRow],
    band_hz: Option<(f64, f64)>,
) -> Result<Vec<Vec<f64>>> {
    Ok(ResponseSweep::new(
        model,
        formulation,
        road,
        grid,
        speeds_mps,
        quantities,
        band_hz,
    )?
    .rms())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conventions::Track;
    use crate::linalg::C64;
    use crate::model::full_car::outputs;
    use crate::model::FullCar;
    use crate::road::TwoTrackSpectra;

    /// A block of vehicles gives each vehicle's mean squares as its own sweep does (the
    /// quantities, then the weighted ones), for vehicles whose plans differ (a battery row that
    /// is a multiple of heave at the CG and not elsewhere), and again after `clear`.
    #[test]
    fn sweep_blocks_equal_single_sweeps() {
        let grid = FrequencyGrid::new(0.1, 60.0, 150, Default::default()).unwrap();
        let car = FullCar::paper_ev();
        let road = RoadSpectrum::paper_default(car.track_width_m()).unwrap();
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let side = RoadSweep::new(
            &model.inputs,
            Formulation::Consistent,
            &road,
            &grid,
            &[7.0, 19.0, 33.0],
            None,
        )
        .unwrap();
        let weighted = vec![WeightedQuantity {
            quantity: outputs::body_rates().swap_remove(4),
            gain_sq: grid.freqs_hz().iter().map(|f| 1.0 / (1.0 + f)).collect(),
        }];
        let mut ws = Workspace::new();
        let mut block = SweepBlock::new(&side, &mut ws);
        let mut want = Vec::new();
        for round in 0..2 {
            block.clear();
            want.clear();
            for (e, f) in [(0.0, 0.0), (0.4, -0.3), (-0.7, 0.2)] {
                let car = car.with_battery_at(e + 0.1 * round as f64, f);
                let model = car.linear_model(Formulation::Consistent).unwrap();
                let q = crate::statics::static_equilibrium(&model).unwrap();
                let rows = outputs::catalogue(&car, &q, &[]);
                let frf = Frf::compute(&model, &grid).unwrap();
                block.push(&frf, &rows, &weighted).unwrap();
                let mut own = Workspace::new();
                let single =
                    ResponseSweep::from_frf_in(&side, &frf, &rows, &weighted, &mut own).unwrap();
                want.push(single.mean_squares());
            }
            let got = block.mean_squares();
            assert_eq!(got.len(), 3);
            for (g, w) in got.iter().zip(&want) {
                for (gs, ws) in g.iter().zip(w) {
                    assert_eq!(gs.len(), ws.len());
                    for (a, b) in gs.iter().zip(ws) {
                        assert!((a - b).abs() <= 1e-12 * b.abs().max(1e-300), "{a} vs {b}");
                    }
                }
            }
        }
        block.recycle(&mut ws);
    }

    /// A road side moved to another wheelbase (`for_inputs`) gives the mean squares of a road
    /// side built for that wheelbase from the start, bit for bit, and differs from the
    /// original's.
    #[test]
    fn road_sides_for_other_inputs_equal_fresh_ones() {
        let grid = FrequencyGrid::new(0.1, 60.0, 150, Default::default()).unwrap();
        let car = FullCar::paper_ev();
        let road = RoadSpectrum::paper_default(car.track_width_m()).unwrap();
        let speeds = [4.0, 21.0];
        let long = FullCar {
            a_m: car.a_m * 1.1,
            ..car.clone()
        };
        let side = |c: &FullCar| {
            let m = c.linear_model(Formulation::Consistent).unwrap();
            RoadSweep::new(
                &m.inputs,
                Formulation::Consistent,
                &road,
                &grid,
                &speeds,
                None,
            )
            .unwrap()
        };
        let model = long.linear_model(Formulation::Consistent).unwrap();
        let moved = side(&car).for_inputs(&model.inputs).unwrap();
        let fresh = side(&long);
        let frf = Frf::compute(&model, &grid).unwrap();
        let rows = outputs::body_displacements();
        let ms = |s: &RoadSweep| {
            ResponseSweep::from_frf_in(s, &frf, &rows, &[], &mut Workspace::new())
                .unwrap()
                .mean_squares()
        };
        assert_eq!(ms(&moved), ms(&fresh));
        assert_ne!(ms(&side(&car)), ms(&fresh));
    }

    /// `h G_uu hᴴ` at one frequency with `G_uu` written out entry by entry from the road's
    /// temporal spectra: `G_uu[i][j] = G_{track(i),track(j)}·e^{−j2πf(x_j − x_i)/v}`,
    /// `G_LR ∝ E[L·R*]`, `G_RL = conj(G_LR)`.
    fn direct_psd(h: &[C64], inputs: &[RoadInput], s: &TwoTrackSpectra, f: f64, v: f64) -> f64 {
        let g = |a: Track, b: Track| match (a, b) {
            (Track::Right, Track::Right) => C64::new(s.rr, 0.0),
            (Track::Left, Track::Left) => C64::new(s.ll, 0.0),
            (Track::Left, Track::Right) => s.lr,
            (Track::Right, Track::Left) => s.lr.conj(),
        };
        let mut y = C64::new(0.0, 0.0);
        for (i, a) in inputs.iter().enumerate() {
            for (j, b) in inputs.iter().enumerate() {
                let lag = b.x_m - a.x_m;
                let e = C64::from_polar(1.0, -2.0 * std::f64::consts::PI * f * lag / v);
                y += h[i] * g(a.track, b.track) * e * h[j].conj();
            }
        }
        y.re
    }

    fn setup() -> (FullCar, LinearModel, RoadSpectrum, FrequencyGrid) {
        let car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let road = RoadSpectrum::paper_default(car.track_width_m()).unwrap();
        let grid = FrequencyGrid::new(0.05, 60.0, 700, Default::default()).unwrap();
        (car, model, road, grid)
    }

    /// The door's PSD and RMS of heave, roll and pitch equal the quadratic form evaluated
    /// directly from the FRF and the road's temporal spectra, at two speeds, to 1e-12 of the
    /// PSD's peak; the RMS is the trapezoidal integral of the direct PSD.
    #[test]
    fn door_matches_direct_quadratic_form() {
        let (_, model, road, grid) = setup();
        let f = grid.freqs_hz();
        let rows = outputs::body_displacements();
        let speeds = [7.0, 25.0];
        let sweep = ResponseSweep::new(
            &model,
            Formulation::Consistent,
            &road,
            &grid,
            &speeds,
            &rows,
            None,
        )
        .unwrap();
        let rms = sweep.rms();
        let frf = Frf::compute(&model, &grid).unwrap();
        let w = trapezoid_weights(f, None);
        for (s, &v) in speeds.iter().enumerate() {
            for (q, row) in rows.iter().enumerate() {
                let h = frf.output(row).unwrap();
                let direct: Vec<f64> = (0..f.len())
                    .map(|k| direct_psd(h.at(k), &model.inputs, &road.temporal(f[k], v), f[k], v))
                    .collect();
                let door = sweep.psd(q, s).unwrap();
                let peak = direct.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                assert!(peak > 0.0);
                for (k, (a, b)) in door.iter().zip(&direct).enumerate() {
                    assert!(
                        (a - b).abs() <= 1e-12 * peak,
                        "{} v {v} k {k}: {a} vs {b}",
                        row.name
                    );
                }
                let want = rms_of(&direct, &w);
                assert!(
                    (rms[s][q] - want).abs() <= 1e-12 * want,
                    "{} v {v}: {} vs {want}",
                    row.name,
                    rms[s][q]
                );
            }
        }
        assert!(sweep.psd(3, 0).is_err() && sweep.psds(2).is_err());
    }

    /// A sum of weighted quantities is one mean square equal to the sum of the terms' weighted
    /// mean squares from the direct quadratic form, whether a term is a multiple of a quantity
    /// of the block (roll acceleration of roll) or is evaluated for the sum alone (a body
    /// point's acceleration); the quantities and a weighted quantity before it keep their
    /// values.
    #[test]
    fn weighted_sums_equal_the_sum_of_direct_weighted_mean_squares() {
        let (_, model, road, grid) = setup();
        let f = grid.freqs_hz();
        let speeds = [9.0, 31.0];
        let side = RoadSweep::new(
            &model.inputs,
            Formulation::Consistent,
            &road,
            &grid,
            &speeds,
            None,
        )
        .unwrap();
        let frf = Frf::compute(&model, &grid).unwrap();
        let rows = outputs::body_displacements();
        let rates = outputs::body_rates();
        let roll_acc = rates
            .iter()
            .find(|r| r.name == "roll_acc_rad_s2")
            .unwrap()
            .clone();
        let point = outputs::BodyPoint {
            name: "p".into(),
            x_m: 0.4,
            y_m: 0.35,
        };
        let point_acc = outputs::body_point_motion(&point).swap_remove(2);
        assert!(rows.iter().all(|r| point_acc.proportional_to(r).is_none()));
        assert_eq!(roll_acc.proportional_to(&rows[1]).map(|(_, p)| p), Some(2));
        let gain = |c: f64| -> Vec<f64> { f.iter().map(|x| c / (1.0 + x * x)).collect() };
        let weighted = vec![WeightedQuantity {
            quantity: roll_acc.clone(),
            gain_sq: gain(2.0),
        }];
        let sum = WeightedSum {
            terms: vec![
                WeightedQuantity {
                    quantity: point_acc.clone(),
                    gain_sq: gain(1.0),
                },
                WeightedQuantity {
                    quantity: roll_acc.clone(),
                    gain_sq: gain(0.4),
                },
            ],
        };
        let mut ws = Workspace::new();
        let mut block = SweepBlock::new(&side, &mut ws);
        block
            .push_with_sums(&frf, &rows, &weighted, std::slice::from_ref(&sum))
            .unwrap();
        let got = &block.mean_squares()[0];
        let w = trapezoid_weights(f, None);
        for (s, &v) in speeds.iter().enumerate() {
            let weighted_ms = |row: &OutputRow, g: &[f64]| -> f64 {
                let h = frf.output(row).unwrap();
                (0..f.len())
                    .map(|k| {
                        g[k] * w[k]
                            * direct_psd(h.at(k), &model.inputs, &road.temporal(f[k], v), f[k], v)
                    })
                    .sum()
            };
            let ones = vec![1.0; f.len()];
            let mut want: Vec<f64> = rows.iter().map(|r| weighted_ms(r, &ones)).collect();
            want.push(weighted_ms(&roll_acc, &gain(2.0)));
            want.push(weighted_ms(&point_acc, &gain(1.0)) + weighted_ms(&roll_acc, &gain(0.4)));
            assert_eq!(got[s].len(), want.len());
            for (q, (a, b)) in got[s].iter().zip(&want).enumerate() {
                assert!(*b > 0.0);
                assert!((a - b).abs() <= 1e-11 * b, "v {v} q {q}: {a} vs {b}");
            }
        }
        let bad = WeightedSum {
            terms: vec![WeightedQuantity {
                quantity: roll_acc,
                gain_sq: vec![1.0; 3],
            }],
        };
        assert!(block.push_with_sums(&frf, &rows, &[], &[bad]).is_err());
        block.recycle(&mut ws);
    }

    fn rms_of(psd: &[f64], w: &[f64]) -> f64 {
        psd.iter().zip(w).map(|(g, w)| g * w).sum::<f64>().sqrt()
    }

    /// A quantity planned as a multiple of another (heave acceleration of heave, a tyre force
    /// of its tyre deflection) has the PSD `s²ω^{2p}` times the directly computed PSD of its
    /// base, and the matching mean square; its spectral moments agree with those of that PSD.
    #[test]
    fn multiple_rows_equal_their_multiple_of_the_direct_base() {
        let (car, model, road, grid) = setup();
        let f = grid.freqs_hz();
        let static_q = crate::statics::static_equilibrium(&model).unwrap();
        let all = outputs::catalogue(&car, &static_q, &[]);
        let find = |n: &str| all.iter().find(|r| r.name == n).unwrap().clone();
        let (heave, acc) = (find("heave_m"), find("heave_acc_m_s2"));
        let (defl, force) = (find("tyre_deflection_fr_m"), find("tyre_force_fr_n"));
        assert_eq!(acc.proportional_to(&heave).map(|(_, p)| p), Some(2));
        let (kt, p0) = force.proportional_to(&defl).unwrap();
        assert_eq!(p0, 0);
        let rows = [heave.clone(), acc, defl.clone(), force];
        let v = 15.0;
        let sweep = ResponseSweep::new(
            &model,
            Formulation::Consistent,
            &road,
            &grid,
            &[v],
            &rows,
            None,
        )
        .unwrap();
        let frf = Frf::compute(&model, &grid).unwrap();
        let w = trapezoid_weights(f, None);
        let direct = |row: &OutputRow| -> Vec<f64> {
            let h = frf.output(row).unwrap();
            (0..f.len())
                .map(|k| direct_psd(h.at(k), &model.inputs, &road.temporal(f[k], v), f[k], v))
                .collect()
        };
        let two_pi = 2.0 * std::f64::consts::PI;
        let want_acc: Vec<f64> = direct(&heave)
            .iter()
            .zip(f)
            .map(|(g, f)| (two_pi * f).powi(4) * g)
            .collect();
        let want_force: Vec<f64> = direct(&defl).iter().map(|g| kt * kt * g).collect();
        let psds = sweep.psds(0).unwrap();
        let ms = &sweep.mean_squares()[0];
        let stats = sweep.spectral_stats(&psds);
        for (q, want) in [(1, want_acc), (3, want_force)] {
            let got = psds.row(q);
            let peak = want.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            for (k, (a, b)) in got.iter().zip(&want).enumerate() {
                assert!((a - b).abs() <= 1e-11 * peak, "{q} k {k}: {a} vs {b}");
            }
            let m0: f64 = want.iter().zip(&w).map(|(g, w)| g * w).sum();
            assert!((ms[q] - m0).abs() <= 1e-11 * m0, "{q}: {} vs {m0}", ms[q]);
            let direct_stats = crate::stats::spectral_stats(&want, f, &w);
            let (a, b) = (stats[q].zero_upcrossing_hz, direct_stats.zero_upcrossing_hz);
            assert!((a - b).abs() <= 1e-9 * b, "{q}: {a} vs {b}");
            assert!((stats[q].rms - direct_stats.rms).abs() <= 1e-11 * direct_stats.rms);
        }
    }

    /// A workspace used before by a larger sweep of another car gives the same bits as a fresh
    /// one: RMS, PSDs and statistics.
    #[test]
    fn reused_workspace_gives_identical_bits() {
        let (car, model, road, grid) = setup();
        let static_q = crate::statics::static_equilibrium(&model).unwrap();
        let rows = outputs::catalogue(&car, &static_q, &[outputs::default_seat()]);
        let speeds = [3.0, 12.0, 30.0];
        let side = RoadSweep::new(
            &model.inputs,
            Formulation::Consistent,
            &road,
            &grid,
            &speeds,
            Some((0.5, 40.0)),
        )
        .unwrap();
        let gain: Vec<f64> = grid.freqs_hz().iter().map(|f| 1.0 / (1.0 + f)).collect();
        let weighted = [WeightedQuantity {
            quantity: rows[9].clone(),
            gain_sq: gain,
        }];
        let run = |ws: &mut Workspace| {
            let s = ResponseSweep::new_in(&side, &model, &rows[..12], &weighted, ws).unwrap();
            let out = (s.mean_squares(), s.psds(1).unwrap());
            let stats = s.spectral_stats(&out.1);
            s.recycle(ws);
            (out, stats)
        };
        let fresh = run(&mut Workspace::new());
        let mut ws = Workspace::new();
        let other = FullCar::paper_ev().with_battery_at(-0.6, 0.0);
        let other_model = other.linear_model(Formulation::Consistent).unwrap();
        ResponseSweep::new_in(&side, &other_model, &rows, &[], &mut ws)
            .unwrap()
            .recycle(&mut ws);
        let reused = run(&mut ws);
        let bits =
            |m: &[Vec<f64>]| -> Vec<u64> { m.iter().flatten().map(|x| x.to_bits()).collect() };
        assert_eq!(bits(&fresh.0 .0), bits(&reused.0 .0));
        assert_eq!(bits(&fresh.0 .1.rows()), bits(&reused.0 .1.rows()));
        assert_eq!(fresh.1, reused.1);
        assert_eq!(fresh.0 .0[0].len(), 13);
    }
}
