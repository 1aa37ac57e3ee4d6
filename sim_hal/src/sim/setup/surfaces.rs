//! Setup step: the surfaces of the world. The patient's skin (procedural, or a mesh
//! file), or a tape roll that replaces it; a dispenser's roll beside it; what the cameras
//! see; and the mechanics of contacts with the skin.

use std::sync::Arc;

use hal::SurfaceMesh;

use crate::anatomy::{Anatomy, StandingDispenser, TapeRoll, load_mesh, merge};
use crate::contact::Tissue;
use crate::error::SimError;
use crate::scenario::Scenario;
use crate::tape::{RollArc, Substrate, SubstrateKind};

/// The world's surfaces, as a scenario lays them out.
pub(super) struct Surfaces {
    /// The patient (in a roll scenario, the roll stands in for the skin).
    pub(super) anatomy: Anatomy,
    /// A roll scenario's roll, which replaced the skin, and its outer layer.
    pub(super) roll: Option<(TapeRoll, RollArc)>,
    /// The skin contacts and the scanner see.
    pub(super) skin: Arc<SurfaceMesh>,
    /// A dispenser standing beside the patient.
    pub(super) dispenser: Option<StandingDispenser>,
    /// What the cameras see: the skin, with a dispenser's roll.
    pub(super) view: Arc<SurfaceMesh>,
    /// What the tape to lift sticks to.
    pub(super) substrate: Substrate,
    /// The mechanics of contacts with the skin (a phantom's or a roll's substrate).
    pub(super) tissue: Tissue,
}

impl Surfaces {
    /// The surfaces of `scenario`'s world.
    pub(super) fn of(scenario: &Scenario) -> Result<Self, SimError> {
        let mut anatomy = scenario.site.anatomy(scenario.resolution);
        if let Some(path) = &scenario.mesh {
            anatomy.mesh = load_mesh(path)?;
            anatomy.wound = anatomy.mesh.closest(&anatomy.wound).point;
        }
        // A roll stands on the table under the site's wound and replaces the skin; its
        // outer layer is the one strip, and the middle of its free end the new wound point.
        let roll = match scenario.roll {
            Some(roll) => {
                let arc = roll.arc(anatomy.wound);
                anatomy.mesh =
                    roll.mesh(anatomy.wound, scenario.resolution)
                        .map_err(|e| SimError::Mesh {
                            path: format!("tape roll {roll:?}"),
                            message: e.to_string(),
                        })?;
                anatomy.wound = arc.point(0.0, 0.0);
                Some((roll, arc))
            }
            None => None,
        };
        let skin = Arc::new(anatomy.mesh.clone());
        // A dispenser beside the patient: its roll is a second surface, which the cameras
        // see with the skin (the scanner sees the patient alone).
        let dispenser = match scenario.dispenser {
            Some(d) => Some(d.stand(&anatomy, scenario.resolution)?),
            None => None,
        };
        // The dispenser stands where it would for the usual wound: the station's
        // furniture does not move with the patient's wound.
        let (dx, dy) = scenario.wound_offset_mm;
        if (dx, dy) != (0.0, 0.0) {
            let moved = anatomy.wound + hal::Vec3::new(dx, dy, 0.0) * 1e-3;
            anatomy.wound = anatomy.mesh.closest(&moved).point;
        }
        let view = match &dispenser {
            Some(d) => Arc::new(merge(&skin, &d.mesh)?),
            None => skin.clone(),
        };
        let kind = scenario.substrate_kind();
        let substrate = Substrate::of(kind);
        let mut tissue = scenario.tissue;
        if kind != SubstrateKind::Skin {
            tissue.youngs_modulus_kpa = substrate.youngs_modulus_kpa;
            tissue.friction = substrate.friction;
        }
        Ok(Surfaces {
            anatomy,
            roll,
            skin,
            dispenser,
            view,
            substrate,
            tissue,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anatomy::{Dispenser, Site};

    #[test]
    fn a_wound_offset_moves_the_wound_on_the_skin_and_leaves_the_dispenser_standing() {
        let mut s = Scenario::new(Site::LowerLeg, 0);
        s.dispenser = Some(Dispenser::default());
        let usual = Surfaces::of(&s).unwrap();
        s.wound_offset_mm = (15.0, -10.0);
        let moved = Surfaces::of(&s).unwrap();
        let d = moved.anatomy.wound - usual.anatomy.wound;
        assert!(
            (d.x - 0.015).abs() < 1e-3 && (d.y + 0.010).abs() < 1e-3,
            "moved by {d:?} m"
        );
        let on_skin = moved.skin.closest(&moved.anatomy.wound).distance.abs();
        assert!(on_skin < 1e-6, "{on_skin} m off the skin");
        let axis = |s: &Surfaces| s.dispenser.as_ref().unwrap().arc.axis_point;
        assert_eq!(axis(&moved), axis(&usual), "the dispenser stays put");
        // A roll replaces the skin under the usual wound, and the skin ends somewhere.
        s.roll = Some(crate::anatomy::TapeRoll::new(20.0));
        s.dispenser = None;
        let refused = |s: &Scenario| s.validate("s.ron").unwrap_err().to_string();
        assert!(
            refused(&s).contains("leave out `wound_offset_mm` or `roll`"),
            "{}",
            refused(&s)
        );
        s.roll = None;
        s.wound_offset_mm = (150.0, 0.0);
        assert!(
            refused(&s).contains("wound_offset_mm must be within 100 mm"),
            "{}",
            refused(&s)
        );
    }
}
