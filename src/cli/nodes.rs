//! `redress nodes`: the palette of node types a tree file can use.

use std::io::Write;

use bt_core::{FailureSpec, NodeKind, NodeManifest, PortDirection, PortSpec};

use crate::cli::error::CliError;
use crate::cli::io::{Exit, Format, Io};
use crate::registry::registry;

/// The unit convention every leaf's ports follow, as the text listing opens with it.
pub const UNITS: &str = "\
Units: lengths in millimetres (names end _mm), speeds in mm/s (_mm_s), angles in degrees
(_deg), forces in newtons (force, force_limit, contact_force, skin_load_limit: N is the only
force unit), durations as strings (\"2s\", \"500ms\"), positions and directions [x, y, z] in
metres in the world frame (at, position, near, tape_end, inward), shares 0-1 (coverage);
the hand's angles and force limits are its own 0-1000 units. A port renamed to this
convention says its former name: a tree that still uses it is told how to convert.";

/// Arguments of `redress nodes`.
#[derive(Debug, clap::Args)]
#[command(after_help = UNITS)]
pub struct Args {
    /// Show only this node type (e.g. `PullTape`).
    #[arg(value_name = "NAME")]
    name: Option<String>,
    /// `text` for people, `json` (the manifests) for tools.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

/// Group headings, in the order the palette lists its kinds.
const GROUPS: [(NodeKind, &str); 5] = [
    (NodeKind::Control, "Controls"),
    (NodeKind::Decorator, "Decorators"),
    (NodeKind::SubTree, "Subtrees"),
    (NodeKind::Action, "Actions"),
    (NodeKind::Condition, "Conditions"),
];

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let mut palette = registry().palette();
    if let Some(name) = &args.name {
        palette.retain(|m| m.name == name);
        if palette.is_empty() {
            let all = registry().palette();
            let near = bt_core::syntax::suggest::did_you_mean(name, all.iter().map(|m| m.name))
                .map(|help| format!(" ({help})"))
                .unwrap_or_default();
            return Err(CliError::Usage(format!(
                "no node type `{name}`{near}; `redress nodes` lists them all"
            )));
        }
    }
    match args.format {
        Format::Json => {
            serde_json::to_writer_pretty(&mut *io.out, &palette)?;
            writeln!(io.out)?;
        }
        Format::Text => {
            // The whole palette opens with the convention; one node is shown alone.
            if args.name.is_none() {
                writeln!(io.out, "{UNITS}")?;
                writeln!(io.out)?;
            }
            write_text(&palette, io.out)?
        }
    }
    Ok(Exit::Success)
}

fn write_text(palette: &[NodeManifest], out: &mut dyn Write) -> std::io::Result<()> {
    let mut first = true;
    for (kind, heading) in GROUPS {
        let group: Vec<&NodeManifest> = palette.iter().filter(|m| m.kind == kind).collect();
        if group.is_empty() {
            continue;
        }
        if !first {
            writeln!(out)?;
        }
        first = false;
        writeln!(out, "{heading}")?;
        for m in group {
            writeln!(out)?;
            let tag = if m.is_async { "  (async)" } else { "" };
            writeln!(out, "  {}{tag}", m.name)?;
            if let Some(syntax) = m.syntax {
                writeln!(out, "    syntax: {syntax}")?;
            }
            writeln!(out, "    {}", m.doc)?;
            write_ports(&m.ports, out)?;
            write_failures(&m.failures, out)?;
        }
    }
    Ok(())
}

fn write_ports(ports: &[PortSpec], out: &mut dyn Write) -> std::io::Result<()> {
    if ports.is_empty() {
        return Ok(());
    }
    let rows: Vec<[String; 5]> = ports
        .iter()
        .map(|p| {
            let need = match (&p.default, p.required) {
                (Some(d), _) => format!("default {d}"),
                (None, true) => "required".into(),
                (None, false) => "optional".into(),
            };
            [
                p.name.to_string(),
                direction(p.direction).into(),
                p.ty.to_string(),
                need,
                match (p.accepts(), p.renamed) {
                    (Some(accepts), Some(was)) => format!(
                        "{} ({accepts}; formerly `{}`, {})",
                        p.doc, was.name, was.unit
                    ),
                    (Some(accepts), None) => format!("{} ({accepts})", p.doc),
                    (None, Some(was)) => {
                        format!("{} (formerly `{}`, {})", p.doc, was.name, was.unit)
                    }
                    (None, None) => p.doc.to_string(),
                },
            ]
        })
        .collect();
    let width = |i: usize| rows.iter().map(|r| r[i].chars().count()).max().unwrap_or(0);
    let (w0, w1, w2, w3) = (width(0), width(1), width(2), width(3));
    writeln!(out, "    ports:")?;
    for [name, dir, ty, need, doc] in &rows {
        writeln!(
            out,
            "      {name:<w0$}  {dir:<w1$}  {ty:<w2$}  {need:<w3$}  {doc}"
        )?;
    }
    Ok(())
}

/// The codes a leaf's failures carry, each with what it means.
fn write_failures(failures: &[FailureSpec], out: &mut dyn Write) -> std::io::Result<()> {
    if failures.is_empty() {
        return Ok(());
    }
    let width = failures.iter().map(|f| f.code.len()).max().unwrap_or(0);
    writeln!(out, "    failure codes:")?;
    for f in failures {
        writeln!(out, "      {:<width$}  {}", f.code, f.doc)?;
    }
    Ok(())
}

fn direction(d: PortDirection) -> &'static str {
    match d {
        PortDirection::In => "in",
        PortDirection::Out => "out",
        PortDirection::InOut => "in/out",
    }
}
