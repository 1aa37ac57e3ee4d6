//! End to end: every procedure of the catalog, in its simulated world and with every fault
//! case, through the shipped tree tests (`trees/procedures/*.test.ron`, the harness of
//! `redress test`); the catalog and `redress procedures`; a seeded procedure's recording;
//! a safe abort; Ctrl-C.

use std::path::{Path, PathBuf};

use crate::common::{all, code, redress, stdout};
use bt_core::Status;
use bt_core::syntax::FsProvider;
use redress::catalog::{Catalog, DEFAULT_PATH, Procedure};
use redress::eval::common::junit::write_junit;
use redress::output_file::write_file;
use redress::record::read::read;
use redress::registry;
use redress::run::{Finish, Run, Settings, World};
use redress::treetest::junit::{DOCUMENT, tests_junit};
use redress::treetest::spec::{Target, TreeTest};
use redress::treetest::{Options, Totals, run_plan, write_summary};

/// The line (from 1) of `text` that holds `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .expect("in the text")
        + 1
}

fn catalog() -> Catalog {
    Catalog::load(Path::new(DEFAULT_PATH)).expect("the shipped catalog loads")
}

/// Every tree test shipped next to the trees (`trees/**/*.test.ron`): each catalog
/// procedure for five seeds and with its dispenser moved, checked as a clinician would
/// check it afterwards, and every fault case of `redress eval faults` in each procedure.
/// The harness is the one `redress test` runs, so CI runs them once: with
/// `REDRESS_TEST_JUNIT=FILE` this run writes its JUnit there (`.ci/run` validates it).
#[test]
fn every_shipped_tree_test_passes() {
    let plan = redress::treetest::load(&[PathBuf::from("trees")], Path::new(DEFAULT_PATH))
        .unwrap_or_else(|e| panic!("the shipped tests load:\n{}", e.report.render()));
    // The files hold what they are meant to: five seeds of every procedure, and every
    // fault case in every procedure.
    let c = catalog();
    let tests: Vec<&TreeTest> = plan.files.iter().flat_map(|f| &f.tests).collect();
    let of =
        |p: &Procedure, t: &TreeTest| matches!(&t.target, Target::Procedure(q) if q.id == p.id);
    for p in &c.procedures {
        assert!(
            tests
                .iter()
                .any(|t| of(p, t) && t.faults.is_empty() && t.case_seeds() == [0, 1, 2, 3, 4]),
            "no test of {} for seeds 0–4",
            p.id
        );
        for case in redress::eval::faults::cases() {
            assert!(
                tests.iter().any(|t| of(p, t) && t.faults == [case.fault]),
                "no test of {} with the fault case {}",
                p.id,
                case.id
            );
        }
    }
    let d = tempfile::tempdir().unwrap();
    let options = Options {
        recordings: d.path().to_path_buf(),
        jobs: std::thread::available_parallelism().map_or(2, |n| n.get()),
        command: "cargo test every_shipped_tree_test_passes".into(),
    };
    let results = run_plan(&plan, &options, || {}).expect("the workers start");
    if let Some(file) = std::env::var_os("REDRESS_TEST_JUNIT") {
        write_file(Path::new(&file), |w| {
            write_junit(w, DOCUMENT, &tests_junit(&results))
        })
        .expect("the JUnit file is written");
    }
    let mut summary = Vec::new();
    write_summary(&mut summary, &results, None).unwrap();
    let summary = String::from_utf8(summary).unwrap();
    let totals = Totals::of(&results);
    if !totals.all_passed() {
        // Keep the recordings the summary names.
        let kept = d.keep();
        panic!("{summary}\n(recordings kept in {})", kept.display());
    }
    assert_eq!(totals.cases, plan.cases().len(), "{summary}");
    println!("{summary}");
}

#[test]
fn the_catalog_covers_every_site_and_each_tree_validates() {
    let c = catalog();
    let mut sites: Vec<_> = c
        .procedures
        .iter()
        .map(|p| format!("{:?}", p.site))
        .collect();
    sites.sort();
    assert_eq!(sites, ["Hip", "LowerLeg", "PlantarSole", "PosteriorHeel"]);
    for p in &c.procedures {
        let report = bt_core::syntax::validate(&registry(), &FsProvider, &p.tree);
        assert!(!report.has_errors(), "{}: {:?}", p.id, report.diagnostics);
    }
}

#[test]
fn procedures_lists_the_catalog_for_clinicians() {
    let o = redress(&["procedures"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let out = stdout(&o);
    for p in catalog().procedures {
        assert!(out.contains(&format!("redress run {}", p.id)), "{out}");
        assert!(out.contains(&p.title), "{out}");
    }
    assert!(
        out.contains("4 strips of 80 × 25 mm framing the pad"),
        "{out}"
    );
    let o = redress(&["procedures", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v.as_array().map(Vec::len), Some(4));
}

#[test]
fn unknown_procedures_and_bad_catalogs_are_located_errors_with_code_2() {
    let o = redress(&["run", "hipp"]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(all(&o).contains("did you mean `hip`?"), "{}", all(&o));
    assert!(all(&o).contains("leg, hip, sole, heel"), "{}", all(&o));

    let d = tempfile::tempdir().unwrap();
    let bad = d.path().join("procedures.ron");
    let text = std::fs::read_to_string("trees/procedures.ron")
        .unwrap()
        .replacen("peel_angle_deg: 150.0", "peel_angle_deg: 45.0", 1);
    std::fs::write(&bad, &text).unwrap();
    let o = redress(&["run", "leg", "--catalog", bad.to_str().unwrap()]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    let line = line_of(&text, "peel_angle_deg: 45.0");
    assert!(
        all(&o).contains(&format!("procedures.ron:{line}:")) && all(&o).contains("90–180"),
        "{}",
        all(&o)
    );
    // A wound farther from the leg's usual place than its procedure was checked for.
    let text = std::fs::read_to_string("trees/procedures.ron")
        .unwrap()
        .replacen("strips: 2,", "strips: 2, wound_offset_mm: (30.0, 0.0),", 1);
    std::fs::write(&bad, &text).unwrap();
    let o = redress(&["run", "leg", "--catalog", bad.to_str().unwrap()]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    let line = line_of(&text, "wound_offset_mm: (30.0");
    assert!(
        all(&o).contains(&format!("procedures.ron:{line}:"))
            && all(&o).contains("the wound's x on this site must be -20–20 mm"),
        "{}",
        all(&o)
    );
}

#[test]
fn a_seeded_procedure_records_identical_messages_and_inspect_reads_its_report() {
    let d = tempfile::tempdir().unwrap();
    let files = [d.path().join("a.mcap"), d.path().join("b.mcap")];
    for f in &files {
        let o = redress(&[
            "run",
            "heel",
            "--seed",
            "2",
            "-q",
            "--record",
            f.to_str().unwrap(),
        ]);
        assert_eq!(code(&o), 0, "{}", all(&o));
        let out = stdout(&o);
        assert!(out.contains("result: Success"), "{out}");
        assert!(out.contains("strip_2") && out.contains("coverage"), "{out}");
        assert!(out.contains("× real time"), "{out}");
    }
    let [a, b] = [&files[0], &files[1]].map(|f| read(f).expect("readable"));
    assert!(a.messages.len() > 1000);
    assert_eq!(a.messages.len(), b.messages.len());
    for (x, y) in a.messages.iter().zip(&b.messages) {
        assert!(
            x.topic == y.topic && x.log_time == y.log_time && x.data == y.data,
            "{} at {} ns differs",
            x.topic,
            x.log_time
        );
    }
    let o = redress(&["inspect", files[0].to_str().unwrap()]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let out = stdout(&o);
    assert!(out.contains("procedure: heel"), "{out}");
    assert!(out.contains("remove_dressing  success"), "{out}");
    assert!(
        out.contains("recording ends at") && out.contains("(finalised)"),
        "{out}"
    );
}

const ABORTS: &str = r#"TreeFile(main: "t", trees: { "t": Tree(root: Fallback([
    Named("lift", Sequence([Action("Wait", { "duration": "100ms" }), Action("AlwaysFailure", {})])),
    Named("abort", Action("SafeAbort", { "reason": "the tape's end would not lift" })),
])) })"#;

/// A clinician's strip count and wound place, set in the leg's parameters, run with the
/// shipped leg tree unchanged: three strips, each a step of its own, and the pad on the
/// wound where it now is.
#[test]
fn the_leg_tree_places_the_strips_asked_for_on_a_wound_moved_from_its_usual_place() {
    let mut p = catalog().find("leg").expect("leg").clone();
    p.parameters.strips = 3;
    p.parameters.wound_offset_mm = (15.0, -10.0);
    p.check(&p.parameters).expect("within the leg's ranges");
    let wound = |w: &World| w.sim().expect("simulated").truth().anatomy().wound;
    let usual = wound(
        &World::simulated(
            p.world(None)
                .map(|mut s| {
                    s.wound_offset_mm = (0.0, 0.0);
                    s
                })
                .unwrap(),
            None,
        )
        .unwrap(),
    );
    let mut loaded = redress::run::procedure_tree(&p).expect("the leg tree loads");
    let mut world = World::simulated(p.world(None).unwrap(), Some(&p.scenario)).unwrap();
    let moved = wound(&world) - usual;
    assert!(
        (moved.x - 0.015).abs() < 1e-3 && (moved.y + 0.010).abs() < 1e-3,
        "the world's wound moved by {moved:?} m"
    );
    let ran = Run::new(Settings::default())
        .procedure("leg")
        .execute(&mut loaded.tree, &mut world)
        .expect("the tree runs");
    assert_eq!(
        ran.outcome.finish,
        Finish::Done(Status::Success),
        "{}",
        ran.report.result
    );
    let strips: Vec<(String, bool)> = ran
        .steps
        .steps()
        .iter()
        .filter(|s| s.name.starts_with("strip_"))
        .map(|s| {
            (
                s.name.clone(),
                s.status == redress::run::steps::StepStatus::Success,
            )
        })
        .collect();
    let want: Vec<(String, bool)> = (1..=3).map(|k| (format!("strip_{k}"), true)).collect();
    assert_eq!(strips, want);
    let truth = world.sim().unwrap().truth();
    let placed = truth.strip_reports();
    assert_eq!(placed.len(), 3);
    for (k, r) in placed.iter().enumerate() {
        assert!(r.coverage > 0.9, "strip {}: coverage {}", k + 1, r.coverage);
    }
    let pad = truth.gauze_report().expect("a pad on the skin");
    assert!(
        pad.offset < 3e-3,
        "the pad lies {} mm from the moved wound",
        pad.offset * 1e3
    );
}

#[test]
fn a_safe_abort_backs_both_arms_off_and_reports_what_made_it_abort() {
    let mut tree = bt_core::load_str(&registry(), "t.ron", ABORTS)
        .unwrap()
        .tree;
    let mut world =
        World::simulated(sim_hal::Scenario::new(sim_hal::Site::LowerLeg, 0), None).unwrap();
    let z = |w: &mut World, id| w.robot().arm(id).unwrap().state().tool.translation.z;
    let before = [
        z(&mut world, hal::ArmId::Hand),
        z(&mut world, hal::ArmId::Gripper),
    ];
    let o = Run::new(Settings::default())
        .execute(&mut tree, &mut world)
        .expect("the tree runs")
        .outcome;
    assert_eq!(o.finish, Finish::Done(Status::Failure));
    let f = tree.failure().unwrap();
    assert_eq!(f.reason.code, "aborted");
    assert!(
        f.reason.message.contains("the tape's end would not lift"),
        "{}",
        f.reason
    );
    for (id, b) in [hal::ArmId::Hand, hal::ArmId::Gripper]
        .into_iter()
        .zip(before)
    {
        let up = z(&mut world, id) - b;
        assert!((up - 0.04).abs() < 5e-4, "{id:?} backed off {up:.4} m");
    }
    // The report names the abort and, below it, the failure that caused it.
    let d = tempfile::tempdir().unwrap();
    let file = d.path().join("t.ron");
    std::fs::write(&file, ABORTS).unwrap();
    let o = redress(&["run", file.to_str().unwrap(), "-q"]);
    assert_eq!(code(&o), 1, "{}", all(&o));
    let out = stdout(&o);
    assert!(out.contains("failed node: t/Fallback/abort"), "{out}");
    assert!(
        out.contains("because: t/Fallback/lift/AlwaysFailure[1]"),
        "{out}"
    );
    assert!(out.contains("2. abort            failure"), "{out}");
}

#[test]
fn ctrl_c_halts_a_procedure_and_finalises_its_recording() {
    let d = tempfile::tempdir().unwrap();
    let file = d.path().join("leg.mcap");
    // Paced by the wall clock, so it is still early in the procedure when interrupted.
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_redress"))
        .args([
            "run",
            "leg",
            "-q",
            "--realtime",
            "--record",
            file.to_str().unwrap(),
        ])
        .env("NO_COLOR", "1")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("runs");
    std::thread::sleep(std::time::Duration::from_millis(2500));
    let kill = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(code(&o), 1, "{}", all(&o));
    assert!(
        stdout(&o).contains("result: interrupted (halted)"),
        "{}",
        all(&o)
    );
    let r = read(&file).expect("the recording reads");
    assert!(r.messages.len() > 100);
    let o = redress(&["inspect", file.to_str().unwrap()]);
    assert!(stdout(&o).contains("(finalised)"), "{}", all(&o));
    assert!(stdout(&o).contains("result: interrupted"), "{}", all(&o));
}
