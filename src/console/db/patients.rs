//! Patients: a pseudonym, notes and the skin preset.

use rusqlite::{OptionalExtension, params};

use super::connection::{Db, now_s, sql};
use crate::console::error::ConsoleError;

/// The skin preset: fragile skin lowers every force limit to the operator ceiling of
/// `Parameters::fragile_skin`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Skin {
    /// The catalog's limits.
    Normal,
    /// Limits brought down to the fragile-skin ceiling.
    Fragile,
}

impl Skin {
    /// Its name in forms and the database.
    pub fn as_str(self) -> &'static str {
        match self {
            Skin::Normal => "normal",
            Skin::Fragile => "fragile",
        }
    }
    /// From a form field.
    pub fn parse(s: &str) -> Option<Skin> {
        match s {
            "normal" => Some(Skin::Normal),
            "fragile" => Some(Skin::Fragile),
            _ => None,
        }
    }
}

/// A patient.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Patient {
    /// Row id.
    pub id: i64,
    /// A pseudonymous id (no name is kept).
    pub pseudonym: String,
    /// Free notes.
    pub notes: String,
    /// Skin preset.
    pub skin: Skin,
}

fn patient(r: &rusqlite::Row<'_>) -> rusqlite::Result<Patient> {
    Ok(Patient {
        id: r.get(0)?,
        pseudonym: r.get(1)?,
        notes: r.get(2)?,
        skin: Skin::parse(&r.get::<_, String>(3)?).unwrap_or(Skin::Fragile),
    })
}

impl Db {
    /// Add a patient; a pseudonym in use is an input error.
    pub fn add_patient(
        &self,
        pseudonym: &str,
        notes: &str,
        skin: Skin,
    ) -> Result<i64, ConsoleError> {
        let c = self.conn();
        let taken: Option<i64> = c
            .query_row(
                "SELECT id FROM patients WHERE pseudonym = ?1",
                [pseudonym],
                |r| r.get(0),
            )
            .optional()
            .map_err(sql)?;
        if taken.is_some() {
            return Err(ConsoleError::Input(format!(
                "patient id '{pseudonym}' is in use"
            )));
        }
        c.execute(
            "INSERT INTO patients (pseudonym, notes, skin, created_at) VALUES (?1, ?2, ?3, ?4)",
            params![pseudonym, notes, skin.as_str(), now_s()],
        )
        .map_err(sql)?;
        Ok(c.last_insert_rowid())
    }

    /// Change a patient's notes and skin preset.
    pub fn edit_patient(&self, id: i64, notes: &str, skin: Skin) -> Result<bool, ConsoleError> {
        self.conn()
            .execute(
                "UPDATE patients SET notes = ?2, skin = ?3 WHERE id = ?1",
                params![id, notes, skin.as_str()],
            )
            .map(|n| n == 1)
            .map_err(sql)
    }

    /// Every patient, by pseudonym.
    pub fn patients(&self) -> Result<Vec<Patient>, ConsoleError> {
        let c = self.conn();
        let mut st = c
            .prepare("SELECT id, pseudonym, notes, skin FROM patients ORDER BY pseudonym")
            .map_err(sql)?;
        let rows = st.query_map([], patient).map_err(sql)?;
        rows.collect::<Result<_, _>>().map_err(sql)
    }

    /// One patient.
    pub fn patient(&self, id: i64) -> Result<Option<Patient>, ConsoleError> {
        self.conn()
            .query_row(
                "SELECT id, pseudonym, notes, skin FROM patients WHERE id = ?1",
                [id],
                patient,
            )
            .optional()
            .map_err(sql)
    }
}
