//! The tree drawn as an outline (each node a row, indented under its parent, joined to
//! it by a line), each node's box coloured by its state; and the blackboard as a table.

use std::collections::BTreeMap;

use super::{DrawNode, state_words};
use crate::console::pages::layout::esc;

/// Height of a row, px.
const ROW: usize = 20;
/// Indent per level, px.
const INDENT: usize = 16;

/// Node ids in drawing order (depth first from the root) with their depth.
fn outline(nodes: &[DrawNode]) -> Vec<(usize, usize)> {
    let mut out = Vec::with_capacity(nodes.len());
    let mut stack: Vec<(usize, usize)> = nodes
        .iter()
        .enumerate()
        .filter(|(_, n)| n.parent.is_none())
        .map(|(i, _)| (i, 0))
        .rev()
        .collect();
    let mut seen = vec![false; nodes.len()];
    while let Some((i, depth)) = stack.pop() {
        if std::mem::replace(&mut seen[i], true) {
            continue;
        }
        out.push((i, depth));
        for &c in nodes[i].children.iter().rev() {
            if c < nodes.len() {
                stack.push((c, depth + 1));
            }
        }
    }
    out
}

/// The tree as an SVG: `states` holds a state letter per node.
pub fn tree(nodes: &[DrawNode], states: &[u8]) -> String {
    let rows = outline(nodes);
    let width = rows
        .iter()
        .map(|(i, d)| d * INDENT + 24 + 8 * (nodes[*i].label.len() + nodes[*i].type_name.len() + 3))
        .max()
        .unwrap_or(200)
        .max(300);
    let height = rows.len() * ROW + 8;
    let mut row_of = vec![0usize; nodes.len()];
    for (r, (i, _)) in rows.iter().enumerate() {
        row_of[*i] = r;
    }
    let mut s = format!(
        r#"<svg id="tree" viewBox="0 0 {width} {height}" width="{width}" height="{height}" role="img" aria-label="The tree, each node coloured by its state"><g class="links">"#
    );
    for (i, depth) in &rows {
        if let Some(p) = nodes[*i].parent {
            let (px, py) = ((depth - 1) * INDENT + 9, row_of[p] * ROW + 4 + 14);
            let (cx, cy) = (depth * INDENT + 4, row_of[*i] * ROW + 4 + 9);
            s.push_str(&format!(r#"<path d="M{px} {py}V{cy}H{cx}"/>"#));
        }
    }
    s.push_str("</g>");
    for (r, (i, depth)) in rows.iter().enumerate() {
        let st = states.get(*i).copied().unwrap_or(b'i');
        let (x, y) = (depth * INDENT + 4, r * ROW + 4);
        let n = &nodes[*i];
        let ty = if n.label == n.type_name {
            String::new()
        } else {
            format!(r#" <tspan class="type">{}</tspan>"#, esc(&n.type_name))
        };
        s.push_str(&format!(
            r#"<g class="node st-{c}" id="node-{i}" data-status="{c}"><title>{words}</title><rect x="{x}" y="{y}" width="10" height="14" rx="2"/><text x="{tx}" y="{ty_}">{label}{ty}</text></g>"#,
            c = st as char,
            words = state_words(st),
            tx = x + 14,
            ty_ = y + 11,
            label = esc(&n.label),
        ));
    }
    s.push_str("</svg>");
    s
}

/// A JSON value for people: numbers to 4 decimals, lists of numbers likewise.
pub fn short(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() => {
                let t = format!("{x:.4}");
                let t = t.trim_end_matches('0').trim_end_matches('.');
                if t == "-0" { "0".into() } else { t.to_string() }
            }
            _ => n.to_string(),
        },
        serde_json::Value::Array(a) => {
            let items: Vec<String> = a.iter().map(short).collect();
            format!("[{}]", items.join(", "))
        }
        other => other.to_string(),
    }
}

/// The blackboard as a table: key, value, when it was written (s after the start).
pub fn board(values: &BTreeMap<String, (String, f64)>) -> String {
    let mut s = String::from(
        r#"<table id="board"><tr><th>Key</th><th>Value</th><th>Written at (s)</th></tr>"#,
    );
    for (k, (v, at)) in values {
        s.push_str(&format!(
            r#"<tr data-key="{k}"><td>{k}</td><td class="value">{v}</td><td class="at">{at:.2}</td></tr>"#,
            k = esc(k),
            v = esc(v),
        ));
    }
    s.push_str("</table>");
    s
}
