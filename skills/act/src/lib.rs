//! ACT — action chunking with transformers (Zhao et al., RSS 2023) — for the tape-edge
//! detachment policy, on the candle tensor library, CPU only.
//!
//! The policy sees the wrist camera's tape and fingertip masks (pooled to a small image),
//! the fingertip's force on the surface and its displacement since the attempt began, and
//! predicts a chunk of k future displacements ([`network`] for the architecture). Trained
//! as a conditional VAE with the L1 + β·KL loss ([`train`]); stored as safetensors with
//! its JSON configuration and provenance in the header ([`file`]).
//!
//! Knows nothing of the hardware layer: frames are plain data ([`Frame`]).

mod config;
mod error;
pub mod file;
mod frame;
mod layers;
mod model;
pub mod network;
mod params;
pub mod train;

pub use config::ActConfig;
pub use error::ActError;
pub use frame::{Frame, MaskView, pool};
pub use model::{ActModel, Normalisation};
pub use train::{Demo, EpochReport, Progress, TrainSettings, train};

#[cfg(test)]
mod tests;
