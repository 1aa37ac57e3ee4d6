//! Access by role: what clinicians, designers and admins may do, each refusal a 403 page
//! in plain words; and the admins' audit log, a page at a time.

use super::server::{LEG_FORM, Server, USER, add_patient, csrf, login, login_as, request};

fn server() -> Server {
    Server::with_users(
        "100",
        &[(USER, "clinician"), ("dan", "designer"), ("ada", "admin")],
    )
}

#[test]
fn each_role_may_do_its_own_work_and_is_refused_the_rest_in_plain_words() {
    let s = server();
    let (ana, dan, ada) = (
        login(&s.addr),
        login_as(&s.addr, "dan"),
        login_as(&s.addr, "ada"),
    );
    let token = |c: &str| csrf(&request(&s.addr, "GET", "/patients", Some(c), None).body);
    let add = |c: &str, id: &str| add_patient(&s.addr, c, &token(c), id);
    assert_eq!(add(&ana, "P1").status, 303, "a clinician adds patients");
    assert_eq!(add(&ada, "P2").status, 303, "so does an admin");
    let refused = add(&dan, "P3");
    assert_eq!(refused.status, 403, "{}", refused.body);
    assert!(
        refused
            .body
            .contains("a designer may not add or edit patients")
            && refused.body.contains("that needs a clinician or admin"),
        "{}",
        refused.body
    );
    // A designer sees the patient and the history, without the forms that change them.
    let seen = request(&s.addr, "GET", "/patients/1", Some(&dan), None);
    assert_eq!(seen.status, 200);
    assert!(!seen.body.contains(r#"id="run-form""#), "no new-run form");
    assert!(
        request(&s.addr, "GET", "/patients/1", Some(&ana), None)
            .body
            .contains(r#"id="run-form""#)
    );
    let leg = LEG_FORM;
    let cases = [
        (&dan, "GET", format!("/patients/1/preview?{leg}"), None, 403),
        (
            &dan,
            "POST",
            "/patients/1/runs".to_string(),
            Some(format!(
                "csrf={}&{leg}&check_pad=on&check_tape=on&check_patient=on",
                token(&dan)
            )),
            403,
        ),
        (
            &dan,
            "POST",
            "/runs/1/confirm".to_string(),
            Some(format!("csrf={}&ticket=1&answer=approve", token(&dan))),
            403,
        ),
        (&ana, "GET", "/runs/1/designer".to_string(), None, 403),
        (&ana, "GET", "/audit".to_string(), None, 403),
        (&dan, "GET", "/audit".to_string(), None, 403),
        (&ada, "GET", "/audit".to_string(), None, 200),
        (&ada, "GET", format!("/patients/1/preview?{leg}"), None, 200),
        (&dan, "GET", "/runs/1/designer".to_string(), None, 404),
        (
            &dan,
            "POST",
            "/runs/1/stop".to_string(),
            Some(format!("csrf={}", token(&dan))),
            404,
        ),
    ];
    for (who, method, path, form, want) in cases {
        let r = request(&s.addr, method, &path, Some(who), form.as_deref());
        assert_eq!(r.status, want, "{method} {path}: {}", r.body);
        if want == 403 {
            assert!(r.body.contains("You are logged in as"), "{}", r.body);
        }
    }
    let audit = request(&s.addr, "GET", "/audit", Some(&ada), None).body;
    assert!(
        audit.contains(r#"<td class="action">denied</td>"#),
        "refusals are audited"
    );
    assert!(audit.contains(r#"<td class="action">patient.create</td>"#));
    assert!(
        audit.contains(r#"id="audit-link""#),
        "admins find the log in the header"
    );
    assert!(
        !request(&s.addr, "GET", "/patients", Some(&ana), None)
            .body
            .contains(r#"id="audit-link""#)
    );
}

#[test]
fn the_audit_log_lists_who_did_what_when_a_page_at_a_time() {
    let s = server();
    // The three users added (audited by `redress users add`), 55 failed logins, each
    // audited, and the admin's own login.
    for i in 0..55 {
        request(
            &s.addr,
            "POST",
            "/login",
            None,
            Some(&format!("name=nobody{i}&password=x")),
        );
    }
    let ada = login_as(&s.addr, "ada");
    let first = request(&s.addr, "GET", "/audit", Some(&ada), None);
    assert_eq!(first.status, 200, "{}", first.body);
    let b = &first.body;
    assert!(b.contains("59 recorded action(s)"), "{b}");
    assert!(b.contains(r#"page <b id="page">1</b> of 2"#), "{b}");
    assert_eq!(b.matches(r#"<td class="action">"#).count(), 50, "50 a page");
    // Newest first: the admin's login, then the last failed one.
    let login_at = b.find(r#"<td>ada</td><td class="action">login</td>"#);
    let failed_at = b.find("<td>nobody54</td>");
    assert!(login_at.is_some() && login_at < failed_at, "{b}");
    assert!(b.contains(r#"data-t=""#), "each dated");
    assert!(b.contains(r#"id="older""#) && !b.contains(r#"id="newer""#));
    let second = request(&s.addr, "GET", "/audit?page=2", Some(&ada), None);
    assert_eq!(second.status, 200);
    assert_eq!(second.body.matches(r#"<td class="action">"#).count(), 9);
    let oldest = second.body.rfind("<tr>").map(|i| &second.body[i..]);
    assert!(
        second.body.contains("<td>nobody0</td>") && oldest.is_some_and(|r| r.contains("ana")),
        "the oldest last: {}",
        second.body
    );
    for (q, want) in [
        ("?page=0", 400),
        ("?page=abc", 400),
        ("?page=-2", 400),
        ("?page=3", 404),
    ] {
        let r = request(&s.addr, "GET", &format!("/audit{q}"), Some(&ada), None);
        assert_eq!(r.status, want, "{q}: {}", r.body);
    }
}
