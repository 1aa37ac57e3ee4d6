//! Where a tape lies near its free end: flat on a surface, or wound around a roll.
//!
//! Both give, for a point on the substrate, its coordinates in the tape's frame: the arc
//! length s from the end along the tape (negative beyond the end), the lateral offset from
//! the tape's centre line, and the substrate's normal there. The nail model in `edge.rs`
//! and the wrist camera's tape mask work in these coordinates, so they behave alike on
//! skin and on a roll.

use std::f64::consts::{PI, TAU};

use hal::Vec3;

/// A point in the tape's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Local {
    /// Arc length from the end along the tape, m (negative beyond the end).
    pub s: f64,
    /// Signed offset from the centre line, m (along the normal × inward for a flat edge,
    /// along the axis for a roll).
    pub lateral: f64,
    /// The substrate's outward unit normal there.
    pub normal: Vec3,
    /// The unit direction into the tape there, along the substrate.
    pub inward: Vec3,
}

/// The outer layer of a tape roll: a circle of `radius` about an axis, the free end at
/// `end_angle`. Angles are measured about `axis` from `zero` towards `axis × zero`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollArc {
    /// A point on the axis, at the middle of the tape's width.
    pub axis_point: Vec3,
    /// The axis' unit direction.
    pub axis: Vec3,
    /// Unit direction, perpendicular to the axis, of angle 0.
    pub zero: Vec3,
    /// Radius of the outer layer, m.
    pub radius: f64,
    /// Angle of the free end, rad.
    pub end_angle: f64,
    /// +1 when the tape runs from the end towards growing angles, −1 towards falling ones.
    pub winding: f64,
}

impl RollArc {
    fn radial(&self, angle: f64) -> Vec3 {
        self.zero * angle.cos() + self.axis.cross(&self.zero) * angle.sin()
    }

    /// Angle of `p` about the axis, its offset along the axis and its radial unit vector.
    fn polar(&self, p: &Vec3) -> (f64, f64, Vec3) {
        let r = p - self.axis_point;
        let along = r.dot(&self.axis);
        let radial = r - self.axis * along;
        let side = self.axis.cross(&self.zero);
        let angle = radial.dot(&side).atan2(radial.dot(&self.zero));
        let unit = radial
            .try_normalize(1e-12)
            .unwrap_or_else(|| self.radial(self.end_angle));
        (angle, along, unit)
    }

    fn winding(&self) -> f64 {
        if self.winding < 0.0 { -1.0 } else { 1.0 }
    }

    /// How far into the tape `p` lies as an angle from the end, wrapped into (−π, π].
    fn turned(&self, angle: f64) -> f64 {
        let d = (self.winding() * (angle - self.end_angle)).rem_euclid(TAU);
        if d > PI { d - TAU } else { d }
    }

    /// `p` in the tape's frame; s wraps at half a turn from the end (a nail never gets
    /// round to the far side of a roll lying on a table).
    pub fn local(&self, p: &Vec3) -> Local {
        let (angle, along, normal) = self.polar(p);
        Local {
            s: self.radius * self.turned(angle),
            lateral: along,
            normal,
            inward: self.axis.cross(&normal) * self.winding(),
        }
    }

    /// Arc length from the end to `p` going into the tape, m, in [0, one turn).
    pub fn arc_into(&self, p: &Vec3) -> f64 {
        let (angle, _, _) = self.polar(p);
        self.radius * (self.winding() * (angle - self.end_angle)).rem_euclid(TAU)
    }

    /// Distance of `p` from the axis, m.
    pub fn distance_from_axis(&self, p: &Vec3) -> f64 {
        let r = p - self.axis_point;
        (r - self.axis * r.dot(&self.axis)).norm()
    }

    /// The point on the outer layer at arc length `s` from the end and `lateral` along the
    /// axis.
    pub fn point(&self, s: f64, lateral: f64) -> Vec3 {
        let angle = self.end_angle + self.winding() * s / self.radius;
        self.axis_point + self.axis * lateral + self.radial(angle) * self.radius
    }
}

/// The shape of the substrate under a tape's end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EdgeGeometry {
    /// A plane through the end: the end's middle point, the unit direction into the tape
    /// and the unit normal (perpendicular to it).
    Flat {
        /// The middle of the end line.
        end: Vec3,
        /// Unit direction into the tape.
        inward: Vec3,
        /// Outward unit normal.
        normal: Vec3,
    },
    /// The outer layer of a roll.
    Arc(RollArc),
}

impl EdgeGeometry {
    /// `p` in the tape's frame.
    pub fn local(&self, p: &Vec3) -> Local {
        match self {
            EdgeGeometry::Flat {
                end,
                inward,
                normal,
            } => {
                let r = p - end;
                Local {
                    s: r.dot(inward),
                    lateral: r.dot(&normal.cross(inward)),
                    normal: *normal,
                    inward: *inward,
                }
            }
            EdgeGeometry::Arc(arc) => arc.local(p),
        }
    }

    /// The substrate point at arc length `s` from the end (negative beyond it) and
    /// `lateral` from the centre line.
    pub fn point(&self, s: f64, lateral: f64) -> Vec3 {
        match self {
            EdgeGeometry::Flat {
                end,
                inward,
                normal,
            } => end + inward * s + normal.cross(inward) * lateral,
            EdgeGeometry::Arc(arc) => arc.point(s, lateral),
        }
    }

    /// Longest stretch of tape the frame can describe from the end, m: unbounded on a
    /// plane, half a turn on a roll (where s wraps).
    pub fn reach(&self) -> f64 {
        match self {
            EdgeGeometry::Flat { .. } => f64::INFINITY,
            EdgeGeometry::Arc(arc) => PI * arc.radius,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 20 mm roll along y, its top at z = 0.04, the end 20° past the top towards +x and
    /// the tape running back over the top.
    fn roll() -> RollArc {
        RollArc {
            axis_point: Vec3::new(0.0, 0.0, 0.02),
            axis: Vec3::y(),
            zero: Vec3::z(),
            radius: 0.02,
            end_angle: 20f64.to_radians(),
            winding: -1.0,
        }
    }

    #[test]
    fn on_a_roll_s_is_the_arc_length_from_the_end_and_the_normal_is_radial() {
        let a = roll();
        let end = a.point(0.0, 0.0);
        let t = 20f64.to_radians();
        assert!((end - Vec3::new(0.02 * t.sin(), 0.0, 0.02 + 0.02 * t.cos())).norm() < 1e-12);
        let top = Vec3::new(0.0, 0.004, 0.04);
        let l = a.local(&top);
        assert!(
            (l.s - 0.02 * t).abs() < 1e-12,
            "the top is 20° into the tape"
        );
        assert!((l.lateral - 0.004).abs() < 1e-12);
        assert!((l.normal - Vec3::z()).norm() < 1e-12);
        assert!(
            (l.inward - -Vec3::x()).norm() < 1e-12,
            "into the tape over the top"
        );
        let beyond = a.local(&a.point(-0.003, -0.002));
        assert!((beyond.s + 0.003).abs() < 1e-12 && (beyond.lateral + 0.002).abs() < 1e-12);
        assert!((a.arc_into(&a.point(-0.003, 0.0)) - (TAU * 0.02 - 0.003)).abs() < 1e-12);
        // Points off the surface keep their angle.
        let out = a.local(&(a.axis_point + (a.point(0.01, 0.0) - a.axis_point) * 1.5));
        assert!((out.s - 0.01).abs() < 1e-12);
    }

    #[test]
    fn a_flat_edge_measures_along_and_across_its_plane() {
        let g = EdgeGeometry::Flat {
            end: Vec3::new(1.0, 0.0, 0.0),
            inward: -Vec3::x(),
            normal: Vec3::z(),
        };
        let l = g.local(&Vec3::new(0.99, 0.002, 0.0005));
        assert!((l.s - 0.01).abs() < 1e-12);
        assert!((l.lateral.abs() - 0.002).abs() < 1e-12);
        assert!((g.point(l.s, l.lateral) - Vec3::new(0.99, 0.002, 0.0)).norm() < 1e-12);
        assert_eq!(g.reach(), f64::INFINITY);
        assert!((EdgeGeometry::Arc(roll()).reach() - PI * 0.02).abs() < 1e-15);
    }
}
