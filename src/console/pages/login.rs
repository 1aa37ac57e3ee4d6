//! The login page.

use super::layout::{esc, page};

/// The login form, with an error when the last attempt failed.
pub fn login(error: Option<&str>) -> String {
    let err = error.map_or(String::new(), |e| {
        format!(r#"<p class="error" id="error">{}</p>"#, esc(e))
    });
    page(
        "Log in",
        None,
        None,
        &format!(
            r#"{err}<form method="post" action="/login" class="card"><label>Name <input name="name" id="name" required maxlength="64" autocomplete="username"></label><label>Password <input type="password" name="password" id="password" required maxlength="256" autocomplete="current-password"></label><button id="login">Log in</button></form>"#
        ),
    )
}
