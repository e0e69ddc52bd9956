//! Drive the paper's car at a constant speed over a synthesised ISO 8608 class B road and compare
//! the time-domain RMS of heave, roll, pitch and the seat acceleration with the spectral RMS for
//! the same road spectrum.
//!
//! Run with `cargo run --release -p ridespec --example simulate_class_b [SPEED_MPS] [DURATION_S]`
//! (default 20 m/s for 300 s).
use ridespec::model::{full_car::outputs, Formulation, FullCar};
use ridespec::road::synth::{synthesize, SynthesisOptions};
use ridespec::road::{ClassBound, Coherence, IsoClass, RoadSpectrum, TrackPsd, DEFAULT_BAND_CPM};
use ridespec::sim::{
    default_step, spectral_rms, Drive, RoadSampler, SpeedProfile, Stop, TimeStats,
};
use ridespec::statics::static_equilibrium;

fn main() -> ridespec::Result<()> {
    let mut args = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse::<f64>().ok());
    let speed_mps = args.next().unwrap_or(20.0);
    let duration_s = args.next().unwrap_or(300.0);

    let car = FullCar::paper_ev();
    let formulation = Formulation::Consistent;
    let model = car.linear_model(formulation)?;
    let road = RoadSpectrum::new(
        TrackPsd::iso8608(IsoClass::B, ClassBound::Mean),
        Coherence::Isotropic {
            track_spacing_m: car.track_width_m(),
            waviness: 2.0,
        },
        DEFAULT_BAND_CPM,
    )?;
    // A periodic two-track profile, seeded: the same on every machine. The run wraps around it.
    let profile = synthesize(&road, &SynthesisOptions::new(4000.0, 0.05, 8608))?;

    let points = [outputs::default_seat()];
    let rows = outputs::catalogue(&car, &static_equilibrium(&model)?, &points);
    let wanted = ["heave_m", "roll_rad", "pitch_rad", "seat_acc_m_s2"];

    let speed = SpeedProfile::Constant(speed_mps);
    let h = default_step(&model, profile.dx_m, speed_mps)?;
    let sampler = RoadSampler::new(&model, &profile, true)?;
    let mut drive = Drive::new(
        &model,
        &rows,
        sampler,
        &speed,
        h,
        Stop::Duration(duration_s),
    )?;
    let mut stats = TimeStats::new(rows.len(), h);
    drive.run(|step| {
        stats.push(step.outputs);
        true
    })?;
    let time = stats.finish();

    // The spectral RMS of every catalogue quantity at this speed, through the response-spectra door.
    let spectral = spectral_rms(&car, formulation, &road, &points, &[speed_mps])?;
    println!(
        "{} steps of {h:.2e} s at {speed_mps} m/s over class B ({} s)",
        drive.steps(),
        duration_s
    );
    println!("quantity        unit   time std   spectral RMS   ratio");
    for name in wanted {
        let i = rows
            .iter()
            .position(|r| r.name == name)
            .expect("a catalogue name");
        let (t, s) = (time[i].std, spectral[0][i]);
        println!(
            "{name:<14}  {:<5}  {t:>9.4e}  {s:>12.4e}  {:>6.3}",
            rows[i].unit,
            t / s
        );
    }
    Ok(())
}
