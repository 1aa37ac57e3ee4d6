//! JSON written by hand into reused buffers, for the messages a run writes every tick.
//!
//! serde would allocate a value per message and print every float with all 17 digits;
//! here numbers get the decimals their meaning needs (0.01 mm, 0.1 mN), trailing zeros
//! trimmed, so messages stay small and their bytes depend on nothing but their values.

use std::fmt::Write;

use hal::{Pose, Vec3};

/// Append `x` with at most `decimals` decimals (`null` when not finite).
pub(crate) fn num(out: &mut String, x: f64, decimals: usize) {
    if !x.is_finite() {
        out.push_str("null");
        return;
    }
    let start = out.len();
    let _ = write!(out, "{x:.decimals$}");
    if out[start..].contains('.') {
        let trimmed = out[start..]
            .trim_end_matches('0')
            .trim_end_matches('.')
            .len();
        out.truncate(start + trimmed);
    }
    if &out[start..] == "-0" {
        out.truncate(start);
        out.push('0');
    }
}

/// Append an optional number (`null` for none).
pub(crate) fn opt(out: &mut String, x: Option<f64>, decimals: usize) {
    match x {
        Some(x) => num(out, x, decimals),
        None => out.push_str("null"),
    }
}

/// Append `s` as a JSON string, quoted and escaped.
pub(crate) fn string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

/// Append a Foxglove `time`: `{"sec":..,"nsec":..}`.
pub(crate) fn time(out: &mut String, ns: u64) {
    let _ = write!(
        out,
        r#"{{"sec":{},"nsec":{}}}"#,
        ns / 1_000_000_000,
        ns % 1_000_000_000
    );
}

/// Append `{"x":..,"y":..,"z":..}`.
pub(crate) fn vec3(out: &mut String, v: &Vec3, decimals: usize) {
    out.push_str(r#"{"x":"#);
    num(out, v.x, decimals);
    out.push_str(r#","y":"#);
    num(out, v.y, decimals);
    out.push_str(r#","z":"#);
    num(out, v.z, decimals);
    out.push('}');
}

/// Append a pose's rotation as `{"x":..,"y":..,"z":..,"w":..}`.
pub(crate) fn quat(out: &mut String, p: &Pose) {
    let q = p.rotation.quaternion();
    out.push_str(r#"{"x":"#);
    num(out, q.i, 6);
    out.push_str(r#","y":"#);
    num(out, q.j, 6);
    out.push_str(r#","z":"#);
    num(out, q.k, 6);
    out.push_str(r#","w":"#);
    num(out, q.w, 6);
    out.push('}');
}

/// The identity pose, as Foxglove primitives want one.
pub(crate) const IDENTITY: &str =
    r#"{"position":{"x":0,"y":0,"z":0},"orientation":{"x":0,"y":0,"z":0,"w":1}}"#;

/// Append a Foxglove `Color` from r, g, b, a in 0–1.
pub(crate) fn color(out: &mut String, c: [f64; 4]) {
    out.push_str(r#"{"r":"#);
    num(out, c[0], 3);
    out.push_str(r#","g":"#);
    num(out, c[1], 3);
    out.push_str(r#","b":"#);
    num(out, c[2], 3);
    out.push_str(r#","a":"#);
    num(out, c[3], 3);
    out.push('}');
}

#[cfg(test)]
mod tests {
    use super::*;

    fn n(x: f64, d: usize) -> String {
        let mut s = String::new();
        num(&mut s, x, d);
        s
    }

    #[test]
    fn numbers_keep_the_decimals_asked_for_and_no_trailing_zeros() {
        assert_eq!(n(1.5, 4), "1.5");
        assert_eq!(n(2.0, 4), "2");
        assert_eq!(n(0.123456, 3), "0.123");
        assert_eq!(n(-0.00001, 3), "0");
        assert_eq!(n(-1.25, 1), "-1.2");
        assert_eq!(n(120.0, 0), "120");
        assert_eq!(n(f64::NAN, 3), "null");
        assert_eq!(n(f64::INFINITY, 3), "null");
    }

    #[test]
    fn strings_are_escaped_into_valid_json() {
        let mut s = String::new();
        string(&mut s, "a \"b\"\\\n\u{1}é");
        let back: String = serde_json::from_str(&s).expect("valid JSON");
        assert_eq!(back, "a \"b\"\\\n\u{1}é");
    }

    #[test]
    fn poses_and_times_parse_back() {
        let mut s = String::new();
        s.push_str(r#"{"t":"#);
        time(&mut s, 12_000_000_345);
        let p = Pose::translation(0.1, -0.2, 0.3);
        s.push_str(r#","p":{"position":"#);
        vec3(&mut s, &p.translation.vector, 5);
        s.push_str(r#","orientation":"#);
        quat(&mut s, &p);
        s.push_str("}}");
        let v: serde_json::Value = serde_json::from_str(&s).expect("valid JSON");
        assert_eq!(v["t"]["sec"], 12);
        assert_eq!(v["t"]["nsec"], 345);
        assert_eq!(v["p"]["position"]["y"], -0.2);
        assert_eq!(v["p"]["orientation"]["w"], 1);
        let id: serde_json::Value = serde_json::from_str(IDENTITY).expect("valid JSON");
        assert_eq!(id["orientation"]["w"], 1);
    }
}
