//! Study and vehicle files: TOML in, library values out.
//!
//! A file is parsed into the library's description ([`ridespec::description`]), which resolves
//! it; this module only reads files (the study, a measured road's profile) and places errors.
//! Every error names the file, the key, and its line and column: serde errors carry a span;
//! errors from resolving carry a key path (`vehicle.spring_n_per_m[2]`) that [`Located`]
//! resolves to the span of that key in the document, or of its nearest parent that is present.

use crate::error::{self, UserError};
use crate::road_file::{Channels, ProfileError};
use ridespec::description::{MeasuredProfile, StudyDescription, VehicleDescription};
use ridespec::model::FullCar;
use ridespec::road::io::ChannelOrder;
use ridespec::study::Study;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A TOML document kept beside its parsed form, to turn key paths into line:column.
pub struct Located<'a> {
    pub(crate) path: &'a Path,
    text: &'a str,
}

impl<'a> Located<'a> {
    /// Wraps a document read from `path`.
    pub fn new(path: &'a Path, text: &'a str) -> Self {
        Located { path, text }
    }

    /// Line and column (in characters) of byte `offset`.
    fn line_col(&self, offset: usize) -> (usize, usize) {
        let mut o = offset.min(self.text.len());
        while !self.text.is_char_boundary(o) {
            o -= 1;
        }
        let before = &self.text[..o];
        let line = before.matches('\n').count() + 1;
        let start = before.rfind('\n').map_or(0, |p| p + 1);
        (line, before[start..].chars().count() + 1)
    }

    /// `file:line:col: message`; at 1:1 when there is no better place.
    fn at(&self, offset: Option<usize>, message: &str) -> UserError {
        let (l, c) = self.line_col(offset.unwrap_or(0));
        error::at(self.path, l, c, message)
    }

    /// A TOML syntax or type error, with the key it is about when the span falls in a value.
    pub fn serde_error(&self, e: &toml::de::Error) -> UserError {
        let msg = e.message().trim().to_string();
        let start = e.span().map(|s| s.start);
        if msg.starts_with("duplicate key") || msg.starts_with("duplicate table") {
            if let Some(key) = start.and_then(|o| self.written_key_at(o)) {
                return self.at(
                    start,
                    &format!("`{key}`: {msg}: `{key}` is given twice; keep one"),
                );
            }
        }
        // An unknown key's span is the key itself, not a value: its path is read from the text,
        // and it leads the message even when the message quotes the key's own name.
        let unknown = msg.starts_with("unknown field");
        let key = start.and_then(|o| {
            self.key_at(o)
                .or_else(|| unknown.then(|| self.written_key_at(o)).flatten())
        });
        match key {
            Some(key) if unknown || !msg.contains(&format!("`{key}`")) => {
                self.at(start, &format!("`{key}`: {msg}"))
            }
            _ => self.at(start, &msg),
        }
    }

    /// The dotted path of the key written at byte `offset`, read from the text itself (for an
    /// error the parser reports before any value exists, such as a duplicate key): a table
    /// header's path (`road`, `cases[1]`), or a key inside the table whose header comes before
    /// it (`road.band_cpm`, `cases[1].name`).
    fn written_key_at(&self, offset: usize) -> Option<String> {
        let offset = offset.min(self.text.len());
        let start = self.text.get(..offset)?.rfind('\n').map_or(0, |p| p + 1);
        let line = self.text[start..].lines().next()?;
        let clean = |k: &str| -> String {
            k.split('.')
                .map(|p| p.trim().trim_matches('"').trim_matches('\''))
                .collect::<Vec<_>>()
                .join(".")
        };
        // The path of a header line, with the index of an array of tables.
        let header = |before: &str, h: &str| -> Option<String> {
            let h = h.trim();
            if let Some(inner) = h.strip_prefix("[[") {
                let path = clean(&inner[..inner.find("]]")?]);
                let n = before
                    .lines()
                    .filter(|l| {
                        l.trim()
                            .strip_prefix("[[")
                            .and_then(|i| i.find("]]").map(|e| clean(&i[..e])))
                            .is_some_and(|p| p == path)
                    })
                    .count();
                Some(format!("{path}[{n}]"))
            } else {
                let inner = h.strip_prefix('[')?;
                Some(clean(&inner[..inner.find(']')?]))
            }
        };
        let before = &self.text[..start];
        if line.trim_start().starts_with('[') {
            return header(before, line);
        }
        let key = clean(line.split('=').next()?);
        let table = before
            .lines()
            .enumerate()
            .filter(|(_, l)| l.trim_start().starts_with('['))
            .last()
            .and_then(|(i, l)| {
                let upto: String = before.lines().take(i).collect::<Vec<_>>().join("\n");
                header(&upto, l)
            });
        Some(match table {
            Some(t) => format!("{t}.{key}"),
            None => key,
        })
    }

    /// The dotted path of the innermost key whose value contains byte `offset`.
    fn key_at(&self, offset: usize) -> Option<String> {
        use toml::de::{DeTable, DeValue};
        fn walk(v: &toml::Spanned<DeValue>, offset: usize, path: String) -> Option<String> {
            // Container spans do not always cover their contents (an array of tables is
            // spread over the file), so descend everywhere and match on the leaves.
            let leaf = v.span().contains(&offset) || v.span().start == offset;
            let deeper = match v.get_ref() {
                DeValue::Table(t) => t.iter().find_map(|(k, child)| {
                    let p = if path.is_empty() {
                        k.get_ref().to_string()
                    } else {
                        format!("{path}.{}", k.get_ref())
                    };
                    walk(child, offset, p)
                }),
                DeValue::Array(a) => a
                    .iter()
                    .enumerate()
                    .find_map(|(i, child)| walk(child, offset, format!("{path}[{i}]"))),
                _ => None,
            };
            let is_leaf = !matches!(v.get_ref(), DeValue::Table(_) | DeValue::Array(_));
            deeper.or(if leaf && (is_leaf || !path.is_empty()) {
                Some(path)
            } else {
                None
            })
        }
        let root = DeTable::parse(self.text).ok()?;
        root.get_ref()
            .iter()
            .find_map(|(k, v)| walk(v, offset, k.get_ref().to_string()))
    }

    /// An error about the parameter at `key` (a dotted path with `[i]` indices).
    pub fn key_error(&self, key: &str, message: &str) -> UserError {
        let offset = self.find(key);
        self.at(offset, &format!("`{key}`: {message}"))
    }

    /// A library error, placed at its key when it has one.
    pub fn lib_error(&self, e: ridespec::Error) -> UserError {
        match &e {
            ridespec::Error::InvalidParameter { key, reason } => self.key_error(key, reason),
            _ => self.at(None, &e.to_string()),
        }
    }

    /// A library error about a value of the table `table`, its key relative to that table.
    fn lib_error_in(&self, table: &str, e: ridespec::Error) -> UserError {
        match &e {
            ridespec::Error::InvalidParameter { key, reason } => {
                self.key_error(&format!("{table}.{key}"), reason)
            }
            _ => self.lib_error(e),
        }
    }

    /// Byte offset of the value at `key`, or of the nearest parent present in the document.
    pub fn find(&self, key: &str) -> Option<usize> {
        use toml::de::{DeTable, DeValue};
        let root = DeTable::parse(self.text).ok()?;
        let mut segments = Vec::new();
        for part in key.split('.') {
            let (name, rest) = part.split_once('[').unwrap_or((part, ""));
            segments.push((name.to_string(), None));
            for idx in rest.split('[') {
                if let Ok(i) = idx.trim_end_matches(']').parse::<usize>() {
                    segments.push((String::new(), Some(i)));
                }
            }
        }
        let mut best = None;
        let mut table = Some(root.get_ref());
        let mut current: Option<&toml::Spanned<DeValue>> = None;
        for (name, index) in &segments {
            let next = match index {
                None => {
                    let t = match current {
                        None => table?,
                        Some(v) => match v.get_ref() {
                            DeValue::Table(t) => t,
                            _ => break,
                        },
                    };
                    table = None;
                    t.iter()
                        .find(|(k, _)| k.get_ref().as_ref() == name.as_str())
                        .map(|(_, v)| v)
                }
                Some(i) => match current.map(|v| v.get_ref()) {
                    Some(DeValue::Array(a)) => a.get(*i),
                    _ => None,
                },
            };
            match next {
                Some(v) => {
                    best = Some(v.span().start);
                    current = Some(v);
                }
                None => break,
            }
        }
        best
    }
}

fn parse<T: for<'de> Deserialize<'de>>(doc: &Located) -> Result<T, UserError> {
    toml::from_str(doc.text).map_err(|e| doc.serde_error(&e))
}

/// The largest input file ridespec reads: 1 GiB. Studies, vehicles, profiles, speed profiles
/// and test tables are all text read whole; a larger file is refused before it is read.
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// The bytes of the input file `path`, or why they cannot be had (without the file's name):
/// it must exist, be a regular file (or a symbolic link to one) and hold at most
/// [`MAX_INPUT_BYTES`]. Devices (`/dev/zero`), FIFOs, sockets and directories are refused
/// before they are opened, so nothing blocks and nothing is read without end.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, String> {
    use std::io::Read;
    let reason = |e: std::io::Error| match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".to_string(),
        std::io::ErrorKind::PermissionDenied => "cannot read the file: permission denied".into(),
        _ => format!("cannot read the file: {e}"),
    };
    let meta = std::fs::metadata(path).map_err(reason)?;
    if meta.is_dir() {
        return Err("is a directory, not a file".into());
    }
    if !meta.is_file() {
        return Err(
            "is not a regular file (a device, FIFO or socket): inputs must be regular files".into(),
        );
    }
    let too_big = |n: u64| {
        format!(
            "is {n} bytes, more than the {} bytes (1 GiB) ridespec reads from one input file",
            MAX_INPUT_BYTES
        )
    };
    if meta.len() > MAX_INPUT_BYTES {
        return Err(too_big(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(reason)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(reason)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_big(bytes.len() as u64));
    }
    Ok(bytes)
}

/// `bytes` as UTF-8 text, or `FILE:LINE:COL: not UTF-8 text` at the first bad byte.
pub fn utf8(path: &Path, bytes: Vec<u8>) -> Result<String, UserError> {
    String::from_utf8(bytes).map_err(|e| {
        let bytes = e.as_bytes();
        let bad = e.utf8_error().valid_up_to();
        let before = std::str::from_utf8(&bytes[..bad]).unwrap_or_default();
        let line = before.matches('\n').count() + 1;
        let start = before.rfind('\n').map_or(0, |p| p + 1);
        let col = before[start..].chars().count() + 1;
        error::at(
            path,
            line,
            col,
            &format!(
                "not UTF-8 text: byte 0x{:02x} (byte {} of the file) does not start a UTF-8 character",
                bytes[bad],
                bad + 1
            ),
        )
    })
}

/// Reads a text input file (see [`read_bytes`]), naming it in the error.
pub fn read_text(path: &Path) -> Result<String, UserError> {
    let bytes = read_bytes(path).map_err(|r| UserError(format!("{}: {r}", path.display())))?;
    utf8(path, bytes)
}

/// A vehicle file: either a bare vehicle table or a document with a `[vehicle]` table, such
/// as a study file (`ridespec init` writes one), whose other tables are then not read.
pub fn load_vehicle(path: &Path) -> Result<FullCar, UserError> {
    let text = read_text(path)?;
    vehicle_from_str(path, &text)
}

/// [`load_vehicle`] of the text `text` read from `path`.
pub fn vehicle_from_str(path: &Path, text: &str) -> Result<FullCar, UserError> {
    let doc = Located::new(path, text);
    let table: toml::Table = parse(&doc)?;
    if table.contains_key("vehicle") {
        /// A document with a `[vehicle]` table; its other keys (a study's) are not read here.
        #[derive(Deserialize)]
        struct WithVehicle {
            vehicle: VehicleDescription,
        }
        let w: WithVehicle = parse(&doc)?;
        return w
            .vehicle
            .resolve()
            .map_err(|e| doc.lib_error_in("vehicle", e));
    }
    let bare: VehicleDescription = parse(&doc)?;
    bare.resolve().map_err(|e| doc.lib_error(e))
}

/// The vehicle named on the command line: a preset name or a file.
pub fn vehicle_arg(arg: &str) -> Result<FullCar, UserError> {
    if Path::new(arg).exists() {
        load_vehicle(Path::new(arg))
    } else if arg.ends_with(".toml") {
        Err(UserError(format!("{arg}: no such file")))
    } else {
        FullCar::preset(arg).map_err(|e| UserError(format!("--vehicle: {}", reason_of(e))))
    }
}

fn reason_of(e: ridespec::Error) -> String {
    match e {
        ridespec::Error::InvalidParameter { reason, .. } => reason,
        other => other.to_string(),
    }
}

/// The measured profile a study's road came from.
#[derive(Debug, Clone)]
pub struct ProfileInfo {
    /// The file as written in the study, and as resolved.
    pub path: PathBuf,
    /// SHA-256 of the file, hex.
    pub sha256: String,
    /// Samples per track.
    pub samples: usize,
    /// Spacing, m.
    pub dx_m: f64,
    /// Length, m.
    pub length_m: f64,
    /// Whether it had one track.
    pub single_track: bool,
    /// The spectral estimate: estimator, resolution, coverage of the band, bands.
    pub estimate: ridespec::road::EstimateSummary,
    /// The profile itself, for the road figure.
    pub profile: ridespec::road::Profile,
}

/// Where a study came from.
#[derive(Debug, Clone)]
pub enum StudySource {
    /// The embedded paper study.
    Embedded,
    /// A study file.
    File(PathBuf),
}

/// Loads a study: `paper` is the embedded study, anything else a TOML file.
pub fn load_study(arg: &str) -> Result<(Study, StudySource, Option<ProfileInfo>), UserError> {
    if arg == "paper" && !Path::new(arg).exists() {
        return Ok((Study::paper(), StudySource::Embedded, None));
    }
    let path = PathBuf::from(arg);
    let text = read_text(&path)?;
    let (mut study, profile) = study_from_str(&path, &text)?;
    printable_names(&mut study);
    Ok((study, StudySource::File(path), profile))
}

/// A study document parsed (for its `[map]` table and its `[road]`, which a road mix of classes
/// builds on), with its path and text kept to place later errors; `None` for `paper`.
pub fn map_description(
    arg: &str,
) -> Result<Option<(PathBuf, String, StudyDescription)>, UserError> {
    if arg == "paper" && !Path::new(arg).exists() {
        return Ok(None);
    }
    let path = PathBuf::from(arg);
    let text = read_text(&path)?;
    let description: StudyDescription = parse(&Located::new(&path, &text))?;
    Ok(Some((path, text, description)))
}

/// The study's free-text names (its own, its cases') with control characters written as
/// visible `\u{..}` escapes, once, before any output: the terminal, the CSV and JSON files, the
/// report and the figures then all show the same harmless text. (Point and index-set names
/// are restricted to letters, digits, `-` and `_` by [`Study::validate`].)
pub fn printable_names(study: &mut Study) {
    study.name = error::printable(&study.name).into_owned();
    for c in &mut study.cases {
        c.name = error::printable(&c.name).into_owned();
    }
}

/// Parses and resolves a study document; a measured road's profile is read relative to the
/// study file.
pub fn study_from_str(path: &Path, text: &str) -> Result<(Study, Option<ProfileInfo>), UserError> {
    let doc = Located::new(path, text);
    let description: StudyDescription = parse(&doc)?;
    study_from_description(path, text, &description, |d, name, profile| {
        d.resolve(name, profile)
    })
}

/// A study document parsed into `description` and resolved by `resolve` (with the study's
/// default name and its measured profile, read relative to the study file); errors are placed
/// in `text`.
pub fn study_from_description(
    path: &Path,
    text: &str,
    description: &StudyDescription,
    resolve: impl FnOnce(
        &StudyDescription,
        &str,
        Option<&MeasuredProfile>,
    ) -> ridespec::Result<(Study, Option<ridespec::road::welch::RoadPsd>)>,
) -> Result<(Study, Option<ProfileInfo>), UserError> {
    let doc = Located::new(path, text);
    let source = description.profile_source().map_err(|e| doc.lib_error(e))?;
    let loaded =
        match source {
            Some(s) => {
                let file = path.parent().unwrap_or(Path::new(".")).join(s.file);
                let loaded = crate::road_file::read_profile_file(&file, channels(s.channels))
                    .map_err(|e| match e {
                        // The file cannot be had: point at where the study names it.
                        ProfileError::Access(r) => {
                            doc.key_error("road.profile", &format!("{}: {r}", file.display()))
                        }
                        ProfileError::Content(e) => UserError(format!(
                            "{} (from `road.profile` in {})",
                            e.0,
                            path.display()
                        )),
                    })?;
                Some((file.display().to_string(), file, loaded))
            }
            None => None,
        };
    let measured = loaded.as_ref().map(|(name, _, l)| MeasuredProfile {
        profile: &l.profile,
        name,
    });
    let default_name = path
        .file_stem()
        .map_or("study".into(), |s| s.to_string_lossy().into_owned());
    let (study, estimate) =
        resolve(description, &default_name, measured.as_ref()).map_err(|e| doc.lib_error(e))?;
    let profile = match (loaded, estimate) {
        (Some((_, path, loaded)), Some(est)) => {
            let p = loaded.profile;
            Some(ProfileInfo {
                path,
                sha256: loaded.sha256,
                samples: p.len(),
                dx_m: p.dx_m,
                length_m: p.length_m(),
                single_track: p.single_track,
                estimate: est.summary(study.road.band_cpm),
                profile: p,
            })
        }
        _ => None,
    };
    Ok((study, profile))
}

/// The CLI's name for a channel order.
fn channels(order: ChannelOrder) -> Channels {
    match order {
        ChannelOrder::LeftRight => Channels::LeftRight,
        ChannelOrder::RightLeft => Channels::RightLeft,
    }
}
