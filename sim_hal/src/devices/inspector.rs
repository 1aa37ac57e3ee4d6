//! The tape inspection: reads the tape model, which it owns.

use hal::{DressingReport, GauzeReport, HalError, Health, StripReport, TapeInspector};

use crate::tape::{Dressing, SimGauze, SimTape, TapeEdge};

/// Every strip in the world and the largest force each put on the skin, the free end of
/// the first strip lying on the skin (which a nail can lift), and that strip as the
/// dressing a hand peels off by its lifted end (not on a roll), and the gauze pad the
/// gripper lets go onto the wound.
#[derive(Debug, Default)]
pub struct SimInspector {
    pub(crate) tapes: Vec<SimTape>,
    pub(crate) peak: Vec<f64>,
    pub(crate) edge: Option<TapeEdge>,
    /// The dispenser roll's end (`Scenario::dispenser`), beside the skin's.
    pub(crate) roll_edge: Option<TapeEdge>,
    /// Whether the nail last touched the dispenser's roll rather than the skin.
    pub(crate) nail_on_roll: bool,
    pub(crate) dressing: Option<Dressing>,
    pub(crate) gauze: Option<SimGauze>,
}

impl SimInspector {
    /// How far the dressing has come off; `None` without a tape on the skin.
    pub(crate) fn dressing_report(&self) -> Option<DressingReport> {
        match (&self.edge, &self.dressing) {
            (Some(e), Some(d)) => Some(d.report(e)),
            _ => None,
        }
    }
}

impl TapeInspector for SimInspector {
    fn inspect(&mut self) -> Result<Vec<StripReport>, HalError> {
        Ok(self
            .tapes
            .iter()
            .zip(&self.peak)
            .map(|(t, p)| t.report(*p))
            .collect())
    }
    /// The detached length of the end the nail last worked on (the skin's strip, or the
    /// dispenser's roll): the nail's lifted end and the peeled dressing's front are one.
    fn lifted_edge(&mut self) -> Result<Option<f64>, HalError> {
        let edge = match (&self.roll_edge, self.nail_on_roll) {
            (Some(roll), true) => Some(roll),
            _ => self.edge.as_ref().or(self.roll_edge.as_ref()),
        };
        Ok(edge.map(|e| e.lifted()))
    }
    fn dressing(&mut self) -> Result<Option<DressingReport>, HalError> {
        Ok(self.dressing_report())
    }
    /// The pad once it lies on the skin (`tape/gauze.rs`).
    fn gauze(&mut self) -> Result<Option<GauzeReport>, HalError> {
        Ok(self.gauze.as_ref().and_then(|g| g.report()))
    }
    fn health(&self) -> Health {
        Health::Ok
    }
}
