//! Reading a test's injected faults in the scenario files' own syntax
//! (`FtSpike(from_s: 15.0, until_s: 15.02, force_n: 30.0)`): each item is handed to the
//! scenario's reader, and its errors are placed back in the test file.

use bt_core::syntax::ast::Ast;
use sim_hal::{Fault, Scenario, Site};

use super::values::Reader;

/// The faults written in `v`, a list; `None` after an error.
pub(crate) fn read_faults(r: &mut Reader<'_>, v: &Ast) -> Option<Vec<Fault>> {
    let items = r.list(v, "faults")?;
    let mut out = Vec::new();
    let mut ok = true;
    for item in items {
        match read_fault(r, item) {
            Some(f) => out.push(f),
            None => ok = false,
        }
    }
    ok.then_some(out)
}

fn read_fault(r: &mut Reader<'_>, item: &Ast) -> Option<Fault> {
    let text = &r.source.text[item.span.clone()];
    let fault: Fault = match ron::from_str(text) {
        Ok(f) => f,
        Err(e) => {
            let at = item.span.start + offset(text, e.span.start.line, e.span.start.col);
            r.error(
                "test-value",
                &(at..at.max(item.span.end.min(at + 1))),
                format!(
                    "{}; a fault is written as in scenario files, e.g. `FtSpike(from_s: 15.0, until_s: 15.02, force_n: 30.0)`",
                    e.code
                ),
            );
            return None;
        }
    };
    // The scenario's own check of what values can happen.
    let mut s = Scenario::new(Site::LowerLeg, 0);
    s.faults = vec![fault];
    if let Err(e) = s.validate("") {
        let why = match e {
            sim_hal::SimError::Scenario { message, .. } => message,
            other => other.to_string(),
        };
        r.error("test-value", &item.span, why);
        return None;
    }
    Some(fault)
}

/// The byte offset in `text` of 1-based `line` and character `col`.
fn offset(text: &str, line: usize, col: usize) -> usize {
    let mut at = 0;
    for (i, l) in text.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            return at
                + l.char_indices()
                    .nth(col.saturating_sub(1))
                    .map_or(l.len(), |(k, _)| k);
        }
        at += l.len();
    }
    text.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_count_characters_within_their_line() {
        assert_eq!(offset("abc", 1, 2), 1);
        assert_eq!(offset("ab\ncd", 2, 2), 4);
        assert_eq!(offset("é\nx", 1, 2), 2);
        assert_eq!(offset("ab", 5, 1), 2);
    }
}
