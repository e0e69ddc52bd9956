//! One battery-position map of the paper study, a fixed workload for timings and peak memory
//! (`bench/map_rss.sh`, `bench/map_numpy.py`):
//!
//! `cargo run --release -p ridespec --example map_once -- [N_E] [N_F] [paper|default]`
//!
//! N_E × N_F positions (default 121 × 61 = 7,381) over e ∈ [−1.5, 1.5] m, f ∈ [−0.75, 0.75] m,
//! 46 speeds × 2,048 frequencies. `paper` (default): the paper's index quantities (heave, roll,
//! pitch) and no comfort value; `default`: the paper study's index sets and the comfort value.
//! Prints the timings, a checksum, and the peak resident memory (VmHWM) of the process; with a
//! fourth argument `rows`, every row's e, f and aggregated RMS values first (`row,e,f,…`).
use ridespec::map::{MapEngine, MapGrid, MapSpec};
use ridespec::study::{paper_index, Study};

fn main() {
    let mut args = std::env::args().skip(1);
    let ne: f64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(121.0);
    let nf: f64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(61.0);
    let which = args.next().unwrap_or_else(|| "paper".into());
    // `rows`: print every row's e, f and RMS values (CSV) for a comparison.
    let print_rows = args.next().is_some_and(|a| a == "rows");
    let mut study = Study::paper();
    let grid = MapGrid::from_triples([-1.5, 1.5, ne], [-0.75, 0.75, nf]).expect("a valid grid");
    let mut spec = MapSpec::new(grid);
    if which == "paper" {
        study.index_sets = vec![paper_index()];
        spec.comfort = false;
    }
    let engine = MapEngine::new(&study, &spec).expect("the map engine builds");
    let mut checksum = 0.0;
    let mut rows = 0usize;
    let summary = engine
        .run(
            |row| {
                checksum += row.index[0];
                rows += 1;
                if print_rows {
                    let rms: Vec<String> = row.rms.iter().map(|x| format!("{x:.15e}")).collect();
                    println!("row,{},{},{}", row.e_m, row.f_m, rms.join(","));
                }
                Ok(())
            },
            |_, _| {},
        )
        .expect("the map runs");
    let t = summary.timings;
    let hwm = std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM"))
                .map(|l| l.split_whitespace().nth(1).unwrap_or("0").to_string())
        })
        .unwrap_or_default();
    let o = &summary.optima[0];
    println!(
        "{which}: {rows} positions, {} quantities; setup {:.3} s, positions {:.3} s ({:.1} µs per position), optimum {:.3} s; \
         optimum ({:.4}, {:.4}) m index {:.6}; checksum {checksum:.9e}; VmHWM {hwm} kB",
        engine.quantities().len(),
        t.setup_s,
        t.positions_s,
        1e6 * t.positions_s / rows as f64,
        t.optimum_s,
        o.e_m,
        o.f_m,
        o.value,
    );
}
