//! Port checks several skills share: what a point, a direction, an arm, a force and a
//! slow speed must be. Port declarations name them: `check(point -> Vec3)`,
//! `range(FORCE)`, `range(FORCE_LIMIT)`, `choices(ARMS)`. And the conversions of the
//! ports' units (mm, mm/s, degrees) into the SI the HAL takes, done once where a port is
//! read.

use std::sync::Arc;

use bt_core::{BuildError, Input, Range};
use hal::{ArmId, Vec3};

/// A force a skill presses with or waits for, N: above 0 and at most the highest
/// ISO/TS 15066 region limit (220 N), which no contact may reach anywhere.
pub(crate) const FORCE: Range = Range::new(0.0, hal::safety::HIGHEST_REGION_LIMIT)
    .excluding_min()
    .named("a force");

/// The peel's largest estimated pull on the skin, N: in (0, 20] (the catalog's range for
/// `skin_load_limit_n`; the default is 2 N).
pub(crate) const SKIN_LOAD: Range = Range::new(0.0, 20.0)
    .excluding_min()
    .named("a skin load limit");

/// A contact force limit, N: above 0 and at most the highest ISO/TS 15066 region limit
/// (220 N, the thigh's), so that a tree asking for more is refused when it loads; the
/// safety envelope caps what is left by the region's own limit and the operator's ceiling.
pub(crate) const FORCE_LIMIT: Range = Range::new(0.0, hal::safety::HIGHEST_REGION_LIMIT)
    .excluding_min()
    .named("a force limit");

/// Refuse, when a tree loads, a force a skill presses with or waits for that the
/// envelope would stop before it is reached: `force` at or above the limit the node runs
/// under, its `limit` port when the file gives one, else the envelope's base limit (which
/// holds while a skill raises none). A port bound to a key is left to the envelope at
/// run time, which also caps the limit by the region and the operator's ceiling.
pub(crate) fn force_below_limit(
    force: &Input<f64>,
    limit: Option<&Input<f64>>,
) -> Result<(), BuildError> {
    let Some(&f) = force.literal() else {
        return Ok(());
    };
    let given = limit.filter(|l| l.is_set());
    let (cap, whose) = match given.map(|l| (l.literal(), l.name())) {
        Some((Some(&l), name)) => (l, format!("the node's `{name}`")),
        Some((None, _)) => return Ok(()),
        None => (
            hal::safety::BASE_FORCE_LIMIT,
            match limit {
                Some(l) => format!("the envelope's base limit: `{}` is not set", l.name()),
                None => "the envelope's base limit, which this node does not raise".into(),
            },
        ),
    };
    if f < cap {
        return Ok(());
    }
    Err(BuildError::port(
        force.name(),
        format!(
            "port '{}': {f} N would never be reached: the envelope stops the arm at {cap} N \
             ({whose})",
            force.name()
        ),
    ))
}

/// A tool speed near skin, mm/s: in (0, 100].
pub(crate) const SLOW_SPEED: Range = Range::new(0.0, 100.0).excluding_min().named("a speed");

/// Millimetres (or mm/s) as the metres (m/s) the HAL takes. It divides: a round number of
/// millimetres is then exactly the metres a tree wrote before ports were in mm (120 mm is
/// the double nearest 0.12, as the literal `0.12` was).
pub(crate) fn metres(mm: f64) -> f64 {
    mm / 1e3
}

/// Metres (or m/s) as the millimetres (mm/s) a port carries.
pub(crate) fn millimetres(m: f64) -> f64 {
    m * 1e3
}

/// How a port once in metres becomes one in millimetres (its `renamed_from` factor).
pub(crate) const MM_PER_M: f64 = 1e3;

/// The arms a tree names, as [`arm_id`] reads them.
pub(crate) const ARMS: [&str; 2] = ["hand", "gripper"];

/// A point or direction written as exactly three finite numbers.
pub(crate) fn vec3(v: &[f64]) -> Result<Vec3, String> {
    match v {
        [x, y, z] if v.iter().all(|c| c.is_finite()) => Ok(Vec3::new(*x, *y, *z)),
        [_, _, _] => Err(format!("{v:?} has a number that is not finite")),
        _ => Err(format!("needs exactly 3 numbers, got {} ({v:?})", v.len())),
    }
}

/// A point or direction port's value: exactly three finite numbers.
pub(crate) fn point(v: &Arc<[f64]>) -> Result<Vec3, String> {
    vec3(v)
}

/// A direction port's value: three finite numbers, not all zero, as a unit vector.
pub(crate) fn direction(v: &Arc<[f64]>) -> Result<Vec3, String> {
    vec3(v)?
        .try_normalize(1e-9)
        .ok_or_else(|| "must not be zero".to_string())
}

/// An arm named in a tree: "hand" or "gripper".
pub(crate) fn arm_id(s: &Arc<str>) -> Result<ArmId, String> {
    match &**s {
        "hand" => Ok(ArmId::Hand),
        "gripper" => Ok(ArmId::Gripper),
        other => Err(format!(
            "unknown arm {other:?}: use \"hand\" or \"gripper\""
        )),
    }
}

/// The name trees use for an arm.
pub(crate) fn arm_name(id: ArmId) -> &'static str {
    match id {
        ArmId::Hand => "hand",
        ArmId::Gripper => "gripper",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vec3_needs_three_finite_numbers() {
        assert_eq!(vec3(&[1.0, 2.0, 3.0]), Ok(Vec3::new(1.0, 2.0, 3.0)));
        assert!(
            vec3(&[1.0, 2.0])
                .unwrap_err()
                .contains("exactly 3 numbers, got 2")
        );
        assert!(
            vec3(&[1.0, f64::NAN, 3.0])
                .unwrap_err()
                .contains("not finite")
        );
        assert!(!FORCE.contains(0.0) && !FORCE.contains(f64::INFINITY));
        assert!(FORCE.contains(2.5) && !FORCE.contains(200.5 + 20.0));
        assert!(SKIN_LOAD.contains(20.0) && !SKIN_LOAD.contains(50.0));
        assert!(FORCE_LIMIT.contains(220.0) && !FORCE_LIMIT.contains(220.5));
        assert!(!FORCE_LIMIT.contains(0.0) && !FORCE_LIMIT.contains(500.0));
        assert_eq!(
            FORCE.describe(bt_core::PortType::Float, Some("N")),
            "in (0, 220] N"
        );
        assert_eq!(
            SLOW_SPEED.describe(bt_core::PortType::Float, Some("mm/s")),
            "in (0, 100] mm/s"
        );
        assert_eq!(metres(120.0), 0.12, "exactly the old literal");
        assert_eq!(metres(20.0), 0.02);
        assert_eq!(millimetres(0.6), 600.0);
        for name in ARMS {
            assert_eq!(arm_name(arm_id(&Arc::from(name)).unwrap()), name);
        }
    }
}
