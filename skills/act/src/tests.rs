//! Training end to end on a tiny model: it learns, it is reproducible, it survives a file.

use crate::train::{Demo, Progress, TrainSettings, train};
use crate::{ActConfig, ActModel, Frame, MaskView};

/// Demonstrations of a force regulator: Δz = 0.1 mm·(2 − F_z), Δx = 0.2 mm while the tip
/// is short of 10 mm, with a tape blob that moves with the tip.
fn demos(n: usize, config: &ActConfig) -> Vec<Demo> {
    (0..n)
        .map(|e| {
            let (mut frames, mut actions_m) = (Vec::new(), Vec::new());
            for t in 0..40 {
                let x = 0.5e-3 * t as f64;
                let fz = 0.5 + 3.0 * ((t * 7 + e * 13) % 11) as f64 / 10.0;
                let mut tape = vec![false; 16 * 12];
                for v in 4..8 {
                    tape[v * 16 + (t / 4).min(15)] = true;
                }
                let tip = vec![false; 16 * 12];
                frames.push(Frame::new(
                    mask(&tape),
                    mask(&tip),
                    [-0.3, 0.0, fz],
                    [x, 0.0, 0.001],
                    (config.image_w, config.image_h),
                ));
                let dx = if x < 0.01 { 2e-4 } else { 0.0 };
                actions_m.push([dx, 0.0, 1e-4 * (2.0 - fz)]);
            }
            Demo { frames, actions_m }
        })
        .collect()
}

fn mask(data: &[bool]) -> MaskView<'_> {
    MaskView {
        width: 16,
        height: 12,
        data,
    }
}

fn weights(m: &ActModel) -> Vec<(String, Vec<u32>)> {
    m.tensors
        .iter()
        .map(|(n, t)| {
            let v = t.flatten_all().unwrap().to_vec1::<f32>().unwrap();
            (n.clone(), v.iter().map(|x| x.to_bits()).collect())
        })
        .collect()
}

fn settings() -> TrainSettings {
    TrainSettings {
        config: ActConfig::tiny(4),
        epochs: 30,
        batch: 32,
        lr: 3e-3,
        weight_decay: 0.0,
        seed: 7,
    }
}

#[test]
fn a_tiny_act_learns_a_force_regulator_reproducibly_and_survives_its_file() {
    let s = settings();
    let data = demos(10, &s.config);
    let (mut batches, mut epochs) = (0, 0);
    let (model, reports) = train(&data, 0.05, &s, |p| match p {
        Progress::Batch => batches += 1,
        Progress::Epoch(_) => epochs += 1,
    })
    .unwrap();
    assert_eq!(epochs, 30);
    assert_eq!(batches, 30 * crate::train::batches_per_epoch(&data, 32));
    let (first, last) = (&reports[0], &reports[29]);
    assert!(last.train_l1 < 0.6 * first.train_l1, "{first:?} → {last:?}");
    assert!(last.held_rmse_mm < 0.06, "{last:?}");
    assert!(last.train_kl.is_finite() && last.train_kl >= 0.0);
    // Light: press in; heavy: back off.
    let at = |fz: f64| {
        let mut f = data[0].frames[3].clone();
        f.force[2] = fz as f32;
        model.predict(&f).unwrap()[0]
    };
    assert!(at(1.0)[2] > 0.3e-4, "{:?}", at(1.0));
    assert!(at(3.2)[2] < -0.3e-4, "{:?}", at(3.2));
    // The same seed gives the same weights, bit for bit; another seed does not.
    let (again, again_reports) = train(&data, 0.05, &s, |_| {}).unwrap();
    assert!(weights(&again) == weights(&model));
    assert_eq!(again_reports, reports);
    let other = TrainSettings {
        seed: 8,
        ..s.clone()
    };
    let (other, _) = train(&data, 0.05, &other, |_| {}).unwrap();
    assert!(weights(&other) != weights(&model));
    // A file holds the configuration, provenance and weights.
    let mut model = model;
    model.set_provenance("command", "test");
    let bytes = model.to_bytes().unwrap();
    assert!(ActModel::is_act(&bytes));
    let back = ActModel::from_bytes(&bytes).unwrap();
    assert_eq!(back.config(), model.config());
    assert_eq!(back.provenance()["command"], "test");
    let f = &data[1].frames[5];
    assert_eq!(back.predict(f).unwrap(), model.predict(f).unwrap());
}

#[test]
fn bad_files_and_bad_data_are_refused_with_the_reason() {
    let e = ActModel::from_bytes(b"not a model").unwrap_err();
    assert!(matches!(e, crate::ActError::Format(_)), "{e}");
    let s = TrainSettings {
        epochs: 1,
        ..settings()
    };
    let mut data = demos(2, &s.config);
    let (model, _) = train(&data, 0.05, &s, |_| {}).unwrap();
    let bytes = model.to_bytes().unwrap();
    // A header that names another chunk size no longer fits the tensors.
    let mut bytes = bytes;
    let key = br#"\"chunk\":4"#;
    let at = bytes.windows(key.len()).position(|w| w == key).unwrap();
    bytes[at + key.len() - 1] = b'5';
    let e = ActModel::from_bytes(&bytes).unwrap_err().to_string();
    assert!(e.contains("decoder.queries"), "{e}");
    data[1].actions_m[3][1] = f64::NAN;
    let e = train(&data, 0.05, &s, |_| {}).unwrap_err().to_string();
    assert!(e.contains("demonstration 1, step 3"), "{e}");
    assert!(train(&[], 0.05, &s, |_| {}).is_err());
    let missing = ActModel::load(std::path::Path::new("/nonexistent/act.safetensors"));
    assert!(
        missing
            .unwrap_err()
            .to_string()
            .contains("/nonexistent/act.safetensors")
    );
}
