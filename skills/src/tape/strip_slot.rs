//! StripSlot: where a strip of a dressing pattern goes — the placement point and direction
//! of slot `slot` of a named pattern around a centre (the wound), for BimanualPlace.
//!
//! Patterns (after the paper's clinical scenarios), offsets in the horizontal plane (the
//! scene camera's view) around `center`, `dir` projected onto that plane:
//! - `single`: one strip through the centre along `dir`;
//! - `parallel`: `count` strips along `dir`, their centres `spacing_mm` apart across it
//!   and centred on the wound (long strips on the lower leg);
//! - `surround`: four strips framing a square gauze pad of side `gauze_mm`, each along
//!   one side and centred on it, half on the pad and half on the skin (short strips
//!   around a hip wound); slots go +across, +along, −across, −along.
//!
//! The planner puts the strip's middle at the skin point closest to `at`, so `at` need
//! not lie on the skin.

use std::sync::Arc;

use bt_core::{
    Ctx, Failure, Leaf, NodeManifest, NodeResult, Range, Registry, RegistryError, Status,
};
use hal::Vec3;

use crate::Robot;
use crate::checks::{point, vec3};

/// Node type name in tree files.
pub const NAME: &str = "StripSlot";

/// A dressing pattern.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pattern {
    /// One strip through the centre.
    Single,
    /// `count` parallel strips `spacing` m apart.
    Parallel {
        /// Number of strips.
        count: usize,
        /// Distance between neighbouring strips' centres, m.
        spacing: f64,
    },
    /// Four strips framing a square pad of side `gauze` m.
    Surround {
        /// Side of the pad, m.
        gauze: f64,
    },
}

impl Pattern {
    /// Number of slots.
    pub fn slots(&self) -> usize {
        match self {
            Pattern::Single => 1,
            Pattern::Parallel { count, .. } => *count,
            Pattern::Surround { .. } => 4,
        }
    }

    /// Placement point and direction of `slot` around `center` for strips along `dir`
    /// (horizontal unit vector).
    pub fn slot(&self, slot: usize, center: Vec3, dir: Vec3) -> Result<(Vec3, Vec3), String> {
        if slot >= self.slots() {
            return Err(format!(
                "slot {slot} does not exist: the pattern has {} (0 to {})",
                self.slots(),
                self.slots() - 1
            ));
        }
        let across = Vec3::z().cross(&dir);
        Ok(match self {
            Pattern::Single => (center, dir),
            Pattern::Parallel { count, spacing } => {
                let k = slot as f64 - (*count as f64 - 1.0) / 2.0;
                (center + across * (k * spacing), dir)
            }
            Pattern::Surround { gauze } => {
                let h = gauze / 2.0;
                match slot {
                    0 => (center + across * h, dir),
                    1 => (center + dir * h, across),
                    2 => (center - across * h, -dir),
                    _ => (center - dir * h, -across),
                }
            }
        })
    }
}

/// The patterns a tree names.
const PATTERNS: [&str; 3] = ["single", "parallel", "surround"];

/// A parallel pattern's spacing or a surround pattern's pad, mm: in (0, 300].
const MILLIMETRES: Range = Range::new(0.0, 300.0).excluding_min();

bt_core::leaf_ports! {
    /// StripSlot: its ports are all it holds.
    struct StripSlot {
        /// Pattern centre [x, y, z] (the wound).
        center: in Arc<[f64]>, required, unit("m"), check(point -> Vec3);
        /// Direction of the pattern's strips (its horizontal part is used).
        dir: in Arc<[f64]> = [0.0, 1.0, 0.0], check(horizontal -> Vec3);
        /// The pattern.
        pattern: in Arc<str> = "single", choices(PATTERNS);
        /// Which strip of the pattern, from 0.
        slot: in i64 = 0, range(0..);
        /// Strips of a parallel pattern.
        count: in i64 = 2, unit("strips"), range(1..=8);
        /// Centre distance of parallel strips.
        spacing_mm: in f64 = 40.0, unit("mm"), range(MILLIMETRES);
        /// Side of the pad a surround pattern frames.
        gauze_mm: in f64 = 50.0, unit("mm"), range(MILLIMETRES);
        /// Placement point [x, y, z].
        at: out Arc<[f64]>, unit("m");
        /// Strip direction [dx, dy, dz].
        strip_dir: out Arc<[f64]>;
    }
}

fn horizontal(v: &Arc<[f64]>) -> Result<Vec3, String> {
    let d = vec3(v)?;
    Vec3::new(d.x, d.y, 0.0)
        .try_normalize(1e-6)
        .ok_or_else(|| format!("{v:?} is vertical: a strip direction needs a horizontal part"))
}

impl StripSlot {
    fn resolve(&self, cx: &Ctx<'_, Robot>) -> Result<(Vec3, Vec3), Failure> {
        let center = self.center(cx)?;
        let dir = self.dir(cx)?;
        // Counts and indices are in their declared ranges, so they fit a usize.
        let pattern = match &*self.pattern(cx)? {
            "parallel" => Pattern::Parallel {
                count: self.count(cx)? as usize,
                spacing: self.spacing_mm(cx)? * 1e-3,
            },
            "surround" => Pattern::Surround {
                gauze: self.gauze_mm(cx)? * 1e-3,
            },
            _ => Pattern::Single,
        };
        let slot = self.slot(cx)? as usize;
        pattern
            .slot(slot, center, dir)
            .map_err(|why| Failure::port("slot", why))
    }
}

impl Leaf<Robot> for StripSlot {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let (at, dir) = self.resolve(cx)?;
        cx.set(&self.at, Arc::from([at.x, at.y, at.z].as_slice()))?;
        cx.set(&self.strip_dir, Arc::from([dir.x, dir.y, dir.z].as_slice()))?;
        Ok(Status::Success)
    }
}

/// The StripSlot manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Writes the placement point `at` and direction `strip_dir` of slot `slot` of a \
         dressing pattern around `center` (the wound): \"single\" (one strip along `dir`), \
         \"parallel\" (`count` strips along `dir`, `spacing_mm` apart, centred on the \
         wound), \"surround\" (four strips framing a `gauze_mm` square pad; slots +across, \
         +along, −across, −along). Offsets are horizontal; BimanualPlace puts the strip's \
         middle at the skin point closest to `at`.",
    )
    .failure(
        "port",
        "an unknown pattern, a slot out of range, or a vertical direction",
    )
    .ports(StripSlot::specs())
}

/// Register StripSlot.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), StripSlot::bind)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_strips_are_centred_on_the_wound_and_spaced_across() {
        let p = Pattern::Parallel {
            count: 2,
            spacing: 0.04,
        };
        let c = Vec3::new(0.4, 0.0, 0.1);
        let (a, d) = p.slot(0, c, Vec3::y()).unwrap();
        let (b, _) = p.slot(1, c, Vec3::y()).unwrap();
        assert_eq!(d, Vec3::y());
        assert!(((a + b) / 2.0 - c).norm() < 1e-12);
        assert!(((b - a).norm() - 0.04).abs() < 1e-12 && (b - a).dot(&Vec3::y()).abs() < 1e-12);
        assert!(p.slot(2, c, Vec3::y()).unwrap_err().contains("0 to 1"));
    }

    #[test]
    fn a_surround_pattern_frames_the_pad_with_one_strip_per_side() {
        let p = Pattern::Surround { gauze: 0.05 };
        let c = Vec3::zeros();
        let slots: Vec<_> = (0..4).map(|i| p.slot(i, c, Vec3::x()).unwrap()).collect();
        for (at, dir) in &slots {
            // Each strip's middle is on a side of the square, and it runs along that side.
            assert!((at.norm() - 0.025).abs() < 1e-12);
            assert!(at.dot(dir).abs() < 1e-12);
        }
        let sum: Vec3 = slots.iter().map(|(a, _)| a).sum();
        assert!(sum.norm() < 1e-12, "the frame is centred on the pad");
    }
}
