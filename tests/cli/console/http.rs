//! The console over HTTP: access, CSRF, bad input, and a whole run.

use std::time::{Duration, Instant};

use super::server::{LEG_FORM, Server, add_patient, csrf, events, login, request, stop};

#[test]
fn pages_and_events_need_a_login_and_posts_need_the_csrf_token() {
    let s = Server::start("100");
    let r = request(&s.addr, "GET", "/patients", None, None);
    assert_eq!(r.status, 303);
    assert_eq!(r.header("location"), Some("/login"));
    assert_eq!(
        request(&s.addr, "GET", "/api/runs/1/events", None, None).status,
        401
    );
    let bad = request(
        &s.addr,
        "POST",
        "/login",
        None,
        Some("name=ana&password=wrong-one"),
    );
    assert_eq!(bad.status, 401);
    assert!(bad.body.contains("wrong password"), "{}", bad.body);
    let cookie = login(&s.addr);
    let page = request(&s.addr, "GET", "/patients", Some(&cookie), None);
    assert_eq!(page.status, 200);
    let token = csrf(&page.body);
    let forged = request(
        &s.addr,
        "POST",
        "/patients",
        Some(&cookie),
        Some("csrf=0000&pseudonym=P1&skin=normal"),
    );
    assert_eq!(forged.status, 403, "{}", forged.body);
    let ok = request(
        &s.addr,
        "POST",
        "/patients",
        Some(&cookie),
        Some(&format!("csrf={token}&pseudonym=P1&notes=&skin=fragile")),
    );
    assert_eq!(ok.status, 303, "{}", ok.body);
    assert_eq!(ok.header("location"), Some("/patients/1"));
}

#[test]
fn bad_input_gets_a_clear_4xx_and_never_a_crash() {
    let s = Server::start("100");
    let cookie = login(&s.addr);
    let token = csrf(&request(&s.addr, "GET", "/patients", Some(&cookie), None).body);
    let cases = [
        ("GET", "/patients/abc", None, 400),
        ("GET", "/patients/999", None, 404),
        ("GET", "/runs/999", None, 404),
        ("GET", "/nowhere", None, 404),
        (
            "POST",
            "/patients",
            Some(format!("csrf={token}&pseudonym=Jane%20Doe&skin=normal")),
            400,
        ),
        (
            "POST",
            "/patients",
            Some(format!("csrf={token}&pseudonym=P2&skin=paper")),
            400,
        ),
        ("POST", "/patients", Some(format!("csrf={token}")), 400),
        (
            "POST",
            "/patients",
            Some(format!(
                "csrf={token}&pseudonym={}&skin=normal",
                "x".repeat(20_000)
            )),
            413,
        ),
        ("POST", "/runs/5/stop", Some(format!("csrf={token}")), 404),
    ];
    for (method, path, form, want) in cases {
        let r = request(&s.addr, method, path, Some(&cookie), form.as_deref());
        assert_eq!(r.status, want, "{method} {path}: {}", r.body);
    }
    // The server is still there.
    assert_eq!(
        request(&s.addr, "GET", "/patients", Some(&cookie), None).status,
        200
    );
}

#[test]
fn a_run_waits_at_each_gate_until_approved_and_stop_ends_it_with_a_safe_abort_on_record() {
    let s = Server::start("200");
    let cookie = login(&s.addr);
    let token = csrf(&request(&s.addr, "GET", "/patients", Some(&cookie), None).body);
    add_patient(&s.addr, &cookie, &token, "P7");
    let form = format!("csrf={token}&{LEG_FORM}&check_pad=on&check_tape=on");
    let unticked = request(
        &s.addr,
        "POST",
        "/patients/1/runs",
        Some(&cookie),
        Some(&form),
    );
    assert_eq!(unticked.status, 400);
    assert!(
        unticked.body.contains("error-checklist"),
        "the checklist's error is beside it"
    );
    let started = Instant::now();
    let r = request(
        &s.addr,
        "POST",
        "/patients/1/runs",
        Some(&cookie),
        Some(&format!("{form}&check_patient=on")),
    );
    assert_eq!(r.status, 303, "{}", r.body);
    assert_eq!(r.header("location"), Some("/runs/1"));
    let first = events(&s.addr, &cookie, 1);
    println!(
        "first live update {:.0} ms after Start; {} updates in 0.7 s",
        started.elapsed().as_secs_f64() * 1e3,
        first.len()
    );
    assert!(!first.is_empty(), "the live stream sends the state at once");
    // The peel gate, then the strips' gate: each holds the run until approved.
    for gate in ["Peel", "strips"] {
        let deadline = Instant::now() + Duration::from_secs(120);
        let q = loop {
            let evs = events(&s.addr, &cookie, 1);
            if let Some(q) = evs
                .last()
                .and_then(|e| e.get("question"))
                .filter(|q| !q.is_null())
            {
                break q.clone();
            }
            assert!(Instant::now() < deadline, "no gate asking about {gate}");
        };
        assert!(q["message"].as_str().unwrap_or("").contains(gate), "{q}");
        let held = events(&s.addr, &cookie, 1);
        assert_eq!(
            held.last().map(|e| e["state"].clone()),
            Some("waiting".into())
        );
        let ticket = q["ticket"].as_u64().expect("a ticket");
        let a = request(
            &s.addr,
            "POST",
            "/runs/1/confirm",
            Some(&cookie),
            Some(&format!("csrf={token}&ticket={ticket}&answer=approve")),
        );
        assert_eq!(a.status, 204, "{}", a.body);
    }
    // Mid-motion (a strip being taken or placed, not at a gate): Stop.
    let evs = events(&s.addr, &cookie, 1);
    let last = evs.last().expect("an update");
    assert_eq!(last["state"], "running", "{last}");
    let stop = stop(&s.addr, &cookie, &token, 1);
    assert_eq!(stop.status, 204);
    let deadline = Instant::now() + Duration::from_secs(60);
    let report = loop {
        let r = request(&s.addr, "GET", "/runs/1/report", Some(&cookie), None);
        if r.body.contains("Stopped by the operator") {
            break r.body;
        }
        assert!(
            Instant::now() < deadline,
            "the stopped run never reported: {}",
            r.body
        );
        std::thread::sleep(Duration::from_millis(200));
    };
    assert!(
        report.contains("id=\"left-in\""),
        "the report says the state left: {report}"
    );
    assert!(
        report.contains("backed off") || report.contains("holding"),
        "{report}"
    );
    let rec = std::fs::read_dir(s.data.path().join("recordings"))
        .expect("recordings")
        .count();
    assert_eq!(rec, 1, "the run is recorded");
    let history = request(&s.addr, "GET", "/patients/1", Some(&cookie), None).body;
    assert!(
        history.contains("Stopped by the operator"),
        "the history lists it"
    );
}
