//! A tool leaning towards its arm's base: the wrist comes nearer the base, so a pose at
//! the edge of the workspace, or at a singularity with the elbow nearly straight, comes
//! within reach while the tool's point stays where it was.

use std::f64::consts::PI;

use hal::{Pose, Vec3};
use nalgebra::UnitQuaternion;

/// How far a tool leans towards its arm's base when no upright pose can be reached, rad.
pub(crate) const LEAN: f64 = 6.0 * PI / 180.0;

/// `pose` turned about `pivot` so that the tool's z axis (along −`normal`) leans by
/// `angle` with its far end towards `towards` (the wrist comes nearer the arm's base).
pub(crate) fn leaned(pose: &Pose, pivot: &Vec3, normal: &Vec3, towards: &Vec3, angle: f64) -> Pose {
    let across = towards - normal * towards.dot(normal);
    let Some(axis) = normal.cross(&across).try_normalize(1e-9) else {
        return *pose;
    };
    let r = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_unchecked(axis), angle);
    let at = pivot + r * (pose.translation.vector - pivot);
    Pose::from_parts(at.into(), r * pose.rotation)
}
