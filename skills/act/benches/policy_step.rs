//! One ACT policy step at the shipped models' size: the wrist camera's 80×60 tape and
//! fingertip masks pooled to the model's image (the features) and the forward pass to a
//! k = 10 chunk, with the latent at zero as at inference.

use criterion::{Criterion, criterion_group, criterion_main};
use skills_act::{ActConfig, Demo, Frame, MaskView, TrainSettings, train};

fn masks() -> (Vec<bool>, Vec<bool>) {
    let (mut tape, mut tip) = (vec![false; 80 * 60], vec![false; 80 * 60]);
    for v in 20..45 {
        for u in 10..80 {
            tape[v * 80 + u] = true;
        }
    }
    for v in 40..60 {
        for u in 30..50 {
            tip[v * 80 + u] = true;
        }
    }
    (tape, tip)
}

fn bench(c: &mut Criterion) {
    let config = ActConfig::standard(10);
    let size = (config.image_w, config.image_h);
    let (tape, tip) = masks();
    let view = |d: &'static [bool]| MaskView {
        width: 80,
        height: 60,
        data: d,
    };
    let (tape, tip): (&'static [bool], &'static [bool]) = (tape.leak(), tip.leak());
    let frame = |t: usize| {
        Frame::new(
            view(tape),
            view(tip),
            [-0.4, 0.05, 1.5],
            [2e-4 * t as f64, 0.0, 1e-3],
            size,
        )
    };
    // The cost of a step does not depend on the weights: one epoch on a short
    // demonstration gives a model of the shipped size.
    let demo = Demo {
        frames: (0..16).map(frame).collect(),
        actions_m: vec![[2e-4, 0.0, 1e-4]; 16],
    };
    let settings = TrainSettings {
        epochs: 1,
        ..TrainSettings::standard(10)
    };
    let (model, _) = train(&[demo], 0.05, &settings, |_| {}).expect("trains");
    c.bench_function("act_policy_step_80x60_k10", |b| {
        b.iter(|| {
            let f = Frame::new(
                view(tape),
                view(tip),
                [-0.4, 0.05, 1.5],
                [2e-3, 0.0, 1e-3],
                size,
            );
            model.predict(&f).expect("runs")
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
