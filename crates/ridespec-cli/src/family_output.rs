//! The files and the terminal summary of a study on the quarter car, the half car or a general
//! model (docs/models.md#studies): what differs from the full car's is named by the model's
//! own DoFs, road inputs and quantities.

use crate::output::{base_name, num};
use crate::table::Table;
use ridespec::model::{Family, Unit};
use ridespec::study::{FamilyVehicle, Study, StudyResult};
use std::fmt::Write as _;

/// `static.csv` of a family study: per case the static displacement of every DoF (from the
/// unloaded springs) and every tyre's static load, named by its road input.
pub fn static_csv(result: &StudyResult, dofs: &[(String, bool)], inputs: &[String]) -> String {
    let mut s = String::from("case,e_m,f_m");
    for (name, rotation) in dofs {
        let _ = write!(s, ",{name}_{}", if *rotation { "rad" } else { "m" });
    }
    for i in inputs {
        let _ = write!(s, ",tyre_load_{}_n", i.strip_prefix("u_").unwrap_or(i));
    }
    s.push('\n');
    for c in &result.cases {
        let _ = write!(s, "{}", c.number);
        for x in [c.case.e_m, c.case.f_m]
            .iter()
            .chain(&c.static_q)
            .chain(&c.static_tyre_loads_n)
        {
            s.push(',');
            num(&mut s, *x);
        }
        s.push('\n');
    }
    s
}

/// The vehicle of summary.json: the model's kind, what its cases move, its DoFs and inputs,
/// and its parameters (the quarter car's and the half car's keys; a general model's parts are
/// in its file).
pub fn vehicle_json(
    v: &FamilyVehicle,
    dofs: &[(String, bool)],
    inputs: &[String],
) -> serde_json::Value {
    let parameters = match &v.model {
        Family::QuarterCar(q) => serde_json::to_value(q).unwrap_or_default(),
        Family::HalfCar(h) => serde_json::to_value(h).unwrap_or_default(),
        Family::General(_) => serde_json::Value::Null,
    };
    let moves = match &v.model {
        Family::QuarterCar(_) => serde_json::Value::Null,
        Family::HalfCar(_) => serde_json::json!("battery (battery_e_m = e_m)"),
        Family::General(_) => serde_json::json!(v.moved_payload()),
    };
    serde_json::json!({
        "model": v.kind(),
        "moves": moves,
        "dofs": dofs.iter().map(|(n, _)| n).collect::<Vec<_>>(),
        "road_inputs": inputs,
        "parameters": parameters,
    })
}

/// summary.json of a family study: the full-car study's, its vehicle and static state written
/// in the model's own terms.
pub fn patch_summary(
    json: &str,
    v: &FamilyVehicle,
    result: &StudyResult,
    dofs: &[(String, bool)],
    inputs: &[String],
) -> String {
    let Ok(mut value) = serde_json::from_str::<serde_json::Value>(json) else {
        return json.to_string();
    };
    value["inputs"]["vehicle"] = vehicle_json(v, dofs, inputs);
    if let Some(cases) = value["headline"]["cases"].as_array_mut() {
        for (c, r) in cases.iter_mut().zip(&result.cases) {
            let mut st = serde_json::Map::new();
            for ((name, rotation), x) in dofs.iter().zip(&r.static_q) {
                let unit = if *rotation { "rad" } else { "m" };
                st.insert(format!("{name}_{unit}"), serde_json::json!(x));
            }
            c["static"] = serde_json::Value::Object(st);
            c["body_modes_hz"] = serde_json::Value::Null;
            c["modes_hz"] =
                serde_json::json!(r.modal.modes.iter().map(|m| m.freq_hz).collect::<Vec<_>>());
        }
    }
    serde_json::to_string_pretty(&value).unwrap_or_else(|_| json.to_string())
}

/// A quantity's value in the terminal's units (mm, degrees, m/s², N), with the unit label.
pub fn terminal(x: f64, unit: Unit) -> (f64, &'static str) {
    match unit {
        Unit::Metre => (1e3 * x, "mm"),
        Unit::Radian => (x.to_degrees(), "deg"),
        Unit::MetrePerSecond => (1e3 * x, "mm/s"),
        Unit::RadianPerSecond => (x.to_degrees(), "deg/s"),
        Unit::MetrePerSecond2 => (x, "m/s²"),
        Unit::RadianPerSecond2 => (x, "rad/s²"),
        Unit::Newton => (x, "N"),
        Unit::One => (x, ""),
    }
}

/// The terminal summary of a family study: per case its position, the mean RMS over speeds of
/// the headline index set's quantities, and the index and rank of every set.
pub fn summary_text(
    study: &Study,
    result: &StudyResult,
    names: &[String],
    dir: &std::path::Path,
    ms: f64,
) -> String {
    let idx = result.index();
    let kind = study.family.as_ref().map_or("full-car", |f| f.kind());
    let mut s = format!(
        "Study `{}` of the {kind} model: {} case(s) × {} speeds ({}–{} m/s) × {} frequencies\n",
        study.name,
        study.cases.len(),
        study.speeds_mps.len(),
        study.speeds_mps.first().copied().unwrap_or(0.0),
        study.speeds_mps.last().copied().unwrap_or(0.0),
        result.freqs_hz.len(),
    );
    if let Some(f) = &study.family {
        s.push_str(match &f.model {
            Family::QuarterCar(_) => "One case: the quarter car has nothing to move.\n",
            Family::HalfCar(_) => "Each case moves the battery along the centre line to e.\n",
            Family::General(_) => "",
        });
        if let Family::General(_) = f.model {
            let _ = writeln!(
                s,
                "Each case moves the payload `{}` to (e, f).",
                f.moved_payload()
            );
        }
    }
    let _ = writeln!(
        s,
        "RMS about static equilibrium, mean over speeds; index `{}` over {} ({} over speeds, min–max normalised across these cases; rank 1 = least vibration).\n",
        idx.set,
        idx.quantities.join(", "),
        idx.aggregation.name()
    );
    let cols: Vec<usize> = idx
        .quantities
        .iter()
        .filter_map(|q| result.column(q))
        .collect();
    let sets: Vec<&ridespec::study::VibrationIndex> = result
        .indices
        .iter()
        .filter(|i| i.aggregation == result.aggregation)
        .collect();
    let mut header: Vec<String> = ["case", "name", "e m", "f m"].map(String::from).to_vec();
    for &k in &cols {
        let (_, unit) = terminal(1.0, result.units[k]);
        header.push(format!(
            "{} {unit}",
            base_name(&result.quantities[k], result.units[k])
        ));
    }
    for set in &sets {
        header.push(format!("{} index", set.set));
        header.push("rank".into());
    }
    let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut left = vec![false; hdr.len()];
    left[1] = true;
    let mut t = Table::new(&hdr, &left);
    for (c, r) in result.cases.iter().enumerate() {
        let mut row = vec![
            r.number.to_string(),
            r.case.name.clone(),
            format!("{:.2}", r.case.e_m),
            format!("{:.2}", r.case.f_m),
        ];
        for &k in &cols {
            let (x, _) = terminal(result.mean_rms(c, k), result.units[k]);
            row.push(crate::report::sig(x, 4));
        }
        for set in &sets {
            row.push(format!("{:.3}", set.index[c]));
            row.push(set.rank[c].to_string());
        }
        t.row(row);
    }
    s.push_str(&t.render());
    let _ = write!(
        s,
        "\nWrote {} files to {}/ in {:.0} ms: {}\n",
        names.len(),
        dir.display(),
        ms,
        names.join(" ")
    );
    s
}
