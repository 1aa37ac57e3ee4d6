//! Who answers a tree's questions: the [`Operator`] a runner gives a tree
//! ([`crate::Tree::set_operator`]), asked by the `Confirm` leaf and polled every tick so
//! that the tree (and the world it runs in) goes on while a person decides.

mod answers;
mod auto;
mod question;

pub use answers::Operator;
pub use auto::AutoApprove;
pub use question::{Answer, Question, Ticket};
