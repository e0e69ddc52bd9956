//! The committed fuzz corpus (`fuzz/corpus/`) and the hostile-input corpus
//! (`tests/hostile/`) replayed through the CLI's own readers, which the `cargo fuzz` targets do
//! not reach (they fuzz the library's parsers): the TOML locator of study and vehicle files
//! ([`config::Located`]), the UTF-8 check, and the map's speed tables ([`speed_csv`]). No input
//! may panic, and every error must be located: `FILE:LINE:COL: ` for the file that was read,
//! or an error about the profile a study names.

use crate::{config, speed_csv};
use std::path::{Path, PathBuf};

fn files(dir: &str) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut v: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap_or_else(|e| panic!("{}: {e}", root.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    v.sort();
    v
}

/// Whether `message` starts `FILE:LINE:COL: ` for `file`.
fn located_in(message: &str, file: &Path) -> bool {
    let Some(rest) = message.strip_prefix(&format!("{}:", file.display())) else {
        return false;
    };
    let mut parts = rest.splitn(3, ':');
    let digits =
        |s: Option<&str>| s.is_some_and(|s| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()));
    digits(parts.next()) && digits(parts.next()) && parts.next().is_some_and(|r| r.starts_with(' '))
}

/// A study or vehicle file read from a folder that does not exist, so a profile it names is
/// not found (its error is then placed at `road.profile`).
const AT: &str = "/nonexistent-ridespec-corpus/in.toml";

#[test]
fn toml_corpus_errors_are_located_and_nothing_panics() {
    let path = Path::new(AT);
    let mut inputs = files("../../fuzz/corpus/study_toml");
    inputs.extend(files("../../fuzz/corpus/vehicle_toml"));
    inputs.extend(
        files("tests/hostile")
            .into_iter()
            .filter(|p| p.extension().is_some_and(|e| e == "toml")),
    );
    assert!(
        inputs.len() > 1000,
        "the corpus lost files: {}",
        inputs.len()
    );
    let mut unlocated = Vec::new();
    let (mut studies, mut vehicles) = (0, 0);
    for input in &inputs {
        let bytes = std::fs::read(input).unwrap();
        // As the CLI reads a file: the UTF-8 check first, located at the bad byte.
        let text = match config::utf8(path, bytes.clone()) {
            Ok(t) => t,
            Err(e) => {
                if !located_in(&e.0, path) {
                    unlocated.push((input.clone(), e.0));
                }
                // The rest as the fuzzer feeds it.
                String::from_utf8_lossy(&bytes).into_owned()
            }
        };
        match config::study_from_str(path, &text) {
            Ok(_) => studies += 1,
            Err(e) => {
                let about_profile = e.0.contains("`road.profile`");
                if !located_in(&e.0, path) && !about_profile {
                    unlocated.push((input.clone(), e.0));
                }
            }
        }
        match config::vehicle_from_str(path, &text) {
            Ok(_) => vehicles += 1,
            Err(e) => {
                if !located_in(&e.0, path) {
                    unlocated.push((input.clone(), e.0));
                }
            }
        }
    }
    // The corpus holds valid files too: the readers were exercised past the errors.
    assert!(
        studies > 10 && vehicles > 10,
        "{studies} studies, {vehicles} vehicles read"
    );
    let shown: Vec<String> = unlocated
        .iter()
        .take(10)
        .map(|(f, m)| format!("{}: {m}", f.display()))
        .collect();
    assert!(
        unlocated.is_empty(),
        "{} errors without FILE:LINE:COL, for example:\n{}",
        unlocated.len(),
        shown.join("\n")
    );
}

#[test]
fn table_corpus_through_the_map_speed_tables() {
    let path = Path::new("/nonexistent-ridespec-corpus/speeds.csv");
    let mut inputs = files("../../fuzz/corpus/read_tables");
    inputs.extend(
        files("tests/hostile")
            .into_iter()
            .filter(|p| p.extension().is_some_and(|e| e == "csv")),
    );
    assert!(
        inputs.len() > 100,
        "the corpus lost files: {}",
        inputs.len()
    );
    let mut unlocated = Vec::new();
    let mut read = 0;
    for input in &inputs {
        let bytes = std::fs::read(input).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        for header in [speed_csv::HISTOGRAM_HEADER, speed_csv::DRIVE_CYCLE_HEADER] {
            // The same rows under either header, so that the rows are read, not only refused.
            let body = text.split_once('\n').map_or("", |(_, b)| b);
            for t in [text.to_string(), format!("{}\n{body}", header.join(","))] {
                match speed_csv::parse(path, &t, header) {
                    Ok(table) => {
                        read += 1;
                        assert_eq!(table.x.len(), table.y.len());
                        let e = table.error_at(table.x.len() - 1, 1, "m");
                        assert!(located_in(&e.0, path), "{}", e.0);
                    }
                    Err(e) => {
                        if !located_in(&e.0, path) {
                            unlocated.push((input.clone(), e.0));
                        }
                    }
                }
            }
        }
    }
    assert!(read > 10, "only {read} tables read");
    let shown: Vec<String> = unlocated
        .iter()
        .take(10)
        .map(|(f, m)| format!("{}: {m}", f.display()))
        .collect();
    assert!(
        unlocated.is_empty(),
        "{} errors without FILE:LINE:COL, for example:\n{}",
        unlocated.len(),
        shown.join("\n")
    );
}
