//! Roads: `Road` (spectra), `Profile`, `read_profile`, `welch`, `iso8608_fit`, `iri`,
//! `synthesize`, and the response spectra `response_psd` and `response_rms`.

use crate::arrays::{mat, vec1, F64Arg};
use crate::car::{self, rekey, to_json};
use crate::family::Vehicle;
use crate::{err, lib_err, user_err};
use numpy::{Complex64, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use ridespec::description::{CoherenceDescription, MeasuredProfile, RoadDescription};
use ridespec::frf::GridSpec;
use ridespec::road::iso8608::{IsoFit, IsoFitOptions};
use ridespec::road::synth::{Realisation, SynthesisMethod, SynthesisOptions};
use ridespec::road::welch::{Detrend, RoadPsd, WelchOptions};
use ridespec::road::{ClassBound, Profile, RoadSpectrum};
use ridespec::spectral::ResponseSweep;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRoad>()?;
    m.add_class::<PyProfile>()?;
    m.add_class::<PyWelch>()?;
    m.add_class::<PyIsoFit>()?;
    m.add_class::<PyIri>()?;
    m.add_function(wrap_pyfunction!(read_profile, m)?)?;
    m.add_function(wrap_pyfunction!(welch, m)?)?;
    m.add_function(wrap_pyfunction!(iso8608_fit, m)?)?;
    m.add_function(wrap_pyfunction!(iri, m)?)?;
    m.add_function(wrap_pyfunction!(synthesize, m)?)?;
    m.add_function(wrap_pyfunction!(response_psd, m)?)?;
    m.add_function(wrap_pyfunction!(response_rms, m)?)?;
    Ok(())
}

/// The paper car's track width, the default track spacing of an isotropic coherence, m.
fn default_track_m() -> f64 {
    ridespec::model::FullCar::paper_ev().track_width_m()
}

/// A `coherence=` argument: a model's name or a constant ρ.
fn coherence_arg(c: &Bound<'_, PyAny>) -> PyResult<CoherenceDescription> {
    if let Ok(s) = c.extract::<String>() {
        Ok(CoherenceDescription::Named(s))
    } else if let Ok(x) = c.extract::<f64>() {
        Ok(CoherenceDescription::Constant(x))
    } else {
        Err(err(
            "`coherence`: give `independent`, `identical`, `isotropic` or a number in [-1, 1]",
        ))
    }
}

/// A road description's error with its `road.` keys as the Python arguments.
fn road_arg_err(e: ridespec::Error) -> PyErr {
    let e = rekey(e, "road.iso8608_class", "road_class");
    lib_err(rekey(e, "road.", ""))
}

/// `(G_RR, G_LL, G_LR)` as arrays.
type Spectra<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<Complex64>>,
);

/// A two-track road described by spectra (docs/conventions.md#road): each track's spatial PSD
/// (m³ against cycles/m), the spatial band and the left/right coherence.
#[pyclass(module = "ridespec", name = "Road", frozen)]
#[derive(Clone)]
pub struct PyRoad {
    pub road: RoadSpectrum,
    label: String,
}

impl PyRoad {
    fn from_description(d: &RoadDescription, track_m: f64, label: String) -> PyResult<Self> {
        let road = d.resolve(track_m).map_err(road_arg_err)?;
        Ok(PyRoad { road, label })
    }
}

#[pymethods]
impl PyRoad {
    /// An ISO 8608 class `A` … `H` (`bound`: `mean`, `lower` or `upper` of the class), on the
    /// band `band_cpm` (default 0.011–2.83 cycles/m), with left/right `coherence`
    /// `isotropic` (default), `independent`, `identical` or a constant ρ; the isotropic model's
    /// track spacing is `track_spacing_m` (default the paper car's 1.6 m).
    #[staticmethod]
    #[pyo3(signature = (road_class="A", coherence=None, bound="mean", band_cpm=None, track_spacing_m=None))]
    fn iso8608(
        road_class: &str,
        coherence: Option<&Bound<'_, PyAny>>,
        bound: &str,
        band_cpm: Option<(f64, f64)>,
        track_spacing_m: Option<f64>,
    ) -> PyResult<Self> {
        let bound: ClassBound = serde_json::from_value(serde_json::Value::from(bound))
            .map_err(|e| err(format!("`bound`: {e}")))?;
        let coherence = coherence.map(coherence_arg).transpose()?;
        let label = format!(
            "ISO 8608 class {road_class} ({}), {} coherence",
            bound.name(),
            coherence_label(&coherence)
        );
        let d = RoadDescription {
            iso8608_class: Some(road_class.to_string()),
            bound: Some(bound),
            band_cpm: band_cpm.map(|(a, b)| [a, b]),
            coherence,
            track_spacing_m,
            ..Default::default()
        };
        PyRoad::from_description(&d, default_track_m(), label)
    }

    /// A power law Gd(n) = gd_n0_m3·(n/n0_cpm)^−waviness on both tracks (cycles/m form), with
    /// the band and coherence as in `Road.iso8608`.
    #[staticmethod]
    #[pyo3(signature = (gd_n0_m3, waviness=2.0, n0_cpm=0.1, coherence=None, band_cpm=None, track_spacing_m=None))]
    fn power_law(
        gd_n0_m3: f64,
        waviness: f64,
        n0_cpm: f64,
        coherence: Option<&Bound<'_, PyAny>>,
        band_cpm: Option<(f64, f64)>,
        track_spacing_m: Option<f64>,
    ) -> PyResult<Self> {
        let coherence = coherence.map(coherence_arg).transpose()?;
        let label = format!(
            "power law Gd({n0_cpm}) = {gd_n0_m3:e} m³, w = {waviness}, {} coherence",
            coherence_label(&coherence)
        );
        let d = RoadDescription {
            gd_n0_m3: Some(gd_n0_m3),
            n0_cpm: Some(n0_cpm),
            waviness: Some(waviness),
            band_cpm: band_cpm.map(|(a, b)| [a, b]),
            coherence,
            track_spacing_m,
            ..Default::default()
        };
        PyRoad::from_description(&d, default_track_m(), label)
    }

    /// A road of a dict with the keys of a study file's `[road]` table
    /// (`{"iso8608_class": "B", "coherence": "independent"}`); errors name `road.<key>`.
    /// A `profile` key is refused: use `Road.from_profile`.
    #[staticmethod]
    #[pyo3(signature = (description, track_width_m=None))]
    fn from_dict(description: &Bound<'_, PyAny>, track_width_m: Option<f64>) -> PyResult<Self> {
        let text = to_json(description)?;
        let d: RoadDescription = car::from_description(&text, "road", Some("road"))?;
        if d.profile.is_some() {
            return Err(err(
                "`road.profile`: read the profile with `read_profile` and use `Road.from_profile`",
            ));
        }
        let road = d
            .resolve(track_width_m.unwrap_or_else(default_track_m))
            .map_err(lib_err)?;
        Ok(PyRoad {
            road,
            label: format!("road {text}"),
        })
    }

    /// The road estimated from `profile` on the band `band_cpm`, as a study's
    /// `[road] profile = ...` uses it: by default (`estimator="periodogram"`) the end-matched
    /// whole-profile periodogram smoothed over 1/12-octave bands (docs/conventions.md#estimator);
    /// with `estimator="welch"` Welch's auto- and cross-spectra (segment `segment_m`, overlap
    /// `overlap`). A single-track profile needs a stated `coherence`.
    #[staticmethod]
    #[pyo3(signature = (profile, segment_m=None, overlap=None, band_cpm=None, coherence=None, estimator=None))]
    fn from_profile(
        py: Python<'_>,
        profile: &Bound<'_, PyProfile>,
        segment_m: Option<f64>,
        overlap: Option<f64>,
        band_cpm: Option<(f64, f64)>,
        coherence: Option<&Bound<'_, PyAny>>,
        estimator: Option<String>,
    ) -> PyResult<Self> {
        let d = RoadDescription {
            profile: Some("profile".into()),
            estimator,
            segment_m,
            overlap,
            band_cpm: band_cpm.map(|(a, b)| [a, b]),
            coherence: coherence.map(coherence_arg).transpose()?,
            ..Default::default()
        };
        let p = &profile.get().profile;
        let (road, _) = py
            .detach(|| {
                let measured = MeasuredProfile {
                    profile: p,
                    name: "profile",
                };
                d.resolve_measured(&measured, default_track_m())
            })
            .map_err(road_arg_err)?;
        Ok(PyRoad {
            road,
            label: format!("estimated from a profile of {:.1} m", p.length_m()),
        })
    }

    /// The spatial band [n_min, n_max], cycles/m.
    #[getter]
    fn band_cpm(&self) -> (f64, f64) {
        self.road.band_cpm
    }

    /// `(G_RR, G_LL, G_LR)` at the spatial frequencies `n_cpm` (cycles/m): the right and left
    /// auto-PSDs (m³, real) and the complex cross-PSD G_LR ∝ E[L·R*], zero outside the band.
    fn spatial<'py>(&self, py: Python<'py>, n_cpm: &Bound<'py, PyAny>) -> PyResult<Spectra<'py>> {
        let n = F64Arg::new(n_cpm, "n_cpm")?;
        let s: Vec<_> = n.vector()?.iter().map(|&n| self.road.spatial(n)).collect();
        Ok((
            vec1(py, s.iter().map(|x| x.rr).collect()),
            vec1(py, s.iter().map(|x| x.ll).collect()),
            vec1(py, s.iter().map(|x| x.lr).collect()),
        ))
    }

    fn __repr__(&self) -> String {
        format!("Road({})", self.label)
    }
}

fn coherence_label(c: &Option<CoherenceDescription>) -> String {
    match c {
        None => "isotropic".into(),
        Some(CoherenceDescription::Named(s)) => s.clone(),
        Some(CoherenceDescription::Constant(x)) => format!("constant {x}"),
    }
}

/// A two-track road profile: right and left elevations (m) at the spacing `dx_m`
/// (docs/conventions.md#profiles). `Profile(left_m, right_m, dx_m)`, or
/// `Profile(elevation_m, None, dx_m)` for a single track used for both sides.
#[pyclass(module = "ridespec", name = "Profile", frozen)]
pub struct PyProfile {
    pub profile: Profile,
    left: Py<PyArray1<f64>>,
    right: Py<PyArray1<f64>>,
    /// SHA-256 of the file it was read from, hex (None when it was not read from a file).
    #[pyo3(get)]
    sha256: Option<String>,
}

impl PyProfile {
    pub fn wrap(py: Python<'_>, profile: Profile, sha256: Option<String>) -> Self {
        let left = PyArray1::from_slice(py, &profile.left_m).unbind();
        let right = PyArray1::from_slice(py, &profile.right_m).unbind();
        PyProfile {
            profile,
            left,
            right,
            sha256,
        }
    }
}

#[pymethods]
impl PyProfile {
    #[new]
    #[pyo3(signature = (left_m, right_m, dx_m))]
    fn new(
        py: Python<'_>,
        left_m: &Bound<'_, PyAny>,
        right_m: Option<&Bound<'_, PyAny>>,
        dx_m: f64,
    ) -> PyResult<Self> {
        let left = F64Arg::new(left_m, "left_m")?.vector()?.to_vec();
        let profile = match right_m {
            Some(r) => {
                let right = F64Arg::new(r, "right_m")?.vector()?.to_vec();
                Profile::two_track(dx_m, right, left)
            }
            None => Profile::single_track(dx_m, left),
        }
        .map_err(|e| lib_err(rekey(e, "profile.", "")))?;
        Ok(PyProfile::wrap(py, profile, None))
    }

    /// Left track elevations, m.
    #[getter]
    fn left_m(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.left.clone_ref(py)
    }

    /// Right track elevations, m.
    #[getter]
    fn right_m(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.right.clone_ref(py)
    }

    /// Sample spacing, m.
    #[getter]
    fn dx_m(&self) -> f64 {
        self.profile.dx_m
    }

    /// Distance of the first sample, m.
    #[getter]
    fn start_m(&self) -> f64 {
        self.profile.start_m
    }

    /// Length (samples − 1)·dx, m.
    #[getter]
    fn length_m(&self) -> f64 {
        self.profile.length_m()
    }

    /// Whether only one track was measured (then left_m and right_m are the same values).
    #[getter]
    fn single_track(&self) -> bool {
        self.profile.single_track
    }

    /// The distance of every sample, m.
    #[getter]
    fn distance_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let p = &self.profile;
        vec1(py, (0..p.len()).map(|i| p.distance_m(i)).collect())
    }

    /// Header keywords of the source file (ERD `KEYWORD value` lines), in order.
    #[getter]
    fn keywords(&self) -> Vec<(String, String)> {
        self.profile.keywords.clone()
    }

    fn __len__(&self) -> usize {
        self.profile.len()
    }

    fn __repr__(&self) -> String {
        let p = &self.profile;
        format!(
            "Profile({} samples, dx_m={}, length_m={:.3}{})",
            p.len(),
            p.dx_m,
            p.length_m(),
            if p.single_track { ", single track" } else { "" }
        )
    }
}

/// Reads an ERD or CSV road profile (docs/conventions.md#erd, #csv), by its extension or its
/// content; `channels` says which ERD channel is which side when the file's labels do not
/// (`left-right`, the default, or `right-left`). Errors name the file and line, as the
/// command line's do.
#[pyfunction]
#[pyo3(signature = (path, channels="left-right"))]
fn read_profile(py: Python<'_>, path: std::path::PathBuf, channels: &str) -> PyResult<PyProfile> {
    use crate::road_file::Channels;
    let channels = match channels {
        "left-right" => Channels::LeftRight,
        "right-left" => Channels::RightLeft,
        other => {
            return Err(err(format!(
                "`channels`: unknown channel order `{other}`; use `left-right` or `right-left`"
            )))
        }
    };
    let loaded = py
        .detach(|| crate::road_file::load_profile(&path, channels))
        .map_err(user_err)?;
    Ok(PyProfile::wrap(py, loaded.profile, Some(loaded.sha256)))
}

/// A Welch estimate of a profile's spatial spectra (one-sided, m³ against cycles/m).
#[pyclass(module = "ridespec", name = "Welch", frozen)]
pub struct PyWelch {
    psd: RoadPsd,
    /// Spatial frequencies n_k = k·Δn, cycles/m.
    #[pyo3(get)]
    n_cpm: Py<PyArray1<f64>>,
    /// Left track auto-PSD, m³.
    #[pyo3(get)]
    gll_m3: Py<PyArray1<f64>>,
    /// Right track auto-PSD, m³.
    #[pyo3(get)]
    grr_m3: Py<PyArray1<f64>>,
    /// Cross-PSD G_LR ∝ E[L·R*], complex, m³ (`scipy.signal.csd(left, right)` is its conjugate).
    #[pyo3(get)]
    glr_m3: Py<PyArray1<Complex64>>,
    /// Complex coherence ρ = G_LR/√(G_LL·G_RR).
    #[pyo3(get)]
    coherence: Py<PyArray1<Complex64>>,
    /// Magnitude-squared coherence |G_LR|²/(G_LL·G_RR), 0…1.
    #[pyo3(get)]
    msc: Py<PyArray1<f64>>,
}

#[pymethods]
impl PyWelch {
    /// Bin spacing Δn, cycles/m.
    #[getter]
    fn dn_cpm(&self) -> f64 {
        self.psd.dn_cpm
    }
    /// Segment length, m.
    #[getter]
    fn segment_m(&self) -> f64 {
        self.psd.segment_m()
    }
    /// Segment length, samples.
    #[getter]
    fn segment_samples(&self) -> usize {
        self.psd.segment_samples
    }
    /// Step between segment starts, samples.
    #[getter]
    fn step_samples(&self) -> usize {
        self.psd.step_samples
    }
    /// Number of segments averaged.
    #[getter]
    fn segments(&self) -> usize {
        self.psd.segments
    }
    /// Degrees of freedom of each auto-spectrum estimate at interior bins.
    #[getter]
    fn dof(&self) -> f64 {
        self.psd.dof
    }
    fn __repr__(&self) -> String {
        format!(
            "Welch({} bins, dn_cpm={:.5}, segment_m={}, {} segments)",
            self.psd.n_cpm.len(),
            self.psd.dn_cpm,
            self.psd.segment_m(),
            self.psd.segments
        )
    }
}

/// Welch estimate of a profile's spatial auto- and cross-spectra and coherence
/// (docs/conventions.md#welch): Hann-windowed segments of `segment_m` m (a whole number of
/// samples), `overlap` (fraction, default 0.5), `detrend` each segment (`linear`, `mean` or
/// `none`), one-sided, m³ against cycles/m.
#[pyfunction]
#[pyo3(signature = (profile, segment_m=102.4, overlap=0.5, detrend="linear"))]
fn welch(
    py: Python<'_>,
    profile: &Bound<'_, PyProfile>,
    segment_m: f64,
    overlap: f64,
    detrend: &str,
) -> PyResult<PyWelch> {
    let detrend = match detrend {
        "linear" => Detrend::Linear,
        "mean" => Detrend::Mean,
        "none" => Detrend::None,
        other => {
            return Err(err(format!(
                "`detrend`: unknown detrending `{other}`; use `linear`, `mean` or `none`"
            )))
        }
    };
    let opts = WelchOptions {
        segment_m,
        overlap,
        detrend,
    };
    let p = &profile.get().profile;
    let psd = py
        .detach(|| ridespec::road::welch::welch(p, &opts))
        .map_err(lib_err)?;
    Ok(PyWelch {
        n_cpm: PyArray1::from_slice(py, &psd.n_cpm).unbind(),
        gll_m3: PyArray1::from_slice(py, &psd.gll_m3).unbind(),
        grr_m3: PyArray1::from_slice(py, &psd.grr_m3).unbind(),
        glr_m3: PyArray1::from_slice(py, &psd.glr_m3).unbind(),
        coherence: PyArray1::from_slice(py, &psd.coherence).unbind(),
        msc: PyArray1::from_slice(py, &psd.msc).unbind(),
        psd,
    })
}

/// An ISO 8608 fit of one track: log Gd(n) = log Gd(n0) − w·log(n/n0), n0 = 0.1 cycles/m.
#[pyclass(module = "ridespec", name = "IsoFit", frozen)]
pub struct PyIsoFit {
    /// Fitted Gd(n0), m³.
    #[pyo3(get)]
    gd_n0_m3: f64,
    /// Fitted waviness w.
    #[pyo3(get)]
    waviness: f64,
    /// Coefficient of determination of the free fit.
    #[pyo3(get)]
    r_squared: f64,
    /// ISO 8608 class of gd_n0_m3 (`A` … `H`).
    #[pyo3(get, name = "iso_class")]
    class: String,
    /// Gd(n0) of the fit with w fixed at 2, m³: what ISO 8608 classifies.
    #[pyo3(get)]
    gd_n0_w2_m3: f64,
    /// ISO 8608 class of gd_n0_w2_m3.
    #[pyo3(get)]
    iso_class_w2: String,
    /// Number of points (bands or bins) fitted.
    #[pyo3(get)]
    points: usize,
}

impl From<IsoFit> for PyIsoFit {
    fn from(f: IsoFit) -> Self {
        PyIsoFit {
            gd_n0_m3: f.gd_n0_m3,
            waviness: f.waviness,
            r_squared: f.r_squared,
            class: f.class.letter().to_string(),
            gd_n0_w2_m3: f.gd_n0_w2_m3,
            iso_class_w2: f.class_w2.letter().to_string(),
            points: f.points,
        }
    }
}

#[pymethods]
impl PyIsoFit {
    fn __repr__(&self) -> String {
        format!(
            "IsoFit(iso_class='{}', gd_n0_m3={:.4e}, waviness={:.3}, r_squared={:.3}, iso_class_w2='{}', gd_n0_w2_m3={:.4e})",
            self.class, self.gd_n0_m3, self.waviness, self.r_squared, self.iso_class_w2, self.gd_n0_w2_m3
        )
    }
}

/// ISO 8608 fits of both tracks of a Welch estimate over `band_cpm` (default 0.011–2.83
/// cycles/m), averaged first in `1/bands_per_octave`-octave bands (default 3; 0 fits the raw
/// bins). Returns `{"left": IsoFit, "right": IsoFit}`.
#[pyfunction]
#[pyo3(signature = (welch, band_cpm=None, bands_per_octave=3))]
fn iso8608_fit<'py>(
    py: Python<'py>,
    welch: &Bound<'py, PyWelch>,
    band_cpm: Option<(f64, f64)>,
    bands_per_octave: u32,
) -> PyResult<Bound<'py, PyDict>> {
    let mut opts = IsoFitOptions {
        bands_per_octave,
        ..Default::default()
    };
    if let Some(b) = band_cpm {
        opts.band_cpm = b;
    }
    let fits = welch
        .get()
        .psd
        .fit_iso8608(&opts)
        .map_err(|e| lib_err(rekey(e, "iso_fit.", "")))?;
    let d = PyDict::new(py);
    d.set_item("left", PyIsoFit::from(fits.left))?;
    d.set_item("right", PyIsoFit::from(fits.right))?;
    Ok(d)
}

/// The IRI of a profile (ASTM E1926).
#[pyclass(module = "ridespec", name = "Iri", frozen)]
pub struct PyIri {
    /// IRI of the right track over the whole profile, m/km.
    #[pyo3(get)]
    right_m_per_km: f64,
    /// IRI of the left track, m/km (None for a single-track profile).
    #[pyo3(get)]
    left_m_per_km: Option<f64>,
    /// Mean Roughness Index, the mean of both tracks' IRI, m/km.
    #[pyo3(get)]
    mri_m_per_km: f64,
    /// Reporting segment length, m.
    #[pyo3(get)]
    segment_m: f64,
    /// Segment starts, m.
    #[pyo3(get)]
    start_m: Py<PyArray1<f64>>,
    /// Segment ends, m.
    #[pyo3(get)]
    end_m: Py<PyArray1<f64>>,
    /// Right track IRI per segment, m/km.
    #[pyo3(get)]
    right_segments_m_per_km: Py<PyArray1<f64>>,
    /// Left track IRI per segment, m/km (None for a single track).
    #[pyo3(get)]
    left_segments_m_per_km: Option<Py<PyArray1<f64>>>,
}

#[pymethods]
impl PyIri {
    fn __repr__(&self) -> String {
        format!(
            "Iri(right_m_per_km={:.4}, left_m_per_km={}, mri_m_per_km={:.4}, segment_m={})",
            self.right_m_per_km,
            self.left_m_per_km
                .map_or("None".into(), |v| format!("{v:.4}")),
            self.mri_m_per_km,
            self.segment_m
        )
    }
}

/// The International Roughness Index of each track (ASTM E1926, the Golden Car at 80 km/h),
/// over the whole profile and per `segment_m` m, m/km.
#[pyfunction]
#[pyo3(signature = (profile, segment_m=100.0))]
fn iri(py: Python<'_>, profile: &Bound<'_, PyProfile>, segment_m: f64) -> PyResult<PyIri> {
    let p = &profile.get().profile;
    let r = py
        .detach(|| ridespec::road::iri::profile_iri(p, segment_m))
        .map_err(lib_err)?;
    let seg = |t: &ridespec::road::iri::TrackIri| {
        vec1(py, t.segments.iter().map(|s| s.iri_m_per_km).collect()).unbind()
    };
    Ok(PyIri {
        right_m_per_km: r.right.iri_m_per_km,
        left_m_per_km: r.left.as_ref().map(|t| t.iri_m_per_km),
        mri_m_per_km: r.mri_m_per_km(),
        segment_m: r.segment_m,
        start_m: vec1(py, r.right.segments.iter().map(|s| s.start_m).collect()).unbind(),
        end_m: vec1(py, r.right.segments.iter().map(|s| s.end_m).collect()).unbind(),
        right_segments_m_per_km: seg(&r.right),
        left_segments_m_per_km: r.left.as_ref().map(seg),
    })
}

/// A seeded two-track profile of `length_m` m at spacing `dx_m` m realising `road`'s spectra
/// and coherence (docs/conventions.md#synthesis): random phases (`exact_coherence=True`: the
/// coherence realised exactly per realisation), by inverse FFT (`method="ifft"`) or the direct
/// sinusoid sum (`"sinusoid"`). The same seed gives the same profile.
#[pyfunction]
#[pyo3(signature = (road, length_m, dx_m, seed=0, method="ifft", exact_coherence=false))]
fn synthesize(
    py: Python<'_>,
    road: &Bound<'_, PyRoad>,
    length_m: f64,
    dx_m: f64,
    seed: u64,
    method: &str,
    exact_coherence: bool,
) -> PyResult<PyProfile> {
    let method: SynthesisMethod = method.parse().map_err(lib_err)?;
    let opts = SynthesisOptions {
        method,
        realisation: if exact_coherence {
            Realisation::Exact
        } else {
            Realisation::RandomPhase
        },
        ..SynthesisOptions::new(length_m, dx_m, seed)
    };
    let r = &road.get().road;
    let p = py
        .detach(|| ridespec::road::synth::synthesize(r, &opts))
        .map_err(|e| lib_err(rekey(e, "synthesis.", "")))?;
    Ok(PyProfile::wrap(py, p, None))
}

/// Grid of a `freq_hz=` argument, or the default grid (2048 log-spaced points 0.01–200 Hz).
fn grid_arg(freq_hz: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Vec<f64>>> {
    freq_hz
        .map(|f| Ok(F64Arg::new(f, "freq_hz")?.vector()?.to_vec()))
        .transpose()
}

fn build_grid(f: Option<Vec<f64>>) -> ridespec::Result<ridespec::frf::FrequencyGrid> {
    match f {
        Some(f) => car::grid(&f),
        None => GridSpec::default().build(),
    }
}

/// One-sided response PSDs of `outputs` of `car` (a `FullCar`, `QuarterCar`, `HalfCar` or
/// `GeneralModel`; default outputs as `frf`'s) on `road` at `speed_mps` m/s
/// (docs/conventions.md#rms): G_y(f) = h G_uu hᴴ with the input spectral matrix of the wheels,
/// each input delayed by its distance behind the front one over v. Returns an array of shape
/// (len(freq_hz), len(outputs)), unit²/Hz; `freq_hz` defaults to 2048 log-spaced points
/// 0.01–200 Hz.
#[pyfunction]
#[pyo3(signature = (car, road, speed_mps, freq_hz=None, outputs=None, formulation="consistent"))]
fn response_psd<'py>(
    py: Python<'py>,
    car: &Bound<'py, PyAny>,
    road: &Bound<'py, PyRoad>,
    speed_mps: f64,
    freq_hz: Option<&Bound<'py, PyAny>>,
    outputs: Option<Vec<String>>,
    formulation: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let form = car::formulation(formulation)?;
    let f = grid_arg(freq_hz)?;
    let (c, r) = (Vehicle::extract(car)?, &road.get().road);
    let (v, nf, no) = py
        .detach(|| -> ridespec::Result<_> {
            let (model, rows) = c.model_and_rows(form, outputs.as_deref())?;
            let grid = build_grid(f)?;
            let sweep = ResponseSweep::new(&model, form, r, &grid, &[speed_mps], &rows, None)
                .map_err(|e| rekey(rekey(e, "speeds[0]", "speed_mps"), "speeds", "speed_mps"))?;
            let (nf, no) = (grid.len(), rows.len());
            let mut out = vec![0.0; nf * no];
            for o in 0..no {
                for (k, g) in sweep.psd(o, 0)?.into_iter().enumerate() {
                    out[k * no + o] = g;
                }
            }
            Ok((out, nf, no))
        })
        .map_err(lib_err)?;
    mat(py, v, nf, no)
}

/// RMS of `outputs` (default as `frf`'s) of `car` (any vehicle) on `road` at every speed
/// of `speeds_mps`, from their PSDs on `freq_hz` integrated over `band_hz` (default the whole
/// grid) by the trapezoidal rule: an array of shape (len(speeds_mps), len(outputs)), about
/// static equilibrium, SI units.
#[pyfunction]
#[pyo3(signature = (car, road, speeds_mps, freq_hz=None, outputs=None, band_hz=None, formulation="consistent"))]
#[allow(clippy::too_many_arguments)]
fn response_rms<'py>(
    py: Python<'py>,
    car: &Bound<'py, PyAny>,
    road: &Bound<'py, PyRoad>,
    speeds_mps: &Bound<'py, PyAny>,
    freq_hz: Option<&Bound<'py, PyAny>>,
    outputs: Option<Vec<String>>,
    band_hz: Option<(f64, f64)>,
    formulation: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let form = car::formulation(formulation)?;
    let f = grid_arg(freq_hz)?;
    let speeds = F64Arg::new(speeds_mps, "speeds_mps")?;
    let speeds = speeds.vector()?;
    let (c, r) = (Vehicle::extract(car)?, &road.get().road);
    let (rms, no) = py
        .detach(|| -> ridespec::Result<_> {
            let (model, rows) = c.model_and_rows(form, outputs.as_deref())?;
            let grid = build_grid(f)?;
            let rms =
                ridespec::spectral::response_rms(&model, form, r, &grid, speeds, &rows, band_hz)
                    .map_err(|e| {
                        rekey(
                            rekey(e, "speeds", "speeds_mps"),
                            "integration.band_hz",
                            "band_hz",
                        )
                    })?;
            Ok((rms.concat(), rows.len()))
        })
        .map_err(lib_err)?;
    mat(py, rms, speeds.len(), no)
}
