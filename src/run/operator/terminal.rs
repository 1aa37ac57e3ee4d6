//! A `Confirm` gate answered at the terminal: the question on standard error, the answer
//! a line on standard input, read by a thread so that the run goes on while it waits.

use std::collections::HashMap;
use std::io::{BufRead, Write};
use std::sync::mpsc::{self, Receiver, TryRecvError};
use std::sync::{Mutex, MutexGuard};

use bt_core::{Answer, Operator, Question, Ticket};

/// Asks on standard error and reads `y`/`yes` (approve) or anything else (refuse, the
/// line as the reason) from standard input.
pub struct TerminalOperator {
    state: Mutex<State>,
    who: String,
}

#[derive(Default)]
struct State {
    next: u64,
    pending: Option<(Ticket, String)>,
    answered: HashMap<Ticket, Answer>,
    /// Lines of standard input; the reader starts at the first question.
    lines: Option<Receiver<String>>,
}

impl TerminalOperator {
    /// Answers as the login name ($USER), else "the terminal".
    pub fn new() -> Self {
        TerminalOperator {
            state: Mutex::new(State::default()),
            who: std::env::var("USER").unwrap_or_else(|_| "the terminal".into()),
        }
    }

    fn state(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }
}

impl Default for TerminalOperator {
    fn default() -> Self {
        Self::new()
    }
}

/// One thread for the process's standard input: a second reader would race the first
/// for the next line.
fn read_lines() -> Receiver<String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in std::io::stdin().lock().lines() {
            let Ok(line) = line else { break };
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    rx
}

impl Operator for TerminalOperator {
    fn ask(&self, q: &Question) -> Ticket {
        let mut s = self.state();
        s.next += 1;
        let ticket = Ticket(s.next);
        // Lines typed before this question are not its answer.
        let lines = s.lines.get_or_insert_with(read_lines);
        while lines.try_recv().is_ok() {}
        s.pending = Some((ticket, q.message.clone()));
        let mut err = std::io::stderr().lock();
        // A terminal that cannot be written to still answers from stdin.
        let _ = writeln!(
            err,
            "\n>>> confirm: {}\n    type y and Enter to approve, anything else to refuse (waits {})",
            q.message,
            bt_core::duration::format_duration(q.timeout)
        );
        ticket
    }

    fn answer(&self, ticket: Ticket) -> Answer {
        let mut s = self.state();
        if let Some(a) = s.answered.get(&ticket) {
            return a.clone();
        }
        if s.pending.as_ref().map(|p| p.0) != Some(ticket) {
            return Answer::Refused {
                by: self.who.clone(),
                reason: "the question was withdrawn".into(),
            };
        }
        let line = match s.lines.as_ref().map(Receiver::try_recv) {
            Some(Ok(line)) => Some(line),
            Some(Err(TryRecvError::Empty)) => return Answer::Pending,
            Some(Err(TryRecvError::Disconnected)) | None => None,
        };
        let answer = match line.as_deref().map(str::trim) {
            Some(l) if l.eq_ignore_ascii_case("y") || l.eq_ignore_ascii_case("yes") => {
                Answer::Approved {
                    by: self.who.clone(),
                }
            }
            Some(l) => Answer::Refused {
                by: self.who.clone(),
                reason: if l.is_empty() {
                    "no".into()
                } else {
                    l.to_owned()
                },
            },
            None => Answer::Refused {
                by: self.who.clone(),
                reason: "standard input closed".into(),
            },
        };
        s.pending = None;
        s.answered.insert(ticket, answer.clone());
        answer
    }

    fn withdraw(&self, ticket: Ticket) {
        let mut s = self.state();
        if s.pending.as_ref().map(|p| p.0) == Some(ticket) {
            s.pending = None;
        }
        s.answered.remove(&ticket);
    }

    fn waiting(&self) -> bool {
        self.state().pending.is_some()
    }
}
