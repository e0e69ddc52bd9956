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
    let mut chart = ChartBuilder::on(&psd_area)
        .margin(6)
        .margin_right(24)
        .caption(cap, label_font())
        .x_label_area_size(52)
        .y_label_area_size(100)
        .build_cartesian_2d((N_RANGE.0..N_RANGE.1).log_scale(), (y.0..y.1).log_scale())?;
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
    chart
        .configure_mesh()
        .x_desc("Spatial frequency n (cycles/m)")
        .y_desc("Track PSD Gd(n) (m³)")
        .label_style(tick_font())
        .axis_desc_style(label_font())
        .x_label_formatter(&|v| fmt_log_tick(*v))
        .y_label_formatter(&|v| fmt_log_tick(*v))
        .light_line_style(RGBColor(225, 225, 225))
        .draw()?;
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
