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

/// Why a profile could not be loaded.
#[derive(Debug)]
pub enum ProfileError {
    /// The file cannot be had: missing, unreadable, not a regular file, too large. The reason
    /// does not name the file, so a caller can place it where the file was named.
    Access(String),
    /// The file's content is wrong, located in the file (`FILE:LINE:COL: message`).
    Content(UserError),
}

impl ProfileError {
    /// The error as the user sees it, naming `path`.
    pub fn named(self, path: &Path) -> UserError {
        match self {
            ProfileError::Access(r) => UserError(format!("{}: {r}", path.display())),
            ProfileError::Content(e) => e,
        }
    }
}

/// Reads an ERD or CSV profile (a regular file of at most
/// [`MAX_INPUT_BYTES`](crate::config::MAX_INPUT_BYTES)); content errors name the file, the
/// line and the column.
pub fn read_profile_file(path: &Path, channels: Channels) -> Result<LoadedProfile, ProfileError> {
    use sha2::Digest;
    let bytes = crate::config::read_bytes(path).map_err(ProfileError::Access)?;
    let sha256 = sha2::Sha256::digest(&bytes)
        .iter()
        .fold(String::with_capacity(64), |mut s, b| {
            let _ = write!(s, "{b:02x}");
            s
        });
    let text = crate::config::utf8(path, bytes).map_err(ProfileError::Content)?;
    let format = Format::from_path_ext(path).unwrap_or_else(|| Format::sniff(&text));
    let profile = io::read_profile(&text, format, channels.into())
        .map_err(|e| ProfileError::Content(crate::error::in_file(path, e)))?;
    Ok(LoadedProfile { profile, sha256 })
}

/// [`read_profile_file`], every error naming the file.
pub fn load_profile(path: &Path, channels: Channels) -> Result<LoadedProfile, UserError> {
    read_profile_file(path, channels).map_err(|e| e.named(path))
}
