//! Demonstrations through a LeRobot dataset and back, and datasets that are not right.

use std::collections::BTreeMap;
use std::path::Path;

use hal::{Mask, Vec3};
use skills::detach::scratch::{DemoStep, Episode, Observation};

use super::write::export_with;
use super::{export, import};

/// Episodes on two scenarios, of different lengths, with masks and values that change
/// every step (values no float32 holds exactly).
fn episodes() -> Vec<Episode> {
    (0..5u64)
        .map(|e| Episode {
            scenario: if e % 2 == 0 { "phantom" } else { "skin" }.into(),
            seed: 1000 + e,
            expert: "expert_ff".into(),
            period_s: 0.05,
            erl_mm: 12.5 + e as f64 / 3.0,
            steps: (0..3 + e as u32)
                .map(|t| {
                    let mut tape = Mask::new(8, 6);
                    let mut fingertip = Mask::new(8, 6);
                    for u in 0..=t.min(7) {
                        tape.set(u, 2, true);
                        tape.set(u, 3, e % 2 == 1);
                    }
                    fingertip.set(t % 8, 5, true);
                    let obs = Observation {
                        t: 0.05 * f64::from(t) + 1e-12,
                        force: Vec3::new(0.1 / 3.0, -0.2, 1.5 + f64::from(t) / 7.0),
                        tip: Vec3::new(0.001 * f64::from(t) / 3.0, 1e-7, 0.0005),
                        tape,
                        fingertip,
                    };
                    DemoStep::new(&obs, Vec3::new(2e-4 / 3.0, 0.0, 1e-5 * e as f64))
                })
                .collect(),
        })
        .collect()
}

fn meta() -> BTreeMap<String, String> {
    BTreeMap::from([
        (
            "command".to_string(),
            "redress demos record --expert ff".to_string(),
        ),
        ("seed".to_string(), "1000".to_string()),
    ])
}

fn exported(dir: &Path) -> std::path::PathBuf {
    let d = dir.join("ds");
    export(&d, &episodes(), &meta()).unwrap();
    d
}

#[test]
fn demonstrations_come_back_identical_from_a_lerobot_dataset() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path().join("ds");
    let x = export(&d, &episodes(), &meta()).unwrap();
    assert_eq!((x.episodes, x.frames, x.data_files), (5, 25, 1));
    for f in [
        "meta/info.json",
        "meta/stats.json",
        "meta/tasks.parquet",
        "meta/episodes/chunk-000/file-000.parquet",
        "data/chunk-000/file-000.parquet",
        "meta/redress.json",
    ] {
        assert!(d.join(f).is_file(), "{f}");
    }
    let (back, m) = import(&d).unwrap();
    assert_eq!(back, episodes());
    assert_eq!(m, meta());

    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("meta/info.json")).unwrap()).unwrap();
    assert_eq!(info["codebase_version"], "v3.0");
    assert_eq!(info["fps"], 20);
    assert_eq!(info["total_frames"], 25);
    assert_eq!(info["total_tasks"], 2);
    assert_eq!(
        info["features"]["observation.images.segmentation"]["shape"],
        serde_json::json!([6, 8, 3])
    );
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("meta/stats.json")).unwrap()).unwrap();
    assert_eq!(stats["index"]["max"], serde_json::json!([24.0]));
    assert_eq!(stats["action"]["count"], serde_json::json!([25]));
}

#[test]
fn a_dataset_split_over_several_data_files_reads_back_the_same() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path().join("ds");
    // A data file closed after about one episode's columns.
    let x = export_with(&d, &episodes(), &meta(), 1).unwrap();
    assert_eq!(x.data_files, 5);
    assert!(d.join("data/chunk-000/file-004.parquet").is_file());
    assert_eq!(import(&d).unwrap().0, episodes());
}

#[test]
fn an_existing_dataset_is_never_overwritten_and_unexportable_episodes_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let d = exported(tmp.path());
    let e = export(&d, &episodes(), &meta()).unwrap_err().to_string();
    assert!(e.contains("not empty"), "{e}");
    let e = export(&tmp.path().join("none"), &[], &meta()).unwrap_err();
    assert!(e.message.contains("no demonstrations"), "{e}");
    let mut odd = episodes();
    odd[0].period_s = 0.03;
    let e = export(&tmp.path().join("odd"), &odd, &meta()).unwrap_err();
    assert!(e.message.contains("whole number of frames"), "{e}");
    let mut sizes = episodes();
    sizes[2].steps[1].tape = skills::detach::scratch::RleMask::encode(&Mask::new(4, 4));
    let e = export(&tmp.path().join("sizes"), &sizes, &meta()).unwrap_err();
    assert!(e.message.contains("episode 2 step 1"), "{e}");
}

/// Edit `meta/info.json` with `edit`, then expect `import` to name the info file and say
/// `says`.
fn info_refused(edit: impl Fn(&mut serde_json::Value), says: &str) {
    let tmp = tempfile::tempdir().unwrap();
    let d = exported(tmp.path());
    let path = d.join("meta/info.json");
    let mut info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    edit(&mut info);
    std::fs::write(&path, serde_json::to_string(&info).unwrap()).unwrap();
    let e = import(&d).unwrap_err();
    assert!(e.path.ends_with("meta/info.json"), "{e}");
    assert!(e.message.contains(says), "{e}");
}

#[test]
fn an_info_file_of_another_version_or_schema_is_refused_naming_what_was_expected() {
    info_refused(
        |i| i["codebase_version"] = "v2.1".into(),
        "codebase_version is \"v2.1\", expected \"v3.0\"",
    );
    info_refused(
        |i| i["features"]["observation.state"]["shape"] = serde_json::json!([7]),
        "feature \"observation.state\" is float32 of shape [7], expected float32 of shape [6]",
    );
    info_refused(
        |i| i["features"]["action"]["dtype"] = "float64".into(),
        "feature \"action\" is float64",
    );
    info_refused(
        |i| i["features"]["observation.images.segmentation"]["dtype"] = "video".into(),
        "expected image of shape [height, width, 3]",
    );
    info_refused(
        |i| {
            i["features"].as_object_mut().unwrap().remove("index");
        },
        "features has no \"index\"",
    );
    info_refused(|i| i["total_frames"] = 24.into(), "total_frames 24");
    info_refused(
        |i| {
            i.as_object_mut().unwrap().remove("fps");
        },
        "missing field `fps`",
    );
}

#[test]
fn a_missing_info_file_or_truncated_parquet_is_refused_naming_the_file() {
    let tmp = tempfile::tempdir().unwrap();
    let d = exported(tmp.path());
    std::fs::remove_file(d.join("meta/info.json")).unwrap();
    let e = import(&d).unwrap_err();
    assert!(e.path.ends_with("meta/info.json"), "{e}");
    assert!(
        e.message
            .contains("a LeRobot dataset folder holds meta/info.json"),
        "{e}"
    );

    for file in [
        "data/chunk-000/file-000.parquet",
        "meta/episodes/chunk-000/file-000.parquet",
        "meta/tasks.parquet",
    ] {
        let d = exported(&tmp.path().join(file.replace('/', "_")));
        let path = d.join(file);
        let bytes = std::fs::read(&path).unwrap();
        for cut in [bytes.len() / 2, bytes.len() - 3, 4] {
            std::fs::write(&path, &bytes[..cut]).unwrap();
            let e = import(&d).unwrap_err();
            assert!(e.path.ends_with(file), "{file} cut at {cut}: {e}");
            assert!(e.message.contains("not a readable Parquet file"), "{e}");
        }
    }
}

#[test]
fn images_of_another_size_than_the_info_says_are_refused_at_their_frame() {
    let tmp = tempfile::tempdir().unwrap();
    let d = exported(tmp.path());
    let path = d.join("meta/info.json");
    let text = std::fs::read_to_string(&path).unwrap().replace(
        "\"shape\": [\n        6,\n        8,\n        3\n      ]",
        "\"shape\": [7, 8, 3]",
    );
    std::fs::write(&path, text).unwrap();
    let e = import(&d).unwrap_err().to_string();
    assert!(
        e.contains("data/chunk-000/file-000.parquet: frame 0"),
        "{e}"
    );
    assert!(e.contains("8×6 image, expected 8×7"), "{e}");
}

#[test]
fn a_dataset_without_redress_columns_reads_its_float32_values() {
    let tmp = tempfile::tempdir().unwrap();
    let d = exported(tmp.path());
    let path = d.join("meta/info.json");
    let mut info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for k in ["redress.t", "redress.state", "redress.action"] {
        info["features"].as_object_mut().unwrap().remove(k);
    }
    std::fs::write(&path, serde_json::to_string(&info).unwrap()).unwrap();
    let (back, _) = import(&d).unwrap();
    let want = episodes();
    assert_eq!(back.len(), want.len());
    let (a, b) = (&back[1].steps[2], &want[1].steps[2]);
    assert_eq!(a.tape, b.tape);
    assert_eq!(a.force[2], f64::from(b.force[2] as f32));
    assert_ne!(a.force[2], b.force[2], "float32, not the exact value");
    assert_eq!(a.t, f64::from(0.1f32), "the timestamp, frame_index / fps");
}

#[test]
fn corrupted_bytes_anywhere_in_the_parquet_files_give_an_error_or_the_data_never_a_panic() {
    let tmp = tempfile::tempdir().unwrap();
    let d = exported(tmp.path());
    for file in [
        "data/chunk-000/file-000.parquet",
        "meta/episodes/chunk-000/file-000.parquet",
    ] {
        let path = d.join(file);
        let good = std::fs::read(&path).unwrap();
        // About 150 places spread over the file, header, pages and footer alike.
        for at in (0..good.len()).step_by(good.len() / 150 + 1) {
            let mut bad = good.clone();
            bad[at] ^= 0x5a;
            std::fs::write(&path, &bad).unwrap();
            let r = std::panic::catch_unwind(|| import(&d));
            assert!(r.is_ok(), "{file}: a flipped byte at {at} panicked");
        }
        std::fs::write(&path, &good).unwrap();
    }
}
