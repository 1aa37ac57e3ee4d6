//! What lies on the skin at the end, by the simulator's truth: the strips, the old
//! dressing and the pad.

use super::super::case::Measured;
use super::miss::unless;

/// `coverage_min:` every strip covers at least `min`.
pub(super) fn coverage_min(min: f64, m: &Measured) -> Option<String> {
    per_strip(m, |s| {
        (s.coverage < min).then(|| format!("covers {:.3}", s.coverage))
    })
}

/// `wrinkles_max:` no strip has more than `n` wrinkles.
pub(super) fn wrinkles_max(n: usize, m: &Measured) -> Option<String> {
    per_strip(m, |s| {
        (s.wrinkles > n).then(|| format!("has {} wrinkle(s)", s.wrinkles))
    })
}

/// `strips:` `n` strips lie on the skin.
pub(super) fn strips(n: usize, m: &Measured) -> Option<String> {
    let on = m.truth.strips.len();
    unless(on == n, format!("{on} strip(s) on the skin"))
}

/// `strips_released:` no strip is still held (or some is).
pub(super) fn strips_released(want: bool, m: &Measured) -> Option<String> {
    let t = &m.truth;
    let held = t.strips.iter().filter(|s| s.held).count();
    unless(
        (held == 0) == want,
        format!("{held} of {} strip(s) still held", t.strips.len()),
    )
}

/// `strip_length_min_mm:` every strip is at least `min` long.
pub(super) fn strip_length_min_mm(min: f64, m: &Measured) -> Option<String> {
    per_strip(m, |s| {
        (s.length * 1e3 < min).then(|| format!("is {:.1} mm", s.length * 1e3))
    })
}

/// `strip_length_max_mm:` no strip is longer than `max`.
pub(super) fn strip_length_max_mm(max: f64, m: &Measured) -> Option<String> {
    per_strip(m, |s| {
        (s.length * 1e3 > max).then(|| format!("is {:.1} mm", s.length * 1e3))
    })
}

/// `dressing_off:` the old dressing is wholly detached with its gauze (or is not).
pub(super) fn dressing_off(want: bool, m: &Measured) -> Option<String> {
    let Some(d) = &m.truth.dressing else {
        return Some("the world has no old dressing".into());
    };
    let off = d.detached >= d.length - 1e-3 && d.gauze_removed;
    unless(
        off == want,
        format!(
            "{:.1} of {:.1} mm detached, its gauze {}",
            d.detached * 1e3,
            d.length * 1e3,
            if d.gauze_removed { "off" } else { "still on" }
        ),
    )
}

/// `pad_offset_max_mm:` the pad lies within `max` of the wound.
pub(super) fn pad_offset_max_mm(max: f64, m: &Measured) -> Option<String> {
    let Some(g) = &m.truth.gauze else {
        return Some("no pad lies on the skin".into());
    };
    unless(
        g.offset * 1e3 <= max,
        format!("the pad lies {:.2} mm from the wound", g.offset * 1e3),
    )
}

/// `pad_flat_min:` at least `min` of the pad lies on the skin.
pub(super) fn pad_flat_min(min: f64, m: &Measured) -> Option<String> {
    let Some(g) = &m.truth.gauze else {
        return Some("no pad lies on the skin".into());
    };
    unless(
        g.flat >= min,
        format!("{:.3} of the pad lies on the skin", g.flat),
    )
}

/// `bad` of every strip on the skin; no strip is a miss too (nothing to measure).
fn per_strip(m: &Measured, bad: impl Fn(&hal::StripReport) -> Option<String>) -> Option<String> {
    if m.truth.strips.is_empty() {
        return Some("no strip lies on the skin".into());
    }
    let misses: Vec<String> = m
        .truth
        .strips
        .iter()
        .enumerate()
        .filter_map(|(i, s)| bad(s).map(|b| format!("strip {} {b}", i + 1)))
        .collect();
    (!misses.is_empty()).then(|| misses.join(", "))
}
