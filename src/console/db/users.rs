//! Users, their roles and their login sessions.

use rusqlite::{OptionalExtension, params};

use super::connection::{Db, now_s, sql};
use crate::console::error::ConsoleError;

/// What a user may do.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Role {
    /// Runs procedures on patients.
    Clinician,
    /// Writes and inspects trees (the designer view).
    Designer,
    /// Everything.
    Admin,
}

impl Role {
    /// Its name in the database.
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Clinician => "clinician",
            Role::Designer => "designer",
            Role::Admin => "admin",
        }
    }
    fn parse(s: &str) -> Role {
        match s {
            "designer" => Role::Designer,
            "admin" => Role::Admin,
            _ => Role::Clinician,
        }
    }
}

/// A logged-in user.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct User {
    /// Row id.
    pub id: i64,
    /// Login name.
    pub name: String,
    /// Role.
    pub role: Role,
    /// The session's CSRF token, to be sent back with every state-changing request.
    pub csrf: String,
}

impl Db {
    /// Add a user with an already hashed password; a taken name is an error.
    pub fn add_user(&self, name: &str, role: Role, hash: &str) -> Result<i64, ConsoleError> {
        let c = self.conn();
        let taken: Option<i64> = c
            .query_row("SELECT id FROM users WHERE name = ?1", [name], |r| r.get(0))
            .optional()
            .map_err(sql)?;
        if taken.is_some() {
            return Err(ConsoleError::Input(format!("user '{name}' exists already")));
        }
        c.execute(
            "INSERT INTO users (name, role, password_hash, created_at) VALUES (?1, ?2, ?3, ?4)",
            params![name, role.as_str(), hash, now_s()],
        )
        .map_err(sql)?;
        Ok(c.last_insert_rowid())
    }

    /// (id, password hash) of the user called `name`.
    pub fn password_of(&self, name: &str) -> Result<Option<(i64, String)>, ConsoleError> {
        self.conn()
            .query_row(
                "SELECT id, password_hash FROM users WHERE name = ?1",
                [name],
                |r| Ok((r.get(0)?, r.get(1)?)),
            )
            .optional()
            .map_err(sql)
    }

    /// Open a session for user `id`.
    pub fn open_session(&self, id: i64, token: &str, csrf: &str) -> Result<(), ConsoleError> {
        self.conn()
            .execute(
                "INSERT INTO sessions (token, user_id, csrf, created_at) VALUES (?1, ?2, ?3, ?4)",
                params![token, id, csrf, now_s()],
            )
            .map(|_| ())
            .map_err(sql)
    }

    /// The user of a session token, if the session is open (and at most 12 hours old).
    pub fn session_user(&self, token: &str) -> Result<Option<User>, ConsoleError> {
        self.conn()
            .query_row(
                "SELECT u.id, u.name, u.role, s.csrf FROM sessions s JOIN users u ON u.id = s.user_id
                 WHERE s.token = ?1 AND s.created_at > ?2",
                params![token, now_s() - 12 * 3600],
                |r| {
                    Ok(User {
                        id: r.get(0)?,
                        name: r.get(1)?,
                        role: Role::parse(&r.get::<_, String>(2)?),
                        csrf: r.get(3)?,
                    })
                },
            )
            .optional()
            .map_err(sql)
    }

    /// Close a session.
    pub fn close_session(&self, token: &str) -> Result<(), ConsoleError> {
        self.conn()
            .execute("DELETE FROM sessions WHERE token = ?1", [token])
            .map(|_| ())
            .map_err(sql)
    }
}
