//! `redress serve` end to end: a server on a free port with its own data folder, driven
//! over HTTP (`http.rs`: access, CSRF, bad input, a whole run with its gates and a Stop)
//! and in headless Chromium (`browser.rs`); the preview before Start (`preview.rs`); the
//! robot of `--hal` (`hal.rs`).

mod access;
mod browser;
mod designer;
mod hal;
mod http;
mod preview;
mod server;
