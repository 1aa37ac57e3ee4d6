//! The console's operator: a `Confirm` gate's question waits for a logged-in user to
//! answer it in a browser.

use std::collections::HashMap;
use std::sync::{Mutex, MutexGuard};

use bt_core::{Answer, Operator, Question, Ticket};
use serde::Serialize;

/// A question shown on the live page.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Pending {
    /// Its ticket, sent back with the answer.
    pub ticket: u64,
    /// What to approve.
    pub message: String,
    /// Tree time it was asked, s.
    pub asked_at_s: f64,
    /// How long the tree waits, s.
    pub timeout_s: f64,
}

#[derive(Default)]
struct State {
    next: u64,
    pending: Option<Pending>,
    answered: HashMap<u64, Answer>,
}

/// Questions asked by a run's tree, answered from the browser.
#[derive(Default)]
pub struct ConsoleOperator {
    state: Mutex<State>,
}

impl ConsoleOperator {
    fn state(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The question waiting, if any.
    pub fn pending(&self) -> Option<Pending> {
        self.state().pending.clone()
    }

    /// Answer the waiting question `ticket`; false when it is not the one waiting (already
    /// answered, withdrawn, or never asked).
    pub fn answer_with(&self, ticket: u64, answer: Answer) -> bool {
        let mut s = self.state();
        if s.pending.as_ref().map(|p| p.ticket) != Some(ticket) {
            return false;
        }
        s.pending = None;
        s.answered.insert(ticket, answer);
        true
    }
}

impl Operator for ConsoleOperator {
    fn ask(&self, q: &Question) -> Ticket {
        let mut s = self.state();
        s.next += 1;
        let ticket = s.next;
        s.pending = Some(Pending {
            ticket,
            message: q.message.clone(),
            asked_at_s: q.asked_at.as_secs_f64(),
            timeout_s: q.timeout.as_secs_f64(),
        });
        Ticket(ticket)
    }

    fn answer(&self, ticket: Ticket) -> Answer {
        let s = self.state();
        match s.answered.get(&ticket.0) {
            Some(a) => a.clone(),
            None if s.pending.as_ref().map(|p| p.ticket) == Some(ticket.0) => Answer::Pending,
            None => Answer::Refused {
                by: "the console".into(),
                reason: "the question was withdrawn".into(),
            },
        }
    }

    fn withdraw(&self, ticket: Ticket) {
        let mut s = self.state();
        if s.pending.as_ref().map(|p| p.ticket) == Some(ticket.0) {
            s.pending = None;
        }
    }

    fn waiting(&self) -> bool {
        self.state().pending.is_some()
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;

    #[test]
    fn a_question_waits_until_answered_once() {
        let op = ConsoleOperator::default();
        let t = op.ask(&Question {
            node: bt_core::NodeId(0),
            path: "p".into(),
            message: "Peel?".into(),
            asked_at: Duration::ZERO,
            timeout: Duration::from_secs(5),
        });
        assert!(op.waiting());
        assert_eq!(op.answer(t), Answer::Pending);
        assert!(
            !op.answer_with(t.0 + 1, Answer::Approved { by: "x".into() }),
            "not that one"
        );
        assert!(op.answer_with(t.0, Answer::Approved { by: "ana".into() }));
        assert!(
            !op.answer_with(t.0, Answer::Approved { by: "bob".into() }),
            "once"
        );
        assert_eq!(op.answer(t), Answer::Approved { by: "ana".into() });
        assert!(!op.waiting());
    }
}
