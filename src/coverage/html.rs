//! The coverage as one HTML page that needs nothing else (no script, no fetched style):
//! per tree its figures, the places that most want a test, and the tree itself as nested
//! lists that fold, each node coloured by coverage — green reached and complete, amber
//! reached with a child or a recovery branch not, red never ticked.

use std::io::{self, Write};

use super::report::{Coverage, NodeCoverage, TreeCoverage};
use crate::eval::common::junit::escape;

const STYLE: &str = "body{font:14px/1.45 system-ui,sans-serif;margin:2em;color:#222}\
h2{margin-top:2em;border-bottom:1px solid #ccc}\
ul.tree{list-style:none;padding-left:1.4em;margin:0;border-left:1px dotted #bbb}\
li{margin:1px 0}\
summary{cursor:pointer}\
.node{padding:0 5px;border-radius:3px}\
.full{background:#c8efd4}.part{background:#fde9a9}.none{background:#f6c4c4}\
.dim{color:#666;font-size:12px}\
.code{font-family:ui-monospace,monospace;font-size:12px;margin-right:.6em}\
.seen{color:#06753b;font-weight:bold}.unseen{color:#999}.undeclared{color:#b00;font-weight:bold}\
table td{padding:0 1.2em 0 0}";

/// Write `cov` as an HTML page.
pub fn write(cov: &Coverage, out: &mut dyn Write) -> io::Result<()> {
    writeln!(out, "<!DOCTYPE html>")?;
    writeln!(out, "<html lang=\"en\"><head><meta charset=\"utf-8\">")?;
    writeln!(
        out,
        "<title>redress coverage</title><style>{STYLE}</style></head><body>"
    )?;
    writeln!(out, "<h1>Coverage</h1>")?;
    writeln!(
        out,
        "<p>Node colours: <span class=\"node full\">reached, every child and recovery \
         branch too</span> <span class=\"node part\">reached, not all of it</span> \
         <span class=\"node none\">never ticked</span>. Counts: ticked · succeeded · failed \
         · halted. Failure codes: <span class=\"code seen\">seen</span><span class=\"code \
         unseen\">declared, not seen</span><span class=\"code undeclared\">seen, not \
         declared</span>.</p>"
    )?;
    for t in &cov.trees {
        write_tree(t, out)?;
    }
    writeln!(out, "</body></html>")
}

fn write_tree(t: &TreeCoverage, out: &mut dyn Write) -> io::Result<()> {
    let s = &t.summary;
    writeln!(
        out,
        "<h2>{} <span class=\"dim\">{}</span></h2>",
        escape(&t.tree),
        escape(&t.file)
    )?;
    writeln!(out, "<table>")?;
    let recordings: Vec<String> = t.recordings.iter().map(|r| escape(r)).collect();
    writeln!(
        out,
        "<tr><td>recordings</td><td>{}</td></tr>",
        recordings.join(", ")
    )?;
    writeln!(
        out,
        "<tr><td>nodes reached</td><td>{} of {} ({:.1} %)</td></tr>",
        s.nodes_reached, s.nodes, s.nodes_percent
    )?;
    let recovery = match s.recovery_percent {
        Some(p) => format!(
            "{} of {} ({p:.1} %)",
            s.recovery_completed, s.recovery_branches
        ),
        None => "none in the tree".into(),
    };
    writeln!(
        out,
        "<tr><td>recovery branches run</td><td>{recovery}</td></tr>"
    )?;
    writeln!(
        out,
        "<tr><td>failure codes seen</td><td>{} of {} declared (leaf, code) pairs; {} undeclared</td></tr>",
        s.failure_codes_seen, s.failure_codes_declared, s.failure_codes_undeclared
    )?;
    writeln!(out, "</table>")?;
    if !t.least_covered.is_empty() {
        writeln!(out, "<h3>Least covered</h3><ol>")?;
        for p in &t.least_covered {
            writeln!(
                out,
                "<li><span class=\"code\">{}</span> {}: {} <span class=\"dim\">({} untested, {} instance{})</span></li>",
                escape(&p.location),
                escape(&p.node),
                escape(&p.why),
                p.untested,
                p.instances.len(),
                if p.instances.len() == 1 { "" } else { "s" }
            )?;
        }
        writeln!(out, "</ol>")?;
    }
    writeln!(out, "<h3>Tree</h3><ul class=\"tree\">")?;
    if !t.nodes.is_empty() {
        write_node(&t.nodes, &classes(&t.nodes), 0, out)?;
    }
    writeln!(out, "</ul>")
}

/// How much of each node is covered: `full`, `part` or `none`, children first.
fn classes(nodes: &[NodeCoverage]) -> Vec<&'static str> {
    fn visit(nodes: &[NodeCoverage], id: usize, out: &mut [&'static str]) {
        let n = &nodes[id];
        let mut full = n.counts.reached()
            && n.recovery
                .iter()
                .flat_map(|r| &r.branches)
                .all(|b| b.covered());
        for c in &n.children {
            visit(nodes, c.node, out);
            full &= out[c.node] == "full";
        }
        out[id] = match (n.counts.reached(), full) {
            (false, _) => "none",
            (true, true) => "full",
            (true, false) => "part",
        };
    }
    let mut out = vec!["none"; nodes.len()];
    if !nodes.is_empty() {
        visit(nodes, 0, &mut out);
    }
    out
}

fn write_node(
    nodes: &[NodeCoverage],
    classes: &[&str],
    id: usize,
    out: &mut dyn Write,
) -> io::Result<()> {
    let n = &nodes[id];
    let label = super::recovery::label(n.name.as_deref(), &n.type_name);
    let c = &n.counts;
    let head = format!(
        "<span class=\"node {}\" title=\"{}\">{}</span> <span class=\"dim\">{} · {} · {} · {} — {}</span>",
        classes[id],
        escape(&n.path),
        escape(&label),
        c.ticked,
        c.succeeded,
        c.failed,
        c.halted,
        escape(&n.location)
    );
    let mut extra = String::new();
    for b in n.recovery.iter().flat_map(|r| &r.branches) {
        extra.push_str(&format!(
            "<div class=\"dim\">recovery, {}: started {}, ran to its end {}, succeeded {}</div>",
            escape(&b.what),
            b.started,
            b.completed,
            b.succeeded
        ));
    }
    if !n.failure_codes.is_empty() {
        extra.push_str("<div>");
        for f in &n.failure_codes {
            let (class, title) = match (&f.declared, f.seen) {
                (None, _) => ("undeclared", "not declared by the node type".to_string()),
                (Some(doc), 0) => ("unseen", doc.clone()),
                (Some(doc), _) => ("seen", doc.clone()),
            };
            extra.push_str(&format!(
                "<span class=\"code {class}\" title=\"{}\">{}{}</span>",
                escape(&title),
                escape(&f.code),
                if f.seen > 0 {
                    format!(" {}×", f.seen)
                } else {
                    String::new()
                }
            ));
        }
        extra.push_str("</div>");
    }
    if n.children.is_empty() {
        return writeln!(out, "<li>{head}{extra}</li>");
    }
    // Folded where nothing ran: what was covered stays in view.
    let open = if n.counts.reached() { " open" } else { "" };
    writeln!(
        out,
        "<li><details{open}><summary>{head}</summary>{extra}<ul class=\"tree\">"
    )?;
    for child in &n.children {
        write_node(nodes, classes, child.node, out)?;
    }
    writeln!(out, "</ul></details></li>")
}
