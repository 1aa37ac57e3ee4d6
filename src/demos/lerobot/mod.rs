//! LeRobot datasets: demonstrations written in, and read back from, the layout LeRobot
//! trains from (`LeRobotDataset`, `codebase_version` [`CODEBASE_VERSION`], the format of
//! lerobot 0.4 and later), so that they can be trained with LeRobot's ACT elsewhere.
//!
//! ```text
//! DIR/meta/info.json                          schema (features), fps, totals, path templates
//! DIR/meta/stats.json                         every feature's min/max/mean/std/count/quantiles
//! DIR/meta/tasks.parquet                      task (index) → task_index
//! DIR/meta/episodes/chunk-000/file-000.parquet  one row per episode: length, frame range,
//!                                             data file, per-episode stats, redress/* fields
//! DIR/data/chunk-000/file-000.parquet         one row per frame, one row group per episode
//! DIR/meta/redress.json                       the demonstration file's metadata (command, seeds)
//! ```
//!
//! A frame is `observation.state` (force and tip displacement, float32), `action` (the
//! commanded displacement, float32) and `observation.images.segmentation`, the tape mask
//! in the red channel and the fingertip mask in the green one, as a PNG embedded in the
//! Parquet file (an `image` feature). Not a `video` feature: LeRobot's videos are AV1/H.264
//! MP4, which needs an encoder (ffmpeg, or rav1e) this build would have to carry, and is
//! lossy, so the masks would not come back as recorded. The exact float64 values
//! (`redress.t`, `redress.state`, `redress.action`) ride along as features that no LeRobot
//! policy reads (their keys start with neither `observation` nor `action`), so that a round
//! trip gives back the very same demonstrations.

mod error;
pub mod image;
pub mod info;
mod parquet_io;
pub mod read;
pub mod stats;
pub mod write;

#[cfg(test)]
mod tests;

pub use error::LerobotError;
pub use info::CODEBASE_VERSION;
pub use read::import;
pub use write::export;
