//! One CSV row per TID (trial, attempt): ERL, forces, alignment error, failure.

use std::io::{self, Write};

use super::trial::TidRecord;
use crate::eval::common::csv::quote;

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
                        "{},{},{},{},{},{:.3},{},{},{},{:.3},{}",
                        s.scenario.name(),
                        s.policy.name(),
                        s.trial,
                        s.seed,
                        k + 1,
                        a.erl_mm,
                        a.mean_force.map_or(String::new(), |f| format!("{f:.3}")),
                        a.peak_force.map_or(String::new(), |f| format!("{f:.3}")),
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
