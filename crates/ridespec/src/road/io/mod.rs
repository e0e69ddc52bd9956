//! Road profile files: ERD (the UMTRI / ProVAL text format) and CSV, read and written.
//!
//! The library does no file I/O: readers take the file's text, writers return it. Every reader
//! error is an [`Error::Parse`] with the 1-based line of the file it is about; no input makes a
//! reader panic (the `fuzz/` target `read_profiles` checks this).
//!
//! [`erd`] and [`csv`] describe each format: what is read, how, and what is written.

use std::path::Path;

use crate::error::{Error, Result};
use crate::road::profile::Profile;

mod channels;
pub mod csv;
pub mod erd;
mod units;

pub use channels::ChannelOrder;
pub use csv::{read_csv, write_csv, DISTANCE_REL_TOL};
pub use erd::{read_erd, write_erd};

/// A profile file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// ERD, the UMTRI / ProVAL text format.
    Erd,
    /// CSV with a `distance_m,left_m,right_m` (or `distance_m,elevation_m`) header.
    Csv,
}

impl Format {
    /// The format a file name's extension stands for (`.erd`, `.csv`, any case); `None` for
    /// any other extension. Looks at the name only.
    pub fn from_path_ext(path: impl AsRef<Path>) -> Option<Format> {
        let ext = path.as_ref().extension()?.to_str()?;
        if ext.eq_ignore_ascii_case("erd") {
            Some(Format::Erd)
        } else if ext.eq_ignore_ascii_case("csv") {
            Some(Format::Csv)
        } else {
            None
        }
    }

    /// The format of a file's text: ERD when its first non-blank line starts with the
    /// `ERDFILEV` magic, CSV otherwise.
    pub fn sniff(text: &str) -> Format {
        let first = strip_bom(text).lines().find(|l| !l.trim().is_empty());
        match first {
            Some(l) if l.trim_start().starts_with("ERDFILEV") => Format::Erd,
            _ => Format::Csv,
        }
    }
}

/// Reads a profile in `format`; `order` is used by ERD files whose labels do not name the sides.
///
/// # Errors
/// As [`read_erd`] or [`read_csv`].
pub fn read_profile(text: &str, format: Format, order: ChannelOrder) -> Result<Profile> {
    match format {
        Format::Erd => read_erd(text, order),
        Format::Csv => read_csv(text),
    }
}

fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Validates a freshly read profile (the readers check everything first; this is a backstop).
fn finish(p: Profile) -> Result<Profile> {
    p.validate().map_err(|e| Error::parse(0, e.to_string()))?;
    Ok(p)
}

#[cfg(test)]
pub(crate) mod test_support {
    use crate::error::{Error, Result};
    use crate::road::profile::Profile;

    pub(crate) fn parse_line(r: Result<Profile>) -> (usize, String) {
        match r {
            Err(Error::Parse { line, message, .. }) => (line, message),
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    pub(crate) fn sample_profile() -> Profile {
        let n = 50;
        let left: Vec<f64> = (0..n)
            .map(|i| 1e-3 * (0.37 * i as f64).sin() + 2e-4 * i as f64)
            .collect();
        let right: Vec<f64> = (0..n)
            .map(|i| -7e-4 * (0.21 * i as f64 + 0.3).cos())
            .collect();
        let mut p = Profile::two_track(0.025, right, left).unwrap();
        p.keywords = vec![
            ("TITLE".into(), "Test road, lane 1".into()),
            ("DATE".into(), "11/Apr/1997".into()),
            ("OPERATOR".into(), "J. Doe".into()),
        ];
        p
    }

    pub(crate) fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
    }
}

#[cfg(test)]
mod tests {
    use super::test_support::sample_profile;
    use super::*;

    #[test]
    fn format_from_ext_and_read_profile() {
        assert_eq!(Format::from_path_ext("a/b/road.ERD"), Some(Format::Erd));
        assert_eq!(Format::from_path_ext("road.csv"), Some(Format::Csv));
        assert_eq!(Format::from_path_ext("road.txt"), None);
        assert_eq!(Format::from_path_ext("road"), None);
        let p = sample_profile();
        let erd = write_erd(&p);
        assert_eq!(
            read_profile(&erd, Format::sniff(&erd), ChannelOrder::LeftRight).unwrap(),
            p
        );
    }

    /// Inputs that once broke the reader (none so far from the fuzzer; kept as the place for
    /// them) and odd bytes that must give errors, not panics.
    #[test]
    fn odd_inputs_do_not_panic() {
        let inputs = [
            "ERDFILEV2.00\n\u{fffd}\u{fffd},2\nEND\n",
            "ERDFILEV2.00\n2,2,-1,1,5,0.1,-1,\n\u{fffd}\u{fffd}\u{fffd}\u{fffd}\u{fffd}\u{fffd}\u{fffd}\u{fffd}\u{fffd}x\nEND\n1 2\n3 4\n",
            "ERDFILEV2.00\n2,2,-1,1,5,1e308,-1,\nXUNITS  km\nEND\n1 2\n3 4\n",
            "ERDFILEV2.00\n2,2,-1,1,5,0.1,-1,\nXSTART  1e308\nXUNITS  mi\nEND\n1 2\n3 4\n",
            "ERDFILEV2.00\n2,2,-1,1,5,0.1,-1,\nLABELS  ,,,,\nUNITSNAM,\nEND\n1 2\n3 4\n",
            "distance_m,elevation_m\n-1e308,0\n1e308,0\n",
            "distance_m,elevation_m\n0,0\n1e-320,0\n",
        ];
        for t in inputs {
            let _ = read_erd(t, ChannelOrder::LeftRight);
            let _ = read_csv(t);
        }
    }
}
