//! `redress check`: the preflight of a real robot's HAL configuration for a procedure or a
//! tree file, printed as a checklist; `redress run --hal` runs the same before it starts.

use std::io::Write;
use std::path::{Path, PathBuf};

use hal_drivers::config::{Backend, HalConfig};

use crate::catalog::Catalog;
use crate::cli::error::CliError;
use crate::cli::io::{Exit, Io};
use crate::cli::procedure_arg::{find_procedure, site};
use crate::cli::site_arg::SiteArg;
use crate::cli::tree_load::load_tree_printing_warnings;
use crate::preflight::{Checklist, Target, preflight};

/// Arguments of `redress check`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The real robot's HAL configuration (`backend: Real`).
    #[arg(long, value_name = "FILE")]
    hal: PathBuf,
    /// Check for a procedure of the catalog: its tree, its site and its force ceiling.
    #[arg(long, value_name = "ID", conflicts_with = "tree")]
    procedure: Option<String>,
    /// Check for a tree file (its main tree).
    #[arg(long, value_name = "FILE")]
    tree: Option<PathBuf>,
    /// Wound site the tree file is for: the body region whose force limit applies
    /// [default: leg].
    #[arg(long, value_enum, conflicts_with = "procedure")]
    site: Option<SiteArg>,
    /// The procedure catalog [default: $REDRESS_CATALOG, else trees/procedures.ron here,
    /// beside the binary or where it was built]
    #[arg(long, value_name = "FILE", requires = "procedure")]
    catalog: Option<PathBuf>,
    /// Check with the fragile-skin ceiling (20 N, or the catalog's if lower), as
    /// `redress run ID --fragile-skin` runs.
    #[arg(long, requires = "procedure")]
    fragile_skin: bool,
    /// Also write the checklist as JSON to FILE.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
}

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let config = real_config(&args.hal)?;
    let loaded = match (&args.procedure, &args.tree) {
        (Some(id), _) => {
            let catalog = Catalog::open(args.catalog.as_deref())?;
            let mut p = find_procedure(&catalog, id)?;
            if args.fragile_skin {
                p.parameters = p.parameters.fragile_skin();
            }
            let loaded = load_tree_printing_warnings(&p.tree, None, io)?;
            let mut tree = loaded.tree;
            p.apply_to_tree(&mut tree)?;
            Some((tree, Some(p), None))
        }
        (None, Some(file)) => {
            let loaded = load_tree_printing_warnings(file, None, io)?;
            Some((loaded.tree, None, Some(file.clone())))
        }
        (None, None) => None,
    };
    let target = match &loaded {
        Some((tree, procedure, file)) => Target::tree(
            tree.nodes(),
            procedure.as_ref(),
            tree.name(),
            file.as_deref(),
            site(procedure.as_ref(), args.site).region(),
            args.fragile_skin,
        ),
        None => Target {
            what: "any tree (none given)".into(),
            nodes: None,
            region: site(None, args.site).region(),
            ceiling: None,
        },
    };
    let checklist = gate(&config, &target, io.out)?;
    if let Some(path) = &args.json {
        crate::output_file::write_json(path, &checklist)?;
        writeln!(io.out, "checklist: {}", path.display())?;
    }
    Ok(if checklist.passed {
        Exit::Success
    } else {
        Exit::Invalid
    })
}

/// The configuration at `path`, which must be a real robot's.
fn real_config(path: &Path) -> Result<HalConfig, CliError> {
    let config = HalConfig::load(path)?;
    if config.backend != Backend::Real {
        return Err(CliError::Usage(format!(
            "{}: backend is Sim, which has no devices to check (`redress check` is for `backend: Real`)",
            path.display()
        )));
    }
    Ok(config)
}

/// Run the preflight for `target` and print its checklist to `out`.
pub(super) fn gate(
    config: &HalConfig,
    target: &Target<'_>,
    out: &mut dyn Write,
) -> Result<Checklist, CliError> {
    let checklist = preflight(config, target)?;
    checklist.render(out)?;
    Ok(checklist)
}
