//! Figures of a study, drawn once per backend: SVG (for the report and for editing) and PNG.
//!
//! Every figure is a function generic over the plotters backend, so the SVG and the PNG come
//! from the same drawing code. Text is laid out and rasterised with the DejaVu Sans font the
//! crate ships (`assets/fonts/`), so the PNGs look the same on any machine; each SVG embeds a
//! subset of it (`font.rs`), and `report.html` embeds it whole.

mod bars;
mod car;
mod common;
mod decisions;
pub mod family;
mod font;
pub mod map;
pub mod road;
pub mod simulate;
mod spectra;

use crate::config::ProfileInfo;
use plotters::coord::Shift;
use plotters::prelude::*;
use rayon::prelude::*;
use ridespec::study::{Study, StudyResult};

pub use common::FONT_BYTES;
pub use font::{font_face, without_font};

/// Which files to write for each figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Formats {
    /// SVG only.
    Svg,
    /// PNG only.
    Png,
    /// SVG and PNG.
    Both,
}

/// The figures, in report order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Road,
    BatteryPositions,
    PsdSpeeds,
    PsdMap,
    Frf,
    RmsVsSpeed,
    StaticRms,
    Index,
    BatteryComfort,
    Comfort,
    RoadHolding,
    RankStability,
    ModeShapes,
    Formulations,
}

impl Kind {
    /// Every figure ridespec draws.
    pub const ALL: [Kind; 14] = [
        Kind::Road,
        Kind::BatteryPositions,
        Kind::PsdSpeeds,
        Kind::PsdMap,
        Kind::Frf,
        Kind::RmsVsSpeed,
        Kind::StaticRms,
        Kind::Index,
        Kind::BatteryComfort,
        Kind::Comfort,
        Kind::RoadHolding,
        Kind::RankStability,
        Kind::ModeShapes,
        Kind::Formulations,
    ];

    /// File stem under `figures/` and the element id in the report.
    pub fn id(self) -> &'static str {
        match self {
            Kind::Road => "road",
            Kind::BatteryPositions => "battery_positions",
            Kind::PsdSpeeds => "psd_speeds",
            Kind::PsdMap => "psd_map",
            Kind::Frf => "frf_bode",
            Kind::RmsVsSpeed => "rms_vs_speed",
            Kind::StaticRms => "static_rms",
            Kind::Index => "index_ranked",
            Kind::BatteryComfort => "battery_comfort",
            Kind::Comfort => "comfort",
            Kind::RoadHolding => "road_holding",
            Kind::RankStability => "rank_stability",
            Kind::ModeShapes => "mode_shapes",
            Kind::Formulations => "formulations",
        }
    }

    /// Pixel size of the PNG (and the SVG's view box).
    fn size(self, input: &Input) -> (u32, u32) {
        match self {
            Kind::Road if input.profile.is_some() => (1200, 1000),
            Kind::Road => (1200, 750),
            Kind::BatteryPositions => (1200, 760),
            Kind::PsdSpeeds | Kind::PsdMap | Kind::Frf | Kind::RmsVsSpeed => (1200, 1150),
            Kind::StaticRms => (1200, 800),
            Kind::Index | Kind::BatteryComfort => (1200, 720),
            Kind::Comfort | Kind::RoadHolding => (1200, 900),
            Kind::RankStability => {
                let cases: Vec<ridespec::study::Case> =
                    input.result.cases.iter().map(|c| c.case.clone()).collect();
                input.stability.map_or((1200, 500), |st| {
                    map::stability_size(&map::stability_sets(st, &cases))
                })
            }
            Kind::ModeShapes => (1100, 1450),
            Kind::Formulations => (1200, 700),
        }
    }
}

/// The speed × frequency response PSD of the first case, for the heat map.
pub struct PsdMap {
    /// Speeds, m/s.
    pub speeds_mps: Vec<f64>,
    /// Frequencies, Hz.
    pub freqs_hz: Vec<f64>,
    /// `[quantity: heave, roll, pitch][speed][freq]`, SI units²/Hz.
    pub psd: Vec<Vec<Vec<f64>>>,
}

/// What the figures are drawn from.
pub struct Input<'a> {
    pub study: &'a Study,
    pub result: &'a StudyResult,
    pub profile: Option<&'a ProfileInfo>,
    pub map: Option<PsdMap>,
    /// The same study under the other formulation, with `--compare-formulations`.
    pub compare: Option<&'a StudyResult>,
    /// The rank stability of every index set (ranking.csv).
    pub stability: Option<&'a ridespec::study::RankStability>,
}

/// One rendered figure.
pub struct Rendered {
    pub kind: Kind,
    pub svg: String,
    pub png: Option<Vec<u8>>,
}

/// Frequencies of the heat map: log-spaced over the band where the body and wheel resonances
/// and the road's speed-dependent features show. Fewer columns than the study grid keep the
/// SVG small; they are still finer than the map's pixels.
const MAP_POINTS: usize = 128;
const MAP_BAND_HZ: (f64, f64) = (0.2, 25.0);

impl<'a> Input<'a> {
    /// Gathers the inputs; computes the speed × frequency map of case 1 (a one-case study on a
    /// coarse grid, every speed kept).
    pub fn new(
        study: &'a Study,
        result: &'a StudyResult,
        profile: Option<&'a ProfileInfo>,
        compare: Option<&'a StudyResult>,
        stability: Option<&'a ridespec::study::RankStability>,
    ) -> Self {
        let map = psd_map(study, result);
        Input {
            study,
            result,
            profile,
            map,
            compare,
            stability,
        }
    }

    /// The figures this input supports.
    pub fn kinds(&self) -> Vec<Kind> {
        Kind::ALL
            .into_iter()
            .filter(|&k| match k {
                Kind::PsdMap => self.map.is_some(),
                Kind::Formulations => self.compare.is_some(),
                Kind::BatteryComfort => second_index(self.result).is_some(),
                Kind::RankStability => self.stability.is_some_and(|s| !s.sets.is_empty()),
                _ => true,
            })
            .collect()
    }
}

/// The second index set under the study's aggregation (the battery-and-comfort index of the
/// paper study), when there is one.
pub fn second_index(r: &StudyResult) -> Option<&ridespec::study::VibrationIndex> {
    let first = &r.index().set;
    r.indices
        .iter()
        .find(|i| &i.set != first && i.aggregation == r.aggregation)
}

fn psd_map(study: &Study, result: &StudyResult) -> Option<PsdMap> {
    // A map over one speed says nothing a PSD plot does not.
    if study.speeds_mps.len() < 2 {
        return None;
    }
    let case = &result.cases.first()?.case;
    let model = study
        .vehicle
        .with_battery_at(case.e_m, case.f_m)
        .linear_model(study.formulation)
        .ok()?;
    let grid = ridespec::frf::GridSpec {
        f_min_hz: MAP_BAND_HZ.0,
        f_max_hz: MAP_BAND_HZ.1,
        points: MAP_POINTS,
        spacing: ridespec::frf::Spacing::Log,
    }
    .build()
    .ok()?;
    // Heave, roll and pitch.
    let quantities: Vec<_> = ridespec::model::full_car::outputs::body_displacements()
        .into_iter()
        .map(|r| r.padded(model.n_dofs()))
        .collect();
    let sweep = ridespec::spectral::ResponseSweep::new(
        &model,
        study.formulation,
        &study.road,
        &grid,
        &study.speeds_mps,
        &quantities,
        None,
    )
    .ok()?;
    let psds = (0..study.speeds_mps.len())
        .map(|s| sweep.psds(s))
        .collect::<Result<Vec<_>, _>>()
        .ok()?;
    let psd = (0..quantities.len())
        .map(|q| psds.iter().map(|p| p.row(q)).collect())
        .collect();
    Some(PsdMap {
        speeds_mps: study.speeds_mps.clone(),
        freqs_hz: grid.freqs_hz().to_vec(),
        psd,
    })
}

type DrawResult = Result<(), Box<dyn std::error::Error>>;

fn draw<DB: DrawingBackend>(kind: Kind, input: &Input, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    match kind {
        Kind::Road => road::road(input, root),
        Kind::BatteryPositions => car::battery_positions(input, root),
        Kind::PsdSpeeds => spectra::psd_speeds(input, root),
        Kind::PsdMap => spectra::psd_map(input, root),
        Kind::Frf => spectra::frf(input, root),
        Kind::RmsVsSpeed => bars::rms_vs_speed(input, root),
        Kind::StaticRms => bars::static_rms(input, root),
        Kind::Index => bars::index(input, root),
        Kind::BatteryComfort => bars::battery_comfort(input, root),
        Kind::Comfort => decisions::comfort(input, root),
        Kind::RoadHolding => decisions::road_holding(input, root),
        Kind::RankStability => decisions::rank_stability(input, root),
        Kind::ModeShapes => car::mode_shapes(input, root),
        Kind::Formulations => bars::formulations(input, root),
    }
}

/// What every figure SVG gets after plotters has drawn it: the embedded font subset, so text
/// renders in the font the crate ships wherever the file is opened, and crisp rectangles
/// (adjacent cells of the map and the mode shapes would otherwise show hairline seams where a
/// viewer anti-aliases each axis-aligned rectangle's edges).
///
/// Any control character left in the text (user strings reach the figures escaped already,
/// see `config::load_study`) is written as a visible `\u{..}` escape: XML 1.0 allows none but
/// tab and the line breaks, even as a character reference.
pub(crate) fn finish_svg(svg: &mut String) {
    if svg
        .chars()
        .any(|c| c.is_control() && !matches!(c, '\n' | '\t' | '\r'))
    {
        let mut out = String::with_capacity(svg.len() + 16);
        for c in svg.chars() {
            if c.is_control() && !matches!(c, '\n' | '\t' | '\r') {
                out.push_str(&format!("\\u{{{:x}}}", c as u32));
            } else {
                out.push(c);
            }
        }
        *svg = out;
    }
    if let Some(end) = svg.find('>') {
        svg.insert_str(end + 1, "\n<style>rect{shape-rendering:crispEdges}</style>");
        svg.insert_str(end + 1, font::svg_defs());
    }
}

fn render(kind: Kind, input: &Input, png: bool) -> Result<Rendered, String> {
    let size = kind.size(input);
    let fail = |e: Box<dyn std::error::Error>| format!("figure {}: {e}", kind.id());
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw(kind, input, &root).map_err(fail)?;
        root.present().map_err(|e| fail(e.into()))?;
    }
    finish_svg(&mut svg);
    let png = if png {
        let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
            draw(kind, input, &root).map_err(fail)?;
            root.present().map_err(|e| fail(e.into()))?;
        }
        Some(common::encode_png(&rgb, size).map_err(|e| fail(e.into()))?)
    } else {
        None
    };
    Ok(Rendered { kind, svg, png })
}

/// Renders every figure, in parallel. The SVG is always drawn (the report inlines it, whatever
/// `formats` says about the files); the PNG only when `formats` asks for it.
pub fn render_all(input: &Input, formats: Formats) -> Result<Vec<Rendered>, String> {
    common::register_font();
    let png = formats != Formats::Svg;
    input
        .kinds()
        .par_iter()
        .map(|&k| render(k, input, png))
        .collect()
}
