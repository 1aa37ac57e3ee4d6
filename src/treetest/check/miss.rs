//! What a judged expectation gives: nothing when it holds, else what was measured.

use super::super::spec::At;

/// An expectation that did not hold.
#[derive(Clone, Debug, PartialEq)]
pub struct Miss {
    /// The expectation as written (`coverage_min: 0.9`).
    pub expectation: String,
    /// Where it is written.
    pub at: At,
    /// What was measured instead.
    pub measured: String,
}

/// `None` when `ok`, else `why`: what was measured instead.
pub(super) fn unless(ok: bool, why: String) -> Option<String> {
    (!ok).then_some(why)
}
