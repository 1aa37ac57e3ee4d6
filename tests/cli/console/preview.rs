//! The preview before Start: the planned strips drawn with their reach, and bad input
//! on it answered beside the field at fault.

use super::server::{Server, add_patient, csrf, login, request};

/// A server with patient 1, and its session cookie.
fn with_a_patient() -> (Server, String) {
    let s = Server::start("100");
    let cookie = login(&s.addr);
    let token = csrf(&request(&s.addr, "GET", "/patients", Some(&cookie), None).body);
    let r = add_patient(&s.addr, &cookie, &token, "P1");
    assert_eq!(r.status, 303, "{}", r.body);
    (s, cookie)
}

const LEG: &str = "procedure=leg&strips=2&strip_length_mm=120&gauze_mm=50&spacing_mm=30";

#[test]
fn the_preview_draws_each_planned_strip_with_its_reach_and_leads_to_the_checklist() {
    let (s, cookie) = with_a_patient();
    let r = request(
        &s.addr,
        "GET",
        &format!("/patients/1/preview?{LEG}"),
        Some(&cookie),
        None,
    );
    assert_eq!(r.status, 200, "{}", r.body);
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
        "/patients/1/preview?procedure=leg&strips=2&strip_length_mm=300&gauze_mm=50&spacing_mm=30",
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

#[test]
fn bad_input_on_the_preview_is_a_4xx_with_the_error_beside_its_field() {
    let (s, cookie) = with_a_patient();
    let cases = [
        (
            "procedure=knee&strips=2&strip_length_mm=120&gauze_mm=50&spacing_mm=30",
            400,
            "error-procedure",
        ),
        (
            "procedure=leg&strips=2&strip_length_mm=5&gauze_mm=50&spacing_mm=30",
            400,
            "error-strip_length_mm",
        ),
        (
            "procedure=leg&strips=two&strip_length_mm=120&gauze_mm=50&spacing_mm=30",
            400,
            "error-strips",
        ),
        (
            "procedure=leg&strips=2&strip_length_mm=NaN&gauze_mm=50&spacing_mm=30",
            400,
            "error-strip_length_mm",
        ),
        ("procedure=leg", 400, "error-gauze_mm"),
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
            &format!("/patients/9/preview?{LEG}"),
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
            &format!("/patients/1/preview?{LEG}"),
            None,
            None
        )
        .status,
        303,
        "the preview needs a login"
    );
}
