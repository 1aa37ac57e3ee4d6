//! Run recordings: every `redress run` writes an MCAP file that Foxglove opens, and that
//! `redress inspect` reads back.
//!
//! What a recording holds (JSON messages with JSON Schemas, log time = robot time):
//!
//! | topic | schema | what, how often |
//! | --- | --- | --- |
//! | `/bt/transitions` | `redress.bt.Transition` | every node status transition: `{time, node, path, name, type, kind, from, to}`; in a State Transitions panel plot `/bt/transitions{path=="…"}.to` |
//! | `/bt/active` | `redress.bt.Active` | the running leaves, after each tick that changed them: `leaf` (the first) and `leaves`; plot `/bt/active.leaf` for the procedure's timeline |
//! | `/bt/failures` | `redress.bt.Failure` | every failure that started at a node (a leaf, a decorator that gave up), retried or not: `{time, node, path, name, type, kind, code, message}` |
//! | `/bt/blackboard` | `redress.bt.Blackboard` | after the first tick every slot that holds a value, then after each tick the slots it changed: `{time, changes: {key: value}}` (scoped keys, e.g. `apply_strip#2/pattern`) |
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
//! FNV-1a 64-bit hashes), `redress.nodes` (every node: path, type, kind, label, location,
//! parent and children) and, at the end, `redress.end`. Only `redress.end` holds
//! wall-clock figures (how long the run and the recording itself took); everything else
//! depends on the run alone, so two runs of one scenario and seed record the same
//! messages, byte for byte. [`trace`] reads back what the tree did.
//!
//! The file is written in chunks that end every second of robot time and are flushed
//! to the operating system as they end: a run that is killed loses at most its last
//! second, and its file reads up to there ([`read`]). [`Recorder::finish`], or dropping
//! the [`Recorder`] (a failure, a panic), writes the footer.

mod blackboard;
mod error;
pub mod inspection;
mod json;
mod meta;
mod observer;
pub mod read;
mod recorder;
mod sampler;
mod scene;
pub mod schemas;
mod shared;
pub mod trace;
mod writer;

pub(crate) use blackboard::same as same_value;
pub use blackboard::{BoardChange, board_changes};
pub use error::RecordError;
pub(crate) use meta::kind_name;
pub use meta::{
    FORMAT, META_END, META_FILES, META_HASHES, META_NODES, META_RUN, PROFILE, RunMeta,
    default_path, fnv1a64,
};
pub use read::{End, Message, Recording};
pub use recorder::Recorder;
pub use schemas::Topic;
