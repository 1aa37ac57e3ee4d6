//! `redress procedures`: the catalog as a clinician reads it.

use std::path::PathBuf;

use crate::catalog::{Catalog, Pattern, Procedure};
use crate::cli::error::CliError;
use crate::cli::io::{Exit, Format, Io};
use crate::console::words::wound_reach;

/// Arguments of `redress procedures`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The procedure catalog [default: $REDRESS_CATALOG, else trees/procedures.ron here,
    /// beside the binary or where it was built]
    #[arg(long, value_name = "FILE")]
    catalog: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

/// The dressing in words, e.g. "2 parallel strips of 120 × 25 mm, 30 mm apart".
fn dressing(p: &Procedure) -> String {
    let q = &p.parameters;
    let size = format!("{:.0} × {:.0} mm", q.strip_length_mm, q.strip_width_mm);
    match q.pattern {
        Pattern::Single => format!("1 strip of {size} across the pad"),
        Pattern::Parallel => format!(
            "{} parallel strips of {size}, {:.0} mm apart",
            q.strips, q.spacing_mm
        ),
        Pattern::Surround => format!("{} strips of {size} framing the pad", q.strips),
    }
}

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let c = Catalog::open(args.catalog.as_deref())?;
    if args.format == Format::Json {
        serde_json::to_writer_pretty(&mut *io.out, &c.procedures)?;
        writeln!(io.out)?;
        return Ok(Exit::Success);
    }
    let out = &mut *io.out;
    writeln!(out, "Procedures ({}):", c.path.display())?;
    for p in &c.procedures {
        let q = &p.parameters;
        writeln!(out)?;
        writeln!(out, "  {:<6} {}", p.id, p.title)?;
        writeln!(out, "         wound: {} — site: {:?}", p.wound, p.site)?;
        writeln!(out, "         {}", p.summary)?;
        writeln!(
            out,
            "         dressing: {:.0} mm gauze pad, {}",
            q.gauze_mm,
            dressing(p)
        )?;
        writeln!(
            out,
            "         the wound: {:.0} mm wide, at the site's usual place or {}",
            q.wound_mm,
            wound_reach(p.site, p.wound_range_mm)
        )?;
        writeln!(
            out,
            "         limits: peel at {:.0}°, skin load ≤ {:.1} N, nail ≤ {:.1} N, placement ≤ {:.0} N",
            q.peel_angle_deg,
            q.skin_load_limit_n,
            q.scratch_force_limit_n,
            q.placement_force_limit_n
        )?;
        writeln!(out, "         run: redress run {}", p.id)?;
    }
    Ok(Exit::Success)
}
