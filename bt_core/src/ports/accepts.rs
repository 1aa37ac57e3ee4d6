//! What one port accepts beyond its type, as a handle carries it from the declaration.

use super::range::Range;
use crate::value::Value;

/// A port's unit, range and choices, copied from its declaration into its handle.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Accepts {
    pub unit: Option<&'static str>,
    pub range: Option<Range>,
    pub choices: &'static [&'static str],
}

impl Accepts {
    /// Whether it refuses anything of the port's type (a range or choices).
    pub fn restricts(&self) -> bool {
        self.range.is_some() || !self.choices.is_empty()
    }

    /// Why port `name` refuses `v`, or `None` when it accepts it.
    pub fn refusal(&self, name: &str, v: &Value) -> Option<String> {
        if let Some(why) = self.range.and_then(|r| r.refusal(v, self.unit)) {
            return Some(why);
        }
        match v {
            Value::Str(s) if !self.choices.is_empty() && !self.choices.contains(&&**s) => {
                Some(format!(
                    "unknown {name} {:?}: use {}",
                    &**s,
                    use_one_of(self.choices)
                ))
            }
            _ => None,
        }
    }
}

/// What a refusal tells a designer to use: `"a" or "b"`, or for a longer list `one of a,
/// b, c` (the names as a tree file writes them, the wording the skills always used).
fn use_one_of(choices: &[&str]) -> String {
    if choices.len() <= 2 {
        either(choices)
    } else {
        format!("one of {}", choices.join(", "))
    }
}

/// Choices as a sentence lists them: `"a"`, `"a" or "b"`, `"a", "b" or "c"`.
pub(crate) fn either(choices: &[&str]) -> String {
    let quoted: Vec<String> = choices.iter().map(|c| format!("{c:?}")).collect();
    match quoted.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}
