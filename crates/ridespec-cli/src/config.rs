//! Study and vehicle files: TOML in, library values out.
//!
//! Parsing ("what the user typed") is kept apart from resolving ("the objects we build"). Every
//! error names the file, the key, and its line and column: serde errors carry a span; errors
//! from validation carry a key path (`vehicle.spring_n_per_m[2]`) that [`Located`] resolves to
//! the span of that key in the document, or of its nearest parent that is present.

use crate::error::UserError;
use ridespec::model::full_car::outputs::BodyPoint;
use ridespec::model::{Battery, Formulation, FullCar};
use ridespec::road::{
    ClassBound, Coherence, IsoClass, ProfileSpectrumOptions, RoadSpectrum, TrackPsd,
    DEFAULT_BAND_CPM,
};
use ridespec::study::{Aggregation, Case, GridSpec, IndexSet, Study, DEFAULT_REPORT_SPEEDS_MPS};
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

/// The `[vehicle]` table: a preset to start from, then any parameter overriding it.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    preset: Option<String>,
    body_mass_kg: Option<f64>,
    roll_inertia_kg_m2: Option<f64>,
    pitch_inertia_kg_m2: Option<f64>,
    a_m: Option<f64>,
    b_m: Option<f64>,
    c_m: Option<f64>,
    d_m: Option<f64>,
    cg_height_m: Option<f64>,
    spring_n_per_m: Option<[f64; 4]>,
    damper_n_s_per_m: Option<[f64; 4]>,
    tyre_stiffness_n_per_m: Option<[f64; 4]>,
    tyre_damping_n_s_per_m: Option<[f64; 4]>,
    wheel_mass_kg: Option<[f64; 4]>,
    battery: Option<BatteryFile>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct BatteryFile {
    mass_kg: Option<f64>,
    e_m: Option<f64>,
    f_m: Option<f64>,
}

impl VehicleFile {
    /// Resolves against the preset; without a preset every parameter must be given.
    /// `prefix` is the table's key path in the document (`vehicle`, or empty).
    fn resolve(&self, doc: &Located, prefix: &str) -> Result<FullCar, UserError> {
        let key = |k: &str| {
            if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            }
        };
        let base = match &self.preset {
            Some(name) => Some(
                FullCar::preset(name).map_err(|e| doc.key_error(&key("preset"), &reason_of(e)))?,
            ),
            None => None,
        };
        macro_rules! get {
            ($field:ident) => {
                match (self.$field, &base) {
                    (Some(v), _) => v,
                    (None, Some(b)) => b.$field,
                    (None, None) => {
                        return Err(doc.key_error(
                            &key(stringify!($field)),
                            concat!(
                                "missing `",
                                stringify!($field),
                                "` (give it, or start from a preset with `preset = \"paper-ev\"`)"
                            ),
                        ))
                    }
                }
            };
        }
        let battery_base = base.as_ref().map(|b| b.battery);
        let bf = self.battery.as_ref();
        let battery = Battery {
            mass_kg: match (bf.and_then(|b| b.mass_kg), battery_base) {
                (Some(m), _) => m,
                (None, Some(b)) => b.mass_kg,
                (None, None) => 0.0,
            },
            e_m: bf.and_then(|b| b.e_m).unwrap_or(0.0),
            f_m: bf.and_then(|b| b.f_m).unwrap_or(0.0),
        };
        let car = FullCar {
            body_mass_kg: get!(body_mass_kg),
            roll_inertia_kg_m2: get!(roll_inertia_kg_m2),
            pitch_inertia_kg_m2: get!(pitch_inertia_kg_m2),
            a_m: get!(a_m),
            b_m: get!(b_m),
            c_m: get!(c_m),
            d_m: get!(d_m),
            cg_height_m: self
                .cg_height_m
                .or(base.as_ref().map(|b| b.cg_height_m))
                .unwrap_or(0.0),
            spring_n_per_m: get!(spring_n_per_m),
            damper_n_s_per_m: get!(damper_n_s_per_m),
            tyre_stiffness_n_per_m: get!(tyre_stiffness_n_per_m),
            tyre_damping_n_s_per_m: self
                .tyre_damping_n_s_per_m
                .or(base.as_ref().map(|b| b.tyre_damping_n_s_per_m))
                .unwrap_or([0.0; 4]),
            wheel_mass_kg: get!(wheel_mass_kg),
            battery,
        };
        car.validate().map_err(|e| match e {
            ridespec::Error::InvalidParameter { key: k, reason } => {
                doc.key_error(&key(&k), &reason)
            }
            other => doc.lib_error(other),
        })?;
        // A vehicle that validates can still be singular (it is not, with positive springs and
        // tyres, but the check costs nothing and guards future builders).
        let model = car
            .linear_model(Formulation::Consistent)
            .map_err(|e| doc.lib_error(e))?;
        ridespec::statics::static_equilibrium(&model).map_err(|e| {
            doc.key_error(
                &key("spring_n_per_m"),
                &format!("{e} (the springs must hold the body in heave, roll and pitch)"),
            )
        })?;
        Ok(car)
    }
}

/// A vehicle file: either a bare vehicle table or a document with a `[vehicle]` table.
pub fn load_vehicle(path: &Path) -> Result<FullCar, UserError> {
    let text = read_text(path)?;
    let doc = Located::new(path, &text);
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Wrapped {
        vehicle: VehicleFile,
    }
    if let Ok(w) = toml::from_str::<Wrapped>(&text) {
        return w.vehicle.resolve(&doc, "vehicle");
    }
    let bare: VehicleFile = parse(&doc)?;
    bare.resolve(&doc, "")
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

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    name: Option<String>,
    formulation: Option<Formulation>,
    vehicle: Option<VehicleFile>,
    cases: Option<Vec<Case>>,
    speeds: Option<SpeedsFile>,
    road: Option<RoadFile>,
    grid: Option<GridSpec>,
    integration: Option<IntegrationFile>,
    index: Option<IndexFile>,
    outputs: Option<Vec<String>>,
    points: Option<Vec<BodyPoint>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpeedsFile {
    from_mps: Option<f64>,
    to_mps: Option<f64>,
    step_mps: Option<f64>,
    list_mps: Option<Vec<f64>>,
    report_mps: Option<Vec<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct IntegrationFile {
    band_hz: Option<[f64; 2]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct IndexFile {
    aggregation: Option<Aggregation>,
    speed_weights: Option<Vec<f64>>,
    sets: Option<Vec<IndexSet>>,
}

/// The `[road]` table.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RoadFile {
    iso8608_class: Option<String>,
    bound: Option<ClassBound>,
    gd_n0_m3: Option<f64>,
    n0_cpm: Option<f64>,
    phi_omega0_m3: Option<f64>,
    omega0_rad_per_m: Option<f64>,
    waviness: Option<f64>,
    band_cpm: Option<[f64; 2]>,
    coherence: Option<CoherenceFile>,
    track_spacing_m: Option<f64>,
    coherence_waviness: Option<f64>,
    profile: Option<String>,
    segment_m: Option<f64>,
    overlap: Option<f64>,
    channels: Option<String>,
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

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum CoherenceFile {
    Named(String),
    Constant(f64),
}

impl RoadFile {
    /// The coherence model a user wrote; `w` is the waviness an isotropic model defaults to.
    fn stated_coherence(
        &self,
        c: &CoherenceFile,
        doc: &Located,
        track_width_m: f64,
        w: f64,
    ) -> Result<Coherence, UserError> {
        match c {
            CoherenceFile::Constant(r) => Ok(Coherence::Constant(*r)),
            CoherenceFile::Named(n) => match n.as_str() {
                "independent" => Ok(Coherence::Independent),
                "identical" => Ok(Coherence::Identical),
                "isotropic" => Ok(isotropic(self, track_width_m, w)),
                other => Err(doc.key_error(
                    "road.coherence",
                    &format!(
                        "unknown coherence `{other}`; use `independent`, `identical`, `isotropic` or a number in [−1, 1]"
                    ),
                )),
            },
        }
    }

    /// A road from a measured profile: its Welch auto- and complex cross-spectra.
    fn resolve_profile(
        &self,
        doc: &Located,
        file: &str,
        track_width_m: f64,
    ) -> Result<(RoadSpectrum, ProfileInfo), UserError> {
        if self.iso8608_class.is_some() || self.gd_n0_m3.is_some() || self.phi_omega0_m3.is_some() {
            return Err(doc.key_error(
                "road.profile",
                "give either a profile or a formula (iso8608_class, gd_n0_m3, phi_omega0_m3), not both",
            ));
        }
        let base = doc.path.parent().unwrap_or(Path::new("."));
        let path = base.join(file);
        let channels = match self.channels.as_deref() {
            None | Some("left-right") => crate::road_file::Channels::LeftRight,
            Some("right-left") => crate::road_file::Channels::RightLeft,
            Some(other) => {
                return Err(doc.key_error(
                    "road.channels",
                    &format!("unknown channel order `{other}`; use `left-right` or `right-left`"),
                ))
            }
        };
        let loaded = crate::road_file::load_profile(&path, channels).map_err(|e| {
            UserError(format!(
                "{} (from `road.profile` in {})",
                e.0,
                doc.path.display()
            ))
        })?;
        let p = &loaded.profile;
        let defaults = ProfileSpectrumOptions::default();
        let opts = ProfileSpectrumOptions {
            segment_m: self.segment_m,
            overlap: self.overlap.unwrap_or(defaults.overlap),
            band_cpm: self.band_cpm.map_or(defaults.band_cpm, |b| (b[0], b[1])),
        };
        let (mut road, est) = RoadSpectrum::from_profile(p, &opts).map_err(|e| match e {
            ridespec::Error::InvalidParameter { key, reason } if key == "band_cpm" => {
                doc.key_error("road.band_cpm", &reason)
            }
            ridespec::Error::InvalidParameter { key, reason } => {
                let k = if key.contains("overlap") {
                    "road.overlap"
                } else {
                    "road.segment_m"
                };
                doc.key_error(k, &format!("{reason} (profile {})", path.display()))
            }
            other => doc.key_error("road.profile", &other.to_string()),
        })?;
        if p.single_track {
            // One measured track serves both sides; the coherence between them is the user's.
            road.coherence = match &self.coherence {
                None => {
                    return Err(doc.key_error(
                        "road.profile",
                        &format!(
                            "{} has a single track: state the left/right `coherence` (isotropic, independent, identical or a number)",
                            path.display()
                        ),
                    ))
                }
                Some(c) => self.stated_coherence(c, doc, track_width_m, 2.0)?,
            };
            road.coherence
                .validate("road.coherence")
                .map_err(|e| doc.key_error("road.coherence", &reason_of(e)))?;
        } else if self.coherence.is_some() {
            return Err(doc.key_error(
                "road.coherence",
                "a two-track profile brings its own measured coherence; remove `coherence`",
            ));
        }
        let info = ProfileInfo {
            path,
            sha256: loaded.sha256,
            samples: p.len(),
            dx_m: p.dx_m,
            length_m: p.length_m(),
            single_track: p.single_track,
            segment_m: est.segment_m(),
            segments: est.segments,
            dof: est.dof,
            profile: p.clone(),
        };
        Ok((road, info))
    }

    fn resolve(&self, doc: &Located, track_width_m: f64) -> Result<RoadSpectrum, UserError> {
        for (k, set) in [
            ("segment_m", self.segment_m.is_some()),
            ("overlap", self.overlap.is_some()),
            ("channels", self.channels.is_some()),
        ] {
            if set {
                return Err(doc.key_error(
                    &format!("road.{k}"),
                    "only applies to a road from a measured `profile`",
                ));
            }
        }
        let forms = [
            self.iso8608_class.is_some(),
            self.gd_n0_m3.is_some(),
            self.phi_omega0_m3.is_some(),
        ];
        if forms.iter().filter(|&&b| b).count() > 1 {
            return Err(doc.key_error(
                "road",
                "give one of `iso8608_class`, `gd_n0_m3` (cycles/m form) or `phi_omega0_m3` (angular form)",
            ));
        }
        let psd = if let Some(g) = self.gd_n0_m3 {
            TrackPsd::PowerLaw {
                gd_n0_m3: g,
                n0_cpm: self.n0_cpm.unwrap_or(ridespec::road::iso8608::ISO_N0_CPM),
                waviness: self.waviness.unwrap_or(2.0),
            }
        } else if let Some(p) = self.phi_omega0_m3 {
            TrackPsd::power_law_angular(
                p,
                self.omega0_rad_per_m.unwrap_or(1.0),
                self.waviness.unwrap_or(2.0),
            )
        } else {
            let class: IsoClass = self
                .iso8608_class
                .as_deref()
                .unwrap_or("A")
                .parse()
                .map_err(|e| doc.key_error("road.iso8608_class", &reason_of(e)))?;
            if self.waviness.is_some_and(|w| w != 2.0) {
                return Err(doc.key_error(
                    "road.waviness",
                    "ISO 8608 classes have w = 2; for another waviness give `gd_n0_m3` and `waviness`",
                ));
            }
            TrackPsd::iso8608(class, self.bound.unwrap_or_default())
        };
        let named_key = |k: &str| format!("road.{k}");
        let map_psd = |e: ridespec::Error| match e {
            ridespec::Error::InvalidParameter { key, reason } => {
                let leaf = key.rsplit('.').next().unwrap_or("").to_string();
                let k = match leaf.as_str() {
                    "gd_n0_m3" if self.phi_omega0_m3.is_some() => "phi_omega0_m3".to_string(),
                    "n0_cpm" if self.phi_omega0_m3.is_some() => "omega0_rad_per_m".to_string(),
                    other => other.to_string(),
                };
                doc.key_error(&named_key(&k), &reason)
            }
            other => doc.lib_error(other),
        };
        psd.validate("road").map_err(map_psd)?;
        let w = psd.waviness().unwrap_or(2.0);
        let coherence = match &self.coherence {
            None => isotropic(self, track_width_m, w),
            Some(c) => self.stated_coherence(c, doc, track_width_m, w)?,
        };
        coherence.validate("road.coherence").map_err(|e| match e {
            ridespec::Error::InvalidParameter { key, reason } => {
                let k = if key.ends_with("track_spacing_m") {
                    "road.track_spacing_m"
                } else if key.ends_with("waviness") {
                    "road.coherence_waviness"
                } else {
                    "road.coherence"
                };
                doc.key_error(k, &reason)
            }
            other => doc.lib_error(other),
        })?;
        let band = self.band_cpm.map_or(DEFAULT_BAND_CPM, |b| (b[0], b[1]));
        let road = RoadSpectrum {
            right: psd.clone(),
            left: psd,
            coherence,
            band_cpm: band,
        };
        road.validate().map_err(|e| doc.lib_error(e))?;
        Ok(road)
    }
}

fn isotropic(road: &RoadFile, track_width_m: f64, w: f64) -> Coherence {
    Coherence::Isotropic {
        track_spacing_m: road.track_spacing_m.unwrap_or(track_width_m),
        waviness: road.coherence_waviness.unwrap_or(w),
    }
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

/// Parses and resolves a study document.
pub fn study_from_str(path: &Path, text: &str) -> Result<(Study, Option<ProfileInfo>), UserError> {
    let doc = Located::new(path, text);
    let file: StudyFile = parse(&doc)?;
    let vehicle = match &file.vehicle {
        Some(v) => v.resolve(&doc, "vehicle")?,
        None => FullCar::paper_ev(),
    };
    let cases = file
        .cases
        .clone()
        .unwrap_or_else(ridespec::study::paper_cases);
    let (speeds, report) = match &file.speeds {
        None => (
            (1..=46).map(f64::from).collect(),
            DEFAULT_REPORT_SPEEDS_MPS.to_vec(),
        ),
        Some(s) => {
            let list = match (&s.list_mps, s.from_mps, s.to_mps, s.step_mps) {
                (Some(l), None, None, None) => l.clone(),
                (None, Some(a), Some(b), step) => speed_range(&doc, a, b, step.unwrap_or(1.0))?,
                (None, None, None, None) => (1..=46).map(f64::from).collect(),
                _ => {
                    return Err(doc.key_error(
                        "speeds",
                        "give either `list_mps`, or `from_mps` and `to_mps` (with an optional `step_mps`)",
                    ))
                }
            };
            let report = s.report_mps.clone().unwrap_or_else(|| {
                DEFAULT_REPORT_SPEEDS_MPS
                    .iter()
                    .copied()
                    .filter(|v| list.iter().any(|s| (s - v).abs() < 1e-9))
                    .collect()
            });
            (list, report)
        }
    };
    let default_road = RoadFile::default();
    let road_file = file.road.as_ref().unwrap_or(&default_road);
    let (road, profile) = match &road_file.profile {
        Some(p) => {
            let (r, info) = road_file.resolve_profile(&doc, p, vehicle.track_width_m())?;
            (r, Some(info))
        }
        None => (road_file.resolve(&doc, vehicle.track_width_m())?, None),
    };
    let index = file.index.as_ref();
    let study = Study {
        name: file.name.clone().unwrap_or_else(|| {
            path.file_stem()
                .map_or("study".into(), |s| s.to_string_lossy().into_owned())
        }),
        vehicle,
        cases,
        speeds_mps: speeds,
        report_speeds_mps: report,
        speed_weights: index.and_then(|i| i.speed_weights.clone()),
        road,
        grid: file.grid.unwrap_or_default(),
        integration_band_hz: file
            .integration
            .as_ref()
            .and_then(|i| i.band_hz)
            .map(|b| (b[0], b[1])),
        formulation: file.formulation.unwrap_or_default(),
        aggregation: index.and_then(|i| i.aggregation).unwrap_or_default(),
        outputs: match &file.outputs {
            None => Some(Vec::new()),
            Some(list) if list.iter().any(|n| n == "all") => None,
            Some(list) => Some(list.clone()),
        },
        points: file
            .points
            .clone()
            .unwrap_or_else(|| vec![ridespec::model::full_car::outputs::default_seat()]),
        index_sets: index.and_then(|i| i.sets.clone()).unwrap_or_else(|| {
            vec![
                ridespec::study::paper_index(),
                ridespec::study::battery_comfort_index(),
            ]
        }),
    };
    study.validate().map_err(|e| doc.lib_error(e))?;
    Ok((study, profile))
}

fn speed_range(doc: &Located, from: f64, to: f64, step: f64) -> Result<Vec<f64>, UserError> {
    for (k, v) in [
        ("speeds.from_mps", from),
        ("speeds.to_mps", to),
        ("speeds.step_mps", step),
    ] {
        if !v.is_finite() || v <= 0.0 {
            return Err(doc.key_error(k, &format!("must be a finite speed above 0, got {v}")));
        }
    }
    if to < from {
        return Err(doc.key_error(
            "speeds.to_mps",
            &format!("the last speed {to} m/s is below the first {from} m/s"),
        ));
    }
    let n = ((to - from) / step + 1e-9).floor() as usize + 1;
    if n > 100_000 {
        return Err(doc.key_error(
            "speeds.step_mps",
            &format!("{n} speeds is too many; use a larger step"),
        ));
    }
    Ok((0..n).map(|i| from + i as f64 * step).collect())
}
