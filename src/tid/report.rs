//! The TID evaluation as text (Table I and ERL per attempt) and as CSV.

use std::io::{self, Write};

use super::eval::{TidCell, TidPlan, TidRecord};
use crate::eval::csv::quote;
use crate::eval::stats::Summary;

fn cell_text(s: Option<Summary>) -> String {
    s.map_or_else(|| "-".to_string(), |s| s.display(1))
}

/// Table I (first attempt: ERL and mean force) and the ERL after each attempt.
pub fn write_tid_report(w: &mut dyn Write, plan: &TidPlan, cells: &[TidCell]) -> io::Result<()> {
    let col = 27;
    let find = |s, m| cells.iter().find(|c| c.scenario == s && c.method == m);
    writeln!(
        w,
        "Tape initial detachment: mean ± std over {} trials, first attempt of ≤ 10 s \
         (a failed attempt counts with what it lifted)",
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
        .filter(|c| !c.failures.is_empty() || c.errors > 0)
        .map(|c| {
            let codes: Vec<String> = c
                .failures
                .iter()
                .map(|(code, n)| format!("{n}× {code}"))
                .collect();
            let mut text = format!(
                "{} on {}: first attempts failed {}",
                c.method.name(),
                c.scenario.name(),
                codes.join(", ")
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

/// One row per (trial, attempt).
pub fn write_tid_csv(w: &mut dyn Write, records: &[TidRecord]) -> io::Result<()> {
    writeln!(
        w,
        "scenario,method,trial,seed,attempt,erl_mm,mean_force_n,peak_force_n,align_error_mm,peak_true_force_n,failure"
    )?;
    for r in records {
        let s = &r.spec;
        match &r.result {
            Ok(o) => {
                for (k, a) in o.attempts.iter().enumerate() {
                    writeln!(
                        w,
                        "{},{},{},{},{},{:.3},{:.3},{:.3},{},{:.3},{}",
                        s.scenario.name(),
                        s.policy.name(),
                        s.trial,
                        s.seed,
                        k + 1,
                        a.erl_mm,
                        a.mean_force,
                        a.peak_force,
                        a.align_error_mm
                            .map_or(String::new(), |e| format!("{e:.3}")),
                        o.peak_true_force,
                        quote(a.failure.as_deref().unwrap_or("")),
                    )?;
                }
            }
            Err(e) => writeln!(
                w,
                "{},{},{},{},,,,,,,{}",
                s.scenario.name(),
                s.policy.name(),
                s.trial,
                s.seed,
                quote(&format!("error: {e}"))
            )?,
        }
    }
    Ok(())
}
