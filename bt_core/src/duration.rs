//! Durations as task designers write them: `"500ms"`, `"2s"`, `"1.5min"`.

use std::time::Duration;

/// Units accepted after the number, with their length in nanoseconds.
const UNITS: [(&str, f64); 6] = [
    ("ns", 1.0),
    ("us", 1e3),
    ("ms", 1e6),
    ("s", 1e9),
    ("min", 60e9),
    ("h", 3600e9),
];

/// Parse `"<number><unit>"` with unit one of ns, us, ms, s, min, h (spaces allowed between).
pub fn parse_duration(text: &str) -> Result<Duration, String> {
    let t = text.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '_'))
        .unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let unit = unit.trim();
    let expected = || {
        format!(
            "expected a duration such as \"500ms\" or \"2s\" (units: ns, us, ms, s, min, h), found {text:?}"
        )
    };
    let value: f64 = num.replace('_', "").parse().map_err(|_| expected())?;
    let scale = UNITS
        .iter()
        .find(|(u, _)| *u == unit)
        .map(|(_, s)| *s)
        .ok_or_else(expected)?;
    let nanos = value * scale;
    if !nanos.is_finite() || nanos > u64::MAX as f64 {
        return Err(format!("duration {text:?} is too long"));
    }
    Ok(Duration::from_nanos(nanos.round() as u64))
}

/// Format a duration exactly, in the largest unit that divides it (inverse of [`parse_duration`]).
pub fn format_duration(d: Duration) -> String {
    let n = d.as_nanos();
    if n == 0 {
        return "0s".into();
    }
    UNITS
        .iter()
        .rev()
        .find(|(_, scale)| n.is_multiple_of(*scale as u128))
        .map(|(unit, scale)| format!("{}{unit}", n / (*scale as u128)))
        .unwrap_or_else(|| format!("{n}ns"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_units_and_fractions() {
        assert_eq!(parse_duration("500ms").unwrap(), Duration::from_millis(500));
        assert_eq!(parse_duration("1.5s").unwrap(), Duration::from_millis(1500));
        assert_eq!(parse_duration("2 min").unwrap(), Duration::from_secs(120));
        assert_eq!(parse_duration("10us").unwrap(), Duration::from_micros(10));
        assert!(parse_duration("5").is_err());
        assert!(parse_duration("5 parsecs").is_err());
        assert!(parse_duration("").is_err());
        assert!(parse_duration("1e999s").is_err());
    }

    #[test]
    fn format_round_trips() {
        for d in [
            Duration::from_millis(500),
            Duration::from_millis(1500),
            Duration::from_secs(120),
            Duration::from_secs(7200),
            Duration::from_nanos(7),
            Duration::from_micros(250),
        ] {
            assert_eq!(
                parse_duration(&format_duration(d)).unwrap(),
                d,
                "{}",
                format_duration(d)
            );
        }
    }
}
