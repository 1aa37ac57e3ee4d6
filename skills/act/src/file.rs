//! ACT model files: safetensors, the tensors as F32 and, in the header's metadata, the
//! JSON configuration, the normalisation, the policy step and the provenance (data files,
//! command, seed, losses), so that one file says what it is and where it came from and
//! any safetensors reader shows it.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use candle_core::{Device, Tensor};
use safetensors::{Dtype, SafeTensors, tensor::TensorView};

use crate::model::{ActModel, Normalisation};
use crate::network::Network;
use crate::params::Params;
use crate::{ActConfig, ActError};

/// The value of the `format` metadata key of this build's files.
pub const FORMAT: &str = "redress-act-1";

fn fmt<E: std::fmt::Display>(e: E) -> ActError {
    ActError::Format(e.to_string())
}

impl ActModel {
    /// The model as safetensors bytes.
    pub fn to_bytes(&self) -> Result<Vec<u8>, ActError> {
        let mut raw = Vec::with_capacity(self.tensors.len());
        for (name, t) in &self.tensors {
            let v = t.flatten_all()?.to_vec1::<f32>()?;
            let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
            raw.push((name.clone(), t.dims().to_vec(), bytes));
        }
        let views = raw
            .iter()
            .map(|(n, shape, b)| {
                Ok((
                    n.as_str(),
                    TensorView::new(Dtype::F32, shape.clone(), b).map_err(fmt)?,
                ))
            })
            .collect::<Result<Vec<_>, ActError>>()?;
        let meta = HashMap::from([
            ("format".to_string(), FORMAT.to_string()),
            (
                "config".to_string(),
                serde_json::to_string(&self.config).map_err(fmt)?,
            ),
            (
                "normalisation".to_string(),
                serde_json::to_string(&self.norm).map_err(fmt)?,
            ),
            ("period_s".to_string(), self.period_s.to_string()),
            (
                "provenance".to_string(),
                serde_json::to_string(&self.provenance).map_err(fmt)?,
            ),
        ]);
        safetensors::serialize(views, Some(meta)).map_err(fmt)
    }

    /// A model from safetensors bytes, checked against its configuration.
    pub fn from_bytes(data: &[u8]) -> Result<Self, ActError> {
        let (_, header) = SafeTensors::read_metadata(data).map_err(fmt)?;
        let meta = header.metadata().clone().unwrap_or_default();
        let get = |k: &str| {
            meta.get(k)
                .ok_or_else(|| ActError::Format(format!("no `{k}` in its metadata")))
        };
        let format = get("format")?;
        if format != FORMAT {
            return Err(ActError::Format(format!(
                "format `{format}`, this build reads `{FORMAT}`"
            )));
        }
        let config: ActConfig = serde_json::from_str(get("config")?)
            .map_err(|e| ActError::Format(format!("config: {e}")))?;
        config.check()?;
        let norm: Normalisation = serde_json::from_str(get("normalisation")?)
            .map_err(|e| ActError::Format(format!("normalisation: {e}")))?;
        norm.check()?;
        let period_s: f64 = get("period_s")?
            .parse()
            .map_err(|e| ActError::Format(format!("period_s: {e}")))?;
        if !(period_s.is_finite() && period_s > 0.0) {
            return Err(ActError::Format(format!("period_s {period_s}")));
        }
        let provenance: BTreeMap<String, String> = serde_json::from_str(get("provenance")?)
            .map_err(|e| ActError::Format(format!("provenance: {e}")))?;
        let st = SafeTensors::deserialize(data).map_err(fmt)?;
        let mut map = HashMap::new();
        let mut tensors = Vec::new();
        for (name, view) in st.tensors() {
            if view.dtype() != Dtype::F32 {
                return Err(ActError::Format(format!(
                    "`{name}` is {:?}, not F32",
                    view.dtype()
                )));
            }
            let v: Vec<f32> = view
                .data()
                .chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect();
            if v.iter().any(|x| !x.is_finite()) {
                return Err(ActError::Format(format!(
                    "`{name}` holds a non-finite value"
                )));
            }
            let t = Tensor::from_vec(v, view.shape(), &Device::Cpu)?;
            map.insert(name.clone(), t.clone());
            tensors.push((name, t));
        }
        tensors.sort_by(|a, b| a.0.cmp(&b.0));
        let mut params = Params::loaded(map);
        let network = Network::new(&config, &mut params)?;
        let extra = params.leftover();
        if !extra.is_empty() {
            return Err(ActError::Format(format!(
                "tensors the configuration has no place for: {}",
                extra.join(", ")
            )));
        }
        Ok(ActModel {
            config,
            norm,
            period_s,
            network,
            tensors,
            provenance,
        })
    }

    /// Write the model to a safetensors file.
    pub fn save(&self, path: &Path) -> Result<(), ActError> {
        std::fs::write(path, self.to_bytes()?).map_err(|e| ActError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    }

    /// Read a model from a safetensors file.
    pub fn load(path: &Path) -> Result<Self, ActError> {
        let io = |message: String| ActError::Io {
            path: path.display().to_string(),
            message,
        };
        let data = std::fs::read(path).map_err(|e| io(e.to_string()))?;
        Self::from_bytes(&data).map_err(|e| io(e.to_string()))
    }

    /// Whether safetensors bytes are an ACT model (their metadata names this format).
    pub fn is_act(data: &[u8]) -> bool {
        SafeTensors::read_metadata(data)
            .ok()
            .and_then(|(_, h)| h.metadata().as_ref().and_then(|m| m.get("format").cloned()))
            .is_some_and(|f| f == FORMAT)
    }
}
