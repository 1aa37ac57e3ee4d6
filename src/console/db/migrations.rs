//! The console database's schema, one migration per version (SQLite's user_version):
//! append new ones, never edit a shipped one.

use rusqlite_migration::{M, Migrations};

/// Every migration, oldest first.
pub fn migrations() -> Migrations<'static> {
    Migrations::new(vec![M::up(
        "CREATE TABLE users (
            id INTEGER PRIMARY KEY,
            name TEXT NOT NULL UNIQUE,
            role TEXT NOT NULL CHECK (role IN ('clinician', 'designer', 'admin')),
            password_hash TEXT NOT NULL,
            created_at INTEGER NOT NULL
        );
        CREATE TABLE sessions (
            token TEXT PRIMARY KEY,
            user_id INTEGER NOT NULL REFERENCES users(id),
            csrf TEXT NOT NULL,
            created_at INTEGER NOT NULL
        );
        CREATE TABLE patients (
            id INTEGER PRIMARY KEY,
            pseudonym TEXT NOT NULL UNIQUE,
            notes TEXT NOT NULL DEFAULT '',
            skin TEXT NOT NULL CHECK (skin IN ('normal', 'fragile')),
            created_at INTEGER NOT NULL
        );
        CREATE TABLE runs (
            id INTEGER PRIMARY KEY,
            patient_id INTEGER NOT NULL REFERENCES patients(id),
            user_id INTEGER NOT NULL REFERENCES users(id),
            procedure TEXT NOT NULL,
            parameters TEXT NOT NULL,
            started_at INTEGER NOT NULL,
            ended_at INTEGER,
            outcome TEXT,
            report TEXT,
            recording TEXT
        );
        CREATE TABLE audit (
            id INTEGER PRIMARY KEY,
            at INTEGER NOT NULL,
            user_name TEXT,
            action TEXT NOT NULL,
            detail TEXT NOT NULL DEFAULT ''
        );",
    )])
}
