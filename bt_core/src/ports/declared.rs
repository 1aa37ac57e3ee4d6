//! What a port's declaration accepts, as its handle and the loader check it.

use super::accepts::Accepts;
use crate::manifest::PortSpec;

/// The unit, range and choices `spec` declares.
pub(crate) fn accepts_of(spec: &PortSpec) -> Accepts {
    Accepts {
        unit: spec.unit,
        range: spec.range,
        choices: spec.choices,
    }
}
