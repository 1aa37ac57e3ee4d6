//! The designer view's page: the tree coloured by node state and the blackboard, with a
//! time slider over a recorded run, or following a run in progress
//! (`assets/designer.js`).

use std::collections::BTreeMap;

use crate::console::designer::draw::{board, tree};
use crate::console::designer::replay::{Moment, Replay};
use crate::console::designer::{DrawNode, draw::short, state_words};

/// The key of the colours.
fn legend() -> String {
    let items: String = [b'R', b'S', b'F', b's', b'f', b'h', b'i']
        .iter()
        .map(|c| {
            format!(
                r#"<span class="node st-{c}"><svg width="12" height="14"><rect width="10" height="14" rx="2"/></svg> {w}</span> "#,
                c = *c as char,
                w = state_words(*c)
            )
        })
        .collect();
    format!(r#"<p class="legend" id="tree-legend">{items}</p>"#)
}

/// Run `id` replayed at `t` s after its start.
pub fn replay(id: i64, r: &Replay, t: f64, m: &Moment) -> String {
    let end = r.duration_s();
    let (before, after) = r.neighbours(t);
    let step = |label: &str, at: Option<f64>, el: &str| match at {
        Some(at) => format!(r#"<a href="/runs/{id}/designer?t={at:.3}" id="{el}">{label}</a>"#),
        None => format!(r#"<span class="muted">{label}</span>"#),
    };
    let values: BTreeMap<String, (String, f64)> = m
        .board
        .iter()
        .map(|(k, (v, at))| (k.clone(), (short(v), *at)))
        .collect();
    format!(
        r#"<p>Replay of the recording of run {id}: the tree at <b id="t">{t:.2}</b> s of {end:.2} s. <a href="/runs/{id}/report">Report</a></p><form method="get" action="/runs/{id}/designer" class="card slider" id="slider-form"><label>Time (s) <input type="range" name="t" id="t-slider" min="0" max="{end:.3}" step="0.01" value="{t:.3}" onchange="this.form.submit()" oninput="document.getElementById('t-show').textContent=Number(this.value).toFixed(2)"> <span id="t-show">{t:.2}</span></label><p>{prev} · {next} · <a href="/runs/{id}/designer?t=0">start</a> · <a href="/runs/{id}/designer?t={end:.3}">end</a> <button>Show</button></p></form>{legend}<div class="cols"><div class="tree-box">{svg}</div><div><h2>Blackboard</h2>{board}</div></div>"#,
        prev = step("◀ previous change", before, "prev"),
        next = step("next change ▶", after, "next"),
        legend = legend(),
        svg = tree(&r.nodes, &m.states),
        board = board(&values),
    )
}

/// Run `id` in progress: the tree and board as the snapshot has them, kept up to date by
/// the script.
pub fn live(
    id: i64,
    nodes: &[DrawNode],
    states: &str,
    values: &BTreeMap<String, (String, f64)>,
) -> String {
    format!(
        r#"<div id="designer" data-run="{id}"><p>Run {id} in progress, live: <b id="state">running</b> · <span id="t">0</span> s. <a href="/runs/{id}">Clinician's view</a></p><p id="finished" hidden>The run has ended: <a href="/runs/{id}/designer">replay it from its recording</a>.</p>{legend}<div class="cols"><div class="tree-box">{svg}</div><div><h2>Blackboard</h2>{board}</div></div></div><script src="/assets/designer.js"></script>"#,
        legend = legend(),
        svg = tree(nodes, states.as_bytes()),
        board = board(values),
    )
}
