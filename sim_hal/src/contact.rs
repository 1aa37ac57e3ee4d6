//! Contact between a rigid sphere (fingertip, gripper tip) and soft skin.
//!
//! Normal force, a penalty (Kelvin–Voigt) model on the indentation depth δ of the sphere
//! into the skin surface: F_n = max(0, k·δ + c·δ̇). The stiffness comes from the
//! Boussinesq solution for a rigid flat punch of radius a on an elastic half-space,
//! k = 2·a·E / (1 − ν²), with E the tissue's Young's modulus and ν its Poisson ratio.
//! Lower-limb soft tissue in vivo: E ≈ 10–100 kPa (Zheng & Mak 1999, manual indentation
//! of lower-limb soft tissues), ν ≈ 0.45 (nearly incompressible); defaults E = 50 kPa,
//! ν = 0.45, giving k ≈ 1.0 N/mm for an 8 mm fingertip. Indentation is capped at 30 mm
//! (deeper than any procedure presses, shallower than half a limb), so a sphere driven
//! through the skin keeps feeling at least 30 mm worth of force instead of none.
//! Tangential force, Coulomb friction regularised below 1 mm/s so that it is continuous:
//! F_t = −μ·F_n·v_t / max(|v_t|, 1 mm/s), with μ = 0.5 for skin on a polymer fingertip cap
//! (skin–polymer friction coefficients 0.2–0.8, Derler & Gerhardt 2012, "Tribology of
//! skin: review and analysis of experimental results for the friction coefficient of
//! human skin").

use hal::{SurfaceMesh, Vec3};
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

/// Deepest indentation the model distinguishes, m.
pub const MAX_DEPTH: f64 = 0.03;

/// Mechanical properties of the skin and the tissue beneath.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Tissue {
    /// Young's modulus, kPa.
    pub youngs_modulus_kpa: f64,
    /// Poisson ratio.
    pub poisson: f64,
    /// Normal damping, N·s/m.
    pub damping: f64,
    /// Coulomb friction coefficient with the fingertip.
    pub friction: f64,
}

impl Default for Tissue {
    fn default() -> Self {
        // Damping: c/k ≈ 60 ms at k ≈ 1 kN/m; soft-tissue creep time constants are of
        // that order or longer.
        Tissue {
            youngs_modulus_kpa: 50.0,
            poisson: 0.45,
            damping: 60.0,
            friction: 0.5,
        }
    }
}

impl Tissue {
    /// Normal stiffness for a contact patch of radius `a`, N/m (Boussinesq flat punch).
    pub fn stiffness(&self, a: f64) -> f64 {
        2.0 * a * self.youngs_modulus_kpa * 1e3 / (1.0 - self.poisson * self.poisson)
    }
}

/// A sphere touching the skin: the elastic force now, and the damping coefficients the
/// arm integrates implicitly (explicit damping and regularised friction would make the
/// 1 ms step unstable: their coefficients exceed the arm's own damping).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Elastic normal force of the skin on the sphere, N (world frame).
    pub spring: Vec3,
    /// Normal damping, N·s/m.
    pub normal_damping: f64,
    /// Tangential viscous coefficient of the regularised friction, N·s/m.
    pub friction_damping: f64,
    /// Indentation depth, m.
    pub depth: f64,
    /// Closest skin point.
    pub point: Vec3,
    /// Outward skin normal there.
    pub normal: Vec3,
}

impl Contact {
    /// Damping matrix c·nnᵀ + b·(I − nnᵀ).
    pub fn damping(&self) -> Matrix3<f64> {
        let nn = self.normal * self.normal.transpose();
        nn * self.normal_damping + (Matrix3::identity() - nn) * self.friction_damping
    }

    /// Total force on the sphere moving at `velocity`; the normal part never pulls.
    pub fn force(&self, velocity: &Vec3) -> Vec3 {
        let n = self.normal;
        let vn = velocity.dot(&n);
        let fn_ = (self.spring.dot(&n) - self.normal_damping * vn).max(0.0);
        let vt = velocity - n * vn;
        // Friction never exceeds μ·F_n of the elastic force it was computed from.
        n * fn_ - vt * self.friction_damping
    }
}

/// Contact of a sphere (centre, radius, velocity) with the skin, if it touches.
pub fn sphere_contact(
    skin: &SurfaceMesh,
    tissue: &Tissue,
    center: Vec3,
    radius: f64,
    velocity: Vec3,
) -> Option<Contact> {
    sphere_contact_at(&skin.closest(&center), tissue, center, radius, velocity)
}

/// [`sphere_contact`] with the skin's closest point to `center` already found.
pub fn sphere_contact_at(
    q: &hal::types::SurfacePoint,
    tissue: &Tissue,
    center: Vec3,
    radius: f64,
    velocity: Vec3,
) -> Option<Contact> {
    let signed = (center - q.point).dot(&q.normal);
    if radius - signed <= 0.0 {
        return None;
    }
    let depth = (radius - signed).min(MAX_DEPTH);
    let n = q.normal;
    let elastic = tissue.stiffness(radius) * depth;
    let vt = velocity - n * velocity.dot(&n);
    let friction_damping = tissue.friction * elastic / vt.norm().max(1e-3);
    Some(Contact {
        spring: n * elastic,
        normal_damping: tissue.damping,
        friction_damping,
        depth,
        point: q.point,
        normal: n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plane() -> SurfaceMesh {
        let v = vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ];
        SurfaceMesh::new(v, vec![[0, 1, 2], [0, 2, 3]]).unwrap()
    }

    #[test]
    fn static_indentation_follows_the_boussinesq_stiffness() {
        let t = Tissue::default();
        let r = 0.008;
        let c = sphere_contact(
            &plane(),
            &t,
            Vec3::new(0.0, 0.0, r - 0.004),
            r,
            Vec3::zeros(),
        )
        .unwrap();
        let k = 2.0 * r * 50e3 / (1.0 - 0.45f64.powi(2));
        let f = c.force(&Vec3::zeros());
        assert!((f.z - k * 0.004).abs() < 1e-9, "{}", f.z);
        assert!((c.depth - 0.004).abs() < 1e-12);
        assert!(
            sphere_contact(
                &plane(),
                &t,
                Vec3::new(0.0, 0.0, r + 1e-4),
                r,
                Vec3::zeros()
            )
            .is_none()
        );
    }

    #[test]
    fn sliding_friction_opposes_motion_and_is_bounded_by_mu() {
        let t = Tissue::default();
        let v = Vec3::new(0.05, 0.0, 0.0);
        let f = sphere_contact(&plane(), &t, Vec3::new(0.0, 0.0, 0.004), 0.008, v)
            .unwrap()
            .force(&v);
        assert!(f.x < 0.0);
        assert!(
            (f.x.abs() - t.friction * f.z).abs() < 1e-9,
            "full Coulomb at 5 cm/s"
        );
        let v = Vec3::new(0.0005, 0.0, 0.0);
        let slow = sphere_contact(&plane(), &t, Vec3::new(0.0, 0.0, 0.004), 0.008, v)
            .unwrap()
            .force(&v);
        assert!(
            slow.x.abs() < t.friction * slow.z,
            "regularised below 1 mm/s"
        );
    }
}
