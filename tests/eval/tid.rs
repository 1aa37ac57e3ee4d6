//! Tape initial detachment end to end: the scratch policies in the simulator, their force
//! limit and the safety envelope behind it, and the learning pipeline from recorded
//! demonstrations to a policy that lifts a tape.

use std::collections::BTreeMap;
use std::path::Path;

use crate::common::{all, code, redress, stderr};
use redress::demos::{DemoPlan, record};
use redress::demos::{read_episodes, write_episodes};
use redress::eval::tid::{TidOutcome, TidScenario};
use redress::eval::tid::{TidSettings, TidSpec, tid_trial};
use skills::detach::scratch::{ChunkModel, PolicyKind};
use skills_act::{ActConfig, ActModel, TrainSettings};

fn spec(scenario: TidScenario, policy: PolicyKind, seed: u64) -> TidSpec {
    TidSpec {
        scenario,
        policy,
        trial: 0,
        seed,
        attempts: 1,
    }
}

fn trial(scenario: TidScenario, policy: PolicyKind, settings: &TidSettings) -> TidOutcome {
    tid_trial(&spec(scenario, policy, 5), settings).expect("the trial runs")
}

#[test]
fn the_baseline_and_both_experts_lift_a_strip_on_the_phantom() {
    for policy in [PolicyKind::Mp, PolicyKind::ExpertFf, PolicyKind::ExpertNf] {
        let o = trial(TidScenario::Phantom, policy, &TidSettings::default());
        let a = &o.attempts[0];
        assert_eq!(a.failure, None, "{policy:?}");
        assert!(a.erl_mm > 10.0, "{policy:?}: ERL {:.1} mm", a.erl_mm);
        assert!(a.align_error_mm.is_some_and(|e| e < 2.0), "{a:?}");
    }
}

/// Every policy, on a soft and on a rigid surface, with a 6 N limit: the true force never
/// goes beyond it by more than what one control step adds (the roll's contact stiffness
/// is 100 N/mm and a tip moves at most 10 mm/s: 1 N a step), and where it reaches it the
/// envelope has stopped the arm. The baseline under position control on a rigid roll is
/// the one the envelope has to stop (the paper's baseline failed there on force too).
#[test]
fn no_policy_exceeds_its_force_limit_and_the_envelope_stops_the_one_that_would() {
    let limit = 6.0;
    let settings = TidSettings {
        force_limit: limit,
        ..TidSettings::default()
    };
    let mut stopped = Vec::new();
    for scenario in [TidScenario::Phantom, TidScenario::Roll20] {
        for policy in [
            PolicyKind::Mp,
            PolicyKind::ExpertFf,
            PolicyKind::ExpertNf,
            PolicyKind::FfRidge,
            PolicyKind::NfRidge,
            PolicyKind::FfAct,
            PolicyKind::NfAct,
        ] {
            let o = trial(scenario, policy, &settings);
            let what = format!("{policy:?} on {scenario:?}: {o:?}");
            assert!(o.peak_true_force <= limit + 1.0, "{what}");
            if o.peak_true_force > limit {
                assert!(o.safety_stops > 0, "{what}");
            }
            if o.safety_stops > 0 {
                let f = o.attempts[0].failure.as_deref().unwrap_or_default();
                assert!(f.starts_with("safety"), "{what}");
                stopped.push((scenario, policy));
            }
        }
    }
    assert_eq!(stopped, vec![(TidScenario::Roll20, PolicyKind::Mp)]);
}

#[test]
fn demonstrations_recorded_to_mcap_train_a_policy_that_lifts_the_tape() {
    let plan = DemoPlan {
        expert: PolicyKind::ExpertFf,
        scenarios: vec![TidScenario::Phantom],
        episodes: 8,
        seed: 40,
    };
    let episodes = record(&plan, 2, || {}).unwrap().unwrap();
    assert_eq!(episodes.len(), 8);
    assert!(
        episodes
            .iter()
            .all(|e| e.erl_mm > 10.0 && e.steps.len() > 50)
    );
    let dir = tempfile::tempdir().unwrap();
    let demos = dir.path().join("demos.mcap");
    let meta = BTreeMap::from([("seed".to_string(), "40".to_string())]);
    write_episodes(&demos, &episodes, &meta).unwrap();
    let (back, m) = read_episodes(&demos).unwrap();
    assert_eq!((back.len(), m), (8, meta));
    let (model, report) = ChunkModel::fit(&back, 10, 0.1).unwrap();
    assert!(report.held_out_rmse_mm < 0.2, "{report:?}");
    model
        .save(&dir.path().join("ff_ridge_phantom.safetensors"))
        .unwrap();
    // A tiny ACT on the same demonstrations: it trains, its held-out loss falls, and
    // ScratchTapeEdge runs it in the loop within the force limit.
    let act = TrainSettings {
        config: ActConfig::tiny(10),
        epochs: 3,
        batch: 128,
        ..TrainSettings::standard(10)
    };
    let (act_model, reports) = redress::demos::train::train_act(&back, &act, |_| {}).unwrap();
    assert!(reports[2].train_loss < reports[0].train_loss, "{reports:?}");
    act_model
        .save(&dir.path().join("ff_act_phantom.safetensors"))
        .unwrap();
    let settings = TidSettings {
        models: dir.path().to_path_buf(),
        ..TidSettings::default()
    };
    let o = trial(TidScenario::Phantom, PolicyKind::FfRidge, &settings);
    let a = &o.attempts[0];
    assert_eq!(a.failure, None, "{o:?}");
    assert!(a.erl_mm > 10.0, "ERL {:.1} mm", a.erl_mm);
    assert!(o.peak_true_force < 8.0, "{o:?}");
    let o = trial(TidScenario::Phantom, PolicyKind::FfAct, &settings);
    let a = &o.attempts[0];
    let failure = a.failure.as_deref().unwrap_or("");
    assert!(
        failure.is_empty() || failure.starts_with("not_lifted"),
        "{o:?}"
    );
    assert!(o.peak_true_force < 10.0, "{o:?}");
}

#[test]
fn a_learned_policy_without_its_model_or_an_unknown_policy_is_a_located_error() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, port: &str| {
        let p = dir.path().join(name);
        let text = format!(
            "TreeFile(main: \"t\", trees: {{ \"t\": Tree(root:\n  Action(\"ScratchTapeEdge\", {{ {port} }})) }})\n"
        );
        std::fs::write(&p, text).unwrap();
        p
    };
    let missing = write(
        "missing.ron",
        r#""policy": "ff_act", "model": "no/such/model.safetensors""#,
    );
    let unknown = write("unknown.ron", r#""policy": "act""#);
    let garbage_model = dir.path().join("garbage.safetensors");
    std::fs::write(&garbage_model, b"not a model").unwrap();
    let garbage = write(
        "garbage.ron",
        &format!(
            r#""policy": "nf_ridge", "model": "{}""#,
            garbage_model.display()
        ),
    );
    let act_garbage = write(
        "act_garbage.ron",
        &format!(
            r#""policy": "ff_act", "model": "{}""#,
            garbage_model.display()
        ),
    );
    for (tree, wanted) in [
        (&missing, "no/such/model.safetensors"),
        (&unknown, "mp, nf_ridge, ff_ridge, nf_act, ff_act"),
        (&garbage, "not a scratch-policy model"),
        (&act_garbage, "not an ACT model"),
    ] {
        let o = redress(&["validate", tree.to_str().unwrap()]);
        assert_eq!(code(&o), 2, "{}", all(&o));
        let err = stderr(&o);
        let name = tree.file_name().unwrap().to_str().unwrap();
        assert!(
            err.contains(wanted) && err.contains(&format!("{name}:2:")),
            "{err}"
        );
    }
}

#[test]
fn the_shipped_models_load_and_say_how_they_were_made() {
    for group in ["phantom", "roll"] {
        let path = |policy: &str| {
            format!(
                "{}/trees/policies/{policy}_{group}.safetensors",
                env!("CARGO_MANIFEST_DIR")
            )
        };
        for policy in ["ff_ridge", "nf_ridge"] {
            let m = ChunkModel::load(Path::new(&path(policy))).unwrap();
            assert_eq!(m.chunk(), 10);
            let cmd = m.metadata().get("demos").expect("provenance");
            assert!(cmd.contains("redress demos record"), "{cmd}");
            let cmd = m.metadata().get("command").expect("provenance");
            assert!(
                cmd.contains("--model ridge") && cmd.contains(policy),
                "{cmd}"
            );
        }
        for policy in ["ff_act", "nf_act"] {
            let m = ActModel::load(Path::new(&path(policy))).unwrap();
            assert_eq!(m.chunk(), 10);
            assert_eq!(m.config(), &ActConfig::standard(10));
            let p = m.provenance();
            assert!(p["demos"].contains("redress demos record"), "{p:?}");
            assert!(
                p["command"].contains("--model act") && p["command"].contains(policy),
                "{p:?}"
            );
        }
    }
}
