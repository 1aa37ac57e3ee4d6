//! The preview: the site's skin with the pad and every planned strip, whether the arms
//! reach each, the parameters as they will run, then the checklist and Start.

use super::layout::esc;
use super::patients::RunForm;
use crate::catalog::Procedure;
use crate::console::db::Patient;
use crate::console::preview::{Preview, svg};
use crate::console::robot::ConsoleRobot;
use crate::console::words::wound_place;

/// The form fields the preview carries on to Start.
pub const CARRIED: [&str; 10] = [
    "procedure",
    "pattern",
    "strips",
    "strip_length_mm",
    "strip_width_mm",
    "wound_mm",
    "wound_x_mm",
    "wound_y_mm",
    "gauze_mm",
    "spacing_mm",
];

/// The preview of `procedure` (as checked) for patient `p` on `robot`; `form` holds the
/// values as typed and the checklist's error, if any.
pub fn preview(
    p: &Patient,
    procedure: &Procedure,
    plan: &Preview,
    form: &RunForm,
    csrf: &str,
    robot: &ConsoleRobot,
) -> String {
    let params = procedure.parameters;
    let verdict = if plan.ok() {
        r#"<p class="good" id="verdict">Every strip is planned on the skin and both arms reach it.</p>"#.to_string()
    } else {
        r#"<p class="bad" id="verdict">Not every strip is within reach as planned (red below). The robot also tries turning the other way round and leaning its tools; if no way reaches, that strip's step fails before its arms move. Consider a shorter strip, or ask a designer.</p>"#.to_string()
    };
    let hidden: String = CARRIED
        .iter()
        .map(|k| {
            format!(
                r#"<input type="hidden" name="{k}" value="{}">"#,
                esc(form.values.get(*k).map_or("", String::as_str))
            )
        })
        .collect();
    let back: String = CARRIED
        .iter()
        .map(|k| {
            format!(
                "{k}={}",
                url_escape(form.values.get(*k).map_or("", String::as_str))
            )
        })
        .collect::<Vec<_>>()
        .join("&amp;");
    let ceiling = params.force_ceiling_n.map_or(String::new(), |c| {
        format!("<dt>Force ceiling (fragile skin)</dt><dd>{c:.0} N</dd>")
    });
    let checklist_error = form.errors.get("checklist").map_or(String::new(), |m| {
        format!(
            r#"<span class="field-error" id="error-checklist">{}</span>"#,
            esc(m)
        )
    });
    let on = if robot.is_real() {
        format!(
            r#"<p class="bad" id="robot-note">Start moves the arms of {}, once its check before moving has passed.</p>"#,
            esc(&robot.named())
        )
    } else {
        format!(
            r#"<p id="robot-note">Runs in {}: no arm moves.</p>"#,
            esc(&robot.named())
        )
    };
    format!(
        r#"<p>{title} for patient {who}. Nothing moves until Start.</p>{on}<div class="cols"><div>{svg}<p class="legend"><span class="swatch good"></span> reachable strip <span class="swatch bad"></span> out of reach <span class="swatch pad"></span> gauze pad (dashed) • red: the wound at its size • grey cross: the site's usual wound place</p></div><div>{verdict}{reach}<dl class="card" id="plan-values"><dt>Wound</dt><dd>{wound:.0} mm wide, {wound_at}</dd><dt>Pattern</dt><dd>{pattern}, {strips} strip(s)</dd><dt>Strip length</dt><dd>{len:.0} mm</dd><dt>Tape width</dt><dd>{width:.0} mm</dd><dt>Gauze pad</dt><dd>{gauze:.0} mm</dd><dt>Space between strips</dt><dd>{spacing:.0} mm</dd><dt>Force limit while placing</dt><dd>{place:.0} N</dd>{ceiling}</dl><p><a href="/patients/{id}?{back}" id="change">Change the site or dressing</a></p><form method="post" action="/patients/{id}/runs" class="card" id="start-form"><input type="hidden" name="csrf" value="{csrf}">{hidden}<fieldset><legend>Before Start</legend><label><input type="checkbox" name="check_pad" id="check_pad" value="on"> Gauze pad in the gripper</label><label><input type="checkbox" name="check_tape" id="check_tape" value="on"> Tape on the dispenser</label><label><input type="checkbox" name="check_patient" id="check_patient" value="on"> Patient positioned and told</label>{checklist_error}</fieldset><button id="start" class="big">Start</button></form></div></div>"#,
        title = esc(&procedure.title),
        who = esc(&p.pseudonym),
        svg = svg::draw(plan, params.strip_width_mm),
        reach = svg::reach_list(plan),
        wound = params.wound_mm,
        wound_at = esc(&wound_place(procedure.site, params.wound_offset_mm)),
        pattern = params.pattern.key(),
        strips = params.strips,
        len = params.strip_length_mm,
        width = params.strip_width_mm,
        gauze = params.gauze_mm,
        spacing = params.spacing_mm,
        place = params.placement_force_limit_n,
        id = p.id,
        csrf = esc(csrf),
    )
}

/// Percent-encode a query value (everything but unreserved characters).
fn url_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"-_.~".contains(&b) {
            o.push(b as char);
        } else {
            o.push_str(&format!("%{b:02X}"));
        }
    }
    o
}
