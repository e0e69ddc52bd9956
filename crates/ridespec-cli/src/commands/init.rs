//! `ridespec init`: the paper study as a commented TOML file to edit.

use super::emit;
use crate::args::Quiet;
use crate::error::UserError;
use crate::{output, template};
use ridespec::study::Study;
use std::path::PathBuf;

/// The examples of `ridespec init --help`.
pub(crate) const AFTER_HELP: &str = "\
Examples:
  ridespec init                       writes study.toml
  ridespec init --out ev.toml --force";

/// The flags of `ridespec init`.
#[derive(clap::Args)]
pub(crate) struct InitArgs {
    /// File to write.
    #[arg(long, short, default_value = "study.toml")]
    out: PathBuf,
    /// Overwrite an existing file.
    #[arg(long)]
    force: bool,
    #[command(flatten)]
    quiet: Quiet,
}

/// `ridespec init`.
pub(crate) fn run(a: &InitArgs) -> Result<(), UserError> {
    let out = &a.out;
    if out.exists() && !a.force {
        return Err(UserError(format!(
            "{}: already exists; pass --force to overwrite it",
            out.display()
        )));
    }
    output::write_atomic(out, template::study_toml(&Study::paper()).as_bytes())?;
    if !a.quiet.quiet {
        emit(&format!(
            "wrote {}: the paper study. Edit it, then run\n  ridespec study {} --out results\n",
            out.display(),
            out.display()
        ));
    }
    Ok(())
}
