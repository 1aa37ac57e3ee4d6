//! The coverage as a summary for people: per tree, the share of nodes reached and of
//! recovery branches run to their end, the failure codes seen, any a leaf returned
//! without declaring it, and the places that most want a test.

use std::io::{self, Write};

use super::report::{Coverage, TreeCoverage};

/// Write the summary of `cov`, with at most `least` places per tree.
pub fn write(cov: &Coverage, least: usize, out: &mut dyn Write) -> io::Result<()> {
    let recordings: usize = cov.trees.iter().map(|t| t.recordings.len()).sum();
    let trees = match cov.trees.len() {
        1 => "1 tree".to_string(),
        n => format!("{n} trees"),
    };
    writeln!(
        out,
        "coverage of {} by {trees}",
        count(recordings, "recording")
    )?;
    for t in &cov.trees {
        writeln!(out)?;
        write_tree(t, least, out)?;
    }
    Ok(())
}

fn count(n: usize, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}

fn write_tree(t: &TreeCoverage, least: usize, out: &mut dyn Write) -> io::Result<()> {
    let s = &t.summary;
    writeln!(
        out,
        "{} ({}, {})",
        t.tree,
        t.file,
        count(t.recordings.len(), "recording")
    )?;
    writeln!(
        out,
        "  nodes reached:           {} of {} ({:.1} %)",
        s.nodes_reached, s.nodes, s.nodes_percent
    )?;
    match s.recovery_percent {
        Some(p) => writeln!(
            out,
            "  recovery branches run:   {} of {} ({p:.1} %)",
            s.recovery_completed, s.recovery_branches
        )?,
        None => writeln!(out, "  recovery branches run:   none in the tree")?,
    }
    writeln!(
        out,
        "  failure codes seen:      {} of {} declared (leaf, code) pairs",
        s.failure_codes_seen, s.failure_codes_declared
    )?;
    for n in &t.nodes {
        for c in n.failure_codes.iter().filter(|c| c.declared.is_none()) {
            if matches!(n.kind, "action" | "condition") {
                writeln!(
                    out,
                    "  undeclared: {} returned `{}` {}× ({}, {}); its manifest does not declare it",
                    n.type_name, c.code, c.seen, n.path, n.location
                )?;
            }
        }
    }
    if t.least_covered.is_empty() {
        writeln!(out, "  every node reached, every recovery run to its end")?;
        return Ok(());
    }
    let shown = least.min(t.least_covered.len());
    writeln!(
        out,
        "  least covered ({shown} of {}):",
        count(t.least_covered.len(), "place")
    )?;
    for p in t.least_covered.iter().take(shown) {
        let instances = match p.instances.len() {
            1 => String::new(),
            n => format!(", {n} instances"),
        };
        writeln!(
            out,
            "    {}  {}: {} ({} untested{instances})",
            p.location,
            p.node,
            p.why,
            count(p.untested, "node")
        )?;
    }
    Ok(())
}
