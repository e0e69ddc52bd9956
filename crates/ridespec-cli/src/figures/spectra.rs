//! Response spectra: PSDs at the report speeds, the speed × frequency map, the FRF (Bode).

use super::common::*;
use super::{DrawResult, Input};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The band the spectra are drawn over: the body modes (~1–2 Hz), the wheel hop (~10 Hz) and a
/// decade either side.
const BAND_HZ: (f64, f64) = (0.1, 50.0);

/// A chart with log axes in both directions.
type LogLogChart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<
        plotters::coord::combinators::LogCoord<f64>,
        plotters::coord::combinators::LogCoord<f64>,
    >,
>;

/// Vertical dashed lines at the body-mode frequencies of case 1, labelled.
fn mode_markers<DB: DrawingBackend>(
    chart: &mut LogLogChart<'_, DB>,
    input: &Input,
    y: (f64, f64),
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let Some(case) = input.result.cases.first() else {
        return Ok(());
    };
    let grey = RGBColor(90, 90, 90);
    for m in body_modes(&case.modal) {
        chart.draw_series(DashedLineSeries::new(
            vec![(m.freq_hz, y.0), (m.freq_hz, y.1)],
            7,
            5,
            grey.stroke_width(1),
        ))?;
    }
    // Wheel hop and tramp (the paper discusses them near 10 Hz): dotted, in brown.
    let brown = RGBColor(140, 86, 75);
    for m in wheel_modes(&case.modal) {
        chart.draw_series(DashedLineSeries::new(
            vec![(m.freq_hz, y.0), (m.freq_hz, y.1)],
            2,
            4,
            brown.stroke_width(2),
        ))?;
    }
    if let Some(m) = wheel_modes(&case.modal).first() {
        chart.draw_series(std::iter::once(Text::new(
            "wheel hop / tramp",
            (m.freq_hz * 0.97, y.1 / 1.6),
            font(16.0)
                .color(&brown)
                .pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Right,
                    plotters::style::text_anchor::VPos::Top,
                )),
        )))?;
    }
    Ok(())
}

/// A log–log chart over [`BAND_HZ`] for panel `p` (heave, roll or pitch `q`) of case 1, its
/// caption naming the body modes, its mesh drawn with `y_desc` on the vertical axis.
fn log_log_panel<'a, DB: DrawingBackend>(
    panel: &'a DrawingArea<DB, Shift>,
    p: usize,
    q: &Quantity,
    case: &ridespec::study::CaseResult,
    y: (f64, f64),
    y_desc: String,
) -> Result<LogLogChart<'a, DB>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(panel)
        .margin(8)
        .margin_right(24)
        .caption(
            format!(
                "({}) {}; dashed: body {}; dotted: wheels {}",
                (b'a' + p as u8) as char,
                q.label,
                mode_list(&case.modal),
                wheel_mode_range(&case.modal)
            ),
            label_font(),
        )
        .x_label_area_size(52)
        .y_label_area_size(100)
        .build_cartesian_2d((BAND_HZ.0..BAND_HZ.1).log_scale(), (y.0..y.1).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("Frequency (Hz)")
        .y_desc(y_desc)
        .label_style(tick_font())
        .axis_desc_style(label_font())
        .x_labels(30)
        .x_label_formatter(&|v| fmt_log_tick_125(*v))
        .y_label_formatter(&|v| fmt_log_tick(*v))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    Ok(chart)
}

/// Three stacked drawing areas and the grid indices drawn in them.
type Panels<DB> = (Vec<DrawingArea<DB, Shift>>, Vec<usize>);

/// The title "`what` of case 1, its name, `how`" over three stacked panels (heave, roll,
/// pitch), and the grid indices inside [`BAND_HZ`].
fn case1_panels<DB: DrawingBackend>(
    input: &Input,
    root: &DrawingArea<DB, Shift>,
    what: &str,
    how: &str,
) -> Result<Panels<DB>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let r = input.result;
    let name = r.cases.first().map_or("", |c| c.case.name.as_str());
    let root = root.titled(&format!("{what} of case 1, {name}, {how}"), title_font())?;
    let freqs = &r.freqs_hz;
    let ks = (0..freqs.len())
        .filter(|&k| freqs[k] >= BAND_HZ.0 && freqs[k] <= BAND_HZ.1)
        .collect();
    Ok((root.split_evenly((3, 1)), ks))
}

/// Response PSD of heave, roll and pitch for case 1 at the report speeds (paper Figs. 5, 7).
pub fn psd_speeds<DB: DrawingBackend>(input: &Input, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let r = input.result;
    let case = &r.cases[0];
    let (panels, ks) = case1_panels(input, root, "Response PSD", "at the report speeds")?;
    let freqs = &r.freqs_hz;
    for (p, (q, panel)) in BODY.iter().zip(&panels).enumerate() {
        let Some(col) = r.column(q.column) else {
            continue;
        };
        let y = log_range(
            case.psd
                .iter()
                .flat_map(|s| ks.iter().map(move |&k| s.value(col, k))),
            7.0,
        );
        let mut chart = log_log_panel(
            panel,
            p,
            q,
            case,
            y,
            format!("{} PSD ({}²/Hz)", q.label, q.si_unit),
        )?;
        for (i, s) in case.psd.iter().enumerate() {
            let v = &s.speed_mps;
            let c = colour(i);
            // Outside the road's band (and in the deepest notches) the PSD is below the axis:
            // the line breaks there rather than running along the axis.
            let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for &k in &ks {
                let g = s.value(col, k);
                if g >= y.0 {
                    if let Some(r) = runs.last_mut() {
                        r.push((freqs[k], g.min(y.1)));
                    }
                } else if runs.last().is_some_and(|r| !r.is_empty()) {
                    runs.push(Vec::new());
                }
            }
            runs.retain(|r| r.len() >= 2);
            let longest = (0..runs.len()).max_by_key(|&j| runs[j].len());
            for (j, run) in runs.into_iter().enumerate() {
                let series = chart.draw_series(LineSeries::new(run, c.stroke_width(2)))?;
                if Some(j) != longest {
                    continue;
                }
                series.label(format!("{v} m/s")).legend(move |(x, yy)| {
                    PathElement::new(vec![(x, yy), (x + 20, yy)], c.stroke_width(3))
                });
            }
        }
        mode_markers(&mut chart, input, y)?;
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(font(17.0))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .draw()?;
    }
    Ok(())
}

/// A perceptually ordered colour map (viridis, five stops, linear between them).
pub(super) fn viridis(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let u = t - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * u).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Decades of the map's colour scale below its maximum.
const MAP_DECADES: f64 = 6.0;

/// The response PSDs of case 1 as a map over speed and frequency, log colour scale.
pub fn psd_map<DB: DrawingBackend>(input: &Input, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let Some(map) = &input.map else {
        return Ok(());
    };
    let r = input.result;
    let root = root.titled(
        &format!(
            "Response PSD of case 1, {}, over speed and frequency",
            r.cases[0].case.name
        ),
        title_font(),
    )?;
    let rows = root.split_evenly((3, 1));
    let f = &map.freqs_hz;
    let v = &map.speeds_mps;
    let nf = f.len();
    // Cell edges: geometric midpoints in frequency, arithmetic in speed.
    let fe: Vec<f64> = (0..=nf)
        .map(|k| match k {
            0 => f[0] * (f[0] / f[1]).sqrt(),
            k if k == nf => f[nf - 1] * (f[nf - 1] / f[nf - 2]).sqrt(),
            k => (f[k - 1] * f[k]).sqrt(),
        })
        .collect();
    let ve: Vec<f64> = (0..=v.len())
        .map(|s| match s {
            0 => v[0] - 0.5 * v.get(1).map_or(1.0, |v1| v1 - v[0]),
            s if s == v.len() => v[s - 1] + 0.5 * (v[s - 1] - v[s.saturating_sub(2)]).max(1.0),
            s => 0.5 * (v[s - 1] + v[s]),
        })
        .collect();
    let wheelbase = input.study.vehicle.wheelbase_m();
    let modes = body_modes(&r.cases[0].modal);
    for (p, (q, row)) in BODY.iter().zip(&rows).enumerate() {
        let (panel, bar) = row.split_horizontally(row.dim_in_pixel().0 as i32 - 150);
        let data = &map.psd[p];
        let hi = data
            .iter()
            .flatten()
            .fold(0.0_f64, |m, &x| if x.is_finite() { m.max(x) } else { m });
        let lhi = hi.max(1e-300).log10().ceil();
        let llo = lhi - MAP_DECADES;
        // Zero PSD (no road input at that wavelength) is grey, not the bottom of the scale.
        let shade = |x: f64| {
            if x > 0.0 {
                viridis((x.log10() - llo) / MAP_DECADES)
            } else {
                RGBColor(200, 200, 200)
            }
        };
        let mut chart = ChartBuilder::on(&panel)
            .margin(8)
            .caption(
                format!(
                    "({}) {}; white dashed: body modes{}",
                    (b'a' + p as u8) as char,
                    q.label,
                    if p == 1 {
                        ""
                    } else {
                        "; red dotted: wheelbase filter"
                    }
                ),
                label_font(),
            )
            .x_label_area_size(52)
            .y_label_area_size(80)
            .build_cartesian_2d((fe[0]..fe[nf]).log_scale(), ve[0]..ve[v.len()])?;
        chart.draw_series(data.iter().enumerate().flat_map(|(s, row)| {
            let (fe, ve) = (&fe, &ve);
            row.iter().enumerate().map(move |(k, &x)| {
                Rectangle::new([(fe[k], ve[s]), (fe[k + 1], ve[s + 1])], shade(x).filled())
            })
        }))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("Frequency (Hz)")
            .y_desc("Speed (m/s)")
            .y_label_formatter(&|v| fmt_tick(*v))
            .label_style(tick_font())
            .axis_desc_style(label_font())
            .x_labels(30)
            .x_label_formatter(&|x| fmt_log_tick_125(*x))
            .draw()?;
        // Vehicle resonances stand still: vertical lines at the body modes.
        for m in &modes {
            chart.draw_series(DashedLineSeries::new(
                vec![(m.freq_hz, ve[0]), (m.freq_hz, ve[v.len()])],
                8,
                6,
                WHITE.stroke_width(2),
            ))?;
        }
        // Road-driven features move with speed: the wheelbase filter cancels heave where the
        // rear wheels lag the front by half a period (f = v/2L) and pitch where they lag by a
        // whole one (f = v/L).
        let k = if p == 2 { 1.0 } else { 0.5 };
        if p != 1 {
            let line: Vec<(f64, f64)> = (0..=100)
                .map(|i| ve[0] + (ve[v.len()] - ve[0]) * i as f64 / 100.0)
                .map(|vv| (k * vv / wheelbase, vv))
                .filter(|(ff, vv)| *ff >= fe[0] && *ff <= fe[nf] && *vv > 0.0)
                .collect();
            if let Some(&last) = line.last() {
                chart.draw_series(DashedLineSeries::new(
                    line,
                    4,
                    4,
                    RGBColor(255, 120, 120).stroke_width(2),
                ))?;
                chart.draw_series(std::iter::once(Text::new(
                    format!("wheelbase filter f = {}v/L", if p == 2 { "" } else { "½·" }),
                    (last.0 * 0.93, last.1 - 1.0),
                    font(16.0).color(&RGBColor(255, 210, 210)).pos(
                        plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Right,
                            plotters::style::text_anchor::VPos::Top,
                        ),
                    ),
                )))?;
            }
        }
        // The colour bar.
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(44)
            .margin_bottom(60)
            .margin_right(10)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..1.0, (10f64.powf(llo)..10f64.powf(lhi)).log_scale())?;
        cb.draw_series((0..60).map(|i| {
            let a = llo + MAP_DECADES * i as f64 / 60.0;
            let b = llo + MAP_DECADES * (i + 1) as f64 / 60.0;
            Rectangle::new(
                [(0.0, 10f64.powf(a)), (1.0, 10f64.powf(b))],
                viridis((i as f64 + 0.5) / 60.0).filled(),
            )
        }))?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(format!("{} PSD ({}²/Hz)", q.label, q.si_unit))
            .label_style(font(15.0))
            .axis_desc_style(font(16.0))
            .y_label_formatter(&|x| fmt_log_tick(*x))
            .draw()?;
    }
    Ok(())
}

/// FRF magnitude of heave, roll and pitch from each road input, case 1 (paper Fig. 6).
pub fn frf<DB: DrawingBackend>(input: &Input, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let r = input.result;
    let case = &r.cases[0];
    let (panels, ks) = case1_panels(input, root, "FRF magnitude", "from each road input")?;
    let freqs = &r.freqs_hz;
    let inputs = [
        "u1 front right",
        "u2 front left",
        "u3 rear right",
        "u4 rear left",
    ];
    for (p, (q, panel)) in BODY.iter().zip(&panels).enumerate() {
        let Some(h) = case.frf.iter().find(|h| h.name == q.column) else {
            continue;
        };
        let y = log_range(
            ks.iter().flat_map(|&k| h.at(k).iter().map(|z| z.norm())),
            6.0,
        );
        let mut chart = log_log_panel(
            panel,
            p,
            q,
            case,
            y,
            format!("|H| {} ({}/m)", q.label.to_lowercase(), q.si_unit),
        )?;
        for (j, name) in inputs.iter().enumerate().take(h.n_inputs()) {
            let c = colour(j);
            // Mirror-image inputs coincide on a symmetric car; dash the second of each pair so
            // both stay visible.
            let pts: Vec<(f64, f64)> = ks
                .iter()
                .map(|&k| (freqs[k], h.at(k)[j].norm().clamp(y.0, y.1)))
                .collect();
            if j % 2 == 1 {
                chart
                    .draw_series(DashedLineSeries::new(pts, 10, 6, c.stroke_width(2)))?
                    .label(name.to_string())
                    .legend(move |(x, yy)| {
                        plotters::element::DashedPathElement::new(
                            vec![(x, yy), (x + 20, yy)],
                            6,
                            3,
                            c.stroke_width(2),
                        )
                    });
            } else {
                chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(4)))?
                    .label(name.to_string())
                    .legend(move |(x, yy)| {
                        PathElement::new(vec![(x, yy), (x + 20, yy)], c.stroke_width(4))
                    });
            }
        }
        mode_markers(&mut chart, input, y)?;
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .label_font(font(17.0))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .draw()?;
    }
    Ok(())
}
