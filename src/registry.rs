//! The one place that decides which leaf types tree files may use.

use bt_core::Registry;

use crate::World;

/// Every leaf type known to the CLI: the generic built-ins of `bt_core` (skills join later).
pub fn registry() -> Registry<World> {
    Registry::with_builtins()
}
