//! A finished run's report, for people and for print.

use sim_hal::Site;

use super::layout::esc;
use crate::catalog::Parameters;
use crate::console::db::RunRow;
use crate::console::plain_report::PlainReport;
use crate::console::words::wound_place;

/// The report's body; `planned` is the dressing the run was started with, on its site.
pub fn report(
    run: &RunRow,
    patient: &str,
    r: Option<&PlainReport>,
    planned: Option<(&Parameters, Site)>,
) -> String {
    let mut b = format!(
        r#"<p class="meta">Patient <b>{}</b> · {} · started by {} · run {}</p>"#,
        esc(patient),
        esc(&run.procedure),
        esc(&run.operator),
        run.id
    );
    if let Some((p, site)) = planned {
        b.push_str(&format!(
            r#"<p id="planned"><b>Planned:</b> a {:.0} mm wound, {}; a {:.0} mm pad and {} {} strip(s) of {:.0} × {:.0} mm.</p>"#,
            p.wound_mm,
            esc(&wound_place(site, p.wound_offset_mm)),
            p.gauze_mm,
            p.strips,
            p.pattern.key(),
            p.strip_length_mm,
            p.strip_width_mm
        ));
    }
    let Some(r) = r else {
        b.push_str(&format!(
            r#"<p id="headline">{}</p>"#,
            esc(run
                .outcome
                .as_deref()
                .unwrap_or("This run has not ended (or the server stopped during it)."))
        ));
        return b;
    };
    b.push_str(&format!(
        r#"<p id="headline" class="{}">{}</p>"#,
        if r.completed { "ok" } else { "warn" },
        esc(&r.headline)
    ));
    if let Some(s) = &r.left_in {
        b.push_str(&format!(
            r#"<p id="left-in"><b>The robot was left:</b> {}</p>"#,
            esc(s)
        ));
    }
    b.push_str("<h2>What to do next</h2><ul id=\"next\">");
    for n in &r.next {
        b.push_str(&format!("<li>{}</li>", esc(n)));
    }
    b.push_str("</ul><h2>Measured</h2><table><tr><th>What</th><th>Measured</th><th>Limit</th><th></th></tr>");
    for m in &r.measures {
        b.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(&m.what),
            esc(&m.value),
            esc(&m.limit),
            if m.within { "within" } else { "<b>over</b>" }
        ));
    }
    b.push_str("</table><h2>Steps</h2><table><tr><th>Step</th><th>Result</th><th>Took</th></tr>");
    for s in &r.steps {
        b.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(&s.name),
            esc(&s.status),
            esc(&s.took)
        ));
    }
    b.push_str(&format!(
        r#"</table><p>Simulated time: {}. Recording: <code>{}</code></p><p class="noprint"><button onclick="window.print()">Print</button></p>"#,
        esc(&r.took),
        esc(run.recording.as_deref().unwrap_or("none"))
    ));
    b
}
