//! The road: both tracks' profile (when the study used one) and the spatial PSDs over the
//! ISO 8608 class bands (paper Fig. 2).

use super::common::*;
use super::{DrawResult, Input};
use plotters::coord::Shift;
use plotters::prelude::*;
use ridespec::road::iso8608::{IsoClass, ISO_N0_CPM};

/// Spatial frequencies drawn, cycles/m: the default study band and a little more.
const N_RANGE: (f64, f64) = (0.01, 4.0);

/// Min/max envelope of a long track, at most `buckets` pairs of points, so the drawn line
/// keeps every excursion.
fn envelope(x0: f64, dx: f64, y: &[f64], buckets: usize) -> Vec<(f64, f64)> {
    if y.len() <= 2 * buckets {
        return y
            .iter()
            .enumerate()
            .map(|(i, &v)| (x0 + dx * i as f64, 1e3 * v))
            .collect();
    }
    let per = y.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets);
    for (b, chunk) in y.chunks(per).enumerate() {
        let (imin, imax) = chunk.iter().enumerate().fold((0, 0), |(a, b), (i, &v)| {
            (
                if v < chunk[a] { i } else { a },
                if v > chunk[b] { i } else { b },
            )
        });
        let base = b * per;
        let (i1, i2) = if imin < imax {
            (imin, imax)
        } else {
            (imax, imin)
        };
        out.push((x0 + dx * (base + i1) as f64, 1e3 * chunk[i1]));
        out.push((x0 + dx * (base + i2) as f64, 1e3 * chunk[i2]));
    }
    out
}

pub fn road<DB: DrawingBackend>(input: &Input, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let road = &input.study.road;
    let title = match input.profile {
        Some(p) => format!(
            "Road: profile {} and its estimated spectra",
            p.path
                .file_name()
                .map_or(String::new(), |n| n.to_string_lossy().into_owned())
        ),
        None => "Road: track spatial PSD over the ISO 8608 classes".to_string(),
    };
    let root = root.titled(&title, title_font())?;
    let psd_area = if let Some(p) = input.profile {
        let (top, bottom) = root.split_vertically(root.dim_in_pixel().1 as i32 * 9 / 20);
        let pr = &p.profile;
        let tracks = [
            ("(a) right track", &pr.right_m),
            ("(b) left track", &pr.left_m),
        ];
        for ((cap, y), area) in tracks.iter().zip(&top.split_evenly((2, 1))) {
            let pts = envelope(pr.start_m, pr.dx_m, y, 1500);
            let yr = lin_range(pts.iter().map(|p| p.1), false);
            let x1 = pr.start_m + pr.dx_m * (y.len().max(2) - 1) as f64;
            let mut chart = ChartBuilder::on(area)
                .margin(6)
                .margin_right(24)
                .caption(*cap, label_font())
                .x_label_area_size(48)
                .y_label_area_size(100)
                .build_cartesian_2d(pr.start_m..x1, yr.0..yr.1)?;
            chart
                .configure_mesh()
                .x_desc("Distance (m)")
                .x_label_formatter(&|v| fmt_tick(*v))
                .y_desc("Elevation (mm)")
                .label_style(tick_font())
                .axis_desc_style(label_font())
                .y_label_formatter(&|v| fmt_tick(*v))
                .light_line_style(RGBColor(235, 235, 235))
                .draw()?;
            chart.draw_series(LineSeries::new(pts, RGBColor(31, 119, 180).stroke_width(1)))?;
        }
        bottom
    } else {
        root
    };

    // The study's spectra, within their band.
    let ns: Vec<f64> = (0..400)
        .map(|i| N_RANGE.0 * (N_RANGE.1 / N_RANGE.0).powf(i as f64 / 399.0))
        .collect();
    let in_band: Vec<f64> = ns
        .iter()
        .copied()
        .filter(|&n| n >= road.band_cpm.0 && n <= road.band_cpm.1)
        .collect();
    // An estimate's table starts at its lowest resolved frequency: where it gives nothing there is no line.
    let track = |p: &ridespec::road::TrackPsd| -> Vec<(f64, f64)> {
        in_band
            .iter()
            .map(|&n| (n, p.gd(n)))
            .filter(|&(_, g)| g > 0.0)
            .collect()
    };
    let (right, left) = (track(&road.right), track(&road.left));
    let y = log_range(right.iter().chain(&left).map(|p| p.1), 8.0);
    let y = (y.0 / 10.0, y.1 * 10.0);
    let cap = if input.profile.is_some() {
        "(c) spatial PSD of both tracks (estimate) over the ISO 8608 class bands"
    } else {
        "spatial PSD of both tracks over the ISO 8608 class bands"
    };
    let mut chart = psd_chart(&psd_area, cap, y)?;
    let what = if input.profile.is_some() {
        "estimate"
    } else {
        "study road"
    };
    let rc = RGBColor(214, 39, 40);
    let lc = RGBColor(31, 119, 180);
    chart
        .draw_series(LineSeries::new(
            right.iter().map(|&(n, g)| (n, g.clamp(y.0, y.1))),
            rc.stroke_width(3),
        ))?
        .label(format!("right track ({what})"))
        .legend(move |(x, yy)| PathElement::new(vec![(x, yy), (x + 20, yy)], rc.stroke_width(3)));
    chart
        .draw_series(DashedLineSeries::new(
            left.iter().map(|&(n, g)| (n, g.clamp(y.0, y.1))),
            10,
            6,
            lc.stroke_width(3),
        ))?
        .label(format!("left track ({what})"))
        .legend(move |(x, yy)| PathElement::new(vec![(x, yy), (x + 20, yy)], lc.stroke_width(3)));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(font(17.0))
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(180, 180, 180))
        .draw()?;
    Ok(())
}

/// A log–log chart over spatial frequency.
type PsdChart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<
        plotters::coord::combinators::LogCoord<f64>,
        plotters::coord::combinators::LogCoord<f64>,
    >,
>;

/// A log–log spatial-PSD chart on `area` over `N_RANGE` × `y`, with the ISO 8608 class bands
/// behind and its mesh drawn: the PSD panel of both road figures.
fn psd_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    y: (f64, f64),
) -> Result<PsdChart<'a, DB>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .margin(6)
        .margin_right(24)
        .caption(caption, label_font())
        .x_label_area_size(52)
        .y_label_area_size(100)
        .build_cartesian_2d((N_RANGE.0..N_RANGE.1).log_scale(), (y.0..y.1).log_scale())?;
    class_bands(&mut chart, y)?;
    chart
        .configure_mesh()
        .x_desc("Spatial frequency n (cycles/m)")
        .y_desc("Track PSD Gd(n) (m³)")
        .label_style(tick_font())
        .axis_desc_style(label_font())
        .x_labels(30)
        .x_label_formatter(&|v| fmt_log_tick_125(*v))
        .y_label_formatter(&|v| fmt_log_tick(*v))
        .light_line_style(RGBColor(225, 225, 225))
        .draw()?;
    Ok(chart)
}

/// The ISO 8608 class bands behind a spatial PSD (class k spans [Gd/2, 2·Gd] of its mean at
/// n0, slope −2), labelled after every band so no band covers a label.
fn class_bands<DB: DrawingBackend>(chart: &mut PsdChart<'_, DB>, y: (f64, f64)) -> DrawResult
where
    DB::ErrorType: 'static,
{
    // Class bands behind: class k spans [Gd/2, 2·Gd] of its mean at n0, slope −2.
    let band_line = |g0: f64| -> Vec<(f64, f64)> {
        (0..=60)
            .map(|i| {
                let n = N_RANGE.0 * (N_RANGE.1 / N_RANGE.0).powf(i as f64 / 60.0);
                (n, (g0 * (n / ISO_N0_CPM).powi(-2)).clamp(y.0, y.1))
            })
            .collect()
    };
    for (k, class) in IsoClass::ALL.iter().enumerate() {
        let g = class.mean_gd_n0_m3();
        let (lo, hi) = (band_line(g / 2.0), band_line(g * 2.0));
        let mut poly = lo.clone();
        poly.extend(hi.iter().rev());
        let shade = if k % 2 == 0 {
            RGBColor(236, 240, 247)
        } else {
            RGBColor(250, 244, 232)
        };
        chart.draw_series(std::iter::once(Polygon::new(poly, shade.filled())))?;
    }
    // Labels after every band, so no band covers a label.
    for class in IsoClass::ALL {
        let g = class.mean_gd_n0_m3();
        // In the upper half of the band, so the study's own line (a class mean) stays clear.
        let nl = 0.5;
        let gl = 1.75 * g * (nl / ISO_N0_CPM).powi(-2);
        if gl > y.0 * 1.5 && gl < y.1 / 1.5 {
            chart.draw_series(std::iter::once(Text::new(
                format!("class {}", class.letter()),
                (nl, gl),
                font(16.0).color(&RGBColor(120, 120, 140)),
            )))?;
        }
    }
    Ok(())
}

/// What `ridespec road psd` draws: the profile's spectra, its ISO 8608 fits and the coherence.
pub struct RoadPsdFigure<'a> {
    /// The profile file's name, for the title.
    pub name: String,
    /// Spatial frequencies of the estimate, cycles/m.
    pub n_cpm: &'a [f64],
    /// Left and right track PSDs, m³.
    pub gll_m3: &'a [f64],
    pub grr_m3: &'a [f64],
    /// |coherence| between the tracks.
    pub coherence: &'a [f64],
    /// Per track: label, fitted Gd(n0) (m³) and waviness.
    pub fits: Vec<(String, f64, f64)>,
    /// The fit band, cycles/m.
    pub fit_band: (f64, f64),
    /// Track spacing B (m) and waviness of the isotropic coherence model drawn for comparison.
    pub isotropic: (f64, f64),
}

/// Pixel size of the `road psd` figure.
pub const ROAD_PSD_SIZE: (u32, u32) = (1200, 1100);

/// `road_psd.svg` and `.png`: (a) both tracks' PSDs over the class bands with their fit lines,
/// (b) the coherence against the isotropic model.
pub fn road_psd<DB: DrawingBackend>(f: &RoadPsdFigure, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let root = root.titled(
        &format!("Road profile {}: spectra and coherence", f.name),
        title_font(),
    )?;
    let (top, bottom) = root.split_vertically(root.dim_in_pixel().1 as i32 * 3 / 5);
    let pts = |g: &[f64]| -> Vec<(f64, f64)> {
        f.n_cpm
            .iter()
            .zip(g)
            .filter(|(n, g)| **n >= N_RANGE.0 && **n <= N_RANGE.1 && **g > 0.0)
            .map(|(&n, &g)| (n, g))
            .collect()
    };
    let (right, left) = (pts(f.grr_m3), pts(f.gll_m3));
    let y = log_range(right.iter().chain(&left).map(|p| p.1), 8.0);
    let y = (y.0 / 10.0, y.1 * 10.0);
    let mut chart = psd_chart(
        &top,
        "(a) spatial PSD of both tracks over the ISO 8608 class bands, with the fits",
        y,
    )?;
    let rc = RGBColor(214, 39, 40);
    let lc = RGBColor(31, 119, 180);
    let clamp = |v: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
        v.into_iter().map(|(n, g)| (n, g.clamp(y.0, y.1))).collect()
    };
    chart
        .draw_series(LineSeries::new(clamp(right), rc.stroke_width(2)))?
        .label("right track")
        .legend(move |(x, yy)| PathElement::new(vec![(x, yy), (x + 20, yy)], rc.stroke_width(3)));
    if !left.is_empty() {
        chart
            .draw_series(LineSeries::new(clamp(left), lc.stroke_width(2)))?
            .label("left track")
            .legend(move |(x, yy)| {
                PathElement::new(vec![(x, yy), (x + 20, yy)], lc.stroke_width(3))
            });
    }
    for (k, (label, g0, w)) in f.fits.iter().enumerate() {
        let c = if k == 0 { rc } else { lc };
        let line: Vec<(f64, f64)> = (0..=40)
            .map(|i| {
                let n = f.fit_band.0 * (f.fit_band.1 / f.fit_band.0).powf(f64::from(i) / 40.0);
                (n, (g0 * (n / ISO_N0_CPM).powf(-w)).clamp(y.0, y.1))
            })
            .collect();
        chart
            .draw_series(DashedLineSeries::new(line, 12, 6, BLACK.stroke_width(2)))?
            .label(format!(
                "{label} fit: Gd(n0) = {} m³, w = {:.2}",
                fmt_tick(*g0),
                w
            ))
            .legend(move |(x, yy)| {
                plotters::element::DashedPathElement::new(
                    vec![(x, yy), (x + 20, yy)],
                    6,
                    3,
                    c.stroke_width(2),
                )
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(font(17.0))
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(180, 180, 180))
        .draw()?;

    let (b, w) = f.isotropic;
    let mut chart = ChartBuilder::on(&bottom)
        .margin(6)
        .margin_right(24)
        .caption(
            format!("(b) coherence of the tracks, estimated from the profile, and the isotropic model (B = {} m, w = {})", fmt_tick(b), fmt_tick(w)),
            label_font(),
        )
        .x_label_area_size(52)
        .y_label_area_size(100)
        .build_cartesian_2d((N_RANGE.0..N_RANGE.1).log_scale(), 0.0..1.05)?;
    chart
        .configure_mesh()
        .x_desc("Spatial frequency n (cycles/m)")
        .y_desc("Coherence |γ|")
        .label_style(tick_font())
        .axis_desc_style(label_font())
        .x_labels(30)
        .x_label_formatter(&|v| fmt_log_tick_125(*v))
        .y_label_formatter(&|v| fmt_tick(*v))
        .light_line_style(RGBColor(225, 225, 225))
        .draw()?;
    let est: Vec<(f64, f64)> = f
        .n_cpm
        .iter()
        .zip(f.coherence)
        .filter(|(n, c)| **n >= N_RANGE.0 && **n <= N_RANGE.1 && c.is_finite())
        .map(|(&n, &c)| (n, c.clamp(0.0, 1.05)))
        .collect();
    let ec = RGBColor(44, 160, 44);
    chart
        .draw_series(LineSeries::new(est, ec.stroke_width(2)))?
        .label("estimated from the profile")
        .legend(move |(x, yy)| PathElement::new(vec![(x, yy), (x + 20, yy)], ec.stroke_width(3)));
    let model: Vec<(f64, f64)> = (0..=200)
        .map(|i| {
            let n = N_RANGE.0 * (N_RANGE.1 / N_RANGE.0).powf(f64::from(i) / 200.0);
            (
                n,
                ridespec::road::coherence::isotropic(2.0 * std::f64::consts::PI * n * b, w),
            )
        })
        .filter(|p| p.1.is_finite())
        .collect();
    chart
        .draw_series(DashedLineSeries::new(model, 12, 6, BLACK.stroke_width(2)))?
        .label("isotropic model")
        .legend(|(x, yy)| {
            plotters::element::DashedPathElement::new(
                vec![(x, yy), (x + 20, yy)],
                6,
                3,
                BLACK.stroke_width(2),
            )
        });
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(font(17.0))
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(180, 180, 180))
        .draw()?;
    Ok(())
}

/// Renders [`road_psd`] as SVG and PNG.
///
/// # Errors
/// A drawing error, as text.
pub fn render_road_psd(f: &RoadPsdFigure) -> Result<(String, Vec<u8>), String> {
    register_font();
    let size = ROAD_PSD_SIZE;
    let fail = |e: Box<dyn std::error::Error>| format!("figure road_psd: {e}");
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        road_psd(f, &root).map_err(fail)?;
        root.present().map_err(|e| fail(e.into()))?;
    }
    super::finish_svg(&mut svg);
    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        road_psd(f, &root).map_err(fail)?;
        root.present().map_err(|e| fail(e.into()))?;
    }
    let png = encode_png(&rgb, size).map_err(|e| fail(e.into()))?;
    Ok((svg, png))
}
