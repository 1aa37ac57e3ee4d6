//! The audit log: who did what, when.

use rusqlite::params;

use super::connection::{Db, now_s, sql};
use crate::console::error::ConsoleError;

/// One audited action.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AuditRow {
    /// Seconds since the epoch.
    pub at: i64,
    /// Who (none: an anonymous request, e.g. a failed login).
    pub user: Option<String>,
    /// What: `login`, `start`, `confirm`, `stop`, `patient.create`, …
    pub action: String,
    /// On what, in words.
    pub detail: String,
}

impl Db {
    /// Log an action.
    pub fn audit(
        &self,
        user: Option<&str>,
        action: &str,
        detail: &str,
    ) -> Result<(), ConsoleError> {
        self.conn()
            .execute(
                "INSERT INTO audit (at, user_name, action, detail) VALUES (?1, ?2, ?3, ?4)",
                params![now_s(), user, action, detail],
            )
            .map(|_| ())
            .map_err(sql)
    }

    /// The latest `n` audited actions, newest first.
    pub fn audit_log(&self, n: u32) -> Result<Vec<AuditRow>, ConsoleError> {
        self.audit_page(0, n)
    }

    /// How many actions the log holds.
    pub fn audit_count(&self) -> Result<u64, ConsoleError> {
        self.conn()
            .query_row("SELECT COUNT(*) FROM audit", [], |r| r.get::<_, i64>(0))
            .map(|n| n.max(0) as u64)
            .map_err(sql)
    }

    /// `n` audited actions, newest first, after skipping the `skip` newest.
    pub fn audit_page(&self, skip: u64, n: u32) -> Result<Vec<AuditRow>, ConsoleError> {
        let c = self.conn();
        let mut st = c
            .prepare(
                "SELECT at, user_name, action, detail FROM audit ORDER BY id DESC LIMIT ?1 OFFSET ?2",
            )
            .map_err(sql)?;
        let skip = i64::try_from(skip).unwrap_or(i64::MAX);
        let rows = st
            .query_map(params![n, skip], |r| {
                Ok(AuditRow {
                    at: r.get(0)?,
                    user: r.get(1)?,
                    action: r.get(2)?,
                    detail: r.get(3)?,
                })
            })
            .map_err(sql)?;
        rows.collect::<Result<_, _>>().map_err(sql)
    }
}
