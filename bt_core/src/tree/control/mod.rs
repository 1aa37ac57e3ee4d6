//! Controls: nodes with several children that decide which of them run.

mod fallback;
mod if_then_else;
mod parallel;
mod reactive;
mod sequence;
mod switch;
mod while_do_else;
