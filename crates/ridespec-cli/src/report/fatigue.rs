//! The report's fatigue section (docs/fatigue.md) when the study file has a `[fatigue]` table:
//! the S–N curves and the speed distribution, then per case and quantity (the mount and tyre
//! forces, and any other quantity the table assesses) the damage rate and life over the speed
//! distribution by every method side by side, and the life at each report speed. Every number
//! is the library's ([`StudyFatigue`]); fatigue.csv has the same numbers in full precision.

use super::decisions::sig;
use super::esc;
use ridespec::fatigue::{life_s, StudyFatigue, WeightSource};
use ridespec::study::Study;
use std::fmt::Write as _;

/// A life in hours, three significant figures (`∞` when nothing is damaged).
fn hours(rate_per_s: f64) -> String {
    sig(life_s(rate_per_s) / 3600.0, 3)
}

/// The index of the sweep speed equal to `v`.
fn speed_index(f: &StudyFatigue, v: f64) -> Option<usize> {
    f.speeds_mps
        .iter()
        .position(|&s| (s - v).abs() <= 1e-9 * v.abs().max(1.0))
}

/// Writes the section into `h`; nothing when the study computed no fatigue.
pub fn section(h: &mut String, study: &Study, f: Option<&StudyFatigue>) {
    let Some(f) = f else {
        return;
    };
    let over = match f.weight_source {
        WeightSource::Fatigue => "<code>fatigue.speed_weights</code>",
        WeightSource::Study => "<code>index.speed_weights</code>",
        WeightSource::Uniform => "uniform weights (every speed of the sweep the same time)",
    };
    let mean_v = f.mean_speed_mps();
    let _ = write!(
        h,
        "<h2 id=\"fatigue\">Fatigue (spectral, Basquin S–N)</h2>\n<p>Each quantity the <code>[fatigue]</code> table assesses (by default every force: the tyre forces and a mounted battery's mount forces) is taken as a zero-mean stationary Gaussian process with the study's response PSD; a spectral method gives the rate of rainflow cycles and the density of their ranges, and Miner's sum over the S–N curve N·S<sup>k</sup> = C (S the range) gives the damage rate D (1/s of driving) and the life 1/D. Over the speed distribution the damage rate is Σ w<sub>s</sub>·D<sub>s</sub> with the time fractions w<sub>s</sub> of {over}, mean speed {} m/s. Narrow-band is an upper bound of the rainflow damage for a Gaussian process; Dirlik and Tovo–Benasciutti are closer to a rainflow count for a broad band (docs/fatigue.md). Read the lives as a comparison between cases and methods for one S–N curve: a damage rate scales as σ<sup>k</sup>. fatigue.csv has every case, quantity, speed and method.</p>\n",
        sig(mean_v, 3),
    );
    h.push_str("<div class=\"scroll\"><table id=\"table-fatigue-curves\">\n<tr><th class=\"l\">quantity</th><th>k</th><th>C</th></tr>\n");
    for (q, c) in f.quantities.iter().zip(&f.curves) {
        let _ = writeln!(
            h,
            "<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td></tr>",
            esc(q),
            sig(c.k(), 3),
            sig(c.c(), 3),
        );
    }
    h.push_str("</table></div>\n");

    // Over the speed distribution: damage rate and life, each method side by side.
    let _ = write!(
        h,
        "<h3>Over the speed distribution</h3>\n<div class=\"scroll\"><table id=\"table-fatigue\">\n<tr><th>case</th><th class=\"l\">battery position</th><th class=\"l\">quantity</th>"
    );
    for m in &f.methods {
        let _ = write!(
            h,
            "<th>{0} damage rate (1/s)</th><th>{0} life (h)</th>",
            m.name()
        );
    }
    h.push_str("</tr>\n");
    for c in &f.cases {
        let name = study
            .cases
            .get(c.number.saturating_sub(1))
            .map_or("", |k| k.name.as_str());
        for (q, quantity) in f.quantities.iter().enumerate() {
            let _ = write!(
                h,
                "<tr><td>{}</td><td class=\"l\">{}</td><td class=\"l\">{}</td>",
                c.number,
                esc(name),
                esc(quantity)
            );
            for &d in c.aggregate_per_s.get(q).into_iter().flatten() {
                let _ = write!(h, "<td>{}</td><td>{}</td>", sig(d, 3), hours(d));
            }
            h.push_str("</tr>\n");
        }
    }
    h.push_str("</table></div>\n");

    // The life at each report speed of the sweep.
    let report: Vec<(usize, f64)> = study
        .report_speeds_mps
        .iter()
        .filter_map(|&v| speed_index(f, v).map(|s| (s, v)))
        .collect();
    if report.is_empty() {
        return;
    }
    h.push_str("<h3>At the report speeds</h3>\n<div class=\"scroll\"><table id=\"table-fatigue-speeds\">\n<tr><th>case</th><th class=\"l\">quantity</th><th>speed (m/s)</th>");
    for m in &f.methods {
        let _ = write!(h, "<th>{} life (h)</th>", m.name());
    }
    h.push_str("</tr>\n");
    for c in &f.cases {
        for (q, quantity) in f.quantities.iter().enumerate() {
            for &(s, v) in &report {
                let _ = write!(
                    h,
                    "<tr><td>{}</td><td class=\"l\">{}</td><td>{}</td>",
                    c.number,
                    esc(quantity),
                    sig(v, 3)
                );
                let rates = c.damage_rate_per_s.get(q).and_then(|per| per.get(s));
                for &d in rates.into_iter().flatten() {
                    let _ = write!(h, "<td>{}</td>", hours(d));
                }
                h.push_str("</tr>\n");
            }
        }
    }
    h.push_str("</table></div>\n");
}
