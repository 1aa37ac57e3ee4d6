//! What every request handler shares.

use std::path::PathBuf;
use std::sync::Arc;

use crate::catalog::Catalog;
use crate::console::db::Db;
use crate::console::live::Hub;

/// The server's state: records, the catalog, the runs in progress and where files go.
#[derive(Clone)]
pub struct AppState {
    /// The database.
    pub db: Db,
    /// The procedure catalog.
    pub catalog: Arc<Catalog>,
    /// Runs in progress, by run id.
    pub hub: Hub,
    /// The data folder (database, recordings).
    pub data: PathBuf,
    /// Simulated time per wall time of console runs (1: real time).
    pub speed: f64,
}
