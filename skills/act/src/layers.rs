//! The transformer's building blocks: pre-norm encoder and decoder layers over
//! [batch, tokens, d] tensors.

use candle_core::{D, Tensor};
use candle_nn::{Linear, Module};

use crate::ActError;
use crate::params::{Init, Params};

/// A fully connected layer named `name` (`name.weight`, `name.bias`).
pub(crate) fn linear(
    p: &mut Params,
    name: &str,
    input: usize,
    output: usize,
) -> Result<Linear, ActError> {
    let w = p.get(
        &format!("{name}.weight"),
        &[output, input],
        Init::FanIn(input),
    )?;
    let b = p.get(&format!("{name}.bias"), &[output], Init::FanIn(input))?;
    Ok(Linear::new(w, Some(b)))
}

/// Layer normalisation over the last dimension, written with differentiable operations
/// (candle's fused kernel has no backward pass).
pub(crate) struct Norm {
    gain: Tensor,
    bias: Tensor,
}

impl Norm {
    pub(crate) fn new(p: &mut Params, name: &str, d: usize) -> Result<Self, ActError> {
        Ok(Norm {
            gain: p.get(&format!("{name}.weight"), &[d], Init::Ones)?,
            bias: p.get(&format!("{name}.bias"), &[d], Init::Zeros)?,
        })
    }

    pub(crate) fn forward(&self, x: &Tensor) -> Result<Tensor, ActError> {
        let mean = x.mean_keepdim(D::Minus1)?;
        let centred = x.broadcast_sub(&mean)?;
        let var = centred.sqr()?.mean_keepdim(D::Minus1)?;
        let normed = centred.broadcast_div(&(var + 1e-5)?.sqrt()?)?;
        Ok(normed
            .broadcast_mul(&self.gain)?
            .broadcast_add(&self.bias)?)
    }
}

/// Multi-head scaled dot-product attention.
pub(crate) struct Attention {
    q: Linear,
    k: Linear,
    v: Linear,
    out: Linear,
    heads: usize,
}

impl Attention {
    pub(crate) fn new(
        p: &mut Params,
        name: &str,
        d: usize,
        heads: usize,
    ) -> Result<Self, ActError> {
        Ok(Attention {
            q: linear(p, &format!("{name}.q"), d, d)?,
            k: linear(p, &format!("{name}.k"), d, d)?,
            v: linear(p, &format!("{name}.v"), d, d)?,
            out: linear(p, &format!("{name}.out"), d, d)?,
            heads,
        })
    }

    /// Queries from `x` [b, n, d] attend to `memory` [b, m, d].
    pub(crate) fn forward(&self, x: &Tensor, memory: &Tensor) -> Result<Tensor, ActError> {
        let (b, n, d) = x.dims3()?;
        let m = memory.dim(1)?;
        let dh = d / self.heads;
        let split = |t: Tensor, len: usize| -> Result<Tensor, ActError> {
            Ok(t.reshape((b, len, self.heads, dh))?
                .transpose(1, 2)?
                .contiguous()?)
        };
        let q = split(self.q.forward(x)?, n)?;
        let k = split(self.k.forward(memory)?, m)?;
        let v = split(self.v.forward(memory)?, m)?;
        let scores = (q.matmul(&k.t()?.contiguous()?)? / (dh as f64).sqrt())?;
        let weights = candle_nn::ops::softmax(&scores, D::Minus1)?;
        let mixed = weights
            .matmul(&v)?
            .transpose(1, 2)?
            .contiguous()?
            .reshape((b, n, d))?;
        Ok(self.out.forward(&mixed)?)
    }
}

/// Two linear layers with a ReLU between.
pub(crate) struct FeedForward {
    up: Linear,
    down: Linear,
}

impl FeedForward {
    pub(crate) fn new(
        p: &mut Params,
        name: &str,
        d: usize,
        hidden: usize,
    ) -> Result<Self, ActError> {
        Ok(FeedForward {
            up: linear(p, &format!("{name}.up"), d, hidden)?,
            down: linear(p, &format!("{name}.down"), hidden, d)?,
        })
    }

    pub(crate) fn forward(&self, x: &Tensor) -> Result<Tensor, ActError> {
        Ok(self.down.forward(&self.up.forward(x)?.relu()?)?)
    }
}

/// Self-attention then feed-forward, each around a residual with its input normalised.
pub(crate) struct EncoderLayer {
    norm1: Norm,
    attn: Attention,
    norm2: Norm,
    ff: FeedForward,
}

impl EncoderLayer {
    pub(crate) fn new(
        p: &mut Params,
        name: &str,
        d: usize,
        heads: usize,
        hidden: usize,
    ) -> Result<Self, ActError> {
        Ok(EncoderLayer {
            norm1: Norm::new(p, &format!("{name}.norm1"), d)?,
            attn: Attention::new(p, &format!("{name}.attn"), d, heads)?,
            norm2: Norm::new(p, &format!("{name}.norm2"), d)?,
            ff: FeedForward::new(p, &format!("{name}.ff"), d, hidden)?,
        })
    }

    pub(crate) fn forward(&self, x: &Tensor) -> Result<Tensor, ActError> {
        let h = self.norm1.forward(x)?;
        let x = (x + self.attn.forward(&h, &h)?)?;
        let h = self.norm2.forward(&x)?;
        Ok((&x + self.ff.forward(&h)?)?)
    }
}

/// Self-attention among the action queries, cross-attention to the encoded
/// observation, then feed-forward (DETR's decoder, pre-norm).
pub(crate) struct DecoderLayer {
    norm1: Norm,
    self_attn: Attention,
    norm2: Norm,
    cross: Attention,
    norm3: Norm,
    ff: FeedForward,
}

impl DecoderLayer {
    pub(crate) fn new(
        p: &mut Params,
        name: &str,
        d: usize,
        heads: usize,
        hidden: usize,
    ) -> Result<Self, ActError> {
        Ok(DecoderLayer {
            norm1: Norm::new(p, &format!("{name}.norm1"), d)?,
            self_attn: Attention::new(p, &format!("{name}.self_attn"), d, heads)?,
            norm2: Norm::new(p, &format!("{name}.norm2"), d)?,
            cross: Attention::new(p, &format!("{name}.cross"), d, heads)?,
            norm3: Norm::new(p, &format!("{name}.norm3"), d)?,
            ff: FeedForward::new(p, &format!("{name}.ff"), d, hidden)?,
        })
    }

    pub(crate) fn forward(&self, x: &Tensor, memory: &Tensor) -> Result<Tensor, ActError> {
        let h = self.norm1.forward(x)?;
        let x = (x + self.self_attn.forward(&h, &h)?)?;
        let h = self.norm2.forward(&x)?;
        let x = (&x + self.cross.forward(&h, memory)?)?;
        let h = self.norm3.forward(&x)?;
        Ok((&x + self.ff.forward(&h)?)?)
    }
}
