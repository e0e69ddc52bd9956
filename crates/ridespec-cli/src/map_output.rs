//! The tables of a design-space map and of sensitivities: `map.csv` (and the same columns in
//! `map.parquet`) and `sensitivity.csv`. SI units in every column name.

use crate::output::num;
use ridespec::map::MapRow;
use ridespec::model::Unit;
use ridespec::study::Sensitivities;
use std::fmt::Write as _;

/// The column of the ISO 2631-1 seat comfort total value, as in `comfort.csv`.
pub const COMFORT_COLUMN: &str = "vibration_total_value_m_s2";

/// The mean-square column of a quantity: `heave_m` → `heave_ms_m2`, `battery_acc_m_s2` →
/// `battery_acc_ms_m2_s4`, `tyre_load_ratio_fr` → `tyre_load_ratio_fr_ms`.
pub fn mean_square_column(name: &str, unit: Unit) -> String {
    let base = crate::output::base_name(name, unit);
    match unit.psd_suffix() {
        "" => format!("{base}_ms"),
        u => format!("{base}_ms_{u}"),
    }
}

/// The columns of `map.csv` and `map.parquet`: `e_m,f_m`, each quantity's aggregated RMS (as
/// in `rms.csv`), `index_<set>` per index set, the comfort total value when computed, then each
/// quantity's aggregated mean square.
pub fn map_columns(
    quantities: &[String],
    units: &[Unit],
    sets: &[&str],
    comfort: bool,
) -> Vec<String> {
    let mut c = vec!["e_m".to_string(), "f_m".to_string()];
    c.extend(quantities.iter().cloned());
    c.extend(sets.iter().map(|s| format!("index_{s}")));
    if comfort {
        c.push(COMFORT_COLUMN.into());
    }
    c.extend(
        quantities
            .iter()
            .zip(units)
            .map(|(q, u)| mean_square_column(q, *u)),
    );
    c
}

/// The values of one row, in [`map_columns`] order.
pub fn map_values(row: &MapRow, out: &mut Vec<f64>) {
    out.clear();
    out.push(row.e_m);
    out.push(row.f_m);
    out.extend(&row.rms);
    out.extend(&row.index);
    if let Some(c) = row.comfort_total_m_s2 {
        out.push(c);
    }
    out.extend(&row.mean_square);
}

/// One CSV line of values.
pub fn csv_line(buf: &mut String, xs: &[f64]) {
    for (i, &x) in xs.iter().enumerate() {
        if i > 0 {
            buf.push(',');
        }
        num(buf, x);
    }
    buf.push('\n');
}

/// The header of `sensitivity.csv`.
pub const SENSITIVITY_HEADER: &str =
    "case,e_m,f_m,parameter,parameter_value,quantity,aggregated_value,derivative,elasticity";

/// The rows of `sensitivity.csv` for one position (`case` 0 for a map's optimum): per
/// parameter, each quantity's aggregated RMS and each index set's baseline-normalised index
/// (quantity `index_<set>`). `parameter_value` is in the unit its name ends with
/// (`k_s1_n_m`: N/m), `aggregated_value` in the quantity's, `derivative` in the quantity's unit
/// per the parameter's, `elasticity` (p / value)·∂value/∂p is dimensionless.
pub fn sensitivity_rows(buf: &mut String, case: usize, s: &Sensitivities) {
    for (p, pv) in s.parameters.iter().enumerate() {
        for (q, name) in s.quantities.iter().enumerate() {
            row(
                buf,
                case,
                s,
                &pv.name,
                pv.value,
                name,
                s.rms[q],
                s.d_rms[p][q],
                s.elasticity[p][q],
            );
        }
        for (k, set) in s.index_sets.iter().enumerate() {
            row(
                buf,
                case,
                s,
                &pv.name,
                pv.value,
                &format!("index_{set}"),
                s.index[k],
                s.d_index[p][k],
                s.index_elasticity[p][k],
            );
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn row(
    buf: &mut String,
    case: usize,
    s: &Sensitivities,
    parameter: &str,
    value: f64,
    quantity: &str,
    agg: f64,
    d: f64,
    el: f64,
) {
    let _ = write!(buf, "{case},");
    for x in [s.e_m, s.f_m] {
        num(buf, x);
        buf.push(',');
    }
    let _ = write!(buf, "{parameter},");
    num(buf, value);
    let _ = write!(buf, ",{quantity},");
    num(buf, agg);
    buf.push(',');
    num(buf, d);
    buf.push(',');
    num(buf, el);
    buf.push('\n');
}

/// `sensitivity.csv` of several positions: `(case number, sensitivities)`.
pub fn sensitivity_csv(items: &[(usize, &Sensitivities)]) -> String {
    let mut s = String::from(SENSITIVITY_HEADER);
    s.push('\n');
    for (case, sens) in items {
        sensitivity_rows(&mut s, *case, sens);
    }
    s
}

/// The header of `ranking.csv`.
pub const RANKING_HEADER: &str = "case,e_m,f_m,index_set,index,rank,baseline_index,baseline_rank,baseline_change_vs_case_1_pct,rank_kept_leave_one_out_fraction,rank_kept_band_edge_fraction,rank_kept_road_class_fraction,rank_kept_vehicle_fraction,rank_stable,baseline_rank_kept_leave_one_out_fraction,baseline_rank_kept_band_edge_fraction,baseline_rank_kept_road_class_fraction,baseline_rank_kept_vehicle_fraction,baseline_rank_stable";

/// `ranking.csv`: per case and index set (under the study's aggregation), the paper's min–max
/// index and rank, the baseline-normalised index and rank with its percent change against case
/// 1, and, for each of the two rankings, the fraction of each perturbation family under which
/// the case keeps its rank and whether it is stable (`true`/`false`).
pub fn ranking_csv(
    result: &ridespec::study::StudyResult,
    stability: &ridespec::study::RankStability,
) -> String {
    let mut s = String::from(RANKING_HEADER);
    s.push('\n');
    for (c, r) in result.cases.iter().enumerate() {
        for set in &stability.sets {
            let Some(idx) = result
                .indices
                .iter()
                .find(|i| i.set == set.set && i.aggregation == stability.aggregation)
            else {
                continue;
            };
            let _ = write!(s, "{},", r.number);
            for x in [r.case.e_m, r.case.f_m] {
                num(&mut s, x);
                s.push(',');
            }
            let _ = write!(s, "{},", set.set);
            num(&mut s, idx.index[c]);
            let _ = write!(s, ",{},", idx.rank[c]);
            num(&mut s, idx.baseline_index[c]);
            let _ = write!(s, ",{},", idx.baseline_rank[c]);
            num(&mut s, 100.0 * (idx.baseline_index[c] - 1.0));
            for cs in [&set.min_max[c], &set.baseline[c]] {
                for x in [cs.leave_one_out, cs.band_edge, cs.road_class, cs.vehicle] {
                    s.push(',');
                    num(&mut s, x);
                }
                let _ = write!(s, ",{}", cs.stable);
            }
            s.push('\n');
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_square_columns_carry_the_squared_unit() {
        assert_eq!(mean_square_column("heave_m", Unit::Metre), "heave_ms_m2");
        assert_eq!(
            mean_square_column("battery_acc_m_s2", Unit::MetrePerSecond2),
            "battery_acc_ms_m2_s4"
        );
    }
}
