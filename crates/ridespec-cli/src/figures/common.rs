//! Shared styles, the embedded font, PNG encoding and small helpers.

use plotters::prelude::*;
use plotters::style::FontStyle;

/// The font family every figure uses, registered under this name from the bytes the crate
/// embeds. plotters writes the name verbatim into the SVG's `font-family`; its first family is
/// the one each SVG embeds (a subset, `font.rs`) and the report embeds (whole), and the
/// sans-serif fallback only serves a character outside the subset (a user's own label).
pub const FONT_FAMILY: &str = "DejaVu Sans, sans-serif";

/// DejaVu Sans (Bitstream Vera licence, `assets/fonts/LICENSE-DejaVu.txt`).
pub static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the embedded font with plotters, once.
pub fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType file checked in with the crate; failing here would be
        // a build defect, which the figure tests catch (no text would be drawn).
        let _ = plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT_BYTES);
        let _ = plotters::style::register_font(FONT_FAMILY, FontStyle::Bold, FONT_BYTES);
    });
}

pub fn font(size: f64) -> TextStyle<'static> {
    (FONT_FAMILY, size).into_font().into()
}

pub fn title_font() -> TextStyle<'static> {
    font(32.0)
}

pub fn label_font() -> TextStyle<'static> {
    font(23.0)
}

pub fn tick_font() -> TextStyle<'static> {
    font(20.0)
}

/// Ten distinguishable colours (the matplotlib "tab10" cycle), one per case.
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// The three body quantities the paper plots: study column name, label, SI unit, display
/// scale from SI and display unit.
pub struct Quantity {
    pub column: &'static str,
    pub label: &'static str,
    pub si_unit: &'static str,
    pub scale: f64,
    pub unit: &'static str,
}

pub const DEG: f64 = 180.0 / std::f64::consts::PI;

pub const BODY: [Quantity; 3] = [
    Quantity {
        column: "heave_m",
        label: "Heave",
        si_unit: "m",
        scale: 1e3,
        unit: "mm",
    },
    Quantity {
        column: "roll_rad",
        label: "Roll",
        si_unit: "rad",
        scale: DEG,
        unit: "deg",
    },
    Quantity {
        column: "pitch_rad",
        label: "Pitch",
        si_unit: "rad",
        scale: DEG,
        unit: "deg",
    },
];

/// A log range covering the positive values of `ys`, at most `decades` below their maximum.
pub fn log_range(ys: impl Iterator<Item = f64>, decades: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for y in ys.filter(|y| y.is_finite() && *y > 0.0) {
        lo = lo.min(y);
        hi = hi.max(y);
    }
    if hi <= 0.0 {
        return (1e-12, 1.0);
    }
    let lo = lo.max(hi * 10f64.powf(-decades));
    let (l, h) = (lo.log10().floor(), hi.log10().ceil());
    let h = if h <= l { l + 1.0 } else { h };
    (10f64.powf(l), 10f64.powf(h))
}

/// A linear range with a margin of 5 % either side (and a unit span when flat).
pub fn lin_range(ys: impl Iterator<Item = f64>, include_zero: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for y in ys.filter(|y| y.is_finite()) {
        lo = lo.min(y);
        hi = hi.max(y);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if include_zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    let span = if hi > lo { hi - lo } else { hi.abs().max(1.0) };
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// Short numeric tick labels: no trailing zeros, scientific outside 1e-3…1e4.
pub fn fmt_tick(v: f64) -> String {
    // Ticks computed as sums of steps land a rounding error off zero.
    if v.abs() < 1e-12 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e4).contains(&a) {
        let e = a.log10().floor() as i32;
        let m = v / 10f64.powi(e);
        if (m.abs() - 1.0).abs() < 1e-9 {
            return format!("{}1e{e}", if v < 0.0 { "−" } else { "" });
        }
        return format!("{m:.1}e{e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.replace('-', "−")
}

/// Log-axis tick labels: the decades as powers of ten, nothing in between.
pub fn fmt_log_tick(v: f64) -> String {
    let e = v.log10();
    if (e - e.round()).abs() < 1e-6 {
        let e = e.round() as i32;
        if (-2..=3).contains(&e) {
            fmt_tick(10f64.powi(e))
        } else {
            format!("1e{e}")
        }
    } else {
        String::new()
    }
}

/// Log-axis tick labels for an axis of a few decades (frequency): the decades and the 2 and 5
/// between them (0.1, 0.2, 0.5, 1, 2, 5, 10, …), so a value can be read off without counting
/// minor lines.
pub fn fmt_log_tick_125(v: f64) -> String {
    if v <= 0.0 || !v.is_finite() {
        return String::new();
    }
    let e = v.log10().floor();
    let m = v / 10f64.powf(e);
    let near = |k: f64| (m - k).abs() < 1e-6 * k || (m - 10.0 * k).abs() < 1e-5 * k;
    if near(1.0) {
        fmt_log_tick(10f64.powf(v.log10().round()))
    } else if near(2.0) || near(5.0) {
        fmt_tick((v * 1e9).round() / 1e9)
    } else {
        String::new()
    }
}

/// The body modes (dominant DoF heave, roll or pitch) of a modal analysis, lowest first.
pub fn body_modes(modal: &ridespec::modal::ModalAnalysis) -> Vec<&ridespec::modal::Mode> {
    modal
        .modes
        .iter()
        .filter(|m| m.dominant_dof < 3 && m.freq_hz > 0.0)
        .collect()
}

/// The wheel modes (dominant DoF a wheel), lowest first.
pub fn wheel_modes(modal: &ridespec::modal::ModalAnalysis) -> Vec<&ridespec::modal::Mode> {
    modal
        .modes
        .iter()
        .filter(|m| m.dominant_dof >= 3 && m.freq_hz > 0.0)
        .collect()
}

/// "9.9–10.4 Hz" for the wheel modes (empty without any).
pub fn wheel_mode_range(modal: &ridespec::modal::ModalAnalysis) -> String {
    let w = wheel_modes(modal);
    match (w.first(), w.last()) {
        (Some(a), Some(b)) if (b.freq_hz - a.freq_hz) > 0.005 => {
            format!("{:.1}–{:.1} Hz", a.freq_hz, b.freq_hz)
        }
        (Some(a), _) => format!("{:.1} Hz", a.freq_hz),
        _ => String::new(),
    }
}

/// "heave 1.11 Hz, roll 1.41 Hz, pitch 1.77 Hz" for the body modes.
pub fn mode_list(modal: &ridespec::modal::ModalAnalysis) -> String {
    let names = ["heave", "roll", "pitch"];
    body_modes(modal)
        .iter()
        .map(|m| format!("{} {:.2} Hz", names[m.dominant_dof.min(2)], m.freq_hz))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Encodes an RGB buffer as PNG. A figure of at most 256 distinct colours (flat fills and
/// unsmoothed lines) is written as an indexed PNG, one byte a pixel instead of three; any
/// other as RGB. Both with the best compression and adaptive filtering: the figures are large
/// flat areas, which deflate well, and the encoder's time is small against the drawing's.
pub fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::with_capacity(rgb.len() / 16);
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Default);
        enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        match palette(rgb) {
            Some((pal, idx)) => {
                enc.set_color(png::ColorType::Indexed);
                enc.set_palette(pal);
                // Indices are not smooth: the "none" filter deflates them best.
                enc.set_adaptive_filter(png::AdaptiveFilterType::NonAdaptive);
                enc.set_filter(png::FilterType::NoFilter);
                let mut writer = enc.write_header()?;
                writer.write_image_data(&idx)?;
            }
            None => {
                enc.set_color(png::ColorType::Rgb);
                let mut writer = enc.write_header()?;
                writer.write_image_data(rgb)?;
            }
        }
    }
    Ok(out)
}

/// The palette (RGB triples) and per-pixel indices of an RGB buffer with at most 256 colours.
fn palette(rgb: &[u8]) -> Option<(Vec<u8>, Vec<u8>)> {
    let mut map: std::collections::HashMap<[u8; 3], u8> = std::collections::HashMap::new();
    let mut pal = Vec::new();
    let mut idx = Vec::with_capacity(rgb.len() / 3);
    let mut last: Option<([u8; 3], u8)> = None;
    for p in rgb.chunks_exact(3) {
        let c = [p[0], p[1], p[2]];
        if let Some((lc, li)) = last {
            if lc == c {
                idx.push(li);
                continue;
            }
        }
        let i = match map.get(&c) {
            Some(&i) => i,
            None => {
                if map.len() == 256 {
                    return None;
                }
                let i = map.len() as u8;
                map.insert(c, i);
                pal.extend_from_slice(&c);
                i
            }
        };
        last = Some((c, i));
        idx.push(i);
    }
    Some((pal, idx))
}

/// Legend entries drawn as a column of coloured lines and labels, in an area of its own, so
/// they never sit on the data.
pub fn side_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    entries: &[(String, RGBColor)],
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let f = font(18.0);
    area.draw(&Text::new(title.to_string(), (10, 10), font(19.0)))?;
    for (i, (label, c)) in entries.iter().enumerate() {
        let y = 44 + 28 * i as i32;
        area.draw(&PathElement::new(
            vec![(10, y + 9), (44, y + 9)],
            c.stroke_width(3),
        ))?;
        area.draw(&Text::new(label.clone(), (52, y), f.clone()))?;
    }
    Ok(())
}
