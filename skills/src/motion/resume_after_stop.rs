//! ResumeAfterStop: go on after a transient safety stop, when the envelope's resume rule
//! holds (`hal::Hal::resume_after_stop`: the stop was one of the force sensing, the
//! transient has passed, the arms are still, the hand arm's own force estimate says it is
//! off the skin and the F/T agrees with it).
//!
//! Put it first in an attempt that a `Retry` repeats: with nothing stopped it succeeds at
//! once; after a stop it asks the envelope every tick for up to `wait`, and fails with
//! `safety` and the envelope's reason when the rule does not hold by then — a real
//! contact reads like a spike, so when in doubt the robot stays stopped.
//!
//! An arm that reports a fault (its link lost: the controller stopped it) is waited for
//! the same way: the attempt goes on only once every arm reports healthy again, within
//! `wait`. Without the wait a Retry spent its attempts in the milliseconds the link was
//! down, each refused at once (`redress eval faults`, `comm_blip`).

use std::time::Duration;

use bt_core::{Ctx, Failure, Leaf, NodeManifest, NodeResult, Registry, RegistryError, Status};
use hal::{ArmId, Health};

use crate::Robot;

/// Node type name in tree files.
pub const NAME: &str = "ResumeAfterStop";

bt_core::leaf_ports! {
    /// ResumeAfterStop's ports.
    struct Ports {
        /// How long to keep asking before giving up.
        wait: in Duration = Duration::from_secs(2), range(0.0..=60.0);
    }
}

struct ResumeAfterStop {
    ports: Ports,
    since: Duration,
    /// An arm this attempt waited for, and why it was down.
    waited: Option<(ArmId, String)>,
}

/// The first arm that reports a fault, and its reason.
fn arm_down(cx: &mut Ctx<'_, Robot>) -> Option<(ArmId, String)> {
    [ArmId::Hand, ArmId::Gripper]
        .into_iter()
        .find_map(|id| match cx.world.arm(id).ok()?.health() {
            Health::Fault(why) => Some((id, why)),
            Health::Ok | Health::Stale { .. } => None,
        })
}

impl ResumeAfterStop {
    fn ask(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let late = cx.now().saturating_sub(self.since) >= self.ports.wait(cx)?;
        if let Some((id, why)) = arm_down(cx) {
            if late {
                return Err(Failure::new(
                    "safety",
                    format!("the robot stays stopped: the {id:?} arm is down ({why})"),
                ));
            }
            self.waited = Some((id, why));
            return Ok(Status::Running);
        }
        if let Some((id, why)) = self.waited.take() {
            cx.log(&format!(
                "the {id:?} arm reports healthy again (it was: {why})"
            ));
        }
        let Some(stop) = cx.world.safety_fault() else {
            return Ok(Status::Success);
        };
        match cx.world.resume_after_stop() {
            Ok(()) => {
                cx.log(&format!("resumed after a transient stop ({stop})"));
                Ok(Status::Success)
            }
            Err(e) if late => Err(Failure::new(
                "safety",
                format!("the robot stays stopped: {e}"),
            )),
            Err(_) => Ok(Status::Running),
        }
    }
}

impl Leaf<Robot> for ResumeAfterStop {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.since = cx.now();
        self.waited = None;
        self.ask(cx)
    }

    fn on_running(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.ask(cx)
    }
}

/// The ResumeAfterStop manifest.
pub fn manifest() -> NodeManifest {
    NodeManifest::action(
        NAME,
        "Succeeds at once when nothing is stopped; after a safety stop, asks the envelope to \
         resume every tick for up to `wait` and succeeds when its resume rule holds (a stop \
         of the force sensing that has passed, the arms still, the hand off the skin by its \
         own force estimate and the F/T agreeing), else fails with `safety`. An arm that \
         reports a fault (a lost link) is waited for, up to `wait`, the same way.",
    )
    .failure(
        "safety",
        "the robot stays stopped after `wait` (the text gives the envelope's reason)",
    )
    .asynchronous()
    .ports(Ports::specs())
}

/// Register ResumeAfterStop.
pub fn register(r: &mut Registry<Robot>) -> Result<(), RegistryError> {
    r.register(manifest(), |p| {
        Ok(ResumeAfterStop {
            ports: Ports::bind(p)?,
            since: Duration::ZERO,
            waited: None,
        })
    })
}
