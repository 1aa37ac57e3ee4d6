//! Who answers a run's `Confirm` gates at the command line: a person at the terminal, or
//! nobody (approved automatically, which the leaf logs and the recording keeps).

mod terminal;

use std::io::IsTerminal;
use std::sync::Arc;

use bt_core::{AutoApprove, Operator};

pub use terminal::TerminalOperator;

/// How `redress run` was asked to answer gates: `--yes` approves every one; otherwise a
/// person is asked at the terminal when standard input is one, and gates are approved
/// automatically when it is not (CI, pipes, `cargo run -- run leg < /dev/null`), so the
/// README's one command never blocks on a prompt nobody can see. That approval is logged
/// as the evaluations' and tree tests' is ("auto (no operator)"), so that a stress trial
/// run again with `redress run --scenario` records the very same messages.
pub fn for_command_line(yes: bool) -> Arc<dyn Operator> {
    if yes {
        Arc::new(AutoApprove::new("--yes"))
    } else if std::io::stdin().is_terminal() {
        Arc::new(TerminalOperator::new())
    } else {
        Arc::new(AutoApprove::default())
    }
}
