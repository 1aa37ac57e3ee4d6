//! Confirm: holds the tree until the operator approves, fails when refused or timed out.

use std::sync::Arc;
use std::time::Duration;

use crate::leaf::{Ctx, Leaf};
use crate::manifest::NodeManifest;
use crate::operator::{Answer, Question, Ticket};
use crate::registry::{Registry, RegistryError};
use crate::status::{Failure, NodeResult, Status};

crate::leaf_ports! {
    /// Confirm's ports.
    struct Ports {
        /// What the operator is asked to approve, in plain words.
        message: in Arc<str>, required;
        /// How long to wait for an answer (tree time) before failing, e.g. "5min".
        timeout: in Duration = Duration::from_secs(300), range(0.0..=3600.0);
    }
}

struct Confirm {
    ports: Ports,
    waiting: Option<(Ticket, Duration, Arc<str>)>,
}

impl Confirm {
    fn settle<W: ?Sized>(&mut self, cx: &mut Ctx<'_, W>) -> NodeResult {
        let Some((ticket, until, message)) = self.waiting.clone() else {
            return Ok(Status::Failure);
        };
        match cx.operator().answer(ticket) {
            Answer::Pending if cx.now() >= until => {
                cx.operator().withdraw(ticket);
                self.waiting = None;
                Err(Failure::new(
                    "timeout",
                    format!("no answer in time to \"{message}\""),
                ))
            }
            Answer::Pending => Ok(Status::Running),
            Answer::Approved { by } => {
                self.waiting = None;
                cx.log(&format!("approved by {by}: {message}"));
                Ok(Status::Success)
            }
            Answer::Refused { by, reason } => {
                self.waiting = None;
                cx.log(&format!("refused by {by}: {message}"));
                Err(Failure::new(
                    "refused",
                    format!("{by} refused \"{message}\": {reason}"),
                ))
            }
        }
    }
}

impl<W: ?Sized> Leaf<W> for Confirm {
    fn on_start(&mut self, cx: &mut Ctx<'_, W>) -> NodeResult {
        let message = self.ports.message(cx)?;
        let timeout = self.ports.timeout(cx)?;
        let question = Question {
            node: cx.node(),
            path: cx.path().to_owned(),
            message: message.to_string(),
            asked_at: cx.now(),
            timeout,
        };
        let ticket = cx.operator().ask(&question);
        self.waiting = Some((ticket, cx.now().saturating_add(timeout), message));
        self.settle(cx)
    }
    fn on_running(&mut self, cx: &mut Ctx<'_, W>) -> NodeResult {
        self.settle(cx)
    }
    fn on_halted(&mut self, cx: &mut Ctx<'_, W>) {
        if let Some((ticket, ..)) = self.waiting.take() {
            cx.operator().withdraw(ticket);
        }
    }
}

pub(super) fn register<W: ?Sized + 'static>(r: &mut Registry<W>) -> Result<(), RegistryError> {
    let m = NodeManifest::action(
        "Confirm",
        "Holds the tree (Running) until the operator approves the message; the world goes on meanwhile.",
    )
    .asynchronous()
    .ports(Ports::specs())
    .failure("refused", "the operator refused")
    .failure("timeout", "no answer within the timeout");
    r.register(m, |p| {
        Ok(Confirm {
            ports: Ports::bind(p)?,
            waiting: None,
        })
    })
}

#[cfg(test)]
mod tests {
    use std::sync::Mutex;

    use super::*;
    use crate::clock::ManualClock;
    use crate::observer::{Observer, Transition};
    use crate::operator::Operator;
    use crate::tree::{NodeId, Tree};

    /// Answers what the test sets, remembering what was asked and withdrawn.
    #[derive(Default)]
    struct Scripted {
        answer: Mutex<Option<Answer>>,
        asked: Mutex<Vec<Question>>,
        withdrawn: Mutex<Vec<Ticket>>,
    }

    impl Operator for Scripted {
        fn ask(&self, q: &Question) -> Ticket {
            let mut asked = self.asked.lock().expect("lock");
            asked.push(q.clone());
            Ticket(asked.len() as u64)
        }
        fn answer(&self, _t: Ticket) -> Answer {
            self.answer
                .lock()
                .expect("lock")
                .clone()
                .unwrap_or(Answer::Pending)
        }
        fn withdraw(&self, t: Ticket) {
            self.withdrawn.lock().expect("lock").push(t);
        }
    }

    #[derive(Clone, Default)]
    struct Logs(Arc<Mutex<Vec<String>>>);
    impl Observer for Logs {
        fn on_transition(&mut self, _t: &Transition<'_>) {}
        fn on_log(&mut self, _: Duration, _: NodeId, _: &str, m: &str) {
            self.0.lock().expect("lock").push(m.to_owned());
        }
    }

    fn tree(op: Arc<Scripted>) -> (Tree<()>, ManualClock, Logs) {
        let text = r#"TreeFile(main: "t", trees: { "t": Tree(root: Action("Confirm", { "message": "Peel?", "timeout": "2s" })) })"#;
        let registry = Registry::<()>::with_builtins();
        let mut t = match crate::syntax::load_str(&registry, "t.ron", text) {
            Ok(l) => l.tree,
            Err(e) => panic!("{}", e.report.render()),
        };
        let clock = ManualClock::new();
        t.set_clock(Arc::new(clock.clone()));
        t.set_operator(op);
        let logs = Logs::default();
        t.add_observer(Box::new(logs.clone()));
        (t, clock, logs)
    }

    #[test]
    fn waits_while_pending_then_succeeds_when_approved_and_logs_who() {
        let op = Arc::new(Scripted::default());
        let (mut t, clock, logs) = tree(op.clone());
        assert_eq!(t.tick(&mut ()), Status::Running);
        clock.advance(Duration::from_secs(1));
        assert_eq!(t.tick(&mut ()), Status::Running, "still waiting");
        *op.answer.lock().expect("lock") = Some(Answer::Approved { by: "ana".into() });
        assert_eq!(t.tick(&mut ()), Status::Success);
        let asked = op.asked.lock().expect("lock");
        assert_eq!(asked.len(), 1, "asked once, polled after");
        assert_eq!(asked[0].message, "Peel?");
        assert_eq!(asked[0].timeout, Duration::from_secs(2));
        assert_eq!(
            logs.0.lock().expect("lock").as_slice(),
            ["approved by ana: Peel?"]
        );
    }

    #[test]
    fn fails_with_the_reason_when_refused_or_timed_out() {
        let op = Arc::new(Scripted::default());
        *op.answer.lock().expect("lock") = Some(Answer::Refused {
            by: "ana".into(),
            reason: "patient moved".into(),
        });
        let (mut t, _clock, _) = tree(op);
        assert_eq!(t.tick(&mut ()), Status::Failure);
        let f = t.failure().expect("a failure");
        assert_eq!(f.reason.code, "refused");
        assert!(
            f.reason.message.contains("patient moved"),
            "{}",
            f.reason.message
        );

        let op = Arc::new(Scripted::default());
        let (mut t, clock, _) = tree(op.clone());
        assert_eq!(t.tick(&mut ()), Status::Running);
        clock.advance(Duration::from_secs(2));
        assert_eq!(t.tick(&mut ()), Status::Failure);
        assert_eq!(t.failure().expect("a failure").reason.code, "timeout");
        assert_eq!(op.withdrawn.lock().expect("lock").as_slice(), [Ticket(1)]);
    }

    #[test]
    fn a_halt_withdraws_the_question_and_the_default_operator_approves_at_once() {
        let op = Arc::new(Scripted::default());
        let (mut t, _clock, _) = tree(op.clone());
        assert_eq!(t.tick(&mut ()), Status::Running);
        t.halt(&mut ());
        assert_eq!(op.withdrawn.lock().expect("lock").len(), 1);

        let text = r#"TreeFile(main: "t", trees: { "t": Tree(root: Action("Confirm", { "message": "Go?" })) })"#;
        let registry = Registry::<()>::with_builtins();
        let mut t = crate::syntax::load_str(&registry, "t.ron", text)
            .map_err(|e| e.report.render())
            .expect("loads")
            .tree;
        let logs = Logs::default();
        t.add_observer(Box::new(logs.clone()));
        assert_eq!(t.tick(&mut ()), Status::Success, "in the first tick");
        assert_eq!(
            logs.0.lock().expect("lock").as_slice(),
            ["approved by auto (no operator): Go?"]
        );
    }
}
