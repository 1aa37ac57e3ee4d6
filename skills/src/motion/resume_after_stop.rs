//! ResumeAfterStop: go on after a transient safety stop, when the envelope's resume rule
//! holds (`hal::Hal::resume_after_stop`: the stop was one of the force sensing, the
//! transient has passed, the arms are still, the hand arm's own force estimate says it is
//! off the skin and the F/T agrees with it).
//!
//! Put it first in an attempt that a `Retry` repeats: with nothing stopped it succeeds at
//! once; after a stop it asks the envelope every tick for up to `wait`, and fails with
//! `safety` and the envelope's reason when the rule does not hold by then — a real
//! contact reads like a spike, so when in doubt the robot stays stopped.

use std::time::Duration;

use bt_core::{Ctx, Failure, Leaf, NodeManifest, NodeResult, Registry, RegistryError, Status};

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
}

impl ResumeAfterStop {
    fn ask(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        let Some(stop) = cx.world.safety_fault() else {
            return Ok(Status::Success);
        };
        match cx.world.resume_after_stop() {
            Ok(()) => {
                cx.log(&format!("resumed after a transient stop ({stop})"));
                Ok(Status::Success)
            }
            Err(e) if cx.now().saturating_sub(self.since) >= self.ports.wait(cx)? => Err(
                Failure::new("safety", format!("the robot stays stopped: {e}")),
            ),
            Err(_) => Ok(Status::Running),
        }
    }
}

impl Leaf<Robot> for ResumeAfterStop {
    fn on_start(&mut self, cx: &mut Ctx<'_, Robot>) -> NodeResult {
        self.since = cx.now();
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
         own force estimate and the F/T agreeing), else fails with `safety`.",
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
        })
    })
}
