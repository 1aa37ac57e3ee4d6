//! Scenario files (RON): which site, its materials, sensor noise, injected faults, seed.
//!
//! ```ron
//! Scenario(
//!     site: LowerLeg,          // LowerLeg | Hip | PlantarSole | PosteriorHeel
//!     seed: 7,                 // same seed, same run, bit for bit
//!     resolution: Coarse,      // Coarse (~5k triangles) | Fine (~20k)
//!     mesh: None,              // Some("leg.obj"): a scanned skin instead of the procedural one
//!     tissue: (youngs_modulus_kpa: 50.0, poisson: 0.45, damping: 60.0, friction: 0.5),
//!     noise: (ft_force_n: 0.05, ft_torque_nm: 0.002, scan_mm: 0.5),
//!     wound_offset_mm: (0.0, 0.0), // the wound moved on the skin from the site's usual place
//!     tapes: [(length_mm: 120.0, width_mm: 25.0, angle_deg: 0.0)],   // around the wound
//!     gauze: Some((length_mm: 50.0, centre_mm: Some(60.0))),  // under tapes[0]
//!     held_tape: Some((length_mm: 150.0, width_mm: 25.0)),  // a fresh strip between the grips
//!     held_gauze: None,        // Some((size_mm: 50.0)): a gauze pad in the gripper
//!     substrate: Skin,         // Skin | Phantom | Roll: what `tapes` stick to
//!     roll: None,              // Some((radius_mm: 20.0)): a tape roll instead of the skin
//!     dispenser: None,         // Some((roll: (radius_mm: 20.0), at_mm: (0.0, -200.0))): a roll beside it
//!     faults: [FtDropout(from_s: 1.0, until_s: 1.5)],
//! )
//! ```
//!
//! With `roll: Some((radius_mm: 20.0, width_mm: 25.0, free_arc_mm: 60.0, blade_mm: 30.0))`
//! the world's surface (what contacts, cameras and the scanner see) is that roll standing
//! on the table under the site's wound, and the tape whose end a nail lifts is the roll's
//! outer layer (`anatomy/roll.rs`); `anatomy.wound` is then the middle of its free end.
//! The roll turns freely in a dispenser whose blade stands `blade_mm` out from the roll
//! over its free end (`Hal::cutter`): the hand can take the lifted end, unwind tape and
//! the gripper grip it for a cut (`tape/feed.rs`). A roll implies
//! `substrate: Roll` (left out, or `Skin` as by default, it becomes `Roll`; `Phantom` is
//! an error), and `substrate: Roll` needs a roll. The roll's outer layer is the only
//! strip: `tapes` and `mesh` cannot be combined with a roll (a located error). The site
//! still sets the reference position and the body region's force limits.
//!
//! With `dispenser: Some((roll: (radius_mm: 20.0), at_mm: (0.0, -200.0)))` the skin stays
//! and a tape dispenser stands on the table beside the patient: the same roll and blade
//! as `roll` (its fields and defaults), standing on its rim at `at_mm` from the wound
//! along x and y (default (0, −200): on the hand arm's side, clear of every site's skin,
//! which lies within 120 mm of the wound across the table). Contacts, cameras and the
//! nail see both the skin (with its `tapes`, a dressing, its tissue) and the roll (rigid,
//! its `Roll` substrate), each with its own mechanics; the scanner sees only the patient.
//! This is the whole-procedure world: an old dressing to peel, a pad to place and tape to
//! take from the roll, cut and place. A dispenser and `roll` cannot be combined.
//!
//! With `wound_offset_mm: (x, y)` the wound is the skin's point closest to the site's
//! usual wound point moved by x and y (world frame, mm; within [`MAX_WOUND_OFFSET_MM`]).
//! Everything laid out from the wound moves with it: the `tapes` (the old dressing), a
//! held tape, the scene camera above it. A dispenser stays where it stands for the usual
//! wound. A roll stands under the usual wound, so it cannot be combined with an offset.
//!
//! With `gauze: Some((length_mm: 50.0, centre_mm: Some(60.0)))` the first strip of `tapes`
//! is a dressing: a gauze `length_mm` long (default 50 mm) lies under it across its width,
//! its centre `centre_mm` along the tape from the tape's free end (the end a nail lifts;
//! `centre_mm` left out or `None`: the tape's middle). The tape is stuck to the gauze there
//! and the gauze is not stuck to the skin, so peeling the tape meets no adhesion over it and
//! the gauze comes off with the tape (`tape/dressing.rs`). The gauze must lie under the
//! tape, between its ends; without `tapes`, or with a roll, a gauze is an error.
//!
//! With `held_gauze: Some((size_mm: 50.0))` the gripper starts closed on a square gauze
//! pad of that side (default 50 mm; 5–200 mm), centred at its pads' point in its tool
//! frame's x–y plane; opened, it lets the pad go onto the skin below, and the truth's
//! `gauze_report()` (`crate::truth`) reports how it lies (`tape/gauze.rs`). The gripper
//! holds one thing: `held_gauze` and `held_tape` cannot be combined.

mod check;
mod fault;
mod layout;
mod load;
mod noise;
mod setting;

pub use check::MAX_WOUND_OFFSET_MM;
pub use fault::{Fault, FaultArm};
pub use layout::{Gauze, GauzePad, TapeStrip};
pub use noise::Noise;
pub use setting::Scenario;
