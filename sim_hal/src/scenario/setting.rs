//! A scenario: the simulated setting a world is built from.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::fault::Fault;
use super::layout::{Gauze, GauzePad, TapeStrip};
use super::noise::Noise;
use crate::anatomy::{Dispenser, Resolution, Site, TapeRoll};
use crate::contact::Tissue;
use crate::tape::{HeldTape, SubstrateKind};

/// A simulated setting: site, materials, noise, faults, seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The wound site.
    pub site: Site,
    /// Seed of every random number in the run.
    #[serde(default)]
    pub seed: u64,
    /// Tessellation of the procedural skin.
    #[serde(default = "coarse")]
    pub resolution: Resolution,
    /// A mesh file to use as the skin instead of the procedural surface (relative to the
    /// scenario file).
    #[serde(default)]
    pub mesh: Option<PathBuf>,
    /// Skin and tissue mechanics.
    #[serde(default)]
    pub tissue: Tissue,
    /// Sensor noise.
    #[serde(default)]
    pub noise: Noise,
    /// Where the wound is on the site's skin, from the site's usual wound point: world x
    /// and y, mm (the skin's point closest to the usual one moved so). The old dressing,
    /// the held tape and the scene camera follow the wound; the dispenser stands where it
    /// would for the usual wound (`dispenser.at_mm` is from there).
    #[serde(default)]
    pub wound_offset_mm: (f64, f64),
    /// Tape strips on the skin (seen in the cameras' tape masks).
    #[serde(default)]
    pub tapes: Vec<TapeStrip>,
    /// A gauze under the first strip of `tapes`, which makes it a dressing (see the module
    /// doc).
    #[serde(default)]
    pub gauze: Option<Gauze>,
    /// Injected faults.
    #[serde(default)]
    pub faults: Vec<Fault>,
    /// A fresh strip held between the hand (start) and the gripper (end), 10 cm above the
    /// wound, slack: the world starts where tape placement begins.
    #[serde(default)]
    pub held_tape: Option<HeldTape>,
    /// A gauze pad held by the gripper, closed on it, to let go onto the wound (see the
    /// module doc).
    #[serde(default)]
    pub held_gauze: Option<GauzePad>,
    /// What the `tapes` stick to, for lifting their ends: `Skin` (default), `Phantom` or
    /// `Roll`. Sets the adhesion energy, and for `Phantom` and `Roll` the tissue's Young's
    /// modulus and friction (see `tape/edge.rs`). `Roll` needs `roll`, which sets the
    /// geometry; otherwise the geometry stays the site's.
    #[serde(default = "skin")]
    pub substrate: SubstrateKind,
    /// A tape roll standing on the table under the wound, replacing the skin: its outer
    /// layer is the tape to lift (see the module doc).
    #[serde(default)]
    pub roll: Option<TapeRoll>,
    /// A tape dispenser on the table beside the patient (see the module doc).
    #[serde(default)]
    pub dispenser: Option<Dispenser>,
}

fn skin() -> SubstrateKind {
    SubstrateKind::Skin
}

fn coarse() -> Resolution {
    Resolution::Coarse
}

impl Scenario {
    /// The default scenario of a site.
    pub fn new(site: Site, seed: u64) -> Self {
        Scenario {
            site,
            seed,
            resolution: Resolution::Coarse,
            mesh: None,
            tissue: Tissue::default(),
            noise: Noise::default(),
            wound_offset_mm: (0.0, 0.0),
            tapes: Vec::new(),
            gauze: None,
            faults: Vec::new(),
            held_tape: None,
            held_gauze: None,
            substrate: SubstrateKind::Skin,
            roll: None,
            dispenser: None,
        }
    }

    /// A tape roll of `radius_mm` (default width and labelled arc) under a site's wound.
    pub fn roll(site: Site, radius_mm: f64, seed: u64) -> Self {
        Scenario {
            roll: Some(TapeRoll::new(radius_mm)),
            substrate: SubstrateKind::Roll,
            ..Scenario::new(site, seed)
        }
    }

    /// What the tape to lift sticks to: `Roll` whenever there is a roll, else `substrate`.
    pub fn substrate_kind(&self) -> SubstrateKind {
        if self.roll.is_some() {
            SubstrateKind::Roll
        } else {
            self.substrate
        }
    }
}
