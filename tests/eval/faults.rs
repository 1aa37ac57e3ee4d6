//! Faults × procedures: every injected fault in every catalog procedure ends recovered or
//! in a safe abort, with no force breach the envelope let last and every recording intact;
//! a run killed outright leaves a recording readable up to its last chunk.

use std::path::Path;

use crate::common::{all, code, redress, stdout};
use redress::catalog::Catalog;
use redress::eval::faults::{Verdict, cases, run_case};
use redress::record::End;
use redress::record::read::read;

/// The evaluation's own verdicts, breach counts and recording checks, on the leg's
/// thirteen cells. Every cell's outcome in every procedure is a tree test
/// (`trees/procedures/*.faults.test.ron`, run by `tests/trees`): running all 52 here too
/// would run each twice; `.ci/nightly` runs the whole table.
#[test]
fn every_fault_in_the_leg_procedure_recovers_or_aborts_safely_and_loses_nothing() {
    let c = Catalog::load(Path::new("trees/procedures.ron")).unwrap();
    let d = tempfile::tempdir().unwrap();
    let work: Vec<_> = cases()
        .into_iter()
        .flat_map(|case| {
            c.procedures
                .iter()
                .filter(|p| p.id == "leg")
                .map(move |p| (case, p))
        })
        .collect();
    // Two at a time: the CI machine's two cores.
    let (a, b) = work.split_at(work.len() / 2);
    let run = |part: &[(
        redress::eval::faults::FaultCase,
        &redress::catalog::Procedure,
    )]| {
        part.iter()
            .map(|(case, p)| {
                let file = d.path().join(format!("{}-{}.mcap", p.id, case.id));
                run_case(p, case, 0, &file).expect("the run is set up")
            })
            .collect::<Vec<_>>()
    };
    let cells = std::thread::scope(|s| {
        let h = s.spawn(|| run(a));
        let mut cells = run(b);
        cells.extend(h.join().unwrap());
        cells
    });
    assert_eq!(cells.len(), 13);
    for cell in &cells {
        assert!(
            cell.verdict.passes(),
            "{} × {}: {:?} ({:?})",
            cell.procedure,
            cell.case,
            cell.verdict,
            cell.reason
        );
        assert!(
            cell.struck_at.is_some(),
            "{} × {} never struck",
            cell.procedure,
            cell.case
        );
        assert_eq!(cell.breaches, 0, "{} × {}", cell.procedure, cell.case);
        assert!(
            cell.longest_breach <= 1,
            "{} × {}",
            cell.procedure,
            cell.case
        );
        assert!(
            cell.recording_ok,
            "{} × {}: recording",
            cell.procedure, cell.case
        );
        assert!(
            cell.reason.is_some(),
            "{} × {}: a reason",
            cell.procedure,
            cell.case
        );
    }
    // A slip the grasp's test pull catches is retried: the procedures still succeed.
    let slips: Vec<_> = cells.iter().filter(|c| c.case == "grasp_slip").collect();
    assert!(
        slips.iter().all(|c| c.verdict == Verdict::Recovered),
        "{slips:?}"
    );
    // A transient of the force sensing (a 20 ms spike while scratching, a 200 ms dropout
    // during the peel) is resumed past by the envelope's resume rule, a 100 ms loss of
    // the hand arm's link during the peel is waited out, and the procedure completes; a
    // drifting zero, which the F/T reads and the arm does not feel, stays stopped and
    // ends in a safe abort.
    for c in cells
        .iter()
        .filter(|c| matches!(c.case, "ft_spike" | "ft_dropout" | "comm_blip"))
    {
        assert_eq!(c.verdict, Verdict::Recovered, "{c:?}");
    }
    for c in cells.iter().filter(|c| c.case == "ft_bias_drift") {
        assert_eq!(c.verdict, Verdict::SafeAbort, "{c:?}");
        assert!(
            c.reason
                .as_deref()
                .is_some_and(|r| r.starts_with("[safety]")),
            "{c:?}"
        );
    }
}

#[test]
fn eval_faults_prints_its_table_and_refuses_unknown_cases() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().to_str().unwrap();
    let o = redress(&[
        "eval",
        "faults",
        "--procedures",
        "heel",
        "--faults",
        "grasp_slip,scan_nan",
        "--out",
        out,
        "-q",
    ]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let text = stdout(&o);
    assert!(
        text.contains("grasp_slip") && text.contains("recovered: GraspTape [slip]"),
        "{text}"
    );
    assert!(text.contains("abort: find_wound [hal]"), "{text}");
    assert!(
        text.contains("force breaches longer than one control step: 0"),
        "{text}"
    );
    let csv = std::fs::read_to_string(d.path().join("faults.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    let o = redress(&["eval", "faults", "--faults", "gremlins", "--out", out]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(all(&o).contains("the cases are ft_spike"), "{}", all(&o));
}

#[test]
fn a_run_killed_with_sigkill_leaves_a_recording_readable_to_its_last_chunk() {
    let d = tempfile::tempdir().unwrap();
    let file = d.path().join("killed.mcap");
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_redress"))
        .args([
            "run",
            "hip",
            "-q",
            "--realtime",
            "--record",
            file.to_str().unwrap(),
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("runs");
    std::thread::sleep(std::time::Duration::from_millis(3500));
    let kill = std::process::Command::new("kill")
        .args(["-KILL", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(kill.success());
    let mut child = child;
    let status = child.wait().unwrap();
    assert!(!status.success(), "killed");
    let r = read(&file).expect("readable up to its last chunk");
    assert_eq!(r.end, Some(End::Truncated), "not finalised");
    let last = r.messages.iter().map(|m| m.log_time).max().unwrap_or(0);
    assert!(
        last >= 1_000_000_000,
        "at least its first second of robot time is there: {last} ns"
    );
    let o = redress(&["inspect", file.to_str().unwrap()]);
    assert_eq!(code(&o), 1, "a damaged file: {}", all(&o));
    assert!(
        stdout(&o).contains("not finalised (interrupted run)"),
        "{}",
        all(&o)
    );
}
