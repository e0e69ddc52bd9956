//! Per-case results: RMS over speed, static equilibrium and RMS, the ranked index, and the
//! formulation comparison.

use super::common::*;
use super::{DrawResult, Input};
use plotters::coord::Shift;
use plotters::prelude::*;
use ridespec::study::StudyResult;

fn case_legend(r: &StudyResult) -> Vec<(String, RGBColor)> {
    r.cases
        .iter()
        .enumerate()
        .map(|(i, c)| (format!("case {}", c.number), colour(i)))
        .collect()
}

/// RMS against speed for every case; one panel each for heave, roll, pitch (paper Fig. 8).
pub fn rms_vs_speed<DB: DrawingBackend>(input: &Input, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let r = input.result;
    let root = root.titled(
        "RMS about static equilibrium against speed, every case",
        title_font(),
    )?;
    let (plots, legend) = root.split_horizontally(root.dim_in_pixel().0 as i32 - 270);
    // Mirror-image batteries give the same heave and pitch on a symmetric car: their lines
    // coincide, so the second of each pair gets hollow markers and says whom it equals.
    let heave: Vec<Vec<f64>> = r
        .column("heave_m")
        .map(|k| {
            r.cases
                .iter()
                .map(|c| c.rms.iter().map(|row| row[k]).collect())
                .collect()
        })
        .unwrap_or_default();
    let entries = if heave.len() == r.cases.len() {
        super::decisions::legend_entries(r, &heave)
    } else {
        case_legend(r)
    };
    side_legend(&legend, "Battery", &entries)?;
    let v = &r.speeds_mps;
    let xr = lin_range(v.iter().copied(), false);
    for (p, (q, panel)) in BODY.iter().zip(&plots.split_evenly((3, 1))).enumerate() {
        let Some(col) = r.column(q.column) else {
            continue;
        };
        let y = lin_range(
            r.cases
                .iter()
                .flat_map(|c| c.rms.iter().map(|row| q.scale * row[col])),
            false,
        );
        let mut chart = ChartBuilder::on(panel)
            .margin(8)
            .caption(
                format!("({}) {}", (b'a' + p as u8) as char, q.label),
                label_font(),
            )
            .x_label_area_size(52)
            .y_label_area_size(100)
            .build_cartesian_2d(xr.0..xr.1, y.0..y.1)?;
        chart
            .configure_mesh()
            .x_desc("Speed (m/s)")
            .x_label_formatter(&|v| fmt_tick(*v))
            .y_desc(format!("{} RMS ({})", q.label, q.unit))
            .label_style(tick_font())
            .axis_desc_style(label_font())
            .y_label_formatter(&|v| fmt_tick(*v))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        let series: Vec<Vec<f64>> = r
            .cases
            .iter()
            .map(|c| c.rms.iter().map(|row| row[col]).collect())
            .collect();
        for (i, c) in r.cases.iter().enumerate() {
            let pts = v
                .iter()
                .zip(&c.rms)
                .map(|(&s, row)| (s, q.scale * row[col]));
            chart.draw_series(LineSeries::new(pts.clone(), colour(i).stroke_width(2)))?;
            // A short sweep (one speed, say) would be an invisible line: mark its points.
            if v.len() <= 12 {
                chart.draw_series(pts.clone().map(|p| Circle::new(p, 5, colour(i).filled())))?;
            }
            if super::decisions::coincides_with_earlier(&series, i) {
                chart.draw_series(
                    pts.step_by(v.len().div_ceil(12).max(1))
                        .map(|p| Circle::new(p, 7, colour(i).stroke_width(2))),
                )?;
            }
        }
    }
    Ok(())
}

/// Grouped bars of one value per case, in a panel of its own.
fn case_bars<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    caption: &str,
    y_desc: &str,
    values: &[f64],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let n = values.len();
    let y = lin_range(values.iter().copied(), true);
    let mut chart = ChartBuilder::on(panel)
        .margin(8)
        .margin_right(16)
        .caption(caption, label_font())
        .x_label_area_size(50)
        .y_label_area_size(90)
        .build_cartesian_2d(0.5..n as f64 + 0.5, y.0..y.1)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(n)
        .x_label_formatter(&|x| {
            let k = x.round();
            if (x - k).abs() < 1e-6 && k >= 1.0 {
                format!("{k}")
            } else {
                String::new()
            }
        })
        .x_desc("Case")
        .y_desc(y_desc)
        .label_style(tick_font())
        .axis_desc_style(label_font())
        .y_label_formatter(&|v| fmt_tick(*v))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    chart.draw_series(values.iter().enumerate().map(|(i, &v)| {
        let x = (i + 1) as f64;
        Rectangle::new([(x - 0.35, 0.0), (x + 0.35, v)], colour(i).filled())
    }))?;
    Ok(())
}

fn mean_rms(r: &StudyResult, case: usize, col: usize) -> f64 {
    let rows = &r.cases[case].rms;
    rows.iter().map(|row| row[col]).sum::<f64>() / rows.len().max(1) as f64
}

/// Static equilibrium and mean RMS per case (paper Fig. 9), both as the difference from case
/// 1: the static heave of every case is dominated by the common sag, and the RMS of the cases
/// differ by a few percent, so bars from zero would hide what the battery position changes.
/// Panels (a)–(c) static heave, roll, pitch; (d)–(f) RMS.
pub fn static_rms<DB: DrawingBackend>(input: &Input, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let r = input.result;
    let root = root.titled(
        "Static equilibrium and RMS (mean over speeds), difference from case 1",
        title_font(),
    )?;
    let panels = root.split_evenly((2, 3));
    let letter = |k: usize| (b'a' + k as u8) as char;
    for (j, q) in BODY.iter().enumerate() {
        // A static roll of 1e-17 rad is a rounding error of a symmetric car's zero.
        let base = r.cases.first().map_or(0.0, |c| q.scale * c.static_q[j]);
        let base = if base.abs() < 1e-9 { 0.0 } else { base };
        let stat: Vec<f64> = r
            .cases
            .iter()
            .map(|c| q.scale * c.static_q[j] - base)
            .collect();
        case_bars(
            &panels[j],
            &format!(
                "({}) static {}, case 1 = {} {}",
                letter(j),
                q.label.to_lowercase(),
                fmt_sig(base),
                q.unit
            ),
            &format!("Δ static {} ({})", q.label.to_lowercase(), q.unit),
            &stat,
        )?;
        if let Some(col) = r.column(q.column) {
            let pct = r.change_vs_case_1_pct(col);
            case_bars(
                &panels[3 + j],
                &format!(
                    "({}) RMS {}, case 1 = {} {}",
                    letter(3 + j),
                    q.label.to_lowercase(),
                    fmt_sig(q.scale * r.mean_rms(0, col)),
                    q.unit
                ),
                &format!("Δ {} RMS vs case 1 (%)", q.label.to_lowercase()),
                &pct,
            )?;
        }
    }
    Ok(())
}

/// Four significant figures, no exponent for everyday magnitudes.
fn fmt_sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return fmt_tick(v);
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
    format!("{v:.digits$}").replace('-', "−")
}

/// The compound vibration index per case, ranked, with each quantity's share (paper Fig. 10).
pub fn index<DB: DrawingBackend>(input: &Input, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    index_of(input.result, input.result.index(), root)
}

/// The second index set (the battery-and-comfort index of the paper study), ranked.
pub fn battery_comfort<DB: DrawingBackend>(
    input: &Input,
    root: &DrawingArea<DB, Shift>,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    match super::second_index(input.result) {
        Some(idx) => index_of(input.result, idx, root),
        None => Ok(()),
    }
}

/// The quantity's name without its unit suffix, for a legend: `heave_m` → `heave`,
/// `battery_acc_m_s2` → `battery acc`.
fn short_label(name: &str, unit: Option<ridespec::model::Unit>) -> String {
    let base = unit.map_or(name.to_string(), |u| crate::output::base_name(name, u));
    base.replace('_', " ")
}

fn index_of<DB: DrawingBackend>(
    r: &StudyResult,
    idx: &ridespec::study::VibrationIndex,
    root: &DrawingArea<DB, Shift>,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let root = root.titled(
        &format!(
            "Compound vibration index {} ({} over speeds), ranked",
            idx.set,
            idx.aggregation.name()
        ),
        title_font(),
    )?;
    let mut order: Vec<usize> = (0..r.cases.len()).collect();
    order.sort_by(|&a, &b| idx.index[a].total_cmp(&idx.index[b]).then(a.cmp(&b)));
    let n = order.len();
    let xmax = idx.index.iter().fold(0.0_f64, |m, &x| m.max(x)).max(1e-9) * 1.18;
    let labels: Vec<String> = order
        .iter()
        .map(|&c| format!("#{} case {}", idx.rank[c], r.cases[c].number))
        .collect();
    let mut chart = ChartBuilder::on(&root)
        .margin(12)
        .margin_right(30)
        .x_label_area_size(56)
        .y_label_area_size(160)
        .build_cartesian_2d(0.0..xmax, (n as f64 + 0.5)..0.5)?;
    let shares = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
    ];
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(n)
        .y_label_formatter(&|y| {
            let k = y.round();
            if (y - k).abs() < 1e-6 && k >= 1.0 && (k as usize) <= n {
                labels[k as usize - 1].clone()
            } else {
                String::new()
            }
        })
        .x_desc("Index = Σ normalised RMS (x − min)/(max − min) across these cases")
        .y_desc("Rank and case")
        .label_style(tick_font())
        .axis_desc_style(label_font())
        .x_label_formatter(&|v| fmt_tick(*v))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (qi, name) in idx.quantities.iter().enumerate() {
        let c = shares[qi % shares.len()];
        chart
            .draw_series(order.iter().enumerate().map(|(pos, &cs)| {
                let start: f64 = idx.normalised[cs][..qi].iter().sum();
                let y = (pos + 1) as f64;
                Rectangle::new(
                    [
                        (start, y - 0.36),
                        (start + idx.normalised[cs][qi], y + 0.36),
                    ],
                    c.filled(),
                )
            }))?
            .label(format!(
                "normalised {}",
                short_label(name, r.column(name).and_then(|k| r.units.get(k).copied()))
            ))
            .legend(move |(x, y)| Rectangle::new([(x, y - 7), (x + 22, y + 7)], c.filled()));
    }
    chart.draw_series(order.iter().enumerate().map(|(pos, &cs)| {
        Text::new(
            format!("{:.3}  {}", idx.index[cs], r.cases[cs].case.name),
            (idx.index[cs] + xmax * 0.01, (pos + 1) as f64 - 0.2),
            font(16.0),
        )
    }))?;
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(font(17.0))
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(180, 180, 180))
        .draw()?;
    Ok(())
}

/// Per case, how much the paper-as-printed equations change the mean RMS against the
/// consistent ones, percent.
pub fn formulations<DB: DrawingBackend>(input: &Input, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let Some(other) = input.compare else {
        return Ok(());
    };
    let (cons, printed) = if input.study.formulation == ridespec::model::Formulation::Consistent {
        (input.result, other)
    } else {
        (other, input.result)
    };
    let root = root.titled(
        "Mean RMS change, paper-as-printed against consistent",
        title_font(),
    )?;
    let panels = root.split_evenly((1, 3));
    for (q, panel) in BODY.iter().zip(&panels) {
        let (Some(a), Some(b)) = (cons.column(q.column), printed.column(q.column)) else {
            continue;
        };
        let d: Vec<f64> = (0..cons.cases.len().min(printed.cases.len()))
            .map(|c| {
                let x = mean_rms(cons, c, a);
                let y = mean_rms(printed, c, b);
                if x != 0.0 {
                    100.0 * (y - x) / x
                } else {
                    0.0
                }
            })
            .collect();
        case_bars(
            panel,
            &format!("{} RMS", q.label),
            &format!("{} RMS change (%)", q.label),
            &d,
        )?;
    }
    Ok(())
}
