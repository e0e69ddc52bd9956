//! The report's sections on what an engineer decides on: comfort, the battery-comfort index,
//! the battery against its vibration test, road holding, exceedance statistics, modes, every
//! requested quantity and the rank stability. Every number here comes from the library; this
//! module only formats it (mm, deg, m/s², g).

use super::esc;
use ridespec::battery_test::BandRatio;
use ridespec::model::Unit;
use ridespec::study::{RankStability, Study, StudyResult, VibrationIndex};
use std::fmt::Write as _;

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// The battery test comparison of a study run: the table's path and, per case number and
/// PSD speed, the octave-band ratios.
pub struct BatteryTestReport {
    /// The test profile's path, as given.
    pub path: String,
    /// `(case number, speed m/s, bands)`.
    pub rows: Vec<(usize, f64, Vec<BandRatio>)>,
}

/// The display scale and unit of an SI unit (the terminal's policy: mm, deg, m/s², N).
pub fn display_unit(u: Unit) -> (f64, &'static str) {
    match u {
        Unit::Metre => (1e3, "mm"),
        Unit::Radian => (DEG, "deg"),
        Unit::MetrePerSecond => (1.0, "m/s"),
        Unit::RadianPerSecond => (DEG, "deg/s"),
        Unit::MetrePerSecond2 => (1.0, "m/s²"),
        Unit::RadianPerSecond2 => (DEG, "deg/s²"),
        Unit::Newton => (1.0, "N"),
        Unit::One => (1.0, "1"),
    }
}

/// `x` with `n` significant figures, no exponent for everyday magnitudes.
pub fn sig(x: f64, n: i32) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "–".into()
        } else {
            "∞".into()
        };
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-4..6).contains(&mag) {
        return format!("{:.*e}", (n - 1).max(0) as usize, x);
    }
    let digits = (n - 1 - mag).max(0) as usize;
    format!("{x:.digits$}")
}

/// A probability: `< 1e-12` below it, else two significant figures in exponent form.
fn prob(p: f64) -> String {
    if p.is_nan() {
        "–".into()
    } else if p < 1e-12 {
        "< 1e-12".into()
    } else {
        format!("{p:.1e}")
    }
}

/// The quantity's name without its unit, with spaces: `battery_acc_m_s2` → `battery acc`.
fn label(name: &str, u: Unit) -> String {
    crate::output::base_name(name, u).replace('_', " ")
}

/// Index of the report speed nearest the study's headline speed, in a case's comfort rows.
fn speed_index(r: &StudyResult, v: f64) -> Option<usize> {
    r.speeds_mps
        .iter()
        .position(|&s| (s - v).abs() <= 1e-9 * v.abs().max(1.0))
}

/// ISO 2631-1 seat comfort per case: at the headline speed the Wk-weighted seat
/// acceleration, the total value and its Annex C category, and the total value at every
/// report speed.
pub fn comfort(h: &mut String, study: &Study, r: &StudyResult) {
    let hv = study.headline_speed_mps();
    let report: Vec<(usize, f64)> = study
        .report_speeds_mps
        .iter()
        .filter_map(|&v| speed_index(r, v).map(|s| (s, v)))
        .collect();
    let _ = write!(
        h,
        "<h2 id=\"comfort\">Seat comfort (ISO 2631-1)</h2>\n<p>The driver's seat point ({}) on the seat surface: the vertical acceleration weighted with Wk, roll and pitch accelerations weighted with We, combined into the vibration total value with the seat-surface factors (1, 0.63, 0.4), and the Annex C reaction it is likely to cause. At {} m/s (the middle report speed) and at every report speed; comfort.csv has every speed, the figure <a href=\"#fig-comfort\">comfort</a> the curves.</p>\n<div class=\"scroll\"><table id=\"table-comfort\">\n<tr><th>case</th><th class=\"l\">battery position</th><th>seat Wk RMS at {} m/s (m/s²)</th><th>total value (m/s²)</th><th class=\"l\">Annex C category</th>",
        esc(&study.seat_point().name),
        sig(hv, 3),
        sig(hv, 3),
    );
    for (_, v) in &report {
        let _ = write!(h, "<th>total value at {} m/s</th>", sig(*v, 3));
    }
    h.push_str("</tr>\n");
    let hs = speed_index(r, hv);
    for c in &r.cases {
        let at = hs.and_then(|s| c.comfort.get(s));
        let _ = write!(
            h,
            "<tr><td>{}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td class=\"l\">{}</td>",
            c.number,
            esc(&c.case.name),
            at.map_or("–".into(), |x| sig(x.seat_acc_wk_m_s2, 3)),
            at.map_or("–".into(), |x| sig(x.vibration_total_value_m_s2, 3)),
            at.map_or("–", |x| x.category.label()),
        );
        for (s, _) in &report {
            let _ = write!(
                h,
                "<td>{}</td>",
                c.comfort
                    .get(*s)
                    .map_or("–".into(), |x| sig(x.vibration_total_value_m_s2, 3))
            );
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table></div>\n");
}

/// The caveat of the min–max index and the absolute spread of each index quantity, for every
/// index set.
pub fn spread(h: &mut String, r: &StudyResult) {
    h.push_str("<h3 id=\"index-spread\">What the index hides: the absolute spread</h3>\n<p class=\"caveat\"><b>Caveat.</b> The paper's index is <b>min–max normalised across the case set</b>: each quantity's smallest aggregated RMS maps to 0 and its largest to 1, whatever their distance. A spread of 0.2 % and one of 20 % give the same index range, and adding or removing a case changes every other case's index. Read the index together with the spread below and with the baseline index (each case against case 1, which does not depend on the other cases).</p>\n<div class=\"scroll\"><table id=\"table-spread\">\n<tr><th class=\"l\">index set</th><th class=\"l\">quantity</th><th>smallest</th><th>largest</th><th>absolute spread</th><th class=\"l\">unit</th><th>spread / case 1 (%)</th></tr>\n");
    for idx in r.indices.iter().filter(|i| i.aggregation == r.aggregation) {
        for (q, sp) in idx.quantities.iter().zip(idx.spread()) {
            let u = r
                .column(q)
                .and_then(|k| r.units.get(k).copied())
                .unwrap_or(Unit::One);
            let (scale, unit) = display_unit(u);
            let _ = writeln!(
                h,
                "<tr><td class=\"l\">{}</td><td class=\"l\">{} ({} over speeds)</td><td>{}</td><td>{}</td><td>{}</td><td class=\"l\">{}</td><td>{}</td></tr>",
                esc(&idx.set),
                esc(&label(q, u)),
                idx.aggregation.name(),
                sig(scale * sp.min, 4),
                sig(scale * sp.max, 4),
                sig(scale * sp.absolute, 3),
                unit,
                sig(sp.pct_of_case_1, 3),
            );
        }
    }
    h.push_str("</table></div>\n");
}

/// The battery-and-comfort index: per case the battery acceleration in g RMS, the seat's
/// unweighted acceleration, the index, its rank and the baseline index.
pub fn battery_comfort(h: &mut String, r: &StudyResult, idx: Option<&VibrationIndex>) {
    let Some(idx) = idx else {
        return;
    };
    let g = ridespec::battery_test::STANDARD_GRAVITY_M_S2;
    let _ = write!(
        h,
        "<h2 id=\"battery-comfort\">Battery and comfort index <code>{}</code></h2>\n<p>The second index set, over {}; its figure is <a href=\"#fig-battery_comfort\">battery_comfort</a>. The battery's vertical acceleration is given in g RMS (g = {g} m/s²), the unit battery vibration tests use. The same caveat holds: the index is min–max normalised across these cases (see the spread above).</p>\n<div class=\"scroll\"><table id=\"table-battery-comfort\">\n<tr><th>rank</th><th>case</th><th class=\"l\">battery position</th>",
        esc(&idx.set),
        idx.quantities
            .iter()
            .map(|q| format!("<code>{}</code>", esc(q)))
            .collect::<Vec<_>>()
            .join(", "),
    );
    for q in &idx.quantities {
        let u = r
            .column(q)
            .and_then(|k| r.units.get(k).copied())
            .unwrap_or(Unit::One);
        if q == "battery_acc_m_s2" {
            let _ = write!(
                h,
                "<th>battery acc. RMS ({}, g)</th>",
                idx.aggregation.name()
            );
        } else {
            let (_, unit) = display_unit(u);
            let _ = write!(
                h,
                "<th>{} RMS ({}, {unit})</th>",
                esc(&label(q, u)),
                idx.aggregation.name()
            );
        }
        let _ = write!(h, "<th>Δ vs case 1 (%)</th>");
    }
    h.push_str("<th>index (min–max)</th><th>baseline index (case 1 = 1)</th></tr>\n");
    let mut order: Vec<usize> = (0..r.cases.len()).collect();
    order.sort_by(|&a, &b| idx.rank[a].cmp(&idx.rank[b]).then(a.cmp(&b)));
    for &c in &order {
        let cr = &r.cases[c];
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td class=\"l\">{}</td>",
            idx.rank[c],
            cr.number,
            esc(&cr.case.name)
        );
        for (k, q) in idx.quantities.iter().enumerate() {
            let a = idx.aggregated[c][k];
            let v = if q == "battery_acc_m_s2" {
                a / g
            } else {
                let u = r
                    .column(q)
                    .and_then(|k| r.units.get(k).copied())
                    .unwrap_or(Unit::One);
                display_unit(u).0 * a
            };
            let _ = write!(
                h,
                "<td>{}</td><td>{:+.2}</td>",
                sig(v, 4),
                idx.change_pct[c][k]
            );
        }
        let _ = writeln!(
            h,
            "<td>{:.3}</td><td>{:.4}</td></tr>",
            idx.index[c], idx.baseline_index[c]
        );
    }
    h.push_str("</table></div>\n");
}

/// The battery's acceleration against the vibration test profile, per case and report speed:
/// the octave band where the vehicle comes closest to (or beyond) the test.
pub fn battery_test(h: &mut String, bt: Option<&BatteryTestReport>) {
    let Some(bt) = bt else {
        return;
    };
    let _ = write!(
        h,
        "<h2 id=\"battery-test\">Battery against its vibration test profile</h2>\n<p>The battery's vertical acceleration PSD against the test profile <code>{}</code> in full octave bands, both in g RMS per band; a ratio above 1 means the road excites the battery more than the test does in that band. Per case and report speed the band with the largest ratio; battery_test.csv has every band.</p>\n<div class=\"scroll\"><table id=\"table-battery-test\">\n<tr><th>case</th><th>speed (m/s)</th><th>band (Hz)</th><th>vehicle (g RMS)</th><th>test (g RMS)</th><th>ratio</th><th>vehicle over the whole range (g RMS)</th></tr>\n",
        esc(&bt.path)
    );
    for (case, v, bands) in &bt.rows {
        let Some(worst) = bands.iter().max_by(|a, b| a.ratio.total_cmp(&b.ratio)) else {
            continue;
        };
        let total: f64 = bands
            .iter()
            .map(|b| b.vehicle_g_rms * b.vehicle_g_rms)
            .sum::<f64>()
            .sqrt();
        let _ = writeln!(
            h,
            "<tr><td>{case}</td><td>{}</td><td>{}–{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            sig(*v, 3),
            sig(worst.f_lo_hz, 3),
            sig(worst.f_hi_hz, 3),
            sig(worst.vehicle_g_rms, 3),
            sig(worst.test_g_rms, 3),
            sig(worst.ratio, 3),
            sig(total, 3),
        );
    }
    h.push_str("</table></div>\n");
}

/// Road holding per case: the largest suspension travel and tyre-force RMS over the speeds,
/// the smallest road-holding margin and the largest lift-off probability, with their speed
/// and corner.
pub fn road_holding(h: &mut String, r: &StudyResult) {
    const CORNERS: [&str; 4] = ["FR", "FL", "RR", "RL"];
    h.push_str("<h2 id=\"road-holding\">Suspension travel and road holding</h2>\n<p>Every study computes the four suspension travels and dynamic tyre forces. The road-holding margin is the static wheel load in standard deviations of the dynamic tyre force, F<sub>static</sub>/σ<sub>F</sub>; under a zero-mean Gaussian tyre force the lift-off probability (the fraction of time the wheel carries no load) is ½·erfc(margin/√2), and σ<sub>F</sub>/F<sub>static</sub> is the dynamic load coefficient. Worst over the speed sweep and the four corners; the figure <a href=\"#fig-road_holding\">road_holding</a> shows them against speed, road_holding.csv has every speed and corner.</p>\n<div class=\"scroll\"><table id=\"table-road-holding\">\n<tr><th>case</th><th class=\"l\">battery position</th><th>largest travel RMS (mm)</th><th>corner, speed</th><th>largest tyre-force RMS (N)</th><th>largest dynamic load coefficient</th><th>smallest margin (σ)</th><th>corner, speed</th><th>largest lift-off probability</th></tr>\n");
    for c in &r.cases {
        let mut travel = (f64::NEG_INFINITY, 0, 0.0);
        let mut force = f64::NEG_INFINITY;
        let mut dlc = f64::NEG_INFINITY;
        let mut margin = (f64::INFINITY, 0, 0.0);
        let mut lift = 0.0_f64;
        for row in &c.road_holding {
            for k in 0..4 {
                if row.suspension_travel_rms_m[k] > travel.0 {
                    travel = (row.suspension_travel_rms_m[k], k, row.speed_mps);
                }
                force = force.max(row.tyre_force_rms_n[k]);
                dlc = dlc.max(row.dynamic_load_coefficient[k]);
                if row.road_holding_margin[k] < margin.0 {
                    margin = (row.road_holding_margin[k], k, row.speed_mps);
                }
                lift = lift.max(row.lift_off_probability[k]);
            }
        }
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td class=\"l\">{}</td><td>{}</td><td>{}, {} m/s</td><td>{}</td><td>{}</td><td>{}</td><td>{}, {} m/s</td><td>{}</td></tr>",
            c.number,
            esc(&c.case.name),
            sig(1e3 * travel.0, 3),
            CORNERS[travel.1],
            sig(travel.2, 3),
            sig(force, 3),
            sig(dlc, 3),
            sig(margin.0, 3),
            CORNERS[margin.1],
            sig(margin.2, 3),
            prob(lift),
        );
    }
    h.push_str("</table></div>\n");
}

/// Exceedance statistics of case 1 at the headline speed (stats.csv has every report speed).
pub fn exceedance(h: &mut String, study: &Study, r: &StudyResult) {
    let Some(c) = r.cases.first() else {
        return;
    };
    let hv = study.headline_speed_mps();
    let Some((v, stats)) = c
        .stats
        .iter()
        .find(|(v, _)| (v - hv).abs() <= 1e-9 * hv.abs().max(1.0))
        .or(c.stats.first())
    else {
        return;
    };
    let _ = write!(
        h,
        "<h2 id=\"exceedance\">Exceedance statistics</h2>\n<p>Case 1 at {} m/s, for a stationary zero-mean Gaussian response with the quantity's PSD: the mean rate of zero up-crossings √(m2/m0), the expected largest peak over {} s (Davenport), and the probability of exceeding a level: |a| &gt; 9.81 m/s² for an acceleration. stats.csv has every case and report speed, with the moments and bandwidths.</p>\n<div class=\"scroll\"><table id=\"table-exceedance\">\n<tr><th class=\"l\">quantity</th><th class=\"l\">unit</th><th>RMS</th><th>zero up-crossings (Hz)</th><th>expected largest peak in {} s</th><th>peak / RMS</th><th>P(|a| &gt; 9.81 m/s²)</th></tr>\n",
        sig(*v, 3),
        ridespec::study::STATS_EXPOSURE_S,
        ridespec::study::STATS_EXPOSURE_S,
    );
    for ((q, u), s) in r.quantities.iter().zip(&r.units).zip(stats) {
        let (scale, unit) = display_unit(*u);
        let _ = writeln!(
            h,
            "<tr><td class=\"l\">{}</td><td class=\"l\">{unit}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(&label(q, *u)),
            sig(scale * s.spectral.rms, 4),
            sig(s.spectral.zero_upcrossing_hz, 3),
            sig(scale * s.expected_peak, 4),
            sig(s.expected_peak / s.spectral.rms, 3),
            s.prob_abs_exceeds_g.map_or("–".into(), prob),
        );
    }
    h.push_str("</table></div>\n");
}

/// The modes of case 1, named by shape.
pub fn modes(h: &mut String, r: &StudyResult) {
    let Some(c) = r.cases.first() else {
        return;
    };
    h.push_str("<h2 id=\"modes\">Modes</h2>\n<p>Case 1's natural frequencies |λ|/2π, damped frequencies Im λ/2π and damping ratios. Body modes take the coordinate that holds most of their kinetic energy; wheel modes are named by shape: <i>hop</i> when the two wheels of an axle move in phase, <i>tramp</i> when they move in antiphase (modes.csv and mode_shapes.csv have every case).</p>\n<div class=\"scroll\"><table id=\"table-modes\">\n<tr><th>mode</th><th class=\"l\">shape</th><th>natural frequency (Hz)</th><th>damped frequency (Hz)</th><th>damping ratio</th><th>energy share of the dominant coordinate (%)</th></tr>\n");
    for (k, m) in c.modal.modes.iter().enumerate() {
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td class=\"l\">{}</td><td>{:.3}</td><td>{:.3}</td><td>{:.3}</td><td>{:.0}</td></tr>",
            k + 1,
            esc(&m.shape_name),
            m.freq_hz,
            m.damped_freq_hz,
            m.damping_ratio,
            100.0 * m.dominant_share
        );
    }
    h.push_str("</table></div>\n");
}

/// Every quantity the study computes (the index sets' and those added in `outputs`): the mean
/// RMS over speeds per case.
pub fn outputs(h: &mut String, r: &StudyResult) {
    h.push_str("<h2 id=\"outputs\">Every computed quantity</h2>\n<p>The mean over speeds of the RMS about static equilibrium of every quantity the study computes (its index sets' and those listed in <code>outputs</code>), per case, and its change against case 1. rms.csv has every speed.</p>\n<div class=\"scroll\"><table id=\"table-outputs\">\n<tr><th class=\"l\">quantity</th><th class=\"l\">unit</th>");
    for c in &r.cases {
        let _ = write!(h, "<th>case {}</th>", c.number);
    }
    h.push_str("<th>largest change vs case 1 (%)</th></tr>\n");
    for (k, (q, u)) in r.quantities.iter().zip(&r.units).enumerate() {
        let (scale, unit) = display_unit(*u);
        let _ = write!(
            h,
            "<tr><td class=\"l\"><code>{}</code></td><td class=\"l\">{unit}</td>",
            esc(q)
        );
        for c in 0..r.cases.len() {
            let _ = write!(h, "<td>{}</td>", sig(scale * r.mean_rms(c, k), 4));
        }
        let pct = r.change_vs_case_1_pct(k);
        let worst = pct
            .iter()
            .copied()
            .filter(|p| p.is_finite())
            .fold(0.0_f64, |m, p| if p.abs() > m.abs() { p } else { m });
        let _ = writeln!(h, "<td>{worst:+.2}</td></tr>");
    }
    h.push_str("</table></div>\n");
}

/// ranking.csv in the report: per index set and case, both indices and ranks, and how often
/// each rank survives each perturbation family.
pub fn rank_stability(h: &mut String, r: &StudyResult, st: Option<&RankStability>) {
    let Some(st) = st else {
        return;
    };
    let o = &st.options;
    let _ = write!(
        h,
        "<h2 id=\"rank-stability\">Rank stability</h2>\n<p>How often each case keeps its rank ({} over speeds) when one other case is left out, when the road band's lower edge moves over {}–{} cycles/m, under ISO 8608 classes {}, and over {} vehicles with every parameter drawn within ±{:.0} % (seed {}). A rank is <b>stable</b> when it is kept in at least {:.0} % of every family; <b>~</b> marks one that is not. The same numbers are in ranking.csv, the figure is <a href=\"#fig-rank_stability\">rank_stability</a>.</p>\n<div class=\"scroll\"><table id=\"table-rank-stability\">\n<tr><th class=\"l\">index set</th><th>case</th><th>index (min–max)</th><th>rank</th><th>leave one out</th><th>band edge</th><th>road class</th><th>vehicle</th><th>stable</th><th>baseline index</th><th>baseline rank</th><th>baseline Δ vs case 1 (%)</th><th>baseline stable</th></tr>\n",
        st.aggregation.name(),
        sig(o.band_lower_edges_cpm.first().copied().unwrap_or(f64::NAN), 3),
        sig(o.band_lower_edges_cpm.last().copied().unwrap_or(f64::NAN), 3),
        o.classes.iter().map(|c| c.name()).collect::<Vec<_>>().join(", "),
        o.draws,
        100.0 * o.spread,
        o.seed,
        100.0 * o.stable_fraction,
    );
    let frac = |x: f64| format!("{:.0} %", 100.0 * x);
    for set in &st.sets {
        let Some(idx) = r
            .indices
            .iter()
            .find(|i| i.set == set.set && i.aggregation == st.aggregation)
        else {
            continue;
        };
        for (c, (mm, bl)) in set.min_max.iter().zip(&set.baseline).enumerate() {
            let _ = writeln!(
                h,
                "<tr><td class=\"l\">{}</td><td>{}</td><td>{:.3}</td><td>{}{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.4}</td><td>{}{}</td><td>{:+.2}</td><td>{}</td></tr>",
                esc(&set.set),
                c + 1,
                idx.index[c],
                if mm.stable { "" } else { "~" },
                idx.rank[c],
                frac(mm.leave_one_out),
                frac(mm.band_edge),
                frac(mm.road_class),
                if o.draws == 0 { "–".into() } else { frac(mm.vehicle) },
                if mm.stable { "yes" } else { "no" },
                idx.baseline_index[c],
                if bl.stable { "" } else { "~" },
                idx.baseline_rank[c],
                100.0 * (idx.baseline_index[c] - 1.0),
                if bl.stable { "yes" } else { "no" },
            );
        }
    }
    h.push_str("</table></div>\n");
}
