//! The response PSD and RMS of one quantity at one speed on the paper's default road (ISO 8608
//! class A, isotropic coherence), written as CSV `freq_hz,psd` to stdout, the RMS to stderr.
//!
//! Run with `cargo run --release -p ridespec --example psd_one_speed [QUANTITY] [SPEED_MPS]`
//! (default `seat_acc_m_s2` at 20 m/s; any catalogue name, see docs/quantities.md). The car is the
//! paper's case 1 (battery at the CG) on the study's default grid, so the RMS is the value
//! `ridespec study paper` writes for case 1 at that speed (0.182702 m/s² for the default; the
//! test `crates/ridespec/tests/examples.rs` checks that this program agrees with the study).
use std::io::Write;

use ridespec::frf::GridSpec;
use ridespec::model::{full_car::outputs, Formulation, FullCar};
use ridespec::road::RoadSpectrum;
use ridespec::spectral::ResponseSweep;
use ridespec::statics::static_equilibrium;
use ridespec::Error;

/// The PSD of one quantity at one speed, and its RMS.
pub struct OneSpeed {
    /// The grid, Hz.
    pub freqs_hz: Vec<f64>,
    /// The one-sided PSD on the grid, (unit)²/Hz.
    pub psd: Vec<f64>,
    /// `√∫ PSD df` over the whole grid, about static equilibrium.
    pub rms: f64,
    /// The quantity's unit.
    pub unit: String,
}

/// The PSD and RMS of the catalogue quantity `name` of the paper's car at `speed_mps`.
///
/// # Errors
///
/// An unknown quantity (the message lists the known names), or a speed that is not positive.
pub fn psd_one_speed(name: &str, speed_mps: f64) -> ridespec::Result<OneSpeed> {
    let car = FullCar::paper_ev();
    let formulation = Formulation::Consistent;
    let model = car.linear_model(formulation)?;
    let road = RoadSpectrum::paper_default(car.track_width_m())?;
    let grid = GridSpec::default().build()?; // 2048 log-spaced points, 0.01–200 Hz

    // The quantity, from the catalogue (load ratios need the static tyre loads).
    let q_static = static_equilibrium(&model)?;
    let catalogue = outputs::catalogue(&car, &q_static, &[outputs::default_seat()]);
    let Some(row) = catalogue.iter().find(|r| r.name == name) else {
        let names: Vec<&str> = catalogue.iter().map(|r| r.name.as_str()).collect();
        return Err(Error::invalid(
            "quantity",
            format!("unknown quantity `{name}`; known: {}", names.join(", ")),
        ));
    };

    // One speed, one quantity, integrated over the whole grid (band `None`).
    let sweep = ResponseSweep::new(
        &model,
        formulation,
        &road,
        &grid,
        &[speed_mps],
        std::slice::from_ref(row),
        None,
    )?;
    Ok(OneSpeed {
        psd: sweep.psd(0, 0)?,
        rms: sweep.rms()[0][0],
        freqs_hz: grid.freqs_hz().to_vec(),
        unit: row.unit.to_string(),
    })
}

fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "seat_acc_m_s2".into());
    let speed_mps: f64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(20.0);

    let r = match psd_one_speed(&name, speed_mps) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };

    // Written whole, so that `| head` ends quietly.
    let mut csv = String::from("freq_hz,psd\n");
    for (f, g) in r.freqs_hz.iter().zip(&r.psd) {
        csv.push_str(&format!("{f},{g}\n"));
    }
    let _ = std::io::stdout().write_all(csv.as_bytes());
    eprintln!(
        "{name} at {speed_mps} m/s: RMS {:.6} {unit} about static equilibrium (PSD in ({unit})²/Hz)",
        r.rms,
        unit = r.unit
    );
}
