//! Benchmarks of the battery-position map (issue 12, Performance): the paper study's 46 speeds ×
//! 2,048 frequencies with the paper's index quantities (heave, roll, pitch), over a 121 × 61 map
//! (7,381 positions) and a 31 × 15 map (465 positions), positions only (no optimum); and the
//! engine's set-up (the battery-free FRF, G's body columns, the road factors, the baseline).
//!
//! Run with `cargo bench -p ridespec --bench map`. The machine is shared: compare the two sizes
//! (per position) within one run, and see `bench/map_rss.sh` for CPU time and peak memory.

use ridespec::map::{MapEngine, MapGrid, MapSpec};
use ridespec::study::{paper_index, Study};

fn main() {
    divan::main();
}

fn paper_study() -> Study {
    let mut study = Study::paper();
    study.index_sets = vec![paper_index()];
    study
}

fn spec(ne: f64, nf: f64) -> MapSpec {
    let grid = MapGrid::from_triples([-1.5, 1.5, ne], [-0.75, 0.75, nf]).unwrap();
    let mut spec = MapSpec::new(grid);
    spec.comfort = false;
    spec
}

fn scan(engine: &MapEngine) -> f64 {
    let mut total = 0.0;
    engine
        .scan(
            |row| {
                total += row.index[0];
                Ok(())
            },
            |_, _| {},
        )
        .unwrap();
    total
}

/// 121 × 61 = 7,381 positions × 46 speeds × 2,048 frequencies, heave, roll, pitch.
#[divan::bench(sample_count = 3, sample_size = 1)]
fn map_7381_positions(bencher: divan::Bencher) {
    let study = paper_study();
    let engine = MapEngine::new(&study, &spec(121.0, 61.0)).unwrap();
    bencher.bench(|| scan(divan::black_box(&engine)));
}

/// 31 × 15 = 465 positions, the same study.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn map_465_positions(bencher: divan::Bencher) {
    let study = paper_study();
    let engine = MapEngine::new(&study, &spec(31.0, 15.0)).unwrap();
    bencher.bench(|| scan(divan::black_box(&engine)));
}

/// The engine's set-up, once per map.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn map_setup(bencher: divan::Bencher) {
    let study = paper_study();
    let spec = spec(121.0, 61.0);
    bencher.bench(|| {
        MapEngine::new(divan::black_box(&study), &spec)
            .unwrap()
            .n_positions()
    });
}
