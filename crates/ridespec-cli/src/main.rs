//! `ridespec`: random-vibration analysis of road vehicles from the command line.
//!
//! Data flows one way: clap parses the flags ([`args`] and each command's own), [`config`]
//! resolves study and vehicle files into library values, the library computes, and [`output`],
//! [`report`] and [`figures`] write the results. Every command lives in [`commands`].

mod args;
mod commands;
mod config;
#[cfg(test)]
mod corpus_replay;
mod error;
mod family_file;
mod family_output;
mod fatigue_output;
mod figures;
mod map_output;
mod output;
mod output_set;
mod parquet_table;
mod report;
mod road_file;
mod speed_csv;
mod table;
mod template;

use clap::{Parser, Subcommand};
use commands::{frf, init, map, modes, road, simulate, static_eq, study};
use error::UserError;

const AFTER_HELP: &str = "\
Examples:
  ridespec study paper --out results          the paper's study on the embedded default road
  ridespec map paper --out map                where should the battery go? a map of the floor
  ridespec init --out my_study.toml           write the paper study as an editable file
  ridespec study my_study.toml --out results  run an edited study
  ridespec modes --battery 0.3,-0.2           natural frequencies with the battery front right
  ridespec static --battery 0.6,0             static equilibrium with the battery far forward
  ridespec frf --battery 0,0                  FRF magnitudes at a few frequencies
  ridespec road synth --class B --out b.erd   synthesise a two-track class B road
  ridespec road psd b.erd --out road          its spectra, coherence and ISO 8608 class
  ridespec road iri b.erd                     its IRI per track and per 100 m
  ridespec simulate --class B --speed-mps 20 --duration-s 60 --out sim
                                              time histories over a synthesised class B road
  ridespec simulate --road b.erd --speed-profile ramp.csv --distance-m 1500 --out sim
                                              the same while speeding up, with the running RMS

Conventions (docs/conventions.md): ISO 8855 axes, x forward, y left, z up; roll right side down
positive, pitch nose down positive; corners 1 FR, 2 FL, 3 RR, 4 RL; one-sided PSDs in Hz.";

#[derive(Parser)]
#[command(
    name = "ridespec",
    version,
    about = "Random-vibration analysis of road vehicles: modes, FRFs, response spectra and RMS over a speed sweep",
    after_help = AFTER_HELP
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a study (battery cases × speeds) and write CSV files and summary.json.
    #[command(after_help = study::AFTER_HELP)]
    Study(study::StudyArgs),
    /// Evaluate a study over a grid of battery positions: map.csv, map.parquet, the optimum per
    /// index set, sensitivities there, heat maps and a report.
    #[command(after_help = map::AFTER_HELP)]
    Map(map::MapArgs),
    /// Write the paper study as a commented TOML file to edit.
    #[command(after_help = init::AFTER_HELP)]
    Init(init::InitArgs),
    /// Natural frequencies, damping ratios and dominant DoFs of one vehicle.
    #[command(after_help = modes::AFTER_HELP)]
    Modes(modes::ModesArgs),
    /// Static equilibrium δ = K⁻¹W of one vehicle.
    #[command(after_help = static_eq::AFTER_HELP)]
    Static(static_eq::StaticArgs),
    /// Frequency response of heave, roll and pitch from each road input.
    #[command(after_help = frf::AFTER_HELP)]
    Frf(frf::FrfArgs),
    /// Road profiles: spectra and ISO 8608 class, synthesis, IRI.
    #[command(subcommand)]
    Road(road::RoadCommand),
    /// Drive the vehicle over a road profile at a constant speed or along a speed profile:
    /// time histories, statistics, the spectral estimate beside them, and figures.
    #[command(after_help = simulate::AFTER_HELP)]
    Simulate(simulate::SimulateArgs),
}

fn main() {
    output_set::install_signal_handlers();
    use clap::{CommandFactory, FromArgMatches};
    let matches = args::negative_numbers(Cli::command()).get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    let code = match run(&cli.command) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {}", error::printable_lines(&e.to_string()));
            2
        }
    };
    std::process::exit(code);
}

fn run(command: &Command) -> Result<(), UserError> {
    match command {
        Command::Study(a) => study::run(a),
        Command::Map(a) => map::run(a),
        Command::Init(a) => init::run(a),
        Command::Modes(a) => modes::run(a),
        Command::Static(a) => static_eq::run(a),
        Command::Frf(a) => frf::run(a),
        Command::Road(cmd) => road::run(cmd),
        Command::Simulate(a) => simulate::run(a),
    }
}
