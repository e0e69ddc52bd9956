//! The figure of a study on the quarter car, the half car or a general model: the RMS of the
//! headline index set's quantities against speed, every case, one panel a quantity (at most
//! four), in the terminal's units. It draws the model's own quantities, not the full car.

use super::common::*;
use super::{finish_svg, DrawResult};
use crate::family_output::terminal;
use crate::output::base_name;
use plotters::coord::Shift;
use plotters::prelude::*;
use ridespec::study::StudyResult;

/// The file stem under `figures/`.
pub const ID: &str = "rms_vs_speed";

/// Most panels drawn (the first quantities of the headline index set).
const MAX_PANELS: usize = 4;

fn draw<DB: DrawingBackend>(r: &StudyResult, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let root = root.titled(
        "RMS about static equilibrium against speed, every case",
        title_font(),
    )?;
    let (plots, legend) = root.split_horizontally(root.dim_in_pixel().0 as i32 - 270);
    let entries: Vec<(String, RGBColor)> = r
        .cases
        .iter()
        .enumerate()
        .map(|(i, c)| (format!("case {}", c.number), colour(i)))
        .collect();
    side_legend(&legend, "Case", &entries)?;
    let cols: Vec<usize> = r
        .index()
        .quantities
        .iter()
        .filter_map(|q| r.column(q))
        .take(MAX_PANELS)
        .collect();
    let v = &r.speeds_mps;
    let xr = lin_range(v.iter().copied(), false);
    let panels = plots.split_evenly((cols.len().max(1), 1));
    for (p, (&col, panel)) in cols.iter().zip(&panels).enumerate() {
        let unit = r.units[col];
        let scale = terminal(1.0, unit).0;
        let label = terminal(1.0, unit).1;
        let y = lin_range(
            r.cases
                .iter()
                .flat_map(|c| c.rms.iter().map(|row| scale * row[col])),
            false,
        );
        let name = base_name(&r.quantities[col], unit);
        let mut chart = ChartBuilder::on(panel)
            .margin(8)
            .caption(
                format!("({}) {name}", (b'a' + p as u8) as char),
                label_font(),
            )
            .x_label_area_size(52)
            .y_label_area_size(100)
            .build_cartesian_2d(xr.0..xr.1, y.0..y.1)?;
        chart
            .configure_mesh()
            .x_desc("Speed (m/s)")
            .x_label_formatter(&|v| fmt_tick(*v))
            .y_desc(format!("{name} RMS ({label})"))
            .label_style(tick_font())
            .axis_desc_style(label_font())
            .y_label_formatter(&|v| fmt_tick(*v))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for (i, c) in r.cases.iter().enumerate() {
            let pts: Vec<(f64, f64)> = v
                .iter()
                .zip(&c.rms)
                .map(|(&s, row)| (s, scale * row[col]))
                .collect();
            chart.draw_series(LineSeries::new(pts.clone(), colour(i).stroke_width(2)))?;
            if v.len() <= 12 {
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 5, colour(i).filled())))?;
            }
        }
    }
    Ok(())
}

/// The figure as SVG, and as PNG when `png`.
///
/// # Errors
///
/// A drawing or encoding failure, as text.
pub fn render(r: &StudyResult, png: bool) -> Result<(String, Option<Vec<u8>>), String> {
    register_font();
    let panels = r.index().quantities.len().clamp(1, MAX_PANELS) as u32;
    let size = (1400, 120 + 300 * panels);
    let fail = |e: Box<dyn std::error::Error>| format!("figure {ID}: {e}");
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw(r, &root).map_err(fail)?;
        root.present().map_err(|e| fail(e.into()))?;
    }
    finish_svg(&mut svg);
    let png = if png {
        let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
            draw(r, &root).map_err(fail)?;
            root.present().map_err(|e| fail(e.into()))?;
        }
        Some(encode_png(&rgb, size).map_err(|e| fail(e.into()))?)
    } else {
        None
    };
    Ok((svg, png))
}
