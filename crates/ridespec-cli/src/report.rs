//! `figures/` and `report.html`: what a person opens after a study.
//!
//! The report is one self-contained HTML file: inline CSS, the figures as inline SVG, the
//! embedded font as a data URL, no scripts and nothing fetched from a network.

use crate::config::ProfileInfo;
use crate::error::UserError;
use crate::figures::{self, Formats, Kind, Rendered};
use crate::output;
use ridespec::model::Formulation;
use ridespec::study::{Study, StudyResult};
use std::fmt::Write as _;

mod decisions;
mod family;
mod fatigue;

pub use decisions::{sig, BatteryTestReport};
pub use family::write_family;

/// What the study run hands the report besides its result: the rank stability
/// (ranking.csv), the battery test comparison (with `--battery-test`) and the study under the
/// other formulation (with `--compare-formulations`).
#[derive(Clone, Copy, Default)]
pub struct Extras<'a> {
    /// Rank stability of every index set.
    pub stability: Option<&'a ridespec::study::RankStability>,
    /// The battery against its test profile.
    pub battery_test: Option<&'a BatteryTestReport>,
    /// The study under the other formulation.
    pub other: Option<&'a StudyResult>,
    /// The fatigue of a study with a `[fatigue]` table.
    pub fatigue: Option<&'a ridespec::fatigue::StudyFatigue>,
}

/// The study under the other formulation when `--compare-formulations` asks for it.
///
/// # Errors
/// The other formulation's run fails.
pub fn other_formulation(study: &Study, opts: Options) -> Result<Option<StudyResult>, UserError> {
    if !opts.compare {
        return Ok(None);
    }
    study
        .run_other_formulation(ridespec::study::PsdSpeeds::Report, &|_| {})
        .map(Some)
        .map_err(|e| UserError(format!("--compare-formulations: {e}")))
}

/// What to write besides the CSV files.
#[derive(Debug, Clone, Copy)]
pub struct Options {
    /// Draw figures (false with `--no-figures`).
    pub figures: bool,
    /// Which figure files to write.
    pub formats: Formats,
    /// Also run the study under the other formulation and compare (`--compare-formulations`).
    pub compare: bool,
}

/// Draws the figures (unless switched off), writes them under `figures/` of the output set and
/// writes `report.html`. Returns the paths written, relative to `--out`.
pub fn write(
    set: &output::OutputSet,
    study: &Study,
    profile: Option<&ProfileInfo>,
    result: &StudyResult,
    opts: Options,
    extras: Extras,
) -> Result<Vec<String>, UserError> {
    let compare = extras.other;
    let mut names = Vec::new();
    let rendered = if opts.figures {
        let input = figures::Input::new(study, result, profile, compare, extras.stability);
        let rendered = figures::render_all(&input, opts.formats).map_err(UserError)?;
        let mut files: Vec<(String, &[u8])> = Vec::new();
        for r in &rendered {
            if opts.formats != Formats::Png {
                files.push((format!("{}.svg", r.kind.id()), r.svg.as_bytes()));
            }
            if let Some(png) = &r.png {
                files.push((format!("{}.png", r.kind.id()), png));
            }
        }
        use rayon::prelude::*;
        files
            .par_iter()
            .map(|(name, bytes)| set.write(&format!("figures/{name}"), bytes))
            .collect::<Result<Vec<()>, UserError>>()?;
        names.extend(files.iter().map(|(n, _)| format!("figures/{n}")));
        rendered
    } else {
        Vec::new()
    };
    let html = html(study, profile, result, extras, &rendered);
    set.write("report.html", html.as_bytes())?;
    names.push("report.html".into());
    Ok(names)
}

/// `s` for HTML text and attribute values: markup escaped, control characters written as
/// visible `\u{..}` escapes.
fn esc(s: &str) -> String {
    let s = crate::error::printable(s);
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '&' => o.push_str("&amp;"),
            '"' => o.push_str("&quot;"),
            c => o.push(c),
        }
    }
    o
}

/// The SVG as it goes inline: the fixed pixel size replaced by a scalable one, and without its
/// embedded font subset (the report embeds the full font once).
fn inline_svg(svg: &str, id: &str, title: &str) -> String {
    let svg = figures::without_font(svg);
    let body = svg.trim_start();
    let end = body.find('>').unwrap_or(0);
    let head = &body[..end];
    let view_box = head
        .split("viewBox=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .unwrap_or("0 0 1200 800");
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"{view_box}\" id=\"svg-{id}\" role=\"img\" aria-label=\"{}\" preserveAspectRatio=\"xMidYMid meet\">{}",
        esc(title),
        &body[end + 1..]
    )
}

struct FigText {
    title: &'static str,
    caption: &'static str,
}

fn fig_text(kind: Kind, profile: bool) -> FigText {
    match kind {
        Kind::Road if profile => FigText {
            title: "The road (paper Fig. 2)",
            caption: "Both tracks of the profile (min/max envelope per pixel column) and their estimated spatial PSDs over the ISO 8608 class bands (class k spans half to twice its mean, slope −2). Read the class from the band the PSD sits in; where the two tracks differ the road excites roll.",
        },
        Kind::Road => FigText {
            title: "The road (paper Fig. 2)",
            caption: "The study's track spatial PSD within its band, over the ISO 8608 class bands (class k spans half to twice its mean, slope −2). A formula road is one straight line in a class band; both tracks coincide.",
        },
        Kind::BatteryPositions => FigText {
            title: "Battery positions (paper Fig. 3)",
            caption: "Top view: x forward to the right, y left upwards, equal scales. Black rectangles are the wheels (corners 1 FR, 2 FL, 3 RR, 4 RL), the cross the body CG. Each disc is one case's battery position (e, f), numbered by case.",
        },
        Kind::PsdSpeeds => FigText {
            title: "Response PSD at the report speeds (paper Figs. 5 and 7)",
            caption: "Heave, roll and pitch PSD of case 1, one line per report speed, log–log. Dashed verticals are the body natural frequencies, dotted brown ones the wheel hop and tramp modes (about 10 Hz). The response is large at low frequency (the road's PSD falls as 1/n²) and falls with speed at a fixed frequency; peaks that stay at one frequency for every speed are vehicle resonances.",
        },
        Kind::PsdMap => FigText {
            title: "Response PSD over speed and frequency (paper Fig. 5, as a map)",
            caption: "The same PSDs at every speed of the sweep, colour on a log scale (six decades). White dashed verticals are the body modes: vehicle resonances stand still. Road-driven features move with speed: the red dotted line is the wheelbase filter, where rear and front inputs cancel (heave at f = v/2L, pitch at f = v/L).",
        },
        Kind::Frf => FigText {
            title: "Frequency response (paper Fig. 6)",
            caption: "FRF magnitude of heave (m/m), roll and pitch (rad/m) of case 1 from each road input u1…u4, log–log, with the body natural frequencies dashed and the wheel hop and tramp modes dotted. Mirror-image inputs (u1/u2, u3/u4) coincide in heave and pitch on a symmetric car and are drawn dashed for the second of each pair; they are opposite in roll.",
        },
        Kind::RmsVsSpeed => FigText {
            title: "RMS against speed (paper Fig. 8)",
            caption: "RMS about the static equilibrium against speed, one line per battery case. Read which speeds excite the body modes (local maxima) and how the battery position changes heave, roll and pitch. On a car symmetric about its x-axis, mirror-image batteries (f → −f) give the same heave and pitch and their lines coincide: the second of each pair is marked with circles, and the legend says which case it equals.",
        },
        Kind::StaticRms => FigText {
            title: "Static equilibrium and RMS per case (paper Fig. 9)",
            caption: "(a)–(c) the static equilibrium δ = K⁻¹W of heave, roll and pitch as the difference from case 1 (case 1's value in each panel's title; from the unloaded springs, pitch nose-down positive, roll right-side-down positive) and (d)–(f) the change of the RMS about it (mean over speeds) against case 1, percent. Lateral offsets (f ≠ 0) shift roll; longitudinal ones (e) shift pitch.",
        },
        Kind::Index => FigText {
            title: "Compound vibration index, ranked (paper Fig. 10)",
            caption: "Each bar sums the normalised RMS (x − min)/(max − min) of heave, roll and pitch; its segments show each quantity's share. Rank 1 (top) has the least vibration. Mirror-image cases share a rank.",
        },
        Kind::BatteryComfort => FigText {
            title: "Battery and comfort index, ranked",
            caption: "The second index set (battery acceleration and seat acceleration), in the paper's min–max form: each segment is one quantity's (x − min)/(max − min) across these cases. The normalisation stretches any spread to 0–1; the table above gives the absolute spread and each case's change against case 1.",
        },
        Kind::Comfort => FigText {
            title: "Seat comfort against speed (ISO 2631-1)",
            caption: "(a) The vibration total value of the seat surface (Wk vertical, We roll and pitch, factors 1, 0.63, 0.4) over the Annex C categories, whose bands are shaded; (b) the Wk-weighted vertical seat acceleration alone. One line per case; a case that coincides with an earlier one (a mirror image) is marked with circles.",
        },
        Kind::RoadHolding => FigText {
            title: "Road holding against speed",
            caption: "(a) The road-holding margin F_static/σ_F of the tyre with the smallest one: the static load in standard deviations of the dynamic tyre force (a margin of 3 is a lift-off probability of 0.13 % under a Gaussian load); (b) the RMS suspension travel of the corner that travels most. Low margins and large travel are where grip and the bump stops decide.",
        },
        Kind::RankStability => FigText {
            title: "Rank stability of every index set",
            caption: "One panel per index set: for each case, the fraction of perturbations (one other case left out, the road band's lower edge, the road class, random vehicles) under which it keeps its rank under the paper's min–max index. A ~ before the case marks a rank that is not stable (ranking.csv).",
        },
        Kind::ModeShapes => FigText {
            title: "Body mode shapes",
            caption: "The three body modes of case 1 on the top view. Colour is the mode's vertical displacement z + y·φ − x·θ (real part, normalised; red up, blue down) and the dashed line the nodal line where the body does not move: across the car for pitch, along it for roll, off the body for heave.",
        },
        Kind::Formulations => FigText {
            title: "Formulation comparison",
            caption: "Change of each case's mean RMS when the paper's equations are used as printed (docs/conventions.md#inconsistencies) instead of the consistent ones, percent.",
        },
    }
}

const CSS: &str = r#"
:root { --ink:#1d2430; --muted:#5a6472; --rule:#d9dee5; --accent:#1f77b4; }
* { box-sizing:border-box; }
body { font-family:"DejaVu Sans",sans-serif; color:var(--ink); margin:0; background:#fff; line-height:1.45; font-size:15px; }
main { max-width:1180px; margin:0 auto; padding:24px 28px 60px; }
h1 { font-size:1.7em; margin:0.2em 0 0.1em; }
h2 { font-size:1.3em; border-bottom:2px solid var(--rule); padding-bottom:4px; margin-top:2em; }
h3 { font-size:1.05em; margin:1.2em 0 0.4em; }
p.lede { color:var(--muted); margin-top:0; }
nav { font-size:0.9em; margin:1em 0; }
nav a { margin-right:0.9em; color:var(--accent); text-decoration:none; }
table { border-collapse:collapse; margin:0.6em 0 1em; font-size:0.9em; }
.scroll { overflow-x:auto; }
th, td { border-bottom:1px solid var(--rule); padding:4px 7px; text-align:right; white-space:nowrap; }
th { background:#f3f5f8; font-weight:bold; white-space:normal; vertical-align:bottom; font-size:0.92em; }
td.l { min-width:10em; }
td.l, th.l { text-align:left; white-space:normal; }
tr.best td { background:#eef7ee; }
.headline { display:grid; grid-template-columns:repeat(auto-fit,minmax(230px,1fr)); gap:12px; margin:1em 0; }
.card { border:1px solid var(--rule); border-radius:6px; padding:10px 14px; }
.card .k { color:var(--muted); font-size:0.85em; }
.card .v { font-size:1.25em; font-weight:bold; }
figure { margin:1.6em 0; break-inside:avoid; page-break-inside:avoid; }
figure svg { width:100%; height:auto; display:block; border:1px solid var(--rule); }
figcaption { font-size:0.92em; color:var(--muted); margin-top:6px; }
figcaption b { color:var(--ink); }
code { font-family:"DejaVu Sans Mono",monospace; background:#f3f5f8; padding:0 3px; }
ul.conv li { margin:0.25em 0; }
p.caveat { border-left:4px solid #e0a030; background:#fdf7ec; padding:6px 10px; }
@media (max-width: 900px) { main { padding:14px; } body { font-size:14px; } table { font-size:0.8em; } th, td { padding:3px 4px; } td.l { min-width:7em; } }
@media print {
  @page { size:A4; margin:14mm; }
  body { font-size:10.5pt; }
  main { max-width:none; padding:0; }
  nav { display:none; }
  figure { break-inside:avoid; page-break-inside:avoid; }
  figure svg { max-height:230mm; width:auto; max-width:100%; margin:0 auto; border:none; }
  h2 { break-after:avoid; page-break-after:avoid; }
  table { break-inside:auto; } tr { break-inside:avoid; }
}
"#;

fn mean_rms(r: &StudyResult, case: usize, col: Option<usize>) -> f64 {
    col.map_or(f64::NAN, |k| {
        let rows = &r.cases[case].rms;
        rows.iter().map(|row| row[k]).sum::<f64>() / rows.len().max(1) as f64
    })
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

fn road_text(study: &Study, profile: Option<&ProfileInfo>) -> String {
    let road = output::road_json(study, profile);
    let class = match profile {
        Some(p) => format!(
            "two-track profile <code>{}</code> ({:.0} m at {} m spacing, SHA-256 {}…), spectra by {} (resolved from {:.4} cycles/m, at least {:.0} degrees of freedom per band)",
            esc(&p.path.display().to_string()),
            p.length_m,
            p.dx_m,
            &p.sha256[..12.min(p.sha256.len())],
            esc(&p.estimate.description),
            p.estimate.coverage.lowest_resolved_cpm,
            p.estimate.min_dof
        ),
        None => road["right"]["iso8608_class"]
            .as_str()
            .map_or("a custom track PSD".to_string(), |c| {
                format!("ISO 8608 class {c} (mean), Gd(n) = Gd(n0)·(n/n0)^−2, n0 = 0.1 cycles/m")
            }),
    };
    let coh = road["coherence"]["kind"].as_str().unwrap_or("?");
    format!(
        "{class}; band {}–{} cycles/m; {} left/right coherence.",
        study.road.band_cpm.0,
        study.road.band_cpm.1,
        if profile.is_some() && coh == "estimated from the profile" {
            "complex, estimated from the profile,"
        } else {
            coh
        }
    )
}

fn html(
    study: &Study,
    profile: Option<&ProfileInfo>,
    r: &StudyResult,
    extras: Extras,
    figs: &[Rendered],
) -> String {
    let compare = extras.other;
    let idx = r.index();
    let car = &study.vehicle;
    let cols = [
        r.column("heave_m"),
        r.column("roll_rad"),
        r.column("pitch_rad"),
    ];
    let mut h = String::with_capacity(4 << 20);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>ridespec report: {name}</title>\n<style>\n{font}\n{CSS}</style>\n</head>\n<body>\n<main>\n",
        name = esc(&study.name),
        font = figures::font_face("font/ttf", "truetype", figures::FONT_BYTES),
    );
    let _ = write!(
        h,
        "<h1>Ride study <code>{}</code></h1>\n<p class=\"lede\">{} battery cases × {} speeds ({}–{} m/s) × {} frequencies, <b>{}</b> formulation. ridespec {}.</p>\n",
        esc(&study.name),
        study.cases.len(),
        study.speeds_mps.len(),
        study.speeds_mps.first().copied().unwrap_or(0.0),
        study.speeds_mps.last().copied().unwrap_or(0.0),
        r.freqs_hz.len(),
        study.formulation.name(),
        env!("CARGO_PKG_VERSION"),
    );
    let model = study.vehicle.model_name();
    if model != ridespec::model::ModelName::FullCar || !study.vehicle.payloads.is_empty() {
        // docs/conventions.md#family: which member of the model family ran.
        let _ = writeln!(
            h,
            "<p>Model <b>{model}</b> ({} DoF), {} payload(s) (docs/conventions.md#family).</p>",
            study.vehicle.n_dofs(),
            study.vehicle.payloads.len()
        );
    }
    h.push_str("<nav><a href=\"#headline\">Headline</a><a href=\"#ranking\">Ranking</a><a href=\"#comfort\">Comfort</a><a href=\"#road-holding\">Road holding</a>");
    if extras.fatigue.is_some() {
        h.push_str("<a href=\"#fatigue\">Fatigue</a>");
    }
    h.push_str("<a href=\"#rank-stability\">Rank stability</a><a href=\"#modes\">Modes</a><a href=\"#figures\">Figures</a><a href=\"#inputs\">Inputs</a>");
    if compare.is_some() {
        h.push_str("<a href=\"#formulations\">Formulations</a>");
    }
    h.push_str("<a href=\"#conventions\">Conventions</a></nav>\n");

    // Headline.
    let best = (0..r.cases.len())
        .filter(|&c| idx.rank[c] == 1)
        .collect::<Vec<_>>();
    let worst_rank = idx.rank.iter().copied().max().unwrap_or(1);
    let worst = (0..r.cases.len())
        .filter(|&c| idx.rank[c] == worst_rank)
        .collect::<Vec<_>>();
    let list = |cs: &[usize]| {
        cs.iter()
            .map(|&c| {
                format!(
                    "case {} ({})",
                    r.cases[c].number,
                    esc(&r.cases[c].case.name)
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let peak = |q: usize| -> String {
        let Some(k) = cols[q] else {
            return "–".into();
        };
        let c0 = &r.cases[0];
        let (s, v) =
            c0.rms
                .iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |(bs, bv), (s, row)| {
                    if row[k] > bv {
                        (s, row[k])
                    } else {
                        (bs, bv)
                    }
                });
        let scale = if q == 0 { 1e3 } else { DEG };
        format!(
            "{:.3} {} at {} m/s",
            scale * v,
            if q == 0 { "mm" } else { "deg" },
            r.speeds_mps.get(s).copied().unwrap_or(0.0)
        )
    };
    let modes = r.cases[0]
        .modal
        .modes
        .iter()
        .filter(|m| m.dominant_dof < 3)
        .map(|m| {
            format!(
                "{} {:.2} Hz",
                ["heave", "roll", "pitch"][m.dominant_dof],
                m.freq_hz
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    let _ = write!(
        h,
        "<h2 id=\"headline\">Headline results</h2>\n<div class=\"headline\">\
<div class=\"card\"><div class=\"k\">Least vibration (rank 1, index <code>{set}</code>)</div><div class=\"v\">{best}</div></div>\
<div class=\"card\"><div class=\"k\">Most vibration (rank {worst_rank})</div><div class=\"v\">{worst}</div></div>\
<div class=\"card\"><div class=\"k\">Case 1 peak heave RMS</div><div class=\"v\">{ph}</div></div>\
<div class=\"card\"><div class=\"k\">Case 1 peak roll / pitch RMS</div><div class=\"v\">{pr}; {pp}</div></div>\
<div class=\"card\"><div class=\"k\">Case 1 body modes</div><div class=\"v\">{modes}</div></div>\
<div class=\"card\"><div class=\"k\">Case 1 seat comfort at {hv} m/s (ISO 2631-1)</div><div class=\"v\">{comfort}</div></div>\
<div class=\"card\"><div class=\"k\">Smallest road-holding margin, case 1</div><div class=\"v\">{margin}</div></div>\
</div>\n<p>The index sums, over heave, roll and pitch, each case's RMS ({agg} over speeds) normalised across the cases as (x − min)/(max − min); rank 1 has the least vibration. <b>It is min–max normalised across this case set</b>, so it stretches any spread to the range 0–1: the cases' heave, roll and pitch RMS differ by at most {spread} (<a href=\"#index-spread\">absolute spread</a>). RMS is about the static equilibrium.</p>\n",
        set = esc(&idx.set),
        best = list(&best),
        worst = list(&worst),
        ph = peak(0),
        pr = peak(1),
        pp = peak(2),
        agg = idx.aggregation.name(),
        hv = sig(study.headline_speed_mps(), 3),
        comfort = r
            .speeds_mps
            .iter()
            .position(|&v| (v - study.headline_speed_mps()).abs() < 1e-9 * v.abs().max(1.0))
            .and_then(|s| r.cases.first().and_then(|c| c.comfort.get(s)))
            .map_or("–".into(), |x| format!(
                "{} m/s², {}",
                sig(x.vibration_total_value_m_s2, 3),
                x.category.label()
            )),
        margin = r.cases.first().map_or("–".into(), |c| {
            let (m, v) = c.road_holding.iter().fold((f64::INFINITY, 0.0), |acc, row| {
                let m = row.road_holding_margin[row.worst_corner()];
                if m < acc.0 {
                    (m, row.speed_mps)
                } else {
                    acc
                }
            });
            format!("{} σ at {} m/s", sig(m, 3), sig(v, 3))
        }),
        spread = idx
            .quantities
            .iter()
            .zip(idx.spread())
            .map(|(q, sp)| format!(
                "{} {} %",
                r.column(q)
                    .and_then(|k| r.units.get(k).copied())
                    .map_or(q.clone(), |u| output::base_name(q, u)),
                sig(sp.pct_of_case_1, 2)
            ))
            .collect::<Vec<_>>()
            .join(", "),
    );

    // Ranked table.
    let mut order: Vec<usize> = (0..r.cases.len()).collect();
    order.sort_by(|&a, &b| idx.rank[a].cmp(&idx.rank[b]).then(a.cmp(&b)));
    h.push_str("<h2 id=\"ranking\">Cases ranked</h2>\n<div class=\"scroll\"><table id=\"table-ranking\">\n<tr><th>rank</th><th>case</th><th class=\"l\">battery position</th><th>e (m)</th><th>f (m)</th><th>static heave (mm)</th><th>static roll (deg)</th><th>static pitch (deg)</th><th>heave RMS (mm)</th><th>roll RMS (deg)</th><th>pitch RMS (deg)</th><th>index</th><th>Δ heave (%)</th><th>Δ roll (%)</th><th>Δ pitch (%)</th></tr>\n");
    for &c in &order {
        let cr = &r.cases[c];
        let pct = |q: usize| {
            idx.change_pct
                .get(c)
                .and_then(|v| v.get(q))
                .map_or("–".into(), |p| format!("{p:+.2}"))
        };
        let _ = writeln!(
            h,
            "<tr{}><td>{}</td><td>{}</td><td class=\"l\">{}</td><td>{:.2}</td><td>{:.2}</td><td>{:.2}</td><td>{:.4}</td><td>{:.4}</td><td>{:.3}</td><td>{:.4}</td><td>{:.4}</td><td>{:.3}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            if idx.rank[c] == 1 { " class=\"best\"" } else { "" },
            idx.rank[c],
            cr.number,
            esc(&cr.case.name),
            cr.case.e_m,
            cr.case.f_m,
            1e3 * cr.static_q[0],
            DEG * cr.static_q[1],
            DEG * cr.static_q[2],
            1e3 * mean_rms(r, c, cols[0]),
            DEG * mean_rms(r, c, cols[1]),
            DEG * mean_rms(r, c, cols[2]),
            idx.index[c],
            pct(0),
            pct(1),
            pct(2),
        );
    }
    let _ = writeln!(
        h,
        "</table></div>\n<p>RMS columns are the {} over speeds; Δ columns are the change of that RMS against case 1, in percent, which does not depend on which cases are in the set.</p>",
        idx.aggregation.name()
    );
    decisions::spread(&mut h, r);
    decisions::comfort(&mut h, study, r);
    decisions::battery_comfort(&mut h, r, figures::second_index(r));
    decisions::battery_test(&mut h, extras.battery_test);
    decisions::road_holding(&mut h, r);
    fatigue::section(&mut h, study, extras.fatigue);
    decisions::exceedance(&mut h, study, r);
    decisions::modes(&mut h, r);
    decisions::outputs(&mut h, r);
    decisions::rank_stability(&mut h, r, extras.stability);

    // Figures.
    h.push_str("<h2 id=\"figures\">Figures</h2>\n");
    if figs.is_empty() {
        h.push_str("<p>Figures were not drawn (<code>--no-figures</code>).</p>\n");
    }
    for (i, f) in figs.iter().enumerate() {
        let t = fig_text(f.kind, profile.is_some());
        let id = f.kind.id();
        let _ = write!(
            h,
            "<figure id=\"fig-{id}\">\n{}\n<figcaption><b>Figure {}. {}.</b> {} <span class=\"files\">(<code>figures/{id}.svg</code>, <code>.png</code>)</span></figcaption>\n</figure>\n",
            inline_svg(&f.svg, id, t.title),
            i + 1,
            t.title,
            t.caption,
        );
    }

    // Inputs.
    h.push_str("<h2 id=\"inputs\">Inputs</h2>\n");
    vehicle_table(&mut h, car);
    let _ = write!(
        h,
        "<h3>Road</h3>\n<p id=\"road\">{}</p>\n",
        road_text(study, profile)
    );
    h.push_str("<h3>Cases</h3>\n<div class=\"scroll\"><table id=\"table-cases\">\n<tr><th>case</th><th class=\"l\">battery position</th><th>e (m, forward)</th><th>f (m, left)</th></tr>\n");
    for c in &r.cases {
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td></tr>",
            c.number,
            esc(&c.case.name),
            c.case.e_m,
            c.case.f_m
        );
    }
    h.push_str("</table></div>\n");
    let grid = &study.grid;
    let _ = write!(
        h,
        "<h3>Analysis</h3>\n<p>Formulation <b>{}</b>{}. Speeds {}–{} m/s ({} speeds); PSDs kept at {} m/s. Frequency grid {} points, {}–{} Hz ({:?}); RMS integrated over {}. Index aggregation: {}.</p>\n",
        study.formulation.name(),
        if study.formulation == Formulation::Consistent {
            " (the paper's equations with the three corrections of docs/conventions.md#inconsistencies)"
        } else {
            " (the paper's equations exactly as printed, docs/conventions.md#inconsistencies)"
        },
        study.speeds_mps.first().copied().unwrap_or(0.0),
        study.speeds_mps.last().copied().unwrap_or(0.0),
        study.speeds_mps.len(),
        study.report_speeds_mps.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(", "),
        grid.points,
        grid.f_min_hz,
        grid.f_max_hz,
        grid.spacing,
        study
            .integration_band_hz
            .map_or("the whole grid".to_string(), |(a, b)| format!("{a}–{b} Hz")),
        study.aggregation.name(),
    );

    if let Some(other) = compare {
        formulation_section(&mut h, study, r, other);
    }

    h.push_str(CONVENTIONS);
    h.push_str("</main>\n</body>\n</html>\n");
    h
}

/// The `<h3>Vehicle</h3>` table of a report.
fn vehicle_table(h: &mut String, car: &ridespec::model::FullCar) {
    h.push_str("<h3>Vehicle</h3>\n<div class=\"scroll\"><table id=\"table-vehicle\">\n<tr><th class=\"l\">parameter</th><th>symbol</th><th>value</th><th class=\"l\">unit</th></tr>\n");
    let corners = |a: &[f64; 4]| {
        if a.iter().all(|&x| x == a[0]) {
            format!("{}", a[0])
        } else {
            a.iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join(" / ")
        }
    };
    let rows: Vec<(&str, &str, String, &str)> = vec![
        (
            "body mass (without battery)",
            "Mc",
            car.body_mass_kg.to_string(),
            "kg",
        ),
        ("battery mass", "Mb", car.battery.mass_kg.to_string(), "kg"),
        (
            "roll inertia",
            "Ixx",
            car.roll_inertia_kg_m2.to_string(),
            "kg·m²",
        ),
        (
            "pitch inertia",
            "Iyy",
            car.pitch_inertia_kg_m2.to_string(),
            "kg·m²",
        ),
        (
            "CG to front / rear axle",
            "a, b",
            format!("{}, {}", car.a_m, car.b_m),
            "m",
        ),
        (
            "CG to right / left wheels",
            "c, d",
            format!("{}, {}", car.c_m, car.d_m),
            "m",
        ),
        (
            "wheel mass (FR/FL/RR/RL)",
            "m_w",
            corners(&car.wheel_mass_kg),
            "kg",
        ),
        (
            "spring stiffness (FR/FL/RR/RL)",
            "k_s",
            corners(&car.spring_n_per_m),
            "N/m",
        ),
        (
            "damping (FR/FL/RR/RL)",
            "c_s",
            corners(&car.damper_n_s_per_m),
            "N·s/m",
        ),
        (
            "tyre stiffness (FR/FL/RR/RL)",
            "k_t",
            corners(&car.tyre_stiffness_n_per_m),
            "N/m",
        ),
        (
            "tyre damping (FR/FL/RR/RL)",
            "c_t",
            corners(&car.tyre_damping_n_s_per_m),
            "N·s/m",
        ),
    ];
    for (p, s, v, u) in rows {
        let _ = writeln!(
            h,
            "<tr><td class=\"l\">{p}</td><td>{s}</td><td>{}</td><td class=\"l\">{u}</td></tr>",
            esc(&v)
        );
    }
    h.push_str("</table></div>\n");
}

fn formulation_section(h: &mut String, study: &Study, r: &StudyResult, other: &StudyResult) {
    let (cons, printed) = if study.formulation == Formulation::Consistent {
        (r, other)
    } else {
        (other, r)
    };
    let (ic, ip) = (cons.index(), printed.index());
    h.push_str("<h2 id=\"formulations\">Consistent against paper-as-printed</h2>\n<p>The study was run twice (<code>--compare-formulations</code>): with the <b>consistent</b> equations and with the paper's equations <b>as printed</b>, which omit the heave–roll/pitch mass coupling of an offset battery, flip the sign of the battery's pitch moment, and use an input spectral matrix that describes a car driving backwards (docs/conventions.md#inconsistencies). The table gives each case's mean RMS under both and the change.</p>\n<div class=\"scroll\"><table id=\"table-formulations\">\n<tr><th>case</th><th>heave RMS (mm) consistent</th><th>as printed</th><th>Δ</th><th>roll RMS (deg) consistent</th><th>as printed</th><th>Δ</th><th>pitch RMS (deg) consistent</th><th>as printed</th><th>Δ</th><th>index consistent</th><th>as printed</th><th>rank consistent</th><th>as printed</th></tr>\n");
    let qs = ["heave_m", "roll_rad", "pitch_rad"];
    for c in 0..cons.cases.len().min(printed.cases.len()) {
        let _ = write!(h, "<tr><td>{}</td>", cons.cases[c].number);
        for (q, name) in qs.iter().enumerate() {
            let scale = if q == 0 { 1e3 } else { DEG };
            let a = mean_rms(cons, c, cons.column(name));
            let b = mean_rms(printed, c, printed.column(name));
            let _ = write!(
                h,
                "<td>{:.4}</td><td>{:.4}</td><td>{:+.1} %</td>",
                scale * a,
                scale * b,
                100.0 * (b - a) / a
            );
        }
        let _ = writeln!(
            h,
            "<td>{:.3}</td><td>{:.3}</td><td>{}</td><td>{}</td></tr>",
            ic.index[c], ip.index[c], ic.rank[c], ip.rank[c]
        );
    }
    h.push_str("</table></div>\n");
}

const CONVENTIONS: &str = "<h2 id=\"conventions\">Conventions in force (docs/conventions.md)</h2>\n<ul class=\"conv\">\n\
<li>Axes ISO 8855: x forward, y left, z up. Roll φ about +x (right side down positive), pitch θ about +y (nose down positive). A body point (x, y) moves vertically by z + y·φ − x·θ.</li>\n\
<li>Coordinates q = [z, φ, θ, z1, z2, z3, z4] from the unloaded springs, SI units (m, rad); corners 1 front right, 2 front left, 3 rear right, 4 rear left.</li>\n\
<li>Battery at (e, f) from the body CG: e &gt; 0 forward, f &gt; 0 left.</li>\n\
<li>Spectra are one-sided in Hz, RMS² = ∫ G(f) df. Road spatial PSDs Gd(n) in m³ against cycles/m; at speed v the temporal PSD is G(f) = Gd(f/v)/v.</li>\n\
<li>Cross-spectra G_xy ∝ E[X·Y*], so that G_yy = H G_uu Hᴴ. The rear wheels see the front wheels' track delayed by L/v.</li>\n\
<li>RMS is about the static equilibrium; the static equilibrium itself is δ = K⁻¹W (static.csv).</li>\n\
</ul>\n<p>The numbers behind every figure are in the CSV files beside this report (rms.csv, psd.csv, frf.csv, static.csv, modes.csv, index.csv, comfort.csv, road_holding.csv, stats.csv, ranking.csv).</p>\n";

/// Writes the map's figures under `dir/figures/` (as `--figures` asks; the SVG is always
/// inlined) and `dir/report.html`, in the style of a study's report. Returns the paths written,
/// relative to `dir`.
#[allow(clippy::too_many_arguments)]
pub fn write_map(
    set: &output::OutputSet,
    study: &Study,
    engine: &ridespec::map::MapEngine,
    summary: &ridespec::map::MapSummary,
    rendered: &[figures::map::RenderedMap],
    formats: Formats,
    figures_on: bool,
    facts: &crate::commands::map::MapReportFacts,
) -> Result<Vec<String>, UserError> {
    let mut names = Vec::new();
    if figures_on {
        for r in rendered {
            if formats != Formats::Png {
                let n = format!("figures/{}.svg", r.id);
                set.write(&n, r.svg.as_bytes())?;
                names.push(n);
            }
            if let Some(png) = &r.png {
                let n = format!("figures/{}.png", r.id);
                set.write(&n, png)?;
                names.push(n);
            }
        }
    }
    let mut h = String::with_capacity(4 << 20);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>ridespec map: {name}</title>\n<style>\n{font}\n{CSS}</style>\n</head>\n<body>\n<main>\n",
        name = esc(&study.name),
        font = figures::font_face("font/ttf", "truetype", figures::FONT_BYTES),
    );
    let grid = &engine.spec().grid;
    let _ = write!(
        h,
        "<h1>Battery map <code>{}</code></h1>\n<p class=\"lede\">{} × {} grid of battery positions (e {}…{} m, f {}…{} m), {} evaluated{}; {} speeds × {} frequencies, {} over speeds{}, <b>{}</b> formulation. ridespec {}.</p>\n",
        esc(&study.name),
        grid.e.points,
        grid.f.points,
        (grid.e.from * 1e6).round() / 1e6,
        (grid.e.to * 1e6).round() / 1e6,
        (grid.f.from * 1e6).round() / 1e6,
        (grid.f.to * 1e6).round() / 1e6,
        summary.positions,
        if summary.masked > 0 {
            format!(", {} outside the footprint", summary.masked)
        } else {
            String::new()
        },
        study.speeds_mps.len(),
        engine.freqs_hz().len(),
        facts.aggregation,
        facts
            .speed_file
            .as_ref()
            .map_or(String::new(), |f| format!(" (weights from <code>{}</code>)", esc(f))),
        study.formulation.name(),
        env!("CARGO_PKG_VERSION"),
    );
    h.push_str("<nav><a href=\"#optimum\">Optimum</a><a href=\"#figures\">Figures</a><a href=\"#inputs\">Inputs</a><a href=\"#conventions\">Conventions</a></nav>\n");
    h.push_str("<h2 id=\"optimum\">Optimum per index set</h2>\n<div class=\"scroll\"><table id=\"table-optimum\">\n<tr><th class=\"l\">index set</th><th>best cell e (mm)</th><th>f (mm)</th><th>index</th><th>continuous optimum e (mm)</th><th>f (mm)</th><th>index</th><th>∂I/∂e (1/m)</th><th>∂I/∂f (1/m)</th></tr>\n");
    for o in &summary.optima {
        let _ = writeln!(
            h,
            "<tr><td class=\"l\">{}</td><td>{:.0}</td><td>{:.0}</td><td>{:.4}</td><td>{:.0}</td><td>{:.0}</td><td>{:.4}</td><td>{:.2e}</td><td>{:.2e}</td></tr>",
            esc(&o.set),
            1e3 * o.best_cell.0,
            1e3 * o.best_cell.1,
            o.best_cell_value,
            1e3 * o.e_m,
            1e3 * o.f_m,
            o.value,
            o.gradient[0],
            o.gradient[1],
        );
    }
    let base = study.cases.first();
    let _ = writeln!(
        h,
        "</table></div>\n<p>The index of a map is baseline-normalised: Σ<sub>q</sub> RMS<sub>q</sub> / RMS<sub>q</sub>(case 1) / n<sub>q</sub> over the set's quantities, case 1 being {} (e = {} m, f = {} m); it does not depend on which other positions are on the map, and 1 is case 1's vibration. The continuous optimum is a Nelder–Mead search inside the footprint from the best cell; its gradient is by central differences.</p>",
        base.map_or(String::new(), |c| esc(&c.name)),
        base.map_or(0.0, |c| c.e_m),
        base.map_or(0.0, |c| c.f_m),
    );
    h.push_str("<h2 id=\"figures\">Figures</h2>\n");
    if rendered.is_empty() {
        h.push_str("<p>Figures were not drawn (<code>--no-figures</code>).</p>\n");
    }
    for (i, f) in rendered.iter().enumerate() {
        let caption = if f.id.starts_with("map_") {
            "Seen from above, x forward to the right, y left upwards; colour is the value at each battery position of the grid (lighter is more vibration), black lines are contours, the numbered discs are the study's cases, ★ the continuous optimum, the red outline the footprint."
        } else if f.id == "tornado" {
            "Elasticities (p / I)·∂I/∂p of the first index set at its optimum, computed analytically (sensitivity.csv has every quantity and parameter): the percent change of the index per percent change of the parameter."
        } else {
            "The fraction of perturbations under which each case keeps its rank."
        };
        let _ = write!(
            h,
            "<figure id=\"fig-{id}\">\n{}\n<figcaption><b>Figure {}. {}.</b> {} <span class=\"files\">(<code>figures/{id}.svg</code>, <code>.png</code>)</span></figcaption>\n</figure>\n",
            inline_svg(&f.svg, &f.id, &f.title),
            i + 1,
            esc(&f.title),
            caption,
            id = f.id,
        );
    }
    h.push_str("<h2 id=\"inputs\">Inputs</h2>\n");
    vehicle_table(&mut h, &study.vehicle);
    let _ = write!(
        h,
        "<h3>Road</h3>\n<p id=\"road\">{}{}</p>\n",
        road_text(study, None),
        engine.spec().roads.as_ref().map_or(String::new(), |m| {
            format!(
                " Road mix: {}.",
                m.roads()
                    .iter()
                    .zip(m.fractions())
                    .map(|(r, w)| format!("{} {:.0} %", esc(&r.label), 100.0 * w))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
    );
    h.push_str(CONVENTIONS);
    h.push_str("</main>\n</body>\n</html>\n");
    set.write("report.html", h.as_bytes())?;
    names.push("report.html".into());
    Ok(names)
}
