//! The runs in progress and what their live pages show: one snapshot per run, replaced
//! as the run goes, that every browser watching receives (so two browsers see the same
//! state), kept after the run ends until the server stops.

use std::collections::{BTreeMap, HashMap};
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

use serde::Serialize;
use tokio::sync::watch;

use crate::console::designer::DrawNode;
use crate::console::error::HttpError;
use crate::console::operator::{ConsoleOperator, Pending};

/// A step as the live page lists it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LiveStep {
    /// For people.
    pub name: String,
    /// `waiting`, `running`, `done`, `failed`.
    pub status: &'static str,
}

/// What a live page shows.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Snapshot {
    /// The run's id.
    pub run: i64,
    /// Updates sent so far (the page shows it; a measure of the update rate).
    pub seq: u64,
    /// `starting`, `running`, `waiting` (a gate), `stopping`, `finished`.
    pub state: &'static str,
    /// Robot time since the start, s.
    pub t_s: f64,
    /// The steps.
    pub steps: Vec<LiveStep>,
    /// What the robot does now, in plain words.
    pub activity: String,
    /// The latest log lines, oldest first.
    pub log: Vec<String>,
    /// (t s, N) of the force the F/T sensor measures.
    pub force: Vec<[f64; 2]>,
    /// (t s, N) of the true force on the skin (simulator).
    pub skin: Vec<[f64; 2]>,
    /// The force limit drawn on the force plot, N.
    pub force_limit_n: f64,
    /// The skin's limit drawn on the skin plot, N.
    pub skin_limit_n: f64,
    /// A gate waiting for an answer.
    pub question: Option<Pending>,
    /// How it ended, in words (when finished).
    pub outcome: Option<String>,
    /// A state letter per node, by node id, for the designer view (`designer`).
    pub nodes: String,
    /// The blackboard for the designer view: key → (value, s after the start written).
    pub board: BTreeMap<String, (String, f64)>,
}

/// One run in progress (or just ended).
pub struct LiveRun {
    /// The latest snapshot; every watcher of the live page subscribes.
    pub tx: watch::Sender<Snapshot>,
    /// Who answers its gates.
    pub operator: Arc<ConsoleOperator>,
    /// Set by Stop.
    pub stop: Arc<AtomicBool>,
    /// The tree's nodes, for the designer view.
    pub tree: Vec<DrawNode>,
}

/// The runs of this server, by run id.
#[derive(Clone, Default)]
pub struct Hub(Arc<Mutex<HashMap<i64, Arc<LiveRun>>>>);

impl Hub {
    /// Add a run.
    pub fn insert(&self, id: i64, run: Arc<LiveRun>) {
        self.0
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .insert(id, run);
    }
    /// A run of this server.
    pub fn get(&self, id: i64) -> Option<Arc<LiveRun>> {
        self.0
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .get(&id)
            .cloned()
    }

    /// Run `id` in progress, or a 404 that says it is not.
    pub fn running(&self, id: i64) -> Result<Arc<LiveRun>, HttpError> {
        self.get(id)
            .ok_or_else(|| HttpError::not_found(format!("run {id} in progress")))
    }
}
