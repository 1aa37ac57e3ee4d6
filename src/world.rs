//! What the trees act on.

/// The world leaves are ticked against.
///
/// Empty for now: the built-in leaves need nothing from it. It becomes the robot's HAL
/// bundle once skills are registered, which is why it is a named type and not `()`.
#[derive(Debug, Default)]
pub struct World;
