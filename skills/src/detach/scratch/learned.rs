//! The learned scratch policy: ridge regression from features to a whole action chunk.
//!
//! Given demonstrations, each step t gives a pair (φ(o_t), [a_t, …, a_{t+C−1}]) — the
//! features of its observation and the next C commanded displacements (zero past the end
//! of the demonstration: the expert stopped). Features are standardised over the data
//! (mean 0, standard deviation 1; the bias stays 1), and the weights minimise
//! ‖ΦW − Y‖² + λ·n·‖W‖², solved in closed form by Cholesky: (ΦᵀΦ + λ·n·I)·W = ΦᵀY.
//!
//! This stands in for the paper's Action Chunking Transformer. It keeps what the paper's
//! comparison turns on — observation → chunk of C future displacements, trained only on
//! the demonstrations of one expert, executed with temporal ensembling — and it trains in
//! milliseconds on two CPU cores and runs in microseconds, where a transformer would need
//! a tensor library the default build does not carry. Its limit is the feature set:
//! whatever the features cannot express, the model cannot imitate.
//!
//! Files are safetensors: `weights` (F × 3C, f64), `mean` and `scale` (F), and metadata
//! `feature_set`, `chunk`, `period_s` and free-form provenance.

use std::collections::HashMap;
use std::path::Path;

use hal::Vec3;
use nalgebra::{DMatrix, DVector};
use safetensors::{Dtype, SafeTensors, tensor::TensorView};
use thiserror::Error;

use super::{Episode, FEATURE_SET, FEATURES, Observation, features};

/// Why a model cannot be trained, read or written.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// Reading or writing the file failed.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// The bytes are not a model of this kind.
    #[error("not a scratch-policy model: {0}")]
    Format(String),
    /// The demonstrations cannot train a model.
    #[error("cannot train: {0}")]
    Data(String),
}

/// How well a fit did.
#[derive(Clone, Debug, PartialEq)]
pub struct FitReport {
    /// Training pairs.
    pub samples: usize,
    /// Root-mean-square error of the first action over the training pairs, mm.
    pub train_rmse_mm: f64,
    /// The same over held-out episodes (the last tenth, at least one), mm; NaN with
    /// fewer than two episodes.
    pub held_out_rmse_mm: f64,
}

/// A trained chunk policy.
#[derive(Clone, Debug, PartialEq)]
pub struct ChunkModel {
    chunk: usize,
    period_s: f64,
    mean: DVector<f64>,
    scale: DVector<f64>,
    weights: DMatrix<f64>,
    metadata: HashMap<String, String>,
}

type Pairs = (Vec<[f64; FEATURES]>, Vec<Vec<f64>>);

fn pairs(episodes: &[Episode], chunk: usize) -> Result<Pairs, ModelError> {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for (e, ep) in episodes.iter().enumerate() {
        if let Some(t) = ep
            .steps
            .iter()
            .position(|s| s.action.iter().any(|v| !v.is_finite()))
        {
            return Err(ModelError::Data(format!(
                "episode {e}, step {t}: the action is not finite"
            )));
        }
        for (t, step) in ep.steps.iter().enumerate() {
            let obs = step
                .observation()
                .map_err(|why| ModelError::Data(format!("episode {e}, step {t}: {why}")))?;
            x.push(features(&obs));
            let mut target = vec![0.0; 3 * chunk];
            for (j, s) in ep.steps[t..].iter().take(chunk).enumerate() {
                target[3 * j..3 * j + 3].copy_from_slice(&s.action);
            }
            y.push(target);
        }
    }
    Ok((x, y))
}

impl ChunkModel {
    /// Fit to demonstrations with chunk size `chunk` and ridge weight `ridge` (λ ≥ 0).
    pub fn fit(
        episodes: &[Episode],
        chunk: usize,
        ridge: f64,
    ) -> Result<(Self, FitReport), ModelError> {
        if chunk == 0 {
            return Err(ModelError::Data("the chunk size must be at least 1".into()));
        }
        if !(ridge.is_finite() && ridge >= 0.0) {
            return Err(ModelError::Data(format!(
                "the ridge weight must be finite and ≥ 0, got {ridge}"
            )));
        }
        let period_s = episodes
            .first()
            .map(|e| e.period_s)
            .ok_or_else(|| ModelError::Data("no demonstrations".into()))?;
        if let Some(e) = episodes.iter().find(|e| e.period_s != period_s) {
            return Err(ModelError::Data(format!(
                "episodes mix policy steps of {period_s} s and {} s",
                e.period_s
            )));
        }
        let held = if episodes.len() >= 2 {
            (episodes.len() / 10).max(1)
        } else {
            0
        };
        let (train, test) = episodes.split_at(episodes.len() - held);
        let (x, y) = pairs(train, chunk)?;
        let n = x.len();
        if n < FEATURES {
            return Err(ModelError::Data(format!(
                "{n} steps of demonstration, at least {FEATURES} needed"
            )));
        }
        let mut mean = DVector::zeros(FEATURES);
        let mut scale = DVector::from_element(FEATURES, 1.0);
        for j in 1..FEATURES {
            let m = x.iter().map(|r| r[j]).sum::<f64>() / n as f64;
            let var = x.iter().map(|r| (r[j] - m).powi(2)).sum::<f64>() / n as f64;
            mean[j] = m;
            // A constant feature carries nothing; leave it at zero instead of dividing by 0.
            scale[j] = if var > 1e-18 {
                var.sqrt()
            } else {
                f64::INFINITY
            };
        }
        let phi = DMatrix::from_fn(n, FEATURES, |i, j| (x[i][j] - mean[j]) / scale[j]);
        let targets = DMatrix::from_fn(n, 3 * chunk, |i, j| y[i][j]);
        let mut gram = phi.transpose() * &phi;
        for j in 0..FEATURES {
            gram[(j, j)] += ridge * n as f64 + 1e-12;
        }
        let weights = gram
            .cholesky()
            .ok_or_else(|| ModelError::Data("the normal equations are singular".into()))?
            .solve(&(phi.transpose() * targets));
        let mut metadata = HashMap::new();
        metadata.insert("ridge".into(), ridge.to_string());
        metadata.insert("episodes".into(), train.len().to_string());
        let model = ChunkModel {
            chunk,
            period_s,
            mean,
            scale,
            weights,
            metadata,
        };
        let rmse = |eps: &[Episode]| -> Result<f64, ModelError> {
            let (x, y) = pairs(eps, chunk)?;
            if x.is_empty() {
                return Ok(f64::NAN);
            }
            let sum: f64 = x
                .iter()
                .zip(&y)
                .map(|(f, t)| {
                    let a = model.predict_features(f)[0];
                    (a - Vec3::new(t[0], t[1], t[2])).norm_squared()
                })
                .sum();
            Ok((sum / x.len() as f64).sqrt() * 1e3)
        };
        let report = FitReport {
            samples: n,
            train_rmse_mm: rmse(train)?,
            held_out_rmse_mm: rmse(test)?,
        };
        Ok((model, report))
    }

    /// Actions per chunk.
    pub fn chunk(&self) -> usize {
        self.chunk
    }

    /// The policy step the demonstrations were recorded at, s.
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// Free-form provenance stored with the model.
    pub fn metadata(&self) -> &HashMap<String, String> {
        &self.metadata
    }

    /// Add provenance (e.g. the command and seed that made the demonstrations).
    pub fn set_metadata(&mut self, key: &str, value: &str) {
        self.metadata.insert(key.into(), value.into());
    }

    fn predict_features(&self, f: &[f64; FEATURES]) -> Vec<Vec3> {
        let mut out = vec![Vec3::zeros(); self.chunk];
        for (j, fj) in f.iter().enumerate() {
            let z = (fj - self.mean[j]) / self.scale[j];
            if z == 0.0 {
                continue;
            }
            for (k, a) in out.iter_mut().enumerate() {
                for d in 0..3 {
                    a[d] += z * self.weights[(j, 3 * k + d)];
                }
            }
        }
        out
    }

    /// The chunk of C displacements for an observation, tip frame, m.
    pub fn predict(&self, obs: &Observation) -> Vec<Vec3> {
        self.predict_features(&features(obs))
    }

    /// The model as safetensors bytes.
    pub fn to_bytes(&self) -> Result<Vec<u8>, ModelError> {
        let bytes = |v: &[f64]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
        // Row-major F × 3C, as safetensors stores tensors.
        let w: Vec<f64> = (0..FEATURES)
            .flat_map(|i| (0..3 * self.chunk).map(move |j| (i, j)))
            .map(|(i, j)| self.weights[(i, j)])
            .collect();
        let (wb, mb, sb) = (
            bytes(&w),
            bytes(self.mean.as_slice()),
            bytes(self.scale.as_slice()),
        );
        let view = |shape: Vec<usize>, data| {
            TensorView::new(Dtype::F64, shape, data).map_err(|e| ModelError::Format(e.to_string()))
        };
        let tensors = vec![
            ("weights", view(vec![FEATURES, 3 * self.chunk], &wb)?),
            ("mean", view(vec![FEATURES], &mb)?),
            ("scale", view(vec![FEATURES], &sb)?),
        ];
        let mut meta = self.metadata.clone();
        meta.insert("feature_set".into(), FEATURE_SET.into());
        meta.insert("chunk".into(), self.chunk.to_string());
        meta.insert("period_s".into(), self.period_s.to_string());
        safetensors::serialize(tensors, Some(meta)).map_err(|e| ModelError::Format(e.to_string()))
    }

    /// A model from safetensors bytes, checked for this feature set and shape.
    pub fn from_bytes(data: &[u8]) -> Result<Self, ModelError> {
        let fmt = |m: String| ModelError::Format(m);
        let (_, header) = SafeTensors::read_metadata(data).map_err(|e| fmt(e.to_string()))?;
        let meta = header.metadata().clone().unwrap_or_default();
        let get = |k: &str| {
            meta.get(k)
                .cloned()
                .ok_or_else(|| fmt(format!("no `{k}` in its metadata")))
        };
        let set = get("feature_set")?;
        if set != FEATURE_SET {
            return Err(fmt(format!(
                "made for features `{set}`, this build computes `{FEATURE_SET}`"
            )));
        }
        let chunk: usize = get("chunk")?
            .parse()
            .map_err(|e| fmt(format!("chunk: {e}")))?;
        let period_s: f64 = get("period_s")?
            .parse()
            .map_err(|e| fmt(format!("period_s: {e}")))?;
        if chunk == 0 || chunk > 1000 || !(period_s.is_finite() && period_s > 0.0) {
            return Err(fmt(format!("chunk {chunk}, period {period_s} s")));
        }
        let tensors = SafeTensors::deserialize(data).map_err(|e| fmt(e.to_string()))?;
        let read = |name: &str, shape: &[usize]| -> Result<Vec<f64>, ModelError> {
            let t = tensors
                .tensor(name)
                .map_err(|e| fmt(format!("{name}: {e}")))?;
            if t.dtype() != Dtype::F64 || t.shape() != shape {
                return Err(fmt(format!(
                    "{name} is {:?} {:?}, expected F64 {shape:?}",
                    t.dtype(),
                    t.shape()
                )));
            }
            let v: Vec<f64> = t
                .data()
                .chunks_exact(8)
                .map(|b| f64::from_le_bytes(b.try_into().unwrap_or([0; 8])))
                .collect();
            if v.iter().any(|x| x.is_nan()) {
                return Err(fmt(format!("{name} holds NaN")));
            }
            Ok(v)
        };
        let w = read("weights", &[FEATURES, 3 * chunk])?;
        let mean = read("mean", &[FEATURES])?;
        let scale = read("scale", &[FEATURES])?;
        if scale.iter().any(|s| *s <= 0.0) {
            return Err(fmt("a feature scale is not positive".into()));
        }
        let mut metadata = meta;
        for k in ["feature_set", "chunk", "period_s"] {
            metadata.remove(k);
        }
        Ok(ChunkModel {
            chunk,
            period_s,
            mean: DVector::from_vec(mean),
            scale: DVector::from_vec(scale),
            weights: DMatrix::from_row_slice(FEATURES, 3 * chunk, &w),
            metadata,
        })
    }

    /// Write the model to a safetensors file.
    pub fn save(&self, path: &Path) -> Result<(), ModelError> {
        std::fs::write(path, self.to_bytes()?).map_err(|e| ModelError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    }

    /// Read a model from a safetensors file.
    pub fn load(path: &Path) -> Result<Self, ModelError> {
        let data = std::fs::read(path).map_err(|e| ModelError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_bytes(&data).map_err(|e| ModelError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::{DemoStep, Observation};
    use super::*;
    use hal::Mask;

    /// Episodes of a regulator: Δz = 0.1 mm·(2 − F_z), Δx = 0.2 mm while x < 10 mm.
    fn demos(n: usize) -> Vec<Episode> {
        (0..n)
            .map(|e| {
                let mut steps = Vec::new();
                for t in 0..80 {
                    let x = 0.25e-3 * t as f64;
                    let fz = 0.5 + 3.0 * ((t * 7 + e * 13) % 11) as f64 / 10.0;
                    let obs = Observation {
                        t: 0.05 * t as f64,
                        force: Vec3::new(-0.3, 0.0, fz),
                        tip: Vec3::new(x, 0.0, 0.001),
                        tape: Mask::new(8, 6),
                        fingertip: Mask::new(8, 6),
                    };
                    let dx = if x < 0.01 { 2e-4 } else { 0.0 };
                    steps.push(DemoStep::new(&obs, Vec3::new(dx, 0.0, 1e-4 * (2.0 - fz))));
                }
                Episode {
                    scenario: "test".into(),
                    seed: e as u64,
                    expert: "expert_ff".into(),
                    period_s: 0.05,
                    erl_mm: 10.0,
                    steps,
                }
            })
            .collect()
    }

    #[test]
    fn a_fit_imitates_a_force_regulator_and_survives_a_safetensors_round_trip() {
        let (model, report) = ChunkModel::fit(&demos(10), 4, 1e-6).unwrap();
        assert_eq!(report.samples, 9 * 80);
        assert!(report.train_rmse_mm < 0.05, "{report:?}");
        assert!(report.held_out_rmse_mm < 0.05, "{report:?}");
        let obs = |fz: f64, x: f64| Observation {
            t: 0.0,
            force: Vec3::new(-0.3, 0.0, fz),
            tip: Vec3::new(x, 0.0, 0.001),
            tape: Mask::new(8, 6),
            fingertip: Mask::new(8, 6),
        };
        // Light: press in; heavy: back off; past the stroke: stop moving along.
        assert!(model.predict(&obs(1.0, 0.002))[0].z > 0.5e-4);
        assert!(model.predict(&obs(3.0, 0.002))[0].z < -0.5e-4);
        assert!(model.predict(&obs(2.0, 0.004))[0].x > 1.5e-4);
        assert!(model.predict(&obs(2.0, 0.016))[0].x.abs() < 0.5e-4);
        let back = ChunkModel::from_bytes(&model.to_bytes().unwrap()).unwrap();
        assert_eq!(
            back.predict(&obs(1.3, 0.003)),
            model.predict(&obs(1.3, 0.003))
        );
        assert_eq!(back.chunk(), 4);
    }

    #[test]
    fn bad_models_and_bad_data_are_refused_with_the_reason() {
        assert!(matches!(
            ChunkModel::from_bytes(b"not a model"),
            Err(ModelError::Format(_))
        ));
        let (model, _) = ChunkModel::fit(&demos(2), 2, 1e-3).unwrap();
        let mut bytes = model.to_bytes().unwrap();
        let at = bytes
            .windows(FEATURE_SET.len())
            .position(|w| w == FEATURE_SET.as_bytes())
            .unwrap();
        *bytes.get_mut(at + FEATURE_SET.len() - 1).unwrap() = b'0';
        let err = ChunkModel::from_bytes(&bytes).unwrap_err().to_string();
        assert!(err.contains("tid-rbf-0"), "{err}");
        assert!(ChunkModel::fit(&[], 4, 1e-3).is_err());
        assert!(ChunkModel::fit(&demos(2), 0, 1e-3).is_err());
        let mut nan = demos(2);
        nan[0].steps[3].action[1] = f64::NAN;
        let err = ChunkModel::fit(&nan, 2, 1e-3).unwrap_err().to_string();
        assert!(err.contains("episode 0, step 3"), "{err}");
        let missing = ChunkModel::load(Path::new("/nonexistent/model.safetensors"));
        assert!(
            missing
                .unwrap_err()
                .to_string()
                .contains("/nonexistent/model.safetensors")
        );
    }
}
