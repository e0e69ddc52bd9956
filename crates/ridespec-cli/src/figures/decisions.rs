//! The figures of what an engineer decides on: ISO 2631-1 seat comfort and road holding
//! against speed, and the rank stability of every index set.

use super::common::*;
use super::{DrawResult, Input};
use plotters::coord::Shift;
use plotters::prelude::*;
use ridespec::comfort::ComfortCategory;
use ridespec::study::StudyResult;

/// Case lines against speed, one per case in its colour; a case whose values coincide with an
/// earlier case's (a mirror image on a symmetric car) gets hollow markers so both show.
fn case_lines<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    caption: &str,
    y_desc: &str,
    r: &StudyResult,
    values: &[Vec<f64>],
    floor: Option<(f64, &[(f64, &str)])>,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let v = &r.speeds_mps;
    let xr = lin_range(v.iter().copied(), false);
    let mut y = lin_range(values.iter().flatten().copied(), true);
    if let Some((top, _)) = floor {
        y.1 = y.1.max(top);
    }
    let mut chart = ChartBuilder::on(panel)
        .margin(8)
        .margin_right(20)
        .caption(caption, label_font())
        .x_label_area_size(52)
        .y_label_area_size(100)
        .build_cartesian_2d(xr.0..xr.1, y.0..y.1)?;
    // Bands behind the lines (the comfort categories), each boundary a dashed line labelled
    // at the right with the categories on either side.
    if let Some((_, bands)) = floor {
        for (k, &(lo, _)) in bands.iter().enumerate() {
            if lo > y.1 {
                break;
            }
            let hi = bands.get(k + 1).map_or(y.1, |b| b.0.min(y.1));
            let shade = if k % 2 == 0 {
                RGBColor(240, 244, 250)
            } else {
                RGBColor(252, 244, 230)
            };
            chart.draw_series(std::iter::once(Rectangle::new(
                [(xr.0, lo.max(y.0)), (xr.1, hi)],
                shade.filled(),
            )))?;
        }
        for w in bands.windows(2) {
            let (b, below, above) = (w[1].0, w[0].1, w[1].1);
            if b > y.1 {
                break;
            }
            chart.draw_series(DashedLineSeries::new(
                vec![(xr.0, b), (xr.1, b)],
                8,
                5,
                RGBColor(150, 150, 170).stroke_width(1),
            ))?;
            let at = xr.1 - 0.01 * (xr.1 - xr.0);
            let grey = RGBColor(100, 100, 120);
            use plotters::style::text_anchor::{HPos, Pos, VPos};
            chart.draw_series(std::iter::once(Text::new(
                format!("{above} ↑"),
                (at, b),
                font(15.0)
                    .color(&grey)
                    .pos(Pos::new(HPos::Right, VPos::Bottom)),
            )))?;
            chart.draw_series(std::iter::once(Text::new(
                format!("{below} ↓  ({} m/s²)", fmt_tick(b)),
                (at, b),
                font(15.0)
                    .color(&grey)
                    .pos(Pos::new(HPos::Right, VPos::Top)),
            )))?;
        }
    }
    chart
        .configure_mesh()
        .x_desc("Speed (m/s)")
        .y_desc(y_desc)
        .x_label_formatter(&|v| fmt_tick(*v))
        .y_label_formatter(&|v| fmt_tick(*v))
        .label_style(tick_font())
        .axis_desc_style(label_font())
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (i, ys) in values.iter().enumerate() {
        let pts: Vec<(f64, f64)> = v.iter().copied().zip(ys.iter().copied()).collect();
        chart.draw_series(LineSeries::new(pts.clone(), colour(i).stroke_width(2)))?;
        if coincides_with_earlier(values, i) {
            chart.draw_series(
                pts.iter()
                    .step_by(pts.len().div_ceil(12).max(1))
                    .map(|&p| Circle::new(p, 6, colour(i).stroke_width(2))),
            )?;
        }
    }
    Ok(())
}

/// Whether series `i` equals an earlier one to a relative 1e-6 everywhere.
pub(super) fn coincides_with_earlier(values: &[Vec<f64>], i: usize) -> bool {
    values[..i].iter().any(|o| {
        o.len() == values[i].len()
            && o.iter()
                .zip(&values[i])
                .all(|(a, b)| (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1e-300))
    })
}

/// Legend entries `case N` with a note on cases that coincide with an earlier one.
pub(super) fn legend_entries(r: &StudyResult, values: &[Vec<f64>]) -> Vec<(String, RGBColor)> {
    r.cases
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let same = (0..i).find(|&j| {
                values[j].len() == values[i].len()
                    && values[j]
                        .iter()
                        .zip(&values[i])
                        .all(|(a, b)| (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1e-300))
            });
            let label = match same {
                Some(j) => format!("case {} (= {}, circles)", c.number, r.cases[j].number),
                None => format!("case {}", c.number),
            };
            (label, colour(i))
        })
        .collect()
}

/// The lower limits of the Annex C categories, drawn as bands.
fn comfort_bands() -> Vec<(f64, &'static str)> {
    [
        ComfortCategory::NotUncomfortable,
        ComfortCategory::ALittleUncomfortable,
        ComfortCategory::FairlyUncomfortable,
        ComfortCategory::Uncomfortable,
        ComfortCategory::VeryUncomfortable,
        ComfortCategory::ExtremelyUncomfortable,
    ]
    .iter()
    .scan(0.0, |lo, c| {
        // The standard's ranges overlap; each band starts where the previous one's range ends
        // (0.315, 0.63, 1.0, 1.6, 2.5 m/s²), the thresholds ridespec classifies with.
        let start = *lo;
        *lo = c.nominal_range().1;
        Some((start, c.label()))
    })
    .collect()
}

/// ISO 2631-1 seat comfort against speed: (a) the vibration total value over the Annex C
/// categories, (b) the Wk-weighted vertical seat acceleration.
pub fn comfort<DB: DrawingBackend>(input: &Input, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let r = input.result;
    let root = root.titled(
        "ISO 2631-1 seat comfort against speed, every case",
        title_font(),
    )?;
    let (plots, legend) = root.split_horizontally(root.dim_in_pixel().0 as i32 - 270);
    let total: Vec<Vec<f64>> = r
        .cases
        .iter()
        .map(|c| {
            c.comfort
                .iter()
                .map(|x| x.vibration_total_value_m_s2)
                .collect()
        })
        .collect();
    let wk: Vec<Vec<f64>> = r
        .cases
        .iter()
        .map(|c| c.comfort.iter().map(|x| x.seat_acc_wk_m_s2).collect())
        .collect();
    side_legend(&legend, "Battery", &legend_entries(r, &total))?;
    let panels = plots.split_evenly((2, 1));
    let bands = comfort_bands();
    let top = total.iter().flatten().fold(0.0_f64, |m, &x| m.max(x));
    // Show the next category's start above the largest value, so its band is named.
    let next = bands.iter().map(|b| b.0).find(|&b| b > top).unwrap_or(top);
    case_lines(
        &panels[0],
        "(a) vibration total value over the Annex C categories",
        "Total value (m/s²)",
        r,
        &total,
        Some((next * 1.12, &bands)),
    )?;
    case_lines(
        &panels[1],
        "(b) Wk-weighted vertical seat acceleration",
        "Seat acc. Wk RMS (m/s²)",
        r,
        &wk,
        None,
    )?;
    Ok(())
}

/// Road holding against speed: (a) the road-holding margin F_static/σ_F of the worst corner,
/// (b) the RMS suspension travel of the corner that travels most.
pub fn road_holding<DB: DrawingBackend>(input: &Input, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let r = input.result;
    let root = root.titled(
        "Road holding against speed, every case (worst corner)",
        title_font(),
    )?;
    let (plots, legend) = root.split_horizontally(root.dim_in_pixel().0 as i32 - 270);
    let margin: Vec<Vec<f64>> = r
        .cases
        .iter()
        .map(|c| {
            c.road_holding
                .iter()
                .map(|x| x.road_holding_margin[x.worst_corner()])
                .collect()
        })
        .collect();
    let travel: Vec<Vec<f64>> = r
        .cases
        .iter()
        .map(|c| {
            c.road_holding
                .iter()
                .map(|x| {
                    1e3 * x
                        .suspension_travel_rms_m
                        .iter()
                        .fold(0.0_f64, |m, &t| m.max(t))
                })
                .collect()
        })
        .collect();
    // The margin is very large at low speed; it is read where it is small.
    let margin: Vec<Vec<f64>> = margin
        .into_iter()
        .map(|m| m.into_iter().map(|x| x.min(50.0)).collect())
        .collect();
    side_legend(&legend, "Battery", &legend_entries(r, &travel))?;
    let panels = plots.split_evenly((2, 1));
    case_lines(
        &panels[0],
        "(a) road-holding margin F_static/σ_F, smallest of the four tyres (capped at 50)",
        "Margin (σ to lift-off)",
        r,
        &margin,
        None,
    )?;
    case_lines(
        &panels[1],
        "(b) RMS suspension travel, largest of the four corners",
        "Suspension travel RMS (mm)",
        r,
        &travel,
        None,
    )?;
    Ok(())
}

/// Rank stability of every index set, from `ranking.csv`'s numbers.
pub fn rank_stability<DB: DrawingBackend>(
    input: &Input,
    root: &DrawingArea<DB, Shift>,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let Some(st) = input.stability else {
        return Ok(());
    };
    let cases: Vec<ridespec::study::Case> =
        input.result.cases.iter().map(|c| c.case.clone()).collect();
    super::map::rank_stability(
        root,
        &super::map::stability_families(st),
        &super::map::stability_sets(st, &cases),
    )
}
