//! One step of each scratch policy on an 80×60 observation (the wrist camera's size):
//! features and a C = 10 chunk from a fitted model, the expert, and the ensemble.

use criterion::{Criterion, criterion_group, criterion_main};
use hal::{Mask, Vec3};
use skills::detach::TipEnsemble;
use skills::detach::scratch::{
    ChunkModel, DemoStep, Episode, Expert, ExpertParams, Observation, features,
};

fn observation(t: usize) -> Observation {
    let mut tape = Mask::new(80, 60);
    let mut fingertip = Mask::new(80, 60);
    for v in 20..45 {
        for u in 10..80 {
            tape.set(u, v, true);
        }
    }
    for v in 40..60 {
        for u in 30..50 {
            fingertip.set(u, v, true);
        }
    }
    Observation {
        t: 0.05 * t as f64,
        force: Vec3::new(-0.4, 0.05, 1.0 + (t % 7) as f64 * 0.3),
        tip: Vec3::new(0.0002 * t as f64, 0.0, 0.001),
        tape,
        fingertip,
    }
}

fn model() -> ChunkModel {
    let episodes: Vec<Episode> = (0..4)
        .map(|e| Episode {
            scenario: "bench".into(),
            seed: e,
            expert: "expert_ff".into(),
            period_s: 0.05,
            erl_mm: 10.0,
            steps: (0..100)
                .map(|t| {
                    let o = observation(t + e as usize);
                    let a = Vec3::new(2e-4, 0.0, 1e-4 * (2.0 - o.force.z));
                    DemoStep::new(&o, a)
                })
                .collect(),
        })
        .collect();
    ChunkModel::fit(&episodes, 10, 0.1).expect("fits").0
}

fn bench(c: &mut Criterion) {
    let obs = observation(17);
    let m = model();
    c.bench_function("tid_features_80x60", |b| b.iter(|| features(&obs)));
    c.bench_function("tid_learned_policy_step_c10", |b| {
        b.iter(|| m.predict(&obs))
    });
    let mut expert = Expert::new(ExpertParams::typical(true), 0);
    c.bench_function("tid_expert_step_c10", |b| {
        b.iter(|| expert.act(&obs, 10, 0.05))
    });
    let mut ensemble = TipEnsemble::new(10, 0.1).expect("valid");
    let chunk = m.predict(&obs);
    c.bench_function("tid_ensemble_step_c10", |b| {
        b.iter(|| {
            let _ = ensemble.push(&chunk);
            let a = ensemble.current();
            ensemble.advance();
            a
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
