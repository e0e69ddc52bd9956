//! The two-column CSV files of a map's speed aggregation: a speed histogram
//! (`speed_mps,weight`) and a drive cycle (`time_s,speed_mps`).
//!
//! This module only reads text into numbers and remembers where each one was, so that an error
//! about a value (found here or by the library) points at `FILE:LINE:COL`. Blank lines and lines
//! starting with `#` are skipped; a UTF-8 byte-order mark is ignored.

use crate::error::UserError;
use std::path::{Path, PathBuf};

/// A two-column numeric table read from a file, with the place of every value.
#[derive(Debug, Clone)]
pub struct Table {
    /// The file, as given.
    pub path: PathBuf,
    /// The first column.
    pub x: Vec<f64>,
    /// The second column.
    pub y: Vec<f64>,
    /// `[row][column]` 1-based (line, column) of each value.
    places: Vec<[(usize, usize); 2]>,
}

impl Table {
    /// `FILE:LINE:COL: message` about value `column` (0 or 1) of `row`.
    pub fn error_at(&self, row: usize, column: usize, message: &str) -> UserError {
        match self.places.get(row) {
            Some(p) => {
                let (l, c) = p[column.min(1)];
                UserError(format!("{}:{l}:{c}: {message}", self.path.display()))
            }
            None => UserError(format!("{}: {message}", self.path.display())),
        }
    }
}

/// The header of a speed histogram file.
pub const HISTOGRAM_HEADER: [&str; 2] = ["speed_mps", "weight"];
/// The header of a drive cycle file.
pub const DRIVE_CYCLE_HEADER: [&str; 2] = ["time_s", "speed_mps"];

/// Reads `path`, which must have the header `header` and at least one row.
pub fn read(path: &Path, header: [&str; 2]) -> Result<Table, UserError> {
    let text = crate::config::read_text(path)?;
    parse(path, &text, header)
}

/// Parses `text` (read from `path`).
pub fn parse(path: &Path, text: &str, header: [&str; 2]) -> Result<Table, UserError> {
    let at = |l: usize, c: usize, m: String| UserError(format!("{}:{l}:{c}: {m}", path.display()));
    let bom = text.starts_with('\u{feff}');
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let want = header.join(",");
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((hl, head)) = rows.next() else {
        return Err(UserError(format!(
            "{}:1:1: empty file: expected the header `{want}`",
            path.display()
        )));
    };
    let names: Vec<String> = head
        .split(',')
        .map(|c| c.trim().trim_matches('"').to_string())
        .collect();
    if names.len() != 2 || names[0] != header[0] || names[1] != header[1] {
        let col = if bom && hl == 1 { 2 } else { 1 };
        return Err(at(
            hl,
            col,
            format!("the header must be `{want}`, got `{}`", head.trim()),
        ));
    }
    let mut table = Table {
        path: path.to_path_buf(),
        x: Vec::new(),
        y: Vec::new(),
        places: Vec::new(),
    };
    for (ln, line) in rows {
        // Fields with their 1-based starting column (in characters).
        let mut fields = Vec::new();
        let mut start = 0usize;
        for part in line.split(',') {
            let lead = part.chars().take_while(|c| c.is_whitespace()).count();
            fields.push((part.trim(), start + lead + 1));
            start += part.chars().count() + 1;
        }
        if fields.len() != 2 {
            let col = fields.get(2).map_or(line.chars().count() + 1, |f| f.1);
            return Err(at(
                ln,
                col,
                format!("expected 2 values ({want}), found {}", fields.len()),
            ));
        }
        let mut v = [0.0; 2];
        for (k, (s, col)) in fields.iter().enumerate() {
            let x: f64 = s
                .parse()
                .map_err(|_| at(ln, *col, format!("`{}`: `{s}` is not a number", header[k])))?;
            if !x.is_finite() {
                return Err(at(
                    ln,
                    *col,
                    format!("`{}`: must be finite, got `{s}`", header[k]),
                ));
            }
            v[k] = x;
        }
        table.x.push(v[0]);
        table.y.push(v[1]);
        table.places.push([(ln, fields[0].1), (ln, fields[1].1)]);
    }
    if table.x.is_empty() {
        return Err(at(hl + 1, 1, format!("no rows after the header `{want}`")));
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(text: &str) -> Result<Table, UserError> {
        parse(Path::new("h.csv"), text, HISTOGRAM_HEADER)
    }

    #[test]
    fn reads_rows_and_skips_comments() {
        let t = p("# speeds\nspeed_mps,weight\n10, 1\n\n20,3\n").unwrap();
        assert_eq!(
            (t.x.clone(), t.y.clone()),
            (vec![10.0, 20.0], vec![1.0, 3.0])
        );
        let e = t.error_at(1, 1, "m");
        assert_eq!(e.0, "h.csv:5:4: m");
        let e = t.error_at(0, 1, "m");
        assert_eq!(e.0, "h.csv:3:5: m");
    }

    #[test]
    fn locates_bad_values() {
        assert_eq!(
            p("speed_mps,weight\n10,1\n20,x\n").unwrap_err().0,
            "h.csv:3:4: `weight`: `x` is not a number"
        );
        assert_eq!(
            p("speed_mps,weight\n10,1,2\n").unwrap_err().0,
            "h.csv:2:6: expected 2 values (speed_mps,weight), found 3"
        );
        assert_eq!(
            p("speed,weight\n").unwrap_err().0,
            "h.csv:1:1: the header must be `speed_mps,weight`, got `speed,weight`"
        );
        assert_eq!(
            p("speed_mps,weight\n").unwrap_err().0,
            "h.csv:2:1: no rows after the header `speed_mps,weight`"
        );
        assert_eq!(
            p("speed_mps,weight\ninf,1\n").unwrap_err().0,
            "h.csv:2:1: `speed_mps`: must be finite, got `inf`"
        );
    }
}
