//! `report.html` of a study on the quarter car, the half car or a general model
//! (docs/models.md#studies): the cases and their indices, every quantity's RMS, the modes by
//! the model's own DoF names, the road and the inputs. The full car's figures (its plan view
//! with the battery positions, its heave–roll–pitch panels, comfort and road holding per
//! corner) do not apply and are left out.

use super::{esc, inline_svg, road_text, sig, Options, CSS};
use crate::config::ProfileInfo;
use crate::error::UserError;
use crate::family_output::terminal;
use crate::figures::{self, Formats};
use crate::output::{self, base_name};
use ridespec::model::Family;
use ridespec::study::{Study, StudyResult};
use std::fmt::Write as _;

/// Writes `report.html` of a family study; returns the paths written.
pub fn write_family(
    set: &output::OutputSet,
    study: &Study,
    profile: Option<&ProfileInfo>,
    result: &StudyResult,
    dofs: &[(String, bool)],
    opts: Options,
) -> Result<Vec<String>, UserError> {
    let mut names = Vec::new();
    let figure = if opts.figures {
        let (svg, png) =
            figures::family::render(result, opts.formats != Formats::Svg).map_err(UserError)?;
        let id = figures::family::ID;
        if opts.formats != Formats::Png {
            set.write(&format!("figures/{id}.svg"), svg.as_bytes())?;
            names.push(format!("figures/{id}.svg"));
        }
        if let Some(png) = png {
            set.write(&format!("figures/{id}.png"), &png)?;
            names.push(format!("figures/{id}.png"));
        }
        Some(svg)
    } else {
        None
    };
    let html = html(study, profile, result, dofs, figure.as_deref());
    set.write("report.html", html.as_bytes())?;
    names.push("report.html".into());
    Ok(names)
}

fn html(
    study: &Study,
    profile: Option<&ProfileInfo>,
    r: &StudyResult,
    dofs: &[(String, bool)],
    figure: Option<&str>,
) -> String {
    let Some(fam) = &study.family else {
        return String::new();
    };
    let mut h = String::with_capacity(1 << 16);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>ridespec report: {name}</title>\n<style>\n{font}\n{CSS}</style>\n</head>\n<body>\n<main>\n",
        name = esc(&study.name),
        font = figures::font_face("font/ttf", "truetype", figures::FONT_BYTES),
    );
    let moves = match &fam.model {
        Family::QuarterCar(_) => "It has nothing to move: the study has one case, the vehicle as it is.".to_string(),
        Family::HalfCar(_) => "Each case moves its battery along the centre line to <code>battery_e_m</code> = e.".to_string(),
        Family::General(_) => format!(
            "Each case moves its payload <code>{}</code> to (x, y) = (e, f) in the model's coordinates.",
            esc(fam.moved_payload())
        ),
    };
    let _ = write!(
        h,
        "<h1>Ride study <code>{}</code></h1>\n<p class=\"lede\">The <b>{}</b> model ({} DoF: {}), {} case(s) × {} speeds ({}–{} m/s) × {} frequencies. ridespec {}.</p>\n<p>{moves} Figures that draw the full car (its plan view, heave–roll–pitch panels, seat comfort and road holding per corner) do not apply to this model and are left out; the RMS of the headline index set's quantities against speed is drawn below, and the tables and the CSV files hold every result (docs/models.md#studies).</p>\n",
        esc(&study.name),
        fam.kind(),
        dofs.len(),
        dofs.iter().map(|(n, _)| format!("<code>{}</code>", esc(n))).collect::<Vec<_>>().join(", "),
        study.cases.len(),
        study.speeds_mps.len(),
        study.speeds_mps.first().copied().unwrap_or(0.0),
        study.speeds_mps.last().copied().unwrap_or(0.0),
        r.freqs_hz.len(),
        env!("CARGO_PKG_VERSION"),
    );
    h.push_str("<nav><a href=\"#ranking\">Ranking</a><a href=\"#rms\">RMS</a><a href=\"#modes\">Modes</a><a href=\"#inputs\">Inputs</a></nav>\n");

    // Ranking: every index set under the study's aggregation.
    let sets: Vec<&ridespec::study::VibrationIndex> = r
        .indices
        .iter()
        .filter(|i| i.aggregation == r.aggregation)
        .collect();
    let _ = write!(
        h,
        "<h2 id=\"ranking\">Cases and indices</h2>\n<p>Each index sums, over its quantities, each case's RMS ({} over speeds) normalised across the cases as (x − min)/(max − min); rank 1 has the least vibration. RMS is about the static equilibrium.</p>\n<div class=\"scroll\"><table>\n<tr><th>case</th><th class=\"l\">name</th><th>e m</th><th>f m</th>",
        r.aggregation.name()
    );
    for s in &sets {
        let _ = write!(
            h,
            "<th>index <code>{}</code> ({})</th><th>rank</th>",
            esc(&s.set),
            s.quantities
                .iter()
                .map(|q| esc(q))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    h.push_str("</tr>\n");
    for (c, case) in r.cases.iter().enumerate() {
        let best = sets.first().is_some_and(|s| s.rank[c] == 1) && r.cases.len() > 1;
        let _ = write!(
            h,
            "<tr{}><td>{}</td><td class=\"l\">{}</td><td>{:.3}</td><td>{:.3}</td>",
            if best { " class=\"best\"" } else { "" },
            case.number,
            esc(&case.case.name),
            case.case.e_m,
            case.case.f_m
        );
        for s in &sets {
            let _ = write!(h, "<td>{:.3}</td><td>{}</td>", s.index[c], s.rank[c]);
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table></div>\n");

    // Every quantity's mean RMS over speeds.
    h.push_str("<h2 id=\"rms\">RMS, mean over speeds</h2>\n<div class=\"scroll\"><table>\n<tr><th>case</th>");
    for (q, u) in r.quantities.iter().zip(&r.units) {
        let (_, unit) = terminal(1.0, *u);
        let _ = write!(h, "<th><code>{}</code> {unit}</th>", esc(&base_name(q, *u)));
    }
    h.push_str("</tr>\n");
    for (c, case) in r.cases.iter().enumerate() {
        let _ = write!(h, "<tr><td>{}</td>", case.number);
        for (k, u) in r.units.iter().enumerate() {
            let (x, _) = terminal(r.mean_rms(c, k), *u);
            let _ = write!(h, "<td>{}</td>", sig(x, 4));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table></div>\n<p>Per speed: <code>rms.csv</code>; PSDs at the report speeds: <code>psd.csv</code>; spectral statistics: <code>stats.csv</code>.</p>\n");

    if let Some(svg) = figure {
        let title = "RMS against speed, every case";
        let _ = writeln!(
            h,
            "<figure>{}<figcaption><b>{title}.</b> The headline index set's quantities (at most four), RMS about the static equilibrium at every speed of the sweep, one line a case.</figcaption></figure>",
            inline_svg(svg, figures::family::ID, title)
        );
    }

    // Modes of case 1.
    if let Some(c0) = r.cases.first() {
        h.push_str("<h2 id=\"modes\">Modes of case 1</h2>\n<table>\n<tr><th>mode</th><th>frequency Hz</th><th>damping ratio</th><th class=\"l\">dominant DoF</th><th>energy share</th></tr>\n");
        for (k, m) in c0.modal.modes.iter().enumerate() {
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"l\"><code>{}</code></td><td>{}</td></tr>",
                k + 1,
                sig(m.freq_hz, 4),
                sig(m.damping_ratio, 3),
                esc(dofs.get(m.dominant_dof).map_or("?", |d| d.0.as_str())),
                sig(m.dominant_share, 3)
            );
        }
        h.push_str(
            "</table>\n<p>Every case: <code>modes.csv</code>, <code>mode_shapes.csv</code>.</p>\n",
        );
    }

    // Inputs.
    let _ = write!(
        h,
        "<h2 id=\"inputs\">Inputs</h2>\n<ul class=\"conv\"><li>Road: {}</li><li>Speeds: {} from {} to {} m/s; PSDs kept at {} m/s.</li><li>Frequency grid: {} points, {}–{} Hz; RMS integrated over {}.</li></ul>\n",
        road_text(study, profile),
        study.speeds_mps.len(),
        study.speeds_mps.first().copied().unwrap_or(0.0),
        study.speeds_mps.last().copied().unwrap_or(0.0),
        study.report_speeds_mps.iter().map(|v| sig(*v, 3)).collect::<Vec<_>>().join(", "),
        study.grid.points,
        study.grid.f_min_hz,
        study.grid.f_max_hz,
        study.integration_band_hz.map_or("the whole grid".to_string(), |(a, b)| format!("{a}–{b} Hz")),
    );
    h.push_str("</main>\n</body>\n</html>\n");
    h
}
