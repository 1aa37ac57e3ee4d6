//! Patients: the list, one patient's page (notes, skin, history) and the new-run form
//! (site on a body picture, parameters with per-field errors), which leads to the
//! preview.

use std::collections::HashMap;

use super::layout::esc;
use sim_hal::Site;

use crate::catalog::{Catalog, Pattern, Procedure};
use crate::console::access::{Action, may};
use crate::console::db::{Patient, RunRow, Skin, User};
use crate::console::words::{WoundAxis, step_name, wound_axes, wound_reach};

/// The list and the form that adds a patient.
pub fn list(patients: &[Patient], csrf: &str, error: Option<&str>) -> String {
    let mut b = String::from(
        r#"<table id="patients"><tr><th>Patient</th><th>Skin</th><th>Notes</th></tr>"#,
    );
    for p in patients {
        b.push_str(&format!(
            r#"<tr><td><a href="/patients/{}">{}</a></td><td>{}</td><td>{}</td></tr>"#,
            p.id,
            esc(&p.pseudonym),
            p.skin.as_str(),
            esc(&p.notes)
        ));
    }
    b.push_str("</table>");
    let err = error.map_or(String::new(), |e| {
        format!(r#"<p class="error" id="error">{}</p>"#, esc(e))
    });
    b.push_str(&format!(
        r#"<h2>New patient</h2>{err}<form method="post" action="/patients" class="card"><input type="hidden" name="csrf" value="{csrf}"><label>Pseudonymous id <input name="pseudonym" id="pseudonym" required maxlength="40" pattern="[A-Za-z0-9_-]+"></label><label>Notes <textarea name="notes" maxlength="2000"></textarea></label><fieldset><legend>Skin</legend><label><input type="radio" name="skin" value="normal" checked> normal</label><label><input type="radio" name="skin" value="fragile" id="fragile"> fragile (every force limit lowered to the fragile-skin ceiling)</label></fieldset><button id="add-patient">Add patient</button></form>"#,
        csrf = esc(csrf)
    ));
    b
}

/// Where each site is drawn on the body picture (x, y in a 200×400 view).
fn site_spot(id: &str) -> (u32, u32) {
    match id {
        "hip" => (70, 190),
        "sole" => (128, 385),
        "heel" => (72, 378),
        _ => (128, 310),
    }
}

/// A front-view body outline with one clickable spot per catalog procedure.
fn body_picture(catalog: &Catalog, chosen: &str) -> String {
    let mut s = String::from(
        r##"<svg id="body" viewBox="0 0 200 400" width="200" height="400" role="img" aria-label="Body: choose the wound site"><g fill="#f1dcc8" stroke="#8a6b55"><circle cx="100" cy="35" r="25"/><rect x="70" y="62" width="60" height="120" rx="18"/><rect x="45" y="70" width="18" height="110" rx="9"/><rect x="137" y="70" width="18" height="110" rx="9"/><rect x="72" y="180" width="24" height="195" rx="10"/><rect x="104" y="180" width="24" height="195" rx="10"/><ellipse cx="84" cy="382" rx="16" ry="7"/><ellipse cx="116" cy="382" rx="16" ry="7"/></g>"##,
    );
    for p in &catalog.procedures {
        let (x, y) = site_spot(&p.id);
        let on = if p.id == chosen { " chosen" } else { "" };
        s.push_str(&format!(
            r#"<g class="site{on}" data-site="{id}" onclick="document.getElementById('site-{id}').click();document.querySelectorAll('#body .site').forEach(g=>g.classList.toggle('chosen',g.dataset.site=='{id}'))"><circle cx="{x}" cy="{y}" r="9"/><text x="{tx}" y="{ty}">{id}</text></g>"#,
            id = esc(&p.id),
            tx = x + 12,
            ty = y + 4
        ));
    }
    s.push_str("</svg>");
    s
}

/// The values and errors of the new-run form.
#[derive(Clone, Debug, Default)]
pub struct RunForm {
    /// Field → value as typed.
    pub values: HashMap<String, String>,
    /// Field → what is wrong with it.
    pub errors: HashMap<String, String>,
}

/// One patient: notes and skin, the new-run form, and every run.
pub fn patient(
    p: &Patient,
    runs: &[RunRow],
    catalog: &Catalog,
    user: &User,
    form: &RunForm,
) -> String {
    let csrf = esc(&user.csrf);
    let checked = |s: Skin| if p.skin == s { " checked" } else { "" };
    let mut b = String::new();
    if !may(user.role, Action::EditPatients) {
        b.push_str(&format!(
            r#"<p class="card">Notes: {} · skin: {}</p>"#,
            esc(&p.notes),
            p.skin.as_str()
        ));
    } else {
        b.push_str(&format!(
        r#"<form method="post" action="/patients/{id}" class="card"><input type="hidden" name="csrf" value="{csrf}"><label>Notes <textarea name="notes" maxlength="2000">{notes}</textarea></label><fieldset><legend>Skin</legend><label><input type="radio" name="skin" value="normal"{n}> normal</label><label><input type="radio" name="skin" value="fragile"{f}> fragile</label></fieldset><button>Save</button></form>"#,
        id = p.id,
        notes = esc(&p.notes),
        n = checked(Skin::Normal),
        f = checked(Skin::Fragile),
        ));
    }
    let v = |k: &str, d: &str| esc(form.values.get(k).map_or(d, String::as_str));
    let e = |k: &str| {
        form.errors.get(k).map_or(String::new(), |m| {
            format!(
                r#"<span class="field-error" id="error-{k}">{}</span>"#,
                esc(m)
            )
        })
    };
    let chosen = form
        .values
        .get("procedure")
        .cloned()
        .unwrap_or_else(|| "leg".into());
    let mut radios = String::new();
    for pr in &catalog.procedures {
        radios.push_str(&format!(
            r#"<label><input type="radio" name="procedure" id="site-{id}" value="{id}" data-site-form="{f}"{c}> {t}</label>"#,
            id = esc(&pr.id),
            t = esc(&pr.title),
            f = esc(&site_form(pr).to_string()),
            c = if pr.id == chosen { " checked" } else { "" }
        ));
    }
    let defaults = catalog.find(&chosen).map(|p| p.parameters);
    let axes = wound_axes(catalog.find(&chosen).map_or(Site::LowerLeg, |p| p.site));
    let d = |f: fn(&crate::catalog::Parameters) -> f64| {
        defaults
            .as_ref()
            .map_or(String::new(), |p| format!("{}", f(p)))
    };
    if may(user.role, Action::RunProcedures) {
        b.push_str(&format!(
        r#"<h2>New redressing</h2><form method="get" action="/patients/{id}/preview" class="card run-form" id="run-form"><div class="cols"><div>{body}</div><div><fieldset><legend>Site</legend>{radios}{pe}</fieldset><fieldset><legend>Wound</legend><label>Size, widest (mm) <input name="wound_mm" id="wound_mm" value="{wound}"></label>{woe}<label><span id="wound_x_label">{along}</span> <input name="wound_x_mm" id="wound_x_mm" value="{wx}"></label>{wxe}<label><span id="wound_y_label">{across}</span> <input name="wound_y_mm" id="wound_y_mm" value="{wy}"></label>{wye}<small class="hint">from the site's usual wound place: <span id="wound_reach">{reach}</span>; the preview shows where it lies</small></fieldset><fieldset><legend>Dressing</legend><label>Pattern <select name="pattern" id="pattern">{patterns}</select></label>{pae}<label>Strips <input name="strips" id="strips" value="{strips}" inputmode="numeric"></label><small class="hint">single: 1, parallel: 1–8, surround: 4</small>{se}<label>Strip length (mm) <input name="strip_length_mm" id="strip_length_mm" value="{len}"></label>{le}<label>Tape width (mm) <input name="strip_width_mm" id="strip_width_mm" value="{width}"></label>{we}<label>Gauze pad side (mm) <input name="gauze_mm" id="gauze_mm" value="{gauze}"></label>{ge}<label>Space between strips (mm) <input name="spacing_mm" id="spacing_mm" value="{spacing}"></label>{spe}</fieldset><button id="preview-plan" class="big">Preview the strips</button></div></div></form><script>{FOLLOW_SITE}</script>"#,
        id = p.id,
        body = body_picture(catalog, &chosen),
        pe = e("procedure"),
        strips = v("strips", &defaults.map_or(String::new(), |p| p.strips.to_string())),
        se = e("strips"),
        patterns = pattern_options(&v(
            "pattern",
            defaults.map_or("", |p| p.pattern.key())
        )),
        pae = e("pattern"),
        wound = v("wound_mm", &d(|p| p.wound_mm)),
        woe = e("wound_mm"),
        along = esc(&axis_label(&axes[0])),
        wx = v("wound_x_mm", &d(|p| p.wound_offset_mm.0)),
        wxe = e("wound_x_mm"),
        across = esc(&axis_label(&axes[1])),
        wy = v("wound_y_mm", &d(|p| p.wound_offset_mm.1)),
        wye = e("wound_y_mm"),
        reach = esc(&catalog.find(&chosen).map_or(String::new(), |p| wound_reach(p.site, p.wound_range_mm))),
        width = v("strip_width_mm", &d(|p| p.strip_width_mm)),
        we = e("strip_width_mm"),
        len = v("strip_length_mm", &d(|p| p.strip_length_mm)),
        le = e("strip_length_mm"),
        gauze = v("gauze_mm", &d(|p| p.gauze_mm)),
        ge = e("gauze_mm"),
        spacing = v("spacing_mm", &d(|p| p.spacing_mm)),
        spe = e("spacing_mm"),
    ));
    }
    let design = may(user.role, Action::Design);
    b.push_str(r#"<h2>History</h2><table id="history"><tr><th>Run</th><th>Started</th><th>By</th><th>Procedure</th><th>Outcome</th></tr>"#);
    for r in runs {
        b.push_str(&format!(
            r#"<tr><td><a href="/runs/{id}">{id}</a>{d}</td><td class="date" data-t="{t}">{t}</td><td>{by}</td><td>{pr}</td><td>{o}</td></tr>"#,
            d = if design {
                format!(r#" · <a href="/runs/{}/designer" class="designer-link">tree</a>"#, r.id)
            } else {
                String::new()
            },
            id = r.id,
            t = r.started_at,
            by = esc(&r.operator),
            pr = esc(&r.procedure),
            o = esc(r.outcome.as_deref().unwrap_or("running"))
        ));
    }
    b.push_str("</table><script>document.querySelectorAll('.date').forEach(e=>e.textContent=new Date(e.dataset.t*1000).toLocaleString())</script>");
    b
}

/// The form's words and values for procedure `p`, by element id: what a site's radio
/// puts in the form when it is chosen ([`FOLLOW_SITE`]).
fn site_form(p: &Procedure) -> serde_json::Value {
    let q = &p.parameters;
    let [x, y] = wound_axes(p.site);
    serde_json::json!({
        "wound_x_label": axis_label(&x),
        "wound_y_label": axis_label(&y),
        "wound_reach": wound_reach(p.site, p.wound_range_mm),
        "wound_mm": q.wound_mm.to_string(),
        "wound_x_mm": q.wound_offset_mm.0.to_string(),
        "wound_y_mm": q.wound_offset_mm.1.to_string(),
        "pattern": q.pattern.key(),
        "strips": q.strips.to_string(),
        "strip_length_mm": q.strip_length_mm.to_string(),
        "strip_width_mm": q.strip_width_mm.to_string(),
        "gauze_mm": q.gauze_mm.to_string(),
        "spacing_mm": q.spacing_mm.to_string(),
    })
}

/// When another site is chosen, the form takes its procedure's words and values: the
/// wound's axes say "along the sole", not "along the leg", and the hip's four strips
/// replace the leg's two.
const FOLLOW_SITE: &str = "document.querySelectorAll('input[name=procedure]').forEach(r=>r.addEventListener('change',()=>{for(const[k,v]of Object.entries(JSON.parse(r.dataset.siteForm))){const e=document.getElementById(k);if(!e)continue;if(e.tagName=='SPAN')e.textContent=v;else e.value=v;}}))";

/// The pattern choices, `chosen` selected (as the form sent it, escaped).
fn pattern_options(chosen: &str) -> String {
    Pattern::ALL
        .iter()
        .map(|p| {
            let k = p.key();
            let sel = if k == chosen { " selected" } else { "" };
            format!(r#"<option value="{k}"{sel}>{k}</option>"#)
        })
        .collect()
}

/// A wound coordinate's form label: "Along the leg (mm, + towards the knee)".
fn axis_label(a: &WoundAxis) -> String {
    format!("{} (mm, + {})", step_name(a.name), a.plus)
}
