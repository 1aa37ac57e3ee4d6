//! The clinical parameters of a procedure: the dressing (pattern, strips, their size,
//! the pad) and the limits (peel angle, skin load, forces), their valid ranges, and the
//! blackboard keys they set in a procedure's tree.

use std::sync::Arc;

use bt_core::Value;
use serde::{Deserialize, Serialize};

/// How much farther out from the roll's end the first strip's pull goes than the strip is
/// long, mm (`trees/prepare_tape.ron`: the gripper takes the span 40 mm out, and the
/// tape from the end to the pinch and over the blade takes the rest; measured:
/// `redress run leg` gives 119.9 mm strips for 120 mm asked).
const FIRST_PULL_EXTRA_MM: f64 = 48.0;
/// The same for every later strip, taken by the end hanging at the blade (GraspTail, 12 mm
/// in from the blade): less of it is left on the roll's side of the pinch.
const NEXT_PULL_EXTRA_MM: f64 = 22.0;

/// How the strips of a dressing lie (`StripSlot`'s patterns).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Pattern {
    /// One strip across the wound.
    Single,
    /// Strips side by side across the wound, `spacing_mm` apart.
    Parallel,
    /// Four strips framing the gauze pad, one along each side.
    Surround,
}

impl Pattern {
    /// Every pattern, in the order forms offer them.
    pub const ALL: [Pattern; 3] = [Pattern::Single, Pattern::Parallel, Pattern::Surround];

    /// The pattern `StripSlot` names `key`.
    pub fn from_key(key: &str) -> Option<Pattern> {
        Pattern::ALL.into_iter().find(|p| p.key() == key)
    }

    /// The name `StripSlot` reads.
    pub fn key(self) -> &'static str {
        match self {
            Pattern::Single => "single",
            Pattern::Parallel => "parallel",
            Pattern::Surround => "surround",
        }
    }
}

/// The clinical parameters of a procedure.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameters {
    /// How the strips lie.
    pub pattern: Pattern,
    /// How many strips (`Single`: 1, `Surround`: 4).
    pub strips: u32,
    /// Length of each strip, mm (30–400).
    pub strip_length_mm: f64,
    /// Width of the tape on the dispenser, mm (12.5–30: 12.5 and 25 are the usual rolls).
    /// Measured with `redress run` on every site: 12.5, 25 and 30 mm succeed; on the leg
    /// 10 mm fails (the nail presses the narrow end past its 10 N limit) and 35 mm fails
    /// (the roll holds the wider tape harder than the hand's pinch).
    #[serde(default = "width")]
    pub strip_width_mm: f64,
    /// Distance between parallel strips' centres, mm.
    #[serde(default = "spacing")]
    pub spacing_mm: f64,
    /// Side of the square gauze pad put on the wound, mm (5–200).
    #[serde(default = "gauze")]
    pub gauze_mm: f64,
    /// The wound's largest width, mm (3–150): the pad must cover it with
    /// [`PAD_MARGIN_MM`] to spare on every side.
    #[serde(default = "wound")]
    pub wound_mm: f64,
    /// Where the wound is on the site's skin, from the site's usual place: world x and y,
    /// mm, within the procedure's `wound_range_mm`. The world's wound, the old dressing and
    /// the tree's `dressing_end` move with it.
    #[serde(default)]
    pub wound_offset_mm: (f64, f64),
    /// Angle the old dressing is peeled back at, degrees (90–180; 150 spares the skin most).
    #[serde(default = "peel_angle")]
    pub peel_angle_deg: f64,
    /// Largest estimated pull of the peel on the skin, N.
    #[serde(default = "skin_load")]
    pub skin_load_limit_n: f64,
    /// Force limit while the nail lifts a tape's end on the skin, N.
    #[serde(default = "scratch_force")]
    pub scratch_force_limit_n: f64,
    /// Force limit on either arm while a strip is placed, N.
    #[serde(default = "placement_force")]
    pub placement_force_limit_n: f64,
    /// The operator's ceiling for this patient, N: the safety envelope caps every limit a
    /// skill asks for at it, and the limits above must not exceed it (none: the body
    /// region's ISO/TS 15066 value is the only cap).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "plain_number"
    )]
    pub force_ceiling_n: Option<f64>,
}

/// The fragile-skin preset's ceiling, N (`redress run ID --fragile-skin`): half the
/// catalog's placement limit (40 N). A preset, not a clinical threshold: the strips of
/// the leg, sole and heel press the skin with at most 6 N (`redress eval stress`, 1000
/// trials), the hip's with up to 33 N, so a hip placement under this ceiling may stop.
pub const FRAGILE_SKIN_CEILING_N: f64 = 20.0;

/// How far the gauze pad must reach past the wound's edge on every side, mm: a preset
/// of this project (a 50 mm pad covers a wound of up to 30 mm), not a clinical rule.
pub const PAD_MARGIN_MM: f64 = 10.0;

/// An optional number written as a plain number (`force_ceiling_n: 30.0`), not `Some(..)`.
fn plain_number<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    f64::deserialize(d).map(Some)
}

fn width() -> f64 {
    25.0
}
fn spacing() -> f64 {
    30.0
}
fn gauze() -> f64 {
    50.0
}
fn wound() -> f64 {
    20.0
}
fn peel_angle() -> f64 {
    150.0
}
fn skin_load() -> f64 {
    2.0
}
fn scratch_force() -> f64 {
    8.0
}
fn placement_force() -> f64 {
    40.0
}

impl Parameters {
    /// The same procedure for fragile skin: the ceiling at [`FRAGILE_SKIN_CEILING_N`] (or
    /// the catalog's, if lower) and every force limit brought down to it.
    pub fn fragile_skin(mut self) -> Parameters {
        let ceiling = self
            .force_ceiling_n
            .map_or(FRAGILE_SKIN_CEILING_N, |c| c.min(FRAGILE_SKIN_CEILING_N));
        self.force_ceiling_n = Some(ceiling);
        self.scratch_force_limit_n = self.scratch_force_limit_n.min(ceiling);
        self.placement_force_limit_n = self.placement_force_limit_n.min(ceiling);
        self
    }

    /// Values that parse but make no clinical or physical sense: (field, message).
    pub(crate) fn check(&self) -> Result<(), (&'static str, String)> {
        let ranges = [
            ("strip_length_mm", self.strip_length_mm, 30.0, 400.0),
            ("strip_width_mm", self.strip_width_mm, 12.5, 30.0),
            ("spacing_mm", self.spacing_mm, 0.0, 200.0),
            ("gauze_mm", self.gauze_mm, 5.0, 200.0),
            ("wound_mm", self.wound_mm, 3.0, 150.0),
            ("peel_angle_deg", self.peel_angle_deg, 90.0, 180.0),
            ("skin_load_limit_n", self.skin_load_limit_n, 0.1, 20.0),
            (
                "scratch_force_limit_n",
                self.scratch_force_limit_n,
                0.5,
                20.0,
            ),
            (
                "placement_force_limit_n",
                self.placement_force_limit_n,
                1.0,
                100.0,
            ),
        ];
        for (name, v, lo, hi) in ranges {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err((name, format!("{name} must be {lo}–{hi}, found {v}")));
            }
        }
        let cover = self.wound_mm + 2.0 * PAD_MARGIN_MM;
        if self.gauze_mm < cover {
            return Err((
                "gauze_mm",
                format!(
                    "a {} mm pad does not cover a {} mm wound: it needs at least {cover} mm ({PAD_MARGIN_MM} mm past its edge on every side)",
                    self.gauze_mm, self.wound_mm
                ),
            ));
        }
        if let Some(c) = self.force_ceiling_n {
            let highest = hal::safety::HIGHEST_REGION_LIMIT;
            if !(c.is_finite() && (1.0..=highest).contains(&c)) {
                return Err((
                    "force_ceiling_n",
                    format!("force_ceiling_n must be 1–{highest} N, found {c}"),
                ));
            }
            for (name, v) in [
                ("scratch_force_limit_n", self.scratch_force_limit_n),
                ("placement_force_limit_n", self.placement_force_limit_n),
            ] {
                if v > c {
                    return Err((
                        name,
                        format!("{name} is {v} N, above the ceiling force_ceiling_n: {c} N"),
                    ));
                }
            }
        }
        let needed = match self.pattern {
            Pattern::Single => Some(1),
            Pattern::Surround => Some(4),
            Pattern::Parallel => None,
        };
        match needed {
            Some(n) if self.strips != n => Err((
                "strips",
                format!(
                    "a {:?} pattern has {n} strip(s), found strips: {}",
                    self.pattern, self.strips
                ),
            )),
            None if !(1..=8).contains(&self.strips) => Err((
                "strips",
                format!("strips must be 1–8, found {}", self.strips),
            )),
            _ => Ok(()),
        }
    }

    /// The blackboard values the procedure trees read, by key.
    pub fn blackboard(&self) -> Vec<(&'static str, Value)> {
        let f = Value::Float;
        vec![
            ("pattern", Value::Str(Arc::from(self.pattern.key()))),
            ("count", Value::Int(i64::from(self.strips))),
            ("strip_mm", f(self.strip_length_mm)),
            ("pull_mm", f(self.strip_length_mm + FIRST_PULL_EXTRA_MM)),
            ("next_pull_mm", f(self.strip_length_mm + NEXT_PULL_EXTRA_MM)),
            ("spacing_mm", f(self.spacing_mm)),
            ("gauze_mm", f(self.gauze_mm)),
            ("peel_angle_deg", f(self.peel_angle_deg)),
            ("skin_load_n", f(self.skin_load_limit_n)),
            ("scratch_force_n", f(self.scratch_force_limit_n)),
            ("place_force_n", f(self.placement_force_limit_n)),
        ]
    }
}
