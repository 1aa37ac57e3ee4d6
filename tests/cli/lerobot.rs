//! `redress demos export --lerobot` and `import --lerobot`: a demonstration file through a
//! LeRobot dataset and back, and bad datasets refused with exit code 2 and the file named.
//! Without the `lerobot` feature both say how to build it.

use std::collections::BTreeMap;

use hal::{Mask, Vec3};
#[cfg(feature = "lerobot")]
use redress::demos::read_episodes;
use redress::demos::write_episodes;
use skills::detach::scratch::{DemoStep, Episode, Observation};

#[cfg(feature = "lerobot")]
use crate::common::stdout;
use crate::common::{all, code, redress, stderr};

fn episodes() -> Vec<Episode> {
    (0..3u64)
        .map(|e| Episode {
            scenario: "phantom".into(),
            seed: e,
            expert: "expert_nf".into(),
            period_s: 0.05,
            erl_mm: 9.0 + e as f64,
            steps: (0..4u32)
                .map(|t| {
                    let mut tape = Mask::new(10, 7);
                    tape.set(t, 3, true);
                    let obs = Observation {
                        t: 0.05 * f64::from(t),
                        force: Vec3::new(0.1, 0.2, 1.0 / 3.0),
                        tip: Vec3::new(1e-3 * f64::from(t), 0.0, 0.0),
                        tape,
                        fingertip: Mask::new(10, 7),
                    };
                    DemoStep::new(&obs, Vec3::new(1e-4, 0.0, 1e-5))
                })
                .collect(),
        })
        .collect()
}

fn demos_file(dir: &std::path::Path) -> String {
    let path = dir.join("demos.mcap");
    let meta = BTreeMap::from([("command".to_string(), "redress demos record".to_string())]);
    write_episodes(&path, &episodes(), &meta).unwrap();
    path.display().to_string()
}

#[cfg(feature = "lerobot")]
#[test]
fn a_demonstration_file_goes_to_a_lerobot_dataset_and_back_unchanged() {
    let tmp = tempfile::tempdir().unwrap();
    let demos = demos_file(tmp.path());
    let ds = tmp.path().join("ds").display().to_string();
    let o = redress(&["demos", "export", "--demos", &demos, "--lerobot", &ds]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(
        stdout(&o).contains("3 episodes, 12 frames, 1 data file") && stdout(&o).contains("v3.0"),
        "{}",
        all(&o)
    );
    let back = tmp.path().join("back.mcap").display().to_string();
    let o = redress(&["demos", "import", "--lerobot", &ds, "--out", &back]);
    assert_eq!(code(&o), 0, "{}", all(&o));
    assert!(stdout(&o).contains("3 episodes, 12 steps"), "{}", all(&o));
    assert_eq!(
        read_episodes(std::path::Path::new(&back)).unwrap(),
        read_episodes(std::path::Path::new(&demos)).unwrap()
    );
    // Neither the dataset nor the demonstration file is overwritten.
    let o = redress(&["demos", "export", "--demos", &demos, "--lerobot", &ds]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(stderr(&o).contains("not empty"), "{}", all(&o));
    let o = redress(&["demos", "import", "--lerobot", &ds, "--out", &back]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(stderr(&o).contains("already exists"), "{}", all(&o));
}

#[cfg(feature = "lerobot")]
#[test]
fn bad_datasets_exit_2_naming_the_file_and_what_was_expected() {
    let tmp = tempfile::tempdir().unwrap();
    let demos = demos_file(tmp.path());
    let dataset = |name: &str| {
        let ds = tmp.path().join(name);
        let s = ds.display().to_string();
        let o = redress(&["demos", "export", "--demos", &demos, "--lerobot", &s]);
        assert_eq!(code(&o), 0, "{}", all(&o));
        ds
    };
    let refused = |ds: &std::path::Path, says: &[&str]| {
        let out = ds.with_extension("mcap").display().to_string();
        let o = redress(&[
            "demos",
            "import",
            "--lerobot",
            &ds.display().to_string(),
            "--out",
            &out,
        ]);
        assert_eq!(code(&o), 2, "{}", all(&o));
        for s in says {
            assert!(stderr(&o).contains(s), "{s:?} in {}", all(&o));
        }
        assert!(!stderr(&o).contains("panicked"), "{}", all(&o));
        assert!(!std::path::Path::new(&out).exists());
    };

    let ds = dataset("no_info");
    std::fs::remove_file(ds.join("meta/info.json")).unwrap();
    refused(
        &ds,
        &[
            "meta/info.json",
            "a LeRobot dataset folder holds meta/info.json",
        ],
    );

    let ds = dataset("v21");
    let info = ds.join("meta/info.json");
    let text = std::fs::read_to_string(&info)
        .unwrap()
        .replace("\"v3.0\"", "\"v2.1\"");
    std::fs::write(&info, text).unwrap();
    refused(
        &ds,
        &[
            "meta/info.json",
            "codebase_version is \"v2.1\", expected \"v3.0\"",
        ],
    );

    let ds = dataset("shape");
    let info = ds.join("meta/info.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&info).unwrap()).unwrap();
    v["features"]["action"]["shape"] = serde_json::json!([4]);
    std::fs::write(&info, v.to_string()).unwrap();
    refused(
        &ds,
        &[
            "meta/info.json",
            "feature \"action\"",
            "expected float32 of shape [3]",
        ],
    );

    let ds = dataset("cut");
    let data = ds.join("data/chunk-000/file-000.parquet");
    let bytes = std::fs::read(&data).unwrap();
    std::fs::write(&data, &bytes[..bytes.len() * 2 / 3]).unwrap();
    refused(
        &ds,
        &[
            "data/chunk-000/file-000.parquet",
            "not a readable Parquet file",
        ],
    );

    let missing = tmp.path().join("missing").display().to_string();
    let o = redress(&[
        "demos",
        "export",
        "--demos",
        &missing,
        "--lerobot",
        &missing,
    ]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(stderr(&o).contains("missing"), "{}", all(&o));
}

#[cfg(not(feature = "lerobot"))]
#[test]
fn without_the_lerobot_feature_export_and_import_say_how_to_build_it() {
    let tmp = tempfile::tempdir().unwrap();
    let demos = demos_file(tmp.path());
    let ds = tmp.path().join("ds").display().to_string();
    for args in [
        vec!["demos", "export", "--demos", &demos, "--lerobot", &ds],
        vec!["demos", "import", "--lerobot", &ds, "--out", &demos],
    ] {
        let o = redress(&args);
        assert_eq!(code(&o), 2, "{}", all(&o));
        assert!(stderr(&o).contains("--features lerobot"), "{}", all(&o));
    }
    assert!(!tmp.path().join("ds").exists());
}
