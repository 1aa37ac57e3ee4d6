//! The console's pages, as HTML strings (no template engine: a few small pages).

pub mod audit;
pub mod designer;
pub mod layout;
pub mod live;
pub mod login;
pub mod patients;
pub mod preview;
pub mod report;
