//! Preflight: before a real robot moves, whether it can run what it is asked to — the
//! devices the tree uses configured and nothing it needs only the simulator has, every
//! configured device open, healthy and streaming at its rate, the rig calibrated and the
//! force limits set — as a checklist of items that pass or fail, each line giving the
//! value next to its limit (`redress check`, and `redress run --hal` and the console's
//! runs of `redress serve --hal` before they start).

mod calibration;
mod checklist;
mod configured;
mod exist;
mod force_limits;
mod streams;
mod target;
mod uses;

use hal_drivers::config::HalConfig;

pub use checklist::{Checklist, Item, Line};
pub use force_limits::Ceiling;
pub use streams::MIN_RATE_FRACTION;
pub use target::Target;
pub use uses::{Use, User, devices_used};

use crate::error::Error;

/// Check `config` for `target`: every item, whatever the ones before found. Opens every
/// configured device for a few seconds at most and closes them again.
pub fn preflight(config: &HalConfig, target: &Target<'_>) -> Result<Checklist, Error> {
    let uses = target
        .nodes
        .map(|nodes| devices_used(nodes, &crate::registry()));
    let mut items = vec![configured::configured(
        config,
        uses.as_deref(),
        &target.what,
    )];
    items.extend(streams::streams(config)?);
    items.push(calibration::calibration(config));
    items.push(force_limits::force_limits(
        target.region,
        target.ceiling.as_ref(),
        config.force_deadline().as_secs_f64() * 1e3,
        target.nodes,
    ));
    if let Some(uses) = &uses {
        items.push(exist::only_real_devices(uses));
    }
    Ok(Checklist::new(
        config.source.path.clone(),
        target.what.clone(),
        items,
    ))
}
