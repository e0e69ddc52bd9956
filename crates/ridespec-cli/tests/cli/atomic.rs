//! What `--out` guarantees (crates/ridespec-cli/src/output_set.rs, README "What --out
//! guarantees"): a run interrupted by SIGKILL, SIGTERM or SIGINT at any moment, or failing on a
//! full disk (`ulimit -f`), leaves the previous complete set or the new complete set, never a
//! mix; its staging files are gone (after the next run, for SIGKILL); files of an earlier run
//! that the new run does not write do not survive; `--out` that is a file or a special file, or
//! a folder of someone else's files, is refused and left as it was.
//!
//! The reference sets are the folder's own contents before the interrupted run (the old set)
//! and after a completed rerun of the interrupted command (the new set): the interrupted
//! folder must equal one of them file for file, byte for byte (the run time in summary.json
//! aside).

use crate::{bin, run_fails, run_ok, TestDir};
use std::collections::BTreeMap;
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The test-only pause of every file of a set (output_set.rs), to spread a run over time.
const PAUSE_ENV: &str = "RIDESPEC_TEST_PAUSE_MS";

/// A folder (or a single file) as `relative path → bytes`, with the run time in summary.json
/// removed: the only thing two runs of the same command are allowed to differ in.
type Snapshot = BTreeMap<String, Vec<u8>>;

fn snapshot(path: &Path) -> Snapshot {
    fn walk(dir: &Path, rel: &str, out: &mut Snapshot) {
        for e in std::fs::read_dir(dir).expect("read the output folder") {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            let r = if rel.is_empty() {
                name.clone()
            } else {
                format!("{rel}/{name}")
            };
            if e.file_type().unwrap().is_dir() {
                walk(&e.path(), &r, out);
            } else {
                let mut bytes = std::fs::read(e.path()).unwrap();
                if name == "summary.json" {
                    let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                    v.as_object_mut().unwrap().remove("compute_ms");
                    bytes = v.to_string().into_bytes();
                }
                out.insert(r, bytes);
            }
        }
    }
    let mut s = Snapshot::new();
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => walk(path, "", &mut s),
        Ok(_) => {
            s.insert(String::new(), std::fs::read(path).unwrap());
        }
        Err(_) => {}
    }
    s
}

/// The staging and old-set names ridespec leaves beside `out` (`.NAME.ridespec-…`).
fn leftovers(out: &Path) -> Vec<String> {
    let name = out.file_name().unwrap().to_string_lossy().into_owned();
    let prefix = format!(".{name}.ridespec-");
    let mut v: Vec<String> = std::fs::read_dir(out.parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(&prefix))
        .collect();
    v.sort();
    v
}

fn describe(s: &Snapshot) -> Vec<(String, usize)> {
    s.iter().map(|(k, v)| (k.clone(), v.len())).collect()
}

/// Runs `args` in `dir` to completion (with the test pause) and returns the wall time.
fn complete(dir: &TestDir, args: &[&str], pause_ms: u64) -> Duration {
    let t = Instant::now();
    let mut cmd = dir.command();
    cmd.args(args).env(PAUSE_ENV, pause_ms.to_string());
    run_ok(&mut cmd);
    t.elapsed()
}

/// For each signal and each moment (a fraction of a completed run's wall time), starts the
/// next variant of `variants` over the set the previous one left in `out`, sends the signal,
/// and checks: the exit status, that `out` is the old set or the new set whole, that staging
/// files are gone (after the rerun, for SIGKILL), and that a rerun completes.
fn kill_test(dir: &TestDir, out: &str, variants: [&[&str]; 2], pause_ms: u64) {
    let out_path = dir.join(out);
    let took = complete(dir, variants[0], pause_ms);
    let mut k = 1;
    // What the moments hit: signals handled by ridespec, SIGKILLs that left staging behind.
    let mut handled: Vec<&str> = Vec::new();
    let mut kill_leftovers = 0;
    let signals: [(&str, Option<(i32, i32)>); 3] = [
        ("KILL", None),
        ("TERM", Some((15, 143))),
        ("INT", Some((2, 130))),
    ];
    // Every moment is checked; on a loaded machine a moment may land before the handler is
    // installed or after the run finished, so further moments are tried (up to four rounds)
    // until each signal has interrupted at least one run mid-write.
    let hit = |handled: &[&str], kill_leftovers: usize, name: &str| {
        if name == "KILL" {
            kill_leftovers > 0
        } else {
            handled.contains(&name)
        }
    };
    for round in 0..5 {
        let fracs: &[f64] = if round == 0 {
            &[0.1, 0.4, 0.7, 0.95]
        } else {
            &[0.2, 0.35, 0.5, 0.65]
        };
        for &(name, code) in &signals {
            if round > 0 && hit(&handled, kill_leftovers, name) {
                continue;
            }
            for &frac in fracs {
                let args = variants[k % 2];
                k += 1;
                let old = snapshot(&out_path);
                assert!(!old.is_empty());
                let mut child = Command::new(bin())
                    .args(args)
                    .current_dir(dir.path())
                    .env(PAUSE_ENV, pause_ms.to_string())
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .spawn()
                    .unwrap();
                std::thread::sleep(took.mul_f64(frac));
                let sent = Command::new("kill")
                    .args(["-s", name, &child.id().to_string()])
                    .status()
                    .unwrap();
                assert!(sent.success());
                let status = child.wait().unwrap();
                let mut stderr = String::new();
                use std::io::Read;
                child
                    .stderr
                    .take()
                    .unwrap()
                    .read_to_string(&mut stderr)
                    .unwrap();
                crate::assert_no_panic(&stderr);
                let what = format!("{args:?} after SIG{name} at {frac} of {took:?}");
                match code {
                    None => {
                        assert!(
                            status.signal() == Some(9) || status.code() == Some(0),
                            "{what}: {status:?}"
                        );
                        if !leftovers(&out_path).is_empty() {
                            kill_leftovers += 1;
                        }
                    }
                    Some((sig, c)) => {
                        // 128 + the signal from ridespec's handler, 0 when the run had finished,
                        // or the signal itself when it came before main() installed the handler
                        // (a loaded machine), before any staging file existed.
                        assert!(
                            status.code() == Some(c)
                                || status.code() == Some(0)
                                || status.signal() == Some(sig),
                            "{what}: {status:?}, stderr {stderr}"
                        );
                        if status.code() == Some(c) {
                            handled.push(name);
                        }
                        assert_eq!(leftovers(&out_path), Vec::<String>::new(), "{what}");
                    }
                }
                let interrupted = snapshot(&out_path);
                if std::env::var_os("RIDESPEC_TEST_VERBOSE").is_some() {
                    eprintln!("{what}: {status:?}, left {:?}", leftovers(&out_path));
                }
                // The rerun completes, removes what a SIGKILL left, and gives the new set.
                complete(dir, args, 0);
                assert_eq!(leftovers(&out_path), Vec::<String>::new(), "{what}: rerun");
                let new = snapshot(&out_path);
                assert_ne!(old, new, "the two variants must write different sets");
                assert!(
                interrupted == old || interrupted == new,
                "{what}: the folder is neither the old set nor the new one:\n{:?}\nold {:?}\nnew {:?}",
                describe(&interrupted),
                describe(&old),
                describe(&new)
            );
            }
        }
        if signals
            .iter()
            .all(|&(name, _)| hit(&handled, kill_leftovers, name))
        {
            break;
        }
    }
    assert!(
        handled.contains(&"TERM") && handled.contains(&"INT") && kill_leftovers > 0,
        "no moment interrupted a run: handled {handled:?}, SIGKILL leftovers {kill_leftovers}"
    );
}

clitest!(
    /// `study` killed, terminated and interrupted while it computes and writes.
    kill_study,
    |dir, cmd| {
        dir.write(
            "profile.csv",
            "freq_hz,psd_g2_per_hz\n1,0.001\n100,0.001\n",
        );
        kill_test(
            &dir,
            "o",
            [
                &["study", "paper", "--out", "o", "--figures", "svg", "--battery-test", "profile.csv", "-q"],
                &["study", "paper", "--out", "o", "--no-figures", "--formulation", "paper-as-printed", "-q"],
            ],
            40,
        );
        // The second set has no battery_test.csv and no figures: nothing of the first survives.
        run_ok(dir.command().args(["study", "paper", "--out", "o", "--no-figures", "-q"]));
        assert!(!dir.join("o/battery_test.csv").exists());
        assert!(!dir.join("o/figures").exists());
    }
);

clitest!(
    /// `simulate` killed, terminated and interrupted while it streams its histories.
    kill_simulate,
    |dir, cmd| {
        kill_test(
            &dir,
            "sim",
            [
                &["simulate", "--class", "B", "--speed-mps", "20", "--duration-s", "20", "--figures", "svg", "--out", "sim", "-q"],
                &["simulate", "--class", "C", "--speed-mps", "25", "--duration-s", "20", "--no-figures", "--out", "sim", "-q"],
            ],
            60,
        );
    }
);

clitest!(
    /// `road synth` (one file) killed, terminated and interrupted.
    kill_road_synth,
    |dir, cmd| {
        kill_test(
            &dir,
            "r.erd",
            [
                &["road", "synth", "--class", "C", "--length-m", "4000", "--seed", "1", "--out", "r.erd", "-q"],
                &["road", "synth", "--class", "D", "--length-m", "4000", "--seed", "2", "--out", "r.erd", "-q"],
            ],
            150,
        );
    }
);

/// Runs `args` under `ulimit -f blocks` (no privileges needed); returns the exit status and
/// stderr.
fn under_file_limit(
    dir: &TestDir,
    blocks: u32,
    args: &[&str],
) -> (std::process::ExitStatus, String) {
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -f {blocks} && exec \"$0\" \"$@\""))
        .arg(bin())
        .args(args)
        .current_dir(dir.path())
        .output()
        .unwrap();
    (
        out.status,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

clitest!(
    /// A full disk (`ulimit -f`): the run fails with a clear message and exit status 2, the
    /// previous set survives whole, and nothing is left beside it.
    full_disk_keeps_the_previous_set,
    |dir, cmd| {
        for (out, first, second) in [
            (
                "o",
                &["study", "paper", "--out", "o", "--no-figures", "-q"][..],
                &["study", "paper", "--out", "o", "--no-figures", "--full-psd", "-q"][..],
            ),
            (
                "sim",
                &["simulate", "--class", "B", "--speed-mps", "20", "--duration-s", "5", "--out", "sim", "-q"][..],
                &["simulate", "--class", "B", "--speed-mps", "20", "--duration-s", "60", "--out", "sim", "-q"][..],
            ),
        ] {
            let mut c = dir.command();
            run_ok(c.args(first));
            let before = snapshot(&dir.join(out));
            // 2 MB in 512-byte blocks: less than the second run's largest file.
            let (status, stderr) = under_file_limit(&dir, 4096, second);
            assert_eq!(status.code(), Some(2), "{second:?}: {status:?}\n{stderr}");
            crate::assert_no_panic(&stderr);
            assert!(
                stderr.contains("cannot write") && stderr.contains("File too large"),
                "{stderr}"
            );
            assert!(stderr.contains(&format!("{out}/")), "names the file: {stderr}");
            assert_eq!(snapshot(&dir.join(out)), before, "{second:?}");
            assert_eq!(leftovers(&dir.join(out)), Vec::<String>::new());
        }
    }
);

clitest!(
    /// Files of an earlier run that a later run does not write do not survive it (issue 14:
    /// battery_test.csv used to), and the set carries its manifest.
    earlier_files_do_not_survive,
    |dir, cmd| {
        dir.write(
            "profile.csv",
            "freq_hz,psd_g2_per_hz\n1,0.001\n100,0.001\n",
        );
        run_ok(cmd.args(["study", "paper", "--out", "o", "--no-figures", "--battery-test", "profile.csv", "-q"]));
        assert!(dir.join("o/battery_test.csv").is_file());
        run_ok(dir.command().args(["study", "paper", "--out", "o", "--figures", "svg", "-q"]));
        assert!(!dir.join("o/battery_test.csv").exists());
        run_ok(dir.command().args(["study", "paper", "--out", "o", "--no-figures", "-q"]));
        assert!(!dir.join("o/figures").exists());
        let m: serde_json::Value = serde_json::from_str(&dir.read("o/.ridespec-set")).unwrap();
        let mut listed: Vec<String> = m["files"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f.as_str().unwrap().to_string())
            .collect();
        listed.push(".ridespec-set".into());
        listed.sort();
        let on_disk: Vec<String> = snapshot(&dir.join("o")).into_keys().collect();
        assert_eq!(listed, on_disk);
    }
);

clitest!(
    /// `--out` that is a regular file, a FIFO, a device or a symlink to one is refused with
    /// exit 2 and left as it was; a folder of files ridespec did not write is refused and kept.
    special_out_is_refused,
    |dir, cmd| {
        dir.write("file", "mine\n");
        assert!(Command::new("mkfifo").arg(dir.join("fifo")).status().unwrap().success());
        std::os::unix::fs::symlink(dir.join("fifo"), dir.join("to_fifo")).unwrap();
        std::os::unix::fs::symlink("/dev/null", dir.join("to_null")).unwrap();
        std::os::unix::fs::symlink(dir.join("file"), dir.join("to_file")).unwrap();
        let sim = ["simulate", "--class", "B", "--speed-mps", "20", "--duration-s", "2", "-q", "--out"];
        for out in ["file", "fifo", "to_fifo", "to_null", "to_file", "/dev/null"] {
            let mut args: Vec<&str> = vec!["study", "paper", "--no-figures", "-q", "--out", out];
            let err = run_fails(dir.command().args(&args));
            assert!(err.contains("--out") && err.contains("choose another --out"), "{err}");
            args = sim.to_vec();
            args.push(out);
            run_fails(dir.command().args(&args));
        }
        for (out, what) in [("fifo", "a FIFO"), ("to_null", "a character device")] {
            let link = format!("{out}.erd");
            std::os::unix::fs::symlink(dir.join(out), dir.join(&link)).unwrap();
            let err = run_fails(dir.command().args(["road", "synth", "--out", &link, "-q"]));
            assert!(err.contains(what), "{err}");
        }
        assert_eq!(dir.read("file"), "mine\n");
        use std::os::unix::fs::FileTypeExt;
        assert!(std::fs::metadata(dir.join("fifo")).unwrap().file_type().is_fifo());
        assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device());

        // A folder holding someone else's file, with or without an earlier set.
        std::fs::create_dir(dir.join("mine")).unwrap();
        dir.write("mine/notes.txt", "keep\n");
        let err = run_fails(dir.command().args(["study", "paper", "--no-figures", "-q", "--out", "mine"]));
        assert!(err.contains("not empty"), "{err}");
        run_ok(dir.command().args(["study", "paper", "--no-figures", "-q", "--out", "o"]));
        dir.write("o/notes.txt", "keep\n");
        let err = run_fails(dir.command().args(["study", "paper", "--no-figures", "-q", "--out", "o"]));
        assert!(err.contains("notes.txt"), "{err}");
        assert_eq!(dir.read("mine/notes.txt"), "keep\n");
        assert_eq!(dir.read("o/notes.txt"), "keep\n");
        // A symlink to a folder is followed: the set goes into the target.
        std::fs::create_dir(dir.join("real")).unwrap();
        std::os::unix::fs::symlink(dir.join("real"), dir.join("link")).unwrap();
        run_ok(dir.command().args(["road", "synth", "--out", "r.erd", "-q"]));
        run_ok(dir.command().args(["road", "psd", "r.erd", "--out", "link"]));
        assert!(dir.join("real/road_psd.csv").is_file());
        assert!(std::fs::symlink_metadata(dir.join("link")).unwrap().file_type().is_symlink());
    }
);

clitest!(
    /// The next run removes only a dead process's staging names beside this `--out`: not a
    /// live process's, not other names, not beside another `--out`.
    only_dead_staging_is_removed,
    |dir, cmd| {
        run_ok(cmd.args(["road", "synth", "--out", "r.erd", "-q"]));
        run_ok(dir.command().args(["road", "psd", "r.erd", "--out", "o"]));
        // A process that surely ended: a child waited for.
        let mut child = Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let live = std::process::id();
        let names = [
            format!(".o.ridespec-staging.{dead}"),
            format!(".o.ridespec-old.{dead}"),
            format!(".o.ridespec-staging.{live}"),
            ".o.ridespec-staging.x1".to_string(),
            format!(".other.ridespec-staging.{dead}"),
            format!(".o.{dead}.tmp"),
        ];
        for n in &names {
            std::fs::create_dir(dir.join(n)).unwrap();
            dir.write(&format!("{n}/psd.csv"), "half\n");
        }
        run_ok(dir.command().args(["road", "psd", "r.erd", "--out", "o"]));
        let left: Vec<String> = dir
            .listing("")
            .into_iter()
            .filter(|n| n.starts_with('.'))
            .collect();
        let mut want: Vec<String> = names[2..].to_vec();
        want.sort();
        assert_eq!(left, want);
    }
);

clitest!(
    /// A kill between the two renames of the fallback swap leaves the old set renamed aside
    /// and no `--out`: the next run puts it back before anything else.
    old_set_renamed_aside_comes_back,
    |dir, cmd| {
        run_ok(cmd.args(["road", "synth", "--out", "r.erd", "-q"]));
        run_ok(dir.command().args(["road", "psd", "r.erd", "--out", "o"]));
        let set = snapshot(&dir.join("o"));
        let mut child = Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let aside = format!(".o.ridespec-old.{dead}");
        std::fs::rename(dir.join("o"), dir.join(&aside)).unwrap();
        // A file of the user's in the old set: the next run, once the set is back, refuses to
        // replace it, which shows that it is back.
        dir.write(&format!("{aside}/marker.txt"), "mine\n");
        let err = run_fails(dir.command().args(["road", "psd", "r.erd", "--out", "o"]));
        assert!(err.contains("marker.txt"), "{err}");
        assert_eq!(leftovers(&dir.join("o")), Vec::<String>::new());
        std::fs::remove_file(dir.join("o/marker.txt")).unwrap();
        assert_eq!(snapshot(&dir.join("o")), set);
    }
);
