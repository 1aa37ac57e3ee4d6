//! CheckBlackboard: succeeds when a key holds an expected value.

use crate::leaf::{Ctx, Leaf};
use crate::manifest::{NodeManifest, PortSpec};
use crate::ports::Input;
use crate::registry::{Registry, RegistryError};
use crate::status::{NodeResult, Status};
use crate::value::{PortType, Value};

struct CheckBlackboard {
    key: Input<Value>,
    expected: Input<Value>,
}

impl<W> Leaf<W> for CheckBlackboard {
    fn on_start(&mut self, cx: &mut Ctx<'_, W>) -> NodeResult {
        let v = cx.get(&self.key)?;
        let e = cx.get(&self.expected)?;
        Ok(if v.loosely_equals(&e) {
            Status::Success
        } else {
            Status::Failure
        })
    }
}

pub(super) fn register<W: 'static>(r: &mut Registry<W>) -> Result<(), RegistryError> {
    let m = NodeManifest::condition(
        "CheckBlackboard",
        "Succeeds when `key` holds `expected` (numbers compare by value).",
    )
    .port(PortSpec::input("key", PortType::Any, "The key to check, \"{key}\".").required())
    .port(PortSpec::input("expected", PortType::Any, "The value it must hold.").required());
    r.register(m, |p| {
        Ok(CheckBlackboard {
            key: p.input("key")?,
            expected: p.input("expected")?,
        })
    })
}
