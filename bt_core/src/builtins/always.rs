//! AlwaysSuccess and AlwaysFailure.

use crate::leaf::{Ctx, Leaf};
use crate::manifest::{NodeManifest, PLAIN_FAILURE};
use crate::registry::{Registry, RegistryError};
use crate::status::{NodeResult, Status};

/// Returns a fixed status.
struct Always(Status);

impl<W: ?Sized> Leaf<W> for Always {
    fn on_start(&mut self, _cx: &mut Ctx<'_, W>) -> NodeResult {
        Ok(self.0)
    }
}

pub(super) fn register<W: ?Sized + 'static>(r: &mut Registry<W>) -> Result<(), RegistryError> {
    r.register(
        NodeManifest::action("AlwaysSuccess", "Succeeds immediately."),
        |_| Ok(Always(Status::Success)),
    )?;
    r.register(
        NodeManifest::action("AlwaysFailure", "Fails immediately.").failures([PLAIN_FAILURE]),
        |_| Ok(Always(Status::Failure)),
    )
}
