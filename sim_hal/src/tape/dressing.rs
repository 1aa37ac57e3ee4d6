//! Peeling a dressing off the skin by the end a nail has lifted (`edge.rs`): the hand
//! pinches the flap and pulls, and the front moves on by Kendall's law (`peel.rs`).
//!
//! The dressing is the first strip on the skin (or phantom) and the gauze under it. Its
//! tape lies on the plane of its end ([`super::EdgeGeometry::Flat`], as for the nail; on
//! the lower leg that plane departs from the true skin by about 2 mm over 120 mm); s is
//! the arc length from the free end, and the detached length s_f (the front's distance
//! from the end) is the edge's [`TapeEdge::lifted`] length: the nail and the hand move
//! the same front, which never moves back.
//!
//! - **Grasp.** The flap is the detached part of the tape's centre line, s ∈ [0, s_f],
//!   taken to lie on the substrate raised by [`FLAP_RAISE`] = 1 mm along its normal (a
//!   flap a nail has lifted stands about the nail cap's thickness proud of the skin: an
//!   assumption). When thumb and index close, the hand holds the flap if the pinch point
//!   (the index pad: `Hand::fingertip(Index)` moved the pad radius along its z, the point
//!   a held strip's end is gripped at too) is within [`GRASP_REACH`] = 4 mm of the flap (a
//!   ribbon as wide as the tape, so anywhere across its width) and the flap is at least [`MIN_FLAP`] = 5 mm long (shorter, there is nothing to get
//!   the pads on); otherwise the fingers close on nothing.
//! - **Flap.** The held flap runs straight from the front point P(s_f) to the pinch point
//!   g. Its free length is L = s_f − s_g, s_g the material point the pinch holds: the
//!   pinch takes the flap up as it lies, L = max(|g − P(s_f)|, 1 mm) at the grasp (neither
//!   stretched nor slack, so a grasp never jerks the front), and s_g stays fixed while the
//!   front moves on and L grows. Held by its very end (s_g = 0) L is the detached length.
//!   The flap is taut when |g − P| ≥ L and pulls with T = E·A·(|g − P| − L)/L, with
//!   E·A = E·h·b ([`super::TapeMaterial::membrane_stiffness`]: E·h = 10 kN/m, Micropore).
//! - **Angle.** The flap leaves the front along d = (g − P)/|g − P|; with u the direction
//!   into the stuck tape at the front, the peel angle is θ = acos(−d·u)
//!   ([`super::peel::peel_angle`]: 180° pulled back over the tape, 90° straight up).
//! - **Front.** Each control step the front moves by the Δs ≥ 0 at which the tension
//!   equals Kendall's force at the new front, T(s_f + Δs) = b·F/b(G_c, θ), with
//!   G_c = G(s)·rate(Δs/dt) ([`TapeEdge::adhesion_at`]: the seeded field, 0 over the
//!   gauze; rate from `peel.rs`). The tension falls as the front moves (the chord shrinks
//!   or grows by at most Δs·cos θ while L grows by Δs), so the root is found by bisection
//!   ([`super::peel::front_advance`]). Over the gauze nothing holds and the front runs to
//!   where the flap is just taut. The front stops at the tape's length: the tape and the
//!   gauze are off and nothing pulls any more.
//! - **Loads.** The skin feels the front pull it out along its normal n with T·|d·n| (the
//!   skin load, 0 pulled along the skin, T straight up); the pinch feels −T·d, which goes
//!   to the hand arm with the flap's stiffness E·A/L along d, integrated implicitly like a
//!   held strip's span. Peaks of both are kept.
//! - **Slip.** Two finger pads pinching with F_pinch hold a tension of 2·μ·F_pinch, with
//!   μ = [`PAD_FRICTION`] = 0.5 (silicone fingertip pads on a tape's non-woven backing:
//!   an assumption within the 0.2–0.8 of skin and elastomers on polymers, Derler &
//!   Gerhardt 2012); pulled harder the flap slips out and the hand holds nothing.

use hal::{DressingReport, Vec3};
use nalgebra::Matrix3;

use super::edge::TapeEdge;
use super::peel::{front_advance, kendall_force, peel_angle, rate_dependent};

/// Largest distance from the pinch point to the flap that still gets it between the pads, m.
pub const GRASP_REACH: f64 = 0.004;
/// Shortest flap the pads can hold, m.
pub const MIN_FLAP: f64 = 0.005;
/// Height of the lifted flap above the substrate, m.
pub const FLAP_RAISE: f64 = 0.001;
/// Friction coefficient of a finger pad on the tape's backing.
pub const PAD_FRICTION: f64 = 0.5;
/// Shortest free flap between pinch and front, m.
const MIN_FREE: f64 = 0.001;
/// A chord shorter than this has no direction, m.
const TINY: f64 = 1e-9;

/// The dressing being peeled: whether the hand holds its flap, and the flap's pull.
#[derive(Clone, Debug, PartialEq)]
pub struct Dressing {
    width: f64,
    membrane_stiffness: f64,
    /// s of the flap's material point the pinch holds, m; `None` when not held.
    held_at: Option<f64>,
    tension: f64,
    skin_load: f64,
    angle: Option<f64>,
    force: Vec3,
    stiffness: Matrix3<f64>,
    peak_tension: f64,
    peak_skin_load: f64,
}

/// The flap from the front to a pinch: tension, unit direction, free length.
struct Flap {
    tension: f64,
    direction: Vec3,
    free: f64,
    chord: f64,
}

impl Dressing {
    /// A dressing whose tape is `width` wide (m) with membrane stiffness E·h
    /// `membrane_stiffness` (N/m).
    pub fn new(width: f64, membrane_stiffness: f64) -> Self {
        Dressing {
            width,
            membrane_stiffness,
            held_at: None,
            tension: 0.0,
            skin_load: 0.0,
            angle: None,
            force: Vec3::zeros(),
            stiffness: Matrix3::zeros(),
            peak_tension: 0.0,
            peak_skin_load: 0.0,
        }
    }

    /// Distance from `p` to the lifted flap of `edge` (the tape from the end to the front,
    /// across its width, raised [`FLAP_RAISE`] off the substrate), m.
    pub fn flap_distance(edge: &TapeEdge, p: &Vec3) -> f64 {
        let g = edge.geometry();
        let local = g.local(p);
        let s = local.s.clamp(0.0, edge.lifted());
        // The flap is a ribbon as wide as the tape: pads closing anywhere across it get it.
        let w = edge.half_width();
        let on = g.point(s, local.lateral.clamp(-w, w));
        (p - (on + g.local(&on).normal * FLAP_RAISE)).norm()
    }

    /// The fingers close at `pinch`: whether they get the flap (within [`GRASP_REACH`] of
    /// it, at least [`MIN_FLAP`] long). A held flap stays held.
    pub fn grasp(&mut self, edge: &TapeEdge, pinch: &Vec3) -> bool {
        if self.held_at.is_some() {
            return true;
        }
        let sf = edge.lifted();
        if sf < MIN_FLAP || Self::flap_distance(edge, pinch) > GRASP_REACH {
            return false;
        }
        let chord = (pinch - edge.point_at(sf, 0.0)).norm();
        self.held_at = Some(sf - chord.max(MIN_FREE));
        true
    }

    /// The fingers open: the flap is let go (it stays detached as far as it got).
    pub fn release(&mut self) {
        self.held_at = None;
        self.clear();
    }

    fn clear(&mut self) {
        self.tension = 0.0;
        self.skin_load = 0.0;
        self.angle = None;
        self.force = Vec3::zeros();
        self.stiffness = Matrix3::zeros();
    }

    fn axial_stiffness(&self) -> f64 {
        self.membrane_stiffness * self.width
    }

    /// The flap from the front at `s` to `pinch`, held at `s_g`.
    fn flap(&self, edge: &TapeEdge, s: f64, s_g: f64, pinch: &Vec3) -> Flap {
        let r = pinch - edge.point_at(s, 0.0);
        let chord = r.norm();
        let free = (s - s_g).max(MIN_FREE);
        let direction = if chord > TINY {
            r / chord
        } else {
            edge.geometry().local(&edge.point_at(s, 0.0)).normal
        };
        Flap {
            tension: self.axial_stiffness() * (chord - free).max(0.0) / free,
            direction,
            free,
            chord,
        }
    }

    /// Kendall's force to move the front at `s` at speed `v` with the flap along `d`, N.
    fn needed(&self, edge: &TapeEdge, s: f64, v: f64, d: &Vec3) -> f64 {
        let u = edge.geometry().local(&edge.point_at(s, 0.0)).inward;
        let g = rate_dependent(edge.adhesion_at(s), v);
        kendall_force(g, self.membrane_stiffness, self.width, peel_angle(d, &u))
    }

    /// One control step of `dt` s with the pinch at `pinch`, holding up to `capacity` N of
    /// tension: the front of `edge` moves on, and the flap's pull is set. Returns whether
    /// the flap is still held (false: not held, or it slipped out this step).
    pub fn step(&mut self, edge: &mut TapeEdge, pinch: &Vec3, capacity: f64, dt: f64) -> bool {
        self.clear();
        let Some(s_g) = self.held_at else {
            return false;
        };
        let (s0, length) = (edge.lifted(), edge.length());
        if s0 >= length {
            return true;
        }
        let excess = |ds: f64| {
            let s = s0 + ds;
            let f = self.flap(edge, s, s_g, pinch);
            f.tension - self.needed(edge, s, ds / dt, &f.direction)
        };
        let remaining = length - s0;
        let ds = front_advance(excess, remaining);
        edge.detach_to(if ds >= remaining { length } else { s0 + ds });
        let sf = edge.lifted();
        if sf >= length {
            // The whole tape is off, and the gauze with it: nothing pulls any more.
            return true;
        }
        let flap = self.flap(edge, sf, s_g, pinch);
        if flap.tension > capacity {
            self.held_at = None;
            return false;
        }
        let here = edge.geometry().local(&edge.point_at(sf, 0.0));
        let d = flap.direction;
        self.tension = flap.tension;
        self.skin_load = flap.tension * d.dot(&here.normal).abs();
        if flap.tension > 0.0 {
            self.angle = Some(peel_angle(&d, &here.inward));
        }
        self.force = -d * flap.tension;
        if flap.chord > flap.free {
            self.stiffness = d * d.transpose() * (self.axial_stiffness() / flap.free);
        }
        self.peak_tension = self.peak_tension.max(self.tension);
        self.peak_skin_load = self.peak_skin_load.max(self.skin_load);
        true
    }

    /// Whether the hand holds the flap.
    pub fn held(&self) -> bool {
        self.held_at.is_some()
    }

    /// The flap's tension at the last step, N.
    pub fn tension(&self) -> f64 {
        self.tension
    }

    /// The front's pull on the skin along its normal at the last step, N.
    pub fn skin_load(&self) -> f64 {
        self.skin_load
    }

    /// The peel angle at the last step, rad; `None` when the flap did not pull (not held,
    /// slack, or off the skin).
    pub fn angle(&self) -> Option<f64> {
        self.angle
    }

    /// The flap's pull on the pinch at the last step, N, world frame.
    pub fn force(&self) -> Vec3 {
        self.force
    }

    /// The taut flap's stiffness against the pinch at the last step, N/m.
    pub fn stiffness(&self) -> Matrix3<f64> {
        self.stiffness
    }

    /// Largest tension so far, N.
    pub fn peak_tension(&self) -> f64 {
        self.peak_tension
    }

    /// Largest skin load so far, N.
    pub fn peak_skin_load(&self) -> f64 {
        self.peak_skin_load
    }

    /// How far the dressing of `edge` has come off. The gauze counts as removed once the
    /// front has passed its far edge; without a gauze it is never reported removed.
    pub fn report(&self, edge: &TapeEdge) -> DressingReport {
        DressingReport {
            length: edge.length(),
            detached: edge.lifted(),
            gauze_removed: edge.gauze().is_some_and(|(_, to)| edge.lifted() >= to),
            peak_skin_load: self.peak_skin_load,
            peak_peel_force: self.peak_tension,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::adhesion::AdhesionField;
    use super::super::edge::{Substrate, SubstrateKind};
    use super::super::geometry::EdgeGeometry;
    use super::*;

    const DT: f64 = 0.001;
    const EH: f64 = 10_000.0;

    /// A 100 mm strip 25 mm wide with its end at the origin, running along +x on z = 0,
    /// adhesion uniform at G = 120 J/m², lifted by `lifted` m.
    fn edge(lifted: f64) -> TapeEdge {
        let mut e = TapeEdge::new(
            EdgeGeometry::Flat {
                end: Vec3::zeros(),
                inward: Vec3::x(),
                normal: Vec3::z(),
            },
            0.0125,
            0.1,
            Substrate::of(SubstrateKind::Skin),
            AdhesionField::uniform(120.0),
        );
        e.detach_to(lifted);
        e
    }

    /// Grasp at `at`, then move the pinch along `dir` at `speed` m/s for `seconds`;
    /// returns the dressing and the edge.
    fn pull(
        mut e: TapeEdge,
        at: Vec3,
        dir: Vec3,
        speed: f64,
        seconds: f64,
        capacity: f64,
    ) -> (Dressing, TapeEdge, Vec<f64>) {
        let mut d = Dressing::new(0.025, EH);
        assert!(d.grasp(&e, &at));
        let mut tensions = Vec::new();
        for i in 1..=(seconds / DT) as usize {
            let g = at + dir.normalize() * speed * DT * i as f64;
            d.step(&mut e, &g, capacity, DT);
            tensions.push(d.tension());
        }
        (d, e, tensions)
    }

    #[test]
    fn a_short_flap_or_a_pinch_beside_it_grasps_nothing() {
        let mut d = Dressing::new(0.025, EH);
        assert!(!d.grasp(&edge(0.004), &Vec3::new(0.002, 0.0, FLAP_RAISE)));
        assert!(
            !d.grasp(&edge(0.01), &Vec3::new(0.005, 0.0, 0.01)),
            "10 mm up"
        );
        assert!(
            !d.grasp(&edge(0.01), &Vec3::new(-0.01, 0.0, 0.001)),
            "beyond the end"
        );
        assert!(!d.held());
        assert!(d.grasp(&edge(0.01), &Vec3::new(0.005, 0.002, 0.0)));
        assert!(d.held());
        let far = Dressing::flap_distance(&edge(0.01), &Vec3::new(0.02, 0.0, 0.001));
        assert!((far - 0.01).abs() < 1e-12, "{far}");
    }

    #[test]
    fn pulled_back_over_the_tape_the_front_follows_at_half_the_hand_speed_with_kendalls_force() {
        // Held by the end (s = 0, on the flap), pulled back over the tape along +x at
        // 1 mm above it: a 180° peel whose front moves at half the hand's speed.
        let at = Vec3::new(0.0, 0.0, FLAP_RAISE);
        let (d, e, _) = pull(edge(0.01), at, Vec3::x(), 0.01, 3.0, f64::INFINITY);
        // The flap first folds over (slack) until the pinch is a flap's length past the
        // front; then the front moves half as far as the pinch: L = s_f − s_g equals the
        // chord x_g − s_f, so s_f = (x_g + s_g)/2 = 15 mm after 30 mm (s_g ≈ 0).
        assert!((e.lifted() - 0.015).abs() < 1e-4, "front {}", e.lifted());
        let angle = d.angle().unwrap().to_degrees();
        assert!(angle > 175.0, "{angle}");
        // At 5 mm/s the front needs Kendall's 180° force, 1.50 N.
        let f180 = kendall_force(120.0, EH, 0.025, std::f64::consts::PI);
        assert!(
            (d.tension() - f180).abs() < 0.02 * f180,
            "{} vs {f180}",
            d.tension()
        );
        // It pulls the pinch back towards the front, and hardly the skin.
        assert!(d.force().x < 0.0 && d.skin_load() < 0.1 * d.tension());
    }

    #[test]
    fn a_steeper_pull_needs_more_tension_and_loads_the_skin_more() {
        // Held at the end: pulled at 45° the flap stands at 90°, pulled at 15° at 150°.
        let at = Vec3::new(0.0, 0.0, FLAP_RAISE);
        let run = |deg: f64| {
            let a = f64::to_radians(deg);
            let dir = Vec3::new(a.cos(), 0.0, a.sin());
            pull(edge(0.01), at, dir, 0.005, 8.0, f64::INFINITY).0
        };
        let (steep, low) = (run(45.0), run(15.0));
        let (a90, a150) = (
            steep.angle().unwrap().to_degrees(),
            low.angle().unwrap().to_degrees(),
        );
        assert!(
            (a90 - 90.0).abs() < 5.0 && (a150 - 150.0).abs() < 5.0,
            "{a90} {a150}"
        );
        assert!(steep.tension() > 1.5 * low.tension());
        assert!(steep.skin_load() > 3.0 * low.skin_load());
        assert!((steep.skin_load() - steep.tension()).abs() < 0.01 * steep.tension());
        assert!(steep.peak_skin_load() >= steep.skin_load());
    }

    #[test]
    fn over_the_gauze_nothing_holds_and_the_whole_dressing_comes_off() {
        let e = edge(0.01).with_gauze(0.03, 0.07);
        let at = Vec3::new(0.0, 0.0, FLAP_RAISE);
        let mut d = Dressing::new(0.025, EH);
        let mut e = e;
        assert!(d.grasp(&e, &at));
        let mut over_gauze = Vec::new();
        for i in 1..=30_000 {
            let g = at + Vec3::x() * 0.01 * DT * i as f64;
            d.step(&mut e, &g, f64::INFINITY, DT);
            if (0.035..0.065).contains(&e.lifted()) {
                over_gauze.push(d.tension());
            }
            if i == 4000 {
                assert!(!d.report(&e).gauze_removed, "front at {}", e.lifted());
            }
        }
        assert!(!over_gauze.is_empty() && over_gauze.iter().all(|t| *t < 1e-3));
        let r = d.report(&e);
        assert_eq!((r.length, r.detached), (0.1, 0.1));
        assert!(r.gauze_removed);
        assert_eq!(d.tension(), 0.0, "off entirely: nothing pulls");
        assert!(d.held(), "the hand still holds it");
        assert!((r.peak_peel_force - 1.5).abs() < 0.1, "{r:?}");
    }

    #[test]
    fn pulled_harder_than_the_pinch_holds_the_flap_slips_out() {
        let at = Vec3::new(0.0, 0.0, FLAP_RAISE);
        let (d, e, tensions) = pull(edge(0.01), at, Vec3::z(), 0.005, 3.0, 1.0);
        assert!(!d.held());
        assert_eq!(d.tension(), 0.0);
        assert!(tensions.iter().all(|t| *t <= 1.0));
        assert!(
            tensions.iter().any(|t| *t > 0.9),
            "it pulled up to its hold"
        );
        assert!(e.lifted() < 0.0101, "the front never moved: {}", e.lifted());
    }
}
