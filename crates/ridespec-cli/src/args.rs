//! Flags that several commands share, each defined once and flattened into the commands that
//! take it, and the value parser of the library's closed sets.
//!
//! This module only parses what the user typed; resolving it into library values is the
//! commands' business.

use crate::figures::Formats;
use crate::road_file::Channels;
use clap::builder::{PossibleValue, TypedValueParser};
use ridespec::model::Formulation;
use ridespec::road::synth::SynthesisMethod;
use ridespec::road::{ClassBound, IsoClass};
use std::marker::PhantomData;
use std::path::PathBuf;
use std::str::FromStr;

/// The vehicle of a single-vehicle command.
#[derive(clap::Args)]
pub struct VehicleArgs {
    /// A vehicle preset (`paper-ev`) or a TOML file with a `[vehicle]` table.
    #[arg(long, default_value = "paper-ev")]
    pub vehicle: String,
    /// Battery position E,F in m (forward, left of the body CG).
    #[arg(long, value_parser = parse_battery, allow_hyphen_values = true)]
    pub battery: Option<(f64, f64)>,
    /// Formulation.
    #[arg(long, value_parser = closed::<Formulation>(), default_value_t = Formulation::default())]
    pub formulation: Formulation,
}

/// The default `--out` directory of one command.
pub trait DefaultDir: Clone + Send + Sync + 'static {
    /// The directory.
    const DIR: &'static str;
}

/// `--out DIR`, the output directory of a command that writes several files.
#[derive(clap::Args)]
pub struct OutDirArg<D: DefaultDir> {
    /// Output directory (created if missing).
    #[arg(long, short, default_value = D::DIR)]
    pub out: PathBuf,
    #[arg(skip)]
    default: PhantomData<D>,
}

/// `--figures FORMAT` and `--no-figures`.
#[derive(clap::Args)]
pub struct FigureArgs {
    /// Skip the figures: none are written, and those of an earlier run are removed.
    #[arg(long)]
    pub no_figures: bool,
    /// Figure files to write under figures/.
    #[arg(long, value_enum, default_value_t = Formats::Both, value_name = "FORMAT")]
    pub figures: Formats,
}

/// `--quiet`, for every command that writes files.
#[derive(clap::Args, Debug)]
pub struct Quiet {
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `--channels`, for every command that reads a road profile file.
#[derive(clap::Args)]
pub struct ChannelArgs {
    /// ERD channel order when the labels do not name the sides.
    #[arg(long, value_enum, default_value_t = Channels::default())]
    pub channels: Channels,
}

fn parse_battery(s: &str) -> Result<(f64, f64), String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        return Err(format!(
            "expected E,F in metres (for example 0.3,-0.2), got `{s}`"
        ));
    }
    let num = |p: &str, what: &str| -> Result<f64, String> {
        let v: f64 = p
            .parse()
            .map_err(|_| format!("{what} `{p}` is not a number"))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("{what} must be finite, got `{p}`"))
        }
    };
    Ok((num(parts[0], "E")?, num(parts[1], "F")?))
}

/// A closed set of the library: its values, their names, and `FromStr`, whose message lists
/// the valid names.
pub trait ClosedSet: FromStr<Err = ridespec::Error> + Clone + Send + Sync + 'static {
    /// Every value, in the order `--help` lists them.
    const ALL: &'static [Self];
    /// The name `FromStr` reads.
    fn name(&self) -> &'static str;
}

impl ClosedSet for Formulation {
    const ALL: &'static [Self] = &Formulation::ALL;
    fn name(&self) -> &'static str {
        Formulation::name(*self)
    }
}

impl ClosedSet for IsoClass {
    const ALL: &'static [Self] = &IsoClass::ALL;
    fn name(&self) -> &'static str {
        IsoClass::name(*self)
    }
}

impl ClosedSet for ClassBound {
    const ALL: &'static [Self] = &ClassBound::ALL;
    fn name(&self) -> &'static str {
        ClassBound::name(*self)
    }
}

impl ClosedSet for SynthesisMethod {
    const ALL: &'static [Self] = &SynthesisMethod::ALL;
    fn name(&self) -> &'static str {
        SynthesisMethod::name(*self)
    }
}

/// The value parser of a [`ClosedSet`]: the library's `FromStr` reads the value, so a bad one is
/// clap's usage error (status 2) with the library's message, and `--help` lists the names.
pub fn closed<T: ClosedSet>() -> ClosedParser<T> {
    ClosedParser(PhantomData)
}

/// See [`closed`].
#[derive(Clone)]
pub struct ClosedParser<T>(PhantomData<T>);

impl<T: ClosedSet> TypedValueParser for ClosedParser<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<T, clap::Error> {
        from_str::<T>.parse_ref(cmd, arg, value)
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(
            T::ALL.iter().map(|v| PossibleValue::new(v.name())),
        ))
    }
}

/// `FromStr` with the reason of the library's error, for a value parser; clap names the flag.
pub fn from_str<T: FromStr<Err = ridespec::Error>>(s: &str) -> Result<T, String> {
    s.parse().map_err(|e| match e {
        ridespec::Error::InvalidParameter { reason, .. } => reason,
        other => other.to_string(),
    })
}
