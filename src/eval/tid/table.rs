//! The TID evaluation as text: Table I (first attempt: ERL and mean force) and the ERL
//! after each attempt.

use std::io::{self, Write};

use super::spec::TidPlan;
use super::summary::TidCell;
use crate::eval::common::stats::Summary;

fn cell_text(s: Option<Summary>) -> String {
    s.map_or_else(|| "-".to_string(), |s| s.display(1))
}

/// Table I (first attempt: ERL and mean force) and the ERL after each attempt.
pub fn write_tid_table(w: &mut dyn Write, plan: &TidPlan, cells: &[TidCell]) -> io::Result<()> {
    let col = 27;
    let find = |s, m| cells.iter().find(|c| c.scenario == s && c.method == m);
    writeln!(
        w,
        "Tape initial detachment: mean ± std over {} trials, first attempt of ≤ 10 s \
         (a failed attempt counts with what it lifted; force over the attempts that touched)",
        plan.trials
    )?;
    write!(w, "{:<10}", "method")?;
    for s in &plan.scenarios {
        write!(w, " | {:<col$}", s.title())?;
    }
    writeln!(w)?;
    write!(w, "{:<10}", "")?;
    for _ in &plan.scenarios {
        write!(w, " | {:<13}{:<14}", "ERL (mm)", "Force (N)")?;
    }
    writeln!(w)?;
    for &m in &plan.methods {
        write!(w, "{:<10}", m.name())?;
        for &s in &plan.scenarios {
            let (erl, force) = find(s, m).map_or((None, None), |c| {
                (c.erl_mm.first().copied().flatten(), c.force_n)
            });
            write!(w, " | {:<13}{:<14}", cell_text(erl), cell_text(force))?;
        }
        writeln!(w)?;
    }
    let notes: Vec<String> = cells
        .iter()
        .filter(|c| !c.failures.is_empty() || c.errors > 0 || c.no_contact > 0)
        .map(|c| {
            let codes: Vec<String> = c
                .failures
                .iter()
                .map(|(code, n)| format!("{n}× {code}"))
                .collect();
            let mut parts = Vec::new();
            if !codes.is_empty() {
                parts.push(format!("first attempts failed {}", codes.join(", ")));
            }
            if c.no_contact > 0 {
                parts.push(format!(
                    "{} first attempts never pressed on the surface (no force)",
                    c.no_contact
                ));
            }
            let mut text = format!(
                "{} on {}: {}",
                c.method.name(),
                c.scenario.name(),
                parts.join("; ")
            );
            if c.errors > 0 {
                text.push_str(&format!("; {} trials did not run", c.errors));
            }
            text
        })
        .collect();
    for n in notes {
        writeln!(w, "  {n}")?;
    }
    if plan.attempts > 1 {
        writeln!(w)?;
        writeln!(w, "ERL (mm) after each attempt")?;
        write!(w, "{:<10}", "method")?;
        for s in &plan.scenarios {
            write!(w, " | {:<col$}", s.title())?;
        }
        writeln!(w)?;
        for &m in &plan.methods {
            write!(w, "{:<10}", m.name())?;
            for &s in &plan.scenarios {
                let text = find(s, m).map_or_else(String::new, |c| {
                    c.erl_mm
                        .iter()
                        .map(|e| e.map_or("-".into(), |e| format!("{:.1}", e.mean)))
                        .collect::<Vec<_>>()
                        .join(" → ")
                });
                write!(w, " | {text:<col$}")?;
            }
            writeln!(w)?;
        }
    }
    Ok(())
}
