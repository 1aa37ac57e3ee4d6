//! SetBlackboard: writes a value to a key.

use crate::leaf::{Ctx, Leaf};
use crate::manifest::{NodeManifest, PortSpec};
use crate::ports::{Input, Output};
use crate::registry::{Registry, RegistryError};
use crate::status::{NodeResult, Status};
use crate::value::{PortType, Value};

struct SetBlackboard {
    value: Input<Value>,
    key: Output<Value>,
}

impl<W> Leaf<W> for SetBlackboard {
    fn on_start(&mut self, cx: &mut Ctx<'_, W>) -> NodeResult {
        let v = cx.get(&self.value)?;
        cx.set(&self.key, v)?;
        Ok(Status::Success)
    }
}

pub(super) fn register<W: 'static>(r: &mut Registry<W>) -> Result<(), RegistryError> {
    let m = NodeManifest::action(
        "SetBlackboard",
        "Writes `value` (a literal or another key) to `key`; succeeds.",
    )
    .port(PortSpec::output("key", PortType::Any, "Destination, \"{key}\".").required())
    .port(PortSpec::input("value", PortType::Any, "Value to write.").required());
    r.register(m, |p| {
        Ok(SetBlackboard {
            value: p.input("value")?,
            key: p.output("key")?,
        })
    })
}
