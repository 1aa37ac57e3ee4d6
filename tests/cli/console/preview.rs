//! The preview before Start: the planned strips drawn with their reach, and bad input
//! on it answered beside the field at fault.

use super::server::{LEG_FORM, Server, add_patient, csrf, events, login, request, stop};

/// A server with patient 1, and its session cookie.
fn with_a_patient() -> (Server, String) {
    let s = Server::start("100");
    let cookie = login(&s.addr);
    let token = csrf(&request(&s.addr, "GET", "/patients", Some(&cookie), None).body);
    let r = add_patient(&s.addr, &cookie, &token, "P1");
    assert_eq!(r.status, 303, "{}", r.body);
    (s, cookie)
}

#[test]
fn the_preview_draws_each_planned_strip_with_its_reach_and_leads_to_the_checklist() {
    let (s, cookie) = with_a_patient();
    let r = preview(&s, &cookie, LEG_FORM);
    let b = &r.body;
    assert_eq!(
        b.matches(r#"<g class="strip""#).count(),
        2,
        "two strips drawn"
    );
    assert!(b.contains(r#"data-strip="2" data-reachable="true""#), "{b}");
    assert!(b.contains("Strip 1: both arms reach it."), "plain words");
    assert!(b.contains(r#"id="pad""#) && b.contains(r#"id="skin""#));
    assert!(
        b.contains(r#"action="/patients/1/runs""#) && b.contains(r#"id="check_patient""#),
        "the checklist and Start follow"
    );
    assert!(
        b.contains(r#"<input type="hidden" name="strip_length_mm" value="120">"#),
        "the previewed values are what starts"
    );
    // Longer strips reach further round the leg: the drawing follows the planner.
    let long = request(
        &s.addr,
        "GET",
        &format!("/patients/1/preview?{}", with("strip_length_mm", "300")),
        Some(&cookie),
        None,
    );
    assert_eq!(long.status, 200, "{}", long.body);
    assert_ne!(
        strip_points(&long.body),
        strip_points(b),
        "another length, another plan"
    );
}

/// The first strip's drawn points.
fn strip_points(page: &str) -> String {
    let at = page.find("<polyline points=\"").expect("a strip") + 18;
    page[at..].split('"').next().unwrap_or_default().to_string()
}

/// The clinician's own strip count and wound place: drawn in the preview, then the run
/// the shipped leg tree makes of them has a step for each strip.
#[test]
fn a_strip_count_and_a_wound_place_of_the_clinicians_are_previewed_and_run() {
    let (s, cookie) = with_a_patient();
    let form = with("strips", "4").replace("wound_x_mm=0", "wound_x_mm=15");
    let r = preview(&s, &cookie, &form);
    let b = &r.body;
    assert_eq!(
        b.matches(r#"<g class="strip""#).count(),
        4,
        "four strips drawn"
    );
    assert!(b.contains("parallel, 4 strip(s)"), "{b}");
    assert!(b.contains("30 mm wide, 15 mm towards the knee"), "{b}");
    assert!(b.contains(r#"id="usual""#), "the usual place is marked");
    assert!(b.contains(r#"<input type="hidden" name="wound_x_mm" value="15">"#));
    let token = csrf(b);
    let started = request(
        &s.addr,
        "POST",
        "/patients/1/runs",
        Some(&cookie),
        Some(&format!(
            "csrf={token}&{form}&check_pad=on&check_tape=on&check_patient=on"
        )),
    );
    assert_eq!(started.status, 303, "{}", started.body);
    let first = events(&s.addr, &cookie, 1);
    let steps: Vec<String> = first.first().expect("a live update")["steps"]
        .as_array()
        .expect("steps")
        .iter()
        .filter_map(|st| st["name"].as_str().map(str::to_owned))
        .collect();
    assert_eq!(
        steps[3..7],
        ["Strip 1", "Strip 2", "Strip 3", "Strip 4"],
        "one step per strip asked for: {steps:?}"
    );
    let stop = stop(&s.addr, &cookie, &token, 1);
    assert_eq!(stop.status, 204);
}

#[test]
fn bad_input_on_the_preview_is_a_4xx_with_the_error_beside_its_field() {
    let (s, cookie) = with_a_patient();
    let cases = [
        (with("procedure", "knee"), 400, "error-procedure"),
        (with("strip_length_mm", "5"), 400, "error-strip_length_mm"),
        (with("strips", "two"), 400, "error-strips"),
        (with("strip_length_mm", "NaN"), 400, "error-strip_length_mm"),
        ("procedure=leg".to_string(), 400, "error-gauze_mm"),
        (with("pattern", "zigzag"), 400, "error-pattern"),
        // A surround pattern frames the pad with four strips: two is refused at the count.
        (with("pattern", "surround"), 400, "error-strips"),
        (with("strips", "9"), 400, "error-strips"),
        // Tape wider than the hand's pinch holds off the roll.
        (with("strip_width_mm", "50"), 400, "error-strip_width_mm"),
        // A 40 mm wound under a 50 mm pad: the pad is what must change.
        (with("wound_mm", "40"), 400, "error-gauze_mm"),
        (with("wound_x_mm", "30"), 400, "error-wound_x_mm"),
        (with("wound_y_mm", "-25"), 400, "error-wound_y_mm"),
    ];
    for (query, want, beside) in cases {
        let r = request(
            &s.addr,
            "GET",
            &format!("/patients/1/preview?{query}"),
            Some(&cookie),
            None,
        );
        assert_eq!(r.status, want, "{query}: {}", r.body);
        assert!(r.body.contains(beside), "{query}: no {beside}");
        assert!(
            !r.body.contains(r#"id="preview""#),
            "{query}: nothing drawn"
        );
    }
    assert_eq!(
        request(
            &s.addr,
            "GET",
            &format!("/patients/9/preview?{LEG_FORM}"),
            Some(&cookie),
            None
        )
        .status,
        404
    );
    assert_eq!(
        request(
            &s.addr,
            "GET",
            &format!("/patients/1/preview?{LEG_FORM}"),
            None,
            None
        )
        .status,
        303,
        "the preview needs a login"
    );
}

/// Patient 1's preview of `form`, which must be drawn.
fn preview(s: &Server, cookie: &str, form: &str) -> super::server::Response {
    let r = request(
        &s.addr,
        "GET",
        &format!("/patients/1/preview?{form}"),
        Some(cookie),
        None,
    );
    assert_eq!(r.status, 200, "{}", r.body);
    r
}

/// The leg's form with one field's value changed.
fn with(field: &str, value: &str) -> String {
    LEG_FORM
        .split('&')
        .map(|kv| match kv.split_once('=') {
            Some((k, _)) if k == field => format!("{k}={value}"),
            _ => kv.to_string(),
        })
        .collect::<Vec<_>>()
        .join("&")
}
