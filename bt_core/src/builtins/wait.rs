//! Wait: stays Running for a duration of tree time, then succeeds.

use std::time::Duration;

use crate::leaf::{Ctx, Leaf};
use crate::manifest::{NodeManifest, PortSpec};
use crate::ports::Input;
use crate::registry::{Registry, RegistryError};
use crate::status::{NodeResult, Status};
use crate::value::PortType;

struct Wait {
    duration: Input<Duration>,
    until: Duration,
}

impl<W> Leaf<W> for Wait {
    fn on_start(&mut self, cx: &mut Ctx<'_, W>) -> NodeResult {
        let d = cx.get(&self.duration)?;
        self.until = cx.now().saturating_add(d);
        self.on_running(cx)
    }
    fn on_running(&mut self, cx: &mut Ctx<'_, W>) -> NodeResult {
        Ok(if cx.now() >= self.until {
            Status::Success
        } else {
            Status::Running
        })
    }
}

pub(super) fn register<W: 'static>(r: &mut Registry<W>) -> Result<(), RegistryError> {
    let m = NodeManifest::action(
        "Wait",
        "Runs for the given duration of tree time, then succeeds.",
    )
    .asynchronous()
    .port(
        PortSpec::input(
            "duration",
            PortType::Duration,
            "How long to wait, e.g. \"500ms\".",
        )
        .required(),
    );
    r.register(m, |p| {
        Ok(Wait {
            duration: p.input("duration")?,
            until: Duration::ZERO,
        })
    })
}
