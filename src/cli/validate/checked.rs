//! What checking one file found, as every kind of file reports it.

use bt_core::Report;

/// What checking one file found, and what the file is in a few words for its verdict
/// (`3 trees, main: hip`, `scenario: Hip, seed 0`).
pub(super) struct Checked {
    /// Every finding, located in the file's text.
    pub report: Report,
    /// What the file holds.
    pub what: String,
}

/// `1 tree`, `3 trees`.
pub(super) fn count(n: usize, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}
