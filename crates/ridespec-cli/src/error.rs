//! The command-line tool's one error type: a message for the user, which `main` prints before
//! exiting with status 2.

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
