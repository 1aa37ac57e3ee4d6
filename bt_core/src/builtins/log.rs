//! Log: sends a message to the tree's observers.

use std::sync::Arc;

use crate::leaf::{Ctx, Leaf};
use crate::manifest::{NodeManifest, PortSpec};
use crate::ports::Input;
use crate::registry::{Registry, RegistryError};
use crate::status::{NodeResult, Status};
use crate::value::{PortType, Value};

struct Log {
    message: Input<Arc<str>>,
    value: Input<Value>,
}

impl<W> Leaf<W> for Log {
    fn on_start(&mut self, cx: &mut Ctx<'_, W>) -> NodeResult {
        let message = cx.get(&self.message)?;
        match cx.try_get(&self.value)? {
            Some(v) => cx.log(&format!("{message} {v}")),
            None => cx.log(&message),
        }
        Ok(Status::Success)
    }
}

pub(super) fn register<W: 'static>(r: &mut Registry<W>) -> Result<(), RegistryError> {
    let m = NodeManifest::action(
        "Log",
        "Sends a message (and optionally a value) to the observers; succeeds.",
    )
    .port(PortSpec::input("message", PortType::Str, "Text to log.").required())
    .port(PortSpec::input(
        "value",
        PortType::Any,
        "A value to append, usually \"{key}\".",
    ));
    r.register(m, |p| {
        Ok(Log {
            message: p.input("message")?,
            value: p.input("value")?,
        })
    })
}
