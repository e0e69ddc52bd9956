//! Road profile files (SPEC §7): ERD (the UMTRI / ProVAL text format) and CSV, read and written.
//!
//! The library does no file I/O: readers take the file's text, writers return it. Every reader
//! error is an [`Error::Parse`] with the 1-based line of the file it is about; no input makes a
//! reader panic (the `fuzz/` target `read_profiles` checks this).
//!
//! # ERD
//!
//! What the format is, from the public material found while writing this module:
//!
//! - UMTRI's page "The ERD File Specification" (umtri.umich.edu, divisionPage.php?pageID=118)
//!   and the UMTRI publication "ERD file format for storage and analysis of road profiles"
//!   (M. W. Sayers, S. M. Karamihas; the format's documentation from Appendix A of the RoadRuf
//!   Reference Manual, 1997): an ERD file has a text header and a data part. The header has at
//!   least three lines: line 1 identifies the format (`ERDFILEV2.00`), line 2 describes how the
//!   numbers are stored, and an `END` line closes the header; between them are keyword lines
//!   that label the channels for plotting and processing. The data are text (in the same file)
//!   or binary (in a companion `.bin` file). RoadRuf used ERD as its standard profile file,
//!   and ProVAL reads and writes it.
//! - A real LTPP profile header (a test fixture in a public repository) reads
//!   `3, 6295, -1, 1, 5, 0.0250, -1,` on line 2 and then `TITLE   LTPP SPS Section ...`,
//!   `UNITSNAMmm      mm      mm`, `XUNITS  m`, `DATE    11/Apr/1997`, a blank line and `END`,
//!   followed by rows of three numbers: three channels of 6295 samples at 0.025 m, elevations in
//!   mm. Public readers take field 2 of line 2 as the sample count and field 6 as the spacing
//!   (one splits on commas and takes the third field from the end, the trailing comma making an
//!   empty last field).
//! - Keywords are 8 characters wide, the value starts in column 9 (`UNITSNAMmm`), per-channel
//!   values are in 8-character columns. Keywords seen in the wild: `TITLE`, `UNITSNAM`,
//!   `XUNITS`, `DATE`, `SHORTNAM`, `LONGNAME`, `GENNAME` and `LABELS` (channel names).
//!
//! What this reader does with it:
//!
//! - Line 1 must start with `ERDFILEV` and be version 2 (`ERDFILEV2.00`).
//! - Line 2: field 1 is the number of channels, field 2 the samples per channel, field 6 the
//!   spacing dx (> 0). The other fields (storage details: -1, 1, 5 and -1 in text files) are
//!   not used. Only text data are read; binary (`.bin`) ERD files are not supported.
//! - Keyword lines up to `END`: the keyword is the line's leading non-blank characters, at most
//!   8; the value is the rest, trimmed. `UNITSNAM` (or `YUNITS`) gives the elevation unit of
//!   each channel; `XUNITS` the unit of dx; elevations and dx are converted to m (units: `m`,
//!   `mm`, `cm`, `um`, `in`, `ft`, `mils`, `km`, `mi`; no unit keyword means m).
//!   `LABELS`, `SHORTNAM`, `LONGNAME` and `GENNAME` name the channels. ridespec's own `XSTART`
//!   keyword gives the distance of the first sample (in `XUNITS`; 0 without it). Every other
//!   keyword (`TITLE`, `DATE`, unknown ones) is kept in [`Profile::keywords`], in order, and
//!   otherwise ignored.
//! - Data: one row per sample, one column per channel, separated by blanks and/or commas.
//!   Blank lines are skipped.
//! - Which channel is the left track and which the right: from the channel labels when they
//!   tell (`Left…`/`Right…`, `LElev`/`RElev`, `LWP`/`RWP`, `L`/`R`), else, for two channels,
//!   from a `TITLE` naming both sides (the side named first is channel 1), else from
//!   [`ChannelOrder`] (default: channel 1 left, channel 2 right). A file of more than two
//!   channels must label them. A one-channel file is a single track.
//!
//! [`write_erd`] writes version 2.00 text: line 2 as in the LTPP example above, the profile's
//! kept keywords, `SHORTNAM` (`LElev`, `RElev`, or `Elev` for a single track), `UNITSNAM` and
//! `XUNITS` in m, `XSTART` when the start is not 0, `END`, then the rows (left then right).
//!
//! # CSV
//!
//! A header line `distance_m,left_m,right_m` (a single track: `distance_m,elevation_m`; columns
//! in any order, names case-insensitive), then one comma-separated row per sample. The
//! distances must be uniform: dx is fitted from the first and last rows, and every distance
//! must lie within [`DISTANCE_REL_TOL`]`·dx` of `d₀ + i·dx`; the first distance is the
//! profile's start.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::{parse_number, shorten, Error, Result};
use crate::road::profile::Profile;

/// Tolerance on CSV distances, relative to dx: row i must be within `1e-6·dx` of `d₀ + i·dx`.
pub const DISTANCE_REL_TOL: f64 = 1e-6;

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

/// Which ERD channel is which track when the file's labels do not say.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ChannelOrder {
    /// Channel 1 is the left track, channel 2 the right one (the default).
    #[default]
    LeftRight,
    /// Channel 1 is the right track, channel 2 the left one.
    RightLeft,
}

/// Reads a profile in `format`; `order` is used by ERD files whose labels do not name the sides.
pub fn read_profile(text: &str, format: Format, order: ChannelOrder) -> Result<Profile> {
    match format {
        Format::Erd => read_erd(text, order),
        Format::Csv => read_csv(text),
    }
}

// ---------------------------------------------------------------------------------------------
// ERD
// ---------------------------------------------------------------------------------------------

/// Keywords the ERD reader interprets itself (and so does not keep) and the writer generates.
const ERD_RESERVED: [&str; 9] = [
    "END", "UNITSNAM", "YUNITS", "XUNITS", "XSTART", "LABELS", "SHORTNAM", "LONGNAME", "GENNAME",
];

/// Channel-name keywords, in the order they are consulted for the sides.
const ERD_LABEL_KEYS: [&str; 4] = ["LABELS", "SHORTNAM", "LONGNAME", "GENNAME"];

/// One header keyword line.
struct Keyword<'a> {
    line: usize,
    key: &'a str,
    value: &'a str,
}

/// Reads an ERD file (see the module documentation for what is read and how).
pub fn read_erd(text: &str, order: ChannelOrder) -> Result<Profile> {
    let text = strip_bom(text);
    if text.trim().is_empty() {
        return Err(Error::parse(1, "empty file"));
    }
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));

    // Line 1: the magic.
    let magic = lines.next().map_or("", |(_, l)| l).trim();
    let Some(version) = magic.strip_prefix("ERDFILEV") else {
        return Err(Error::parse(
            1,
            format!(
                "not an ERD file: line 1 must be `ERDFILEV2.00`, found `{}`",
                shorten(magic)
            ),
        ));
    };
    if !version.starts_with('2') {
        return Err(Error::parse(
            1,
            format!(
                "unsupported ERD version `{}`: only version 2 (`ERDFILEV2.00`) is read",
                shorten(version)
            ),
        ));
    }

    // Line 2: channels, samples, ..., spacing.
    let Some((_, dims)) = lines.next() else {
        return Err(Error::parse(
            2,
            "truncated file: it ends after line 1; line 2 (channels, samples, ..., spacing) \
             is missing",
        ));
    };
    let (nchan, nsamp, dx_raw) = parse_erd_dims(dims)?;

    // Keyword lines up to END.
    let mut header: Vec<Keyword> = Vec::new();
    let mut end_line = None;
    for (ln, line) in lines.by_ref() {
        if line.trim().is_empty() {
            continue;
        }
        let (key, value) = split_keyword(line);
        if key.eq_ignore_ascii_case("END") || line.trim().eq_ignore_ascii_case("END") {
            end_line = Some(ln);
            break;
        }
        header.push(Keyword {
            line: ln,
            key,
            value,
        });
    }
    let Some(end_line) = end_line else {
        return Err(Error::parse(
            text.lines().count() + 1,
            "truncated file: the header has no `END` line",
        ));
    };
    let find = |name: &str| header.iter().find(|k| k.key.eq_ignore_ascii_case(name));

    // Which channels, in which units.
    let (li, ri) = if nchan == 1 {
        (0, 0)
    } else {
        erd_sides(nchan, &header, order)?
    };
    let units = erd_channel_units(nchan, find("UNITSNAM").or_else(|| find("YUNITS")))?;
    let left_unit = units.get(li)?;
    let right_unit = units.get(ri)?;
    let x_unit = match find("XUNITS") {
        Some(kw) => match kw.value.split_whitespace().next() {
            None => Unit::METRE,
            Some(u) => Unit::parse(u).ok_or_else(|| {
                Error::parse(
                    kw.line,
                    format!(
                        "unknown distance unit `{}` in XUNITS: use m, mm, cm, in, ft, km or mi",
                        shorten(u)
                    ),
                )
            })?,
        },
        None => Unit::METRE,
    };
    let start_raw = match find("XSTART") {
        Some(kw) => {
            let tok = kw.value.split_whitespace().next().unwrap_or("");
            parse_number(tok, kw.line, "XSTART")?
        }
        None => 0.0,
    };

    // Data rows.
    let single = nchan == 1;
    // A bad header must not make us allocate more than the text could hold.
    let cap = nsamp.min(text.len() / 2 + 1);
    let mut left = Vec::with_capacity(cap);
    let mut right = Vec::with_capacity(if single { 0 } else { cap });
    let mut count = 0usize;
    let mut last_line = end_line;
    for (ln, line) in lines {
        last_line = ln;
        let mut tokens = Tokens::new(line);
        let Some(first) = tokens.next() else {
            continue; // blank line
        };
        if count == nsamp {
            return Err(Error::parse(
                ln,
                format!(
                    "more samples than the header declares: line 2 says {nsamp} per channel, \
                     this row would be sample {}",
                    nsamp + 1
                ),
            ));
        }
        let mut k = 0usize;
        for tok in std::iter::once(first).chain(tokens) {
            if k == nchan {
                let found = Tokens::new(line).count();
                return Err(Error::parse(
                    ln,
                    format!("{found} values on this row, expected {nchan} (one per channel)"),
                ));
            }
            let v = parse_value(tok, ln, k + 1)?;
            if k == li {
                left.push(v);
            }
            if !single && k == ri {
                right.push(v);
            }
            k += 1;
        }
        if k < nchan {
            return Err(Error::parse(
                ln,
                format!(
                    "{k} value{} on this row, expected {nchan} (one per channel): a missing \
                     column or a truncated file",
                    if k == 1 { "" } else { "s" }
                ),
            ));
        }
        count += 1;
    }
    if count < nsamp {
        return Err(Error::parse(
            last_line + 1,
            format!(
                "truncated file: line 2 declares {nsamp} samples per channel, the data end \
                 after {count}"
            ),
        ));
    }

    left_unit.convert_all(&mut left);
    let dx_m = x_unit.to_m(dx_raw);
    let start_m = x_unit.to_m(start_raw);
    if !dx_m.is_finite() || dx_m <= 0.0 || !start_m.is_finite() {
        return Err(Error::parse(
            2,
            format!(
                "the spacing {dx_raw} (or start {start_raw}) is out of range once converted to m"
            ),
        ));
    }
    let right = if single {
        left.clone()
    } else {
        right_unit.convert_all(&mut right);
        right
    };
    let keywords = header
        .iter()
        .filter(|k| !is_reserved(k.key))
        .map(|k| (k.key.to_string(), k.value.to_string()))
        .collect();
    finish(Profile {
        dx_m,
        start_m,
        right_m: right,
        left_m: left,
        single_track: single,
        keywords,
    })
}

/// Parses ERD line 2 into (channels, samples per channel, spacing in file units).
fn parse_erd_dims(dims: &str) -> Result<(usize, usize, f64)> {
    let fields: Vec<&str> = dims.split(',').map(str::trim).collect();
    if fields.len() < 6 || fields[5].is_empty() {
        return Err(Error::parse(
            2,
            format!(
                "line 2 must hold at least 6 comma-separated numbers (channels, samples per \
                 channel, ..., spacing), found `{}`",
                shorten(dims.trim())
            ),
        ));
    }
    let count = |s: &str, what: &str| -> Result<usize> {
        s.parse::<usize>().map_err(|_| {
            Error::parse(
                2,
                format!(
                    "the {what} (field {} of line 2) must be a whole number, found `{}`",
                    if what == "number of channels" { 1 } else { 2 },
                    shorten(s)
                ),
            )
        })
    };
    let nchan = count(fields[0], "number of channels")?;
    let nsamp = count(fields[1], "number of samples")?;
    if nchan == 0 {
        return Err(Error::parse(2, "the file declares 0 channels"));
    }
    if nsamp < 2 {
        return Err(Error::parse(
            2,
            format!("a profile needs at least 2 samples per channel, line 2 declares {nsamp}"),
        ));
    }
    let dx = fields[5].parse::<f64>().map_err(|_| {
        Error::parse(
            2,
            format!(
                "the spacing (field 6 of line 2) is not a number: `{}`",
                shorten(fields[5])
            ),
        )
    })?;
    if !dx.is_finite() {
        return Err(Error::parse(
            2,
            format!("the spacing (field 6 of line 2) must be finite, found {dx}"),
        ));
    }
    if dx <= 0.0 {
        return Err(Error::parse(
            2,
            format!("zero or negative spacing (field 6 of line 2): {dx}"),
        ));
    }
    Ok((nchan, nsamp, dx))
}

/// Splits a header line into keyword (its leading non-blank characters, at most 8) and value
/// (the rest, trimmed).
fn split_keyword(line: &str) -> (&str, &str) {
    let mut end = 0;
    for (n, (i, c)) in line.char_indices().enumerate() {
        if n == 8 || c.is_whitespace() {
            break;
        }
        end = i + c.len_utf8();
    }
    (&line[..end], line[end..].trim())
}

fn is_reserved(key: &str) -> bool {
    ERD_RESERVED.iter().any(|r| key.eq_ignore_ascii_case(r))
}

/// A wheel track named by a label.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Left,
    Right,
}

/// The side a channel label names, if it names exactly one.
fn side_of(label: &str) -> Option<Side> {
    let s: String = label
        .chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .map(|c| c.to_ascii_lowercase())
        .collect();
    let left = s.contains("left")
        || s.starts_with("lelev")
        || s.starts_with("lwp")
        || s == "l"
        || s == "lt";
    let right = s.contains("right")
        || s.starts_with("relev")
        || s.starts_with("rwp")
        || s == "r"
        || s == "rt";
    match (left, right) {
        (true, false) => Some(Side::Left),
        (false, true) => Some(Side::Right),
        _ => None,
    }
}

/// (left, right) channel indices from labels, when they tell.
fn sides_from_labels(labels: &[&str]) -> Option<(usize, usize)> {
    let mut lefts = Vec::new();
    let mut rights = Vec::new();
    for (i, l) in labels.iter().enumerate() {
        match side_of(l) {
            Some(Side::Left) => lefts.push(i),
            Some(Side::Right) => rights.push(i),
            None => {}
        }
    }
    match (lefts.as_slice(), rights.as_slice(), labels.len()) {
        (&[l], &[r], _) => Some((l, r)),
        (&[l], &[], 2) => Some((l, 1 - l)),
        (&[], &[r], 2) => Some((1 - r, r)),
        _ => None,
    }
}

/// (left, right) channel indices of a two-channel file from a title naming both sides.
fn sides_from_title(title: &str) -> Option<(usize, usize)> {
    let t = title.to_ascii_lowercase();
    match (t.find("left"), t.find("right")) {
        (Some(l), Some(r)) if l < r => Some((0, 1)),
        (Some(_), Some(_)) => Some((1, 0)),
        _ => None,
    }
}

/// (left, right) channel indices of a file of `nchan ≥ 2` channels.
fn erd_sides(nchan: usize, header: &[Keyword], order: ChannelOrder) -> Result<(usize, usize)> {
    for key in ERD_LABEL_KEYS {
        if let Some(kw) = header.iter().find(|k| k.key.eq_ignore_ascii_case(key)) {
            if let Some(lr) = split_channels(kw.value, nchan).and_then(|l| sides_from_labels(&l)) {
                return Ok(lr);
            }
        }
    }
    if nchan == 2 {
        if let Some(kw) = header.iter().find(|k| k.key.eq_ignore_ascii_case("TITLE")) {
            if let Some(lr) = sides_from_title(kw.value) {
                return Ok(lr);
            }
        }
        return Ok(match order {
            ChannelOrder::LeftRight => (0, 1),
            ChannelOrder::RightLeft => (1, 0),
        });
    }
    Err(Error::parse(
        2,
        format!(
            "{nchan} channels and no channel labels (LABELS, SHORTNAM, LONGNAME) saying which \
             is the left and which the right track"
        ),
    ))
}

/// Splits a per-channel keyword value into exactly `nchan` fields, if it can: by commas or
/// tabs, by blanks, by runs of two or more blanks, or in 8-character columns.
fn split_channels(value: &str, nchan: usize) -> Option<Vec<&str>> {
    if value.contains([',', '\t']) {
        let mut v: Vec<&str> = value.split([',', '\t']).map(str::trim).collect();
        if v.len() == nchan + 1 && v.last() == Some(&"") {
            v.pop();
        }
        if v.len() == nchan {
            return Some(v);
        }
    }
    let words: Vec<&str> = value.split_whitespace().collect();
    if words.len() == nchan {
        return Some(words);
    }
    let wide: Vec<&str> = value
        .split("  ")
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    if wide.len() == nchan {
        return Some(wide);
    }
    let n_chars = value.chars().count();
    if n_chars.div_ceil(8) == nchan {
        let mut cols = Vec::with_capacity(nchan);
        let mut start = 0;
        for (n, (i, _)) in value.char_indices().enumerate() {
            if n > 0 && n % 8 == 0 {
                cols.push(value[start..i].trim());
                start = i;
            }
        }
        cols.push(value[start..].trim());
        if cols.len() == nchan {
            return Some(cols);
        }
    }
    None
}

/// Elevation units of the channels.
enum ChannelUnits {
    /// One unit for every channel.
    All(Unit),
    /// One unit per channel (parsed lazily: channels not read may have any unit).
    Each { line: usize, units: Vec<String> },
}

impl ChannelUnits {
    fn get(&self, i: usize) -> Result<Unit> {
        match self {
            ChannelUnits::All(u) => Ok(*u),
            ChannelUnits::Each { line, units } => {
                let u = units[i].as_str();
                Unit::parse_elevation(u).ok_or_else(|| {
                    Error::parse(
                        *line,
                        format!(
                            "unknown elevation unit `{}` of channel {}: use m, mm, cm, um, in, \
                             ft or mils",
                            shorten(u),
                            i + 1
                        ),
                    )
                })
            }
        }
    }
}

fn erd_channel_units(nchan: usize, kw: Option<&Keyword>) -> Result<ChannelUnits> {
    let Some(kw) = kw else {
        return Ok(ChannelUnits::All(Unit::METRE));
    };
    let words: Vec<&str> = kw.value.split_whitespace().collect();
    match words.len() {
        0 => return Ok(ChannelUnits::All(Unit::METRE)),
        1 if nchan != 1 => {
            let u = Unit::parse_elevation(words[0]).ok_or_else(|| {
                Error::parse(
                    kw.line,
                    format!(
                        "unknown elevation unit `{}`: use m, mm, cm, um, in, ft or mils",
                        shorten(words[0])
                    ),
                )
            })?;
            return Ok(ChannelUnits::All(u));
        }
        _ => {}
    }
    match split_channels(kw.value, nchan) {
        Some(units) => Ok(ChannelUnits::Each {
            line: kw.line,
            units: units.into_iter().map(str::to_string).collect(),
        }),
        None => Err(Error::parse(
            kw.line,
            format!(
                "{} lists {} units for {nchan} channels",
                kw.key.to_ascii_uppercase(),
                words.len()
            ),
        )),
    }
}

/// A length unit: values are converted to m by dividing by `per_m` (metric units, so that mm
/// convert as exactly as the decimal text allows) or multiplying by `m_per`.
#[derive(Debug, Clone, Copy)]
enum Unit {
    PerMetre(f64),
    MetresPer(f64),
}

impl Unit {
    const METRE: Unit = Unit::PerMetre(1.0);

    fn parse(name: &str) -> Option<Unit> {
        let n = name.trim().trim_end_matches('.').to_ascii_lowercase();
        Some(match n.as_str() {
            "m" | "meter" | "meters" | "metre" | "metres" => Unit::METRE,
            "mm" | "millimeter" | "millimeters" | "millimetre" | "millimetres" => {
                Unit::PerMetre(1e3)
            }
            "cm" | "centimeter" | "centimeters" | "centimetre" | "centimetres" => {
                Unit::PerMetre(1e2)
            }
            "um" | "\u{b5}m" | "\u{3bc}m" | "micron" | "microns" => Unit::PerMetre(1e6),
            "km" | "kilometer" | "kilometers" | "kilometre" | "kilometres" => Unit::MetresPer(1e3),
            "in" | "inch" | "inches" => Unit::MetresPer(0.0254),
            "ft" | "foot" | "feet" => Unit::MetresPer(0.3048),
            "mil" | "mils" => Unit::MetresPer(0.0254e-3),
            "mi" | "mile" | "miles" => Unit::MetresPer(1609.344),
            _ => return None,
        })
    }

    /// A unit for elevations (km and mi are refused: no road rises in them).
    fn parse_elevation(name: &str) -> Option<Unit> {
        match Unit::parse(name)? {
            Unit::MetresPer(k) if k > 1.0 => None,
            u => Some(u),
        }
    }

    fn to_m(self, v: f64) -> f64 {
        match self {
            Unit::PerMetre(k) => v / k,
            Unit::MetresPer(k) => v * k,
        }
    }

    fn convert_all(self, values: &mut [f64]) {
        let identity = match self {
            Unit::PerMetre(k) | Unit::MetresPer(k) => k == 1.0,
        };
        if identity {
            return;
        }
        for v in values {
            *v = self.to_m(*v);
        }
    }
}

/// Writes an ERD file (version 2.00, text): the profile's kept keywords, channel names and
/// units in m, then one row per sample (left then right, or the one track). Keywords the
/// reader interprets itself (`UNITSNAM`, `XUNITS`, `SHORTNAM`, …, `END`) are not copied from
/// `keywords`; keys longer than 8 characters are cut to 8 and blanks in keys become `_`, line
/// breaks in values become spaces, and values are trimmed (as the reader trims them).
pub fn write_erd(p: &Profile) -> String {
    let n = if p.single_track {
        p.right_m.len()
    } else {
        p.left_m.len().min(p.right_m.len())
    };
    let nchan = if p.single_track { 1 } else { 2 };
    let mut s = String::with_capacity(256 + n * if p.single_track { 24 } else { 48 });
    s.push_str("ERDFILEV2.00\n");
    // Fields 3-5 and 7 as in text ERD files from LTPP (see the module documentation).
    let _ = writeln!(
        s,
        "{nchan:>7},{n:>7},{:>7},{:>7},{:>7},{:>13},{:>7},",
        -1, 1, 5, p.dx_m, -1
    );
    for (key, value) in &p.keywords {
        let key: String = key
            .chars()
            .take(8)
            .map(|c| if c.is_whitespace() { '_' } else { c })
            .collect();
        let value = value.replace('\n', " ");
        let value = value.trim();
        if is_reserved(&key) || (key.is_empty() && value.eq_ignore_ascii_case("END")) {
            continue;
        }
        let _ = writeln!(s, "{key:<8}{value}");
    }
    if p.single_track {
        s.push_str("SHORTNAMElev\nUNITSNAMm\n");
    } else {
        s.push_str("SHORTNAMLElev   RElev\nUNITSNAMm       m\n");
    }
    s.push_str("XUNITS  m\n");
    if p.start_m != 0.0 {
        let _ = writeln!(s, "XSTART  {}", p.start_m);
    }
    s.push_str("END\n");
    if p.single_track {
        for v in &p.right_m {
            let _ = writeln!(s, "{v}");
        }
    } else {
        for (l, r) in p.left_m.iter().zip(&p.right_m) {
            let _ = writeln!(s, "{l} {r}");
        }
    }
    s
}

// ---------------------------------------------------------------------------------------------
// CSV
// ---------------------------------------------------------------------------------------------

/// Reads a CSV profile: header `distance_m,left_m,right_m` or `distance_m,elevation_m`, then
/// uniformly spaced rows (see [`DISTANCE_REL_TOL`]).
pub fn read_csv(text: &str) -> Result<Profile> {
    let text = strip_bom(text);
    if text.trim().is_empty() {
        return Err(Error::parse(1, "empty file"));
    }
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .skip_while(|(_, l)| l.trim().is_empty());
    let Some((header_line, header)) = lines.next() else {
        return Err(Error::parse(1, "empty file"));
    };

    // Columns: index of distance, left, right, elevation.
    const NAMES: [&str; 4] = ["distance_m", "left_m", "right_m", "elevation_m"];
    let mut index: [Option<usize>; 4] = [None; 4];
    let mut ncols = 0usize;
    for (i, col) in header.split(',').enumerate() {
        let name = col.trim().trim_matches('"').trim();
        let Some(j) = NAMES.iter().position(|n| name.eq_ignore_ascii_case(n)) else {
            return Err(Error::parse(
                header_line,
                format!(
                    "unknown column `{}`: the header must be `distance_m,left_m,right_m` or \
                     `distance_m,elevation_m`",
                    shorten(name)
                ),
            ));
        };
        if index[j].is_some() {
            return Err(Error::parse(
                header_line,
                format!("column `{}` appears twice", NAMES[j]),
            ));
        }
        index[j] = Some(i);
        ncols += 1;
    }
    let (di, li, ri, single) = match index {
        [Some(d), Some(l), Some(r), None] => (d, l, r, false),
        [Some(d), None, None, Some(e)] => (d, e, e, true),
        _ => {
            return Err(Error::parse(
                header_line,
                format!(
                    "the header must be `distance_m,left_m,right_m` or `distance_m,elevation_m`, \
                     found `{}`",
                    shorten(header.trim())
                ),
            ))
        }
    };
    let col_name = |k: usize| -> &'static str {
        index
            .iter()
            .position(|&c| c == Some(k))
            .map_or("?", |j| NAMES[j])
    };

    let cap = text.len() / 8 + 1;
    let mut dist = Vec::with_capacity(cap);
    let mut left = Vec::with_capacity(cap);
    let mut right = Vec::with_capacity(if single { 0 } else { cap });
    let mut line_of = Vec::with_capacity(cap);
    let mut last_line = header_line;
    let mut row = [0.0f64; 3];
    for (ln, line) in lines {
        last_line = ln;
        if line.trim().is_empty() {
            continue;
        }
        let mut k = 0usize;
        for tok in line.split(',') {
            if k == ncols {
                return Err(Error::parse(
                    ln,
                    format!(
                        "{} values on this row, expected {ncols} (the header's columns)",
                        line.split(',').count()
                    ),
                ));
            }
            let t = tok.trim();
            if t.is_empty() {
                return Err(Error::parse(
                    ln,
                    format!("empty value in column `{}`", col_name(k)),
                ));
            }
            row[k] = parse_number(t, ln, col_name(k))?;
            k += 1;
        }
        if k < ncols {
            return Err(Error::parse(
                ln,
                format!(
                    "{k} value{} on this row, expected {ncols}: column `{}` is missing (the \
                     tracks would have unequal lengths)",
                    if k == 1 { "" } else { "s" },
                    col_name(k)
                ),
            ));
        }
        dist.push(row[di]);
        left.push(row[li]);
        if !single {
            right.push(row[ri]);
        }
        line_of.push(ln);
    }

    let n = dist.len();
    if n < 2 {
        return Err(Error::parse(
            last_line + 1,
            format!("a profile needs at least 2 data rows, found {n}"),
        ));
    }
    for i in 1..n {
        if dist[i] <= dist[i - 1] {
            return Err(Error::parse(
                line_of[i],
                format!(
                    "zero or negative spacing: distance {} follows {} (line {})",
                    dist[i],
                    dist[i - 1],
                    line_of[i - 1]
                ),
            ));
        }
    }
    let d0 = dist[0];
    let dx = (dist[n - 1] - d0) / (n - 1) as f64;
    if !dx.is_finite() || dx <= 0.0 {
        return Err(Error::parse(
            line_of[n - 1],
            format!("the distances give no usable spacing (dx = {dx})"),
        ));
    }
    let tol = DISTANCE_REL_TOL * dx;
    for (i, &d) in dist.iter().enumerate() {
        let expected = d0 + i as f64 * dx;
        if (d - expected).abs() > tol {
            return Err(Error::parse(
                line_of[i],
                format!(
                    "non-uniform distance {d}: expected {expected} (first distance {d0} + \
                     {i}·dx, dx = {dx} from the first and last rows; tolerance 1e-6·dx)"
                ),
            ));
        }
    }
    let right = if single { left.clone() } else { right };
    finish(Profile {
        dx_m: dx,
        start_m: d0,
        right_m: right,
        left_m: left,
        single_track: single,
        keywords: Vec::new(),
    })
}

/// Writes a CSV profile: `distance_m,left_m,right_m` (or `distance_m,elevation_m` for a single
/// track), distances `start + i·dx`, every number in the shortest form that reads back exactly.
pub fn write_csv(p: &Profile) -> String {
    let mut s = String::with_capacity(32 + p.len() * if p.single_track { 36 } else { 56 });
    if p.single_track {
        s.push_str("distance_m,elevation_m\n");
        for (i, v) in p.right_m.iter().enumerate() {
            let _ = writeln!(s, "{},{v}", p.distance_m(i));
        }
    } else {
        s.push_str("distance_m,left_m,right_m\n");
        for (i, (l, r)) in p.left_m.iter().zip(&p.right_m).enumerate() {
            let _ = writeln!(s, "{},{l},{r}", p.distance_m(i));
        }
    }
    s
}

// ---------------------------------------------------------------------------------------------
// Shared helpers
// ---------------------------------------------------------------------------------------------

/// The values of an ERD data row: runs of bytes between commas and ASCII blanks. Works on
/// bytes (the separators are ASCII, so every cut is a character boundary): this loop runs once
/// per sample and must stay cheap.
struct Tokens<'a> {
    s: &'a str,
    pos: usize,
}

impl<'a> Tokens<'a> {
    fn new(s: &'a str) -> Self {
        Tokens { s, pos: 0 }
    }
}

#[inline]
fn is_separator(b: u8) -> bool {
    b == b',' || b.is_ascii_whitespace()
}

impl<'a> Iterator for Tokens<'a> {
    type Item = &'a str;

    #[inline]
    fn next(&mut self) -> Option<&'a str> {
        let bytes = self.s.as_bytes();
        let mut i = self.pos;
        while i < bytes.len() && is_separator(bytes[i]) {
            i += 1;
        }
        if i == bytes.len() {
            self.pos = i;
            return None;
        }
        let start = i;
        while i < bytes.len() && !is_separator(bytes[i]) {
            i += 1;
        }
        self.pos = i;
        Some(&self.s[start..i])
    }
}

fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// A finite number in ERD data column `col` (1-based).
fn parse_value(tok: &str, line: usize, col: usize) -> Result<f64> {
    match tok.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(Error::parse(
            line,
            format!("`{}` in channel {col} is not a finite number", shorten(tok)),
        )),
        Err(_) => Err(Error::parse(
            line,
            format!("`{}` in channel {col} is not a number", shorten(tok)),
        )),
    }
}

/// Validates a freshly read profile (the readers check everything first; this is a backstop).
fn finish(p: Profile) -> Result<Profile> {
    p.validate().map_err(|e| Error::parse(0, e.to_string()))?;
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_line(r: Result<Profile>) -> (usize, String) {
        match r {
            Err(Error::Parse { line, message }) => (line, message),
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    fn sample_profile() -> Profile {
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

    fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
    }

    // --- round trips -----------------------------------------------------------------------

    #[test]
    fn erd_round_trip_is_exact_with_keywords() {
        let p = sample_profile();
        let text = write_erd(&p);
        assert!(text.starts_with("ERDFILEV2.00\n"));
        let back = read_erd(&text, ChannelOrder::RightLeft).unwrap();
        // Labels decide, not the option.
        assert_eq!(back, p);
        assert_eq!(Format::sniff(&text), Format::Erd);
    }

    #[test]
    fn erd_round_trip_keeps_start() {
        let mut p = sample_profile();
        p.start_m = 1234.5;
        let back = read_erd(&write_erd(&p), ChannelOrder::LeftRight).unwrap();
        assert_eq!(back, p);
    }

    #[test]
    fn erd_single_track_round_trip() {
        let mut p = Profile::single_track(0.25, vec![0.001, -0.002, 0.0005, 0.0]).unwrap();
        p.keywords = vec![("TITLE".into(), "one track".into())];
        let text = write_erd(&p);
        assert!(text.lines().nth(1).unwrap().trim_start().starts_with("1,"));
        let back = read_erd(&text, ChannelOrder::LeftRight).unwrap();
        assert_eq!(back, p);
        assert!(back.single_track);
    }

    #[test]
    fn csv_round_trip() {
        let mut p = sample_profile();
        p.keywords.clear();
        p.start_m = 100.0;
        let text = write_csv(&p);
        assert!(text.starts_with("distance_m,left_m,right_m\n"));
        assert_eq!(Format::sniff(&text), Format::Csv);
        let back = read_csv(&text).unwrap();
        // dx is refitted from the written distances: equal to rounding.
        assert!((back.dx_m - p.dx_m).abs() <= 1e-12 * p.dx_m);
        assert_eq!(back.start_m, p.start_m);
        assert_eq!(back.left_m, p.left_m);
        assert_eq!(back.right_m, p.right_m);
        assert!(!back.single_track);
        // An exactly representable spacing comes back bit for bit.
        let q = Profile::two_track(0.25, p.right_m.clone(), p.left_m.clone()).unwrap();
        assert_eq!(read_csv(&write_csv(&q)).unwrap(), q);
    }

    #[test]
    fn csv_single_track_round_trip() {
        let p = Profile::single_track(0.5, vec![0.001, -0.002, 0.0005]).unwrap();
        let text = write_csv(&p);
        assert!(text.starts_with("distance_m,elevation_m\n"));
        assert_eq!(read_csv(&text).unwrap(), p);
    }

    // --- ERD reading -----------------------------------------------------------------------

    /// The LTPP-style header of the module documentation, in mm, three channels labelled.
    const LTPP_LIKE: &str = "ERDFILEV2.00
      3,      4,     -1,      1,      5,       0.0250,     -1,
TITLE   LTPP SPS Section 06B410SF: Run 1
SHORTNAMLElev   CElev   RElev
UNITSNAMmm      mm      mm
XUNITS  m
DATE    11/Apr/1997

END
 1.0 10.0 -1.0
 2.0 20.0 -2.0
 3.0 30.0 -3.0
 4.0 40.0 -4.0
";

    #[test]
    fn erd_three_channels_by_label_in_mm() {
        let p = read_erd(LTPP_LIKE, ChannelOrder::RightLeft).unwrap();
        assert_eq!(p.dx_m, 0.025);
        assert_eq!(p.left_m, vec![0.001, 0.002, 0.003, 0.004]);
        assert_eq!(p.right_m, vec![-0.001, -0.002, -0.003, -0.004]);
        assert_eq!(
            p.keywords,
            vec![
                (
                    "TITLE".to_string(),
                    "LTPP SPS Section 06B410SF: Run 1".to_string()
                ),
                ("DATE".to_string(), "11/Apr/1997".to_string()),
            ]
        );
    }

    #[test]
    fn erd_unit_conversion_mm_ft_in() {
        let in_m = "ERDFILEV2.00\n2,3,-1,1,5,0.3048,-1,\nUNITSNAMm m\nXUNITS  m\nEND\n\
                    0.0254 -0.003\n0.0508 0.001\n-0.0127 0.0\n";
        // Left in inches, right in mm, spacing in ft.
        let mixed = "ERDFILEV2.00\n2,3,-1,1,5,1,-1,\nUNITSNAMin      mm\nXUNITS  ft\nEND\n\
                     1 -3\n2 1\n-0.5 0\n";
        // Everything in mm, spacing in mm.
        let in_mm = "ERDFILEV2.00\n2,3,-1,1,5,304.8,-1,\nUNITSNAMmm\nXUNITS  mm\nEND\n\
                     25.4,-3\n50.8,1\n-12.7,0\n";
        let a = read_erd(in_m, ChannelOrder::LeftRight).unwrap();
        for text in [mixed, in_mm] {
            let b = read_erd(text, ChannelOrder::LeftRight).unwrap();
            assert!((a.dx_m - b.dx_m).abs() < 1e-15, "{} vs {}", a.dx_m, b.dx_m);
            assert!(close(&a.left_m, &b.left_m, 1e-15), "{:?}", b.left_m);
            assert!(close(&a.right_m, &b.right_m, 1e-15), "{:?}", b.right_m);
        }
    }

    #[test]
    fn erd_no_units_means_metres() {
        let t = "ERDFILEV2.00\n2,2,-1,1,5,0.1,-1,\nEND\n0.5 0.25\n0.125 1\n";
        let p = read_erd(t, ChannelOrder::LeftRight).unwrap();
        assert_eq!(p.left_m, vec![0.5, 0.125]);
        assert_eq!(p.right_m, vec![0.25, 1.0]);
        assert_eq!(p.start_m, 0.0);
    }

    #[test]
    fn erd_order_by_option_when_unlabelled() {
        let t = "ERDFILEV2.00\n2,2,-1,1,5,0.1,-1,\nTITLE   untitled\nEND\n1 2\n3 4\n";
        let lr = read_erd(t, ChannelOrder::LeftRight).unwrap();
        assert_eq!(
            (lr.left_m.clone(), lr.right_m.clone()),
            (vec![1.0, 3.0], vec![2.0, 4.0])
        );
        let rl = read_erd(t, ChannelOrder::RightLeft).unwrap();
        assert_eq!((rl.left_m, rl.right_m), (vec![2.0, 4.0], vec![1.0, 3.0]));
        assert_eq!(ChannelOrder::default(), ChannelOrder::LeftRight);
    }

    #[test]
    fn erd_order_by_labels_overrides_option() {
        let cases = [
            "LABELS  RElev, LElev",
            "SHORTNAMRElev   LElev",
            "LONGNAMERight wheel path            Left wheel path",
            "SHORTNAMRWP     Elev",
            "LABELS  R L",
        ];
        for kw in cases {
            let t = format!("ERDFILEV2.00\n2,2,-1,1,5,0.1,-1,\n{kw}\nEND\n1 2\n3 4\n");
            let p = read_erd(&t, ChannelOrder::LeftRight).unwrap();
            assert_eq!(p.left_m, vec![2.0, 4.0], "{kw}");
            assert_eq!(p.right_m, vec![1.0, 3.0], "{kw}");
        }
    }

    #[test]
    fn erd_order_by_title() {
        let t =
            "ERDFILEV2.00\n2,2,-1,1,5,0.1,-1,\nTITLE   Right and left elevation\nEND\n1 2\n3 4\n";
        let p = read_erd(t, ChannelOrder::LeftRight).unwrap();
        assert_eq!(p.left_m, vec![2.0, 4.0]);
        assert_eq!(p.right_m, vec![1.0, 3.0]);
        // The title is kept.
        assert_eq!(p.keywords[0].1, "Right and left elevation");
    }

    #[test]
    fn erd_single_channel_is_single_track() {
        let t = "ERDFILEV2.00\n1,3,-1,1,5,0.25,-1,\nUNITSNAMmm\nEND\n1\n2\n3\n";
        let p = read_erd(t, ChannelOrder::RightLeft).unwrap();
        assert!(p.single_track);
        assert_eq!(p.left_m, vec![0.001, 0.002, 0.003]);
        assert_eq!(p.right_m, p.left_m);
        assert_eq!(p.dx_m, 0.25);
    }

    #[test]
    fn erd_unknown_keywords_kept_in_order_crlf_and_bom() {
        let t = "\u{feff}ERDFILEV2.00\r\n2,2,-1,1,5,0.1,-1,\r\nFOOBAR  first\r\nTITLE   road\r\n\
                 ZZ x y\r\nEND\r\n1,2,\r\n3,4,\r\n\r\n";
        let p = read_erd(t, ChannelOrder::LeftRight).unwrap();
        let keys: Vec<_> = p
            .keywords
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_str()))
            .collect();
        assert_eq!(
            keys,
            vec![("FOOBAR", "first"), ("TITLE", "road"), ("ZZ", "x y")]
        );
        assert_eq!(p.right_m, vec![2.0, 4.0]);
    }

    // --- ERD errors ------------------------------------------------------------------------

    #[test]
    fn erd_empty_file() {
        assert_eq!(parse_line(read_erd("", ChannelOrder::LeftRight)).0, 1);
        assert_eq!(parse_line(read_erd(" \n\n", ChannelOrder::LeftRight)).0, 1);
    }

    #[test]
    fn erd_wrong_magic() {
        let (line, msg) = parse_line(read_erd(
            "ERDFILE\n2,2,-1,1,5,0.1\nEND\n",
            Default::default(),
        ));
        assert_eq!(line, 1);
        assert!(msg.contains("ERDFILEV2.00"), "{msg}");
        let (line, _) = parse_line(read_erd("ERDFILEV1.00\n", Default::default()));
        assert_eq!(line, 1);
    }

    #[test]
    fn erd_truncated() {
        // Only the magic line.
        assert_eq!(
            parse_line(read_erd("ERDFILEV2.00\n", Default::default())).0,
            2
        );
        // No END.
        let (line, msg) = parse_line(read_erd(
            "ERDFILEV2.00\n2,2,-1,1,5,0.1,-1,\nTITLE   x\n",
            Default::default(),
        ));
        assert_eq!((line, msg.contains("END")), (4, true), "{msg}");
        // Data cut short: 2 of 4 samples, the file has 6 lines.
        let t = "ERDFILEV2.00\n2,4,-1,1,5,0.1,-1,\nEND\n1 2\n3 4\n";
        let (line, msg) = parse_line(read_erd(t, Default::default()));
        assert_eq!(line, 6, "{msg}");
        assert!(msg.contains("truncated"), "{msg}");
        // Cut in the middle of a row.
        let t = "ERDFILEV2.00\n2,3,-1,1,5,0.1,-1,\nEND\n1 2\n3 4\n5";
        let (line, msg) = parse_line(read_erd(t, Default::default()));
        assert_eq!(line, 6, "{msg}");
    }

    #[test]
    fn erd_sample_count_disagrees() {
        let t = "ERDFILEV2.00\n2,2,-1,1,5,0.1,-1,\nEND\n1 2\n3 4\n5 6\n";
        let (line, msg) = parse_line(read_erd(t, Default::default()));
        assert_eq!(line, 6, "{msg}");
        assert!(msg.contains("declares"), "{msg}");
        let t = "ERDFILEV2.00\n2,1,-1,1,5,0.1,-1,\nEND\n1 2\n";
        assert_eq!(parse_line(read_erd(t, Default::default())).0, 2);
        let t = "ERDFILEV2.00\nx,2,-1,1,5,0.1,-1,\nEND\n1 2\n";
        assert_eq!(parse_line(read_erd(t, Default::default())).0, 2);
        let t = "ERDFILEV2.00\n2,2,-1\nEND\n1 2\n";
        assert_eq!(parse_line(read_erd(t, Default::default())).0, 2);
    }

    #[test]
    fn erd_non_numeric_and_nan() {
        for bad in ["abc", "NaN", "inf", "1.0.0"] {
            let t = format!("ERDFILEV2.00\n2,3,-1,1,5,0.1,-1,\nEND\n1 2\n3 {bad}\n5 6\n");
            let (line, msg) = parse_line(read_erd(&t, Default::default()));
            assert_eq!(line, 5, "{bad}: {msg}");
            assert!(msg.contains("channel 2"), "{msg}");
        }
    }

    #[test]
    fn erd_unequal_columns() {
        let t = "ERDFILEV2.00\n2,3,-1,1,5,0.1,-1,\nEND\n1 2\n3\n5 6\n";
        assert_eq!(parse_line(read_erd(t, Default::default())).0, 5);
        let t = "ERDFILEV2.00\n2,3,-1,1,5,0.1,-1,\nEND\n1 2\n3 4 9\n5 6\n";
        assert_eq!(parse_line(read_erd(t, Default::default())).0, 5);
    }

    #[test]
    fn erd_bad_spacing() {
        for dx in ["0", "-0.25", "0.0", "NaN", "x"] {
            let t = format!("ERDFILEV2.00\n2,2,-1,1,5,{dx},-1,\nEND\n1 2\n3 4\n");
            let (line, msg) = parse_line(read_erd(&t, Default::default()));
            assert_eq!(line, 2, "{dx}: {msg}");
        }
    }

    #[test]
    fn erd_unknown_units() {
        let t = "ERDFILEV2.00\n2,2,-1,1,5,0.1,-1,\nTITLE   t\nUNITSNAMfurlong m\nEND\n1 2\n3 4\n";
        assert_eq!(parse_line(read_erd(t, Default::default())).0, 4);
        let t = "ERDFILEV2.00\n2,2,-1,1,5,0.1,-1,\nXUNITS  parsec\nEND\n1 2\n3 4\n";
        assert_eq!(parse_line(read_erd(t, Default::default())).0, 3);
        // An unused third channel may be in any unit.
        let t = "ERDFILEV2.00\n3,2,-1,1,5,0.1,-1,\nSHORTNAMLeft    Right   Speed\n\
                 UNITSNAMmm      mm      km/h\nEND\n1 2 3\n3 4 5\n";
        let p = read_erd(t, Default::default()).unwrap();
        assert_eq!(p.left_m, vec![0.001, 0.003]);
    }

    #[test]
    fn erd_three_unlabelled_channels_is_an_error() {
        let t = "ERDFILEV2.00\n3,2,-1,1,5,0.1,-1,\nEND\n1 2 3\n3 4 5\n";
        assert_eq!(parse_line(read_erd(t, Default::default())).0, 2);
    }

    #[test]
    fn erd_huge_declared_count_does_not_allocate() {
        let t = "ERDFILEV2.00\n2,999999999999999,-1,1,5,0.1,-1,\nEND\n1 2\n3 4\n";
        assert_eq!(parse_line(read_erd(t, Default::default())).0, 6);
        let t = "ERDFILEV2.00\n999999999999999,2,-1,1,5,0.1,-1,\nEND\n1 2\n3 4\n";
        assert_eq!(parse_line(read_erd(t, Default::default())).0, 2);
    }

    // --- CSV errors ------------------------------------------------------------------------

    #[test]
    fn csv_empty_and_bad_header() {
        assert_eq!(parse_line(read_csv("")).0, 1);
        assert_eq!(parse_line(read_csv("\n \n")).0, 1);
        assert_eq!(parse_line(read_csv("distance_m,left_m\n0,1\n1,2\n")).0, 1);
        assert_eq!(parse_line(read_csv("x,y,z\n0,1,2\n")).0, 1);
        assert_eq!(parse_line(read_csv("distance_m,left_m,left_m\n")).0, 1);
    }

    #[test]
    fn csv_non_uniform_names_the_line() {
        let t = "distance_m,left_m,right_m\n0,0,0\n0.1,0,0\n0.2,0,0\n0.31,0,0\n0.4,0,0\n";
        let (line, msg) = parse_line(read_csv(t));
        assert_eq!(line, 5, "{msg}");
        assert!(msg.contains("non-uniform"), "{msg}");
        // Within 1e-6·dx is accepted.
        let t = "distance_m,elevation_m\n0,0\n0.10000000001,0\n0.2,0\n";
        assert!(read_csv(t).is_ok());
    }

    #[test]
    fn csv_zero_or_negative_spacing() {
        let t = "distance_m,left_m,right_m\n0,0,0\n0,0,0\n";
        assert_eq!(parse_line(read_csv(t)).0, 3);
        let t = "distance_m,left_m,right_m\n1,0,0\n0.5,0,0\n0,0,0\n";
        assert_eq!(parse_line(read_csv(t)).0, 3);
    }

    #[test]
    fn csv_missing_column_and_bad_values() {
        let t = "distance_m,left_m,right_m\n0,0,0\n0.1,0\n0.2,0,0\n";
        let (line, msg) = parse_line(read_csv(t));
        assert_eq!(line, 3);
        assert!(msg.contains("right_m"), "{msg}");
        let t = "distance_m,left_m,right_m\n0,0,0\n0.1,0,\n";
        assert_eq!(parse_line(read_csv(t)).0, 3);
        let t = "distance_m,left_m,right_m\n0,0,0\n0.1,NaN,0\n";
        let (line, msg) = parse_line(read_csv(t));
        assert_eq!(line, 3);
        assert!(msg.contains("left_m"), "{msg}");
        let t = "distance_m,left_m,right_m\n0,0,0\n0.1,x,0\n";
        assert_eq!(parse_line(read_csv(t)).0, 3);
        let t = "distance_m,left_m,right_m\n0,0,0\n0.1,0,0,7\n";
        assert_eq!(parse_line(read_csv(t)).0, 3);
        // Too few rows.
        assert_eq!(parse_line(read_csv("distance_m,elevation_m\n0,1\n")).0, 3);
    }

    #[test]
    fn csv_columns_in_any_order_with_blank_lines() {
        let t = "\nright_m, distance_m ,LEFT_M\r\n2,10,1\r\n\r\n4,10.5,3\r\n";
        let p = read_csv(t).unwrap();
        assert_eq!(p.start_m, 10.0);
        assert_eq!(p.dx_m, 0.5);
        assert_eq!(p.left_m, vec![1.0, 3.0]);
        assert_eq!(p.right_m, vec![2.0, 4.0]);
    }

    // --- format selection ------------------------------------------------------------------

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
