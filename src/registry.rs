//! The one place that decides which leaf types tree files may use.

use bt_core::Registry;

use crate::Robot;

/// Every leaf type known to the CLI: the generic built-ins of `bt_core` and the skills.
pub fn registry() -> Registry<Robot> {
    let mut r = Registry::with_builtins();
    // Skill names are fixed and distinct from the built-ins; a clash is a bug caught by
    // every test that builds a registry, never a condition a user can cause.
    if let Err(e) = skills::register(&mut r) {
        panic!("the skills do not register next to the built-ins: {e}");
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holds_the_builtins_and_the_skills() {
        let r = registry();
        for name in ["Wait", "Log", "MoveTo", "ForceBelow", "ScanWound"] {
            assert!(r.get(name).is_some(), "{name}");
        }
    }
}
