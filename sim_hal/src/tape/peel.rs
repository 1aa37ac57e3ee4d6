//! Kendall's peel law, the rate dependence of the adhesion energy and the peel angle: pure
//! functions the nail's edge model (`edge.rs`), the placement strip (`strip.rs`) and the
//! dressing being peeled off (`dressing.rs`) share.
//!
//! - **Steady peel** (Kendall 1975, "Thin-film peeling — the elastic term", J. Phys. D 8):
//!   a film of membrane stiffness E·h (N/m: Young's modulus times thickness, here the
//!   tape's E·A over its width b) pulled off at angle θ from the stuck film, with adhesion
//!   energy G_c (J/m²), peels steadily under the force per width F/b that solves
//!
//!   (F/b)² / (2·E·h) + (F/b)·(1 − cos θ) − G_c = 0,
//!
//!   whose positive root is F/b = E·h·(√(c² + 2·G_c/(E·h)) − c) with c = 1 − cos θ. It is
//!   computed in the equivalent form F/b = 2·G_c / (c + √(c² + 2·G_c/(E·h))), which loses
//!   no digits when E·h ≫ G_c and gives the inextensible limit F/b = G_c / (1 − cos θ) for
//!   E·h → ∞ exactly. Along the skin (θ → 0) only the stretch bounds it: F/b = √(2·E·h·G_c).
//! - **Angle.** θ is the angle between the peeled arm, leaving the front in the unit
//!   direction d, and the way out of the stuck film: with u the unit direction from the
//!   front into the stuck tape (along the substrate), θ = acos(−d·u). Pulled back over the
//!   stuck tape (d = u) θ = 180°, straight up along the substrate's normal θ = 90°, along
//!   the skin away from the tape (d = −u, a lap shear) θ = 0. A lower angle needs more
//!   force: at 90° twice the force of 180° (inextensible limit).
//! - **Rate.** Pressure-sensitive adhesives are viscoelastic: the energy to open the front
//!   rises with its speed v, G_c(v) = G·(max(v, 0.5 mm/s) / v₀)^n with v₀ = 5 mm/s
//!   (300 mm/min, the rate of the standard peel tests the values of G come from: ASTM
//!   D3330, PSTC-101) and n = 0.25 (peel force grows as a power of about 0.1 to 0.5 of the
//!   rate over the rubbery plateau of such adhesives, Gent & Petrich 1969, "Adhesion of
//!   viscoelastic materials to rigid substrates", Proc. R. Soc. A 310; the value within
//!   that range is an assumption). Below 0.5 mm/s the front is taken to creep at that speed
//!   (a front at rest still holds its static peel force).
//!
//! **Published peel values** the model's adhesion energy of skin, G = 120 J/m², should
//! reproduce: 180° peel of surgical tapes on skin ≈ 0.9–2.1 N per 25 mm at the standard
//! rate (the range the project's issue cites), and forearm peel peaks ≈ 3.6 N per 25.4 mm
//! (Karwoski & Plaut 2004, "Experiments on peeling adhesive tapes from human forearms",
//! Skin Research and Technology 10). With E·h = 10 kN/m (Micropore, `material.rs`) the
//! law gives 1.50 N per 25 mm at 180° and 5 mm/s (tested below).
//!
//! **The front's advance** under a pull that drops as the front moves (a held flap's
//! tension: `dressing.rs`) is the smallest Δs ≥ 0 at which the pull no longer exceeds the
//! force needed at that place and speed: [`front_advance`] finds it by bisection.

use hal::Vec3;

/// Peel rate at which the adhesion energies hold, m/s: 300 mm/min, the rate of the standard
/// peel tests (ASTM D3330, PSTC-101) the substrate values come from.
pub const PEEL_RATE_REF: f64 = 0.005;
/// Exponent n of the adhesion energy's rise with peel rate.
pub const RATE_EXPONENT: f64 = 0.25;
/// Below this speed the front is taken to creep at it, m/s.
pub const RATE_FLOOR: f64 = 0.0005;
/// Bisection stops when the bracket is this narrow, m.
const FRONT_TOLERANCE: f64 = 1e-10;
/// Most bisection steps (a 1 m bracket reaches 1e-10 m in 34).
const FRONT_ITERATIONS: usize = 60;

/// Factor by which the adhesion energy rises at front speed `v` (m/s):
/// (max(v, 0.5 mm/s) / 5 mm/s)^0.25.
pub fn rate_factor(v: f64) -> f64 {
    let v = if v.is_finite() { v.abs() } else { 0.0 };
    (v.max(RATE_FLOOR) / PEEL_RATE_REF).powf(RATE_EXPONENT)
}

/// The adhesion energy `g` (J/m², at the reference rate) opened at speed `v` (m/s), J/m²:
/// G_c(v) = G·(max(v, 0.5 mm/s) / 5 mm/s)^0.25.
pub fn rate_dependent(g: f64, v: f64) -> f64 {
    g * rate_factor(v)
}

/// Kendall's steady peel force per width, N/m: the positive root of
/// (F/b)²/(2·E·h) + (F/b)·(1 − cos θ) − G_c = 0 for adhesion energy `g_c` (J/m²), membrane
/// stiffness `eh` = E·h (N/m; `f64::INFINITY` for an inextensible film) and peel angle
/// `theta` (rad). Zero for no adhesion.
pub fn kendall_per_width(g_c: f64, eh: f64, theta: f64) -> f64 {
    let g = g_c.max(0.0);
    if g == 0.0 {
        return 0.0;
    }
    let c = 1.0 - theta.cos();
    2.0 * g / (c + (c * c + 2.0 * g / eh).sqrt())
}

/// Kendall's steady peel force for a film `width` wide (m), N: b·[`kendall_per_width`].
pub fn kendall_force(g_c: f64, eh: f64, width: f64, theta: f64) -> f64 {
    width * kendall_per_width(g_c, eh, theta)
}

/// The peel angle, rad, of an arm leaving the front along unit `d` from stuck tape running
/// from the front along unit `u` (into the tape, along the substrate): θ = acos(−d·u).
/// 180° pulled back over the tape, 90° straight up, 0 along the skin away from it.
pub fn peel_angle(d: &Vec3, u: &Vec3) -> f64 {
    (-d.dot(u)).clamp(-1.0, 1.0).acos()
}

/// How far a front moves in one step, m: the smallest Δs in [0, `max`] with
/// `excess(Δs)` ≤ 0, where `excess` is the pull less the force the front needs once it has
/// moved by Δs (in that time, so at that speed). 0 when the pull does not exceed the force
/// at rest, `max` when it still does there. `excess` is taken to fall with Δs (the pull
/// slackens, the faster front needs more); a local rise within the bracket only moves the
/// root found among the sign changes.
pub fn front_advance(excess: impl Fn(f64) -> f64, max: f64) -> f64 {
    let max = max.max(0.0);
    if excess(0.0) <= 0.0 || max == 0.0 {
        return 0.0;
    }
    if excess(max) > 0.0 {
        return max;
    }
    let (mut lo, mut hi) = (0.0, max);
    for _ in 0..FRONT_ITERATIONS {
        if hi - lo <= FRONT_TOLERANCE {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if excess(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, PI};

    use super::*;

    /// Micropore: E·A = 250 N over 25 mm.
    const EH: f64 = 250.0 / 0.025;
    const B: f64 = 0.025;

    #[test]
    fn the_force_solves_kendalls_law_in_closed_form() {
        for theta in [0.0, 0.3, FRAC_PI_2, 150f64.to_radians(), PI] {
            for g in [10.0, 60.0, 120.0, 500.0] {
                let fb = kendall_per_width(g, EH, theta);
                let c = 1.0 - f64::cos(theta);
                let residual = fb * fb / (2.0 * EH) + fb * c - g;
                assert!(residual.abs() < 1e-9 * g, "θ {theta} G {g}: {residual}");
                // The textbook root, E·h·(√(c² + 2G/Eh) − c), agrees.
                let textbook = EH * ((c * c + 2.0 * g / EH).sqrt() - c);
                assert!((fb - textbook).abs() < 1e-9 * fb, "{fb} vs {textbook}");
                assert!(fb > 0.0);
            }
        }
        assert_eq!(kendall_per_width(0.0, EH, PI), 0.0, "no adhesion, no force");
        // Along the skin only the stretch bounds it.
        let shear = kendall_per_width(120.0, EH, 0.0);
        assert!((shear - (2.0 * EH * 120.0f64).sqrt()).abs() < 1e-9);
    }

    #[test]
    fn an_inextensible_tape_peels_with_b_g_over_one_minus_cos_theta() {
        for theta in [FRAC_PI_2, 2.0, 150f64.to_radians(), PI] {
            let f = kendall_force(120.0, f64::INFINITY, B, theta);
            let limit = 120.0 * B / (1.0 - theta.cos());
            assert!((f - limit).abs() < 1e-12, "θ {theta}: {f} vs {limit}");
            // A stiffer tape approaches it from below.
            let soft = kendall_force(120.0, EH, B, theta);
            let stiff = kendall_force(120.0, 1e3 * EH, B, theta);
            assert!(soft < stiff && stiff < limit && limit - stiff < 1e-2 * (limit - soft));
        }
    }

    #[test]
    fn a_lower_angle_takes_more_force() {
        let f = |deg: f64| kendall_force(120.0, EH, B, deg.to_radians());
        assert!(f(90.0) > f(150.0) && f(150.0) > f(180.0));
        assert!(f(0.0) > f(45.0) && f(45.0) > f(90.0));
        // Twice as much straight up as pulled back (inextensible limit, nearly).
        assert!((f(90.0) / f(180.0) - 2.0).abs() < 0.02);
    }

    #[test]
    fn peeling_faster_takes_more_force() {
        assert_eq!(rate_factor(PEEL_RATE_REF), 1.0);
        assert!((rate_factor(0.02) - 4f64.powf(0.25)).abs() < 1e-12);
        assert_eq!(
            rate_factor(0.0),
            rate_factor(RATE_FLOOR),
            "a front at rest creeps"
        );
        assert_eq!(rate_factor(-0.01), rate_factor(0.01));
        let f = |v: f64| kendall_force(rate_dependent(120.0, v), EH, B, PI);
        assert!(f(0.001) < f(0.005) && f(0.005) < f(0.02) && f(0.02) < f(0.1));
    }

    #[test]
    fn skins_adhesion_energy_reproduces_the_published_180_degree_peel() {
        // 0.9–2.1 N per 25 mm for surgical tapes on skin; forearm peaks 3.6 N per 25.4 mm.
        let f = kendall_force(rate_dependent(120.0, PEEL_RATE_REF), EH, 0.025, PI);
        assert!((0.9..=2.1).contains(&f), "{f} N per 25 mm");
        assert!((f - 1.50).abs() < 0.01, "{f}");
        assert!(f < 3.6 * 25.0 / 25.4);
    }

    #[test]
    fn the_peel_angle_is_180_back_over_the_tape_and_90_straight_up() {
        let u = Vec3::x();
        let deg = |d: Vec3| peel_angle(&d.normalize(), &u).to_degrees();
        assert!((deg(Vec3::x()) - 180.0).abs() < 1e-9, "back over the tape");
        assert!((deg(Vec3::z()) - 90.0).abs() < 1e-9, "straight up");
        assert!(deg(-Vec3::x()).abs() < 1e-9, "along the skin, away");
        let a = 30f64.to_radians();
        assert!((deg(Vec3::new(a.cos(), 0.0, a.sin())) - 150.0).abs() < 1e-9);
    }

    #[test]
    fn the_front_advances_to_where_the_pull_meets_the_need() {
        // A pull of 3 N falling by 1 N per mm against a need of 1 N: the front moves 2 mm.
        let ds = front_advance(|s| 3.0 - 1000.0 * s - 1.0, 0.01);
        assert!((ds - 0.002).abs() < 1e-9, "{ds}");
        assert_eq!(
            front_advance(|s| 0.5 - s, 0.01),
            0.01,
            "still pulling at the end"
        );
        assert_eq!(front_advance(|_| -1.0, 0.01), 0.0, "too weak a pull");
        assert_eq!(front_advance(|_| 1.0, 0.0), 0.0, "nothing left");
    }
}
