//! Figures of a design-space map, drawn from plain arrays: a heat map per index set and per
//! headline quantity over the battery positions (with contours, the car, the study's cases and
//! the optimum), the tornado of the largest elasticities, and the rank stability of the cases.

use super::car::{draw_car, top_view};
use super::common::*;
use super::spectra::viridis;
use super::DrawResult;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use rayon::prelude::*;
use ridespec::model::FullCar;

/// The headline quantities a map draws besides its indices: heave, roll and pitch.
pub use super::common::BODY as HEADLINE;

/// One heat map over the battery positions.
pub struct HeatMap {
    /// File stem under `figures/`.
    pub id: String,
    /// Figure title.
    pub title: String,
    /// Colour bar label, with the display unit.
    pub label: String,
    /// Display scale from the SI values.
    pub scale: f64,
    /// Grid x positions, m (ascending).
    pub e_m: Vec<f64>,
    /// Grid y positions, m (ascending).
    pub f_m: Vec<f64>,
    /// `[i_e][i_f]` SI values; NaN for cells outside the footprint.
    pub values: Vec<Vec<f64>>,
    /// The polygon footprint, if one masks the grid.
    pub footprint: Option<Vec<[f64; 2]>>,
    /// The optimum (continuous if known, else the best cell), m.
    pub optimum: Option<(f64, f64)>,
}

/// One bar of the tornado: a label and its elasticity (dimensionless).
pub struct Elasticity {
    /// "`heave_m` / spring FR", say.
    pub label: String,
    /// (p / RMS)·∂RMS/∂p.
    pub value: f64,
}

/// The rank stability of one case: the fraction of perturbations of each family under which it
/// keeps its rank.
pub struct Stability {
    /// Case number and name.
    pub label: String,
    /// `[family]` fraction in [0, 1].
    pub kept: Vec<f64>,
}

/// What the map figures are drawn from.
pub struct MapFigures<'a> {
    /// The vehicle (outline, axles, wheels).
    pub car: &'a FullCar,
    /// The study's cases: number, e, f.
    pub cases: Vec<(usize, f64, f64)>,
    /// The heat maps.
    pub maps: Vec<HeatMap>,
    /// Elasticities (every one; the figure keeps the ten largest in magnitude).
    pub elasticities: Vec<Elasticity>,
    /// Which quantity and where the elasticities are, for the caption.
    pub elasticity_title: String,
    /// The perturbation families' names and each case's stability.
    pub families: Vec<String>,
    /// Per index set: its name and, per case, the stability of its rank.
    pub stability: Vec<(String, Vec<Stability>)>,
}

/// One rendered map figure.
pub struct RenderedMap {
    /// File stem.
    pub id: String,
    /// Title, for the report.
    pub title: String,
    /// The SVG.
    pub svg: String,
    /// The PNG, when asked for.
    pub png: Option<Vec<u8>>,
}

enum Which<'a> {
    Heat(&'a HeatMap),
    Tornado,
    Stability,
}

/// Renders every figure, in parallel: each heat map, then the tornado and the rank stability
/// when there is something to draw.
pub fn render_all(input: &MapFigures, png: bool) -> Result<Vec<RenderedMap>, String> {
    register_font();
    let shown: Vec<HeatMap> = input.maps.iter().map(|m| thinned(m, MAX_SHOWN)).collect();
    let mut jobs: Vec<(String, String, Which)> = shown
        .iter()
        .map(|m| (m.id.clone(), m.title.clone(), Which::Heat(m)))
        .collect();
    if !input.elasticities.is_empty() {
        jobs.push((
            "tornado".into(),
            format!("The ten largest elasticities, {}", input.elasticity_title),
            Which::Tornado,
        ));
    }
    if !input.stability.is_empty() && !input.families.is_empty() {
        jobs.push((
            "rank_stability".into(),
            "Rank stability of the cases under perturbation".into(),
            Which::Stability,
        ));
    }
    jobs.par_iter()
        .map(|(id, title, which)| render(id, title, which, input, png))
        .collect()
}

/// The most grid lines a heat map draws per axis: a finer map is shown at every s-th line
/// (the figure has fewer pixels than such a grid has cells), so a figure's size and memory do
/// not grow with the map; `map.csv` keeps every cell.
const MAX_SHOWN: usize = 250;

/// `m` with every s-th grid line per axis, s the smallest step that leaves at most `max`
/// lines; the last line is always kept, so the figure spans the whole grid.
fn thinned(m: &HeatMap, max: usize) -> HeatMap {
    let pick = |n: usize| -> Vec<usize> {
        let step = n.div_ceil(max.max(1)).max(1);
        let mut idx: Vec<usize> = (0..n).step_by(step).collect();
        if n > 0 && idx.last() != Some(&(n - 1)) {
            idx.push(n - 1);
        }
        idx
    };
    let (ie, jf) = (pick(m.e_m.len()), pick(m.f_m.len()));
    HeatMap {
        id: m.id.clone(),
        title: m.title.clone(),
        label: m.label.clone(),
        scale: m.scale,
        e_m: ie.iter().map(|&i| m.e_m[i]).collect(),
        f_m: jf.iter().map(|&j| m.f_m[j]).collect(),
        values: ie
            .iter()
            .map(|&i| jf.iter().map(|&j| m.values[i][j]).collect())
            .collect(),
        footprint: m.footprint.clone(),
        optimum: m.optimum,
    }
}

fn size(which: &Which, input: &MapFigures) -> (u32, u32) {
    match which {
        Which::Heat(_) => (1200, 780),
        Which::Tornado => (1200, 700),
        Which::Stability => stability_size(&input.stability),
    }
}

fn draw<DB: DrawingBackend>(
    which: &Which,
    input: &MapFigures,
    root: &DrawingArea<DB, Shift>,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    match which {
        Which::Heat(m) => heat_map(m, input, root),
        Which::Tornado => tornado(input, root),
        Which::Stability => stability(input, root),
    }
}

fn render(
    id: &str,
    title: &str,
    which: &Which,
    input: &MapFigures,
    png: bool,
) -> Result<RenderedMap, String> {
    let size = size(which, input);
    let fail = |e: Box<dyn std::error::Error>| format!("figure {id}: {e}");
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw(which, input, &root).map_err(fail)?;
        root.present().map_err(|e| fail(e.into()))?;
    }
    super::finish_svg(&mut svg);
    let png = if png {
        let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
            draw(which, input, &root).map_err(fail)?;
            root.present().map_err(|e| fail(e.into()))?;
        }
        Some(encode_png(&rgb, size).map_err(|e| fail(e.into()))?)
    } else {
        None
    };
    Ok(RenderedMap {
        id: id.to_string(),
        title: title.to_string(),
        svg,
        png,
    })
}

/// Cell edges around ascending centres: midpoints inside, half a spacing beyond the ends.
fn edges(c: &[f64]) -> Vec<f64> {
    let n = c.len();
    if n == 1 {
        return vec![c[0] - 0.025, c[0] + 0.025];
    }
    (0..=n)
        .map(|k| match k {
            0 => c[0] - 0.5 * (c[1] - c[0]),
            k if k == n => c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]),
            k => 0.5 * (c[k - 1] + c[k]),
        })
        .collect()
}

/// Contour segments of `v` (`[i][j]` at `(x[i], y[j])`) at `level`, by marching squares with
/// linear interpolation along cell edges; cells with a NaN corner are skipped, and a saddle is
/// resolved by the mean of its corners.
pub fn contour_segments(x: &[f64], y: &[f64], v: &[Vec<f64>], level: f64) -> Vec<[(f64, f64); 2]> {
    let mut out = Vec::new();
    if x.len() < 2 || y.len() < 2 {
        return out;
    }
    for i in 0..x.len() - 1 {
        for j in 0..y.len() - 1 {
            // Corners counter-clockwise from (i, j).
            let p = [
                (x[i], y[j], v[i][j]),
                (x[i + 1], y[j], v[i + 1][j]),
                (x[i + 1], y[j + 1], v[i + 1][j + 1]),
                (x[i], y[j + 1], v[i][j + 1]),
            ];
            if p.iter().any(|c| !c.2.is_finite()) {
                continue;
            }
            let above: Vec<bool> = p.iter().map(|c| c.2 >= level).collect();
            // The crossing on edge k (from corner k to k + 1).
            let cross = |k: usize| {
                let (a, b) = (p[k], p[(k + 1) % 4]);
                let t = if b.2 != a.2 {
                    ((level - a.2) / (b.2 - a.2)).clamp(0.0, 1.0)
                } else {
                    0.5
                };
                (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
            };
            let crossed: Vec<usize> = (0..4).filter(|&k| above[k] != above[(k + 1) % 4]).collect();
            match crossed.len() {
                2 => out.push([cross(crossed[0]), cross(crossed[1])]),
                4 => {
                    let centre_above = p.iter().map(|c| c.2).sum::<f64>() / 4.0 >= level;
                    // Pair each crossing with its neighbour around the corner that differs
                    // from the centre.
                    if above[0] == centre_above {
                        out.push([cross(0), cross(1)]);
                        out.push([cross(2), cross(3)]);
                    } else {
                        out.push([cross(3), cross(0)]);
                        out.push([cross(1), cross(2)]);
                    }
                }
                _ => {}
            }
        }
    }
    out
}

/// Round tick values spanning `[lo, hi]`, about `n` of them.
fn nice_levels(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if !lo.is_finite() || !hi.is_finite() || hi <= lo {
        return Vec::new();
    }
    let raw = (hi - lo) / n as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() * step;
    (0..)
        .map(|k| first + k as f64 * step)
        .take_while(|l| *l < hi)
        .filter(|l| *l > lo)
        .collect()
}

fn heat_map<DB: DrawingBackend>(
    m: &HeatMap,
    input: &MapFigures,
    root: &DrawingArea<DB, Shift>,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let root = root.titled(&m.title, title_font())?;
    let (w, _) = root.dim_in_pixel();
    let (panel, bar) = root.split_horizontally(w as i32 - 170);
    let shown: Vec<Vec<f64>> = m
        .values
        .iter()
        .map(|r| r.iter().map(|x| x * m.scale).collect())
        .collect();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &x in shown.iter().flatten().filter(|x| x.is_finite()) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if !lo.is_finite() {
        (lo, hi) = (0.0, 1.0);
    }
    if hi <= lo {
        hi = lo + lo.abs().max(1e-12) * 1e-3;
    }
    let shade = |x: f64| viridis((x - lo) / (hi - lo));
    let mut chart = top_view(
        &panel,
        input.car,
        "lighter is more vibration; black lines: contours; white discs: the study's cases; ★ optimum",
        0,
    )?;
    let (ee, fe) = (edges(&m.e_m), edges(&m.f_m));
    chart.draw_series(shown.iter().enumerate().flat_map(|(i, row)| {
        let (ee, fe) = (&ee, &fe);
        row.iter()
            .enumerate()
            .filter(|(_, x)| x.is_finite())
            .map(move |(j, &x)| {
                Rectangle::new([(ee[i], fe[j]), (ee[i + 1], fe[j + 1])], shade(x).filled())
            })
    }))?;
    for level in nice_levels(lo, hi, 8) {
        let segs = contour_segments(&m.e_m, &m.f_m, &shown, level);
        chart.draw_series(
            segs.into_iter()
                .map(|s| PathElement::new(s.to_vec(), BLACK.mix(0.55).stroke_width(1))),
        )?;
    }
    if let Some(poly) = &m.footprint {
        let mut pts: Vec<(f64, f64)> = poly.iter().map(|p| (p[0], p[1])).collect();
        if let Some(&first) = pts.first() {
            pts.push(first);
        }
        chart.draw_series(std::iter::once(PathElement::new(
            pts,
            RGBColor(200, 30, 30).stroke_width(2),
        )))?;
    }
    draw_car(&mut chart, input.car)?;
    let centre = Pos::new(HPos::Center, VPos::Center);
    for &(n, e, f) in &input.cases {
        chart.draw_series(std::iter::once(Circle::new((e, f), 13, WHITE.filled())))?;
        chart.draw_series(std::iter::once(Circle::new(
            (e, f),
            13,
            BLACK.stroke_width(1),
        )))?;
        chart.draw_series(std::iter::once(Text::new(
            n.to_string(),
            (e, f),
            font(17.0).color(&BLACK).pos(centre),
        )))?;
    }
    if let Some((e, f)) = m.optimum {
        chart.draw_series(std::iter::once(Text::new(
            "★",
            (e, f),
            font(34.0).color(&RGBColor(230, 30, 30)).pos(centre),
        )))?;
    }
    // The colour bar.
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(70)
        .margin_bottom(90)
        .margin_right(14)
        .y_label_area_size(90)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    cb.draw_series((0..80).map(|i| {
        let a = lo + (hi - lo) * i as f64 / 80.0;
        let b = lo + (hi - lo) * (i + 1) as f64 / 80.0;
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            viridis((i as f64 + 0.5) / 80.0).filled(),
        )
    }))?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(m.label.clone())
        .label_style(font(15.0))
        .axis_desc_style(font(17.0))
        .y_label_formatter(&|x| fmt_tick(*x))
        .draw()?;
    Ok(())
}

fn tornado<DB: DrawingBackend>(input: &MapFigures, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let mut bars: Vec<&Elasticity> = input
        .elasticities
        .iter()
        .filter(|e| e.value.is_finite())
        .collect();
    bars.sort_by(|a, b| b.value.abs().total_cmp(&a.value.abs()));
    bars.truncate(10);
    let root = root.titled(
        &format!("The ten largest elasticities, {}", input.elasticity_title),
        title_font(),
    )?;
    let span = bars
        .iter()
        .map(|e| e.value.abs())
        .fold(0.0_f64, f64::max)
        .max(1e-12)
        * 1.15;
    let n = bars.len().max(1);
    let mut chart = ChartBuilder::on(&root)
        .margin(14)
        .margin_right(30)
        .caption(
            "elasticity (p / I)·∂I/∂p: % change of the index per % change of the parameter",
            label_font(),
        )
        .x_label_area_size(54)
        .y_label_area_size(20)
        .build_cartesian_2d(-span..span, 0.0..n as f64)?;
    let labels: Vec<String> = bars.iter().map(|e| e.label.clone()).collect();
    chart
        .configure_mesh()
        .disable_y_mesh()
        .x_desc("elasticity (–)")
        .label_style(tick_font())
        .axis_desc_style(label_font())
        .x_label_formatter(&|v| fmt_tick(*v))
        .y_labels(0)
        .draw()?;
    for (k, e) in bars.iter().enumerate() {
        let y = (n - 1 - k) as f64;
        let c = if e.value >= 0.0 { colour(3) } else { colour(0) };
        chart.draw_series(std::iter::once(Rectangle::new(
            [(0.0, y + 0.15), (e.value, y + 0.85)],
            c.filled(),
        )))?;
        let (x, pos) = if e.value >= 0.0 {
            (-span * 0.02, Pos::new(HPos::Right, VPos::Center))
        } else {
            (span * 0.02, Pos::new(HPos::Left, VPos::Center))
        };
        chart.draw_series(std::iter::once(Text::new(
            format!("{}  {:+.3}", labels[k], e.value),
            (x, y + 0.5),
            font(17.0).pos(pos),
        )))?;
    }
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(0.0, 0.0), (0.0, n as f64)],
        BLACK.stroke_width(1),
    )))?;
    Ok(())
}

fn stability<DB: DrawingBackend>(input: &MapFigures, root: &DrawingArea<DB, Shift>) -> DrawResult
where
    DB::ErrorType: 'static,
{
    rank_stability(root, &input.families, &input.stability)
}

/// The perturbation families of [`ridespec::study::RankStability`], as the figure names them.
pub fn stability_families(stability: &ridespec::study::RankStability) -> Vec<String> {
    vec![
        "leave one case out".into(),
        "band lower edge".into(),
        "road class".into(),
        format!("vehicle ±{:.0} %", 100.0 * stability.options.spread),
    ]
}

/// Every index set's per-case stability of the paper's min–max rank, labelled `case N name`
/// (with `~ ` before a rank that is not stable).
pub fn stability_sets(
    stability: &ridespec::study::RankStability,
    cases: &[ridespec::study::Case],
) -> Vec<(String, Vec<Stability>)> {
    stability
        .sets
        .iter()
        .map(|set| {
            let rows = set
                .min_max
                .iter()
                .zip(cases)
                .enumerate()
                .map(|(i, (cs, case))| Stability {
                    label: format!(
                        "{}case {} {}",
                        if cs.stable { "" } else { "~ " },
                        i + 1,
                        case.name
                    ),
                    kept: vec![cs.leave_one_out, cs.band_edge, cs.road_class, cs.vehicle],
                })
                .collect();
            (set.set.clone(), rows)
        })
        .collect()
}

/// The pixel size of [`rank_stability`] for these sets: a row of bars per case and set.
pub fn stability_size(sets: &[(String, Vec<Stability>)]) -> (u32, u32) {
    let rows: u32 = sets.iter().map(|(_, s)| 90 + 46 * s.len() as u32).sum();
    (1200, (150 + rows).max(500))
}

/// Rank stability, one panel per index set (letters (a), (b), … in set order): per case a
/// group of bars, one per perturbation family, the fraction under which the case keeps its
/// rank. `~` before a case marks a rank that is not stable.
pub fn rank_stability<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    families: &[String],
    sets: &[(String, Vec<Stability>)],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let root = root.titled(
        "Rank stability: how often each case keeps its rank",
        title_font(),
    )?;
    let (w, _) = root.dim_in_pixel();
    let (panels, legend) = root.split_horizontally(w as i32 - 300);
    let nf = families.len().max(1);
    let heights: Vec<u32> = sets.iter().map(|(_, s)| 90 + 46 * s.len() as u32).collect();
    let total: u32 = heights.iter().sum::<u32>().max(1);
    let ph = panels.dim_in_pixel().1;
    let mut rest = panels;
    for (p, ((set, cases), hgt)) in sets.iter().zip(&heights).enumerate() {
        let cut = (u64::from(*hgt) * u64::from(ph) / u64::from(total)) as i32;
        let (panel, below) = if p + 1 < sets.len() {
            rest.split_vertically(cut)
        } else {
            let h = rest.dim_in_pixel().1 as i32;
            rest.split_vertically(h)
        };
        rest = below;
        let n = cases.len();
        let mut chart = ChartBuilder::on(&panel)
            .margin(14)
            .caption(
                format!(
                    "({}) index {set}: fraction of perturbations keeping the rank",
                    (b'a' + (p % 26) as u8) as char
                ),
                label_font(),
            )
            .x_label_area_size(54)
            .y_label_area_size(340)
            .build_cartesian_2d(0.0..1.0, 0.0..n.max(1) as f64)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .x_desc("fraction keeping the rank")
            .label_style(tick_font())
            .axis_desc_style(label_font())
            .x_label_formatter(&|v| fmt_tick(*v))
            .y_labels(0)
            .draw()?;
        let h = 0.8 / nf as f64;
        for (k, s) in cases.iter().enumerate() {
            let y0 = (n - 1 - k) as f64 + 0.1;
            for (j, &x) in s.kept.iter().enumerate().take(nf) {
                let y = y0 + h * j as f64;
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(0.0, y), (x.clamp(0.0, 1.0), y + h * 0.9)],
                    colour(j).filled(),
                )))?;
            }
            chart.draw_series(std::iter::once(Text::new(
                s.label.clone(),
                (-0.015, y0 + 0.4),
                font(17.0).pos(Pos::new(HPos::Right, VPos::Center)),
            )))?;
        }
    }
    let entries: Vec<(String, RGBColor)> = families
        .iter()
        .enumerate()
        .map(|(j, f)| (f.clone(), colour(j)))
        .collect();
    side_legend(&legend, "perturbation", &entries)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contours_of_a_plane_are_straight_lines_at_the_level() {
        // v = x + 2y: the level-1 contour is x + 2y = 1 wherever it crosses the grid.
        let x: Vec<f64> = (0..6).map(|i| i as f64 * 0.2).collect();
        let y: Vec<f64> = (0..4).map(|j| j as f64 * 0.25).collect();
        let v: Vec<Vec<f64>> = x
            .iter()
            .map(|&a| y.iter().map(|&b| a + 2.0 * b).collect())
            .collect();
        let segs = contour_segments(&x, &y, &v, 1.0);
        assert!(!segs.is_empty());
        for s in segs {
            for (a, b) in s {
                assert!((a + 2.0 * b - 1.0).abs() < 1e-12);
            }
        }
    }

    /// A map finer than the figure shows every s-th line and both ends, each shown cell with
    /// its own value; a coarse map is shown whole.
    #[test]
    fn fine_maps_are_shown_at_every_sth_line() {
        let grid = |n: usize| -> Vec<f64> { (0..n).map(|i| i as f64).collect() };
        let map = |ne: usize, nf: usize| HeatMap {
            id: "m".into(),
            title: "t".into(),
            label: "l".into(),
            scale: 1.0,
            e_m: grid(ne),
            f_m: grid(nf),
            values: (0..ne)
                .map(|i| (0..nf).map(|j| (1000 * i + j) as f64).collect())
                .collect(),
            footprint: None,
            optimum: None,
        };
        let fine = map(1210, 61);
        let shown = thinned(&fine, 250);
        assert!(
            shown.e_m.len() <= 251 && shown.e_m.len() >= 200,
            "{}",
            shown.e_m.len()
        );
        assert_eq!(shown.f_m, fine.f_m);
        assert_eq!((shown.e_m[0], *shown.e_m.last().unwrap()), (0.0, 1209.0));
        for (i, &e) in shown.e_m.iter().enumerate() {
            for (j, &f) in shown.f_m.iter().enumerate() {
                assert_eq!(shown.values[i][j], 1000.0 * e + f);
            }
        }
        let coarse = map(121, 61);
        assert_eq!(thinned(&coarse, 250).values, coarse.values);
    }

    #[test]
    fn masked_cells_draw_no_contour() {
        let x = vec![0.0, 1.0];
        let y = vec![0.0, 1.0];
        let v = vec![vec![0.0, f64::NAN], vec![2.0, 2.0]];
        assert!(contour_segments(&x, &y, &v, 1.0).is_empty());
    }

    #[test]
    fn levels_are_round_and_inside() {
        let l = nice_levels(0.13, 0.97, 8);
        assert_eq!(l.first().copied(), Some(0.2));
        assert!(l.iter().all(|&v| v > 0.13 && v < 0.97));
        assert!(nice_levels(1.0, 1.0, 8).is_empty());
    }
}
