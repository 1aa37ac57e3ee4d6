//! The preview drawn from above (the scene camera's view): the skin near the wound
//! shaded by its slope, the gauze pad, and each planned strip coloured by whether both
//! arms reach it.

use hal::Vec3;

use super::Preview;
use crate::console::pages::layout::esc;

/// Side of the drawing, px.
const SIDE: f64 = 480.0;
/// Every how many planned elements a strip's line takes a point.
const EVERY: usize = 4;

/// The preview as an SVG element; `width_mm` is the tape's width.
pub fn draw(p: &Preview, width_mm: f64) -> String {
    // The window: the wound and every planned point, with a margin.
    let mut half: f64 = (0.5 * p.gauze + 0.02)
        .max((p.usual.x - p.wound.x).abs() + 0.01)
        .max((p.usual.y - p.wound.y).abs() + 0.01);
    for s in &p.strips {
        for q in &s.points {
            half = half
                .max((q.x - p.wound.x).abs())
                .max((q.y - p.wound.y).abs());
        }
    }
    half += 0.02;
    let scale = SIDE / (2.0 * half);
    let px = |v: &Vec3| {
        (
            (v.x - p.wound.x + half) * scale,
            (p.wound.y + half - v.y) * scale,
        )
    };
    let mut s = format!(
        r##"<svg id="preview" viewBox="0 0 {SIDE} {SIDE}" width="{SIDE}" height="{SIDE}" role="img" aria-label="The planned strips on the skin, seen from above"><rect width="{SIDE}" height="{SIDE}" fill="#d9d4cf"/><g id="skin" stroke="none">"##
    );
    for t in &p.skin {
        let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
        let up = n.z.abs() / n.norm().max(1e-12);
        let shade = |c: f64| (c * (0.55 + 0.45 * up)).round() as u8;
        let pts: Vec<String> = t
            .iter()
            .map(|v| {
                let (x, y) = px(v);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        s.push_str(&format!(
            r#"<polygon points="{}" fill="rgb({},{},{})"/>"#,
            pts.join(" "),
            shade(241.0),
            shade(220.0),
            shade(200.0)
        ));
    }
    s.push_str("</g>");
    // The pad: a square of its side on the wound, along the first strip's direction.
    let along = p
        .strips
        .iter()
        .find_map(|s| {
            let (a, b) = (s.points.first()?, s.points.last()?);
            Vec3::new(b.x - a.x, b.y - a.y, 0.0).try_normalize(1e-9)
        })
        .unwrap_or_else(Vec3::y);
    let across = Vec3::z().cross(&along);
    let h = 0.5 * p.gauze;
    let corners: Vec<String> = [(1.0, 1.0), (1.0, -1.0), (-1.0, -1.0), (-1.0, 1.0)]
        .iter()
        .map(|(a, b)| {
            let (x, y) = px(&(p.wound + along * (a * h) + across * (b * h)));
            format!("{x:.1},{y:.1}")
        })
        .collect();
    s.push_str(&format!(
        r##"<polygon id="pad" points="{}" fill="#ffffff" fill-opacity="0.85" stroke="#7a8ca0" stroke-dasharray="4 3"/>"##,
        corners.join(" ")
    ));
    // The wound at its size, and the site's usual wound place it was moved from.
    let (wx, wy) = px(&p.wound);
    let r = (0.5 * p.wound_size * scale).max(4.0);
    s.push_str(&format!(
        r##"<circle id="wound" cx="{wx:.1}" cy="{wy:.1}" r="{r:.1}" fill="#b3261e" fill-opacity="0.6" stroke="#b3261e"/>"##
    ));
    if (p.usual - p.wound).xy().norm() > 1e-4 {
        let (ux, uy) = px(&p.usual);
        s.push_str(&format!(
            r##"<path id="usual" d="M{:.1},{uy:.1}h12M{ux:.1},{:.1}v12" stroke="#555" stroke-width="2"/>"##,
            ux - 6.0,
            uy - 6.0
        ));
    }
    let width = (width_mm * 1e-3 * scale).max(3.0);
    for strip in &p.strips {
        let colour = if strip.ok() { "#2e7d32" } else { "#c62828" };
        let mut pts: Vec<String> = strip
            .points
            .iter()
            .step_by(EVERY)
            .map(|v| {
                let (x, y) = px(v);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        if let Some(last) = strip.points.last()
            && strip.points.len() % EVERY != 1
        {
            let (x, y) = px(last);
            pts.push(format!("{x:.1},{y:.1}"));
        }
        s.push_str(&format!(
            r#"<g class="strip" data-strip="{n}" data-reachable="{ok}"><polyline points="{pts}" fill="none" stroke="{colour}" stroke-opacity="0.7" stroke-width="{width:.1}" stroke-linecap="butt"/>"#,
            n = strip.number,
            ok = strip.ok(),
            pts = pts.join(" "),
        ));
        if let Some(first) = strip.points.first() {
            let (x, y) = px(first);
            s.push_str(&format!(
                r#"<text x="{x:.1}" y="{y:.1}" class="strip-label">{}</text>"#,
                strip.number
            ));
        }
        s.push_str("</g>");
    }
    s.push_str("</svg>");
    s
}

/// Each strip's reachability in plain words, one list item per strip.
pub fn reach_list(p: &Preview) -> String {
    let mut s = String::from(r#"<ul id="reach">"#);
    for strip in &p.strips {
        let (class, words) = if let Some(why) = &strip.unplanned {
            ("bad", format!("cannot be planned on this skin: {why}"))
        } else if strip.ok() {
            let hollow = if strip.bridged > 0 {
                format!(" ({} mm of it bridges a hollow of the skin)", strip.bridged)
            } else {
                String::new()
            };
            ("good", format!("both arms reach it{hollow}."))
        } else {
            let why: Vec<String> = strip
                .reach
                .iter()
                .filter_map(|(arm, r)| r.as_ref().err().map(|e| format!("the {arm} cannot: {e}")))
                .collect();
            ("bad", format!("out of reach: {}.", why.join("; ")))
        };
        s.push_str(&format!(
            r#"<li class="{class}" data-strip="{n}">Strip {n}: {}</li>"#,
            esc(&words),
            n = strip.number
        ));
    }
    s.push_str("</ul>");
    s
}
