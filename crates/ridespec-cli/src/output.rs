//! Output files: CSV with SI units in every column name, and `summary.json`.
//!
//! Every file goes through an [`OutputSet`] (a folder, swapped in whole) or an
//! [`OutputFile`](crate::output_set::OutputFile) (one file, renamed into place): see
//! [`crate::output_set`] for what `--out` guarantees. The
//! large tables (frf.csv, psd.csv, stats.csv, battery_test.csv) are formatted one case (and
//! one speed) at a time into a streaming writer, so memory does not grow with their size.

use crate::config::StudySource;
use crate::error::UserError;
use ridespec::model::{FullCar, Unit};
use ridespec::study::{CaseResult, SpeedPsds, Study, StudyResult};
use std::fmt::Write as _;

pub use crate::output_set::{write_atomic, OutputSet};

/// Appends a value in the shortest form that reads back to the same single-precision number:
/// at most 9 significant digits, 7 of them exact (relative rounding below 6·10⁻⁸). Used for the
/// bulk spectral values (magnitude and phase in frf.csv, densities in psd.csv), where it cuts
/// both the formatting time of the study and the files' size; frequencies, RMS and everything
/// else keep full double precision.
fn num7(buf: &mut String, x: f64) {
    // PSDs are exactly zero outside the road's band: skip the float formatter for them.
    if x == 0.0 && x.is_sign_positive() {
        buf.push_str("0.0");
        return;
    }
    let y = x as f32;
    if y.is_finite() {
        let mut b = ryu::Buffer::new();
        buf.push_str(b.format_finite(y));
    } else if x.is_finite() {
        // Outside f32 range: keep the double.
        num(buf, x);
    } else {
        buf.push_str("NaN");
    }
}

/// Appends a float in the shortest form that reads back exactly.
pub(crate) fn num(buf: &mut String, x: f64) {
    if x.is_finite() {
        let mut b = ryu::Buffer::new();
        buf.push_str(b.format_finite(x));
    } else {
        buf.push_str("NaN");
    }
}

fn line(buf: &mut String, case: usize, xs: &[f64]) {
    let _ = write!(buf, "{case}");
    for &x in xs {
        buf.push(',');
        num(buf, x);
    }
    buf.push('\n');
}

/// The name without its unit suffix: `heave_m` → `heave`, `battery_acc_m_s2` → `battery_acc`.
pub fn base_name(name: &str, unit: Unit) -> String {
    unit.strip_from(name).to_string()
}

/// The PSD column of a quantity: `heave_m` → `heave_m2_per_hz`, `battery_acc_m_s2` →
/// `battery_acc_m2_s4_per_hz`, `tyre_load_ratio_fr` → `tyre_load_ratio_fr_per_hz`.
pub fn psd_column(name: &str, unit: Unit) -> String {
    match unit.psd_suffix() {
        "" => format!("{}_per_hz", base_name(name, unit)),
        psd => format!("{}_{psd}_per_hz", base_name(name, unit)),
    }
}

/// `static.csv`: per case the static DoFs (a mounted pack's and a seat's after the 7 of the
/// full car, [`FullCar::dof_names`]), the static tyre loads and, for a mounted battery, each
/// mount's static deflection and force ([`ridespec::statics::mount_loads`]).
pub fn static_csv(result: &StudyResult, car: &FullCar) -> String {
    let mut s = String::from("case,e_m,f_m,heave_m,roll_rad,pitch_rad,z1_m,z2_m,z3_m,z4_m");
    for name in car.dof_names().iter().skip(7) {
        let unit = if name.ends_with("roll") || name.ends_with("pitch") {
            "rad"
        } else {
            "m"
        };
        let _ = write!(s, ",{name}_{unit}");
    }
    s.push_str(",tyre_load_fr_n,tyre_load_fl_n,tyre_load_rr_n,tyre_load_rl_n");
    for m in car.battery_mounts.iter().flat_map(|p| &p.mounts) {
        let _ = write!(s, ",mount_deflection_{0}_m,mount_force_{0}_n", m.name);
    }
    s.push('\n');
    for c in &result.cases {
        let mut xs = vec![c.case.e_m, c.case.f_m];
        xs.extend(&c.static_q);
        xs.extend(&c.static_tyre_loads_n);
        let at_case = car.with_battery_at(c.case.e_m, c.case.f_m);
        for l in ridespec::statics::mount_loads(&at_case, &c.static_q).unwrap_or_default() {
            xs.extend([l.deflection_m, l.force_n]);
        }
        line(&mut s, c.number, &xs);
    }
    s
}

/// `modes.csv`.
pub fn modes_csv(result: &StudyResult, car: &FullCar) -> String {
    modes_csv_named(result, &car.dof_names())
}

/// `modes.csv` of a model whose DoFs are named `dof_names`.
pub fn modes_csv_named(result: &StudyResult, dof_names: &[&str]) -> String {
    let mut s = String::from(
        "case,mode,freq_hz,omega_rad_s,damped_freq_hz,damping_ratio,dominant_dof,dominant_energy_share,eigenvalue_re_per_s,eigenvalue_im_per_s,shape\n",
    );
    for c in &result.cases {
        for (k, m) in c.modal.modes.iter().enumerate() {
            let _ = write!(s, "{},{},", c.number, k + 1);
            for x in [m.freq_hz, m.omega_rad_s, m.damped_freq_hz, m.damping_ratio] {
                num(&mut s, x);
                s.push(',');
            }
            s.push_str(dof_names.get(m.dominant_dof).copied().unwrap_or("?"));
            for x in [m.dominant_share, m.eigenvalue.re, m.eigenvalue.im] {
                s.push(',');
                num(&mut s, x);
            }
            let _ = writeln!(s, ",{}", m.shape_name);
        }
    }
    s
}

/// `mode_shapes.csv`: the normalised complex mode shapes.
pub fn mode_shapes_csv(result: &StudyResult, car: &FullCar) -> String {
    let names = car.dof_names();
    let rotation: Vec<bool> = names
        .iter()
        .map(|n| matches!(*n, "roll" | "pitch" | "pack_roll" | "pack_pitch"))
        .collect();
    mode_shapes_csv_named(result, &names, &rotation)
}

/// `mode_shapes.csv` of a model whose DoFs are named `dof_names`, `rotation[i]` for a DoF in
/// rad.
pub fn mode_shapes_csv_named(
    result: &StudyResult,
    dof_names: &[&str],
    rotation: &[bool],
) -> String {
    let mut s = String::from("case,mode,dof,unit,re,im,magnitude,phase_deg\n");
    for c in &result.cases {
        for (k, m) in c.modal.modes.iter().enumerate() {
            for (i, v) in m.shape.iter().enumerate() {
                let name = dof_names.get(i).copied().unwrap_or("?");
                let unit = if rotation.get(i).copied().unwrap_or(false) {
                    "rad"
                } else {
                    "m"
                };
                let _ = write!(s, "{},{},{},{unit}", c.number, k + 1, name);
                for x in [v.re, v.im, v.norm(), v.arg().to_degrees()] {
                    s.push(',');
                    num(&mut s, x);
                }
                s.push('\n');
            }
        }
    }
    s
}

/// `charpoly.csv`: monic, powers 2n … 0.
pub fn charpoly_csv(result: &StudyResult) -> String {
    let mut s = String::from("case,power,coefficient\n");
    for c in &result.cases {
        let deg = c.modal.charpoly.len() - 1;
        for (k, &x) in c.modal.charpoly.iter().enumerate() {
            let _ = write!(s, "{},{},", c.number, deg - k);
            num(&mut s, x);
            s.push('\n');
        }
    }
    s
}

/// The header of `frf.csv`.
pub const FRF_HEADER: &str = "case,freq_hz,output,input,magnitude,phase_deg,unit\n";

/// The `frf.csv` rows of one case: magnitude and phase of each of its FRF rows from each road
/// input `inputs`, on `freqs_hz`.
pub fn frf_rows(c: &CaseResult, freqs_hz: &[f64], inputs: &[String]) -> String {
    // Everything but the numbers is the same on many lines: build those pieces once.
    let case = format!("{},", c.number);
    let labels: Vec<Vec<String>> = c
        .frf
        .iter()
        .map(|o| {
            let base = base_name(&o.name, o.unit);
            inputs.iter().map(|i| format!(",{base},{i},")).collect()
        })
        .collect();
    let tails: Vec<String> = c.frf.iter().map(|o| format!(",{}/m\n", o.unit)).collect();
    let mut s = String::with_capacity(freqs_hz.len() * 12 * 96);
    let mut freq = String::new();
    for (k, &f) in freqs_hz.iter().enumerate() {
        freq.clear();
        // Seven significant digits: the column repeats on every line of the frequency (one
        // per quantity and input).
        num7(&mut freq, f);
        for (o, out) in c.frf.iter().enumerate() {
            for (j, h) in out.at(k).iter().enumerate() {
                s.push_str(&case);
                s.push_str(&freq);
                s.push_str(&labels[o][j]);
                num7(&mut s, h.norm());
                s.push(',');
                num7(&mut s, h.arg().to_degrees());
                s.push_str(&tails[o]);
            }
        }
    }
    s
}

/// The header of `psd.csv` for the study quantities `quantities` in `units`.
pub fn psd_header(quantities: &[String], units: &[Unit]) -> String {
    let mut head = String::from("case,speed_mps,freq_hz");
    for (q, u) in quantities.iter().zip(units) {
        let _ = write!(head, ",{}", psd_column(q, *u));
    }
    head.push('\n');
    head
}

/// The `psd.csv` rows of case `number` at one speed: a row per frequency of `freqs_hz`.
pub fn psd_rows(number: usize, p: &SpeedPsds, freqs_hz: &[f64]) -> String {
    let mut s = String::with_capacity(freqs_hz.len() * (24 * (2 + p.len()) + 4));
    let mut prefix = format!("{number},");
    num(&mut prefix, p.speed_mps);
    prefix.push(',');
    let rows = p.rows();
    for (k, &f) in freqs_hz.iter().enumerate() {
        s.push_str(&prefix);
        num(&mut s, f);
        for g in &rows {
            s.push(',');
            num7(&mut s, g[k]);
        }
        s.push('\n');
    }
    s
}

/// `rms.csv`.
pub fn rms_csv(result: &StudyResult) -> String {
    let mut s = String::from("case,e_m,f_m,speed_mps");
    for q in &result.quantities {
        let _ = write!(s, ",{q}");
    }
    s.push('\n');
    for c in &result.cases {
        for (v, row) in result.speeds_mps.iter().zip(&c.rms) {
            let mut xs = vec![c.case.e_m, c.case.f_m, *v];
            xs.extend(row);
            line(&mut s, c.number, &xs);
        }
    }
    s
}

/// `comfort.csv`: per case and speed, the ISO 2631-1 weighted RMS on the seat surface (Wk on
/// the seat point's vertical acceleration, We on roll and pitch), the vibration total value and
/// the Annex C comfort category.
pub fn comfort_csv(result: &StudyResult) -> String {
    let mut s = String::from("case,speed_mps");
    for c in ridespec::study::COMFORT_COLUMNS {
        let _ = write!(s, ",{c}");
    }
    s.push_str(",vibration_total_value_m_s2,comfort_category\n");
    for c in &result.cases {
        for r in &c.comfort {
            let _ = write!(s, "{}", c.number);
            for x in [
                r.speed_mps,
                r.seat_acc_wk_m_s2,
                r.roll_acc_we_rad_s2,
                r.pitch_acc_we_rad_s2,
                r.vibration_total_value_m_s2,
            ] {
                s.push(',');
                num(&mut s, x);
            }
            let _ = writeln!(s, ",{}", r.category.label());
        }
    }
    s
}

/// `road_holding.csv`: per case and speed, per corner (fr, fl, rr, rl) the RMS suspension
/// travel (m) and dynamic tyre force (N), the dynamic load coefficient σ_F/F_static, the
/// road-holding margin F_static/σ_F and the Gaussian lift-off probability.
pub fn road_holding_csv(result: &StudyResult) -> String {
    const TAGS: [&str; 4] = ["fr", "fl", "rr", "rl"];
    let mut s = String::from("case,speed_mps");
    for (what, unit) in [
        ("suspension_travel", "_rms_m"),
        ("tyre_force", "_rms_n"),
        ("dynamic_load_coefficient", ""),
        ("road_holding_margin", "_sigma"),
        ("lift_off_probability", ""),
    ] {
        for t in TAGS {
            let _ = write!(s, ",{what}_{t}{unit}");
        }
    }
    s.push('\n');
    for c in &result.cases {
        for r in &c.road_holding {
            let mut xs = vec![r.speed_mps];
            for a in [
                &r.suspension_travel_rms_m,
                &r.tyre_force_rms_n,
                &r.dynamic_load_coefficient,
                &r.road_holding_margin,
                &r.lift_off_probability,
            ] {
                xs.extend_from_slice(a);
            }
            line(&mut s, c.number, &xs);
        }
    }
    s
}

/// The header of `battery_test.csv`.
pub const BATTERY_TEST_HEADER: &str =
    "case,speed_mps,f_lo_hz,f_hi_hz,vehicle_g_rms,test_g_rms,ratio";

/// `battery_test.csv`: per case and PSD speed, the battery acceleration (study column
/// `column`) against the test profile `table` in every full octave band inside both the table's
/// range and the study's frequency grid ([`ridespec::battery_test::compare`]: RMS in g,
/// g = 9.80665 m/s², ratio = vehicle / test). Written a case at a time: [`BatteryTest::rows`].
pub struct BatteryTest<'a> {
    table: &'a ridespec::battery_test::TestProfile,
    column: usize,
    bands: Vec<(f64, f64)>,
}

impl<'a> BatteryTest<'a> {
    /// The comparison of quantity `quantity` (of the study quantities `quantities`) with
    /// `table` on the grid `freqs_hz`.
    ///
    /// # Errors
    /// The quantity is not computed; no full octave band fits.
    pub fn new(
        table: &'a ridespec::battery_test::TestProfile,
        quantities: &[String],
        quantity: &str,
        freqs_hz: &[f64],
    ) -> Result<Self, UserError> {
        let column = quantities
            .iter()
            .position(|q| q == quantity)
            .ok_or_else(|| {
                UserError(format!(
                    "the study does not compute the quantity `{quantity}`"
                ))
            })?;
        let f = freqs_hz;
        let (t_lo, t_hi) = table.range_hz();
        let (lo, hi) = (t_lo.max(f[0]), t_hi.min(f[f.len() - 1]));
        let bands = ridespec::battery_test::octave_bands(lo, hi);
        if bands.is_empty() {
            return Err(UserError(format!(
                "no full octave band lies inside both the table's range [{t_lo}, {t_hi}] Hz and \
                 the study's frequency grid [{}, {}] Hz",
                f[0],
                f[f.len() - 1]
            )));
        }
        Ok(BatteryTest {
            table,
            column,
            bands,
        })
    }

    /// The band ratios of one case at every PSD speed it keeps: `(speed, bands)`.
    ///
    /// # Errors
    /// As [`ridespec::battery_test::compare`].
    pub fn compare_case(
        &self,
        c: &CaseResult,
        freqs_hz: &[f64],
    ) -> Result<Vec<(f64, Vec<ridespec::battery_test::BandRatio>)>, UserError> {
        c.psd
            .iter()
            .map(|p| {
                let psd = p.row(self.column);
                Ok((
                    p.speed_mps,
                    ridespec::battery_test::compare(self.table, freqs_hz, &psd, &self.bands)?,
                ))
            })
            .collect()
    }

    /// The rows of one case, every PSD speed it keeps.
    ///
    /// # Errors
    /// As [`ridespec::battery_test::compare`].
    pub fn rows(&self, c: &CaseResult, freqs_hz: &[f64]) -> Result<String, UserError> {
        let mut s = String::new();
        for p in &c.psd {
            let v = &p.speed_mps;
            let psd = p.row(self.column);
            for b in ridespec::battery_test::compare(self.table, freqs_hz, &psd, &self.bands)? {
                let _ = write!(s, "{}", c.number);
                for x in [
                    *v,
                    b.f_lo_hz,
                    b.f_hi_hz,
                    b.vehicle_g_rms,
                    b.test_g_rms,
                    b.ratio,
                ] {
                    s.push(',');
                    num(&mut s, x);
                }
                s.push('\n');
            }
        }
        Ok(s)
    }
}

/// The header of `stats.csv`. The unit of a quantity's moments is its unit squared (`unit2`)
/// times a power of Hz; `unit` columns are in the quantity's own unit. The two probabilities
/// are empty where they do not apply (lift-off: tyre forces; |a| > g: accelerations in m/s²).
pub const STATS_HEADER: &str = "case,speed_mps,quantity,unit,m0_unit2,m1_unit2_hz,m2_unit2_hz2,m4_unit2_hz4,rms_unit,zero_upcrossing_hz,peak_rate_hz,irregularity,vanmarcke_q,expected_peak_3600s_unit,lift_off_probability,prob_abs_exceeds_9_81_m_s2";

/// The `stats.csv` rows of one case: spectral statistics of every study quantity (`quantities`
/// in `units`) at every speed whose PSD is kept.
pub fn stats_rows(c: &CaseResult, quantities: &[String], units: &[Unit]) -> String {
    let mut s = String::new();
    for (v, per_q) in &c.stats {
        for ((q, u), st) in quantities.iter().zip(units).zip(per_q) {
            let _ = write!(s, "{},", c.number);
            num(&mut s, *v);
            let _ = write!(s, ",{q},{u}");
            let m = &st.spectral;
            for x in [
                m.m0,
                m.m1,
                m.m2,
                m.m4,
                m.rms,
                m.zero_upcrossing_hz,
                m.peak_rate_hz,
                m.irregularity,
                m.vanmarcke_q,
                st.expected_peak,
            ] {
                s.push(',');
                num(&mut s, x);
            }
            for p in [st.lift_off_probability, st.prob_abs_exceeds_g] {
                s.push(',');
                if let Some(p) = p {
                    num(&mut s, p);
                }
            }
            s.push('\n');
        }
    }
    s
}

/// `index.csv`: the headline index (first set, study aggregation) with its normalised
/// quantities, rank and percent changes against case 1; then every set's index and rank under
/// every aggregation, and every set quantity's aggregated RMS and change.
pub fn index_csv(result: &StudyResult) -> String {
    let idx = result.index();
    // A quantity outside the study's columns has no unit suffix to strip.
    let unit_of = |q: &str| result.column(q).map_or(Unit::One, |c| result.units[c]);
    let bases: Vec<String> = idx
        .quantities
        .iter()
        .map(|q| base_name(q, unit_of(q)))
        .collect();
    let mut s = String::from("case");
    for b in &bases {
        let _ = write!(s, ",{b}_norm");
    }
    s.push_str(",index,rank");
    for b in &bases {
        let _ = write!(s, ",{b}_change_pct");
    }
    // Every set's quantities, once each, in set order.
    let mut extra: Vec<(usize, usize)> = Vec::new();
    let mut seen: Vec<String> = Vec::new();
    for (n, other) in result.indices.iter().enumerate() {
        if other.aggregation != result.aggregation {
            continue;
        }
        for (qi, q) in other.quantities.iter().enumerate() {
            if !seen.contains(q) {
                seen.push(q.clone());
                extra.push((n, qi));
            }
        }
    }
    for &(n, qi) in &extra {
        let q = &result.indices[n].quantities[qi];
        let _ = write!(s, ",{q}_aggregated");
        if !idx.quantities.contains(q) {
            let _ = write!(s, ",{}_change_pct", base_name(q, unit_of(q)));
        }
    }
    for other in &result.indices {
        let tag = format!(
            "{}_{}",
            other.set.replace('-', "_"),
            other.aggregation.name().replace('-', "_")
        );
        let _ = write!(s, ",index_{tag},rank_{tag}");
    }
    s.push_str(",aggregation\n");
    for (c, case) in result.cases.iter().enumerate() {
        let _ = write!(s, "{}", case.number);
        for &x in &idx.normalised[c] {
            s.push(',');
            num(&mut s, x);
        }
        s.push(',');
        num(&mut s, idx.index[c]);
        let _ = write!(s, ",{}", idx.rank[c]);
        for &x in &idx.change_pct[c] {
            s.push(',');
            num(&mut s, x);
        }
        for &(n, qi) in &extra {
            let other = &result.indices[n];
            s.push(',');
            num(&mut s, other.aggregated[c][qi]);
            if !idx.quantities.contains(&other.quantities[qi]) {
                s.push(',');
                num(&mut s, other.change_pct[c][qi]);
            }
        }
        for other in &result.indices {
            s.push(',');
            num(&mut s, other.index[c]);
            let _ = write!(s, ",{}", other.rank[c]);
        }
        let _ = writeln!(s, ",{}", idx.aggregation.name());
    }
    s
}

/// A JSON description of the road.
pub fn road_json(study: &Study, profile: Option<&crate::config::ProfileInfo>) -> serde_json::Value {
    use ridespec::road::{Coherence, TrackPsd};
    let psd = |p: &TrackPsd| match p {
        TrackPsd::PowerLaw {
            gd_n0_m3,
            n0_cpm,
            waviness,
        } => serde_json::json!({
            "kind": "power-law",
            "form": "cycles/m: Gd(n) = Gd(n0) (n/n0)^-w",
            "gd_n0_m3": gd_n0_m3, "n0_cpm": n0_cpm, "waviness": waviness,
            "iso8608_class": ridespec::road::IsoClass::ALL.iter()
                .find(|c| (c.mean_gd_n0_m3() - gd_n0_m3).abs() < 1e-15 && *n0_cpm == 0.1 && *waviness == 2.0)
                .map(|c| c.letter().to_string()),
        }),
        TrackPsd::Table { n_cpm, .. } => {
            serde_json::json!({"kind": if profile.is_some() { "estimated from the profile" } else { "table" }, "points": n_cpm.len()})
        }
    };
    let coherence = match &study.road.coherence {
        Coherence::Independent => serde_json::json!({"kind": "independent"}),
        Coherence::Identical => serde_json::json!({"kind": "identical"}),
        Coherence::Constant(r) => serde_json::json!({"kind": "constant", "rho": r}),
        Coherence::Isotropic {
            track_spacing_m,
            waviness,
        } => {
            serde_json::json!({"kind": "isotropic", "track_spacing_m": track_spacing_m, "waviness": waviness})
        }
        Coherence::Table { n_cpm, .. } => {
            let kind = if profile.is_some() {
                "estimated from the profile"
            } else {
                "table"
            };
            serde_json::json!({"kind": kind, "points": n_cpm.len()})
        }
    };
    serde_json::json!({
        "right": psd(&study.road.right),
        "left": psd(&study.road.left),
        "band_cpm": [study.road.band_cpm.0, study.road.band_cpm.1],
        "coherence": coherence,
        "profile": profile.map(|p| serde_json::json!({
            "path": p.path.display().to_string(),
            "sha256": p.sha256,
            "samples": p.samples,
            "dx_m": p.dx_m,
            "length_m": p.length_m,
            "single_track": p.single_track,
            "spectral_estimate": serde_json::to_value(&p.estimate).unwrap_or_default(),
        })),
        "psd_convention": "one-sided, spatial Gd(n) in m^3 vs n in cycles/m; temporal G(f) = Gd(f/v)/v in m^2/Hz; G_LR ∝ E[L R*]",
    })
}

/// `summary.json`: inputs, versions and headline results.
pub fn summary_json(
    study: &Study,
    source: &StudySource,
    profile: Option<&crate::config::ProfileInfo>,
    result: &StudyResult,
    files: &[String],
    compute_ms: f64,
) -> String {
    let idx = result.index();
    let headline_sets: Vec<&ridespec::study::VibrationIndex> = result
        .indices
        .iter()
        .filter(|i| i.aggregation == result.aggregation)
        .collect();
    let cases: Vec<serde_json::Value> = result
        .cases
        .iter()
        .enumerate()
        .map(|(c, r)| {
            let mut agg = serde_json::Map::new();
            let mut change = serde_json::Map::new();
            let mut indices = serde_json::Map::new();
            for set in &headline_sets {
                for (qi, q) in set.quantities.iter().enumerate() {
                    agg.insert(q.clone(), serde_json::json!(set.aggregated[c][qi]));
                    let unit = result.column(q).map_or(Unit::One, |k| result.units[k]);
                    change.insert(
                        format!("{}_change_pct", base_name(q, unit)),
                        serde_json::json!(set.change_pct[c][qi]),
                    );
                }
                indices.insert(
                    set.set.clone(),
                    serde_json::json!({"index": set.index[c], "rank": set.rank[c]}),
                );
            }
            serde_json::json!({
                "case": r.number,
                "name": r.case.name,
                "e_m": r.case.e_m,
                "f_m": r.case.f_m,
                "static": {
                    "heave_m": r.static_q.first(), "roll_rad": r.static_q.get(1), "pitch_rad": r.static_q.get(2),
                },
                "aggregated_rms": agg,
                "change_vs_case_1": change,
                "index": idx.index[c],
                "rank": idx.rank[c],
                "indices": indices,
                "body_modes_hz": r.modal.modes.iter().take(3).map(|m| m.freq_hz).collect::<Vec<_>>(),
            })
        })
        .collect();
    let best = (0..result.cases.len())
        .find(|&c| idx.rank[c] == 1)
        .map(|c| c + 1);
    let worst = (0..result.cases.len())
        .max_by_key(|&c| idx.rank[c])
        .map(|c| c + 1);
    let source = match source {
        StudySource::Embedded => serde_json::json!({"kind": "embedded", "name": "paper"}),
        StudySource::File(p) => {
            serde_json::json!({"kind": "file", "path": p.display().to_string()})
        }
    };
    let v = serde_json::json!({
        "ridespec_version": env!("CARGO_PKG_VERSION"),
        "study": study.name,
        "source": source,
        "formulation": study.formulation.name(),
        "conventions": {
            "axes": "ISO 8855: x forward, y left, z up; roll right-side-down positive, pitch nose-down positive",
            "corners": ["1 front right", "2 front left", "3 rear right", "4 rear left"],
            "psd": "one-sided in Hz, RMS^2 = integral of G(f) df",
            "cross_spectrum": "G_xy ∝ E[X Y*], G_yy = H G_uu H^H",
            "rms": "about static equilibrium",
        },
        "inputs": {
            "vehicle": study.vehicle,
            "cases": study.cases,
            "speeds_mps": study.speeds_mps,
            "report_speeds_mps": study.report_speeds_mps,
            "speed_weights": study.speed_weights,
            "road": road_json(study, profile),
            "grid": study.grid,
            "integration_band_hz": study.integration_band_hz.map(|(a, b)| [a, b]),
            "aggregation": study.aggregation.name(),
        },
        "headline": {
            "index_set": idx.set,
            "index_quantities": idx.quantities,
            "quantities": result.quantities,
            "units": result.units,
            "aggregation": idx.aggregation.name(),
            "best_case": best,
            "worst_case": worst,
            "cases": cases,
        },
        "compute_ms": compute_ms,
        "files": files,
    });
    serde_json::to_string_pretty(&v).unwrap_or_default()
}
