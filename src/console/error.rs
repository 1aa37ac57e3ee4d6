//! What goes wrong in the console: setting it up (typed, for the CLI) and answering a
//! request (an HTTP status and a message for the page).

use axum::http::StatusCode;
use axum::response::{Html, IntoResponse, Response};
use thiserror::Error;

/// Why the console could not start, or a record could not be read or written.
#[derive(Debug, Error)]
pub enum ConsoleError {
    /// The database failed.
    #[error("database: {0}")]
    Db(String),
    /// A request or command gave a value that cannot be used.
    #[error("{0}")]
    Input(String),
    /// The server could not bind or serve.
    #[error("server: {0}")]
    Serve(String),
    /// Hashing a password failed.
    #[error("password hashing: {0}")]
    Hash(String),
    /// The run could not be set up.
    #[error(transparent)]
    Run(#[from] crate::Error),
    /// A run's recording could not be read (the designer view's replay).
    #[error(transparent)]
    Recording(#[from] crate::record::RecordError),
}

/// A request's failure as the browser sees it.
#[derive(Debug)]
pub struct HttpError {
    /// Status code.
    pub status: StatusCode,
    /// What went wrong, in words.
    pub message: String,
}

impl HttpError {
    /// 400 with a message.
    pub fn bad(message: impl Into<String>) -> Self {
        HttpError {
            status: StatusCode::BAD_REQUEST,
            message: message.into(),
        }
    }
    /// 404 naming what was not found.
    pub fn not_found(what: impl Into<String>) -> Self {
        HttpError {
            status: StatusCode::NOT_FOUND,
            message: format!("{} not found", what.into()),
        }
    }
    /// 403 with a reason.
    pub fn forbidden(message: impl Into<String>) -> Self {
        HttpError {
            status: StatusCode::FORBIDDEN,
            message: message.into(),
        }
    }
}

impl From<ConsoleError> for HttpError {
    fn from(e: ConsoleError) -> Self {
        match e {
            ConsoleError::Input(m) => HttpError::bad(m),
            other => HttpError {
                status: StatusCode::INTERNAL_SERVER_ERROR,
                message: other.to_string(),
            },
        }
    }
}

impl IntoResponse for HttpError {
    fn into_response(self) -> Response {
        (self.status, Html(error_page(self.status, &self.message))).into_response()
    }
}

/// The page of a failed request: its status and what went wrong (standalone: it needs
/// no session).
fn error_page(status: StatusCode, message: &str) -> String {
    let title = format!(
        "{} {}",
        status.as_u16(),
        status.canonical_reason().unwrap_or("")
    );
    let message = message
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;");
    format!(
        r#"<!doctype html><html lang="en"><head><meta charset="utf-8"><title>{title} — redress</title><link rel="stylesheet" href="/assets/console.css"></head><body><header><a href="/patients" class="brand">redress console</a></header><main><h1>{title}</h1><p class="error" id="error">{message}</p><p><a href="/patients">Back</a></p></main></body></html>"#
    )
}
