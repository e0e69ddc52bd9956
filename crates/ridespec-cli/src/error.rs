//! The command-line tool's one error type: a message for the user, which `main` prints before
//! exiting with status 2; and the one way a position in a file is written.

use std::path::Path;

/// A user-facing error: the CLI prints it and exits with status 2.
#[derive(Debug)]
pub struct UserError(pub String);

impl std::fmt::Display for UserError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl From<ridespec::Error> for UserError {
    fn from(e: ridespec::Error) -> Self {
        UserError(e.to_string())
    }
}

/// `FILE:LINE:COL: message`, the form of every located error (columns count characters).
pub fn at(path: &Path, line: usize, col: usize, message: &str) -> UserError {
    UserError(format!(
        "{}:{}:{}: {message}",
        path.display(),
        line.max(1),
        col.max(1)
    ))
}

/// An error of a library reader of the file `path`: a parse error at its line and column
/// (`FILE:LINE:COL: message`), any other error after the file's name.
pub fn in_file(path: &Path, e: ridespec::Error) -> UserError {
    match e {
        ridespec::Error::Parse {
            line,
            column,
            message,
        } => at(path, line, column, &message),
        other => UserError(format!("{}: {other}", path.display())),
    }
}

/// `s` with every control character (escape sequences, bells, line breaks, tabs, DEL and the
/// C1 controls) written as a visible `\u{1b}`-style escape, for text that reaches a terminal,
/// a figure or a report. Everything else, markup included, is left to the writer's own
/// escaping.
pub fn printable(s: &str) -> std::borrow::Cow<'_, str> {
    if !s.chars().any(char::is_control) {
        return std::borrow::Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if c.is_control() {
            out.push_str(&format!("\\u{{{:x}}}", c as u32));
        } else {
            out.push(c);
        }
    }
    std::borrow::Cow::Owned(out)
}

/// [`printable`] for a message of several lines: line breaks are kept, every other control
/// character is escaped.
pub fn printable_lines(s: &str) -> String {
    s.split('\n')
        .map(|l| printable(l.strip_suffix('\r').unwrap_or(l)).into_owned())
        .collect::<Vec<_>>()
        .join("\n")
}
