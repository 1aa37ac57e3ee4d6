//! Where a network's tensors come from: drawn from a seed (a new model, every weight a
//! trainable variable) or read from a file (a trained one). Candle's own initialisers draw
//! from an unseeded generator on the CPU; drawing here keeps a training run reproducible.

use std::collections::HashMap;

use candle_core::{DType, Device, Tensor, Var};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::ActError;

/// How a new tensor is filled.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Init {
    /// All zeros (biases).
    Zeros,
    /// All ones (layer-norm gains).
    Ones,
    /// Uniform in ±1/√fan_in (PyTorch's default for linear and convolution layers).
    FanIn(usize),
    /// Normal with this standard deviation (embeddings).
    Normal(f64),
}

/// A source of named tensors.
pub(crate) struct Params {
    source: Source,
    device: Device,
}

enum Source {
    New {
        // Boxed: the generator's state is large beside a map's handle.
        rng: Box<ChaCha8Rng>,
        vars: Vec<(String, Var)>,
    },
    Loaded(HashMap<String, Tensor>),
}

impl Params {
    /// New trainable tensors, drawn from `seed`.
    pub(crate) fn new(seed: u64) -> Self {
        Params {
            source: Source::New {
                rng: Box::new(ChaCha8Rng::seed_from_u64(seed)),
                vars: Vec::new(),
            },
            device: Device::Cpu,
        }
    }

    /// Tensors read from a file.
    pub(crate) fn loaded(tensors: HashMap<String, Tensor>) -> Self {
        Params {
            source: Source::Loaded(tensors),
            device: Device::Cpu,
        }
    }

    /// The tensor `name` of `shape`: drawn with `init`, or the loaded one (checked).
    pub(crate) fn get(
        &mut self,
        name: &str,
        shape: &[usize],
        init: Init,
    ) -> Result<Tensor, ActError> {
        match &mut self.source {
            Source::New { rng, vars } => {
                let n: usize = shape.iter().product();
                let values: Vec<f32> = match init {
                    Init::Zeros => vec![0.0; n],
                    Init::Ones => vec![1.0; n],
                    Init::FanIn(fan) => {
                        let b = 1.0 / (fan.max(1) as f64).sqrt();
                        (0..n).map(|_| rng.random_range(-b..b) as f32).collect()
                    }
                    Init::Normal(std) => {
                        let d = Normal::new(0.0, std)
                            .map_err(|e| ActError::Config(format!("{name}: {e}")))?;
                        (0..n).map(|_| d.sample(&mut **rng) as f32).collect()
                    }
                };
                let var = Var::from_tensor(&Tensor::from_vec(values, shape, &self.device)?)?;
                let t = var.as_tensor().clone();
                vars.push((name.to_string(), var));
                Ok(t)
            }
            Source::Loaded(map) => {
                let t = map
                    .remove(name)
                    .ok_or_else(|| ActError::Format(format!("no tensor `{name}`")))?;
                if t.dims() != shape || t.dtype() != DType::F32 {
                    return Err(ActError::Format(format!(
                        "`{name}` is {:?} {:?}, expected F32 {shape:?}",
                        t.dtype(),
                        t.dims()
                    )));
                }
                Ok(t)
            }
        }
    }

    /// The trainable variables drawn so far (none for a loaded model).
    pub(crate) fn into_vars(self) -> Vec<(String, Var)> {
        match self.source {
            Source::New { vars, .. } => vars,
            Source::Loaded(_) => Vec::new(),
        }
    }

    /// Tensors of a file that the network did not use (a file of another shape).
    pub(crate) fn leftover(&self) -> Vec<String> {
        match &self.source {
            Source::New { .. } => Vec::new(),
            Source::Loaded(map) => {
                let mut names: Vec<String> = map.keys().cloned().collect();
                names.sort();
                names
            }
        }
    }
}
