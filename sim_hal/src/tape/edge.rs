//! Lifting a tape's end with a nail: the first step of peeling (tape initial detachment).
//!
//! A phenomenological contact model, documented here because no measured model of a
//! nail under a tape edge exists (the paper learns the skill from demonstrations instead).
//! Everything is measured in the tape's own frame ([`EdgeGeometry`], `geometry.rs`): s is
//! the arc length from the end along the tape (negative beyond it), the lateral offset is
//! across the tape, and n is the substrate's local normal — fixed on skin and phantoms
//! (a plane through the end), radial on a roll (the end is a line across the roll's width
//! and the tape runs round it). The same rules hold on both:
//!
//! - **Catch.** The tape's free end is a step of its thickness on the substrate. A nail
//!   sliding on the substrate towards the end (pressing with at least `min_contact`)
//!   meets that step as its s crosses 0 and gets under it; a nail riding on top of the
//!   tape, moving away from the end or off the tape's width catches nothing.
//! - **Peel.** Under the tape the nail is a wedge at angle θ. Pushing it further in
//!   opens the front; by Kendall's inextensible law a front of nail width w needs
//!   F_peel(s) = w·G(s) / (1 − cos θ) to move, which the nail feels as a resistance
//!   against its push into the tape, along the tape (regularised below 1 mm/s like the
//!   contact's friction, and integrated implicitly by the arm; on top of the substrate's
//!   friction μ·F_n from the contact model). The detached length is the furthest the
//!   front has moved from the end: the paper's effective removal length (ERL).
//! - **Slip off.** The tape pulls the wedge up with F_peel(s_f)·sin θ, s_f the front the
//!   nail pushes against (where it is when opening new tape, the lifted length when it is
//!   back under the flap); pressing with less than that, the nail rides up and out (the
//!   catch is lost, the lifted part stays lifted). So too little force loses the edge, and
//!   too much makes friction the main load on the finger, which slows it under compliant
//!   control: there is a force window to regulate.
//! - **Rate.** Pressure-sensitive adhesives are viscoelastic: the energy to open the front
//!   rises with the speed v it is opened at, G(v) = G·(max(v, 0.5 mm/s) / v₀)^n with
//!   v₀ = 5 mm/s and n = 0.25 ([`super::peel::rate_factor`], where the values' sources
//!   are; the peeled dressing uses the same function). Scratching fast needs a firmer press.
//! - **Re-catch.** A nail put down under an already lifted flap catches again.
//!
//! The adhesion energy varies along the tape, G(s) = G₀·exp(σ·z(s) − σ²/2) with z a
//! seeded unit Gaussian field (σ = 0.3, correlation length 2 mm; see [`AdhesionField`]),
//! so the peel force fluctuates along a stroke as real peel traces do; its mean is
//! w·G₀ / (1 − cos θ) ([`TapeEdge::mean_peel_force`]). Where a gauze lies under the tape
//! ([`TapeEdge::with_gauze`]) the tape is stuck to the gauze, not to the skin: G = 0 there,
//! and the gauze comes off with the tape.
//!
//! Parameters (all assumptions of this model unless a source is given): nail edge width
//! w = 3 mm (the RH56's 3D-printed nail cap is a few millimetres wide), wedge angle 45°,
//! minimum contact force 0.2 N (about the F/T noise floor × 4), substrate values G₀, E, μ
//! in [`Substrate`].

use hal::Vec3;
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

use super::adhesion::AdhesionField;
use super::geometry::EdgeGeometry;
#[cfg(test)]
use super::peel::PEEL_RATE_REF;
use super::peel::{kendall_force, rate_factor};

/// What the tape sticks to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SubstrateKind {
    /// Human skin (the out-of-distribution case of the paper's Table I).
    Skin,
    /// A silicone skin phantom (the paper trains on one).
    Phantom,
    /// The tape's own roll: rigid and curved (tape on its release-coated backing).
    Roll,
}

/// Mechanics of a substrate under a tape edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Substrate {
    /// Which one.
    pub kind: SubstrateKind,
    /// Young's modulus, kPa (the contact model's stiffness).
    pub youngs_modulus_kpa: f64,
    /// Friction coefficient of the nail on it.
    pub friction: f64,
    /// Mean adhesion energy G₀ of the tape on it, J/m² (it varies along a tape: `adhesion.rs`).
    pub adhesion_energy: f64,
}

impl Substrate {
    /// Values per substrate.
    ///
    /// - Skin: E = 50 kPa (lower-limb soft tissue 10–100 kPa, Zheng & Mak 1999, as the
    ///   simulator's default tissue), μ = 0.5 (skin on polymer 0.2–0.8, Derler & Gerhardt
    ///   2012), G = 120 J/m² (180° peel of surgical tape on skin ≈ 1.5 N per 25 mm).
    /// - Phantom: E = 100 kPa (silicone phantoms: Ecoflex 00-30 ≈ 70 kPa, Dragon Skin 10
    ///   ≈ 150 kPa, manufacturer data), μ = 0.8 (silicone rubber grips), G = 60 J/m²
    ///   (acrylic adhesives bond about half as well to low-energy silicone: an assumption).
    /// - Roll: E = 5 MPa (wound layers of tape on a core: an assumption), μ = 0.3 (nail
    ///   on the tape's backing), G = 80 J/m² (tape on its release coat unwinds with about
    ///   1 N per 25 mm: an assumption).
    pub fn of(kind: SubstrateKind) -> Self {
        let (e, mu, g) = match kind {
            SubstrateKind::Skin => (50.0, 0.5, 120.0),
            SubstrateKind::Phantom => (100.0, 0.8, 60.0),
            SubstrateKind::Roll => (5000.0, 0.3, 80.0),
        };
        Substrate {
            kind,
            youngs_modulus_kpa: e,
            friction: mu,
            adhesion_energy: g,
        }
    }
}

/// The nail's contact with the substrate in one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NailContact {
    /// Contact point on the substrate, world frame.
    pub point: Vec3,
    /// Normal force the nail presses with, N.
    pub normal_force: f64,
    /// Nail velocity, m/s, world frame.
    pub velocity: Vec3,
}

/// Nail edge width w, m.
const NAIL_WIDTH: f64 = 0.003;
/// Wedge angle θ under the tape, rad (45°).
const WEDGE: f64 = std::f64::consts::FRAC_PI_4;
/// Least normal force that keeps the nail on the substrate, N.
const MIN_CONTACT: f64 = 0.2;
/// The end line is crossed within this much, m (one control step at 0.5 m/s).
const CROSSING: f64 = 0.0005;
/// Moving back out by more than this drops the catch, m.
const BACK_OUT: f64 = 0.0005;
/// A step longer than this along the tape is no sliding nail (1 m/s at 1 kHz is ten times
/// the fastest stroke) but a new contact, or s wrapping round a roll, m.
const JUMP: f64 = 0.01;
/// Below this push the front's resistance is viscous instead of constant, m/s.
const PEEL_REGULARISATION: f64 = 0.001;

/// Force the peel front needs to move with adhesion energy `g`, N: F = w·G / (1 − cos θ)
/// (Kendall's law of an inextensible film, E·h → ∞).
fn peel_force(g: f64) -> f64 {
    kendall_force(g, f64::INFINITY, NAIL_WIDTH, WEDGE)
}

/// A tape end that a nail can lift.
#[derive(Clone, Debug, PartialEq)]
pub struct TapeEdge {
    geometry: EdgeGeometry,
    half_width: f64,
    length: f64,
    substrate: Substrate,
    adhesion: AdhesionField,
    /// Where a gauze lies under the tape, from and to s, m (no adhesion there).
    gauze: Option<(f64, f64)>,
    lifted: f64,
    caught: bool,
    last: Option<f64>,
    /// The front's resistance as a damping matrix, N·s/m, for the arm's implicit step.
    damping: Matrix3<f64>,
}

impl TapeEdge {
    /// The end of a strip lying as `geometry` says, `half_width` wide to each side of its
    /// centre line and `length` long (at most the geometry's [`EdgeGeometry::reach`]), on
    /// `substrate`, its adhesion energy along it `adhesion`.
    pub fn new(
        geometry: EdgeGeometry,
        half_width: f64,
        length: f64,
        substrate: Substrate,
        adhesion: AdhesionField,
    ) -> Self {
        TapeEdge {
            geometry,
            half_width,
            length: length.min(geometry.reach()),
            substrate,
            adhesion,
            gauze: None,
            lifted: 0.0,
            caught: false,
            last: None,
            damping: Matrix3::zeros(),
        }
    }

    /// The same end with a gauze under the tape from `from` to `to` along it (m from the
    /// end): the tape is stuck to the gauze, which is not stuck to the skin, so nothing
    /// holds the tape there (G = 0) and the gauze comes off with it.
    pub fn with_gauze(mut self, from: f64, to: f64) -> Self {
        self.gauze = Some((from.min(to), from.max(to)));
        self
    }

    /// Where the gauze lies along the tape, from and to s (m from the end); `None` without.
    pub fn gauze(&self) -> Option<(f64, f64)> {
        self.gauze
    }

    /// The adhesion energy holding the tape at `s` (m from the end), J/m²: the field's G(s),
    /// or 0 over the gauze.
    pub fn adhesion_at(&self, s: f64) -> f64 {
        match self.gauze {
            Some((a, b)) if (a..b).contains(&s) => 0.0,
            _ => self.adhesion.at(s),
        }
    }

    /// Detached length from the end, m (the ERL).
    pub fn lifted(&self) -> f64 {
        self.lifted
    }

    /// Detach the tape from the end up to `s` (m), no further than its length; the front
    /// never moves back.
    pub(crate) fn detach_to(&mut self, s: f64) {
        self.lifted = self.lifted.max(s.min(self.length));
    }

    /// Whether the nail is under the tape now.
    pub fn caught(&self) -> bool {
        self.caught
    }

    /// The substrate.
    pub fn substrate(&self) -> &Substrate {
        &self.substrate
    }

    /// Where the tape lies.
    pub fn geometry(&self) -> &EdgeGeometry {
        &self.geometry
    }

    /// The adhesion energy along the tape.
    pub fn adhesion(&self) -> &AdhesionField {
        &self.adhesion
    }

    /// The true middle of the end line, world frame.
    pub fn end(&self) -> Vec3 {
        self.geometry.point(0.0, 0.0)
    }

    /// The true unit direction into the tape at the end, along the substrate.
    pub fn inward(&self) -> Vec3 {
        self.geometry.local(&self.end()).inward
    }

    /// The substrate's true outward unit normal at the end.
    pub fn normal(&self) -> Vec3 {
        self.geometry.local(&self.end()).normal
    }

    /// The substrate point `s` along the tape from the end (negative: beyond it) and
    /// `lateral` from its centre line, world frame.
    pub fn point_at(&self, s: f64, lateral: f64) -> Vec3 {
        self.geometry.point(s, lateral)
    }

    /// Half the tape's width, m.
    pub fn half_width(&self) -> f64 {
        self.half_width
    }

    /// Length of tape the nail can lift, m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Force the peel front needs to move at `s` from the end, N: F = w·G(s) / (1 − cos θ).
    pub fn peel_force_at(&self, s: f64) -> f64 {
        peel_force(self.adhesion_at(s))
    }

    /// The peel force with the mean adhesion energy G₀, N.
    pub fn mean_peel_force(&self) -> f64 {
        peel_force(self.adhesion.mean())
    }

    /// One step with the nail's contact (`None`: the nail is off the substrate). Returns
    /// the force the tape puts on the nail, N, world frame.
    pub fn step(&mut self, nail: Option<NailContact>) -> Vec3 {
        self.damping = Matrix3::zeros();
        let Some(c) = nail.filter(|c| c.normal_force >= MIN_CONTACT) else {
            self.caught = false;
            self.last = None;
            return Vec3::zeros();
        };
        let here = self.geometry.local(&c.point);
        let s = here.s;
        let on_tape = here.lateral.abs() <= self.half_width && s <= self.length;
        let last = self.last.replace(s);
        let Some(before) = last else {
            return Vec3::zeros();
        };
        let ds = s - before;
        if ds.abs() > JUMP {
            self.caught = false;
            return Vec3::zeros();
        }
        // The front the nail pushes against: where it is when it opens new tape, the
        // lifted length when it is back under the flap.
        let n = here.normal;
        let v = c.velocity - n * c.velocity.dot(&n);
        let rate = rate_factor(v.norm());
        let peel = self.peel_force_at(s.max(self.lifted)) * rate;
        if !self.caught {
            // Over the end line from the bare side, or in under a lifted flap.
            let crossing = before < 0.0 && s >= 0.0 && s <= CROSSING + ds.max(0.0);
            let under_flap = self.lifted > 0.0 && s >= 0.0 && s <= self.lifted;
            self.caught = on_tape && ds > 0.0 && (crossing || under_flap);
        } else if !on_tape || ds < -BACK_OUT || c.normal_force < peel * WEDGE.sin() {
            self.caught = false;
        }
        if !(self.caught && ds > 0.0 && s > self.lifted) {
            return Vec3::zeros();
        }
        self.lifted = s.min(self.length);
        // The front resists the nail's push into the tape, along the tape: a regularised
        // Coulomb law like the contact's friction, b = F_peel / max(v·u, 1 mm/s) along u,
        // which the arm integrates implicitly (an explicit force flipping with the
        // velocity's direction would oscillate once the nail nearly stops).
        let u = here.inward;
        let push = c.velocity.dot(&u);
        let b = peel / push.max(PEEL_REGULARISATION);
        self.damping = u * u.transpose() * b;
        -u * (b * push.max(0.0))
    }

    /// The front's resistance as damping for the arm's next step, N·s/m (zero when the
    /// nail is not opening it).
    pub fn damping(&self) -> Matrix3<f64> {
        self.damping
    }
}

#[cfg(test)]
mod tests {
    use super::super::geometry::RollArc;
    use super::*;

    /// An end at the origin, the tape along +x on the plane z = 0, its adhesion uniform.
    fn edge(kind: SubstrateKind) -> TapeEdge {
        let substrate = Substrate::of(kind);
        TapeEdge::new(
            EdgeGeometry::Flat {
                end: Vec3::zeros(),
                inward: Vec3::x(),
                normal: Vec3::z(),
            },
            0.0125,
            0.1,
            substrate,
            AdhesionField::uniform(substrate.adhesion_energy),
        )
    }

    /// Slide the nail along x from `from` to `to` (m) at 10 mm/s with `force` N, 1 ms steps.
    /// Slide the nail along x at the reference peel rate.
    fn stroke(e: &mut TapeEdge, from: f64, to: f64, force: f64, y: f64) -> Vec<Vec3> {
        stroke_at(e, from, to, force, y, PEEL_RATE_REF)
    }

    fn stroke_at(
        e: &mut TapeEdge,
        from: f64,
        to: f64,
        force: f64,
        y: f64,
        speed: f64,
    ) -> Vec<Vec3> {
        let v = speed * (to - from).signum();
        let n = ((to - from).abs() / 0.00001) as usize;
        (0..=n)
            .map(|i| {
                let x = from + (to - from) * i as f64 / n as f64;
                e.step(Some(NailContact {
                    point: Vec3::new(x, y, 0.0),
                    normal_force: force,
                    velocity: Vec3::new(v, 0.0, 0.0),
                }))
            })
            .collect()
    }

    #[test]
    fn opening_the_front_faster_takes_more_force_and_a_marginal_press_then_slips() {
        let mut slow = edge(SubstrateKind::Skin);
        let f_slow = stroke_at(&mut slow, -0.005, 0.01, 2.0, 0.0, 0.001);
        let mut fast = edge(SubstrateKind::Skin);
        let f_fast = stroke_at(&mut fast, -0.005, 0.01, 2.0, 0.0, 0.02);
        let peak = |f: &[Vec3]| f.iter().map(|f| -f.x).fold(0.0, f64::max);
        // (20 / 1)^0.25 = 2.11 times the resistance.
        let ratio = peak(&f_fast) / peak(&f_slow);
        assert!((ratio - 20f64.powf(0.25)).abs() < 1e-6, "{ratio}");
        // 1.2 N holds the nail down at 1 mm/s (needs 0.87·(1/5)^0.25 = 0.58 N) but not at
        // 20 mm/s (0.87·4^0.25 = 1.23 N).
        let mut e = edge(SubstrateKind::Skin);
        stroke_at(&mut e, -0.005, 0.01, 1.2, 0.0, 0.001);
        assert!((e.lifted() - 0.01).abs() < 1e-5, "{}", e.lifted());
        let mut e = edge(SubstrateKind::Skin);
        stroke_at(&mut e, -0.005, 0.01, 1.2, 0.0, 0.02);
        assert!(e.lifted() < 0.001, "{}", e.lifted());
    }

    #[test]
    fn a_nail_sliding_in_over_the_end_lifts_the_tape_as_far_as_it_goes() {
        let mut e = edge(SubstrateKind::Skin);
        let forces = stroke(&mut e, -0.005, 0.012, 2.0, 0.0);
        assert!((e.lifted() - 0.012).abs() < 1e-5, "ERL {}", e.lifted());
        // While peeling the nail feels F = w·G/(1 − cos 45°) = 1.23 N against its motion.
        let peak = forces.iter().map(|f| -f.x).fold(0.0, f64::max);
        assert!(
            (peak - e.mean_peel_force()).abs() < 1e-12 && (peak - 1.229).abs() < 0.01,
            "{peak}"
        );
    }

    #[test]
    fn from_the_tape_side_off_its_width_or_without_pressing_nothing_lifts() {
        let mut e = edge(SubstrateKind::Skin);
        stroke(&mut e, 0.02, 0.005, 2.0, 0.0);
        assert_eq!(e.lifted(), 0.0, "moving outward rides over the tape");
        let mut e = edge(SubstrateKind::Skin);
        stroke(&mut e, -0.005, 0.01, 2.0, 0.02);
        assert_eq!(e.lifted(), 0.0, "beside the tape");
        let mut e = edge(SubstrateKind::Skin);
        stroke(&mut e, -0.005, 0.01, 0.1, 0.0);
        assert_eq!(e.lifted(), 0.0, "too light to stay on the substrate");
    }

    #[test]
    fn pressing_less_than_the_tape_pulls_up_slips_off_and_a_second_stroke_goes_further() {
        let mut e = edge(SubstrateKind::Skin);
        // Below F_peel·sin 45° ≈ 0.87 N the nail rides up out of the edge at once.
        stroke(&mut e, -0.005, 0.01, 0.5, 0.0);
        assert!(e.lifted() < 0.0002, "{}", e.lifted());
        let mut e = edge(SubstrateKind::Skin);
        stroke(&mut e, -0.005, 0.006, 1.5, 0.0);
        e.step(None);
        assert!((e.lifted() - 0.006).abs() < 1e-5);
        // Put down again under the flap and pushed on: the front moves on from 6 mm.
        stroke(&mut e, 0.002, 0.015, 1.5, 0.0);
        assert!((e.lifted() - 0.015).abs() < 1e-5, "{}", e.lifted());
    }

    #[test]
    fn substrates_differ_in_what_it_takes() {
        let f = |k| edge(k).mean_peel_force();
        assert!(
            f(SubstrateKind::Phantom) < f(SubstrateKind::Roll)
                && f(SubstrateKind::Roll) < f(SubstrateKind::Skin)
        );
        let (skin, roll) = (
            Substrate::of(SubstrateKind::Skin),
            Substrate::of(SubstrateKind::Roll),
        );
        assert!(
            roll.youngs_modulus_kpa > 50.0 * skin.youngs_modulus_kpa,
            "the roll is rigid"
        );
    }

    /// A 20 mm roll along y, its end 20° past the top towards +x, the tape running back
    /// over the top; 25 mm wide.
    fn roll_edge(adhesion: AdhesionField) -> TapeEdge {
        let arc = RollArc {
            axis_point: Vec3::new(0.0, 0.0, 0.02),
            axis: Vec3::y(),
            zero: Vec3::z(),
            radius: 0.02,
            end_angle: 20f64.to_radians(),
            winding: -1.0,
        };
        TapeEdge::new(
            EdgeGeometry::Arc(arc),
            0.0125,
            1.0,
            Substrate::of(SubstrateKind::Roll),
            adhesion,
        )
    }

    /// Slide the nail round the roll from arc length `from` to `to` (m) at 5 mm/s, at
    /// `lateral` along the axis, with `force` N; returns (s, force on the nail) per step.
    fn round(e: &mut TapeEdge, from: f64, to: f64, lateral: f64, force: f64) -> Vec<(f64, Vec3)> {
        let g = *e.geometry();
        let n = ((to - from).abs() / 0.00001) as usize;
        (0..=n)
            .map(|i| {
                let s = from + (to - from) * i as f64 / n as f64;
                let p = g.point(s, lateral);
                let v = g.local(&p).inward * PEEL_RATE_REF * (to - from).signum();
                let f = e.step(Some(NailContact {
                    point: p,
                    normal_force: force,
                    velocity: v,
                }));
                (s, f)
            })
            .collect()
    }

    #[test]
    fn round_a_roll_the_nail_lifts_the_tape_by_the_arc_it_travels() {
        let mut e = roll_edge(AdhesionField::uniform(80.0));
        assert!(
            e.length() <= std::f64::consts::PI * 0.02 + 1e-12,
            "half a turn at most"
        );
        let steps = round(&mut e, -0.005, 0.012, 0.0, 2.0);
        // 12 mm of arc, not the 11.8 mm chord of the 34° it spans.
        assert!((e.lifted() - 0.012).abs() < 1e-5, "ERL {}", e.lifted());
        assert!(e.caught());
        // The front resists along the roll's tangent, against the nail's motion.
        let g = *e.geometry();
        for (s, f) in steps.iter().filter(|(s, _)| *s > 0.001) {
            let l = g.local(&g.point(*s, 0.0));
            assert!(f.dot(&l.normal).abs() < 1e-9, "radial part at {s}: {f:?}");
            assert!(
                (f.dot(&l.inward) + e.mean_peel_force()).abs() < 1e-9,
                "{f:?}"
            );
        }
        // The true end and its frame, for an evaluation's alignment error.
        let t = 20f64.to_radians();
        assert!((e.end() - Vec3::new(0.02 * t.sin(), 0.0, 0.02 + 0.02 * t.cos())).norm() < 1e-12);
        assert!((e.normal() - Vec3::new(t.sin(), 0.0, t.cos())).norm() < 1e-12);
        assert!((e.inward() - Vec3::new(-t.cos(), 0.0, t.sin())).norm() < 1e-12);
    }

    #[test]
    fn round_a_roll_off_its_width_or_from_the_tape_side_nothing_lifts() {
        let mut e = roll_edge(AdhesionField::uniform(80.0));
        round(&mut e, -0.005, 0.012, 0.015, 2.0);
        assert_eq!(e.lifted(), 0.0, "beside the tape");
        let mut e = roll_edge(AdhesionField::uniform(80.0));
        round(&mut e, 0.02, 0.002, 0.0, 2.0);
        assert_eq!(e.lifted(), 0.0, "coming from the tape side");
        let mut e = roll_edge(AdhesionField::uniform(80.0));
        round(&mut e, -0.005, 0.012, 0.01, 2.0);
        assert!(
            (e.lifted() - 0.012).abs() < 1e-5,
            "near the side, still on it"
        );
    }

    #[test]
    fn the_peel_force_follows_the_adhesion_along_the_tape() {
        let g0 = Substrate::of(SubstrateKind::Skin).adhesion_energy;
        let mut e = edge(SubstrateKind::Skin);
        e.adhesion = AdhesionField::seeded(g0, 0.1, 21);
        let forces = stroke(&mut e, -0.005, 0.04, 4.0, 0.0);
        assert!((e.lifted() - 0.04).abs() < 1e-5, "ERL {}", e.lifted());
        let mut felt = Vec::new();
        for (i, f) in forces.iter().enumerate() {
            let x = -0.005 + 0.045 * i as f64 / (forces.len() - 1) as f64;
            if f.x != 0.0 {
                assert!((-f.x - e.peel_force_at(x)).abs() < 1e-9, "at {x}");
                felt.push(-f.x);
            }
        }
        let (lo, hi) = felt
            .iter()
            .fold((f64::MAX, 0.0f64), |(a, b), f| (a.min(*f), b.max(*f)));
        assert!(hi / lo > 1.3, "40 mm of tape should vary: {lo}–{hi} N");
        assert!((e.mean_peel_force() - 1.229).abs() < 0.01);
    }

    #[test]
    fn the_nail_slips_off_where_the_local_adhesion_outpulls_its_press() {
        let g0 = Substrate::of(SubstrateKind::Skin).adhesion_energy;
        let press = peel_force(g0) * WEDGE.sin();
        let pull = |e: &TapeEdge, s: f64| e.peel_force_at(s) * WEDGE.sin();
        // A tape whose first millimetre holds less than its mean, so the nail gets in.
        let mut e = (0..100)
            .map(|seed| {
                let mut e = edge(SubstrateKind::Skin);
                e.adhesion = AdhesionField::seeded(g0, 0.1, seed);
                e
            })
            .find(|e| (0..=100).all(|i| pull(e, i as f64 * 1e-5) < 0.95 * press))
            .expect("some seed starts weak");
        stroke(&mut e, -0.005, 0.05, press, 0.0);
        let erl = e.lifted();
        assert!(erl > 0.001 && erl < 0.05, "ERL {erl}");
        assert!(!e.caught());
        // It got as far as the first place that pulls harder than it presses.
        let next = (0..=15)
            .map(|i| pull(&e, erl + i as f64 * 1e-6))
            .fold(0.0, f64::max);
        assert!(next >= press, "slipped at {erl} where it held");
        let before = ((erl - 2e-5) / 1e-5) as usize;
        assert!((0..before).all(|i| pull(&e, i as f64 * 1e-5) < press));
    }
}
