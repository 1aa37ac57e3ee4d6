//! Data flows one way, and the crate graph enforces it: no crate depends on one above it,
//! and the skills cannot name the simulator or a driver, so they cannot reach the
//! simulator's truth or bypass the HAL (a skill that tried would not compile).

use std::collections::BTreeMap;
use std::process::Command;

/// Each workspace crate's normal (non-dev) dependencies on other workspace crates.
fn workspace_deps() -> BTreeMap<String, Vec<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let packages = meta["packages"].as_array().expect("packages");
    let names: Vec<String> = packages
        .iter()
        .map(|p| p["name"].as_str().expect("name").to_string())
        .collect();
    packages
        .iter()
        .map(|p| {
            let deps = p["dependencies"]
                .as_array()
                .expect("dependencies")
                .iter()
                .filter(|d| d["kind"].is_null())
                .map(|d| d["name"].as_str().expect("name").to_string())
                .filter(|d| names.contains(d))
                .collect();
            (p["name"].as_str().expect("name").to_string(), deps)
        })
        .collect()
}

#[test]
fn each_crate_depends_only_on_the_crates_below_it() {
    let deps = workspace_deps();
    let allowed: [(&str, &[&str]); 7] = [
        ("bt_core", &[]),
        // The ACT network knows nothing of the robot: plain frames in, chunks out.
        ("skills_act", &[]),
        ("hal", &["bt_core"]),
        ("hal_drivers", &["bt_core", "hal"]),
        ("sim_hal", &["hal"]),
        ("skills", &["bt_core", "hal", "skills_act"]),
        (
            "redress",
            &[
                "bt_core",
                "hal",
                "hal_drivers",
                "sim_hal",
                "skills",
                "skills_act",
            ],
        ),
    ];
    assert_eq!(
        deps.keys().collect::<Vec<_>>(),
        {
            let mut k: Vec<_> = allowed.iter().map(|(n, _)| n.to_string()).collect();
            k.sort();
            k
        }
        .iter()
        .collect::<Vec<_>>(),
        "the workspace's crates"
    );
    for (name, may) in allowed {
        for d in &deps[name] {
            assert!(
                may.contains(&d.as_str()),
                "{name} depends on {d}, which it may not (it may use {may:?})"
            );
        }
    }
    // The property the design rests on, said outright.
    for forbidden in ["sim_hal", "hal_drivers", "redress"] {
        assert!(
            !deps["skills"].contains(&forbidden.to_string()),
            "skills must not name {forbidden}"
        );
    }
}
