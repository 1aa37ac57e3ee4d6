//! CheckBlackboard: succeeds when a key holds an expected value.

use crate::leaf::{Ctx, Leaf};
use crate::manifest::{NodeManifest, PLAIN_FAILURE};
use crate::registry::{Registry, RegistryError};
use crate::status::{NodeResult, Status};
use crate::value::Value;

crate::leaf_ports! {
    /// CheckBlackboard: its ports are all it holds.
    struct CheckBlackboard {
        /// The key to check, "{key}".
        key: in Value, required;
        /// The value it must hold.
        expected: in Value, required;
    }
}

impl<W: ?Sized> Leaf<W> for CheckBlackboard {
    fn on_start(&mut self, cx: &mut Ctx<'_, W>) -> NodeResult {
        let v = self.key(cx)?;
        let e = self.expected(cx)?;
        Ok(if v.loosely_equals(&e) {
            Status::Success
        } else {
            Status::Failure
        })
    }
}

pub(super) fn register<W: ?Sized + 'static>(r: &mut Registry<W>) -> Result<(), RegistryError> {
    let m = NodeManifest::condition(
        "CheckBlackboard",
        "Succeeds when `key` holds `expected` (numbers compare by value).",
    )
    .failure(PLAIN_FAILURE.code, "the key holds another value")
    .ports(CheckBlackboard::specs());
    r.register(m, CheckBlackboard::bind)
}
