//! The clinician's console (`redress serve`): a local web app, served by the binary with
//! its pages and script embedded, keeping its records in SQLite under the data folder.
//!
//! - [`db`]: users, sessions, patients, runs, the audit log, with migrations.
//! - [`auth`]: Argon2id passwords, session cookies, CSRF tokens; [`access`]: what each
//!   role may do.
//! - [`routes`]: the pages and forms; [`pages`]: their HTML.
//! - [`designer`]: the tree coloured by node state, live or replayed, with the board.
//! - [`preview`]: each planned strip on the site's skin and whether the arms reach it.
//! - [`runner`]: a run on its own thread, its live [`live::Snapshot`] for every browser,
//!   its gates answered by the [`operator::ConsoleOperator`], Stop as a safe abort.
//! - [`robot`]: which robot runs act on (`--hal`): the simulator, or a real robot opened
//!   for each run once its preflight passed.

pub mod access;
mod assets;
pub mod auth;
pub mod db;
pub mod designer;
pub mod error;
pub mod live;
pub mod operator;
pub mod pages;
pub mod plain_report;
pub mod preview;
pub mod robot;
pub mod routes;
pub mod runner;
mod start_run;
pub mod state;
pub mod words;

use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub use error::ConsoleError;

use crate::catalog::Catalog;

/// How to serve.
#[derive(Clone, Debug)]
pub struct Config {
    /// Where to listen.
    pub addr: SocketAddr,
    /// The data folder (made if missing): `console.sqlite3`, `recordings/`.
    pub data: PathBuf,
    /// The procedure catalog (none: the one `redress run` finds).
    pub catalog: Option<PathBuf>,
    /// Simulated time per wall time of runs (1: real time).
    pub speed: f64,
    /// The robot runs act on (`--hal`; the simulator without it).
    pub robot: robot::ConsoleRobot,
}

/// The database file in a data folder.
pub fn database_path(data: &Path) -> PathBuf {
    data.join("console.sqlite3")
}

/// The shared state of a server on `config` (the database opened and migrated).
pub fn state(config: &Config) -> Result<state::AppState, ConsoleError> {
    std::fs::create_dir_all(&config.data).map_err(|e| {
        ConsoleError::Input(format!("cannot create {}: {e}", config.data.display()))
    })?;
    Ok(state::AppState {
        db: db::Db::open(&database_path(&config.data))?,
        catalog: Arc::new(Catalog::open(config.catalog.as_deref())?),
        hub: live::Hub::default(),
        data: config.data.clone(),
        speed: config.speed,
        robot: config.robot.clone(),
        replays: state::Replays::default(),
    })
}

/// Serve until the process ends; `on_listening` is told the bound address first.
pub fn serve(config: &Config, on_listening: impl FnOnce(SocketAddr)) -> Result<(), ConsoleError> {
    let state = state(config)?;
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .map_err(|e| ConsoleError::Serve(e.to_string()))?;
    rt.block_on(async move {
        let listener = tokio::net::TcpListener::bind(config.addr)
            .await
            .map_err(|e| ConsoleError::Serve(format!("cannot listen on {}: {e}", config.addr)))?;
        let addr = listener
            .local_addr()
            .map_err(|e| ConsoleError::Serve(e.to_string()))?;
        on_listening(addr);
        axum::serve(listener, routes::router(state))
            .await
            .map_err(|e| ConsoleError::Serve(e.to_string()))
    })
}
