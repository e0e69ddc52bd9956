//! Study and vehicle files: TOML in, library values out.
//!
//! A file is parsed into the library's description ([`ridespec::description`]), which resolves
//! it; this module only reads files (the study, a measured road's profile) and places errors.
//! Every error names the file, the key, and its line and column: serde errors carry a span;
//! errors from resolving carry a key path (`vehicle.spring_n_per_m[2]`) that [`Located`]
//! resolves to the span of that key in the document, or of its nearest parent that is present.

use crate::error::UserError;
use crate::road_file::Channels;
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

    fn line_col(&self, offset: usize) -> (usize, usize) {
        let before = &self.text[..offset.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let col = before
            .rfind('\n')
            .map_or(before.len(), |p| before.len() - p - 1)
            + 1;
        (line, col)
    }

    /// `file:line:col: message`.
    fn at(&self, offset: Option<usize>, message: &str) -> UserError {
        match offset {
            Some(o) => {
                let (l, c) = self.line_col(o);
                UserError(format!("{}:{l}:{c}: {message}", self.path.display()))
            }
            None => UserError(format!("{}: {message}", self.path.display())),
        }
    }

    /// A TOML syntax or type error, with the key it is about when the span falls in a value.
    pub fn serde_error(&self, e: &toml::de::Error) -> UserError {
        let msg = e.message().trim().to_string();
        let start = e.span().map(|s| s.start);
        match start.and_then(|o| self.key_at(o)) {
            Some(key) if !msg.contains(&format!("`{key}`")) => {
                self.at(start, &format!("`{key}`: {msg}"))
            }
            _ => self.at(start, &msg),
        }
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

/// Reads a file, naming it in the error.
pub fn read_text(path: &Path) -> Result<String, UserError> {
    std::fs::read_to_string(path)
        .map_err(|e| UserError(format!("{}: cannot read the file: {e}", path.display())))
}

/// A vehicle file: either a bare vehicle table or a document with a `[vehicle]` table.
pub fn load_vehicle(path: &Path) -> Result<FullCar, UserError> {
    let text = read_text(path)?;
    let doc = Located::new(path, &text);
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Wrapped {
        vehicle: VehicleDescription,
    }
    if let Ok(w) = toml::from_str::<Wrapped>(&text) {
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
    /// Welch segment length, m, segments averaged and degrees of freedom.
    pub segment_m: f64,
    /// Number of Welch segments.
    pub segments: usize,
    /// Degrees of freedom of each auto-spectrum estimate.
    pub dof: f64,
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
    let (study, profile) = study_from_str(&path, &text)?;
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

/// Parses and resolves a study document; a measured road's profile is read relative to the
/// study file.
pub fn study_from_str(path: &Path, text: &str) -> Result<(Study, Option<ProfileInfo>), UserError> {
    let doc = Located::new(path, text);
    let description: StudyDescription = parse(&doc)?;
    let source = description.profile_source().map_err(|e| doc.lib_error(e))?;
    let loaded = match source {
        Some(s) => {
            let file = path.parent().unwrap_or(Path::new(".")).join(s.file);
            let loaded =
                crate::road_file::load_profile(&file, channels(s.channels)).map_err(|e| {
                    UserError(format!(
                        "{} (from `road.profile` in {})",
                        e.0,
                        path.display()
                    ))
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
    let (study, estimate) = description
        .resolve(&default_name, measured.as_ref())
        .map_err(|e| doc.lib_error(e))?;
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
                segment_m: est.segment_m(),
                segments: est.segments,
                dof: est.dof,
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
