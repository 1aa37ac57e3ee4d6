//! Runs: one row per run, dated, with who started it, what and how it ended. A row is
//! written when the run starts and completed when it ends, never replaced.

use rusqlite::{OptionalExtension, params};

use super::connection::{Db, now_s, sql};
use crate::console::error::ConsoleError;

/// A run as the history lists it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunRow {
    /// Row id.
    pub id: i64,
    /// The patient.
    pub patient_id: i64,
    /// Who started it.
    pub operator: String,
    /// The catalog procedure's id.
    pub procedure: String,
    /// Its parameters as run (JSON).
    pub parameters: String,
    /// Seconds since the epoch.
    pub started_at: i64,
    /// When it ended (none: still running, or the server stopped during it).
    pub ended_at: Option<i64>,
    /// How it ended, in words.
    pub outcome: Option<String>,
    /// The plain-language report (JSON).
    pub report: Option<String>,
    /// The recording's path.
    pub recording: Option<String>,
}

fn run_row(r: &rusqlite::Row<'_>) -> rusqlite::Result<RunRow> {
    Ok(RunRow {
        id: r.get(0)?,
        patient_id: r.get(1)?,
        operator: r.get(2)?,
        procedure: r.get(3)?,
        parameters: r.get(4)?,
        started_at: r.get(5)?,
        ended_at: r.get(6)?,
        outcome: r.get(7)?,
        report: r.get(8)?,
        recording: r.get(9)?,
    })
}

const SELECT: &str = "SELECT r.id, r.patient_id, u.name, r.procedure, r.parameters, r.started_at,
    r.ended_at, r.outcome, r.report, r.recording FROM runs r JOIN users u ON u.id = r.user_id";

impl Db {
    /// Note a run's start.
    pub fn start_run(
        &self,
        patient: i64,
        user: i64,
        procedure: &str,
        parameters: &str,
    ) -> Result<i64, ConsoleError> {
        let c = self.conn();
        c.execute(
            "INSERT INTO runs (patient_id, user_id, procedure, parameters, started_at) VALUES (?1, ?2, ?3, ?4, ?5)",
            params![patient, user, procedure, parameters, now_s()],
        )
        .map_err(sql)?;
        Ok(c.last_insert_rowid())
    }

    /// Note a run's end (once: an ended run is never rewritten).
    pub fn end_run(
        &self,
        id: i64,
        outcome: &str,
        report: &str,
        recording: Option<&str>,
    ) -> Result<(), ConsoleError> {
        self.conn()
            .execute(
                "UPDATE runs SET ended_at = ?2, outcome = ?3, report = ?4, recording = ?5 WHERE id = ?1 AND ended_at IS NULL",
                params![id, now_s(), outcome, report, recording],
            )
            .map(|_| ())
            .map_err(sql)
    }

    /// A patient's runs, newest first.
    pub fn runs_of(&self, patient: i64) -> Result<Vec<RunRow>, ConsoleError> {
        let c = self.conn();
        let mut st = c
            .prepare(&format!(
                "{SELECT} WHERE r.patient_id = ?1 ORDER BY r.id DESC"
            ))
            .map_err(sql)?;
        let rows = st.query_map([patient], run_row).map_err(sql)?;
        rows.collect::<Result<_, _>>().map_err(sql)
    }

    /// One run.
    pub fn run(&self, id: i64) -> Result<Option<RunRow>, ConsoleError> {
        self.conn()
            .query_row(&format!("{SELECT} WHERE r.id = ?1"), [id], run_row)
            .optional()
            .map_err(sql)
    }
}
