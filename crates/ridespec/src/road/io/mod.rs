//! Road profile files: ERD and CSV, read and written.

mod erd;

pub use erd::*;
