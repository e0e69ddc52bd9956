//! The car seen from above: battery positions (a mounted pack's outline and mounts), payloads,
//! the seat, and the body mode shapes.

use super::common::*;
use super::{DrawResult, Input};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use ridespec::model::FullCar;

pub(super) type TopView<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A chart of the car's x–y plane (x forward to the right, y left upwards) with equal scales.
pub(super) fn top_view<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    car: &FullCar,
    caption: &str,
    right_margin: u32,
) -> Result<TopView<'a, DB>, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let (w, h) = area.dim_in_pixel();
    let (xl, yl, top, m) = (50u32, 80u32, 40u32, 10u32);
    let pw = w.saturating_sub(yl + 2 * m + right_margin).max(10) as f64;
    let ph = h.saturating_sub(xl + top + 2 * m).max(10) as f64;
    let (x0, x1) = (-car.b_m - 0.9, car.a_m + 0.9);
    let half_y = 0.5 * (x1 - x0) * ph / pw;
    let half_y_needed = car.c_m.max(car.d_m) + 0.5;
    // Keep equal scales: widen x if the car's width would not fit.
    let (x0, x1, half_y) = if half_y >= half_y_needed {
        (x0, x1, half_y)
    } else {
        let span = 2.0 * half_y_needed * pw / ph;
        let mid = 0.5 * (x0 + x1);
        (mid - 0.5 * span, mid + 0.5 * span, half_y_needed)
    };
    let mid_y = 0.5 * (car.d_m - car.c_m);
    let mut chart = ChartBuilder::on(area)
        .margin(m)
        .margin_right(m + right_margin)
        .caption(caption, label_font())
        .x_label_area_size(xl)
        .y_label_area_size(yl)
        .build_cartesian_2d(x0..x1, (mid_y - half_y)..(mid_y + half_y))?;
    chart
        .configure_mesh()
        .x_desc("x, forward (m)")
        .y_desc("y, left (m)")
        .label_style(tick_font())
        .axis_desc_style(label_font())
        .x_label_formatter(&|v| fmt_tick(*v))
        .y_label_formatter(&|v| fmt_tick(*v))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()?;
    Ok(chart)
}

/// The body outline, wheels, axles and CG.
pub(super) fn draw_car<DB: DrawingBackend>(chart: &mut TopView<'_, DB>, car: &FullCar) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (a, b, c, d) = (car.a_m, car.b_m, car.c_m, car.d_m);
    let grey = RGBColor(110, 110, 110);
    chart.draw_series(std::iter::once(Rectangle::new(
        [(-b - 0.7, -c - 0.05), (a + 0.7, d + 0.05)],
        grey.stroke_width(2),
    )))?;
    for (x, y) in [(a, -c), (a, d), (-b, -c), (-b, d)] {
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x - 0.33, y - 0.11), (x + 0.33, y + 0.11)],
            RGBColor(40, 40, 40).filled(),
        )))?;
    }
    for x in [a, -b] {
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(x, -c), (x, d)],
            grey.stroke_width(2),
        )))?;
    }
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(-b, 0.0), (a, 0.0)],
        RGBColor(190, 190, 190).stroke_width(1),
    )))?;
    let k = 0.09;
    for seg in [[(-k, -k), (k, k)], [(-k, k), (k, -k)]] {
        chart.draw_series(std::iter::once(PathElement::new(
            seg.to_vec(),
            BLACK.stroke_width(3),
        )))?;
    }
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(0.0, 0.0), (-0.12, -0.42)],
        BLACK.stroke_width(1),
    )))?;
    chart.draw_series(std::iter::once(Text::new(
        "body CG",
        (-0.42, -0.43),
        font(17.0),
    )))?;
    chart.draw_series(std::iter::once(Text::new(
        "front →",
        (a + 0.35, d + 0.32),
        font(17.0).color(&grey),
    )))?;
    for (i, (x, y)) in [(a, -c), (a, d), (-b, -c), (-b, d)].iter().enumerate() {
        let yl = if *y < 0.0 { y - 0.2 } else { y + 0.33 };
        chart.draw_series(std::iter::once(Text::new(
            format!("{}", i + 1),
            (x - 0.05, yl),
            font(16.0).color(&grey),
        )))?;
    }
    draw_carried(chart, car)
}

/// What the body carries besides the battery: each payload as a diamond with its name and
/// mass, and the seat mass's cushion point as a square.
fn draw_carried<DB: DrawingBackend>(chart: &mut TopView<'_, DB>, car: &FullCar) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let ink = RGBColor(120, 60, 150);
    for p in &car.payloads {
        let (x, y) = (p.x_m, p.y_m);
        let r = 0.07;
        chart.draw_series(std::iter::once(Polygon::new(
            vec![(x + r, y), (x, y + r), (x - r, y), (x, y - r)],
            ink.filled(),
        )))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("{} {:.0} kg", p.name, p.mass_kg),
            (x + 0.1, y + 0.05),
            font(14.0).color(&ink),
        )))?;
    }
    if let Some(seat) = &car.seat {
        let (x, y, r) = (seat.x_m, seat.y_m, 0.06);
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x - r, y - r), (x + r, y + r)],
            ink.stroke_width(2),
        )))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("seat {:.0} kg", seat.mass_kg),
            (x + 0.1, y - 0.1),
            font(14.0).color(&ink),
        )))?;
    }
    Ok(())
}

/// A mounted pack at (e, f): its footprint and its mounts (triangles), in `colour`.
fn draw_pack<DB: DrawingBackend>(
    chart: &mut TopView<'_, DB>,
    car: &FullCar,
    (e, f): (f64, f64),
    colour: RGBColor,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let Some(pack) = &car.battery_mounts else {
        return Ok(());
    };
    let (hl, hw) = (0.5 * pack.length_m, 0.5 * pack.width_m);
    chart.draw_series(std::iter::once(Rectangle::new(
        [(e - hl, f - hw), (e + hl, f + hw)],
        colour.mix(0.6).stroke_width(1),
    )))?;
    for m in &pack.mounts {
        chart.draw_series(std::iter::once(TriangleMarker::new(
            (e + m.x_m, f + m.y_m),
            6,
            colour.mix(0.8).filled(),
        )))?;
    }
    Ok(())
}

/// A top view of the car with every case's battery location numbered (paper Fig. 3).
pub fn battery_positions<DB: DrawingBackend>(
    input: &Input,
    root: &DrawingArea<DB, Shift>,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let car = &input.study.vehicle;
    let root = root.titled(
        "Battery positions of the cases, seen from above",
        title_font(),
    )?;
    let mut chart = top_view(
        &root,
        car,
        if car.battery_mounts.is_some() {
            "wheels 1 FR, 2 FL, 3 RR, 4 RL; pack CG at (e, f), its outline and mounts (triangles)"
        } else {
            "wheels 1 FR, 2 FL, 3 RR, 4 RL; battery at (e, f) from the body CG"
        },
        0,
    )?;
    draw_car(&mut chart, car)?;
    let cases = &input.result.cases;
    for (i, c) in cases.iter().enumerate() {
        draw_pack(&mut chart, car, (c.case.e_m, c.case.f_m), colour(i))?;
    }
    for (i, c) in cases.iter().enumerate() {
        let (x, y) = (c.case.e_m, c.case.f_m);
        chart.draw_series(std::iter::once(Circle::new((x, y), 15, colour(i).filled())))?;
        // Numbers sit in the disc; another disc at the same place gets its number beside it.
        let shared = cases[..i]
            .iter()
            .filter(|o| (o.case.e_m - x).abs() < 1e-9 && (o.case.f_m - y).abs() < 1e-9)
            .count();
        let label = format!("{}", c.number);
        chart.draw_series(std::iter::once(Text::new(
            label,
            (x + 0.12 * shared as f64, y),
            font(19.0)
                .color(&WHITE)
                .pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Center,
                )),
        )))?;
    }
    Ok(())
}

/// A diverging colour: blue (−1) through white to red (+1).
fn diverging(t: f64) -> RGBColor {
    let t = t.clamp(-1.0, 1.0);
    let (r, g, b) = if t >= 0.0 {
        (255.0, 255.0 - 170.0 * t, 255.0 - 190.0 * t)
    } else {
        (255.0 + 200.0 * t, 255.0 + 120.0 * t, 255.0)
    };
    RGBColor(r as u8, g as u8, b as u8)
}

/// The three body modes of case 1 on the car's top view: colour is the vertical displacement
/// `z + y·φ − x·θ` of the mode (real part, largest component 1), normalised over the body;
/// the dashed line is the nodal line where it is zero.
pub fn mode_shapes<DB: DrawingBackend>(input: &Input, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let car = &input.study.vehicle;
    let case = &input.result.cases[0];
    let root = root.titled(
        &format!("Body mode shapes of case 1 ({}), top view", case.case.name),
        title_font(),
    )?;
    let (panels, bar) = root.split_horizontally(root.dim_in_pixel().0 as i32 - 150);
    let modes = body_modes(&case.modal);
    let names = ["heave", "roll", "pitch"];
    let (x0, x1) = (-car.b_m - 0.7, car.a_m + 0.7);
    let (y0, y1) = (-car.c_m - 0.05, car.d_m + 0.05);
    for (m, panel) in modes.iter().take(3).zip(&panels.split_evenly((3, 1))) {
        let (z, phi, theta) = (m.shape[0].re, m.shape[1].re, m.shape[2].re);
        let w = |x: f64, y: f64| z + y * phi - x * theta;
        let wmax = [(x0, y0), (x0, y1), (x1, y0), (x1, y1)]
            .iter()
            .fold(0.0_f64, |acc, &(x, y)| acc.max(w(x, y).abs()))
            .max(1e-12);
        let caption = format!(
            "{:.2} Hz, ζ = {:.2}, dominant {} ({:.0} % of the kinetic energy)",
            m.freq_hz,
            m.damping_ratio,
            names[m.dominant_dof.min(2)],
            100.0 * m.dominant_share
        );
        let mut chart = top_view(panel, car, &caption, 0)?;
        let (nx, ny) = (48, 18);
        chart.draw_series((0..nx).flat_map(|i| {
            (0..ny).map(move |j| {
                let xa = x0 + (x1 - x0) * i as f64 / nx as f64;
                let xb = x0 + (x1 - x0) * (i + 1) as f64 / nx as f64;
                let ya = y0 + (y1 - y0) * j as f64 / ny as f64;
                let yb = y0 + (y1 - y0) * (j + 1) as f64 / ny as f64;
                let t = w(0.5 * (xa + xb), 0.5 * (ya + yb)) / wmax;
                Rectangle::new([(xa, ya), (xb, yb)], diverging(t).filled())
            })
        }))?;
        draw_car(&mut chart, car)?;
        draw_pack(
            &mut chart,
            car,
            (case.case.e_m, case.case.f_m),
            RGBColor(60, 60, 60),
        )?;
        // Nodal line w = 0, clipped to the body outline.
        let mut pts = Vec::new();
        if theta.abs() > 1e-12 {
            for k in 0..=200 {
                let y = y0 + (y1 - y0) * k as f64 / 200.0;
                let x = (z + y * phi) / theta;
                if (x0..=x1).contains(&x) {
                    pts.push((x, y));
                }
            }
        } else if phi.abs() > 1e-12 {
            let y = -z / phi;
            if (y0..=y1).contains(&y) {
                pts = vec![(x0, y), (x1, y)];
            }
        }
        if pts.len() >= 2 {
            chart.draw_series(DashedLineSeries::new(pts, 10, 6, BLACK.stroke_width(2)))?;
        }
    }
    // Colour key.
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(80)
        .margin_bottom(80)
        .margin_right(10)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, -1.0..1.0)?;
    cb.draw_series((0..40).map(|i| {
        let a = -1.0 + 2.0 * i as f64 / 40.0;
        Rectangle::new([(0.0, a), (1.0, a + 0.05)], diverging(a + 0.025).filled())
    }))?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc("Vertical displacement (normalised)")
        .label_style(font(15.0))
        .axis_desc_style(font(16.0))
        .y_label_formatter(&|v| fmt_tick(*v))
        .draw()?;
    Ok(())
}
