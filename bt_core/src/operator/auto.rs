//! The operator of runs nobody watches: every question approved at once.

use super::answers::Operator;
use super::question::{Answer, Question, Ticket};

/// Approves every question as soon as it is asked, naming why in `by` (the `Confirm`
/// leaf logs it, so a recording says the gate was passed without a person).
#[derive(Clone, Debug)]
pub struct AutoApprove {
    by: String,
}

impl AutoApprove {
    /// Approves as `by` (e.g. "auto: not interactive", "--yes").
    pub fn new(by: impl Into<String>) -> Self {
        AutoApprove { by: by.into() }
    }
}

impl Default for AutoApprove {
    /// The default operator of a tree: approves as "auto (no operator)".
    fn default() -> Self {
        AutoApprove::new("auto (no operator)")
    }
}

impl Operator for AutoApprove {
    fn ask(&self, _question: &Question) -> Ticket {
        Ticket(0)
    }
    fn answer(&self, _ticket: Ticket) -> Answer {
        Answer::Approved {
            by: self.by.clone(),
        }
    }
}
