//! Output sets: what `--out` guarantees.
//!
//! A command that writes a folder (`study`, `simulate`, `road psd`, …) writes every file into a
//! staging directory beside `--out`, `.NAME.ridespec-staging.PID`, and swaps it in whole at the
//! end ([`OutputSet::commit`]): `--out` holds the previous complete set or the new complete set,
//! never a mix, and no file of an earlier run that this run does not write survives. A command
//! that writes one file (`road synth`, `road iri`, `init`, `frf --out`) writes
//! `.NAME.ridespec-staging.PID` beside it and renames it into place ([`OutputFile`]).
//!
//! - **The swap.** On Linux the staging directory and `--out` trade places in one
//!   `renameat2(RENAME_EXCHANGE)`; the staging name then holds the old set, which is removed. On
//!   a file system without it, `--out` is renamed aside to `.NAME.ridespec-old.PID`, the staging
//!   directory renamed to `--out`, and the old set removed. A kill between those two renames
//!   leaves no `--out` but the old set beside it, and the next run puts it back first.
//! - **Failures.** An error (a full disk, a bad input found late) or a panic drops the set
//!   uncommitted: the staging directory is removed and `--out` is untouched.
//! - **SIGINT, SIGTERM, SIGHUP** remove every live staging directory and file, then exit with
//!   128 + the signal (130, 143, 129). The swap and the clean-up exclude each other, so a signal
//!   during the swap waits for it to finish.
//! - **SIGKILL** cannot be caught: the staging directory stays. The next run with the same
//!   `--out` removes the staging and old-set names of processes that no longer run, only these
//!   two forms of names, only beside this `--out`.
//! - **SIGXFSZ** is ignored, so a write past `ulimit -f` fails with "File too large" and is
//!   reported like a full disk.
//! - **What `--out` may be.** Missing (it is created, with its parents), an empty directory, or a
//!   directory holding a previous ridespec set: its manifest [`MANIFEST`] lists the files, and a
//!   directory holding anything else is refused (exit 2) rather than deleted. A directory written
//!   by an earlier ridespec without a manifest is recognised by the `files` list of its
//!   `summary.json` or `simulate.json`. A symlink to a directory is followed (the staging
//!   directory goes beside the target). A regular file, FIFO, socket or device, or a symlink to
//!   one, is refused; ridespec never replaces a special file. A one-file `--out` may be missing
//!   or a regular file (a symlink to one is followed); anything else is refused.
//! - Not covered: power loss. Files are not `fsync`ed; the guarantees hold against the process
//!   dying, not the machine.

use crate::error::UserError;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard};

/// The manifest every output set carries: JSON with `ridespec_output_set` (1), the version, the
/// command line and the `files` of the set (paths relative to `--out`).
pub const MANIFEST: &str = ".ridespec-set";

/// The middle part of a staging name: `.NAME.ridespec-staging.PID`.
const STAGING: &str = "ridespec-staging";

/// The middle part of an old set renamed aside during a swap: `.NAME.ridespec-old.PID`.
const OLD: &str = "ridespec-old";

/// Buffer of every streamed file: what a file holds in memory at most before it is written.
const BUFFER: usize = 1 << 20;

/// Test-only: when this variable holds a number of milliseconds, every file of a set pauses
/// that long after it is written, and the swap pauses once before it happens, so that the
/// interruption tests can kill a run at chosen moments. It only slows a run down.
const TEST_PAUSE_ENV: &str = "RIDESPEC_TEST_PAUSE_MS";

/// Staging directories and files of this process, removed on SIGINT, SIGTERM and SIGHUP.
/// Created, committed and removed under this lock.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn live() -> MutexGuard<'static, Vec<PathBuf>> {
    LIVE.lock().unwrap_or_else(|p| p.into_inner())
}

fn test_pause() {
    if let Some(ms) = std::env::var_os(TEST_PAUSE_ENV)
        .and_then(|v| v.to_str().and_then(|s| s.parse::<u64>().ok()))
    {
        std::thread::sleep(std::time::Duration::from_millis(ms));
    }
}

/// Installs the signal handling of the module docs: SIGINT, SIGTERM and SIGHUP remove the live
/// staging files and exit with 128 + the signal; SIGXFSZ is ignored. Called once from `main`.
pub fn install_signal_handlers() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM, SIGXFSZ};
    // A handler that only sets a flag replaces the default action (terminate): the write past
    // the limit then fails with EFBIG, which is reported.
    let _ =
        signal_hook::flag::register(SIGXFSZ, Arc::new(std::sync::atomic::AtomicBool::new(false)));
    if let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) {
        std::thread::spawn(move || {
            if let Some(sig) = signals.forever().next() {
                // Held until the process ends: no staging file is created or committed after.
                let guard = live();
                for p in guard.iter() {
                    remove_any(p);
                }
                std::process::exit(128 + sig);
            }
        });
    }
}

/// Removes a file, a symlink or a directory tree (never following a symlink).
fn remove_any(p: &Path) {
    match std::fs::symlink_metadata(p) {
        Ok(m) if m.is_dir() => {
            let _ = std::fs::remove_dir_all(p);
        }
        Ok(_) => {
            let _ = std::fs::remove_file(p);
        }
        Err(_) => {}
    }
}

fn cannot(path: &Path, what: &str, e: impl std::fmt::Display) -> UserError {
    UserError(format!("{}: cannot {what}: {e}", path.display()))
}

/// What a non-directory, non-regular file is, for the refusal message.
fn kind_of(m: &std::fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = m.file_type();
    if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else if t.is_file() {
        "a regular file"
    } else if t.is_dir() {
        "a directory"
    } else {
        "a special file"
    }
}

/// The directory and the file name of `path`, with the directory made absolute (symlinks
/// resolved) so that staging names go beside the real target.
fn split(path: &Path) -> Result<(PathBuf, String), UserError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .filter(|n| n != "." && n != "..");
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    match name {
        Some(n) => {
            let parent = std::fs::canonicalize(parent)
                .map_err(|e| cannot(parent, "use the folder of --out", e))?;
            Ok((parent, n))
        }
        None => {
            // `.`, `..`, `dir/..`: name the directory itself.
            let abs = std::fs::canonicalize(path).map_err(|e| cannot(path, "use --out", e))?;
            let n = abs
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .ok_or_else(|| UserError(format!("{}: cannot be --out", path.display())))?;
            let parent = abs.parent().unwrap_or(Path::new("/")).to_path_buf();
            Ok((parent, n))
        }
    }
}

/// Whether process `pid` is running (or cannot be told apart from a running one).
fn alive(pid: u32) -> bool {
    let Some(pid) = i32::try_from(pid)
        .ok()
        .and_then(rustix::process::Pid::from_raw)
    else {
        return false;
    };
    !matches!(
        rustix::process::test_kill_process(pid),
        Err(rustix::io::Errno::SRCH)
    )
}

/// Leftovers beside `name` in `parent` of a killed ridespec: `(path, is_old_set)` for every
/// `.NAME.ridespec-staging.PID` and `.NAME.ridespec-old.PID` whose process no longer runs.
fn leftovers(parent: &Path, name: &str) -> Vec<(PathBuf, bool)> {
    let Ok(rd) = std::fs::read_dir(parent) else {
        return Vec::new();
    };
    let me = std::process::id();
    let mut found = Vec::new();
    for entry in rd.flatten() {
        let file = entry.file_name();
        let Some(file) = file.to_str() else { continue };
        let Some(rest) = file
            .strip_prefix('.')
            .and_then(|r| r.strip_prefix(name))
            .and_then(|r| r.strip_prefix('.'))
        else {
            continue;
        };
        let (old, pid) = if let Some(p) = rest.strip_prefix(STAGING) {
            (false, p)
        } else if let Some(p) = rest.strip_prefix(OLD) {
            (true, p)
        } else {
            continue;
        };
        let Some(pid) = pid
            .strip_prefix('.')
            .filter(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()))
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        if pid == me || !alive(pid) {
            found.push((entry.path(), old));
        }
    }
    found
}

/// A set of output files written into a staging directory and swapped in whole as `--out` by
/// [`OutputSet::commit`]; dropped uncommitted, it is removed and `--out` stays as it was.
///
/// ```ignore
/// let set = OutputSet::create(out)?;           // checks --out, cleans up after a killed run
/// let mut csv = set.file("rms.csv")?;          // a streaming writer
/// csv.write_str("case,rms_m\n")?;
/// csv.finish()?;
/// set.write("figures/road.svg", svg.as_bytes())?;
/// set.commit()?;                               // --out now holds exactly these files
/// ```
pub struct OutputSet {
    /// `--out` as given, for messages.
    out: PathBuf,
    /// Where the set goes (a symlink to a directory resolved).
    target: PathBuf,
    staging: PathBuf,
    /// `.NAME.ridespec-old.PID`, for the swap without `RENAME_EXCHANGE`.
    old: PathBuf,
    /// The files finished so far, relative to `--out`.
    files: Arc<Mutex<Vec<String>>>,
    committed: bool,
}

impl OutputSet {
    /// Checks `out` (see the module docs for what it may be), creates its parent folders,
    /// removes what a killed run left beside it (restoring an old set renamed aside), and
    /// creates the staging directory.
    ///
    /// # Errors
    /// `out` is a file or a special file, or a directory holding files that are not part of a
    /// ridespec set; a folder cannot be created.
    pub fn create(out: &Path) -> Result<Self, UserError> {
        let shown = out.to_path_buf();
        // Follow a symlink to a directory; refuse one to anything else.
        let (parent, name) = match std::fs::symlink_metadata(out) {
            Ok(m) if m.file_type().is_symlink() => match std::fs::metadata(out) {
                Ok(t) if t.is_dir() => {
                    let real = std::fs::canonicalize(out).map_err(|e| cannot(out, "use", e))?;
                    split(&real)?
                }
                Ok(t) => return Err(refuse_out(out, &format!("is a symlink to {}", kind_of(&t)))),
                Err(_) => return Err(refuse_out(out, "is a symlink to nothing")),
            },
            Ok(m) if m.is_dir() => split(out)?,
            Ok(m) => return Err(refuse_out(out, &format!("is {}", kind_of(&m)))),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                if let Some(p) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
                    std::fs::create_dir_all(p)
                        .map_err(|e| cannot(p, "create the output directory", e))?;
                }
                split(out)?
            }
            Err(e) => return Err(cannot(out, "use", e)),
        };
        let target = parent.join(&name);
        let pid = std::process::id();
        let staging = parent.join(format!(".{name}.{STAGING}.{pid}"));
        let old = parent.join(format!(".{name}.{OLD}.{pid}"));

        let mut guard = live();
        // A killed run's leftovers: an old set renamed aside whose swap never finished comes
        // back if `--out` is missing; everything else goes.
        let mut left = leftovers(&parent, &name);
        left.sort_by_key(|(p, old)| (!old, modified(p)));
        for (p, was_old) in left.into_iter().rev() {
            if was_old
                && std::fs::symlink_metadata(&target).is_err()
                && std::fs::rename(&p, &target).is_ok()
            {
                continue;
            }
            remove_any(&p);
        }
        check_contents(out, &target)?;
        std::fs::create_dir(&staging).map_err(|e| cannot(&staging, "create", e))?;
        guard.push(staging.clone());
        drop(guard);
        Ok(OutputSet {
            out: shown,
            target,
            staging,
            old,
            files: Arc::new(Mutex::new(Vec::new())),
            committed: false,
        })
    }

    /// A streaming writer for `name` (relative to `--out`, `/` for a sub-folder): a buffer of a
    /// fixed size in front of the file in the staging directory. The file is part of the set
    /// once [`OutFile::finish`] succeeds; dropped unfinished, it is removed.
    ///
    /// # Errors
    /// The file cannot be created.
    pub fn file(&self, name: &str) -> Result<OutFile, UserError> {
        let path = self.staging.join(name);
        let shown = self.out.join(name);
        let guard = live();
        if !guard.contains(&self.staging) {
            return Err(UserError(format!(
                "{}: the run is stopping",
                shown.display()
            )));
        }
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| cannot(&shown, "write", e))?;
        }
        let f = std::fs::File::create(&path).map_err(|e| cannot(&shown, "write", e))?;
        drop(guard);
        Ok(OutFile {
            name: name.to_string(),
            shown,
            path,
            w: Some(std::io::BufWriter::with_capacity(BUFFER, f)),
            files: Arc::clone(&self.files),
        })
    }

    /// Writes the whole of `name` at once.
    ///
    /// # Errors
    /// As [`OutputSet::file`] and [`OutFile::finish`].
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<(), UserError> {
        let mut f = self.file(name)?;
        f.write_bytes(bytes)?;
        f.finish()
    }

    /// The files finished so far, relative to `--out`, in the order they were finished.
    pub fn files(&self) -> Vec<String> {
        self.files.lock().unwrap_or_else(|p| p.into_inner()).clone()
    }

    /// Writes the manifest and swaps the staging directory in as `--out`; the previous set is
    /// removed.
    ///
    /// # Errors
    /// The manifest cannot be written, or the swap fails (then `--out` is as it was).
    pub fn commit(mut self) -> Result<(), UserError> {
        let mut files = self.files();
        files.sort();
        let manifest = serde_json::json!({
            "ridespec_output_set": 1,
            "ridespec_version": env!("CARGO_PKG_VERSION"),
            "command": std::env::args().skip(1).collect::<Vec<_>>(),
            "files": files,
        });
        self.write(
            MANIFEST,
            serde_json::to_string_pretty(&manifest)
                .unwrap_or_default()
                .as_bytes(),
        )?;
        test_pause();
        let mut guard = live();
        if !guard.contains(&self.staging) {
            return Err(UserError(format!(
                "{}: the run is stopping",
                self.out.display()
            )));
        }
        self.swap()?;
        // The staging name now holds the old set, or nothing.
        remove_any(&self.staging);
        guard.retain(|p| p != &self.staging);
        self.committed = true;
        Ok(())
    }

    fn swap(&self) -> Result<(), UserError> {
        let (staging, target) = (&self.staging, &self.target);
        match std::fs::symlink_metadata(target) {
            Err(_) => {
                return std::fs::rename(staging, target)
                    .map_err(|e| cannot(&self.out, "move the new output set into place", e));
            }
            Ok(m) if !m.is_dir() => {
                return Err(refuse_out(&self.out, &format!("became {}", kind_of(&m))));
            }
            Ok(_) => {}
        }
        use rustix::fs::{renameat_with, RenameFlags, CWD};
        match renameat_with(CWD, staging, CWD, target, RenameFlags::EXCHANGE) {
            Ok(()) => Ok(()),
            Err(_) => {
                // No RENAME_EXCHANGE here: the old set goes aside, the new one in, and the
                // next run puts the old one back if it is killed in between.
                std::fs::rename(target, &self.old)
                    .map_err(|e| cannot(&self.out, "move the previous output set aside", e))?;
                if let Err(e) = std::fs::rename(staging, target) {
                    let _ = std::fs::rename(&self.old, target);
                    return Err(cannot(&self.out, "move the new output set into place", e));
                }
                remove_any(&self.old);
                Ok(())
            }
        }
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        if !self.committed {
            let mut guard = live();
            remove_any(&self.staging);
            guard.retain(|p| p != &self.staging);
        }
    }
}

fn modified(p: &Path) -> std::time::SystemTime {
    std::fs::symlink_metadata(p)
        .and_then(|m| m.modified())
        .unwrap_or(std::time::UNIX_EPOCH)
}

fn refuse_out(out: &Path, what: &str) -> UserError {
    UserError(format!(
        "--out {}: {what}; ridespec writes its output there as a folder and never replaces a \
         file or a special file; choose another --out",
        out.display()
    ))
}

/// Refuses a `--out` directory that holds anything but an earlier ridespec set.
fn check_contents(out: &Path, target: &Path) -> Result<(), UserError> {
    let Ok(rd) = std::fs::read_dir(target) else {
        return Ok(());
    };
    if rd.into_iter().next().is_none() {
        return Ok(());
    }
    let Some(listed) = set_files(target) else {
        return Err(UserError(format!(
            "--out {}: the folder is not empty and holds no ridespec output set (no {MANIFEST}); \
             a run replaces the whole folder, so it writes only into a new or empty folder or \
             over its own earlier output: choose another --out or empty this one",
            out.display()
        )));
    };
    let mut foreign = Vec::new();
    walk(target, "", &listed, &mut foreign);
    if foreign.is_empty() {
        return Ok(());
    }
    foreign.sort();
    let n = foreign.len();
    foreign.truncate(5);
    Err(UserError(format!(
        "--out {}: holds {n} file{} that the earlier ridespec run there did not write ({}{}); \
         a run replaces the whole folder: move them away or choose another --out",
        out.display(),
        if n == 1 { "" } else { "s" },
        foreign.join(", "),
        if n > 5 { ", …" } else { "" }
    )))
}

/// The files of the ridespec set in `dir`: its manifest's, or for a set written before
/// manifests, the `files` of its `summary.json` or `simulate.json`, or road psd's two files.
fn set_files(dir: &Path) -> Option<Vec<String>> {
    let json = |name: &str| -> Option<serde_json::Value> {
        let text = std::fs::read_to_string(dir.join(name)).ok()?;
        serde_json::from_str(&text).ok()
    };
    let list = |v: &serde_json::Value| -> Option<Vec<String>> {
        v.get("files")?
            .as_array()?
            .iter()
            .map(|f| f.as_str().map(str::to_string))
            .collect()
    };
    if let Some(m) = json(MANIFEST) {
        if m.get("ridespec_output_set").is_some() {
            let mut files = list(&m)?;
            files.push(MANIFEST.to_string());
            return Some(files);
        }
        return None;
    }
    for name in ["summary.json", "simulate.json"] {
        if let Some(v) = json(name).filter(|v| v.get("ridespec_version").is_some()) {
            let mut files = list(&v)?;
            files.push(name.to_string());
            return Some(files);
        }
    }
    json("road_fit.json")
        .filter(|v| v.get("ridespec_version").is_some())
        .map(|_| vec!["road_psd.csv".to_string(), "road_fit.json".to_string()])
}

/// Collects into `foreign` every entry under `dir` (path `rel`) that is neither a listed file
/// nor a folder on the way to one.
fn walk(dir: &Path, rel: &str, listed: &[String], foreign: &mut Vec<String>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let path = if rel.is_empty() {
            name
        } else {
            format!("{rel}/{name}")
        };
        let is_dir = e.file_type().is_ok_and(|t| t.is_dir());
        if is_dir {
            let prefix = format!("{path}/");
            if listed.iter().any(|f| f.starts_with(&prefix)) {
                walk(&e.path(), &path, listed, foreign);
            } else {
                foreign.push(format!("{path}/"));
            }
        } else if !listed.contains(&path) {
            foreign.push(path);
        }
    }
}

/// A file of an [`OutputSet`] being streamed into the staging directory.
pub struct OutFile {
    name: String,
    /// The path under `--out`, for messages.
    shown: PathBuf,
    path: PathBuf,
    w: Option<std::io::BufWriter<std::fs::File>>,
    files: Arc<Mutex<Vec<String>>>,
}

impl OutFile {
    /// Appends text.
    ///
    /// # Errors
    /// A write error (a full disk, `ulimit -f`).
    pub fn write_str(&mut self, s: &str) -> Result<(), UserError> {
        self.write_bytes(s.as_bytes())
    }

    /// Appends bytes.
    ///
    /// # Errors
    /// A write error (a full disk, `ulimit -f`).
    pub fn write_bytes(&mut self, b: &[u8]) -> Result<(), UserError> {
        match self.w.as_mut() {
            Some(w) => w.write_all(b).map_err(|e| cannot(&self.shown, "write", e)),
            None => Err(UserError(format!(
                "{}: already finished",
                self.shown.display()
            ))),
        }
    }

    /// Flushes the buffer and makes the file part of the set.
    ///
    /// # Errors
    /// A write error.
    pub fn finish(mut self) -> Result<(), UserError> {
        if let Some(mut w) = self.w.take() {
            w.flush().map_err(|e| cannot(&self.shown, "write", e))?;
            self.files
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .push(self.name.clone());
            test_pause();
        }
        Ok(())
    }
}

/// For writers that take an `std::io::Write` (a parquet or CSV writer): the bytes go through
/// the same buffer; [`OutFile::finish`] still makes the file part of the set.
impl std::io::Write for OutFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self.w.as_mut() {
            Some(w) => w.write(buf),
            None => Err(std::io::Error::other("already finished")),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self.w.as_mut() {
            Some(w) => w.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for OutFile {
    fn drop(&mut self) {
        if self.w.take().is_some() {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// One output file (`road synth --out b.erd`): streamed to `.NAME.ridespec-staging.PID` beside
/// it and renamed into place by [`OutputFile::commit`]; dropped uncommitted, the staging file is
/// removed and the path is untouched.
pub struct OutputFile {
    shown: PathBuf,
    target: PathBuf,
    staging: PathBuf,
    w: Option<std::io::BufWriter<std::fs::File>>,
}

impl OutputFile {
    /// Checks `path` (missing, a regular file, or a symlink to one), removes the staging files
    /// a killed run left beside it, and opens the staging file.
    ///
    /// # Errors
    /// `path` is a directory or a special file; the staging file cannot be created.
    pub fn create(path: &Path) -> Result<Self, UserError> {
        let refuse = |what: String| {
            UserError(format!(
                "--out {}: {what}; ridespec writes a file there and never replaces a directory \
                 or a special file; choose another --out",
                path.display()
            ))
        };
        let real = match std::fs::symlink_metadata(path) {
            Ok(m) if m.file_type().is_symlink() => match std::fs::metadata(path) {
                Ok(t) if t.is_file() => {
                    std::fs::canonicalize(path).map_err(|e| cannot(path, "use", e))?
                }
                Ok(t) => return Err(refuse(format!("is a symlink to {}", kind_of(&t)))),
                Err(_) => return Err(refuse("is a symlink to nothing".into())),
            },
            Ok(m) if m.is_file() => path.to_path_buf(),
            Ok(m) => return Err(refuse(format!("is {}", kind_of(&m)))),
            Err(_) => path.to_path_buf(),
        };
        let (parent, name) = split(&real)?;
        let target = parent.join(&name);
        let staging = parent.join(format!(".{name}.{STAGING}.{}", std::process::id()));
        let mut guard = live();
        for (p, _) in leftovers(&parent, &name) {
            remove_any(&p);
        }
        let f = std::fs::File::create(&staging).map_err(|e| cannot(path, "write", e))?;
        guard.push(staging.clone());
        drop(guard);
        Ok(OutputFile {
            shown: path.to_path_buf(),
            target,
            staging,
            w: Some(std::io::BufWriter::with_capacity(BUFFER, f)),
        })
    }

    /// Appends bytes.
    ///
    /// # Errors
    /// A write error.
    pub fn write_bytes(&mut self, b: &[u8]) -> Result<(), UserError> {
        match self.w.as_mut() {
            Some(w) => w.write_all(b).map_err(|e| cannot(&self.shown, "write", e)),
            None => Err(UserError(format!(
                "{}: already written",
                self.shown.display()
            ))),
        }
    }

    /// Flushes and renames the file into place.
    ///
    /// # Errors
    /// A write error; the rename fails.
    pub fn commit(mut self) -> Result<(), UserError> {
        if let Some(mut w) = self.w.take() {
            w.flush().map_err(|e| cannot(&self.shown, "write", e))?;
            drop(w);
            test_pause();
            let mut guard = live();
            if !guard.contains(&self.staging) {
                return Err(UserError(format!(
                    "{}: the run is stopping",
                    self.shown.display()
                )));
            }
            let renamed = std::fs::rename(&self.staging, &self.target);
            if renamed.is_err() {
                let _ = std::fs::remove_file(&self.staging);
            }
            guard.retain(|p| p != &self.staging);
            renamed.map_err(|e| cannot(&self.shown, "write", e))?;
        }
        Ok(())
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if self.w.take().is_some() {
            let mut guard = live();
            let _ = std::fs::remove_file(&self.staging);
            guard.retain(|p| p != &self.staging);
        }
    }
}

/// Writes `path` whole through an [`OutputFile`].
///
/// # Errors
/// As [`OutputFile::create`] and [`OutputFile::commit`].
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), UserError> {
    let mut f = OutputFile::create(path)?;
    f.write_bytes(bytes)?;
    f.commit()
}
