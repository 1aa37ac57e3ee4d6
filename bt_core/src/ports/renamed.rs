//! A port's former name and unit, so that a tree still written with them is told, when it
//! loads, what the port is called now and how to convert its value.

use serde::Serialize;

use crate::value::Value;

/// What a port was called before, and how its old numbers become its new ones: a value in
/// `unit` times `factor` is the same quantity in the port's unit (m → mm: 1000).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Renamed {
    /// The former name (`length`).
    pub name: &'static str,
    /// The former unit (`m`).
    pub unit: &'static str,
    /// What a number in the former unit is multiplied by to be in the port's unit.
    pub factor: f64,
}

impl Renamed {
    /// The help for a tree that names the port `self.name`: its new name and the
    /// conversion, shown on the file's own value when it gave a number (`given`), on 1
    /// otherwise: "`length` is now `length_mm` (millimetres: 0.12 m is 120 mm)".
    pub fn help(&self, port: &str, unit: Option<&str>, given: Option<&Value>) -> String {
        let unit = unit.unwrap_or("");
        let old = match given {
            Some(Value::Float(x)) => vec![*x],
            Some(Value::Int(i)) => vec![*i as f64],
            Some(Value::FloatList(xs)) if !xs.is_empty() => xs.to_vec(),
            _ => vec![1.0],
        };
        let new: Vec<f64> = old.iter().map(|x| x * self.factor).collect();
        format!(
            "`{}` is now `{port}` ({}: {} {} is {} {unit})",
            self.name,
            unit_name(unit),
            numbers(&old),
            self.unit,
            numbers(&new),
        )
    }
}

/// A unit's name in words, for the symbols ports use; any other unit as written.
pub fn unit_name(unit: &str) -> &str {
    match unit {
        "mm" => "millimetres",
        "mm/s" => "millimetres per second",
        "m" => "metres",
        "m/s" => "metres per second",
        "°" | "deg" => "degrees",
        "rad" => "radians",
        "N" => "newtons",
        other => other,
    }
}

/// One number, or a list as a tree file writes it (`[180, 0, 0]`), to six decimals at most.
fn numbers(xs: &[f64]) -> String {
    match xs {
        [x] => number(*x),
        _ => format!(
            "[{}]",
            xs.iter().map(|x| number(*x)).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// A number to six decimals, without the zeros a rounding leaves (120, not 120.000000).
fn number(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    match s {
        "-0" => "0".to_string(),
        s => s.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;

    const LENGTH: Renamed = Renamed {
        name: "length",
        unit: "m",
        factor: 1000.0,
    };

    #[test]
    fn the_help_converts_the_files_own_number() {
        assert_eq!(
            LENGTH.help("length_mm", Some("mm"), Some(&Value::Float(0.12))),
            "`length` is now `length_mm` (millimetres: 0.12 m is 120 mm)"
        );
        assert_eq!(
            LENGTH.help("length_mm", Some("mm"), Some(&Value::Int(1))),
            "`length` is now `length_mm` (millimetres: 1 m is 1000 mm)"
        );
    }

    #[test]
    fn a_key_or_no_value_is_shown_converting_one() {
        let speed = Renamed {
            name: "speed",
            unit: "m/s",
            factor: 1000.0,
        };
        assert_eq!(
            speed.help(
                "speed_mm_s",
                Some("mm/s"),
                Some(&Value::Str(Arc::from("{v}")))
            ),
            "`speed` is now `speed_mm_s` (millimetres per second: 1 m/s is 1000 mm/s)"
        );
        assert_eq!(
            speed.help("speed_mm_s", Some("mm/s"), None),
            "`speed` is now `speed_mm_s` (millimetres per second: 1 m/s is 1000 mm/s)"
        );
    }

    #[test]
    fn a_list_converts_each_number() {
        let rpy = Renamed {
            name: "rpy",
            unit: "rad",
            factor: 180.0 / std::f64::consts::PI,
        };
        let given = Value::FloatList(Arc::from([std::f64::consts::PI, 0.0, -0.0].as_slice()));
        assert_eq!(
            rpy.help("rpy_deg", Some("°"), Some(&given)),
            "`rpy` is now `rpy_deg` (degrees: [3.141593, 0, 0] rad is [180, 0, 0] °)"
        );
    }

    #[test]
    fn units_are_named_in_words_and_others_kept() {
        assert_eq!(unit_name("mm"), "millimetres");
        assert_eq!(unit_name("°"), "degrees");
        assert_eq!(unit_name("strips"), "strips");
    }
}
