//! Plain-text tables for the terminal: right-aligned numbers, left-aligned text.

/// A table with a header row.
pub struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
    left: Vec<bool>,
}

impl Table {
    /// A table with these column titles; `left` marks left-aligned (text) columns.
    pub fn new(header: &[&str], left: &[bool]) -> Self {
        Table {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
            left: left.to_vec(),
        }
    }

    /// Adds a row.
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    /// Renders with two spaces between columns.
    pub fn render(&self) -> String {
        let n = self.header.len();
        let width: Vec<usize> = (0..n)
            .map(|j| {
                self.rows
                    .iter()
                    .map(|r| r.get(j).map_or(0, |c| c.chars().count()))
                    .chain(std::iter::once(self.header[j].chars().count()))
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let mut out = String::new();
        let fmt_row = |cells: &[String], out: &mut String| {
            let mut line = String::new();
            for (j, w) in width.iter().enumerate() {
                let c = cells.get(j).map_or("", |s| s.as_str());
                let pad = w - c.chars().count();
                if j > 0 {
                    line.push_str("  ");
                }
                if self.left.get(j).copied().unwrap_or(false) {
                    line.push_str(c);
                    line.push_str(&" ".repeat(pad));
                } else {
                    line.push_str(&" ".repeat(pad));
                    line.push_str(c);
                }
            }
            out.push_str(line.trim_end());
            out.push('\n');
        };
        fmt_row(&self.header, &mut out);
        let rule: Vec<String> = width.iter().map(|&w| "-".repeat(w)).collect();
        fmt_row(&rule, &mut out);
        for r in &self.rows {
            fmt_row(r, &mut out);
        }
        out
    }
}

// Terminal units: the one place that says how a value is shown in the terminal (mm, degrees,
// m/s², g, with a few significant figures). Files stay SI with units in their column names.

/// Standard gravity, m/s², for accelerations shown in g.
pub const G_M_S2: f64 = ridespec::conventions::GRAVITY;

/// The terminal's unit for a quantity of SI unit `u`: the factor from SI and the label
/// (m → mm, rad → deg, m/s → mm/s, rad/s → deg/s, rad/s² → deg/s²; m/s², N and ratios stay).
pub fn terminal_unit(u: ridespec::model::Unit) -> (f64, &'static str) {
    use ridespec::model::Unit;
    let deg = 180.0 / std::f64::consts::PI;
    match u {
        Unit::Metre => (1e3, "mm"),
        Unit::Radian => (deg, "deg"),
        Unit::MetrePerSecond => (1e3, "mm/s"),
        Unit::RadianPerSecond => (deg, "deg/s"),
        Unit::MetrePerSecond2 => (1.0, "m/s²"),
        Unit::RadianPerSecond2 => (deg, "deg/s²"),
        Unit::Newton => (1.0, "N"),
        Unit::One => (1.0, "1"),
    }
}

/// The label of a vibration dose value `(∫y⁴dt)^¼` of a quantity in the terminal unit `unit`:
/// `m/s^1.75` for an acceleration, `<unit>·s^0.25` otherwise.
pub fn vdv_unit(unit: &str) -> String {
    match unit {
        "m/s²" => "m/s^1.75".to_string(),
        "deg/s²" => "deg/s^1.75".to_string(),
        "1" => "s^0.25".to_string(),
        u => format!("{u}·s^0.25"),
    }
}

/// `v` with `digits` significant figures in plain decimal notation (a number with more digits
/// before the point keeps them all) (scientific only below 1e-4
/// or from 1e7 in magnitude, where plain digits would mislead).
pub fn sig(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let a = v.abs();
    if !(1e-4..1e7).contains(&a) {
        return format!("{:.*e}", digits.saturating_sub(1), v);
    }
    let magnitude = a.log10().floor() as i32;
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    format!("{v:.decimals$}")
}

/// A duration with its unit: `1.667 ms`, `250 µs`, `12.5 s` (four significant figures).
pub fn duration(seconds: f64) -> String {
    let a = seconds.abs();
    if a > 0.0 && a < 1e-3 {
        format!("{} µs", sig(seconds * 1e6, 4))
    } else if a > 0.0 && a < 1.0 {
        format!("{} ms", sig(seconds * 1e3, 4))
    } else {
        format!("{} s", sig(seconds, 4))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_and_significant_figures() {
        assert_eq!(duration(1.0 / 600.0), "1.667 ms");
        assert_eq!(duration(2.5e-4), "250.0 µs");
        assert_eq!(duration(12.5), "12.50 s");
        assert_eq!(sig(4.63212, 4), "4.632");
        assert_eq!(sig(0.0647123, 3), "0.0647");
        // Digits left of the point are kept, not rounded to tens.
        assert_eq!(sig(1234.7, 3), "1235");
        assert_eq!(sig(3e-6, 3), "3.00e-6");
    }
}
