//! Run recordings: what they hold, that seeded runs record the same thing, that CRCs are
//! written and checked, that cut files read up to their last chunk, and `redress inspect`.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use bt_core::Tree;
use bt_core::syntax::FsProvider;
use redress::record::{End, Recorder, Recording, RunMeta, Topic, fnv1a64, read::read};
use redress::registry;
use redress::run::tick_loop::{self, Finish, Outcome, Settings};
use redress::run::{Robot, TelemetryHandle, World};
use sim_hal::{Scenario, Site};

use crate::common::{all, code, redress, stderr, stdout};

const TOUCH: &str = "trees/touch_leg.ron";

fn load(path: &str) -> Tree<Robot> {
    match bt_core::load(&registry(), &FsProvider, Path::new(path), None) {
        Ok(l) => l.tree,
        Err(e) => panic!("{}", e.report.render()),
    }
}

fn robot(scenario: Scenario) -> (World, TelemetryHandle) {
    let w = World::simulated(scenario, None).expect("the world builds");
    let t = w.telemetry.clone();
    (w, t)
}

fn meta(path: &str, tree: &Tree<Robot>, seed: u64) -> RunMeta {
    let text = std::fs::read_to_string(path).expect("the tree file reads");
    RunMeta {
        command: format!("redress run {path} --seed {seed}"),
        procedure: None,
        tree: tree.name().to_string(),
        files: vec![(path.to_string(), text)],
        scenario: format!("Scenario(site: LowerLeg, seed: {seed})"),
        seed: Some(seed),
    }
}

fn summary(o: &Outcome) -> serde_json::Value {
    serde_json::json!({
        "result": format!("{:?}", o.finish),
        "ticks": o.ticks,
        "simulated_s": o.elapsed.as_secs_f64(),
    })
}

/// Record `tree_path` in `scenario` to `out`, calling `each(robot, now)` after every
/// tick; the outcome and the file's size.
fn record_with(
    out: &Path,
    tree_path: &str,
    scenario: Scenario,
    stop: &AtomicBool,
    each: &mut dyn FnMut(Duration),
) -> (Outcome, u64) {
    let seed = scenario.seed;
    let mut tree = load(tree_path);
    let (mut robot, telemetry) = robot(scenario);
    let m = meta(tree_path, &tree, seed);
    let mut rec = Recorder::create(out, &m, tree.nodes(), robot.robot(), &telemetry)
        .expect("the recording is created");
    tree.add_observer(rec.observer());
    let o = tick_loop::run_until(
        &mut tree,
        &mut robot,
        &Settings::default(),
        stop,
        &mut |world, now| {
            rec.after_tick(world.robot(), now);
            each(now);
        },
    );
    let size = rec
        .finish(&summary(&o))
        .expect("the recording is finalised");
    (o, size)
}

fn record(out: &Path, seed: u64) -> (Outcome, u64) {
    let stop = AtomicBool::new(false);
    record_with(
        out,
        TOUCH,
        Scenario::new(Site::LowerLeg, seed),
        &stop,
        &mut |_| {},
    )
}

fn read_ok(path: &Path) -> Recording {
    read(path).unwrap_or_else(|e| panic!("{e}"))
}

fn dir() -> tempfile::TempDir {
    tempfile::tempdir().expect("a temporary directory")
}

#[test]
fn a_recording_holds_the_tree_its_transitions_logs_series_and_scene() {
    let d = dir();
    let path = d.path().join("runs/touch.mcap");
    let (o, size) = record(&path, 0);
    assert_eq!(o.finish, Finish::Done(bt_core::Status::Success));
    let rec = read_ok(&path);
    assert!(rec.finalised(), "{:?}", rec.end);
    assert_eq!(rec.size, size);
    assert_eq!(rec.profile, "redress");

    let run = &rec.metadata["redress.run"];
    assert_eq!(run["tree"], "touch_leg");
    assert_eq!(run["seed"], "0");
    let text = std::fs::read_to_string(TOUCH).expect("reads");
    assert_eq!(rec.metadata["redress.files"][TOUCH], text);
    assert_eq!(
        rec.metadata["redress.hashes"][TOUCH],
        format!("fnv1a64:{:016x}", fnv1a64(text.as_bytes()))
    );
    assert!(rec.metadata["redress.nodes"].len() > 3);
    assert_eq!(rec.metadata["redress.end"]["summary"], "yes");

    for t in Topic::ALL {
        let wanted = !matches!(
            t,
            Topic::SceneTapes | Topic::SceneGauze | Topic::SceneEdge | Topic::Log | Topic::Failures
        );
        if wanted {
            assert!(
                rec.on(t.name()).next().is_some(),
                "no message on {}",
                t.name()
            );
        }
    }
    for m in &rec.messages {
        assert!(
            serde_json::from_slice::<serde_json::Value>(&m.data).is_ok(),
            "{} is not JSON",
            m.topic
        );
    }
    // Every transition, in order, with robot time as log time.
    let transitions: Vec<_> = rec.on("/bt/transitions").map(|m| m.json()).collect();
    let lower = transitions
        .iter()
        .find(|v| v["name"] == "lower" && v["to"] == "Running")
        .expect("the lowering starts");
    assert_eq!(lower["kind"], "action");
    assert_eq!(lower["type"], "MoveTo");
    assert!(
        lower["path"]
            .as_str()
            .is_some_and(|p| p.starts_with("touch_leg/"))
    );
    let times: Vec<u64> = rec.on("/bt/transitions").map(|m| m.log_time).collect();
    assert!(times.windows(2).all(|w| w[0] <= w[1]));
    let root = rec
        .on("/bt/transitions")
        .find(|m| m.json()["node"] == 0 && m.json()["to"] == "Success")
        .expect("the root succeeds");
    let root_end = Duration::from_nanos(root.log_time);
    assert_eq!(root_end, o.elapsed, "log times are robot times");

    // Plottable series at 50 Hz (every other 10 ms tick) and 25 Hz of robot time.
    let ticks = o.ticks as usize;
    assert_eq!(rec.on("/forces").count(), ticks / 2);
    assert_eq!(rec.on("/ft/wrench").count(), ticks / 2);
    assert!(rec.on("/tf").count() >= ticks / 4);
    let peak = rec
        .on("/forces")
        .filter_map(|m| m.json()["skin_true"].as_f64())
        .fold(0.0, f64::max);
    assert!((1.5..3.0).contains(&peak), "the 2 N touch: {peak}");
    let tf = rec.on("/tf").nth(10).expect("poses").json();
    assert_eq!(tf["transforms"][0]["child_frame_id"], "hand_tool");
    assert_eq!(tf["transforms"][0]["parent_frame_id"], "world");

    // The skin, once, as indexed triangles; the envelope's limit as a safety event.
    let skin: Vec<_> = rec.on("/scene/skin").collect();
    assert_eq!(skin.len(), 1);
    let s = skin[0].json();
    let tri = &s["entities"][0]["triangles"][0];
    assert!(tri["points"].as_array().is_some_and(|p| p.len() > 1000));
    assert_eq!(
        tri["indices"].as_array().map(|i| i.len() % 3),
        Some(0),
        "whole triangles"
    );
    let safety: Vec<_> = rec.on("/safety").map(|m| m.json()).collect();
    assert_eq!(safety[0]["kind"], "limit_set");
    assert_eq!(safety[0]["limit"], 15.0);
    assert!(rec.on("/log").any(|m| m.json()["name"] == "safety"));
    let active: Vec<_> = rec.on("/bt/active").map(|m| m.json()).collect();
    assert!(
        active
            .iter()
            .any(|a| a["leaf"].as_str().is_some_and(|l| l.ends_with("lower")))
    );
    let summary = rec.on("/run/summary").next().expect("a summary").json();
    assert_eq!(summary["ticks"], o.ticks);
}

#[test]
fn a_dressing_removal_records_the_lifted_edge_and_its_forces() {
    let d = dir();
    let path = d.path().join("dressing.mcap");
    let stop = AtomicBool::new(false);
    let scenario =
        Scenario::load(Path::new("trees/scenarios/leg_dressing.ron")).expect("the scenario");
    let (_, _) = record_with(
        &path,
        "trees/remove_dressing.ron",
        scenario,
        &stop,
        &mut |_| {},
    );
    let rec = read_ok(&path);
    assert!(rec.finalised());
    let edges: Vec<_> = rec.on("/scene/edge").map(|m| m.json()).collect();
    assert!(
        edges.len() > 2,
        "the edge is redrawn as it lifts: {}",
        edges.len()
    );
    let colours = |v: &serde_json::Value| {
        v["entities"][0]["lines"]
            .as_array()
            .map(|l| l.len())
            .unwrap_or(0)
    };
    assert!(
        edges.iter().any(|e| colours(e) >= 2),
        "lifted and stuck parts"
    );
    let lifted = rec
        .on("/forces")
        .filter_map(|m| m.json()["lifted_mm"].as_f64())
        .fold(0.0, f64::max);
    assert!(lifted > 5.0, "the end lifts: {lifted} mm");
    let tension = rec
        .on("/forces")
        .filter_map(|m| m.json()["peel_tension"].as_f64())
        .fold(0.0, f64::max);
    assert!(tension > 0.1, "the flap is peeled: {tension} N");
}

#[test]
fn placed_tape_and_gauze_are_drawn_as_they_lie() {
    let d = dir();
    let stop = AtomicBool::new(false);
    let strip = d.path().join("strip.mcap");
    let scenario = Scenario::load(Path::new("trees/scenarios/leg_strip.ron")).expect("scenario");
    record_with(
        &strip,
        "trees/place_strip.ron",
        scenario,
        &stop,
        &mut |_| {},
    );
    let rec = read_ok(&strip);
    let tapes: Vec<_> = rec.on("/scene/tapes").map(|m| m.json()).collect();
    assert!(
        tapes.len() > 2,
        "redrawn as the strip goes on: {}",
        tapes.len()
    );
    let last = tapes.last().expect("tapes");
    assert_eq!(last["entities"][0]["id"], "tape/1");
    let green = last["entities"][0]["lines"]
        .as_array()
        .expect("lines")
        .iter()
        .any(|l| l["color"]["g"].as_f64() > l["color"]["r"].as_f64());
    assert!(green, "adhered tape is green: {last}");
    let times: Vec<u64> = rec.on("/scene/tapes").map(|m| m.log_time).collect();
    assert!(
        times.iter().all(|t| t % 250_000_000 == 0),
        "sampled at 4 Hz of robot time: {times:?}"
    );

    let gauze = d.path().join("gauze.mcap");
    let scenario = Scenario::load(Path::new("trees/scenarios/leg_gauze.ron")).expect("scenario");
    record_with(
        &gauze,
        "trees/place_gauze.ron",
        scenario,
        &stop,
        &mut |_| {},
    );
    let rec = read_ok(&gauze);
    let pads: Vec<_> = rec.on("/scene/gauze").map(|m| m.json()).collect();
    let lying = pads.last().expect("the pad is drawn once let go");
    let tri = &lying["entities"][0]["triangles"][0];
    assert!(tri["indices"].as_array().is_some_and(|i| i.len() >= 6));
}

#[test]
fn the_blackboard_channel_holds_the_board_once_then_each_change_by_key() {
    let d = dir();
    let path = d.path().join("touch.mcap");
    record(&path, 0);
    let rec = read_ok(&path);
    let changes = redress::record::board_changes("touch.mcap", &rec).expect("reads");
    assert!(
        changes.len() >= 2,
        "the first board, then changes: {changes:?}"
    );
    let keys = |c: &redress::record::BoardChange| -> Vec<String> {
        c.changes.iter().map(|(k, _)| k.clone()).collect()
    };
    // ScanWound writes the wound and the point above it, MoveTo whether it touched.
    let all: Vec<String> = changes.iter().flat_map(keys).collect();
    for key in ["wound", "above", "touched"] {
        assert!(all.iter().any(|k| k == key), "no {key} in {all:?}");
    }
    let wound = changes
        .iter()
        .find_map(|c| c.changes.iter().find(|(k, _)| k == "wound"))
        .map(|(_, v)| v.clone())
        .expect("the wound");
    assert_eq!(wound.as_array().map(Vec::len), Some(3), "{wound}");
    // Changes only: no key is written twice with the same value in a row.
    let mut last = std::collections::BTreeMap::new();
    for c in &changes {
        for (k, v) in &c.changes {
            assert_ne!(
                last.insert(k.clone(), v.clone()).as_ref(),
                Some(v),
                "{k} rewritten"
            );
        }
    }
    let times: Vec<u64> = changes.iter().map(|c| c.time_ns).collect();
    assert!(
        times.windows(2).all(|w| w[0] < w[1]),
        "one message per tick: {times:?}"
    );
}

#[test]
fn two_runs_with_one_seed_record_identical_messages() {
    let d = dir();
    let (a, b, c) = (
        d.path().join("a.mcap"),
        d.path().join("b.mcap"),
        d.path().join("c.mcap"),
    );
    record(&a, 3);
    record(&b, 3);
    record(&c, 4);
    let (ra, rb, rc) = (read_ok(&a), read_ok(&b), read_ok(&c));
    assert!(ra.messages.len() > 1000);
    assert_eq!(ra.messages.len(), rb.messages.len());
    for (x, y) in ra.messages.iter().zip(&rb.messages) {
        assert_eq!(
            (&x.topic, x.log_time, x.sequence),
            (&y.topic, y.log_time, y.sequence)
        );
        assert!(
            x.data == y.data,
            "{} at {} ns differs:\n{}\n{}",
            x.topic,
            x.log_time,
            String::from_utf8_lossy(&x.data),
            String::from_utf8_lossy(&y.data)
        );
    }
    let without_end = |r: &Recording| {
        let mut m = r.metadata.clone();
        m.remove("redress.end");
        m
    };
    assert_eq!(without_end(&ra), without_end(&rb));
    assert_eq!(ra.channels, rb.channels);
    assert_ne!(
        ra.messages, rc.messages,
        "another seed, another scan and sensor noise"
    );
}

#[test]
fn a_recording_round_trips_with_every_crc_written_and_checked() {
    let d = dir();
    let path = d.path().join("crc.mcap");
    record(&path, 0);
    let bytes = std::fs::read(&path).expect("reads");
    assert!(read_ok(&path).finalised());

    // A byte changed inside a chunk keeps the JSON valid: only its CRC can tell.
    let needle = br#""from":"Idle","to":"Running""#;
    let at = bytes
        .windows(needle.len())
        .position(|w| w == needle)
        .expect("a transition in a chunk");
    let mut bad = bytes.clone();
    bad[at + needle.len() - 3] = b'N';
    let cut = d.path().join("bad-chunk.mcap");
    std::fs::write(&cut, &bad).expect("writes");
    let rec = read_ok(&cut);
    match &rec.end {
        Some(End::Damaged(why)) => assert!(why.contains("Chunk CRC"), "{why}"),
        other => panic!("a changed chunk must fail its CRC: {other:?}"),
    }
    assert!(rec.messages.len() < read_ok(&path).messages.len());

    // Outside chunks (the metadata), the data section's CRC tells.
    let needle = br#""kind":"action""#;
    let at = bytes
        .windows(needle.len())
        .position(|w| w == needle)
        .expect("the node table in the metadata");
    let mut bad = bytes.clone();
    bad[at + 9] = b'A';
    let cut = d.path().join("bad-metadata.mcap");
    std::fs::write(&cut, &bad).expect("writes");
    match read_ok(&cut).end {
        Some(End::Damaged(why)) => assert!(why.contains("Data section CRC"), "{why}"),
        other => panic!("changed metadata must fail the data section's CRC: {other:?}"),
    }

    // The summary section has its CRC too: change a byte of the channel repeated there.
    let topic = b"/run/summary";
    let last = bytes
        .windows(topic.len())
        .rposition(|w| w == topic)
        .expect("the summary section repeats the channels");
    let mut bad = bytes.clone();
    bad[last + 1] = b'R';
    let cut = d.path().join("bad-summary.mcap");
    std::fs::write(&cut, &bad).expect("writes");
    match read_ok(&cut).end {
        Some(End::Damaged(why)) => assert!(why.contains("Summary section CRC"), "{why}"),
        other => panic!("a changed summary must fail its CRC: {other:?}"),
    }
}

#[test]
fn an_interrupted_recording_reads_up_to_its_last_complete_chunk() {
    let d = dir();
    let path = d.path().join("full.mcap");
    record(&path, 0);
    let full = read_ok(&path);
    let bytes = std::fs::read(&path).expect("reads");
    let cut = d.path().join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).expect("writes");
    let rec = read_ok(&cut);
    assert_eq!(rec.end, Some(End::Truncated));
    assert!(!rec.messages.is_empty());
    assert!(rec.messages.len() < full.messages.len());
    assert_eq!(
        rec.messages[..],
        full.messages[..rec.messages.len()],
        "what is read is what was written"
    );
    assert!(rec.last_time() < full.last_time());

    let o = redress(&["inspect", cut.to_str().expect("utf-8")]);
    assert_eq!(code(&o), 1, "a damaged file: {}", all(&o));
    let out = stdout(&o);
    assert!(out.contains("tree: touch_leg"), "{out}");
    assert!(out.contains("timeline:"), "{out}");
    assert!(out.contains("not finalised (interrupted run)"), "{out}");
    assert!(
        out.contains(&format!("{} messages read", rec.messages.len())),
        "{out}"
    );
    assert!(out.contains("summary: none"), "{out}");
}

#[test]
fn the_file_on_disk_is_readable_up_to_the_last_second_while_the_run_writes_it() {
    let d = dir();
    let path = d.path().join("live.mcap");
    let stop = AtomicBool::new(false);
    let mut checked = Vec::new();
    let live = path.clone();
    record_with(
        &path,
        TOUCH,
        Scenario::new(Site::LowerLeg, 0),
        &stop,
        &mut |now| {
            // What a run killed now would leave behind.
            if now.as_millis() % 2500 == 10 {
                let rec = read(&live).unwrap_or_else(|e| panic!("{e}"));
                checked.push((now, rec.end.clone(), rec.last_time()));
            }
        },
    );
    assert!(checked.len() >= 2, "{checked:?}");
    for (now, end, last) in checked {
        assert_eq!(end, Some(End::Truncated));
        let lost = now.saturating_sub(Duration::from_nanos(last));
        assert!(
            lost <= Duration::from_secs(1),
            "at {now:?} the file ends {lost:?} before"
        );
    }
}

#[test]
fn a_stop_request_halts_the_tree_and_the_recording_is_finalised() {
    let d = dir();
    let path = d.path().join("stopped.mcap");
    let stop = AtomicBool::new(false);
    let (o, _) = record_with(
        &path,
        TOUCH,
        Scenario::new(Site::LowerLeg, 0),
        &stop,
        &mut |now| {
            if now >= Duration::from_secs(2) {
                stop.store(true, Ordering::Relaxed);
            }
        },
    );
    assert!(o.interrupted);
    assert_eq!(o.finish, Finish::StillRunning);
    assert_eq!(o.elapsed, Duration::from_secs(2));
    let rec = read_ok(&path);
    assert!(rec.finalised());
    let halts = rec
        .on("/bt/transitions")
        .map(|m| m.json())
        .filter(|v| v["from"] == "Running" && v["to"] == "Idle")
        .count();
    assert!(
        halts >= 2,
        "the running nodes are halted and recorded: {halts}"
    );
}

#[test]
fn a_recorder_dropped_without_finishing_still_finalises_its_file() {
    let d = dir();
    let path = d.path().join("dropped.mcap");
    let mut tree = load(TOUCH);
    let (mut robot, telemetry) = robot(Scenario::new(Site::LowerLeg, 0));
    {
        let mut rec = Recorder::create(
            &path,
            &meta(TOUCH, &tree, 0),
            tree.nodes(),
            robot.robot(),
            &telemetry,
        )
        .expect("created");
        tree.add_observer(rec.observer());
        let settings = Settings {
            max_time: Duration::from_millis(500),
            ..Settings::default()
        };
        tick_loop::run_with(&mut tree, &mut robot, &settings, &mut |w, now| {
            rec.after_tick(w.robot(), now)
        });
    }
    // The tree's observer outlives the recorder: it must not write any more.
    tree.halt(robot.robot());
    let rec = read_ok(&path);
    assert!(rec.finalised());
    assert_eq!(rec.on("/run/summary").count(), 0);
    assert_eq!(rec.metadata["redress.end"]["summary"], "no");
}

#[test]
fn inspect_prints_the_runs_metadata_timeline_and_summary() {
    let d = dir();
    let path = d.path().join("inspect.mcap");
    record(&path, 0);
    let file = path.to_str().expect("utf-8");
    let o = redress(&["inspect", file]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let out = stdout(&o);
    for want in [
        "finalised, chunk, data and summary CRCs checked",
        "command: redress run trees/touch_leg.ron --seed 0",
        "tree: touch_leg",
        "seed: 0",
        "trees/touch_leg.ron  fnv1a64:",
        "timeline:",
        "Idle    -> Running  touch_leg/Sequence/touch/Sequence[1]/lower",
        "safety: force limit set to 15.0 N",
        "summary:",
        "\"ticks\": 966",
        "(finalised)",
    ] {
        assert!(out.contains(want), "missing {want:?} in\n{out}");
    }
    assert!(
        !out.contains("Success -> Idle"),
        "resets are left out:\n{out}"
    );

    let o = redress(&["inspect", file, "--json"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v["finalised"], true);
    assert_eq!(v["run"]["tree"], "touch_leg");
    assert_eq!(v["summary"]["ticks"], 966);
    assert!(v["timeline"].as_array().is_some_and(|t| t.len() > 5));
}

#[test]
fn inspect_refuses_missing_empty_and_foreign_files_with_code_2() {
    let d = dir();
    let empty = d.path().join("empty.mcap");
    std::fs::write(&empty, b"").expect("writes");
    let text = d.path().join("tree.mcap");
    std::fs::write(&text, b"TreeFile(trees: {})").expect("writes");
    let demos = d.path().join("demos.mcap");
    redress::demos::file::write_episodes(&demos, &[], &Default::default()).expect("writes");
    let missing: PathBuf = d.path().join("none.mcap");
    for (file, why) in [
        (&missing, "no such file"),
        (&empty, "the file is empty"),
        (&text, "not an MCAP file"),
        (&demos, "not a run recording"),
        (&d.path().to_path_buf(), "expected a run recording"),
    ] {
        let f = file.to_str().expect("utf-8");
        let o = redress(&["inspect", f]);
        assert_eq!(code(&o), 2, "{f}: {}", all(&o));
        let err = stderr(&o);
        assert!(err.contains(f), "names the file: {err}");
        assert!(err.contains(why), "{why:?}: {err}");
        assert!(
            err.contains("expected") || err.contains("run recording"),
            "{err}"
        );
        assert!(stdout(&o).is_empty());
    }
}
