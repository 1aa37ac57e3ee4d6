//! The results as JSON for tools: the totals, and every case with its measured result,
//! its recording and each missed expectation, located (numbers as numbers).

use serde_json::{Value, json};

use super::runner::CaseResult;
use super::summary::Totals;

/// The document for `results`.
pub fn tests_json(results: &[CaseResult]) -> Value {
    let t = Totals::of(results);
    json!({
        "command": "test",
        "cases": t.cases,
        "passed": t.passed,
        "failed": t.failed,
        "errors": t.errors,
        "results": results.iter().map(|r| {
            let mut v = json!({
                "file": r.file.display().to_string(),
                "test": r.test,
                "at": r.at.to_string(),
                "seed": r.seed,
                "passed": r.passed(),
            });
            match &r.result {
                Ok(j) => {
                    v["result"] = json!(j.result);
                    v["robot_time_s"] = json!(j.robot_time_s);
                    v["recording"] = json!(j.recording.display().to_string());
                    v["misses"] = json!(j.misses.iter().map(|m| json!({
                        "expectation": m.expectation,
                        "at": m.at.to_string(),
                        "file": m.at.file,
                        "line": m.at.line,
                        "column": m.at.column,
                        "measured": m.measured,
                    })).collect::<Vec<_>>());
                }
                Err(e) => v["error"] = json!(e),
            }
            v
        }).collect::<Vec<_>>(),
    })
}
