//! Training an ACT policy on demonstrations: the L1 loss of the predicted chunk plus β
//! times the KL divergence of the CVAE posterior from the unit Gaussian, minimised with
//! AdamW over shuffled mini-batches.
//!
//! Reproducible for a seed: the weights are drawn and the batches shuffled from it, there
//! is no dropout, and candle's CPU kernels split their work over output elements, never
//! over a sum, so the thread count does not change a result (a test trains twice and
//! compares the bytes).

use candle_core::{DType, Device, Tensor};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::model::{ActModel, Normalisation, images};
use crate::network::Network;
use crate::params::Params;
use crate::{ActConfig, ActError, Frame};

/// One demonstration: a frame per step and the displacement commanded on it.
#[derive(Clone, Debug, PartialEq)]
pub struct Demo {
    /// The observations, in order.
    pub frames: Vec<Frame>,
    /// The commanded displacement at each step, tip frame, m.
    pub actions_m: Vec<[f64; 3]>,
}

/// How to train.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainSettings {
    /// The network's sizes.
    pub config: ActConfig,
    /// Passes over the training data.
    pub epochs: usize,
    /// Samples per mini-batch.
    pub batch: usize,
    /// AdamW's learning rate.
    pub lr: f64,
    /// AdamW's weight decay.
    pub weight_decay: f64,
    /// Seed of the weights and the shuffling.
    pub seed: u64,
}

impl TrainSettings {
    /// The defaults of `redress train tid --model act`.
    pub fn standard(chunk: usize) -> Self {
        TrainSettings {
            config: ActConfig::standard(chunk),
            epochs: 10,
            batch: 128,
            lr: 2e-3,
            weight_decay: 1e-4,
            seed: 0,
        }
    }
}

/// The losses after one epoch.
#[derive(Clone, Debug, PartialEq)]
pub struct EpochReport {
    /// 1-based.
    pub epoch: usize,
    /// Mean training loss (L1 + β·KL) over the epoch's batches.
    pub train_loss: f64,
    /// Its L1 part (z-scored actions).
    pub train_l1: f64,
    /// Its KL part.
    pub train_kl: f64,
    /// L1 of the held-out episodes at inference (z = 0); NaN without held-out data.
    pub held_l1: f64,
    /// Root-mean-square error of the held-out first actions, mm.
    pub held_rmse_mm: f64,
}

/// What training reports as it goes.
#[derive(Debug)]
pub enum Progress<'a> {
    /// A mini-batch is done.
    Batch,
    /// An epoch is done.
    Epoch(&'a EpochReport),
}

/// A step's training sample: (demonstration, step).
type Sample = (usize, usize);

fn check(demos: &[Demo], chunk: usize) -> Result<(), ActError> {
    if demos.is_empty() {
        return Err(ActError::Data("no demonstrations".into()));
    }
    for (e, d) in demos.iter().enumerate() {
        if d.frames.len() != d.actions_m.len() {
            return Err(ActError::Data(format!(
                "demonstration {e}: {} frames but {} actions",
                d.frames.len(),
                d.actions_m.len()
            )));
        }
        if let Some(t) = d
            .actions_m
            .iter()
            .position(|a| a.iter().any(|v| !v.is_finite()))
        {
            return Err(ActError::Data(format!(
                "demonstration {e}, step {t}: the action is not finite"
            )));
        }
    }
    let _ = chunk;
    Ok(())
}

/// The demonstrations held out: the last tenth (at least one) when there are two or more.
pub fn held_out(demos: usize) -> usize {
    if demos >= 2 { (demos / 10).max(1) } else { 0 }
}

fn samples(demos: &[Demo], range: std::ops::Range<usize>) -> Vec<Sample> {
    range
        .flat_map(|e| (0..demos[e].frames.len()).map(move |t| (e, t)))
        .collect()
}

/// Mini-batches per epoch for these demonstrations.
pub fn batches_per_epoch(demos: &[Demo], batch: usize) -> usize {
    let train = demos.len() - held_out(demos.len());
    samples(demos, 0..train).len().div_ceil(batch.max(1))
}

struct Batch {
    images: Tensor,
    force: Tensor,
    tip: Tensor,
    targets: Tensor,
    first_mm: Vec<[f32; 3]>,
}

fn action_mm(a: [f64; 3]) -> [f32; 3] {
    a.map(|v| (v * 1e3) as f32)
}

fn batch(
    demos: &[Demo],
    config: &ActConfig,
    norm: &Normalisation,
    idx: &[Sample],
) -> Result<Batch, ActError> {
    let frames: Vec<&Frame> = idx.iter().map(|&(e, t)| &demos[e].frames[t]).collect();
    let k = config.chunk;
    let mut targets = Vec::with_capacity(idx.len() * k * 3);
    let mut first_mm = Vec::with_capacity(idx.len());
    for &(e, t) in idx {
        let acts = &demos[e].actions_m;
        first_mm.push(action_mm(acts[t]));
        for j in 0..k {
            // Past the demonstration's end the expert stopped: zero displacement.
            let a = acts.get(t + j).copied().unwrap_or([0.0; 3]);
            targets.extend(norm.action_z(action_mm(a)));
        }
    }
    let (force, tip) = norm.inputs(&frames)?;
    Ok(Batch {
        images: images(config, &frames)?,
        force,
        tip,
        targets: Tensor::from_vec(targets, (idx.len(), k, 3), &Device::Cpu)?,
        first_mm,
    })
}

/// Train an ACT policy on demonstrations recorded at `period_s`; the last tenth of the
/// demonstrations is held out. `progress` hears of every batch and epoch.
pub fn train(
    demos: &[Demo],
    period_s: f64,
    settings: &TrainSettings,
    mut progress: impl FnMut(Progress<'_>),
) -> Result<(ActModel, Vec<EpochReport>), ActError> {
    let config = &settings.config;
    config.check()?;
    check(demos, config.chunk)?;
    if settings.batch == 0 || settings.epochs == 0 {
        return Err(ActError::Data(
            "epochs and batch size must be at least 1".into(),
        ));
    }
    let held = held_out(demos.len());
    let split = demos.len() - held;
    let mut train_idx = samples(demos, 0..split);
    let held_idx = samples(demos, split..demos.len());
    if train_idx.is_empty() {
        return Err(ActError::Data(
            "the training demonstrations have no steps".into(),
        ));
    }
    let frames: Vec<&Frame> = train_idx
        .iter()
        .map(|&(e, t)| &demos[e].frames[t])
        .collect();
    let acts: Vec<[f32; 3]> = train_idx
        .iter()
        .map(|&(e, t)| action_mm(demos[e].actions_m[t]))
        .collect();
    let norm = Normalisation::of(&frames, &acts);
    let mut params = Params::new(settings.seed);
    let network = Network::new(config, &mut params)?;
    let named = params.into_vars();
    let mut opt = AdamW::new(
        named.iter().map(|(_, v)| v.clone()).collect(),
        ParamsAdamW {
            lr: settings.lr,
            weight_decay: settings.weight_decay,
            ..ParamsAdamW::default()
        },
    )?;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed ^ 0x5eed_ba7c);
    let mut reports = Vec::new();
    for epoch in 1..=settings.epochs {
        train_idx.shuffle(&mut rng);
        let (mut sum, mut sum_l1, mut sum_kl, mut n) = (0.0, 0.0, 0.0, 0usize);
        for idx in train_idx.chunks(settings.batch) {
            let b = batch(demos, config, &norm, idx)?;
            let (mu, logvar) = network.posterior(&b.force, &b.tip, &b.targets)?;
            let eps: Vec<f32> = (0..idx.len() * config.latent)
                .map(|_| StandardNormal.sample(&mut rng))
                .collect();
            let eps = Tensor::from_vec(eps, (idx.len(), config.latent), &Device::Cpu)?;
            let z = (&mu + (&logvar * 0.5)?.exp()?.mul(&eps)?)?;
            let pred = network.forward(&b.images, &b.force, &b.tip, &z)?;
            let l1 = (pred - &b.targets)?.abs()?.mean_all()?;
            // KL(N(μ, σ²) ‖ N(0, 1)), summed over the latent, averaged over the batch.
            let kl = ((logvar.exp()? + mu.sqr()? - &logvar)? - 1.0)?
                .sum(1)?
                .mean_all()?
                .affine(0.5, 0.0)?;
            let loss = (&l1 + (&kl * config.kl_weight)?)?;
            opt.backward_step(&loss)?;
            let w = idx.len() as f64;
            sum += f64::from(loss.to_scalar::<f32>()?) * w;
            sum_l1 += f64::from(l1.to_scalar::<f32>()?) * w;
            sum_kl += f64::from(kl.to_scalar::<f32>()?) * w;
            n += idx.len();
            progress(Progress::Batch);
        }
        let model = ActModel {
            config: config.clone(),
            norm: norm.clone(),
            period_s,
            network: Network::new(
                config,
                &mut Params::loaded(
                    named
                        .iter()
                        .map(|(k, v)| (k.clone(), v.as_tensor().clone()))
                        .collect(),
                ),
            )?,
            tensors: Vec::new(),
            provenance: Default::default(),
        };
        let (held_l1, held_rmse_mm) = evaluate(&model, demos, &held_idx)?;
        let report = EpochReport {
            epoch,
            train_loss: sum / n as f64,
            train_l1: sum_l1 / n as f64,
            train_kl: sum_kl / n as f64,
            held_l1,
            held_rmse_mm,
        };
        progress(Progress::Epoch(&report));
        reports.push(report);
    }
    // The trained weights, detached from the optimiser's variables.
    let mut tensors: Vec<(String, Tensor)> = named
        .iter()
        .map(|(k, v)| Ok((k.clone(), v.as_tensor().detach().copy()?)))
        .collect::<Result<_, ActError>>()?;
    tensors.sort_by(|a, b| a.0.cmp(&b.0));
    let network = Network::new(
        config,
        &mut Params::loaded(tensors.iter().cloned().collect()),
    )?;
    let model = ActModel {
        config: config.clone(),
        norm,
        period_s,
        network,
        tensors,
        provenance: Default::default(),
    };
    Ok((model, reports))
}

/// Held-out L1 (z-scored) and first-action RMSE (mm) at inference; NaN without data.
fn evaluate(model: &ActModel, demos: &[Demo], idx: &[Sample]) -> Result<(f64, f64), ActError> {
    if idx.is_empty() {
        return Ok((f64::NAN, f64::NAN));
    }
    let (mut l1, mut sq) = (0.0, 0.0);
    for chunk in idx.chunks(256) {
        let b = batch(demos, &model.config, &model.norm, chunk)?;
        let z = Tensor::zeros((chunk.len(), model.config.latent), DType::F32, &Device::Cpu)?;
        let pred = model.network.forward(&b.images, &b.force, &b.tip, &z)?;
        l1 += f64::from(
            (&pred - &b.targets)?
                .abs()?
                .mean_all()?
                .to_scalar::<f32>()?,
        ) * chunk.len() as f64;
        let first = pred.narrow(1, 0, 1)?.squeeze(1)?.to_vec2::<f32>()?;
        for (p, t) in first.iter().zip(&b.first_mm) {
            let a = model.norm.action_m(p);
            sq += (0..3)
                .map(|d| (a[d] * 1e3 - f64::from(t[d])).powi(2))
                .sum::<f64>();
        }
    }
    let n = idx.len() as f64;
    Ok((l1 / n, (sq / n).sqrt()))
}
