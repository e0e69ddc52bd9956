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
    /// A vehicle preset (`paper-ev`, `paper-ev-mounted` with the battery on elastic mounts,
    /// `quarter-car`, `half-car`), a vehicle TOML file, or any TOML file with a `[vehicle]` table,
    /// such as the study file `ridespec init` writes (only its `[vehicle]` is read). The file's
    /// `model` key picks the model: `full-car`, `full-car-mounted-battery`, `full-car-seat` or
    /// `full-car-mounted-battery-seat` (docs/conventions.md#family), or `quarter-car`,
    /// `half-car`, `general` (docs/models.md).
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

/// Two numbers `A,B` (a band `LO,HI`), as a flag takes them and `--help` shows its default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pair(pub f64, pub f64);

impl std::fmt::Display for Pair {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{},{}", self.0, self.1)
    }
}

/// Parses `LO,HI`: two finite numbers separated by a comma (blanks around them are fine).
pub fn parse_pair(s: &str) -> Result<Pair, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        return Err(format!(
            "expected two numbers LO,HI separated by a comma (for example 0.011,2.83), got `{s}`"
        ));
    }
    let num = |p: &str| -> Result<f64, String> {
        match p.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(format!("`{p}` is not a finite number")),
            Err(_) => Err(format!("`{p}` is not a number")),
        }
    };
    Ok(Pair(num(parts[0])?, num(parts[1])?))
}

/// Parses a whole number (a count, a seed), with a message that says so for a negative one.
pub fn whole<T: FromStr>(s: &str) -> Result<T, String> {
    s.trim().parse::<T>().map_err(|_| {
        if s.trim_start().starts_with('-') {
            format!("must be a whole number, 0 or more; got `{s}`")
        } else {
            format!("must be a whole number; got `{s}`")
        }
    })
}

/// `cmd` and all its subcommands with every option that takes a value accepting a negative
/// number as that value (`--seed -1` reaches the option's parser, which says what is wrong,
/// instead of being taken for an unknown flag).
pub fn negative_numbers(cmd: clap::Command) -> clap::Command {
    let cmd = cmd.mut_args(|a| {
        if a.get_action().takes_values() {
            a.allow_negative_numbers(true)
        } else {
            a
        }
    });
    let names: Vec<String> = cmd
        .get_subcommands()
        .map(|s| s.get_name().to_string())
        .collect();
    names
        .iter()
        .fold(cmd, |c, n| c.mut_subcommand(n, negative_numbers))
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
