//! The console's stylesheet and script, embedded in the binary: no front-end build.

/// (content type, body) of asset `name`.
pub fn get(name: &str) -> Option<(&'static str, &'static str)> {
    match name {
        "console.css" => Some((
            "text/css; charset=utf-8",
            include_str!("assets/console.css"),
        )),
        "live.js" => Some((
            "text/javascript; charset=utf-8",
            include_str!("assets/live.js"),
        )),
        "designer.js" => Some((
            "text/javascript; charset=utf-8",
            include_str!("assets/designer.js"),
        )),
        _ => None,
    }
}
