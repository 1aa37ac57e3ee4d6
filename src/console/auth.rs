//! Passwords (Argon2id), session tokens, the session cookie and the CSRF check.

use argon2::Argon2;
use argon2::password_hash::rand_core::{OsRng, RngCore};
use argon2::password_hash::{PasswordHash, PasswordHasher, PasswordVerifier, SaltString};
use axum::extract::FromRequestParts;
use axum::http::header::COOKIE;
use axum::http::request::Parts;
use axum::response::{IntoResponse, Redirect, Response};

use crate::console::db::User;
use crate::console::error::{ConsoleError, HttpError};
use crate::console::state::AppState;

/// The session cookie's name.
pub const COOKIE_NAME: &str = "redress_session";

/// An Argon2id hash of `password` with a fresh salt.
pub fn hash_password(password: &str) -> Result<String, ConsoleError> {
    let salt = SaltString::generate(&mut OsRng);
    Argon2::default()
        .hash_password(password.as_bytes(), &salt)
        .map(|h| h.to_string())
        .map_err(|e| ConsoleError::Hash(e.to_string()))
}

/// Whether `password` matches `hash`.
pub fn verify_password(password: &str, hash: &str) -> bool {
    PasswordHash::new(hash).is_ok_and(|h| {
        Argon2::default()
            .verify_password(password.as_bytes(), &h)
            .is_ok()
    })
}

/// 32 random bytes from the OS, as hex: session tokens and CSRF tokens.
pub fn token() -> String {
    let mut b = [0u8; 32];
    OsRng.fill_bytes(&mut b);
    b.iter().map(|x| format!("{x:02x}")).collect()
}

/// The `Set-Cookie` value of a session: HttpOnly (no script reads it) and SameSite=Strict
/// (no other site's page sends it). Not `Secure`: the console is served over plain HTTP
/// on the loopback interface, where browsers would drop a Secure cookie from a non-local
/// name.
pub fn session_cookie(token: &str) -> String {
    format!("{COOKIE_NAME}={token}; HttpOnly; SameSite=Strict; Path=/; Max-Age=43200")
}

/// The `Set-Cookie` value that ends a session.
pub fn cleared_cookie() -> String {
    format!("{COOKIE_NAME}=; HttpOnly; SameSite=Strict; Path=/; Max-Age=0")
}

/// The session token of a request, from its cookie.
pub fn session_token(parts: &Parts) -> Option<String> {
    parts
        .headers
        .get_all(COOKIE)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(';'))
        .filter_map(|kv| kv.trim().split_once('='))
        .find(|(k, _)| *k == COOKIE_NAME)
        .map(|(_, v)| v.to_owned())
}

/// Refuses a state-changing request whose form does not carry the session's CSRF token.
pub fn check_csrf(user: &User, sent: &str) -> Result<(), HttpError> {
    // Both are 64 hex digits from `token`; the comparison does not stop at the first
    // difference, so its time does not tell how much of a guess was right.
    let same = user.csrf.len() == sent.len()
        && user
            .csrf
            .bytes()
            .zip(sent.bytes())
            .fold(0u8, |acc, (a, b)| acc | (a ^ b))
            == 0;
    if same {
        Ok(())
    } else {
        Err(HttpError::forbidden(
            "the form's security token is missing or stale: reload the page and try again",
        ))
    }
}

/// A logged-in user; a request without a session is sent to the login page (pages) or
/// refused with 401 (the JSON and event endpoints, under `/api/`).
pub struct LoggedIn(pub User);

/// Why a request has no user.
pub enum NotLoggedIn {
    /// Go and log in.
    Redirect,
    /// 401 for scripts.
    Unauthorized,
    /// The database failed.
    Failed(HttpError),
}

impl IntoResponse for NotLoggedIn {
    fn into_response(self) -> Response {
        match self {
            NotLoggedIn::Redirect => Redirect::to("/login").into_response(),
            NotLoggedIn::Unauthorized => HttpError {
                status: axum::http::StatusCode::UNAUTHORIZED,
                message: "log in first".into(),
            }
            .into_response(),
            NotLoggedIn::Failed(e) => e.into_response(),
        }
    }
}

impl FromRequestParts<AppState> for LoggedIn {
    type Rejection = NotLoggedIn;

    async fn from_request_parts(
        parts: &mut Parts,
        state: &AppState,
    ) -> Result<Self, Self::Rejection> {
        let none = if parts.uri.path().starts_with("/api/") {
            NotLoggedIn::Unauthorized
        } else {
            NotLoggedIn::Redirect
        };
        let Some(token) = session_token(parts) else {
            return Err(none);
        };
        match state.db.session_user(&token) {
            Ok(Some(u)) => Ok(LoggedIn(u)),
            Ok(None) => Err(none),
            Err(e) => Err(NotLoggedIn::Failed(e.into())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hash_verifies_its_password_only() {
        let h = hash_password("correct horse").expect("hashes");
        assert!(h.starts_with("$argon2id$"), "{h}");
        assert!(verify_password("correct horse", &h));
        assert!(!verify_password("wrong", &h));
        assert!(!verify_password("correct horse", "not a hash"));
    }

    #[test]
    fn tokens_are_fresh_and_the_cookie_is_strict() {
        assert_ne!(token(), token());
        assert_eq!(token().len(), 64);
        let c = session_cookie("abc");
        assert!(
            c.contains("HttpOnly") && c.contains("SameSite=Strict"),
            "{c}"
        );
    }
}
