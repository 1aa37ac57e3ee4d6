//! `redress eval stress` end to end: a small batch's report, CSV, chart and recordings,
//! the draws' determinism, and argument errors.

use std::path::Path;

use crate::common::{all, code, redress, stderr, stdout};

/// Columns 0–16 of a CSV row: index, procedure, seed and the drawn parameters.
fn drawn(row: &str) -> String {
    row.split(',').take(17).collect::<Vec<_>>().join(",")
}

fn stress(out: &Path, args: &[&str]) -> std::process::Output {
    let mut full = vec![
        "eval",
        "stress",
        "-q",
        "--out",
        out.to_str().expect("utf-8 path"),
    ];
    full.extend_from_slice(args);
    redress(&full)
}

/// `redress eval stress ARGS` must refuse with exit code 2, say all of `says` and run
/// nothing.
fn refuses(args: &[&str], says: &[&str]) {
    let dir = tempfile::tempdir().expect("temp dir");
    let o = stress(&dir.path().join("out"), args);
    assert_eq!(code(&o), 2, "{args:?}\n{}", all(&o));
    let err = stderr(&o);
    for s in says {
        assert!(err.contains(s), "{args:?}: no {s:?} in\n{err}");
    }
    assert!(stdout(&o).is_empty(), "{}", all(&o));
    assert!(!dir.path().join("out").join("stress.csv").exists());
}

#[test]
fn a_small_batch_reports_every_procedure_and_writes_its_files() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("stress");
    let o = stress(
        &out,
        &[
            "--trials",
            "8",
            "--jobs",
            "2",
            "--seed",
            "3",
            "--record-failures",
        ],
    );
    assert_eq!(code(&o), 0, "{}", all(&o));
    let text = stdout(&o);
    for s in [
        "stress: 8 trials, seed 3: 2 leg, 2 hip, 2 sole, 2 heel",
        "skin: Young's modulus 25–100 kPa",
        "95 % Wilson interval",
        "procedure  trials success",
        "peak true skin force per phase (N): mean / p95 / max",
        "remove_dressing",
        "place_gauze",
        "strips",
        "breaches: ",
        "time: ",
        "× real time",
        "written: ",
        "recordings of the ",
    ] {
        assert!(text.contains(s), "no {s:?} in\n{text}");
    }
    for id in ["leg", "hip", "sole", "heel"] {
        assert!(
            text.lines().any(|l| l.starts_with(&format!("{id:<10} "))),
            "no row for {id} in\n{text}"
        );
    }

    let csv = std::fs::read_to_string(out.join("stress.csv")).expect("stress.csv");
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 9, "{csv}");
    let header: Vec<&str> = rows[0].split(',').collect();
    assert_eq!(
        &header[..4],
        ["index", "procedure", "seed", "youngs_modulus_kpa"]
    );
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (result, step, code_col) = (col("result"), col("step"), col("code"));
    assert_eq!(
        col("recording"),
        header.len() - 1,
        "the recording is the last column"
    );
    let mut successes = 0;
    for (i, row) in rows[1..].iter().enumerate() {
        let id = ["leg", "hip", "sole", "heel"][i % 4];
        assert!(row.starts_with(&format!("{i},{id},")), "{row}");
        // No message of these trials is quoted with a comma in it, so a split is enough
        // for the columns before it.
        let f: Vec<&str> = row.split(',').collect();
        match f[result] {
            "success" => {
                successes += 1;
                assert!(f[step].is_empty() && f[code_col].is_empty(), "{row}");
            }
            "failure" | "timeout" | "simulator" | "fault" => {
                assert!(!f[code_col].is_empty(), "{row}");
                let rec = row.rsplit(',').next().expect("recording column");
                assert!(Path::new(rec).is_file(), "no recording {rec:?}: {row}");
            }
            other => panic!("result {other:?} in {row}"),
        }
        let young: f64 = f[3].parse().expect("a modulus");
        assert!((25.0..=100.0).contains(&young), "{row}");
    }
    assert!(
        text.contains(&format!("success: {successes} of 8 trials that ran")),
        "{text}"
    );
    let kept = std::fs::read_dir(out.join("failures"))
        .expect("failures/")
        .count();
    assert_eq!(kept, 8 - successes, "one recording per failed trial");

    let svg = std::fs::read_to_string(out.join("stress.svg")).expect("stress.svg");
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("region limit") && svg.contains("heel"));

    // The draws depend on the seed and the trial's index alone: fewer trials draw the
    // same first rows (another seed's draws differ: `eval::stress::draw`'s unit tests).
    let again = dir.path().join("again");
    let o = stress(&again, &["--trials", "2", "--jobs", "2", "--seed", "3"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let csv2 = std::fs::read_to_string(again.join("stress.csv")).expect("stress.csv");
    let rows2: Vec<&str> = csv2.lines().collect();
    assert_eq!(rows2.len(), 3, "{csv2}");
    for k in 1..3 {
        assert_eq!(drawn(rows2[k]), drawn(rows[k]));
        // The same run, too: the simulation is deterministic.
        assert_eq!(
            rows2[k].split(',').nth(result),
            rows[k].split(',').nth(result)
        );
    }
}

#[test]
fn invalid_arguments_exit_with_2() {
    refuses(&["--trials", "0"], &["--trials", "0"]);
    refuses(&["--jobs", "0"], &["--jobs", "0"]);
    refuses(&["--seed", "-1"], &["-1"]);
    refuses(
        &["--procedures", "leg,knee"],
        &["knee", "leg, hip, sole, heel"],
    );
    refuses(&["--procedures", "hipp"], &["did you mean `hip`?"]);
    refuses(&["--procedures", "hip,leg,hip"], &["hip", "more than once"]);
    refuses(
        &["--catalog", "no/such/catalog.ron"],
        &["no/such/catalog.ron"],
    );
    refuses(&["--trials", "1", "--bogus"], &["--bogus"]);
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("a-file");
    std::fs::write(&file, "not a directory").expect("write file");
    let o = redress(&[
        "eval",
        "stress",
        "--trials",
        "1",
        "--out",
        file.join("out").to_str().expect("utf-8"),
    ]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(stderr(&o).contains("cannot create"), "{}", all(&o));
}

#[test]
fn help_shows_the_defaults() {
    let o = redress(&["eval", "stress", "--help"]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let help = stdout(&o);
    for s in [
        "[default: 1000]",
        "[default: runs/eval-stress]",
        "else trees/procedures.ron here",
        "--record-failures",
        "--procedures",
        "--jobs",
    ] {
        assert!(help.contains(s), "no {s:?} in\n{help}");
    }
}

/// The messages of a recording (topic, log time, payload), in order, hashed: what two runs
/// of one world must share. The metadata (the command, the time) differs by design, and so
/// does the summary's line naming the file the world was read from.
fn messages_hash(path: &Path) -> (usize, u64) {
    let rec = redress::record::read::read(path).unwrap_or_else(|e| panic!("{e}"));
    let mut bytes = Vec::new();
    for m in &rec.messages {
        bytes.extend_from_slice(m.topic.as_bytes());
        bytes.extend_from_slice(&m.log_time.to_le_bytes());
        if &*m.topic == "/run/summary" {
            let mut summary: serde_json::Value =
                serde_json::from_slice(&m.data).expect("the summary is JSON");
            summary["world"] = serde_json::Value::Null;
            bytes.extend_from_slice(summary.to_string().as_bytes());
        } else {
            bytes.extend_from_slice(&m.data);
        }
    }
    (rec.messages.len(), redress::record::fnv1a64(&bytes))
}

#[test]
fn sharded_batches_merge_into_the_unsharded_report() {
    let dir = tempfile::tempdir().expect("temp dir");
    let whole = dir.path().join("whole");
    let args = [
        "--trials",
        "3",
        "--procedures",
        "heel",
        "--jobs",
        "2",
        "--seed",
        "5",
    ];
    let o = stress(&whole, &args);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let parts = dir.path().join("parts");
    let mut files = Vec::new();
    for k in ["1/2", "2/2"] {
        let mut a = args.to_vec();
        a.extend(["--shard", k]);
        let o = stress(&parts, &a);
        assert_eq!(code(&o), 0, "{}", all(&o));
        let file = parts.join(format!("stress-shard-{}-of-2.json", &k[..1]));
        assert!(file.is_file(), "{}", all(&o));
        files.push(file.to_str().expect("utf-8").to_string());
    }
    let merged = dir.path().join("merged");
    let json = dir.path().join("merged.json");
    let junit = dir.path().join("merged.xml");
    let mut m = vec![
        "eval",
        "merge",
        "--out",
        merged.to_str().expect("utf-8"),
        "--json",
        json.to_str().expect("utf-8"),
        "--junit",
        junit.to_str().expect("utf-8"),
    ];
    m.extend(files.iter().map(String::as_str));
    let o = redress(&m);
    assert_eq!(code(&o), 0, "{}", all(&o));
    let read = |p: &Path| std::fs::read_to_string(p).expect("readable");
    // The worlds' paths name the folder they were written to; all else is identical.
    let norm = |s: String| s.replace("/whole/", "/X/").replace("/parts/", "/X/");
    assert_eq!(
        norm(read(&merged.join("stress.csv"))),
        norm(read(&whole.join("stress.csv")))
    );
    let doc: serde_json::Value = serde_json::from_str(&read(&json)).expect("JSON");
    assert_eq!(doc["trials"], 3);
    let xml = read(&junit);
    assert_eq!(xml.matches("<testcase ").count(), 3, "{xml}");
    // A shard missing, or one of another batch, is refused.
    let o = redress(&["eval", "merge", &files[0]]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(stderr(&o).contains("2 shards"), "{}", all(&o));
}

#[test]
fn one_trial_runs_again_alone_and_from_its_world_file_with_the_same_messages() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("one");
    let o = stress(
        &out,
        &[
            "--trials",
            "2",
            "--procedures",
            "heel",
            "--seed",
            "7",
            "--trial",
            "1",
        ],
    );
    let text = stdout(&o);
    assert!(
        text.starts_with("trial 1 (heel, world seed "),
        "{}",
        all(&o)
    );
    let world = text
        .lines()
        .find_map(|l| l.strip_prefix("world: "))
        .and_then(|l| l.split(' ').next())
        .expect("the world's file")
        .to_string();
    let recording = text
        .lines()
        .find_map(|l| l.strip_prefix("recording: "))
        .expect("the trial's recording")
        .to_string();
    let again = dir.path().join("again.mcap");
    let r = redress(&[
        "run",
        "heel",
        "-q",
        "--scenario",
        &world,
        "--record",
        again.to_str().expect("utf-8"),
    ]);
    assert_eq!(
        code(&r),
        code(&o),
        "the same outcome\n{}\n{}",
        all(&o),
        all(&r)
    );
    assert_eq!(
        messages_hash(Path::new(&recording)),
        messages_hash(&again),
        "the same recorded messages"
    );
    refuses(&["--trials", "2", "--trial", "2"], &["--trial 2", "0–1"]);
}
