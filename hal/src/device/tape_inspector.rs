//! Post-placement inspection of tape strips on the skin.
//!
//! The paper measures coverage by a person analysing photographs of each placed strip and
//! removal force with a force gauge; a backend offers that measurement here. The simulator
//! reads its tape model; a real robot would need an inspection camera pipeline (none yet).

use crate::device::Health;
use crate::error::HalError;

/// How one strip lies on the skin.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct StripReport {
    /// Length of the strip, m.
    pub length: f64,
    /// Length smoothly adhered to the skin, m.
    pub adhered: f64,
    /// Adhered length over total length, 0–1 (the paper's coverage).
    pub coverage: f64,
    /// Number of wrinkles (runs of tape stuck down while slack).
    pub wrinkles: usize,
    /// Total length in wrinkles, m.
    pub wrinkled: f64,
    /// Length spanning hollows without touching the skin, m.
    pub bridged: f64,
    /// Largest force the strip and the tools holding it put on the skin, N.
    pub peak_force: f64,
    /// Estimated force to pull the strip and the gauze under it off, N.
    pub removal_force: f64,
    /// Whether either end is still held by a gripper.
    pub held: bool,
}

/// How far the dressing being removed has come off.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct DressingReport {
    /// Length of its tape, m.
    pub length: f64,
    /// Length detached from the end so far, m (the peel front's distance from the end).
    pub detached: f64,
    /// Whether the gauze under the tape has come off with it.
    pub gauze_removed: bool,
    /// Largest force the peel front pulled the skin with, N (its normal component).
    pub peak_skin_load: f64,
    /// Largest tension in the peeled flap, N.
    pub peak_peel_force: f64,
}

/// Where a gauze pad put on the skin lies.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct GauzeReport {
    /// Distance of the pad's centre from the wound's centre, along the skin, m.
    pub offset: f64,
    /// Angle between the pad's normal and the skin's normal under its centre, rad.
    pub tilt: f64,
    /// Share of the pad's area lying on the skin (within 1 mm of it), 0–1.
    pub flat: f64,
}

/// Something that can tell how the strips on the skin lie.
pub trait TapeInspector: Send {
    /// One report per strip, in the order the strips were placed.
    fn inspect(&mut self) -> Result<Vec<StripReport>, HalError>;
    /// How far the end of the tape being detached is lifted off its substrate, m (the
    /// paper's effective removal length, measured on its photographs); `None` when there
    /// is no such tape end.
    fn lifted_edge(&mut self) -> Result<Option<f64>, HalError> {
        Ok(None)
    }
    /// The dressing being removed (its tape from the lifted end on, and the gauze under
    /// it); `None` when there is none.
    fn dressing(&mut self) -> Result<Option<DressingReport>, HalError> {
        Ok(None)
    }
    /// The gauze pad put on the wound, once it lies on the skin; `None` before.
    fn gauze(&mut self) -> Result<Option<GauzeReport>, HalError> {
        Ok(None)
    }
    /// Device health.
    fn health(&self) -> Health;
}
