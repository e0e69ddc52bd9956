//! One module per command.

pub(crate) mod road;
pub(crate) mod simulate;
