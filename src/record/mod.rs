//! Run recordings: every `redress run` writes an MCAP file that Foxglove opens, and that
//! `redress inspect` reads back.
//!
//! What a recording holds (JSON messages with JSON Schemas, log time = robot time):
//!
//! | topic | schema | what, how often |
//! | --- | --- | --- |
//! | `/bt/transitions` | `redress.bt.Transition` | every node status transition: `{time, node, path, name, type, kind, from, to}`; in a State Transitions panel plot `/bt/transitions{path=="…"}.to` |
//! | `/bt/active` | `redress.bt.Active` | the running leaves, after each tick that changed them: `leaf` (the first) and `leaves`; plot `/bt/active.leaf` for the procedure's timeline |
//! | `/log` | `foxglove.Log` | the tree's log lines (name = node path, file and line of the node) and the safety envelope's events |
//! | `/safety` | `redress.SafetyEvent` | each safety envelope event |
//! | `/ft/wrench` | `redress.Wrench` | the F/T sensor's wrench (sensor frame), every 10 ms |
//! | `/forces` | `redress.Forces` | force magnitudes (F/T, arms' estimates, the simulator's true skin force) and tape tensions, every 10 ms |
//! | `/arms` | `redress.Arms` | joint positions, tool speeds, gripper, every 40 ms |
//! | `/tf` | `foxglove.FrameTransforms` | `world` → `hand_tool`, `gripper_tool`, every 40 ms |
//! | `/tf_static` | `foxglove.FrameTransforms` | `world` → `hand_base`, `gripper_base`; `hand_tool` → `ft_sensor` (its mount), once |
//! | `/scene/skin` | `foxglove.SceneUpdate` | the skin mesh and the wound, once |
//! | `/scene/tools` | `foxglove.SceneUpdate` | fingertip and gripper pads, locked to their frames, once |
//! | `/scene/tapes` | `foxglove.SceneUpdate` | each fresh strip's elements: adhered green (darker = stronger), wrinkled orange, bridged red, free grey; 4 Hz when it changed |
//! | `/scene/gauze` | `foxglove.SceneUpdate` | the gauze pad once let go; 4 Hz when it changed |
//! | `/scene/edge` | `foxglove.SceneUpdate` | the tape end being lifted where it lay: lifted yellow, over gauze pale, stuck blue; 4 Hz when it changed |
//! | `/run/summary` | `redress.RunSummary` | the run's report, at the end |
//!
//! Metadata records: `redress.run` (command, procedure, tree, seed, scenario, version),
//! `redress.files` (the text of the tree file and its includes), `redress.hashes` (their
//! FNV-1a 64-bit hashes), `redress.nodes` (every node: path, type, kind, label, location)
//! and, at the end, `redress.end`. Only `redress.end` holds wall-clock figures (how long
//! the run and the recording itself took); everything else depends on the run alone, so
//! two runs of one scenario and seed record the same messages, byte for byte.
//!
//! The file is written in chunks that end every second of robot time and are flushed
//! to the operating system as they end: a run that is killed loses at most its last
//! second, and its file reads up to there ([`read`]). [`Recorder::finish`], or dropping
//! the [`Recorder`] (a failure, a panic), writes the footer.

mod json;
mod observer;
pub mod read;
pub mod report;
mod sampler;
mod scene;
pub mod schemas;
mod writer;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use bt_core::{NodeInfo, NodeKind};
use thiserror::Error;

use crate::{Robot, TelemetryHandle};
pub use read::{End, Message, Recording};
use sampler::Sampler;
pub use schemas::Topic;
use writer::Sink;

/// The MCAP header's profile.
pub const PROFILE: &str = "redress";
/// Version of what a recording holds; `redress.run` says which.
pub const FORMAT: &str = "1";
/// Metadata names.
pub const META_RUN: &str = "redress.run";
/// The text of each tree file, by path.
pub const META_FILES: &str = "redress.files";
/// The hash of each tree file, by path.
pub const META_HASHES: &str = "redress.hashes";
/// Every node of the tree, by zero-padded id.
pub const META_NODES: &str = "redress.nodes";
/// How the recording ended, with wall-clock figures.
pub const META_END: &str = "redress.end";

/// Why a recording cannot be written or read.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum RecordError {
    /// Creating or writing the file failed.
    #[error("cannot write the recording {path}: {message}")]
    Write {
        /// The file.
        path: String,
        /// What failed.
        message: String,
    },
    /// The file cannot be opened or read.
    #[error("{path}: {message}; expected a run recording (an .mcap file written by `redress run`)")]
    Open {
        /// The file.
        path: String,
        /// What failed.
        message: String,
    },
    /// The file is empty.
    #[error(
        "{path}: the file is empty; expected a run recording (an .mcap file written by `redress run`)"
    )]
    Empty {
        /// The file.
        path: String,
    },
    /// The file is not MCAP at all.
    #[error("{path}: not an MCAP file ({why}); expected a run recording written by `redress run`")]
    NotMcap {
        /// The file.
        path: String,
        /// What gave it away.
        why: String,
    },
    /// The file is MCAP, but not a run recording this build can read.
    #[error("{path}: an MCAP file, but not a run recording of `redress run` ({why})")]
    NotRecording {
        /// The file.
        path: String,
        /// What is missing.
        why: String,
    },
}

/// What a recording says about the run, for people and for checking what was run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunMeta {
    /// The command line, for people.
    pub command: String,
    /// The procedure's catalog id, if it was run by id.
    pub procedure: Option<String>,
    /// The tree's name.
    pub tree: String,
    /// (path, text) of the tree file and every include.
    pub files: Vec<(String, String)>,
    /// The scenario as RON text (empty for a real robot).
    pub scenario: String,
    /// The simulation's seed.
    pub seed: Option<u64>,
}

/// FNV-1a, 64 bits: a file's fingerprint in the metadata (not a security hash: it tells
/// which version of a tree ran, not whether someone forged one).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Where a run's recording goes by default: `runs/<tree>-<seed>.mcap` (`runs/<tree>.mcap`
/// without a seed), the name reduced to letters, digits, `-`, `_` and `.`.
pub fn default_path(tree: &str, seed: Option<u64>) -> PathBuf {
    let name: String = tree
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    let name = if name.is_empty() { "run".into() } else { name };
    PathBuf::from("runs").join(match seed {
        Some(s) => format!("{name}-{s}.mcap"),
        None => format!("{name}.mcap"),
    })
}

/// What the tree observer and the recorder share.
pub(crate) struct Shared {
    pub(crate) sink: Sink,
    /// A reused message buffer.
    pub(crate) buf: String,
    /// Per node: a leaf that is running now.
    pub(crate) running: Vec<bool>,
    /// Whether `running` changed since `/bt/active` was last written.
    pub(crate) active_dirty: bool,
    /// Wall time spent recording (for `redress.end` only).
    pub(crate) cost: Duration,
}

pub(crate) type SharedRef = Arc<Mutex<Shared>>;

pub(crate) fn lock(shared: &SharedRef) -> MutexGuard<'_, Shared> {
    // A panic while recording leaves a message half built at worst; the file is still
    // worth finalising.
    shared.lock().unwrap_or_else(|e| e.into_inner())
}

/// Nanoseconds of a robot time, the unit of MCAP log times.
pub(crate) fn nanos(t: Duration) -> u64 {
    u64::try_from(t.as_nanos()).unwrap_or(u64::MAX)
}

/// Writes a run to an MCAP file as it happens.
pub struct Recorder {
    shared: SharedRef,
    nodes: Arc<observer::NodeTable>,
    sampler: Sampler,
    telemetry: TelemetryHandle,
    started: Instant,
    finished: bool,
}

impl Recorder {
    /// Create `path` (and its folder) and write the header, schemas, channels, metadata
    /// (the tree's files and their hashes, its nodes) and the static scene (the skin
    /// once, arm bases); `telemetry` is the robot's handle (`Watched::telemetry`), through
    /// which the simulator's truth reaches the recording.
    pub fn create(
        path: &Path,
        meta: &RunMeta,
        nodes: &[NodeInfo],
        robot: &mut Robot,
        telemetry: &TelemetryHandle,
    ) -> Result<Recorder, RecordError> {
        let started = Instant::now();
        let mut sink = Sink::create(path)?;
        for (name, m) in metadata(meta, nodes) {
            sink.metadata(name, m);
        }
        let table = Arc::new(observer::NodeTable::new(nodes));
        let mut sampler = Sampler::default();
        let now = robot.clock().now();
        let mut buf = String::with_capacity(4096);
        sampler.write_static(&mut sink, &mut buf, robot, telemetry, nanos(now));
        // The header, metadata and static scene are on disk before the first tick.
        sink.flush();
        if let Some(e) = sink_error(&mut sink) {
            return Err(e);
        }
        let shared = Arc::new(Mutex::new(Shared {
            sink,
            buf,
            running: vec![false; nodes.len()],
            active_dirty: false,
            cost: Duration::ZERO,
        }));
        let r = Recorder {
            shared,
            nodes: table,
            sampler,
            telemetry: telemetry.clone(),
            started,
            finished: false,
        };
        lock(&r.shared).cost += started.elapsed();
        r.sampler.arm(&r.telemetry);
        Ok(r)
    }

    /// An observer for the tree (`tree.add_observer`): node transitions and log lines go
    /// to the file.
    pub fn observer(&self) -> Box<dyn bt_core::Observer> {
        Box::new(observer::RecordObserver::new(
            self.shared.clone(),
            self.nodes.clone(),
        ))
    }

    /// Record what happened up to robot time `now`: the runner calls it after every tick.
    /// Samples the wrench, forces and poses, and the scene when it changed; ends a chunk
    /// every second of robot time.
    pub fn after_tick(&mut self, robot: &mut Robot, now: Duration) {
        let started = Instant::now();
        let mut guard = lock(&self.shared);
        let s = &mut *guard;
        if !s.sink.is_open() {
            return;
        }
        self.sampler
            .after_tick(s, &self.nodes, robot, &self.telemetry, nanos(now));
        s.cost += started.elapsed();
    }

    /// Write `summary` (the run's report) on `/run/summary` and finalise the file; its
    /// size in bytes.
    pub fn finish(mut self, summary: &serde_json::Value) -> Result<u64, RecordError> {
        self.finished = true;
        self.close(Some(summary))
    }

    fn close(&mut self, summary: Option<&serde_json::Value>) -> Result<u64, RecordError> {
        let mut guard = lock(&self.shared);
        let s = &mut *guard;
        if s.sink.is_open() {
            let at = s.sink.last_time().max(self.sampler.last_tick());
            if let Some(summary) = summary {
                match serde_json::to_vec(summary) {
                    Ok(bytes) => s.sink.write(Topic::Summary, at, &bytes),
                    Err(e) => {
                        let text = serde_json::json!({ "error": e.to_string() }).to_string();
                        s.sink.write(Topic::Summary, at, text.as_bytes());
                    }
                }
            }
            let end = BTreeMap::from([
                (
                    "summary".to_string(),
                    if summary.is_some() { "yes" } else { "no" }.to_string(),
                ),
                ("messages".to_string(), s.sink.messages().to_string()),
                (
                    "wall_s".to_string(),
                    format!("{:.3}", self.started.elapsed().as_secs_f64()),
                ),
                (
                    "recording_s".to_string(),
                    format!("{:.3}", s.cost.as_secs_f64()),
                ),
            ]);
            s.sink.metadata(META_END, end);
        }
        s.sink.finish()
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        if !self.finished {
            // A failure path or a panic: no report to add, but the footer still.
            let _ = self.close(None);
        }
    }
}

/// The sink's error, if writing failed.
fn sink_error(sink: &mut Sink) -> Option<RecordError> {
    if sink.is_open() {
        None
    } else {
        sink.finish().err()
    }
}

/// The metadata records of a run, in file order.
fn metadata(meta: &RunMeta, nodes: &[NodeInfo]) -> Vec<(&'static str, BTreeMap<String, String>)> {
    let run = BTreeMap::from([
        ("format".to_string(), FORMAT.to_string()),
        ("redress".to_string(), env!("CARGO_PKG_VERSION").to_string()),
        ("command".to_string(), meta.command.clone()),
        (
            "procedure".to_string(),
            meta.procedure.clone().unwrap_or_default(),
        ),
        ("tree".to_string(), meta.tree.clone()),
        (
            "seed".to_string(),
            meta.seed.map(|s| s.to_string()).unwrap_or_default(),
        ),
        ("scenario".to_string(), meta.scenario.clone()),
        ("nodes".to_string(), nodes.len().to_string()),
    ]);
    let files = meta.files.iter().cloned().collect();
    let hashes = meta
        .files
        .iter()
        .map(|(path, text)| {
            (
                path.clone(),
                format!("fnv1a64:{:016x}", fnv1a64(text.as_bytes())),
            )
        })
        .collect();
    let node_table = nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let kind = kind_name(n.kind);
            let v = serde_json::json!({
                "path": n.path,
                "type": n.type_name,
                "kind": kind,
                "name": n.name,
                "location": n.location,
            });
            (format!("{i:06}"), v.to_string())
        })
        .collect();
    vec![
        (META_RUN, run),
        (META_FILES, files),
        (META_HASHES, hashes),
        (META_NODES, node_table),
    ]
}

/// A node kind as recordings spell it.
pub(crate) fn kind_name(k: NodeKind) -> &'static str {
    match k {
        NodeKind::Action => "action",
        NodeKind::Condition => "condition",
        NodeKind::Control => "control",
        NodeKind::Decorator => "decorator",
        NodeKind::SubTree => "subtree",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_matches_its_reference_values() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn default_paths_are_under_runs_and_safe_to_use_as_names() {
        assert_eq!(
            default_path("remove_dressing", Some(3)),
            PathBuf::from("runs/remove_dressing-3.mcap")
        );
        assert_eq!(
            default_path("a/b c", None),
            PathBuf::from("runs/a_b_c.mcap")
        );
        assert_eq!(default_path("", None), PathBuf::from("runs/run.mcap"));
    }
}
