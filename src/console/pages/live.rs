//! The live page: steps, activity, plots with limits, the gate's question and Stop; the
//! script (`assets/live.js`) follows the run's event stream.

/// The live page's body for run `id`.
pub fn live(id: i64) -> String {
    format!(
        r#"<div id="live" data-run="{id}"><p class="state">State: <b id="state">starting</b> · <span id="t">0</span> s · update <span id="seq">0</span></p><p class="activity" id="activity">Starting</p><div id="question" hidden class="question"><p id="question-text"></p><button id="approve" class="big">Approve</button> <button id="refuse">Refuse</button></div><div class="cols"><ol id="steps"></ol><div><h3>Force at the wrist (N)</h3><svg id="force-plot" viewBox="0 0 400 120" class="plot"></svg><h3>Force on the skin (N)</h3><svg id="skin-plot" viewBox="0 0 400 120" class="plot"></svg></div></div><p><button id="stop" class="stop">STOP</button></p><p id="outcome" hidden></p><p><a id="report-link" href="/runs/{id}/report" hidden>Read the report</a></p><ul id="log" class="log"></ul></div><script src="/assets/live.js"></script>"#
    )
}
