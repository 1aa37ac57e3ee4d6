//! PeelDressing: peel the held tape and the gauze under it off the skin, the peel front
//! moving at a commanded speed and the flap held at a commanded peel angle, low over the
//! skin.
//!
//! The tape lies from its end E along u on the skin (normal n); the hand holds the flap
//! `grip_mm` from E (GraspTape). With the front at s from the end, a flap pulled at peel
//! angle θ (180°: folded back over the stuck tape; 90°: straight up) runs from the front
//! along d(θ) = −cos θ·u + sin θ·n, so the grip is at E + u·s + (s − grip)·d(θ); the
//! front starts at `lifted_mm`, where the nail left it. The node
//! moves the front's aim s on at `speed_mm_s` and the grip with it, under position
//! control, until s has passed the tape's `length_mm` and the flap has gone slack (the
//! tape came free; the real front lags the aim when it peels slower), or s is 50 mm past.
//!
//! The F/T sensor (zeroed by GraspTape with the flap slack) reads the flap's tension T; the skin feels its
//! normal part, estimated as T·sin θ. Above 80 % of `skin_load_limit` the node halves the
//! speed (down to 1 mm/s: the adhesive's peel force falls with the rate) and raises the
//! angle by 15° (up to 175°: less of T pulls the skin, and Kendall's force falls; the flap
//! turns at 15°/s), at most every 0.5 s; above the limit it stops advancing until the load
//! falls, and gives up with `skin_load` after 5 s. When T exceeds 80 % of `force_limit` (the envelope stops at 100 %) the front is
//! not keeping up with the grip, and the node waits for it. At the end the hand lifts the
//! dressing 3 cm. Outputs: peak peel force and skin load (estimated, N), removed length
//! (mm, from the tape inspection where the robot has one) and whether the gauze came off.
//! Failure codes: `incomplete` (less than the length minus 2 mm came off), `skin_load`,
//! `safety`, `unreachable`, `stopped`, `hal`, `port`.

use std::sync::Arc;
use std::time::Duration;

use bt_core::{
    BuildError, Ctx, Failure, Input, Leaf, NodeManifest, NodeResult, Output, PortBindings,
    PortSpec, PortType, Registry, RegistryError, Status,
};
use hal::{ArmCommand, ArmId, CartesianTrajectory, ControlMode, Motion, Pose, Vec3};

use crate::Robot;
use crate::fail::{self, check_literal, in_range, point, positive_force, read};
use crate::motion::straight::{hold_on_halt, progress, straight};
use crate::sensing::ft_force;

/// Node type name in tree files.
pub const NAME: &str = "PeelDressing";

/// Slowest front speed the node slows to, m/s.
const SLOWEST: f64 = 0.001;
/// Highest peel angle the node adapts to, rad.
const STEEPEST: f64 = 175.0 * std::f64::consts::PI / 180.0;
/// Fastest change of the peel angle, rad/s.
const ANGLE_RATE: f64 = 15.0 * std::f64::consts::PI / 180.0;
/// Share of a limit that starts adapting.
const CAUTION: f64 = 0.8;
/// Least time between two adaptations.
const ADAPT_EVERY: Duration = Duration::from_millis(500);
/// Longest the skin load may stay above its limit while the flap turns steeper (from 90°
/// to 175° takes under 6 s).
const OVERLOAD: Duration = Duration::from_secs(5);
/// The front is aimed at least this far past the tape's length, m.
const OVERRUN: f64 = 0.005;
/// …and at most this far, while the flap still pulls, m.
const FURTHEST: f64 = 0.05;
/// A flap pulling less than this has come free, N.
const FREE: f64 = 0.3;
/// Speed of the move to the peel's start, m/s.
const START_SPEED: f64 = 0.005;
/// Lift at the end, m.
const LIFT: f64 = 0.03;
const SAMPLE: Duration = Duration::from_millis(10);

#[derive(Clone, Copy, Debug)]
struct Peel {
    end: Vec3,
    u: Vec3,
    n: Vec3,
    grip: f64,
    length: f64,
    /// Where the front is aimed, m from the end.
    s: f64,
    speed: f64,
    angle: f64,
    /// The angle being turned to, rad.
    aim_angle: f64,
    skin_limit: f64,
    force_limit: f64,
    orientation: nalgebra::UnitQuaternion<f64>,
    last: Duration,
    adapted: Duration,
    overloaded: Option<Duration>,
    peak_force: f64,
    peak_load: f64,
    /// Tool point to the pinch, m (the pad ahead along the tool's z).
    pad: Vec3,
    starting: bool,
    lifting: bool,
}

impl Peel {
    /// Where the tool goes for the front at `s`: the pinch on the flap at the angle.
    fn tool_at(&self, s: f64) -> Vec3 {
        let d = -self.u * self.angle.cos() + self.n * self.angle.sin();
        self.end + self.u * s + d * (s - self.grip).max(0.0) - self.pad
    }
}

struct PeelDressing {
    tape_end: Input<Arc<[f64]>>,
    inward: Input<Arc<[f64]>>,
    normal: Input<Arc<[f64]>>,
    grip_mm: Input<f64>,
    lifted_mm: Input<f64>,
    length_mm: Input<f64>,
    angle_deg: Input<f64>,
    speed_mm_s: Input<f64>,
    force_limit: Input<f64>,
    skin_load_limit: Input<f64>,
    peak_peel_force: Output<f64>,
    peak_skin_load: Output<f64>,
    removed_mm: Output<f64>,
    gauze_removed: Output<bool>,
    peel: Option<Peel>,
}

impl PeelDressing {
    fn begin(&self, cx: &mut Ctx<'_, Robot>) -> Result<Peel, Failure> {
        let end = read(cx, &self.tape_end, point)?;
        let n = read(cx, &self.normal, point)?
            .try_normalize(1e-9)
            .ok_or_else(|| fail::port("normal", "is zero"))?;
        let inward = read(cx, &self.inward, point)?;
        let u = (inward - n * inward.dot(&n))
            .try_normalize(1e-9)
            .ok_or_else(|| fail::port("inward", "runs along the normal"))?;
        let grip = read(cx, &self.grip_mm, in_range(0.0, 50.0, "mm"))? * 1e-3;
        let lifted = match cx.get(&self.lifted_mm) {
            Ok(v) => {
                in_range(0.0, 1000.0, "mm")(&v).map_err(|w| fail::port("lifted_mm", w))? * 1e-3
            }
            Err(_) => grip,
        };
        let length = read(cx, &self.length_mm, in_range(5.0, 1000.0, "mm"))? * 1e-3;
        let angle = read(cx, &self.angle_deg, in_range(90.0, 180.0, "°"))?.to_radians();
        let speed = read(cx, &self.speed_mm_s, in_range(0.5, 20.0, "mm/s"))? * 1e-3;
        let force_limit = read(cx, &self.force_limit, positive_force)?;
        let skin_limit = read(cx, &self.skin_load_limit, positive_force)?;
        if let Some(why) = cx.world.safety_fault() {
            return Err(Failure::new("safety", format!("motion refused: {why}")));
        }
        let force_limit = cx.world.set_force_limit(force_limit).map_err(fail::hal)?;
        let arm = cx.world.arm(ArmId::Hand).map_err(fail::hal)?;
        let tool = arm.state().tool;
        let pad = tool.rotation * Vec3::z() * arm.pad();
        // The front starts where the grip's current place says it is, at this angle.
        let now = cx.now();
        let mut peel = Peel {
            end,
            u,
            n,
            grip,
            length,
            s: grip,
            speed,
            angle,
            aim_angle: angle,
            skin_limit,
            force_limit,
            orientation: tool.rotation,
            last: now,
            adapted: now,
            overloaded: None,
            peak_force: 0.0,
            peak_load: 0.0,
            pad,
            starting: true,
            lifting: false,
        };
        // The front is where the lifting left it (or, not told, at the grip).
        peel.s = lifted.max(grip);
        Ok(peel)
    }

    fn command(cx: &mut Ctx<'_, Robot>, p: &Peel, from: Vec3, to: Vec3) -> Result<(), Failure> {
        let pose = |x: Vec3| Pose::from_parts(x.into(), p.orientation);
        let t = CartesianTrajectory::straight(pose(from), pose(to), SAMPLE, SAMPLE)
            .map_err(|e| Failure::new("stopped", e.to_string()))?;
        cx.world
            .arm(ArmId::Hand)
            .and_then(|a| {
                a.command(ArmCommand::Follow {
                    trajectory: t,
                    mode: ControlMode::Position,
                })
            })
            .map_err(fail::hal)
    }

    fn finish(&self, cx: &mut Ctx<'_, Robot>, p: &Peel) -> NodeResult {
        cx.set(&self.peak_peel_force, p.peak_force)?;
        cx.set(&self.peak_skin_load, p.peak_load)?;
        let report = cx
            .world
            .tape_inspector()
            .and_then(|i| i.dressing())
            .ok()
            .flatten();
        let Some(r) = report else {
            cx.log("dressing peeled (no inspection to measure it)");
            return Ok(Status::Success);
        };
        cx.set(&self.removed_mm, r.detached * 1e3)?;
        cx.set(&self.gauze_removed, r.gauze_removed)?;
        cx.log(&format!(
            "peeled {:.0} of {:.0} mm, gauze {}, peak peel force {:.2} N, skin load {:.2} N",
            r.detached * 1e3,
            r.length * 1e3,
            if r.gauze_removed { "off" } else { "still on" },
            p.peak_force,
            p.peak_load
        ));
        if r.detached < r.length - 0.002 {
            return Err(Failure::new(
                "incomplete",
                format!(
                    "{:.0} of {:.0} mm of tape came off",
                    r.detached * 1e3,
                    r.length * 1e3
                ),
            ));
        }
        Ok(Status::Success)
    }

    fn tick(&mut self, cx: &mut Ctx<'_, Robot>, p: &mut Peel) -> NodeResult {
        let motion = progress(cx, ArmId::Hand)?;
        if p.starting {
            if motion.is_none() {
                return Ok(Status::Running);
            }
            p.starting = false;
            p.last = cx.now();
        }
        if p.lifting {
            return match motion {
                Some(Motion::Done) => self.finish(cx, p),
                _ => Ok(Status::Running),
            };
        }
        let now = cx.now();
        let dt = now.saturating_sub(p.last).as_secs_f64();
        p.last = now;
        let tension = ft_force(cx)?;
        let load = tension * p.angle.sin();
        p.peak_force = p.peak_force.max(tension);
        p.peak_load = p.peak_load.max(load);
        if load > CAUTION * p.skin_limit && now.saturating_sub(p.adapted) >= ADAPT_EVERY {
            p.speed = (p.speed / 2.0).max(SLOWEST);
            p.aim_angle = (p.aim_angle + 15f64.to_radians()).min(STEEPEST);
            p.adapted = now;
            cx.log(&format!(
                "skin load {load:.2} N: slowing to {:.1} mm/s, turning to {:.0}°",
                p.speed * 1e3,
                p.aim_angle.to_degrees()
            ));
        }
        // The flap turns about the front gradually: a jump of the grip would snatch it.
        let turn = ANGLE_RATE * dt;
        p.angle += (p.aim_angle - p.angle).clamp(-turn, turn);
        let overloaded = load > p.skin_limit;
        match (overloaded, p.overloaded) {
            (true, None) => p.overloaded = Some(now),
            (true, Some(since)) if now.saturating_sub(since) > OVERLOAD => {
                cx.world
                    .arm(ArmId::Hand)
                    .and_then(|a| a.command(ArmCommand::Hold))
                    .map_err(fail::hal)?;
                cx.set(&self.peak_peel_force, p.peak_force)?;
                cx.set(&self.peak_skin_load, p.peak_load)?;
                return Err(Failure::new(
                    "skin_load",
                    format!(
                        "the skin load stayed above {:.2} N for {:.1} s at the slowest, steepest peel",
                        p.skin_limit,
                        OVERLOAD.as_secs_f64()
                    ),
                ));
            }
            (false, _) => p.overloaded = None,
            _ => {}
        }
        // The front is behind the grip when the tension nears the limit: let it catch up.
        let waiting = overloaded || tension > CAUTION * p.force_limit;
        let from = p.tool_at(p.s);
        if !waiting {
            p.s += p.speed * dt;
        }
        // Past the tape's length the front may still lag behind the aim: go on until the
        // flap goes slack (the tape came free) or the aim is far past the end.
        let free = tension < FREE;
        if (p.s >= p.length + OVERRUN && free) || p.s >= p.length + FURTHEST {
            p.lifting = true;
            let tool = cx.world.arm(ArmId::Hand).map_err(fail::hal)?.state().tool;
            let up = Pose::from_parts((tool.translation.vector + p.n * LIFT).into(), tool.rotation);
            straight(cx, ArmId::Hand, up, 0.02, "lifting the dressing")?;
            return Ok(Status::Running);
        }
        Self::command(cx, p, from, p.tool_at(p.s))?;
        Ok(Status::Running)
    }
}

impl Leaf<Robot> for PeelDressing {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.peel = None;
        let p = self.begin(cx)?;
        // First to the grip's place for the start of the peel, at the commanded angle.
        let to = Pose::from_parts(p.tool_at(p.s).into(), p.orientation);
        straight(cx, ArmId::Hand, to, START_SPEED, "the peel's start")?;
        self.peel = Some(p);
        Ok(Status::Running)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let Some(mut p) = self.peel.take() else {
            return Err(Failure::new("stopped", "no peel in progress"));
        };
        let status = self.tick(cx, &mut p)?;
        if status == Status::Running {
            self.peel = Some(p);
        }
        Ok(status)
    }

    fn on_halted(&mut self, cx: &mut Ctx<'_, Robot>) {
        if self.peel.take().is_some() {
            hold_on_halt(cx, ArmId::Hand);
        }
    }
}

fn build(p: &PortBindings<'_>) -> Result<PeelDressing, BuildError> {
    for name in ["tape_end", "inward", "normal"] {
        check_literal(p, name, point)?;
    }
    check_literal(p, "grip_mm", in_range(0.0, 50.0, "mm"))?;
    check_literal(p, "length_mm", in_range(5.0, 1000.0, "mm"))?;
    check_literal(p, "lifted_mm", in_range(0.0, 1000.0, "mm"))?;
    check_literal(p, "angle_deg", in_range(90.0, 180.0, "°"))?;
    check_literal(p, "speed_mm_s", in_range(0.5, 20.0, "mm/s"))?;
    check_literal(p, "force_limit", positive_force)?;
    check_literal(p, "skin_load_limit", positive_force)?;
    Ok(PeelDressing {
        tape_end: p.input("tape_end")?,
        inward: p.input("inward")?,
        normal: p.input("normal")?,
        grip_mm: p.input("grip_mm")?,
        lifted_mm: p.input("lifted_mm")?,
        length_mm: p.input("length_mm")?,
        angle_deg: p.input("angle_deg")?,
        speed_mm_s: p.input("speed_mm_s")?,
        force_limit: p.input("force_limit")?,
        skin_load_limit: p.input("skin_load_limit")?,
        peak_peel_force: p.output("peak_peel_force")?,
        peak_skin_load: p.output("peak_skin_load")?,
        removed_mm: p.output("removed_mm")?,
        gauze_removed: p.output("gauze_removed")?,
        peel: None,
    })
}

/// The PeelDressing manifest.
pub fn manifest() -> NodeManifest {
    let list = |name, doc| PortSpec::input(name, PortType::FloatList, doc).required();
    let float = |name, doc| PortSpec::input(name, PortType::Float, doc);
    NodeManifest::action(
        NAME,
        "Peels the held tape and the gauze under it off the skin: the peel front moves at \
         `speed_mm_s` with the flap at `angle_deg` (180° folded back over the tape), low \
         over the skin, until `length_mm` is off. Slows and steepens when the estimated \
         skin load nears `skin_load_limit`, gives up with `skin_load` above it; writes the \
         peak peel force and skin load, the removed length and whether the gauze came off.",
    )
    .asynchronous()
    .port(list("tape_end", "The tape's end [x, y, z], m."))
    .port(list("inward", "Direction from the end into the tape."))
    .port(list("normal", "The skin's outward normal at the end."))
    .port(
        float(
            "grip_mm",
            "Where the hand holds the flap, from the end, mm (GraspTape's depth_mm).",
        )
        .default(3.0),
    )
    .port(float(
        "lifted_mm",
        "How far the end is already lifted (ScratchTapeEdge's erl_mm), mm; default: grip_mm.",
    ))
    .port(float("length_mm", "The tape's length, mm.").required())
    .port(float("angle_deg", "Peel angle, 90–180°.").default(150.0))
    .port(float("speed_mm_s", "Speed of the peel front, mm/s.").default(5.0))
    .port(float("force_limit", "Force limit on the hand, N.").default(10.0))
    .port(float("skin_load_limit", "Largest estimated pull on the skin, N.").default(2.0))
    .port(PortSpec::output(
        "peak_peel_force",
        PortType::Float,
        "Largest flap tension, N.",
    ))
    .port(PortSpec::output(
        "peak_skin_load",
        PortType::Float,
        "Largest estimated skin load, N.",
    ))
    .port(PortSpec::output(
        "removed_mm",
        PortType::Float,
        "Length of tape that came off, mm.",
    ))
    .port(PortSpec::output(
        "gauze_removed",
        PortType::Bool,
        "Whether the gauze came off.",
    ))
}

/// Register PeelDressing.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), build)
}
