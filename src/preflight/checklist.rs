//! The checklist a preflight produces: items that pass or fail, each with lines in plain
//! words that give the value next to its limit.

use std::io::{self, Write};

use serde::Serialize;

/// One finding of an item.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Line {
    /// Whether it is as it must be.
    pub passed: bool,
    /// What was found, with the number and its limit.
    pub text: String,
}

impl Line {
    /// A finding that passes.
    pub fn pass(text: impl Into<String>) -> Self {
        Line {
            passed: true,
            text: text.into(),
        }
    }

    /// A finding that fails.
    pub fn fail(text: impl Into<String>) -> Self {
        Line {
            passed: false,
            text: text.into(),
        }
    }

    /// A finding that passes when `passed`.
    pub fn check(passed: bool, text: impl Into<String>) -> Self {
        Line {
            passed,
            text: text.into(),
        }
    }
}

/// One thing the preflight checks: it passes when every line does.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Item {
    /// What is checked, in a few words.
    pub check: String,
    /// Whether it passed.
    pub passed: bool,
    /// The findings.
    pub lines: Vec<Line>,
}

impl Item {
    /// The item `check` with its findings.
    pub fn new(check: impl Into<String>, lines: Vec<Line>) -> Self {
        Item {
            check: check.into(),
            passed: lines.iter().all(|l| l.passed),
            lines,
        }
    }
}

/// Every item of one preflight.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Checklist {
    /// The HAL configuration checked.
    pub config: String,
    /// What it was checked for ("the procedure leg", "the tree sensors_check").
    pub target: String,
    /// Whether every item passed.
    pub passed: bool,
    /// The items, in the order they were checked.
    pub items: Vec<Item>,
}

impl Checklist {
    /// The checklist of `items`.
    pub fn new(config: String, target: String, items: Vec<Item>) -> Self {
        Checklist {
            config,
            target,
            passed: items.iter().all(|i| i.passed),
            items,
        }
    }

    /// Print it for people: ✓ or ✗ before each item and each of its lines.
    pub fn render(&self, w: &mut dyn Write) -> io::Result<()> {
        writeln!(w, "preflight of {} for {}", self.config, self.target)?;
        for item in &self.items {
            writeln!(w, "{} {}", mark(item.passed), item.check)?;
            for line in &item.lines {
                writeln!(w, "    {} {}", mark(line.passed), line.text)?;
            }
        }
        let failed = self.items.iter().filter(|i| !i.passed).count();
        let n = self.items.len();
        if failed == 0 {
            writeln!(w, "preflight passed: {n} of {n} checks")
        } else {
            writeln!(w, "preflight failed: {failed} of {n} checks failed")
        }
    }
}

fn mark(passed: bool) -> char {
    if passed { '✓' } else { '✗' }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_item_fails_with_any_line_and_the_checklist_with_any_item() {
        let good = Item::new("a", vec![Line::pass("x 1 N (at most 2 N)")]);
        let bad = Item::new(
            "b",
            vec![Line::pass("y"), Line::fail("z 3 N (at most 2 N)")],
        );
        assert!(good.passed && !bad.passed);
        let c = Checklist::new("lab.ron".into(), "the tree t".into(), vec![good, bad]);
        assert!(!c.passed);
        let mut out = Vec::new();
        c.render(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert_eq!(
            text,
            "preflight of lab.ron for the tree t\n✓ a\n    ✓ x 1 N (at most 2 N)\n✗ b\n    ✓ y\n    ✗ z 3 N (at most 2 N)\npreflight failed: 1 of 2 checks failed\n"
        );
        assert!(Checklist::new(String::new(), String::new(), vec![]).passed);
    }
}
