//! The frame every page shares, and HTML escaping.

use crate::console::access::{Action, may};
use crate::console::db::User;
use crate::console::robot::ConsoleRobot;

/// Escape text for HTML.
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            c => o.push(c),
        }
    }
    o
}

/// A page: the header with the robot runs act on, the user and the CSRF token (for
/// scripts), then `body`.
pub fn page(title: &str, user: Option<&User>, robot: Option<&ConsoleRobot>, body: &str) -> String {
    let (who, csrf) = match user {
        Some(u) => (
            format!(
                r#"{}<span class="who">{} ({})</span><form method="post" action="/logout" class="inline"><input type="hidden" name="csrf" value="{}"><button>Log out</button></form>"#,
                if may(u.role, Action::Audit) {
                    r#"<a href="/audit" id="audit-link">Audit log</a>"#
                } else {
                    ""
                },
                esc(&u.name),
                u.role.as_str(),
                esc(&u.csrf)
            ),
            esc(&u.csrf),
        ),
        None => (String::new(), String::new()),
    };
    let robot = robot.map_or(String::new(), badge);
    format!(
        r#"<!doctype html><html lang="en"><head><meta charset="utf-8"><meta name="csrf" content="{csrf}"><title>{t} — redress</title><link rel="stylesheet" href="/assets/console.css"></head><body><header><a href="/patients" class="brand">redress console</a>{robot}{who}</header><main><h1>{t}</h1>{body}</main></body></html>"#,
        t = esc(title)
    )
}

/// Which robot runs act on, so that a clinician knows before Start whether arms move.
fn badge(robot: &ConsoleRobot) -> String {
    let (class, title) = if robot.is_real() {
        (
            "real",
            "Runs move the real robot's arms, each once its preflight passed",
        )
    } else {
        ("sim", "Runs are simulated: no arm moves")
    };
    format!(
        r#"<span class="robot {class}" id="robot" title="{title}">{}</span>"#,
        esc(&robot.label())
    )
}
