//! Skills that read sensors: conditions on force, and where the wound is.

pub mod force_below;
pub mod scan_wound;
