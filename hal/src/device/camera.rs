//! An RGB-D camera with tape and fingertip segmentation.

use crate::device::Health;
use crate::types::{CameraFrame, Intrinsics, Pose};

/// A camera (wrist or scene).
pub trait Camera: Send {
    /// Latest frame, if any has been captured.
    fn frame(&self) -> Option<CameraFrame>;
    /// Pinhole intrinsics.
    fn intrinsics(&self) -> Intrinsics;
    /// Camera pose (optical frame: z forward, x right, y down), world frame.
    fn pose(&self) -> Pose;
    /// Device health.
    fn health(&self) -> Health;
}
