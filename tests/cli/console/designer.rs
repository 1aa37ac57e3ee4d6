//! The designer view: the tree coloured by node state, live during a run and replayed
//! from its recording at any time, with the blackboard; bad ids and times refused.

use std::time::{Duration, Instant};

use super::server::{
    LEG_FORM, Server, USER, add_patient, approve_gates, csrf, events, login, login_as, request,
};

/// How many nodes of `page` are drawn in state `c`.
fn drawn(page: &str, c: char) -> usize {
    page.matches(&format!(r#"data-status="{c}""#)).count()
}

#[test]
fn the_designer_view_follows_a_run_live_then_replays_its_recording_with_the_board() {
    let s = Server::with_users("400", &[(USER, "clinician"), ("dan", "designer")]);
    let cookie = login(&s.addr);
    let dan = login_as(&s.addr, "dan");
    let token = csrf(&request(&s.addr, "GET", "/patients", Some(&cookie), None).body);
    add_patient(&s.addr, &cookie, &token, "P3");
    let r = request(
        &s.addr,
        "POST",
        "/patients/1/runs",
        Some(&cookie),
        Some(&format!(
            "csrf={token}&{LEG_FORM}&check_pad=on&check_tape=on&check_patient=on"
        )),
    );
    assert_eq!(r.status, 303, "{}", r.body);
    // Live: the tree with the running nodes, and the script that follows the run.
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        let live = request(&s.addr, "GET", "/runs/1/designer", Some(&dan), None);
        assert_eq!(live.status, 200, "{}", live.body);
        assert!(live.body.contains(r#"<div id="designer""#), "the live view");
        if drawn(&live.body, 'R') > 0 {
            break;
        }
        assert!(Instant::now() < deadline, "no node ever ran: {}", live.body);
        std::thread::sleep(Duration::from_millis(200));
    }
    let snap = events(&s.addr, &dan, 1);
    let last = snap.last().expect("a snapshot");
    assert!(
        last["nodes"].as_str().is_some_and(|n| n.contains('R')),
        "{last}"
    );
    approve_gates(&s.addr, &cookie, &token, 1, 2);
    let deadline = Instant::now() + Duration::from_secs(300);
    while !request(&s.addr, "GET", "/runs/1/report", Some(&cookie), None)
        .body
        .contains("completed")
    {
        assert!(Instant::now() < deadline, "the run never completed");
        std::thread::sleep(Duration::from_millis(300));
    }
    // Replayed at its end: every step succeeded, and the board holds what the tree wrote.
    let end = request(&s.addr, "GET", "/runs/1/designer", Some(&dan), None);
    assert_eq!(end.status, 200, "{}", end.body);
    assert!(end.body.contains(r#"id="t-slider""#), "the time slider");
    assert!(drawn(&end.body, 's') > 10, "succeeded nodes drawn");
    assert_eq!(drawn(&end.body, 'R'), 0, "nothing runs at the end");
    // The strips' loop (trees/strips.ron) counted its two strips in `slot`.
    for key in [
        "strips#1/coverage",
        "strips#1/slot",
        "pattern",
        "apply_strip#1/strip_at",
    ] {
        assert!(
            end.body.contains(&format!(r#"<tr data-key="{key}">"#)),
            "no {key} on the board"
        );
    }
    // At the start nothing has run yet and no strip is covered.
    let start = request(&s.addr, "GET", "/runs/1/designer?t=0", Some(&dan), None);
    assert_eq!(start.status, 200, "{}", start.body);
    assert!(drawn(&start.body, 'i') > drawn(&end.body, 'i'));
    assert!(
        end.body.contains(
            r#"<tr data-key="strips#1/slot"><td>strips#1/slot</td><td class="value">1</td>"#
        ),
        "the second strip was the last"
    );
    assert!(!start.body.contains(r#"data-key="strips#1/coverage""#));
    assert!(
        start.body.contains(r#"data-key="pattern""#),
        "the parameters from the start"
    );
    // Between: something runs.
    let mid = request(&s.addr, "GET", "/runs/1/designer?t=30", Some(&dan), None);
    assert_eq!(mid.status, 200, "{}", mid.body);
    assert!(drawn(&mid.body, 'R') > 0, "a node runs 30 s in");
    for (query, want, says) in [
        ("?t=abc", 400, "t must be a time in seconds"),
        ("?t=-1", 400, "t must be a time in seconds"),
        ("?t=NaN", 400, "t must be a time in seconds"),
        ("?t=100000", 400, "t must be within the run"),
    ] {
        let r = request(
            &s.addr,
            "GET",
            &format!("/runs/1/designer{query}"),
            Some(&dan),
            None,
        );
        assert_eq!(r.status, want, "{query}: {}", r.body);
        assert!(r.body.contains(says), "{query}: {}", r.body);
    }
    assert_eq!(
        request(&s.addr, "GET", "/runs/99/designer", Some(&dan), None).status,
        404
    );
    assert_eq!(
        request(&s.addr, "GET", "/runs/x/designer", Some(&dan), None).status,
        400
    );
}
