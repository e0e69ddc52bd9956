//! Figures of `ridespec simulate`: the main time histories, and (along a speed profile) the
//! running RMS next to the quasi-stationary spectral estimate, against time and speed.
//!
//! Nothing here holds a history. [`Histories`] keeps a min/max envelope of a fixed number of
//! time buckets (one per pixel column or so), filled while the run streams, so every peak is
//! drawn and the SVG has a bounded number of points however long the run. [`RunningSeries`]
//! keeps at most [`MAX_RUNNING_POINTS`] window rows, halving its resolution when full (the
//! running RMS is smooth over a window, so the subsample loses nothing visible).

use super::common::*;
use super::DrawResult;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Time buckets of the history envelope: each holds its minimum and maximum, so a series has
/// at most twice this many points.
pub const BUCKETS: usize = 1000;

/// Most window rows kept for the running-RMS figures.
pub const MAX_RUNNING_POINTS: usize = 2000;

/// File stems under `figures/`, every one `simulate` can write.
pub const ALL_IDS: [&str; 3] = ["histories", "running_rms_time", "running_rms_speed"];

/// Where a plotted channel comes from in each sample.
#[derive(Clone, Copy)]
enum Source {
    Output(usize),
    Input(usize),
}

/// A panel of the history figure: caption, y-axis label (with unit), display scale from SI and
/// the series (column name, legend label).
struct PanelSpec {
    caption: &'static str,
    y_desc: &'static str,
    scale: f64,
    series: &'static [(&'static str, &'static str)],
}

// After the full car's corners, the half car's axles and the quarter car's one corner
// (docs/models.md); a model has the names of one of them.
const CORNERS_TRAVEL: [(&str, &str); 7] = [
    ("suspension_travel_fr_m", "front right"),
    ("suspension_travel_fl_m", "front left"),
    ("suspension_travel_rr_m", "rear right"),
    ("suspension_travel_rl_m", "rear left"),
    ("suspension_travel_f_m", "front"),
    ("suspension_travel_r_m", "rear"),
    ("suspension_travel_m", "suspension"),
];
const CORNERS_FORCE: [(&str, &str); 7] = [
    ("tyre_force_fr_n", "front right"),
    ("tyre_force_fl_n", "front left"),
    ("tyre_force_rr_n", "rear right"),
    ("tyre_force_rl_n", "rear left"),
    ("tyre_force_f_n", "front"),
    ("tyre_force_r_n", "rear"),
    ("tyre_force_n", "tyre"),
];
const CORNERS_ROAD: [(&str, &str); 7] = [
    ("u_fr_m", "front right"),
    ("u_fl_m", "front left"),
    ("u_rr_m", "rear right"),
    ("u_rl_m", "rear left"),
    ("u_f_m", "front"),
    ("u_r_m", "rear"),
    ("u_m", "road"),
];

const PANELS: [PanelSpec; 6] = [
    PanelSpec {
        caption: "(a) body heave",
        y_desc: "Heave (mm)",
        scale: 1e3,
        // The full car's and half car's heave, a general model's body `body`, the quarter car.
        series: &[
            ("heave_m", "heave"),
            ("body_heave_m", "heave"),
            ("body_m", "body"),
        ],
    },
    PanelSpec {
        caption: "(b) body roll and pitch",
        y_desc: "Angle (deg)",
        scale: DEG,
        series: &[
            ("roll_rad", "roll"),
            ("pitch_rad", "pitch"),
            ("body_roll_rad", "roll"),
            ("body_pitch_rad", "pitch"),
        ],
    },
    PanelSpec {
        caption: "(c) seat and battery vertical acceleration",
        y_desc: "Acceleration (m/s²)",
        scale: 1.0,
        series: &[("seat_acc_m_s2", "seat"), ("battery_acc_m_s2", "battery")],
    },
    PanelSpec {
        caption: "(d) suspension travel",
        y_desc: "Travel (mm)",
        scale: 1e3,
        series: &CORNERS_TRAVEL,
    },
    PanelSpec {
        caption: "(e) dynamic tyre force",
        y_desc: "Force (N)",
        scale: 1.0,
        series: &CORNERS_FORCE,
    },
    PanelSpec {
        caption: "(f) road elevation under each tyre",
        y_desc: "Elevation (mm)",
        scale: 1e3,
        series: &CORNERS_ROAD,
    },
];

/// One bucket of one channel: the extreme samples and their times.
#[derive(Clone, Copy)]
struct Bucket {
    n: u32,
    t_min: f64,
    y_min: f64,
    t_max: f64,
    y_max: f64,
}

const EMPTY: Bucket = Bucket {
    n: 0,
    t_min: 0.0,
    y_min: f64::INFINITY,
    t_max: 0.0,
    y_max: f64::NEG_INFINITY,
};

/// Longest zoom window of the history figure, s.
pub const ZOOM_S: f64 = 4.0;

/// Most samples a channel keeps in the zoom window (halving its resolution when full).
pub const MAX_ZOOM_POINTS: usize = 1500;

/// The min/max envelope of the plotted histories, filled sample by sample, with each
/// channel's mean square over the whole run and its samples in a short zoom window in the
/// middle of the run (where the envelope of a long run is a band, the window shows the wave).
pub struct Histories {
    duration_s: f64,
    /// `(panel, series in panel, source)` of each channel.
    channels: Vec<(usize, usize, Source)>,
    /// `[channel * BUCKETS + bucket]`.
    buckets: Vec<Bucket>,
    /// Per channel: Σ y² and the number of samples.
    sum_sq: Vec<(f64, u64)>,
    /// The zoom window, s.
    zoom: (f64, f64),
    /// Per channel the samples in the zoom window, every `zoom_stride`-th.
    zoomed: Vec<Vec<(f64, f64)>>,
    zoom_stride: u64,
    zoom_seen: u64,
}

impl Histories {
    /// An empty envelope over `0..=duration_s` for the channels found among `outputs` (the
    /// catalogue names) and `inputs` (the `u_*_m` names); missing names are left out.
    pub fn new(duration_s: f64, outputs: &[String], inputs: &[String]) -> Self {
        let mut channels = Vec::new();
        for (p, spec) in PANELS.iter().enumerate() {
            for (s, (name, _)) in spec.series.iter().enumerate() {
                let src = if let Some(i) = outputs.iter().position(|n| n == name) {
                    Source::Output(i)
                } else if let Some(i) = inputs.iter().position(|n| n == name) {
                    Source::Input(i)
                } else {
                    continue;
                };
                channels.push((p, s, src));
            }
        }
        let d = duration_s.max(f64::MIN_POSITIVE);
        let half = 0.5 * ZOOM_S.min(d);
        let n = channels.len();
        Histories {
            duration_s: d,
            buckets: vec![EMPTY; n * BUCKETS],
            channels,
            sum_sq: vec![(0.0, 0); n],
            zoom: (0.5 * d - half, 0.5 * d + half),
            zoomed: vec![Vec::new(); n],
            zoom_stride: 1,
            zoom_seen: 0,
        }
    }

    /// The RMS of channel `c` over every sample pushed, in SI units.
    fn rms(&self, c: usize) -> f64 {
        let (s, n) = self.sum_sq[c];
        if n == 0 {
            f64::NAN
        } else {
            (s / n as f64).sqrt()
        }
    }

    /// Adds one sample.
    pub fn push(&mut self, t: f64, outputs: &[f64], inputs: &[f64]) {
        let b = ((t / self.duration_s * BUCKETS as f64) as usize).min(BUCKETS - 1);
        let in_zoom = t >= self.zoom.0 && t <= self.zoom.1;
        let keep = in_zoom && self.zoom_seen.is_multiple_of(self.zoom_stride);
        if in_zoom {
            self.zoom_seen += 1;
        }
        for (c, &(_, _, src)) in self.channels.iter().enumerate() {
            let y = match src {
                Source::Output(i) => outputs[i],
                Source::Input(i) => inputs[i],
            };
            let acc = &mut self.sum_sq[c];
            acc.0 += y * y;
            acc.1 += 1;
            if keep {
                self.zoomed[c].push((t, y));
            }
            let k = &mut self.buckets[c * BUCKETS + b];
            k.n += 1;
            if y < k.y_min {
                k.y_min = y;
                k.t_min = t;
            }
            if y > k.y_max {
                k.y_max = y;
                k.t_max = t;
            }
        }
        if keep
            && self
                .zoomed
                .first()
                .is_some_and(|z| z.len() >= MAX_ZOOM_POINTS)
        {
            for z in &mut self.zoomed {
                let mut j = 0;
                z.retain(|_| {
                    j += 1;
                    j % 2 == 1
                });
            }
            self.zoom_stride *= 2;
        }
    }

    /// The envelope of channel `c` as a polyline in time order, scaled for display.
    fn points(&self, c: usize, scale: f64) -> Vec<(f64, f64)> {
        let mut out = Vec::with_capacity(2 * BUCKETS);
        for k in &self.buckets[c * BUCKETS..(c + 1) * BUCKETS] {
            if k.n == 0 {
                continue;
            }
            let (a, b) = ((k.t_min, k.y_min), (k.t_max, k.y_max));
            let (first, second) = if a.0 <= b.0 { (a, b) } else { (b, a) };
            out.push((first.0, scale * first.1));
            if k.n > 1 {
                out.push((second.0, scale * second.1));
            }
        }
        out
    }
}

/// The quantities of the running-RMS figures: column name, axis label (with unit) and
/// display scale from SI.
const RUNNING: [(&str, &str, f64); 9] = [
    ("seat_acc_m_s2", "Seat acc. RMS (m/s²)", 1.0),
    ("battery_acc_m_s2", "Battery acc. RMS (m/s²)", 1.0),
    ("heave_m", "Heave RMS (mm)", 1e3),
    ("pitch_rad", "Pitch RMS (deg)", DEG),
    ("tyre_force_fl_n", "Tyre force FL RMS (N)", 1.0),
    ("suspension_travel_fl_m", "Susp. travel FL RMS (mm)", 1e3),
    // The half car's and the quarter car's (docs/models.md).
    ("tyre_force_f_n", "Tyre force front RMS (N)", 1.0),
    ("body_acc_m_s2", "Body acc. RMS (m/s²)", 1.0),
    ("tyre_force_n", "Tyre force RMS (N)", 1.0),
];

/// Window rows of the running RMS and its quasi-stationary estimate, for the plotted
/// quantities, subsampled to at most [`MAX_RUNNING_POINTS`] rows.
pub struct RunningSeries {
    /// `(RUNNING index, catalogue index)`.
    cols: Vec<(usize, usize)>,
    window_s: f64,
    /// Per row: time, speed, then per column running RMS and estimate (NaN where none).
    rows: Vec<Vec<f64>>,
    stride: u64,
    seen: u64,
}

impl RunningSeries {
    /// An empty set of rows for the plotted quantities found among `outputs`.
    pub fn new(window_s: f64, outputs: &[String]) -> Self {
        let cols = RUNNING
            .iter()
            .enumerate()
            .filter_map(|(k, (name, _, _))| outputs.iter().position(|n| n == name).map(|i| (k, i)))
            .collect();
        RunningSeries {
            cols,
            window_s,
            rows: Vec::new(),
            stride: 1,
            seen: 0,
        }
    }

    /// Adds one window: centre time and speed, every quantity's running RMS and, where there
    /// is one, its quasi-stationary estimate.
    pub fn push(&mut self, t: f64, v: f64, rms: &[f64], qs: Option<&[f64]>) {
        let k = self.seen;
        self.seen += 1;
        if !k.is_multiple_of(self.stride) {
            return;
        }
        let mut row = Vec::with_capacity(2 + 2 * self.cols.len());
        row.push(t);
        row.push(v);
        for &(_, i) in &self.cols {
            row.push(rms[i]);
            row.push(qs.map_or(f64::NAN, |q| q[i]));
        }
        self.rows.push(row);
        if self.rows.len() >= MAX_RUNNING_POINTS {
            let mut j = 0;
            self.rows.retain(|_| {
                j += 1;
                j % 2 == 1
            });
            self.stride *= 2;
        }
    }

    fn has_estimate(&self) -> bool {
        self.rows
            .iter()
            .any(|r| r.iter().skip(3).step_by(2).any(|v| v.is_finite()))
    }
}

/// What the figures are drawn from.
pub struct SimInput<'a> {
    /// Run description for the titles ("class B road, 20 m/s, 60 s").
    pub what: String,
    pub histories: &'a Histories,
    pub running: Option<&'a RunningSeries>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Fig {
    Histories,
    RunningTime,
    RunningSpeed,
}

impl Fig {
    fn id(self) -> &'static str {
        match self {
            Fig::Histories => ALL_IDS[0],
            Fig::RunningTime => ALL_IDS[1],
            Fig::RunningSpeed => ALL_IDS[2],
        }
    }

    fn size(self) -> (u32, u32) {
        match self {
            Fig::Histories => (1600, 2000),
            Fig::RunningTime | Fig::RunningSpeed => (1400, 1350),
        }
    }
}

/// Draws the figures this run supports and returns `(file name, bytes)` for each file
/// `formats` asks for.
pub fn render_all(
    input: &SimInput,
    formats: super::Formats,
) -> Result<Vec<(String, Vec<u8>)>, String> {
    use rayon::prelude::*;
    super::common::register_font();
    let mut figs = vec![Fig::Histories];
    if input.running.is_some_and(|r| !r.rows.is_empty()) {
        figs.extend([Fig::RunningTime, Fig::RunningSpeed]);
    }
    let done: Vec<Vec<(String, Vec<u8>)>> = figs
        .par_iter()
        .map(|&f| render(f, input, formats))
        .collect::<Result<_, _>>()?;
    Ok(done.into_iter().flatten().collect())
}

fn render(
    fig: Fig,
    input: &SimInput,
    formats: super::Formats,
) -> Result<Vec<(String, Vec<u8>)>, String> {
    let size = fig.size();
    let fail = |e: Box<dyn std::error::Error>| format!("figure {}: {e}", fig.id());
    let mut out = Vec::new();
    if formats != super::Formats::Png {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            draw(fig, input, &root, false).map_err(fail)?;
            root.present().map_err(|e| fail(e.into()))?;
        }
        // plotters draws a dashed line as one element per dash; in the SVG the estimate is one
        // polyline per series instead, dashed by the viewer (and editable as one line).
        // (The histories use that colour for a corner: only the running-RMS figures are dashed.)
        let mut svg = if fig == Fig::Histories {
            svg
        } else {
            svg.replace(QS_STROKE, &format!("{QS_STROKE} stroke-dasharray=\"10,6\""))
        };
        super::finish_svg(&mut svg);
        out.push((format!("{}.svg", fig.id()), svg.into_bytes()));
    }
    if formats != super::Formats::Svg {
        let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
            draw(fig, input, &root, true).map_err(fail)?;
            root.present().map_err(|e| fail(e.into()))?;
        }
        let png = encode_png(&rgb, size).map_err(|e| fail(e.into()))?;
        out.push((format!("{}.png", fig.id()), png));
    }
    Ok(out)
}

/// `dashes`: draw the dashed lines dash by dash (the bitmap); otherwise solid, in
/// [`QS_COLOUR`], for the SVG to dash.
fn draw<DB: DrawingBackend>(
    fig: Fig,
    input: &SimInput,
    root: &DrawingArea<DB, Shift>,
    dashes: bool,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    match fig {
        Fig::Histories => histories(input, root, !dashes),
        Fig::RunningTime => running(input, root, false, dashes),
        Fig::RunningSpeed => running(input, root, true, dashes),
    }
}

/// Width of the legend column right of each history panel, px.
const LEGEND_W: u32 = 290;

/// `translucent`: overlapping corners drawn translucent (the SVG); the PNG draws them opaque,
/// in the order fr, fl, rr, rl, which keeps it to a palette of flat colours and a small file.
fn histories<DB: DrawingBackend>(
    input: &SimInput,
    root: &DrawingArea<DB, Shift>,
    translucent: bool,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let h = input.histories;
    let title = format!("Time histories: {}", input.what);
    let root = root.margin(8, 0, 0, 0).titled(&title, title_font())?;
    // Panels with no series of this model (a quarter car has no roll or pitch) are left out.
    let mut drawn: Vec<usize> = (0..PANELS.len())
        .filter(|p| h.channels.iter().any(|c| c.0 == *p))
        .collect();
    if drawn.is_empty() {
        drawn = (0..PANELS.len()).collect();
    }
    let areas = root.split_evenly((drawn.len(), 1));
    for (&p, area) in drawn.iter().zip(&areas) {
        let spec = &PANELS[p];
        let (charts, legend_area) = area.split_horizontally(area.dim_in_pixel().0 - LEGEND_W);
        // The whole run on the left, the zoom window on the right.
        let (whole_area, zoom_area) = charts.split_horizontally(charts.dim_in_pixel().0 * 3 / 5);
        let chans: Vec<(usize, usize)> = h
            .channels
            .iter()
            .enumerate()
            .filter(|(_, ch)| ch.0 == p)
            .map(|(c, ch)| (c, ch.1))
            .collect();
        let series: Vec<(usize, Vec<(f64, f64)>)> = chans
            .iter()
            .map(|&(c, s)| (s, h.points(c, spec.scale)))
            .collect();
        let zoomed: Vec<(usize, Vec<(f64, f64)>)> = chans
            .iter()
            .map(|&(c, s)| {
                (
                    s,
                    h.zoomed[c]
                        .iter()
                        .map(|&(t, y)| (t, spec.scale * y))
                        .collect(),
                )
            })
            .collect();
        let yr = lin_range(series.iter().flat_map(|s| s.1.iter().map(|q| q.1)), true);
        let zr = lin_range(zoomed.iter().flat_map(|s| s.1.iter().map(|q| q.1)), true);
        // Over a long run the corners' envelopes overlap almost everywhere: translucent lines
        // let the ones drawn first show through the last.
        let alpha = if spec.series.len() > 1 && translucent {
            0.6
        } else {
            1.0
        };
        let letter = spec.caption.get(..3).unwrap_or("");
        let panels = [
            (
                &whole_area,
                spec.caption.to_string(),
                (0.0, h.duration_s),
                yr,
                &series,
                12,
            ),
            (
                &zoom_area,
                format!(
                    "{letter} zoom, {}–{} s",
                    fmt_tick(h.zoom.0),
                    fmt_tick(h.zoom.1)
                ),
                h.zoom,
                zr,
                &zoomed,
                5,
            ),
        ];
        for (k, (a, caption, xr, yr, data, xl)) in panels.into_iter().enumerate() {
            let mut chart = ChartBuilder::on(a)
                .margin(6)
                .margin_right(16)
                .caption(caption, label_font())
                .x_label_area_size(48)
                .y_label_area_size(if k == 0 { 100 } else { 80 })
                .build_cartesian_2d(xr.0..xr.1.max(xr.0 + 1e-9), yr.0..yr.1)?;
            chart
                .configure_mesh()
                .x_desc("Time (s)")
                .y_desc(if k == 0 { spec.y_desc } else { "" })
                .x_labels(xl)
                .y_labels(6)
                .x_label_formatter(&|v| fmt_tick(*v))
                .y_label_formatter(&|v| fmt_tick(*v))
                .label_style(tick_font())
                .axis_desc_style(label_font())
                .light_line_style(RGBColor(235, 235, 235))
                .draw()?;
            for (s, pts) in data.iter() {
                if pts.len() < 2 {
                    continue;
                }
                let c = colour(*s);
                let width = if k == 0 { 1 } else { 2 };
                chart.draw_series(LineSeries::new(
                    pts.clone(),
                    c.mix(alpha).stroke_width(width),
                ))?;
            }
        }
        // The legend names each series with its RMS over the whole run.
        let unit = spec
            .y_desc
            .rsplit_once('(')
            .map_or("", |(_, u)| u.trim_end_matches(')'));
        let entries: Vec<(String, RGBColor)> = chans
            .iter()
            .map(|&(c, s)| {
                (
                    format!(
                        "{} RMS {} {unit}",
                        spec.series[s].1,
                        crate::report::sig(spec.scale * h.rms(c), 3)
                    ),
                    colour(s),
                )
            })
            .collect();
        side_legend(&legend_area.margin(40, 0, 0, 0), "", &entries)?;
    }
    Ok(())
}

/// Colours of the two series of a running-RMS panel.
const RUN_COLOUR: RGBColor = PALETTE[0];
const QS_COLOUR: RGBColor = PALETTE[3];
/// The stroke attribute plotters writes for [`QS_COLOUR`] (used by nothing else in the
/// running-RMS figures).
const QS_STROKE: &str = "stroke=\"#D62728\"";

/// Splits a series at its missing values (NaN), so a gap is drawn as a gap.
fn segments(pts: impl Iterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for p in pts {
        if p.0.is_finite() && p.1.is_finite() {
            if let Some(s) = out.last_mut() {
                s.push(p);
            }
        } else if out.last().is_some_and(|s| !s.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

fn running<DB: DrawingBackend>(
    input: &SimInput,
    root: &DrawingArea<DB, Shift>,
    against_speed: bool,
    dashes: bool,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let Some(r) = input.running else {
        return Ok(());
    };
    // The run description goes on a line of its own: title and description together do not
    // fit the width.
    let title = format!(
        "Running RMS and quasi-stationary estimate against {}",
        if against_speed { "speed" } else { "time" }
    );
    let root = root.margin(8, 0, 0, 0).titled(&title, title_font())?;
    // One legend for every panel, in a strip of its own under the title.
    let (legend, grid) = root.split_vertically(if against_speed { 104 } else { 76 });
    let centre = legend.dim_in_pixel().0 as i32 / 2;
    legend.draw(&Text::new(
        input.what.clone(),
        (centre, 4),
        font(22.0).pos(Pos::new(HPos::Center, VPos::Top)),
    ))?;
    let run_label = format!("simulated running RMS ({} s window)", fmt_tick(r.window_s));
    let qs_label = if r.has_estimate() {
        "quasi-stationary spectral RMS at the instantaneous speed"
    } else {
        "no quasi-stationary estimate (no road spectrum)"
    };
    let f = font(20.0);
    let (x0, y) = (120, 48);
    legend.draw(&PathElement::new(
        vec![(x0, y), (x0 + 44, y)],
        RUN_COLOUR.stroke_width(3),
    ))?;
    legend.draw(&Text::new(run_label, (x0 + 54, y - 11), f.clone()))?;
    let x1 = x0 + 560;
    let sample = vec![(x1, y), (x1 + 44, y)];
    if dashes {
        legend.draw(&DashedPathElement::new(
            sample,
            10,
            6,
            QS_COLOUR.stroke_width(3),
        ))?;
    } else {
        legend.draw(&PathElement::new(sample, QS_COLOUR.stroke_width(3)))?;
    }
    legend.draw(&Text::new(qs_label, (x1 + 54, y - 11), f.clone()))?;
    if against_speed {
        // The running RMS's colour says the branch.
        let mut x = 240;
        legend.draw(&Text::new(
            "running RMS by branch:",
            (x - 230, y + 20),
            font(16.0),
        ))?;
        for (c, name) in BRANCH_COLOURS.iter().zip(BRANCH_NAMES) {
            legend.draw(&PathElement::new(
                vec![(x, y + 29), (x + 30, y + 29)],
                c.stroke_width(3),
            ))?;
            legend.draw(&Text::new(name, (x + 36, y + 20), font(16.0)))?;
            x += 170;
        }
    }

    let (xi, x_desc) = if against_speed {
        (1, "Speed (m/s)")
    } else {
        (0, "Time (s)")
    };
    let xr = {
        let (lo, hi) = r
            .rows
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), row| {
                (a.min(row[xi]), b.max(row[xi]))
            });
        if hi > lo && against_speed {
            // A speed held for a while is a vertical run of points: keep it off the frame.
            let m = 0.03 * (hi - lo);
            ((lo - m).max(0.0), hi + m)
        } else if hi > lo {
            (lo, hi)
        } else {
            (lo - 0.5, hi + 0.5)
        }
    };
    let areas = grid.split_evenly((3, 2));
    for (k, &(q, _)) in r.cols.iter().enumerate() {
        let Some(area) = areas.get(k) else { break };
        let (name, y_desc, scale) = RUNNING[q];
        let run = || r.rows.iter().map(|row| (row[xi], scale * row[2 + 2 * k]));
        let est = || r.rows.iter().map(|row| (row[xi], scale * row[3 + 2 * k]));
        let yr = lin_range(run().chain(est()).map(|p| p.1), true);
        let caption = format!("({}) {}", (b'a' + k as u8) as char, output_label(name));
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .margin_right(24)
            .caption(caption, label_font())
            .x_label_area_size(48)
            .y_label_area_size(100)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc(y_desc)
            .x_labels(8)
            .y_labels(6)
            .x_label_formatter(&|v| fmt_tick(*v))
            .y_label_formatter(&|v| fmt_tick(*v))
            .label_style(tick_font())
            .axis_desc_style(label_font())
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        if against_speed {
            // Up, cruise and down branches apart: the running RMS lags the speed, so the
            // branches of one speed differ, and one colour would hide which is which.
            for (branch, pts) in branches(r, k, scale) {
                for s in segments(pts.into_iter()) {
                    chart
                        .draw_series(LineSeries::new(s, BRANCH_COLOURS[branch].stroke_width(2)))?;
                }
            }
        } else {
            for s in segments(run()) {
                chart.draw_series(LineSeries::new(s, RUN_COLOUR.stroke_width(2)))?;
            }
        }
        // Against speed the estimate is a function of speed: drawn once, in speed order (a
        // profile that passes a speed twice would otherwise overlay its dashes out of phase).
        let est_pts: Vec<(f64, f64)> = if against_speed {
            let mut v: Vec<(f64, f64)> = est().filter(|p| p.1.is_finite()).collect();
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            v.dedup_by(|a, b| (a.0 - b.0).abs() <= 1e-9 * xr.1.abs());
            v
        } else {
            est().collect()
        };
        for s in segments(est_pts.into_iter()) {
            if dashes {
                chart.draw_series(DashedLineSeries::new(s, 10, 6, QS_COLOUR.stroke_width(2)))?;
            } else {
                chart.draw_series(LineSeries::new(s, QS_COLOUR.stroke_width(2)))?;
            }
        }
    }
    Ok(())
}

/// Colours of the accelerating, cruising and decelerating branches against speed.
const BRANCH_COLOURS: [RGBColor; 3] = [PALETTE[0], PALETTE[2], PALETTE[4]];
/// Their names, for the legend.
const BRANCH_NAMES: [&str; 3] = ["accelerating", "cruising", "braking"];

/// The running RMS of column `k` (display scale `scale`) against speed, cut into runs of one
/// branch each: 0 where the speed rises, 1 where it holds (within 0.1 % of the top speed),
/// 2 where it falls. Each run repeats the point where it starts, so the line is unbroken.
fn branches(r: &RunningSeries, k: usize, scale: f64) -> Vec<(usize, Vec<(f64, f64)>)> {
    let v: Vec<f64> = r.rows.iter().map(|row| row[1]).collect();
    let top = v.iter().fold(0.0_f64, |m, x| m.max(x.abs())).max(1e-9);
    let branch = |i: usize| {
        let (a, b) = (v[i.saturating_sub(1)], v[(i + 1).min(v.len() - 1)]);
        if b - a > 1e-3 * top {
            0
        } else if a - b > 1e-3 * top {
            2
        } else {
            1
        }
    };
    let mut out: Vec<(usize, Vec<(f64, f64)>)> = Vec::new();
    for (i, row) in r.rows.iter().enumerate() {
        let p = (row[1], scale * row[2 + 2 * k]);
        let b = branch(i);
        match out.last_mut() {
            Some((lb, pts)) if *lb == b => pts.push(p),
            Some((_, pts)) => {
                let last = pts.last().copied();
                out.push((b, last.into_iter().chain([p]).collect()));
            }
            None => out.push((b, vec![p])),
        }
    }
    out
}

fn output_label(name: &str) -> &'static str {
    match name {
        "seat_acc_m_s2" => "seat vertical acceleration",
        "battery_acc_m_s2" => "battery vertical acceleration",
        "heave_m" => "body heave",
        "pitch_rad" => "body pitch",
        "tyre_force_fl_n" => "dynamic tyre force, front left",
        "suspension_travel_fl_m" => "suspension travel, front left",
        "tyre_force_f_n" => "dynamic tyre force, front",
        "body_acc_m_s2" => "body vertical acceleration",
        "tyre_force_n" => "dynamic tyre force",
        _ => "",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A one-sample spike survives the envelope of a long run, at its time; a series never
    /// has more than two points a bucket.
    #[test]
    fn envelope_keeps_peaks_and_is_bounded() {
        let names = vec!["heave_m".to_string()];
        let n = 1_000_000usize;
        let mut h = Histories::new(100.0, &names, &[]);
        for k in 0..n {
            let t = 100.0 * k as f64 / (n - 1) as f64;
            let y = if k == 123_457 {
                0.5
            } else {
                1e-3 * (t * 7.0).sin()
            };
            h.push(t, &[y], &[]);
        }
        let pts = h.points(0, 1.0);
        assert!(pts.len() <= 2 * BUCKETS, "{}", pts.len());
        let top = pts
            .iter()
            .fold((0.0, 0.0), |m, p| if p.1 > m.1 { *p } else { m });
        assert_eq!(top.1, 0.5);
        assert!((top.0 - 100.0 * 123_457.0 / (n - 1) as f64).abs() < 1e-9);
        assert!(pts.windows(2).all(|w| w[0].0 <= w[1].0), "in time order");
        let low = pts.iter().fold(f64::INFINITY, |m, p| m.min(p.1));
        assert!((low + 1e-3).abs() < 1e-6, "the troughs too: {low}");
    }

    /// The running rows are subsampled to a bounded count, evenly.
    #[test]
    fn running_rows_are_bounded() {
        let names = vec!["heave_m".to_string()];
        let mut r = RunningSeries::new(10.0, &names);
        for k in 0..100_000 {
            r.push(k as f64, 10.0, &[1.0], Some(&[2.0]));
        }
        assert!(r.rows.len() < MAX_RUNNING_POINTS && r.rows.len() > MAX_RUNNING_POINTS / 4);
        let step = r.rows[1][0] - r.rows[0][0];
        assert!(r.rows.windows(2).all(|w| w[1][0] - w[0][0] == step));
        assert_eq!(r.rows[0][0], 0.0);
    }
}
