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
        let body = crate::console::pages::layout::error_page(self.status, &self.message);
        (self.status, Html(body)).into_response()
    }
}
