//! Road profile files (ERD or CSV) read into library profiles, with the hash a report records.

use crate::error::UserError;
use ridespec::road::io::{self, ChannelOrder, Format};
use ridespec::road::Profile;
use std::fmt::Write as _;
use std::path::Path;

/// Which ERD channel is which side, when the file's labels do not say.
#[derive(Debug, Clone, Copy, clap::ValueEnum, Default)]
pub enum Channels {
    /// Channel 1 left, channel 2 right.
    #[default]
    LeftRight,
    /// Channel 1 right, channel 2 left.
    RightLeft,
}

impl From<Channels> for ChannelOrder {
    fn from(c: Channels) -> Self {
        match c {
            Channels::LeftRight => ChannelOrder::LeftRight,
            Channels::RightLeft => ChannelOrder::RightLeft,
        }
    }
}

/// A profile read from a file, with what a report needs to identify it.
pub struct LoadedProfile {
    /// The profile.
    pub profile: Profile,
    /// SHA-256 of the file's bytes, hex.
    pub sha256: String,
}

/// Reads an ERD or CSV profile; errors name the file and the line.
pub fn load_profile(path: &Path, channels: Channels) -> Result<LoadedProfile, UserError> {
    use sha2::Digest;
    let bytes = std::fs::read(path)
        .map_err(|e| UserError(format!("{}: cannot read the file: {e}", path.display())))?;
    let sha256 = sha2::Sha256::digest(&bytes)
        .iter()
        .fold(String::with_capacity(64), |mut s, b| {
            let _ = write!(s, "{b:02x}");
            s
        });
    let text = String::from_utf8(bytes).map_err(|e| {
        UserError(format!(
            "{}: not a text file (invalid UTF-8 at byte {})",
            path.display(),
            e.utf8_error().valid_up_to()
        ))
    })?;
    let format = Format::from_path_ext(path).unwrap_or_else(|| Format::sniff(&text));
    let profile = io::read_profile(&text, format, channels.into()).map_err(|e| match e {
        ridespec::Error::Parse { line, message } if line > 0 => {
            UserError(format!("{}:{line}: {message}", path.display()))
        }
        ridespec::Error::Parse { message, .. } => {
            UserError(format!("{}: {message}", path.display()))
        }
        other => UserError(format!("{}: {other}", path.display())),
    })?;
    Ok(LoadedProfile { profile, sha256 })
}
