//! The console's records in one SQLite file: users, sessions, patients, runs and the
//! audit log, opened at the newest schema.

mod audit;
mod connection;
mod migrations;
mod patients;
mod runs;
mod users;

pub use audit::AuditRow;
pub use connection::{Db, now_s};
pub use patients::{Patient, Skin};
pub use runs::RunRow;
pub use users::{Role, User};
