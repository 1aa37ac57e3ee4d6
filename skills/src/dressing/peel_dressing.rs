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
//! The F/T sensor (zeroed by GraspTape with the flap slack) reads the flap's tension T;
//! the skin feels its normal part, estimated as T·sin θ. Above 80 % of `skin_load_limit`
//! the node halves the speed (down to 1 mm/s: the adhesive's peel force falls with the
//! rate) and raises the angle by 15° (up to 175°: less of T pulls the skin, and Kendall's
//! force falls; the flap turns at 15°/s), at most every 0.5 s; above the limit it stops
//! advancing until the load falls, and gives up with `skin_load` after 5 s. When T
//! exceeds 80 % of `force_limit` (the envelope stops at 100 %) the front is not keeping
//! up with the grip, and the node waits for it. At the end the hand lifts the dressing 3
//! cm. Outputs: peak peel force and skin load (estimated, N), removed length (mm, from
//! the tape inspection where the robot has one) and whether the gauze came off.

use std::sync::Arc;
use std::time::Duration;

use bt_core::{Ctx, Failure, Leaf, NodeManifest, NodeResult, Registry, RegistryError, Status};
use hal::{ArmCommand, ArmId, CartesianTrajectory, ControlMode, Motion, Pose, Vec3};

use crate::Robot;
use crate::checks::{FORCE_LIMIT, SKIN_LOAD, point};
use crate::fail;
use crate::motion::straight::{hold_on_halt, progress, straight};
use crate::sensing::ft::ft_force;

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

bt_core::leaf_ports! {
    /// PeelDressing's ports.
    struct Ports {
        /// The tape's end [x, y, z].
        tape_end: in Arc<[f64]>, required, unit("m"), check(point -> Vec3);
        /// Direction from the end into the tape.
        inward: in Arc<[f64]>, required, check(point -> Vec3);
        /// The skin's outward normal at the end.
        normal: in Arc<[f64]>, required, check(point -> Vec3);
        /// Where the hand holds the flap, from the end (GraspTape's depth_mm).
        grip_mm: in f64 = 3.0, unit("mm"), range(0.0..=50.0);
        /// How far the end is already lifted (ScratchTapeEdge's erl_mm); default: grip_mm.
        lifted_mm: in f64, if_written, unit("mm"), range(0.0..=1000.0);
        /// The tape's length.
        length_mm: in f64, required, unit("mm"), range(5.0..=1000.0);
        /// Peel angle.
        angle_deg: in f64 = 150.0, unit("°"), range(90.0..=180.0);
        /// Speed of the peel front.
        speed_mm_s: in f64 = 5.0, unit("mm/s"), range(0.5..=20.0);
        /// Force limit on the hand.
        force_limit: in f64 = 10.0, unit("N"), range(FORCE_LIMIT);
        /// Largest estimated pull on the skin.
        skin_load_limit: in f64 = 2.0, unit("N"), range(SKIN_LOAD);
        /// Largest flap tension.
        peak_peel_force: out f64, unit("N");
        /// Largest estimated skin load.
        peak_skin_load: out f64, unit("N");
        /// Length of tape that came off.
        removed_mm: out f64, unit("mm");
        /// Whether the gauze came off.
        gauze_removed: out bool;
    }
}

struct PeelDressing {
    ports: Ports,
    peel: Option<Peel>,
}

impl PeelDressing {
    fn begin(&self, cx: &mut Ctx<'_, Robot>) -> Result<Peel, Failure> {
        let p = &self.ports;
        let end = p.tape_end(cx)?;
        let n = p
            .normal(cx)?
            .try_normalize(1e-9)
            .ok_or_else(|| Failure::port("normal", "is zero"))?;
        let inward = p.inward(cx)?;
        let u = (inward - n * inward.dot(&n))
            .try_normalize(1e-9)
            .ok_or_else(|| Failure::port("inward", "runs along the normal"))?;
        let grip = p.grip_mm(cx)? * 1e-3;
        let lifted = p.lifted_mm(cx)?.map_or(grip, |v| v * 1e-3);
        let length = p.length_mm(cx)? * 1e-3;
        let angle = p.angle_deg(cx)?.to_radians();
        let speed = p.speed_mm_s(cx)? * 1e-3;
        let force_limit = p.force_limit(cx)?;
        let skin_limit = p.skin_load_limit(cx)?;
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
        cx.set(&self.ports.peak_peel_force, p.peak_force)?;
        cx.set(&self.ports.peak_skin_load, p.peak_load)?;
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
        cx.set(&self.ports.removed_mm, r.detached * 1e3)?;
        cx.set(&self.ports.gauze_removed, r.gauze_removed)?;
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
                cx.set(&self.ports.peak_peel_force, p.peak_force)?;
                cx.set(&self.ports.peak_skin_load, p.peak_load)?;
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

/// The PeelDressing manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Peels the held tape and the gauze under it off the skin: the peel front moves at \
         `speed_mm_s` with the flap at `angle_deg` (180° folded back over the tape), low \
         over the skin, until `length_mm` is off. Slows and steepens when the estimated \
         skin load nears `skin_load_limit`, gives up with `skin_load` above it; writes the \
         peak peel force and skin load, the removed length and whether the gauze came off.",
    )
    .failure("incomplete", "less than `length_mm` minus 2 mm came off")
    .failure(
        "skin_load",
        "the estimated skin load stayed above `skin_load_limit` at the slowest, steepest peel",
    )
    .failures([fail::SAFETY, fail::UNREACHABLE, fail::STOPPED, fail::HAL])
    .asynchronous()
    .ports(Ports::specs())
}

/// Register PeelDressing.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), |p| {
        Ok(PeelDressing {
            ports: Ports::bind(p)?,
            peel: None,
        })
    })
}
