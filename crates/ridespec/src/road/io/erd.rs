//! ERD, the UMTRI / ProVAL text format for road profiles: read and written.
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

use std::fmt::Write as _;

use super::channels::{erd_sides, ChannelOrder};
use super::units::Unit;
use super::{finish, strip_bom};
use crate::error::{column_of, parse_number_at, shorten, Error, Result};
use crate::road::profile::Profile;

/// Keywords the ERD reader interprets itself (and so does not keep) and the writer generates.
const ERD_RESERVED: [&str; 9] = [
    "END", "UNITSNAM", "YUNITS", "XUNITS", "XSTART", "LABELS", "SHORTNAM", "LONGNAME", "GENNAME",
];

/// Channel-name keywords, in the order they are consulted for the sides.
pub(super) const ERD_LABEL_KEYS: [&str; 4] = ["LABELS", "SHORTNAM", "LONGNAME", "GENNAME"];

/// One header keyword line.
pub(super) struct Keyword<'a> {
    line: usize,
    /// Column of the value on its line, in characters.
    col: usize,
    pub(super) key: &'a str,
    pub(super) value: &'a str,
}

/// Reads an ERD file (see the module documentation for what is read and how).
///
/// # Errors
/// An [`Error::Parse`] naming the line: a missing or foreign magic line, a bad line 2, no `END`,
/// unknown units, unlabelled channels beyond two, a value that is not a finite number, a row of the
/// wrong width, or fewer or more samples than line 2 declares.
pub fn read_erd(text: &str, order: ChannelOrder) -> Result<Profile> {
    let text = strip_bom(text);
    if text.trim().is_empty() {
        return Err(Error::parse_at(1, 1, "empty file"));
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
            col: column_of(line, value),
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
                Error::parse_at(
                    kw.line,
                    kw.col,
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
            parse_number_at(tok, kw.line, kw.col, "XSTART")?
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
            return Err(Error::parse_at(
                ln,
                column_of(line, first),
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
                return Err(Error::parse_at(
                    ln,
                    column_of(line, tok),
                    format!("{found} values on this row, expected {nchan} (one per channel)"),
                ));
            }
            let v = parse_value(tok, ln, k + 1).map_err(|e| match e {
                Error::Parse { message, .. } => Error::parse_at(ln, column_of(line, tok), message),
                other => other,
            })?;
            if k == li {
                left.push(v);
            }
            if !single && k == ri {
                right.push(v);
            }
            k += 1;
        }
        if k < nchan {
            return Err(Error::parse_at(
                ln,
                line.chars().count() + 1,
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
        return Err(Error::parse_at(
            last_line + 1,
            1,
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
    let at = |f: &str| column_of(dims, f);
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
            Error::parse_at(
                2,
                at(s),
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
        return Err(Error::parse_at(
            2,
            at(fields[0]),
            "the file declares 0 channels",
        ));
    }
    if nsamp < 2 {
        return Err(Error::parse_at(
            2,
            at(fields[1]),
            format!("a profile needs at least 2 samples per channel, line 2 declares {nsamp}"),
        ));
    }
    let dx = fields[5].parse::<f64>().map_err(|_| {
        Error::parse_at(
            2,
            at(fields[5]),
            format!(
                "the spacing (field 6 of line 2) is not a number: `{}`",
                shorten(fields[5])
            ),
        )
    })?;
    if !dx.is_finite() {
        return Err(Error::parse_at(
            2,
            at(fields[5]),
            format!("the spacing (field 6 of line 2) must be finite, found {dx}"),
        ));
    }
    if dx <= 0.0 {
        return Err(Error::parse_at(
            2,
            at(fields[5]),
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

/// Splits a per-channel keyword value into exactly `nchan` fields, if it can: by commas or
/// tabs, by blanks, by runs of two or more blanks, or in 8-character columns.
pub(super) fn split_channels(value: &str, nchan: usize) -> Option<Vec<&str>> {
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
    Each {
        line: usize,
        col: usize,
        units: Vec<String>,
    },
}

impl ChannelUnits {
    fn get(&self, i: usize) -> Result<Unit> {
        match self {
            ChannelUnits::All(u) => Ok(*u),
            ChannelUnits::Each { line, col, units } => {
                let u = units[i].as_str();
                Unit::parse_elevation(u).ok_or_else(|| {
                    Error::parse_at(
                        *line,
                        *col,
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
                Error::parse_at(
                    kw.line,
                    kw.col,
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
            col: kw.col,
            units: units.into_iter().map(str::to_string).collect(),
        }),
        None => Err(Error::parse_at(
            kw.line,
            kw.col,
            format!(
                "{} lists {} units for {nchan} channels",
                kw.key.to_ascii_uppercase(),
                words.len()
            ),
        )),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::io::test_support::{close, parse_line, sample_profile};
    use crate::road::io::Format;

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
    fn erd_huge_declared_count_does_not_allocate() {
        let t = "ERDFILEV2.00\n2,999999999999999,-1,1,5,0.1,-1,\nEND\n1 2\n3 4\n";
        assert_eq!(parse_line(read_erd(t, Default::default())).0, 6);
        let t = "ERDFILEV2.00\n999999999999999,2,-1,1,5,0.1,-1,\nEND\n1 2\n3 4\n";
        assert_eq!(parse_line(read_erd(t, Default::default())).0, 2);
    }
}
