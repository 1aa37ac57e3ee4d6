//! What every request handler shares.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use crate::catalog::Catalog;
use crate::console::db::Db;
use crate::console::designer::replay::Replay;
use crate::console::error::ConsoleError;
use crate::console::live::Hub;
use crate::console::robot::ConsoleRobot;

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
    /// The robot console runs act on: the simulator, or a real one (`--hal`).
    pub robot: ConsoleRobot,
    /// The recordings the designer view replayed last, by run id (read once each).
    pub replays: Replays,
}

/// Replays kept.
const KEPT: usize = 4;

/// The last few replays read, so moving the time slider does not read the file again.
#[derive(Clone, Default)]
pub struct Replays(Arc<Mutex<Vec<Kept>>>);

/// A replay kept, by run id.
type Kept = (i64, Arc<Replay>);

impl Replays {
    /// Run `id`'s replay, read from `path` unless kept.
    pub fn get(&self, id: i64, path: &Path) -> Result<Arc<Replay>, ConsoleError> {
        let lock = || self.0.lock().unwrap_or_else(|p| p.into_inner());
        if let Some((_, r)) = lock().iter().find(|(i, _)| *i == id) {
            return Ok(r.clone());
        }
        let r = Arc::new(Replay::open(path)?);
        let mut kept = lock();
        kept.retain(|(i, _)| *i != id);
        kept.push((id, r.clone()));
        let extra = kept.len().saturating_sub(KEPT);
        kept.drain(..extra);
        Ok(r)
    }
}
