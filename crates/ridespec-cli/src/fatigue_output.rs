//! `fatigue.csv` of a study whose file has a `[fatigue]` table (docs/fatigue.md): the table is
//! read and checked before the run, the library computes ([`Study::fatigue`]), this module
//! writes the rows and the terminal line.

use crate::config::{self, Located};
use crate::error::UserError;
use crate::output::OutputSet;
use ridespec::fatigue::{life_s, FatigueSpec, StudyFatigue};
use ridespec::study::Study;
use std::fmt::Write as _;
use std::path::PathBuf;

/// The file written.
pub(crate) const FILE: &str = "fatigue.csv";

/// The header of `fatigue.csv`.
pub(crate) const HEADER: &str =
    "case,quantity,speeds,speed_m_s,method,damage_rate_per_s,life_s,life_h,life_km";

/// A study file's `[fatigue]` table, resolved, with the file kept to place later errors.
pub(crate) struct FatigueInput {
    spec: FatigueSpec,
    path: PathBuf,
    text: String,
}

/// The `[fatigue]` table of the study `arg` (`paper` has none), resolved against `study` and
/// checked, so that its errors come before `--out` is touched.
///
/// # Errors
/// `FILE:LINE:COL: `key`: reason` for a bad value.
pub(crate) fn load(arg: &str, study: &Study) -> Result<Option<FatigueInput>, UserError> {
    let Some((path, text, description)) = config::map_description(arg)? else {
        return Ok(None);
    };
    let Some(table) = &description.fatigue else {
        return Ok(None);
    };
    let spec = table
        .resolve(study)
        .map_err(|e| Located::new(&path, &text).lib_error(e))?;
    Ok(Some(FatigueInput { spec, path, text }))
}

/// Computes the study's fatigue, writes `fatigue.csv` into `set` and returns the terminal line
/// and the result (for the report's fatigue section).
///
/// # Errors
/// A damage rate that overflows (placed at its key in the study file), or a write error.
pub(crate) fn write(
    set: &OutputSet,
    study: &Study,
    input: &FatigueInput,
) -> Result<(String, StudyFatigue), UserError> {
    let result = study
        .fatigue(&input.spec)
        .map_err(|e| Located::new(&input.path, &input.text).lib_error(e))?;
    set.write(FILE, csv(&result).as_bytes())?;
    Ok((summary_line(study, &result), result))
}

/// A value in the shortest form that reads back exactly; `inf` for an infinite life.
fn num(buf: &mut String, x: f64) {
    if x.is_infinite() && x > 0.0 {
        buf.push_str("inf");
    } else {
        crate::output::num(buf, x);
    }
}

/// One row: `case,quantity,speeds,speed_m_s,method,damage,life_s,life_h,life_km`.
fn row(buf: &mut String, case: usize, q: &str, speeds: &str, v: f64, method: &str, d: f64) {
    let life = life_s(d);
    let _ = write!(buf, "{case},{q},{speeds},");
    num(buf, v);
    let _ = write!(buf, ",{method},");
    for (i, x) in [d, life, life / 3600.0, life * v / 1000.0]
        .into_iter()
        .enumerate()
    {
        if i > 0 {
            buf.push(',');
        }
        num(buf, x);
    }
    buf.push('\n');
}

/// `fatigue.csv`: per case, quantity, speed and method a row with `speeds = one`; then per
/// case, quantity and method the aggregate over the speed distribution, `speeds =
/// distribution`, whose `speed_m_s` is the distribution's mean speed `Σ w·v` (the distance per
/// second of driving, so that `life_km = life_s·speed_m_s/1000` on every row).
pub(crate) fn csv(f: &StudyFatigue) -> String {
    let mut s = String::from(HEADER);
    s.push('\n');
    let mean_v = f.mean_speed_mps();
    for c in &f.cases {
        for (q, name) in f.quantities.iter().enumerate() {
            for (k, &v) in f.speeds_mps.iter().enumerate() {
                for (j, m) in f.methods.iter().enumerate() {
                    let d = c.damage_rate_per_s[q][k][j];
                    row(&mut s, c.number, name, "one", v, m.name(), d);
                }
            }
            for (j, m) in f.methods.iter().enumerate() {
                let d = c.aggregate_per_s[q][j];
                row(&mut s, c.number, name, "distribution", mean_v, m.name(), d);
            }
        }
    }
    s
}

/// `x` to three significant figures, without an exponent between 0.001 and 10⁶.
fn sig3(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let e = x.abs().log10().floor() as i32;
    if (-3..6).contains(&e) {
        format!("{:.*}", (2 - e).max(0) as usize, x)
    } else {
        format!("{x:.2e}")
    }
}

/// The terminal line: the shortest aggregate life, where, and over which distribution.
fn summary_line(study: &Study, f: &StudyFatigue) -> String {
    let over = match f.weight_source {
        ridespec::fatigue::WeightSource::Fatigue => "`fatigue.speed_weights`",
        ridespec::fatigue::WeightSource::Study => "`index.speed_weights`",
        ridespec::fatigue::WeightSource::Uniform => "uniform speed weights",
    };
    match f.shortest_life() {
        Some((c, q, m, life)) => {
            let v = f.mean_speed_mps();
            format!(
                "Fatigue: shortest life {} h ({} km at a mean {} m/s, {over}): {} in case {} \
                 ({}), {m}; every case, quantity, speed and method in {FILE}\n",
                sig3(life / 3600.0),
                sig3(life * v / 1000.0),
                sig3(v),
                f.quantities[q],
                f.cases[c].number,
                study.cases.get(c).map_or("", |k| k.name.as_str()),
            )
        }
        None => format!("Fatigue: no damage at any speed; {FILE}\n"),
    }
}

#[cfg(test)]
mod tests {
    use super::sig3;

    #[test]
    fn three_significant_figures() {
        assert_eq!(sig3(98765.4), "98765");
        assert_eq!(sig3(12.345), "12.3");
        assert_eq!(sig3(0.012345), "0.0123");
        assert_eq!(sig3(1.5e7), "1.50e7");
    }
}
