//! A gauze pad put on the wound: held by the gripper, let go, and lying on the skin.
//!
//! - **Held.** The pad is a square of side a ([`crate::scenario::GauzePad::size_mm`],
//!   default 50 mm, a common wound pad) centred at the gripper's pads' point (the tool
//!   point moved the pad radius along the tool's z), in the tool frame's x–y plane. It is
//!   sampled on a 5×5 grid of points at (i/4 − ½)·a along the tool's x and y, i = 0…4.
//! - **Released.** When the gripper opens the pad drops along world −z and lies on the
//!   skin below. A gauze pad is limp (a few layers of cotton or non-woven: its bending
//!   stiffness is negligible against its weight over a few centimetres, an assumption),
//!   so it drapes: each grid point comes down along −z onto the first skin it meets
//!   (keeping its x and y; the pad neither stretches nor slides, and the foreshortening of
//!   a pad released tilted stays in its footprint). A point with no skin below (beyond the
//!   limb's outline) hangs off it. However high it is let go from, the pad falls straight
//!   down (no drift, bounce or air drag modelled).
//! - **Report** ([`hal::GauzeReport`]). *Offset*: the distance along the skin from the
//!   skin point under the pad's centre to the wound point, taken as the arc of a circle
//!   through both points meeting the skin's normals there, s = c·(α/2)/sin(α/2) for chord
//!   c and angle α between the normals (exact on a cylinder's cross-section and on a
//!   sphere, the chord on a plane). *Tilt*: the angle between the pad's normal as it was
//!   let go (turned to point up) and the skin's normal under its centre: how squarely it
//!   was put down (a pad put down tilted lands creased on one side, which the drape does
//!   not model). *Flat*: the share of the 25 grid points lying within 1 mm of the skin
//!   (with the drape, those over the skin). A pad whose centre has no skin below lies off
//!   the skin: no report.

use hal::{GauzeReport, Pose, SurfaceMesh, Vec3};
use parry3d_f64::query::{Ray, RayCast};

/// Grid points along each side of the pad.
pub const GRID: usize = 5;
/// A grid point this close to the skin lies on it, m.
pub const ON_SKIN: f64 = 0.001;
/// Height above a point from which the drop looks for the skin below, m.
const ABOVE: f64 = 1.0;

/// The pad: held by the gripper, or lying where it was let go.
#[derive(Clone, Debug, PartialEq)]
pub struct SimGauze {
    size: f64,
    /// Where its grid points came to lie (`None` for those off the skin); empty while held.
    lying: Vec<Option<Vec3>>,
    report: Option<GauzeReport>,
    released: bool,
}

/// The first skin below `p` along −z.
fn below(skin: &SurfaceMesh, p: &Vec3) -> Option<Vec3> {
    let top = p + Vec3::z() * ABOVE;
    let ray = Ray::new(top.into(), -Vec3::z());
    skin.trimesh()
        .cast_local_ray(&ray, 2.0 * ABOVE + 1.0, false)
        .map(|t| top - Vec3::z() * t)
}

impl SimGauze {
    /// A pad of side `size` m, held.
    pub fn new(size: f64) -> Self {
        SimGauze {
            size,
            lying: Vec::new(),
            report: None,
            released: false,
        }
    }

    /// Side, m.
    pub fn size(&self) -> f64 {
        self.size
    }

    /// Whether it has been let go.
    pub fn released(&self) -> bool {
        self.released
    }

    /// The grid points of the pad centred at `centre` in the x–y plane of `frame`'s
    /// rotation, world frame.
    pub fn grid(&self, centre: &Vec3, frame: &Pose) -> Vec<Vec3> {
        let (ex, ey) = (frame.rotation * Vec3::x(), frame.rotation * Vec3::y());
        let at = |i: usize| (i as f64 / (GRID - 1) as f64 - 0.5) * self.size;
        (0..GRID)
            .flat_map(|i| (0..GRID).map(move |j| (at(i), at(j))))
            .map(|(u, v)| centre + ex * u + ey * v)
            .collect()
    }

    /// Let go at `centre` with the tool's `frame` (its rotation: the pad lies in its x–y
    /// plane): the pad drapes onto `skin` below and is reported against `wound`.
    pub fn release(&mut self, skin: &SurfaceMesh, centre: &Vec3, frame: &Pose, wound: &Vec3) {
        if self.released {
            return;
        }
        self.released = true;
        self.lying = self
            .grid(centre, frame)
            .iter()
            .map(|p| below(skin, p))
            .collect();
        let Some(c) = below(skin, centre) else {
            return;
        };
        let under = skin.closest(&c);
        let mut n = frame.rotation * Vec3::z();
        if n.z < 0.0 {
            n = -n;
        }
        let tilt = n.dot(&under.normal).clamp(-1.0, 1.0).acos();
        let w = skin.closest(wound);
        let chord = (c - w.point).norm();
        let alpha = under.normal.dot(&w.normal).clamp(-1.0, 1.0).acos();
        let offset = if alpha > 1e-9 {
            chord * (0.5 * alpha) / (0.5 * alpha).sin()
        } else {
            chord
        };
        let on = self
            .lying
            .iter()
            .flatten()
            .filter(|q| skin.closest(q).distance.abs() <= ON_SKIN)
            .count();
        self.report = Some(GauzeReport {
            offset,
            tilt,
            flat: on as f64 / (GRID * GRID) as f64,
        });
    }

    /// How it lies on the skin; `None` while held or when it fell off the skin.
    pub fn report(&self) -> Option<GauzeReport> {
        self.report
    }

    /// Where its grid points lie (`None`: off the skin); empty while held.
    pub fn lying(&self) -> &[Option<Vec3>] {
        &self.lying
    }
}
