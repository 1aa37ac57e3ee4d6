//! The procedure a command names by id, and the wound site it is for.

use sim_hal::Site;

use crate::catalog::{Catalog, Procedure};
use crate::cli::error::CliError;
use crate::cli::site_arg::SiteArg;

/// The procedure `id` of `catalog`, or an error that lists its procedures (with the
/// nearest id, when one is close).
pub(crate) fn find_procedure(catalog: &Catalog, id: &str) -> Result<Procedure, CliError> {
    if let Some(p) = catalog.find(id) {
        return Ok(p.clone());
    }
    let ids = catalog.ids();
    let near = bt_core::syntax::suggest::did_you_mean(id, ids.iter().copied())
        .map(|help| format!(" ({help})"))
        .unwrap_or_default();
    Err(CliError::Usage(format!(
        "`{id}` is neither a tree file nor a procedure of {}{near}; its procedures: {}",
        catalog.path.display(),
        ids.join(", ")
    )))
}

/// The site a procedure is for, else the one given, else the leg (as `redress run`).
pub(crate) fn site(procedure: Option<&Procedure>, given: Option<SiteArg>) -> Site {
    procedure.map_or_else(|| Site::from(given.unwrap_or(SiteArg::Leg)), |p| p.site)
}
