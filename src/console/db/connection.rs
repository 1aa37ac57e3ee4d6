//! The connection every record module goes through.

use std::path::Path;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{SystemTime, UNIX_EPOCH};

use super::migrations;
use crate::console::error::ConsoleError;

/// The database, shared by the server's handlers and the run threads.
#[derive(Clone)]
pub struct Db(Arc<Mutex<rusqlite::Connection>>);

impl Db {
    /// Open (or create) `path` and bring its schema up to date.
    pub fn open(path: &Path) -> Result<Db, ConsoleError> {
        let db_err = |e: rusqlite::Error| ConsoleError::Db(format!("{}: {e}", path.display()));
        let mut c = rusqlite::Connection::open(path).map_err(db_err)?;
        c.pragma_update(None, "foreign_keys", "ON")
            .map_err(db_err)?;
        migrations::migrations()
            .to_latest(&mut c)
            .map_err(|e| ConsoleError::Db(format!("{}: migrating: {e}", path.display())))?;
        Ok(Db(Arc::new(Mutex::new(c))))
    }

    /// An in-memory database at the newest schema (tests).
    pub fn in_memory() -> Result<Db, ConsoleError> {
        let mut c =
            rusqlite::Connection::open_in_memory().map_err(|e| ConsoleError::Db(e.to_string()))?;
        migrations::migrations()
            .to_latest(&mut c)
            .map_err(|e| ConsoleError::Db(e.to_string()))?;
        Ok(Db(Arc::new(Mutex::new(c))))
    }

    pub(crate) fn conn(&self) -> MutexGuard<'_, rusqlite::Connection> {
        // A handler that panicked mid-query leaves SQLite consistent (each statement is
        // atomic): the connection stays usable.
        self.0.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// Seconds since the Unix epoch: records are dated for people (reporting only; runs
/// never read it).
pub fn now_s() -> i64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() as i64)
}

pub(crate) fn sql(e: rusqlite::Error) -> ConsoleError {
    ConsoleError::Db(e.to_string())
}
