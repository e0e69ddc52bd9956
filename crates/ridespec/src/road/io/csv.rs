//! CSV road profiles: read and written.
//!
//! A header line `distance_m,left_m,right_m` (a single track: `distance_m,elevation_m`; columns
//! in any order, names case-insensitive), then one comma-separated row per sample. The
//! distances must be uniform: dx is fitted from the first and last rows, and every distance
//! must lie within [`DISTANCE_REL_TOL`]`·dx` of `d₀ + i·dx`; the first distance is the

use std::fmt::Write as _;

use super::{finish, strip_bom};
use crate::error::{column_of, parse_number_at, shorten, Error, Result};
use crate::road::profile::Profile;

/// Tolerance on CSV distances, relative to dx: row i must be within `1e-6·dx` of `d₀ + i·dx`.
pub const DISTANCE_REL_TOL: f64 = 1e-6;

/// Reads a CSV profile: header `distance_m,left_m,right_m` or `distance_m,elevation_m`, then
/// uniformly spaced rows (see [`DISTANCE_REL_TOL`]).
///
/// # Errors
/// An [`Error::Parse`] naming the line: an unknown, repeated or missing column, a row of the
/// wrong width, a value that is not a finite number, fewer than 2 rows, or distances that do not
/// increase or are not uniform.
pub fn read_csv(text: &str) -> Result<Profile> {
    let text = strip_bom(text);
    if text.trim().is_empty() {
        return Err(Error::parse_at(1, 1, "empty file"));
    }
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .skip_while(|(_, l)| l.trim().is_empty());
    let Some((header_line, header)) = lines.next() else {
        return Err(Error::parse_at(1, 1, "empty file"));
    };

    // Columns: index of distance, left, right, elevation.
    const NAMES: [&str; 4] = ["distance_m", "left_m", "right_m", "elevation_m"];
    let mut index: [Option<usize>; 4] = [None; 4];
    let mut ncols = 0usize;
    for (i, col) in header.split(',').enumerate() {
        let name = col.trim().trim_matches('"').trim();
        let at = column_of(header, col.trim_start());
        let Some(j) = NAMES.iter().position(|n| name.eq_ignore_ascii_case(n)) else {
            return Err(Error::parse_at(
                header_line,
                at,
                format!(
                    "unknown column `{}`: the header must be `distance_m,left_m,right_m` or \
                     `distance_m,elevation_m`",
                    shorten(name)
                ),
            ));
        };
        if index[j].is_some() {
            return Err(Error::parse_at(
                header_line,
                at,
                format!("column `{}` appears twice", NAMES[j]),
            ));
        }
        index[j] = Some(i);
        ncols += 1;
    }
    let (di, li, ri, single) = match index {
        [Some(d), Some(l), Some(r), None] => (d, l, r, false),
        [Some(d), None, None, Some(e)] => (d, e, e, true),
        _ => {
            return Err(Error::parse_at(
                header_line,
                1,
                format!(
                    "the header must be `distance_m,left_m,right_m` or `distance_m,elevation_m`, \
                     found `{}`",
                    shorten(header.trim())
                ),
            ))
        }
    };
    let col_name = |k: usize| -> &'static str {
        index
            .iter()
            .position(|&c| c == Some(k))
            .map_or("?", |j| NAMES[j])
    };

    let cap = text.len() / 8 + 1;
    let mut dist = Vec::with_capacity(cap);
    let mut left = Vec::with_capacity(cap);
    let mut right = Vec::with_capacity(if single { 0 } else { cap });
    // Line and column of each row's distance, for the spacing errors.
    let mut line_of: Vec<(usize, usize)> = Vec::with_capacity(cap);
    let mut last_line = header_line;
    let mut row = [0.0f64; 3];
    let mut dist_col = 1;
    for (ln, line) in lines {
        last_line = ln;
        if line.trim().is_empty() {
            continue;
        }
        let mut k = 0usize;
        for tok in line.split(',') {
            let t = tok.trim();
            let at = column_of(line, if t.is_empty() { tok } else { t });
            if k == ncols {
                return Err(Error::parse_at(
                    ln,
                    at,
                    format!(
                        "{} values on this row, expected {ncols} (the header's columns)",
                        line.split(',').count()
                    ),
                ));
            }
            if t.is_empty() {
                return Err(Error::parse_at(
                    ln,
                    at,
                    format!("empty value in column `{}`", col_name(k)),
                ));
            }
            row[k] = parse_number_at(t, ln, at, col_name(k))?;
            if k == di {
                dist_col = at;
            }
            k += 1;
        }
        if k < ncols {
            return Err(Error::parse_at(
                ln,
                line.chars().count() + 1,
                format!(
                    "{k} value{} on this row, expected {ncols}: column `{}` is missing (the \
                     tracks would have unequal lengths)",
                    if k == 1 { "" } else { "s" },
                    col_name(k)
                ),
            ));
        }
        dist.push(row[di]);
        left.push(row[li]);
        if !single {
            right.push(row[ri]);
        }
        line_of.push((ln, dist_col));
    }

    let n = dist.len();
    if n < 2 {
        return Err(Error::parse_at(
            last_line + 1,
            1,
            format!("a profile needs at least 2 data rows, found {n}"),
        ));
    }
    for i in 1..n {
        if dist[i] <= dist[i - 1] {
            return Err(Error::parse_at(
                line_of[i].0,
                line_of[i].1,
                format!(
                    "zero or negative spacing: distance {} follows {} (line {})",
                    dist[i],
                    dist[i - 1],
                    line_of[i - 1].0
                ),
            ));
        }
    }
    let d0 = dist[0];
    let dx = (dist[n - 1] - d0) / (n - 1) as f64;
    if !dx.is_finite() || dx <= 0.0 {
        return Err(Error::parse_at(
            line_of[n - 1].0,
            line_of[n - 1].1,
            format!("the distances give no usable spacing (dx = {dx})"),
        ));
    }
    let tol = DISTANCE_REL_TOL * dx;
    for (i, &d) in dist.iter().enumerate() {
        let expected = d0 + i as f64 * dx;
        if (d - expected).abs() > tol {
            return Err(Error::parse_at(
                line_of[i].0,
                line_of[i].1,
                format!(
                    "non-uniform distance {d}: expected {expected} (first distance {d0} + \
                     {i}·dx, dx = {dx} from the first and last rows; tolerance 1e-6·dx)"
                ),
            ));
        }
    }
    let right = if single { left.clone() } else { right };
    finish(Profile {
        dx_m: dx,
        start_m: d0,
        right_m: right,
        left_m: left,
        single_track: single,
        keywords: Vec::new(),
    })
}

/// Writes a CSV profile: `distance_m,left_m,right_m` (or `distance_m,elevation_m` for a single
/// track), distances `start + i·dx`, every number in the shortest form that reads back exactly.
pub fn write_csv(p: &Profile) -> String {
    let mut s = String::with_capacity(32 + p.len() * if p.single_track { 36 } else { 56 });
    if p.single_track {
        s.push_str("distance_m,elevation_m\n");
        for (i, v) in p.right_m.iter().enumerate() {
            let _ = writeln!(s, "{},{v}", p.distance_m(i));
        }
    } else {
        s.push_str("distance_m,left_m,right_m\n");
        for (i, (l, r)) in p.left_m.iter().zip(&p.right_m).enumerate() {
            let _ = writeln!(s, "{},{l},{r}", p.distance_m(i));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::io::test_support::{parse_line, sample_profile};
    use crate::road::io::Format;

    #[test]
    fn csv_round_trip() {
        let mut p = sample_profile();
        p.keywords.clear();
        p.start_m = 100.0;
        let text = write_csv(&p);
        assert!(text.starts_with("distance_m,left_m,right_m\n"));
        assert_eq!(Format::sniff(&text), Format::Csv);
        let back = read_csv(&text).unwrap();
        // dx is refitted from the written distances: equal to rounding.
        assert!((back.dx_m - p.dx_m).abs() <= 1e-12 * p.dx_m);
        assert_eq!(back.start_m, p.start_m);
        assert_eq!(back.left_m, p.left_m);
        assert_eq!(back.right_m, p.right_m);
        assert!(!back.single_track);
        // An exactly representable spacing comes back bit for bit.
        let q = Profile::two_track(0.25, p.right_m.clone(), p.left_m.clone()).unwrap();
        assert_eq!(read_csv(&write_csv(&q)).unwrap(), q);
    }

    #[test]
    fn csv_single_track_round_trip() {
        let p = Profile::single_track(0.5, vec![0.001, -0.002, 0.0005]).unwrap();
        let text = write_csv(&p);
        assert!(text.starts_with("distance_m,elevation_m\n"));
        assert_eq!(read_csv(&text).unwrap(), p);
    }

    // --- CSV errors ------------------------------------------------------------------------

    #[test]
    fn csv_empty_and_bad_header() {
        assert_eq!(parse_line(read_csv("")).0, 1);
        assert_eq!(parse_line(read_csv("\n \n")).0, 1);
        assert_eq!(parse_line(read_csv("distance_m,left_m\n0,1\n1,2\n")).0, 1);
        assert_eq!(parse_line(read_csv("x,y,z\n0,1,2\n")).0, 1);
        assert_eq!(parse_line(read_csv("distance_m,left_m,left_m\n")).0, 1);
    }

    #[test]
    fn csv_non_uniform_names_the_line() {
        let t = "distance_m,left_m,right_m\n0,0,0\n0.1,0,0\n0.2,0,0\n0.31,0,0\n0.4,0,0\n";
        let (line, msg) = parse_line(read_csv(t));
        assert_eq!(line, 5, "{msg}");
        assert!(msg.contains("non-uniform"), "{msg}");
        // Within 1e-6·dx is accepted.
        let t = "distance_m,elevation_m\n0,0\n0.10000000001,0\n0.2,0\n";
        assert!(read_csv(t).is_ok());
    }

    #[test]
    fn csv_zero_or_negative_spacing() {
        let t = "distance_m,left_m,right_m\n0,0,0\n0,0,0\n";
        assert_eq!(parse_line(read_csv(t)).0, 3);
        let t = "distance_m,left_m,right_m\n1,0,0\n0.5,0,0\n0,0,0\n";
        assert_eq!(parse_line(read_csv(t)).0, 3);
    }

    #[test]
    fn csv_missing_column_and_bad_values() {
        let t = "distance_m,left_m,right_m\n0,0,0\n0.1,0\n0.2,0,0\n";
        let (line, msg) = parse_line(read_csv(t));
        assert_eq!(line, 3);
        assert!(msg.contains("right_m"), "{msg}");
        let t = "distance_m,left_m,right_m\n0,0,0\n0.1,0,\n";
        assert_eq!(parse_line(read_csv(t)).0, 3);
        let t = "distance_m,left_m,right_m\n0,0,0\n0.1,NaN,0\n";
        let (line, msg) = parse_line(read_csv(t));
        assert_eq!(line, 3);
        assert!(msg.contains("left_m"), "{msg}");
        let t = "distance_m,left_m,right_m\n0,0,0\n0.1,x,0\n";
        assert_eq!(parse_line(read_csv(t)).0, 3);
        let t = "distance_m,left_m,right_m\n0,0,0\n0.1,0,0,7\n";
        assert_eq!(parse_line(read_csv(t)).0, 3);
        // Too few rows.
        assert_eq!(parse_line(read_csv("distance_m,elevation_m\n0,1\n")).0, 3);
    }

    /// Columns count characters from 1: a wide space before a bad value moves it by one
    /// column, not by its three bytes.
    #[test]
    fn csv_errors_name_the_column_in_characters() {
        let col = |t: &str| match read_csv(t) {
            Err(Error::Parse { line, column, .. }) => (line, column),
            other => panic!("expected a parse error, got {other:?}"),
        };
        assert_eq!(col("distance_m,left_m,right_m\n0,0,0\n0.1,x,0\n"), (3, 5));
        assert_eq!(
            col("distance_m,left_m,right_m\n0,0,0\n0.1,\u{3000}x,0\n"),
            (3, 6)
        );
        assert_eq!(col("distance_m,left_m,rïght\n"), (1, 19));
        assert_eq!(col("distance_m,left_m,right_m\n0,0,0\n0.1,0\n"), (3, 6));
        assert_eq!(col("distance_m,left_m,right_m\n0,0,0\n0.1,0,0,9\n"), (3, 9));
    }

    #[test]
    fn csv_columns_in_any_order_with_blank_lines() {
        let t = "\nright_m, distance_m ,LEFT_M\r\n2,10,1\r\n\r\n4,10.5,3\r\n";
        let p = read_csv(t).unwrap();
        assert_eq!(p.start_m, 10.0);
        assert_eq!(p.dx_m, 0.5);
        assert_eq!(p.left_m, vec![1.0, 3.0]);
        assert_eq!(p.right_m, vec![2.0, 4.0]);
    }
}
