//! The operator trait: who a tree asks.

use super::question::{Answer, Question, Ticket};

/// Answers the questions a tree asks (a terminal prompt, a web console, or nobody).
///
/// Asking never blocks: the leaf asks once, then polls [`Operator::answer`] every tick
/// until it is no longer [`Answer::Pending`], and withdraws the question when it stops
/// waiting (halted, or timed out).
pub trait Operator: Send + Sync {
    /// Put a question to the operator; the ticket names it in later calls.
    fn ask(&self, question: &Question) -> Ticket;
    /// The answer so far.
    fn answer(&self, ticket: Ticket) -> Answer;
    /// The tree no longer waits for this question (halted or timed out).
    fn withdraw(&self, _ticket: Ticket) {}
    /// Whether a question is waiting for an answer, so a runner can pace the world in
    /// the operator's time while it does.
    fn waiting(&self) -> bool {
        false
    }
}
