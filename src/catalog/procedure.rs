//! One procedure of the catalog: its id, site, tree and world, and how its parameters
//! are written into the tree and the world.

use std::path::PathBuf;
use std::sync::Arc;

use bt_core::{Tree, Value};
use serde::{Deserialize, Serialize};
use sim_hal::{Scenario, Site};
use thiserror::Error;

use super::parameters::Parameters;

/// The tree key of the old dressing's free end, [x, y, z] m, for the usual wound place.
const DRESSING_END: &str = "dressing_end";
use crate::run::step_map::StepMap;

/// One procedure of the catalog.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Procedure {
    /// What `redress run` takes, e.g. `hip`.
    pub id: String,
    /// A title for the clinician.
    pub title: String,
    /// The wound type, e.g. "Pressure ulcer".
    pub wound: String,
    /// The body site.
    pub site: Site,
    /// One or two sentences of what the robot does.
    pub summary: String,
    /// The tree file, relative to the catalog.
    pub tree: PathBuf,
    /// The simulated world CI checks it in, relative to the catalog.
    pub scenario: PathBuf,
    /// The clinical parameters.
    pub parameters: Parameters,
    /// How far the wound may be from the site's usual place, mm: ((x from, x to), (y
    /// from, y to)), world x and y as `wound_offset_mm`. The range the procedure was
    /// measured to succeed in with `redress run` (default: the usual place only).
    #[serde(default)]
    pub wound_range_mm: ((f64, f64), (f64, f64)),
    /// Where the catalog sets `strips`, as `file:line:column` (for messages; empty for a
    /// procedure not read from a file).
    #[serde(skip)]
    pub strips_at: String,
}

/// Why a procedure's parameters do not fit its tree or world.
#[derive(Debug, Error)]
pub enum ApplyError {
    /// The tree's main blackboard lacks a key the parameters set.
    #[error(
        "{tree}: the tree's blackboard has no key `{key}` for the catalog's parameters ({why})"
    )]
    Key {
        /// The tree file.
        tree: String,
        /// The key.
        key: &'static str,
        /// The blackboard's complaint.
        why: String,
    },
    /// The tree places a different number of strips than the catalog says.
    #[error(
        "{at}the catalog says {expected} strip(s), but the tree {tree} places {found} strip(s) (`strip_1` … steps)"
    )]
    Strips {
        /// Where the catalog says it (`file:line:column: `), or nothing.
        at: String,
        /// The tree file.
        tree: String,
        /// Strips in the catalog.
        expected: u32,
        /// `strip_N` steps in the tree.
        found: usize,
    },
}

impl Procedure {
    /// `params` for this procedure: their own ranges, and the wound within
    /// `wound_range_mm`. An error names the parameter and says why.
    pub fn check(&self, params: &Parameters) -> Result<(), (&'static str, String)> {
        params.check()?;
        let ((x0, x1), (y0, y1)) = self.wound_range_mm;
        let (x, y) = params.wound_offset_mm;
        for (axis, v, lo, hi) in [("x", x, x0, x1), ("y", y, y0, y1)] {
            if !(lo..=hi).contains(&v) {
                return Err((
                    "wound_offset_mm",
                    format!(
                        "the wound's {axis} on this site must be {lo}–{hi} mm from its usual place (the range this procedure was checked in), found {v}"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Why `wound_range_mm` is no range, if it is not: each from ≤ 0 ≤ to, within the
    /// simulator's [`sim_hal::MAX_WOUND_OFFSET_MM`].
    pub(crate) fn check_range(&self) -> Result<(), String> {
        let max = sim_hal::MAX_WOUND_OFFSET_MM;
        let ((x0, x1), (y0, y1)) = self.wound_range_mm;
        for (lo, hi) in [(x0, x1), (y0, y1)] {
            if !(lo.is_finite()
                && hi.is_finite()
                && -max <= lo
                && lo <= 0.0
                && 0.0 <= hi
                && hi <= max)
            {
                return Err(format!(
                    "wound_range_mm must hold the usual place (from ≤ 0 ≤ to) within ±{max} mm, found {:?}",
                    self.wound_range_mm
                ));
            }
        }
        Ok(())
    }

    /// Write the parameters into the tree's main blackboard; the tree must declare every
    /// key and then plan as many strips (`strip_1` … steps, a `Repeat` of `strip` counting
    /// as its planned repetitions) as the catalog says.
    pub fn apply_to_tree<W: ?Sized>(&self, tree: &mut Tree<W>) -> Result<(), ApplyError> {
        let name = self.tree.display().to_string();
        let board = tree.blackboard_mut();
        for (key, value) in self.parameters.blackboard() {
            board.set(key, value).map_err(|e| ApplyError::Key {
                tree: name.clone(),
                key,
                why: e.to_string(),
            })?;
        }
        let (dx, dy) = self.parameters.wound_offset_mm;
        if (dx, dy) != (0.0, 0.0) {
            // The old dressing lies over the wound: its end moves with it. Its height is
            // the usual place's; AlignFingertip finds the skin along its normal.
            let end = board
                .get::<Arc<[f64]>>(DRESSING_END)
                .ok()
                .filter(|e| e.len() == 3)
                .ok_or_else(|| ApplyError::Key {
                    tree: name.clone(),
                    key: DRESSING_END,
                    why: "a wound away from its usual place moves the old dressing's end, and the tree has no [x, y, z] for it".into(),
                })?;
            let moved: Arc<[f64]> = Arc::from([end[0] + dx * 1e-3, end[1] + dy * 1e-3, end[2]]);
            board
                .set(DRESSING_END, Value::FloatList(moved))
                .map_err(|e| ApplyError::Key {
                    tree: name.clone(),
                    key: DRESSING_END,
                    why: e.to_string(),
                })?;
        }
        let found = StepMap::of(tree)
            .steps()
            .iter()
            .filter(|(n, _)| {
                n.strip_prefix("strip_")
                    .is_some_and(|k| k.parse::<u32>().is_ok())
            })
            .count();
        if found != self.parameters.strips as usize {
            return Err(ApplyError::Strips {
                at: if self.strips_at.is_empty() {
                    String::new()
                } else {
                    format!("{}: ", self.strips_at)
                },
                tree: name,
                expected: self.parameters.strips,
                found,
            });
        }
        Ok(())
    }

    /// The world it is checked in: its scenario file, sized by the parameters, with `seed`
    /// instead of the file's when given.
    pub fn world(&self, seed: Option<u64>) -> Result<Scenario, sim_hal::SimError> {
        let mut s = Scenario::load(&self.scenario)?;
        self.apply_to_scenario(&mut s);
        if let Some(seed) = seed {
            s.seed = seed;
        }
        Ok(s)
    }

    /// Size the world's roll and gauze pad, and place its wound, as the parameters say.
    pub fn apply_to_scenario(&self, s: &mut Scenario) {
        s.wound_offset_mm = self.parameters.wound_offset_mm;
        if let Some(d) = &mut s.dispenser {
            d.roll.width_mm = self.parameters.strip_width_mm;
        }
        if let Some(g) = &mut s.held_gauze {
            g.size_mm = self.parameters.gauze_mm;
        }
    }
}
