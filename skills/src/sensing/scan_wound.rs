//! ScanWound: where the wound is, from a scan of the skin and the scene camera.
//!
//! The scene camera is set up looking at the wound, so the wound is taken to be the point
//! where the camera's optical axis (its z axis) first meets the scanned skin. The point is
//! on the *scanned* surface, which differs from the true one by the scanner's
//! reconstruction error: motions that end on the skin should be guarded, not trusted.

use std::sync::Arc;

use bt_core::{
    Ctx, Failure, Leaf, NodeManifest, NodeResult, Range, Registry, RegistryError, Status,
};
use hal::{CameraId, SurfaceMesh, Vec3};

use crate::Robot;
use crate::checks::{MM_PER_M, metres};
use crate::fail;

/// Node type name in tree files.
pub const NAME: &str = "ScanWound";

/// Default height of the approach point above the wound, mm.
pub const DEFAULT_CLEARANCE_MM: f64 = 80.0;

bt_core::leaf_ports! {
    /// ScanWound: its ports are all it holds.
    struct ScanWound {
        /// Height of `above` over the wound.
        clearance_mm: in f64 = DEFAULT_CLEARANCE_MM, unit("mm"),
            range(Range::at_least(0.0).named("a height")),
            renamed_from("clearance", "m", MM_PER_M);
        /// Approach point [x, y, z] above the wound, world frame.
        above: out Arc<[f64]>, unit("m");
        /// The wound point [x, y, z] on the scanned skin, world frame.
        at: out Arc<[f64]>, unit("m");
    }
}

/// Distance along the ray `origin + t·dir` (t > 0) to the nearest triangle it crosses.
///
/// Möller–Trumbore; edges and vertices count as hits, because the optical axis can pass
/// exactly through a vertex of a regular mesh.
pub fn first_hit(mesh: &SurfaceMesh, origin: &Vec3, dir: &Vec3) -> Option<f64> {
    const EDGE: f64 = 1e-9;
    let v = mesh.vertices();
    mesh.triangles()
        .iter()
        .filter_map(|t| {
            let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
            let (e1, e2) = (b - a, c - a);
            let p = dir.cross(&e2);
            let det = e1.dot(&p);
            if det.abs() < 1e-15 {
                return None;
            }
            let s = origin - a;
            let u = s.dot(&p) / det;
            let q = s.cross(&e1);
            let w = dir.dot(&q) / det;
            if u < -EDGE || w < -EDGE || u + w > 1.0 + EDGE {
                return None;
            }
            let t = e2.dot(&q) / det;
            (t > 0.0).then_some(t)
        })
        .min_by(f64::total_cmp)
}

fn list(p: &Vec3) -> Arc<[f64]> {
    Arc::from([p.x, p.y, p.z].as_slice())
}

impl Leaf<Robot> for ScanWound {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let up = metres(self.clearance_mm(cx)?);
        let camera = cx.world.camera(CameraId::Scene).map_err(fail::hal)?.pose();
        let scanner = cx.world.scanner().map_err(fail::hal)?;
        let health = scanner.health();
        if !health.is_ok() {
            return Err(Failure::new("sensor", format!("surface scanner {health}")));
        }
        let mesh = scanner.scan().map_err(fail::hal)?;
        let origin = camera.translation.vector;
        let axis = camera.rotation * Vec3::z();
        let t = first_hit(&mesh, &origin, &axis).ok_or_else(|| {
            Failure::new(
                "scan",
                "the scene camera's optical axis does not meet the scanned skin",
            )
        })?;
        let at = origin + axis * t;
        let above = at + Vec3::new(0.0, 0.0, up);
        cx.set(&self.at, list(&at))?;
        cx.set(&self.above, list(&above))?;
        cx.log(&format!(
            "wound at [{:.4}, {:.4}, {:.4}] m",
            at.x, at.y, at.z
        ));
        Ok(Status::Success)
    }
}

/// The ScanWound manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Scans the skin and finds the wound: the point where the scene camera's optical \
         axis first meets the scanned surface (the camera is set up looking at the wound). \
         Writes that point to `at` and a point `clearance_mm` straight above it to `above`. \
         The point is on the scanned skin, which is off the true skin by the scanner's \
         error: end motions onto it with a guarded MoveTo.",
    )
    .failure(
        "scan",
        "the scene camera's optical axis does not meet the scanned skin",
    )
    .failure("sensor", "the scanner reports it is not healthy")
    .failures([fail::HAL])
    .ports(ScanWound::specs())
}

/// Register ScanWound.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), ScanWound::bind)
}

#[cfg(test)]
mod tests {
    use bt_core::Status;
    use hal::{Pose, SurfaceMesh, Vec3};
    use nalgebra::{Translation3, UnitQuaternion};

    use super::first_hit;
    use crate::fake::{Fake, one_node, tree};

    /// A 20 cm square at height `z`, cut in two triangles, with a tent over its middle.
    fn skin(z: f64) -> SurfaceMesh {
        let v = vec![
            Vec3::new(-0.1, -0.1, z),
            Vec3::new(0.1, -0.1, z),
            Vec3::new(0.1, 0.1, z),
            Vec3::new(-0.1, 0.1, z),
            Vec3::new(0.02, 0.0, z + 0.01),
        ];
        SurfaceMesh::new(v, vec![[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]]).unwrap()
    }

    fn looking_down_from(x: f64, y: f64, z: f64) -> Pose {
        Pose::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0),
        )
    }

    #[test]
    fn the_ray_hits_the_nearest_triangle_even_through_a_vertex() {
        let m = skin(0.1);
        let down = -Vec3::z();
        let t = first_hit(&m, &Vec3::new(0.02, 0.0, 1.0), &down).unwrap();
        assert!(
            (t - (1.0 - 0.11)).abs() < 1e-12,
            "through the tent's apex: {t}"
        );
        assert!(first_hit(&m, &Vec3::new(0.5, 0.0, 1.0), &down).is_none());
        assert!(
            first_hit(&m, &Vec3::new(0.0, 0.0, 1.0), &Vec3::z()).is_none(),
            "behind"
        );
    }

    #[test]
    fn writes_the_wound_and_the_approach_point_above_it() {
        let (fake, mut robot) = Fake::robot();
        fake.set_skin(skin(0.1));
        fake.set_scene_camera(looking_down_from(0.02, 0.0, 0.9));
        let text = one_node(r#"Action("ScanWound", { "above": "{above}", "at": "{at}" })"#);
        let mut t = tree(&text);
        assert_eq!(t.tick(&mut *robot), Status::Success);
        let at: Vec<f64> = t.blackboard().get("at").unwrap();
        let above: Vec<f64> = t.blackboard().get("above").unwrap();
        assert!((Vec3::from_column_slice(&at) - Vec3::new(0.02, 0.0, 0.11)).norm() < 1e-9);
        assert!(
            (Vec3::from_column_slice(&above) - Vec3::new(0.02, 0.0, 0.19)).norm() < 1e-9,
            "{above:?}"
        );
    }

    #[test]
    fn a_camera_that_looks_past_the_skin_fails_and_a_missing_scanner_is_a_hal_failure() {
        let (fake, mut robot) = Fake::robot();
        fake.set_skin(skin(0.1));
        fake.set_scene_camera(looking_down_from(1.0, 0.0, 0.9));
        let text = one_node(r#"Action("ScanWound", { "clearance_mm": 50.0, "at": "{at}" })"#);
        let mut t = tree(&text);
        assert_eq!(t.tick(&mut *robot), Status::Failure);
        assert_eq!(t.failure().unwrap().reason.code, "scan");
        let (_fake, mut robot) = Fake::robot();
        assert_eq!(
            t.tick(&mut *robot),
            Status::Failure,
            "the fake has no skin yet"
        );
        assert_eq!(t.failure().unwrap().reason.code, "hal");
    }
}
