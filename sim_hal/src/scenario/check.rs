//! Values of a scenario that parse but cannot happen, each reported with the field to
//! point at.

use super::setting::Scenario;
use crate::anatomy::TapeRoll;
use crate::tape::SubstrateKind;

/// How far a scenario may move the wound from its site's usual place, mm: the sites'
/// skins reach about 100 mm from it on every side (`anatomy/`).
pub const MAX_WOUND_OFFSET_MM: f64 = 100.0;

impl Scenario {
    /// Values that parse but make no physical sense: (field to point at, message).
    pub(super) fn check(&self) -> Result<(), (&'static str, String)> {
        let t = &self.tissue;
        let positive = [("tissue.youngs_modulus_kpa", t.youngs_modulus_kpa)];
        let non_negative = [
            ("tissue.damping", t.damping),
            ("tissue.friction", t.friction),
            ("noise.ft_force_n", self.noise.ft_force_n),
            ("noise.ft_torque_nm", self.noise.ft_torque_nm),
            ("noise.scan_mm", self.noise.scan_mm),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err((name, format!("{name} must be a positive number, found {v}")));
            }
        }
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err((name, format!("{name} must be a number ≥ 0, found {v}")));
            }
        }
        if !(0.0..0.5).contains(&t.poisson) {
            return Err((
                "tissue.poisson",
                format!("tissue.poisson must be in [0, 0.5), found {}", t.poisson),
            ));
        }
        let (x, y) = self.wound_offset_mm;
        if !(x.is_finite() && y.is_finite() && x.hypot(y) <= MAX_WOUND_OFFSET_MM) {
            return Err((
                "wound_offset_mm",
                format!(
                    "wound_offset_mm must be within {MAX_WOUND_OFFSET_MM} mm of the site's usual wound, found ({x}, {y})"
                ),
            ));
        }
        if self.roll.is_some() && (x, y) != (0.0, 0.0) {
            return Err((
                "wound_offset_mm",
                "a roll replaces the skin and stands under the usual wound: leave out `wound_offset_mm` or `roll`".into(),
            ));
        }
        for tape in &self.tapes {
            // Bounds a strip on a body part can have: found by fuzzing, a NaN offset or a
            // kilometre of tape broke the world's construction.
            let ok = (1.0..=2000.0).contains(&tape.length_mm)
                && (1.0..=200.0).contains(&tape.width_mm)
                && tape.along_mm.abs() <= 1000.0
                && tape.across_mm.abs() <= 1000.0
                && tape.angle_deg.abs() <= 360.0;
            if !ok {
                return Err((
                    "tapes",
                    format!(
                        "tape {tape:?}: length_mm must be 1–2000, width_mm 1–200, along_mm and \
                         across_mm within ±1000, angle_deg within ±360"
                    ),
                ));
            }
        }
        self.check_gauze()?;
        if let Some(h) = &self.held_tape
            && !(h.length_mm.is_finite()
                && h.width_mm.is_finite()
                && (20.0..=600.0).contains(&h.length_mm)
                && h.width_mm > 0.0)
        {
            return Err((
                "held_tape",
                format!("held_tape {h:?}: length_mm must be 20–600 and width_mm positive"),
            ));
        }
        if let Some(g) = &self.held_gauze {
            if !(g.size_mm.is_finite() && (5.0..=200.0).contains(&g.size_mm)) {
                return Err((
                    "held_gauze.size_mm",
                    format!("held_gauze.size_mm must be 5–200 mm, found {}", g.size_mm),
                ));
            }
            if self.held_tape.is_some() {
                return Err((
                    "held_gauze",
                    "the gripper holds one thing: leave out `held_tape` or `held_gauze`".into(),
                ));
            }
        }
        self.check_roll()?;
        for f in &self.faults {
            f.check().map_err(|m| ("faults", m))?;
        }
        Ok(())
    }
}

impl Scenario {
    /// The gauze's size and that it lies under the first strip, between its ends.
    fn check_gauze(&self) -> Result<(), (&'static str, String)> {
        let Some(g) = &self.gauze else {
            return Ok(());
        };
        if !(g.length_mm.is_finite() && g.length_mm > 0.0) {
            return Err((
                "gauze.length_mm",
                format!(
                    "gauze.length_mm must be a positive length, found {}",
                    g.length_mm
                ),
            ));
        }
        if let Some(c) = g.centre_mm
            && !c.is_finite()
        {
            return Err((
                "gauze.centre_mm",
                format!("gauze.centre_mm must be a number, found {c}"),
            ));
        }
        let Some(tape) = self.tapes.first() else {
            return Err((
                "gauze",
                "a gauze lies under the first strip of `tapes`: add one (a roll has none)".into(),
            ));
        };
        let (from, to) = g.span_mm(tape.length_mm);
        if from < 0.0 || to > tape.length_mm {
            let field = if g.centre_mm.is_some() {
                "gauze.centre_mm"
            } else {
                "gauze.length_mm"
            };
            return Err((
                field,
                format!(
                    "the gauze must lie under the tape: it runs {from}–{to} mm from the tape's \
                     free end, the tape is {} mm long",
                    tape.length_mm
                ),
            ));
        }
        Ok(())
    }

    /// A dispenser standing on the procedural skin is refused where it is written (a
    /// scanned `mesh` is only read when the world is built, which checks it then).
    pub(super) fn check_dispenser_clearance(&self) -> Result<(), (&'static str, String)> {
        match (&self.dispenser, &self.mesh) {
            (Some(d), None) => {
                let anatomy = self.site.anatomy(self.resolution);
                match d.too_close(&anatomy, self.resolution) {
                    Some(message) => Err(("dispenser.at_mm", message)),
                    None => Ok(()),
                }
            }
            _ => Ok(()),
        }
    }

    /// The roll's sizes and what cannot go with a roll.
    pub(crate) fn check_roll(&self) -> Result<(), (&'static str, String)> {
        if let Some(d) = &self.dispenser {
            check_roll_sizes(&d.roll, RollFields::DISPENSER)?;
            let (x, y) = d.at_mm;
            if !(x.is_finite() && y.is_finite() && x.hypot(y) <= 1000.0) {
                return Err((
                    "dispenser.at_mm",
                    format!(
                        "dispenser.at_mm must be within 1000 mm of the wound, found ({x}, {y})"
                    ),
                ));
            }
            if self.roll.is_some() {
                return Err((
                    "dispenser",
                    "a dispenser stands beside the skin, a roll replaces it: leave out `roll` or `dispenser`".into(),
                ));
            }
        }
        let Some(roll) = &self.roll else {
            if self.substrate == SubstrateKind::Roll {
                return Err((
                    "substrate",
                    "substrate: Roll needs a roll to be the substrate's geometry, e.g. \
                     `roll: Some((radius_mm: 20.0))`"
                        .into(),
                ));
            }
            return Ok(());
        };
        check_roll_sizes(roll, RollFields::ROLL)?;
        if self.substrate == SubstrateKind::Phantom {
            return Err((
                "substrate",
                "a roll is its own substrate: leave `substrate` out or make it Roll".into(),
            ));
        }
        if !self.tapes.is_empty() {
            return Err((
                "tapes",
                "with a roll its outer layer is the only strip: leave `tapes` empty".into(),
            ));
        }
        if self.mesh.is_some() {
            return Err((
                "mesh",
                "a roll replaces the skin's surface: leave `mesh` out".into(),
            ));
        }
        Ok(())
    }
}

/// The field names a roll's sizes are reported under, in `roll` or in `dispenser.roll`.
struct RollFields {
    radius: &'static str,
    width: &'static str,
    blade: &'static str,
    free_arc: &'static str,
}

impl RollFields {
    const ROLL: RollFields = RollFields {
        radius: "roll.radius_mm",
        width: "roll.width_mm",
        blade: "roll.blade_mm",
        free_arc: "roll.free_arc_mm",
    };
    const DISPENSER: RollFields = RollFields {
        radius: "dispenser.radius_mm",
        width: "dispenser.width_mm",
        blade: "dispenser.blade_mm",
        free_arc: "dispenser.free_arc_mm",
    };
}

/// A roll's sizes: radius and width 5–100 mm, blade 5–200 mm, a positive labelled arc.
fn check_roll_sizes(roll: &TapeRoll, f: RollFields) -> Result<(), (&'static str, String)> {
    let sizes = [
        (f.radius, roll.radius_mm, 5.0, 100.0),
        (f.width, roll.width_mm, 5.0, 100.0),
        (f.blade, roll.blade_mm, 5.0, 200.0),
    ];
    for (name, v, lo, hi) in sizes {
        if !(v.is_finite() && (lo..=hi).contains(&v)) {
            return Err((name, format!("{name} must be {lo}–{hi} mm, found {v}")));
        }
    }
    if !(roll.free_arc_mm.is_finite() && roll.free_arc_mm > 0.0) {
        return Err((
            f.free_arc,
            format!(
                "{} must be a positive length, found {}",
                f.free_arc, roll.free_arc_mm
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::anatomy::{Site, TapeRoll};
    use crate::scenario::{Gauze, GauzePad, Scenario};
    use crate::tape::SubstrateKind;

    #[test]
    fn a_roll_parses_with_its_defaults_and_implies_the_roll_substrate() {
        let s = Scenario::parse(
            "s.ron",
            "Scenario(site: LowerLeg, roll: Some((radius_mm: 20.0)))",
        )
        .unwrap();
        let roll = s.roll.unwrap();
        assert_eq!(
            (roll.radius_mm, roll.width_mm, roll.free_arc_mm),
            (20.0, 25.0, 60.0)
        );
        assert_eq!(s.substrate, SubstrateKind::Roll);
        let s = Scenario::parse(
            "s.ron",
            "Scenario(site: Hip, substrate: Roll, roll: Some((radius_mm: 25.0, width_mm: 12.5, free_arc_mm: 40.0)))",
        )
        .unwrap();
        assert_eq!(
            s.roll,
            Some(TapeRoll {
                radius_mm: 25.0,
                width_mm: 12.5,
                free_arc_mm: 40.0,
                blade_mm: 30.0,
            })
        );
        let mut code = Scenario::new(Site::LowerLeg, 1);
        code.roll = Some(TapeRoll::new(20.0));
        assert_eq!(
            code.substrate_kind(),
            SubstrateKind::Roll,
            "built in code too"
        );
        assert_eq!(Scenario::roll(Site::Hip, 25.0, 2).validate("code"), Ok(()));
    }

    #[test]
    fn a_gauze_parses_with_its_defaults_and_must_lie_under_the_tape() {
        let tape = "tapes: [(length_mm: 120.0, width_mm: 25.0)]";
        let s = Scenario::parse(
            "s.ron",
            &format!("Scenario(site: LowerLeg, {tape}, gauze: Some(()))"),
        )
        .unwrap();
        let g = s.gauze.unwrap();
        assert_eq!((g.length_mm, g.centre_mm), (50.0, None));
        assert_eq!(g.span_mm(120.0), (35.0, 85.0), "the tape's middle");
        let s = Scenario::parse(
            "s.ron",
            &format!("Scenario(site: LowerLeg, {tape}, gauze: Some((length_mm: 30.0, centre_mm: Some(20.0))))"),
        )
        .unwrap();
        assert_eq!(s.gauze.unwrap().span_mm(120.0), (5.0, 35.0));
        assert_eq!(Scenario::new(Site::Hip, 0).gauze, None, "none by default");
        let e = error(&format!(
            "Scenario(site: LowerLeg, {tape},\n  gauze: Some((length_mm: -5.0)))"
        ));
        assert!(
            e.starts_with("s.ron:2:16: gauze.length_mm must be a positive length"),
            "{e}"
        );
        let e = error(&format!(
            "Scenario(site: LowerLeg, {tape},\n  gauze: Some((centre_mm: Some(10.0))))"
        ));
        assert!(
            e.starts_with("s.ron:2:16: the gauze must lie under the tape: it runs -15–35 mm"),
            "{e}"
        );
        let e = error(&format!(
            "Scenario(site: LowerLeg, {tape}, gauze: Some((length_mm: 130.0)))"
        ));
        assert!(e.contains("the gauze must lie under the tape"), "{e}");
        let e = error("Scenario(site: LowerLeg,\n gauze: Some(()))");
        assert!(
            e.starts_with("s.ron:2:2: a gauze lies under the first strip"),
            "{e}"
        );
        let e = error(&format!(
            "Scenario(site: LowerLeg, {tape}, gauze: Some((width_mm: 3.0)))"
        ));
        assert!(e.contains("width_mm"), "unknown fields are refused: {e}");
        let mut code = Scenario::new(Site::LowerLeg, 0);
        code.gauze = Some(Gauze::default());
        assert!(
            code.validate("code")
                .unwrap_err()
                .to_string()
                .contains("a gauze lies under")
        );
    }

    #[test]
    fn a_held_gauze_parses_with_its_default_size_and_errors_are_located() {
        let s = Scenario::parse("s.ron", "Scenario(site: LowerLeg, held_gauze: Some(()))").unwrap();
        assert_eq!(s.held_gauze, Some(GauzePad { size_mm: 50.0 }));
        assert_eq!(
            Scenario::new(Site::Hip, 0).held_gauze,
            None,
            "none by default"
        );
        let e = error("Scenario(site: LowerLeg,\n  held_gauze: Some((size_mm: 1.0)))");
        assert!(
            e.starts_with("s.ron:2:21: held_gauze.size_mm must be 5–200 mm"),
            "{e}"
        );
        let e = error(
            "Scenario(site: LowerLeg, held_tape: Some((length_mm: 150.0)),\n held_gauze: Some(()))",
        );
        assert!(
            e.starts_with("s.ron:2:2: the gripper holds one thing"),
            "{e}"
        );
        let e = error("Scenario(site: LowerLeg, held_gauze: Some((side_mm: 40.0)))");
        assert!(e.contains("side_mm"), "unknown fields are refused: {e}");
    }

    /// The error's text for a scenario, which must not parse.
    fn error(text: &str) -> String {
        Scenario::parse("s.ron", text).unwrap_err().to_string()
    }

    #[test]
    fn roll_errors_are_located_at_the_field_at_fault() {
        let e = error("Scenario(\n  site: LowerLeg,\n  substrate: Roll,\n)");
        assert!(
            e.starts_with("s.ron:3:3: substrate: Roll needs a roll"),
            "{e}"
        );
        let e = error("Scenario(site: LowerLeg,\n roll: Some((radius_mm: 2.0)))");
        assert!(
            e.starts_with("s.ron:2:14: roll.radius_mm must be 5–100 mm, found 2"),
            "{e}"
        );
        let e = error("Scenario(site: LowerLeg, roll: Some((radius_mm: 20.0,\n width_mm: 0.0)))");
        assert!(
            e.starts_with("s.ron:2:2: roll.width_mm must be 5–100 mm"),
            "{e}"
        );
        let e = error("Scenario(site: LowerLeg, roll: Some((radius_mm: 20.0, free_arc_mm: -1.0)))");
        assert!(
            e.contains("roll.free_arc_mm must be a positive length"),
            "{e}"
        );
        let e = error("Scenario(site: LowerLeg, roll: Some((radius_mm: 20.0, radius: 3.0)))");
        assert!(e.contains("radius"), "unknown fields are refused: {e}");
        let e = error("Scenario(site: LowerLeg, roll: Some((width_mm: 20.0)))");
        assert!(e.contains("radius_mm"), "the radius is required: {e}");
        let e = error(
            "Scenario(site: LowerLeg, roll: Some((radius_mm: 20.0)),\n  tapes: [(length_mm: 60.0, width_mm: 25.0)])",
        );
        assert!(
            e.starts_with("s.ron:2:3: with a roll its outer layer is the only strip"),
            "{e}"
        );
        let e =
            error("Scenario(site: LowerLeg, roll: Some((radius_mm: 20.0)), substrate: Phantom)");
        assert!(e.contains("a roll is its own substrate"), "{e}");
        let e =
            error("Scenario(site: LowerLeg, roll: Some((radius_mm: 20.0)), mesh: Some(\"a.obj\"))");
        assert!(e.contains("a roll replaces the skin"), "{e}");
        let mut code = Scenario::new(Site::LowerLeg, 0);
        code.substrate = SubstrateKind::Roll;
        let e = code.validate("code").unwrap_err().to_string();
        assert!(
            e.starts_with("code:1:1: substrate: Roll needs a roll"),
            "{e}"
        );
    }
}
