//! Decorators: nodes with one child that change its result or its timing.

mod keep_running;
mod map_result;
mod repeat;
mod retry;
mod run_once;
mod timing;
