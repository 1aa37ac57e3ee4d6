//! Tape initial detachment (TID): the pure computation behind it.
//!
//! The paper (`tape-handling-paper.tex`, "Learning for Tape Initial Detachment" and
//! "Results of Tape Initial Detachment") compares two ways of making the first lift at a
//! tape edge with the fingernail:
//!
//! - the **motion-planning (MP) baseline**, which "skeletonizes a binary mask of the tape
//!   to a polyline on the image frame, and then uses depth information to back-project
//!   the polyline into 3D space to compute a desired finger tip trajectory":
//!   [`skeleton`] (mask → ordered image polyline, oriented from the fingertip with
//!   [`PixelPolyline::oriented_from`]) and [`backproject`] (image polyline + depth →
//!   world polyline);
//! - the **imitation-learning policy** (ACT), which predicts chunks of future fingertip
//!   displacements `Δp` executed with ACT's temporal ensembling: [`ensemble`].
//!
//! Nothing here touches a device; the skills that use it do.

pub mod align_fingertip;
pub mod backproject;
pub mod centre_line;
mod clean;
pub mod end_line;
mod ends;
pub mod ensemble;
mod grid;
mod pixel_graph;
pub mod polyline;
pub mod scratch;
pub mod scratch_tape_edge;
pub mod skeleton;

pub use backproject::{BackProjectError, WorldPolyline, back_project_polyline, depth_at};
pub use ensemble::{EnsembleError, TemporalEnsemble, TipEnsemble};
pub use polyline::{Pixel, PixelPolyline, PolylineError};
pub use skeleton::{SkeletonConfig, SkeletonError, TapeSkeleton, tape_polyline, thin};
