//! The library's one error type.
//!
//! Every fallible function returns [`Result`]. Errors about user data name the parameter (`key`)
//! in the vocabulary of the study file, so the CLI can point at the offending line.

/// Everything that can go wrong in ridespec's numerics.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is outside its physical range (negative mass, NaN, inverted band, ...).
    #[error("`{key}`: {reason}")]
    InvalidParameter {
        /// The parameter's name, as written in a study or vehicle file.
        key: String,
        /// What is wrong with it, in words a user can act on.
        reason: String,
    },
    /// A matrix that must be invertible is singular (for example K of a vehicle with no wheelbase).
    #[error("{what} is singular: {hint}")]
    Singular {
        /// Which matrix.
        what: String,
        /// Which parameters usually cause it.
        hint: String,
    },
    /// A numerical routine did not converge.
    #[error("{0} did not converge")]
    NoConvergence(String),
    /// A text format (ERD, CSV, tables) could not be read.
    #[error("{}", place(*line, *column, message))]
    Parse {
        /// 1-based line number of the problem (0 when it is about the whole input).
        line: usize,
        /// 1-based column of the problem on that line, counting characters (not bytes); 0 when
        /// it is about the whole line.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// Arrays that must agree in length do not.
    #[error("{what}: expected {expected} values, found {found}")]
    Length {
        /// What was being sized.
        what: String,
        /// The length required.
        expected: usize,
        /// The length given.
        found: usize,
    },
}

/// Shorthand for `std::result::Result<T, ridespec::Error>`.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An [`Error::InvalidParameter`] for `key`.
    pub fn invalid(key: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::InvalidParameter {
            key: key.into(),
            reason: reason.into(),
        }
    }

    /// An [`Error::Parse`] at 1-based `line`, about the whole line.
    pub fn parse(line: usize, message: impl Into<String>) -> Self {
        Error::parse_at(line, 0, message)
    }

    /// An [`Error::Parse`] at 1-based `line` and `column` (characters, not bytes).
    pub fn parse_at(line: usize, column: usize, message: impl Into<String>) -> Self {
        Error::Parse {
            line,
            column,
            message: message.into(),
        }
    }

    /// The parameter key this error is about, when it is about one.
    pub fn key(&self) -> Option<&str> {
        match self {
            Error::InvalidParameter { key, .. } => Some(key),
            _ => None,
        }
    }
}

/// `line 3, column 7: message` (the column left out when it is 0).
fn place(line: usize, column: usize, message: &str) -> String {
    if column > 0 {
        format!("line {line}, column {column}: {message}")
    } else {
        format!("line {line}: {message}")
    }
}

/// The 1-based column, in characters, at which `part` (a subslice of `line`) starts; 1 when it
/// is not a subslice of `line`.
pub(crate) fn column_of(line: &str, part: &str) -> usize {
    let start = (part.as_ptr() as usize).wrapping_sub(line.as_ptr() as usize);
    match line.get(..start) {
        Some(before) if start <= line.len() => before.chars().count() + 1,
        _ => 1,
    }
}

/// A number read from `tok` at column `col` of `line`, as [`parse_number`] but located.
pub(crate) fn parse_number_at(tok: &str, line: usize, col: usize, what: &str) -> Result<f64> {
    parse_number(tok, line, what).map_err(|e| match e {
        Error::Parse { message, .. } => Error::parse_at(line, col, message),
        other => other,
    })
}

/// At most 40 characters of `s`, for messages about arbitrary input.
pub(crate) fn shorten(s: &str) -> String {
    let mut out: String = s.chars().take(40).collect();
    if s.chars().nth(40).is_some() {
        out.push('…');
    }
    out
}

/// A finite number read from text, or a parse error at `line` naming `what` (a column, a
/// keyword) and quoting the token: the one number reader of every text format.
pub(crate) fn parse_number(tok: &str, line: usize, what: &str) -> Result<f64> {
    match tok.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(Error::parse(
            line,
            format!("`{}` in {what} is not a finite number", shorten(tok)),
        )),
        Err(_) => Err(Error::parse(
            line,
            format!("`{}` in {what} is not a number", shorten(tok)),
        )),
    }
}

/// Checks that `value` is finite.
///
/// # Errors
///
/// [`Error::InvalidParameter`] for `key` when `value` is NaN or infinite.
pub fn finite(key: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::invalid(
            key,
            format!("must be a finite number, got {value}"),
        ))
    }
}

/// Checks that `value` is finite and strictly positive.
///
/// # Errors
///
/// [`Error::InvalidParameter`] for `key` when `value` is NaN, infinite, zero or negative.
pub fn positive(key: &str, value: f64) -> Result<f64> {
    finite(key, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(
            key,
            format!("must be greater than zero, got {value}"),
        ))
    }
}

/// Checks that `value` is finite and not negative.
///
/// # Errors
///
/// [`Error::InvalidParameter`] for `key` when `value` is NaN, infinite or negative.
pub fn non_negative(key: &str, value: f64) -> Result<f64> {
    finite(key, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(
            key,
            format!("must not be negative, got {value}"),
        ))
    }
}

/// Checks that `[lo, hi]` is a finite, non-empty interval with `lo >= 0`.
///
/// # Errors
///
/// [`Error::InvalidParameter`] for `key` when a limit is not finite, `lo` is negative, `hi` is
/// not positive, or `lo >= hi`.
pub fn band(key: &str, lo: f64, hi: f64) -> Result<(f64, f64)> {
    non_negative(key, lo)?;
    positive(key, hi)?;
    if lo < hi {
        Ok((lo, hi))
    } else {
        Err(Error::invalid(
            key,
            format!("the lower limit {lo} must be below the upper limit {hi}"),
        ))
    }
}
