//! A trained ACT policy: its configuration, the normalisation of its inputs and outputs,
//! its network, and where it came from.

use std::collections::BTreeMap;

use candle_core::{Device, Tensor};
use serde::{Deserialize, Serialize};

use crate::network::Network;
use crate::{ActConfig, ActError, Frame};

/// Per-axis mean and standard deviation of the inputs and of the actions (force N, tip
/// and actions mm), from the training data; the network sees and predicts z-scores.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Normalisation {
    /// Force mean, N.
    pub force_mean: [f32; 3],
    /// Force standard deviation, N.
    pub force_std: [f32; 3],
    /// Tip displacement mean, mm.
    pub tip_mean: [f32; 3],
    /// Tip displacement standard deviation, mm.
    pub tip_std: [f32; 3],
    /// Action mean, mm.
    pub action_mean: [f32; 3],
    /// Action standard deviation, mm.
    pub action_std: [f32; 3],
}

/// Smallest standard deviation used: an axis that never moved in the data scales by this.
const MIN_STD: f32 = 1e-3;

fn mean_std(rows: impl Iterator<Item = [f32; 3]> + Clone) -> ([f32; 3], [f32; 3]) {
    let n = rows.clone().count().max(1) as f64;
    let mut mean = [0f64; 3];
    for r in rows.clone() {
        for d in 0..3 {
            mean[d] += f64::from(r[d]) / n;
        }
    }
    let mut var = [0f64; 3];
    for r in rows {
        for d in 0..3 {
            var[d] += (f64::from(r[d]) - mean[d]).powi(2) / n;
        }
    }
    (
        mean.map(|m| m as f32),
        var.map(|v| (v.sqrt() as f32).max(MIN_STD)),
    )
}

impl Normalisation {
    /// Statistics of frames and their actions (mm).
    pub fn of(frames: &[&Frame], actions_mm: &[[f32; 3]]) -> Self {
        let (force_mean, force_std) = mean_std(frames.iter().map(|f| f.force));
        let (tip_mean, tip_std) = mean_std(frames.iter().map(|f| f.tip_mm));
        let (action_mean, action_std) = mean_std(actions_mm.iter().copied());
        Normalisation {
            force_mean,
            force_std,
            tip_mean,
            tip_std,
            action_mean,
            action_std,
        }
    }

    fn z(v: [f32; 3], mean: [f32; 3], std: [f32; 3]) -> [f32; 3] {
        [0, 1, 2].map(|d| (v[d] - mean[d]) / std[d])
    }

    /// Force and tip of frames as normalised [b, 3] tensors.
    pub(crate) fn inputs(&self, frames: &[&Frame]) -> Result<(Tensor, Tensor), ActError> {
        let b = frames.len();
        let force: Vec<f32> = frames
            .iter()
            .flat_map(|f| Self::z(f.force, self.force_mean, self.force_std))
            .collect();
        let tip: Vec<f32> = frames
            .iter()
            .flat_map(|f| Self::z(f.tip_mm, self.tip_mean, self.tip_std))
            .collect();
        Ok((
            Tensor::from_vec(force, (b, 3), &Device::Cpu)?,
            Tensor::from_vec(tip, (b, 3), &Device::Cpu)?,
        ))
    }

    /// An action (mm) as a z-score.
    pub(crate) fn action_z(&self, a: [f32; 3]) -> [f32; 3] {
        Self::z(a, self.action_mean, self.action_std)
    }

    /// A z-scored action back in metres.
    pub(crate) fn action_m(&self, z: &[f32]) -> [f64; 3] {
        [0, 1, 2].map(|d| f64::from(z[d] * self.action_std[d] + self.action_mean[d]) * 1e-3)
    }

    pub(crate) fn check(&self) -> Result<(), ActError> {
        let all = [
            self.force_mean,
            self.force_std,
            self.tip_mean,
            self.tip_std,
            self.action_mean,
            self.action_std,
        ];
        let positive = [self.force_std, self.tip_std, self.action_std];
        if all.iter().flatten().any(|v| !v.is_finite())
            || positive.iter().flatten().any(|v| *v <= 0.0)
        {
            return Err(ActError::Format(
                "the normalisation holds a non-finite value or a scale ≤ 0".into(),
            ));
        }
        Ok(())
    }
}

/// A trained ACT policy.
pub struct ActModel {
    pub(crate) config: ActConfig,
    pub(crate) norm: Normalisation,
    pub(crate) period_s: f64,
    pub(crate) network: Network,
    /// Every tensor by name, for writing the file.
    pub(crate) tensors: Vec<(String, Tensor)>,
    pub(crate) provenance: BTreeMap<String, String>,
}

impl std::fmt::Debug for ActModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ActModel")
            .field("config", &self.config)
            .field("period_s", &self.period_s)
            .field("tensors", &self.tensors.len())
            .field("provenance", &self.provenance)
            .finish()
    }
}

/// Frames as a [b, 2, h, w] image tensor.
pub(crate) fn images(config: &ActConfig, frames: &[&Frame]) -> Result<Tensor, ActError> {
    let (h, w) = (config.image_h, config.image_w);
    let mut flat = Vec::with_capacity(frames.len() * 2 * h * w);
    for f in frames {
        if f.image.len() != 2 * h * w {
            return Err(ActError::Data(format!(
                "a frame of {} values, the model takes 2×{h}×{w}",
                f.image.len()
            )));
        }
        flat.extend_from_slice(&f.image);
    }
    Ok(Tensor::from_vec(
        flat,
        (frames.len(), 2, h, w),
        &Device::Cpu,
    )?)
}

impl ActModel {
    /// Its configuration.
    pub fn config(&self) -> &ActConfig {
        &self.config
    }

    /// Actions per chunk, k.
    pub fn chunk(&self) -> usize {
        self.config.chunk
    }

    /// The policy step its demonstrations were recorded at, s.
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// The pooled image size frames must have, (width, height).
    pub fn image_size(&self) -> (usize, usize) {
        (self.config.image_w, self.config.image_h)
    }

    /// Where it came from: data files, command, seed, losses.
    pub fn provenance(&self) -> &BTreeMap<String, String> {
        &self.provenance
    }

    /// Add provenance.
    pub fn set_provenance(&mut self, key: &str, value: &str) {
        self.provenance.insert(key.into(), value.into());
    }

    /// Predicted chunks for frames, z-scored [b, k, 3], with the latent at the prior's
    /// mean (z = 0), as ACT runs at inference.
    pub(crate) fn forward_z(&self, frames: &[&Frame]) -> Result<Tensor, ActError> {
        let (force, tip) = self.norm.inputs(frames)?;
        let z = Tensor::zeros(
            (frames.len(), self.config.latent),
            candle_core::DType::F32,
            &Device::Cpu,
        )?;
        self.network
            .forward(&images(&self.config, frames)?, &force, &tip, &z)
    }

    /// The chunk of k displacements (tip frame, m) for one frame.
    pub fn predict(&self, frame: &Frame) -> Result<Vec<[f64; 3]>, ActError> {
        let out = self.forward_z(&[frame])?.squeeze(0)?.to_vec2::<f32>()?;
        Ok(out.iter().map(|a| self.norm.action_m(a)).collect())
    }
}
