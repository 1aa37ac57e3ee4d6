//! A surface scanner that reconstructs the skin as a mesh.

use crate::device::Health;
use crate::error::HalError;
use crate::types::SurfaceMesh;

/// A 3-D surface scanner (e.g. a depth camera sweep with reconstruction).
pub trait SurfaceScanner: Send {
    /// Scan the skin; the result is a reconstruction, not the true surface.
    fn scan(&mut self) -> Result<SurfaceMesh, HalError>;
    /// Device health.
    fn health(&self) -> Health;
}
