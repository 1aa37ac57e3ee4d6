//! The ACT network (Zhao et al., 2023), scaled to two mask channels and two 3-vectors.
//!
//! - Backbone: two 3×3 stride-2 convolutions with ReLU over the pooled tape and fingertip
//!   masks, each cell of the output grid projected to a d-wide token with a learned
//!   position embedding (ACT's ResNet-18 features, in miniature).
//! - Observation encoder: transformer layers over [latent, force, tip, image tokens].
//! - Action decoder: k learned queries attend to each other and to the encoded
//!   observation; a linear head turns each into a displacement.
//! - CVAE encoder (training only): transformer layers over [CLS, force, tip, the k
//!   demonstrated actions]; the CLS output gives the mean and log-variance of z. At
//!   inference z = 0, the prior's mean, as in ACT.

use candle_core::{D, Tensor};
use candle_nn::{Conv2d, Conv2dConfig, Linear, Module};

use crate::layers::{DecoderLayer, EncoderLayer, Norm, linear};
use crate::params::{Init, Params};
use crate::{ActConfig, ActError};

/// Standard deviation of embedding initialisations.
const EMBED_STD: f64 = 0.02;

/// The network's modules.
pub(crate) struct Network {
    config: ActConfig,
    conv1: Conv2d,
    conv2: Conv2d,
    image_proj: Linear,
    image_pos: Tensor,
    force_in: Linear,
    tip_in: Linear,
    latent_in: Linear,
    state_pos: Tensor,
    encoder: Vec<EncoderLayer>,
    encoder_norm: Norm,
    queries: Tensor,
    decoder: Vec<DecoderLayer>,
    decoder_norm: Norm,
    head: Linear,
    vae_cls: Tensor,
    vae_force: Linear,
    vae_tip: Linear,
    vae_action: Linear,
    vae_pos: Tensor,
    vae: Vec<EncoderLayer>,
    vae_norm: Norm,
    vae_out: Linear,
}

fn conv(p: &mut Params, name: &str, input: usize, output: usize) -> Result<Conv2d, ActError> {
    let fan = input * 9;
    let w = p.get(
        &format!("{name}.weight"),
        &[output, input, 3, 3],
        Init::FanIn(fan),
    )?;
    let b = p.get(&format!("{name}.bias"), &[output], Init::FanIn(fan))?;
    let cfg = Conv2dConfig {
        padding: 1,
        stride: 2,
        dilation: 1,
        groups: 1,
        cudnn_fwd_algo: None,
    };
    Ok(Conv2d::new(w, Some(b), cfg))
}

impl Network {
    /// Build the network, drawing or reading its tensors from `p`.
    pub(crate) fn new(config: &ActConfig, p: &mut Params) -> Result<Self, ActError> {
        config.check()?;
        let c = config;
        let d = c.d_model;
        let (gh, gw) = c.grid();
        let layers =
            |p: &mut Params, name: &str, n: usize| -> Result<Vec<EncoderLayer>, ActError> {
                (0..n)
                    .map(|i| EncoderLayer::new(p, &format!("{name}.{i}"), d, c.heads, c.ff_dim))
                    .collect()
            };
        let embed = Init::Normal(EMBED_STD);
        Ok(Network {
            config: c.clone(),
            conv1: conv(p, "backbone.conv1", 2, c.conv_channels[0])?,
            conv2: conv(p, "backbone.conv2", c.conv_channels[0], c.conv_channels[1])?,
            image_proj: linear(p, "backbone.proj", c.conv_channels[1], d)?,
            image_pos: p.get("backbone.pos", &[gh * gw, d], embed)?,
            force_in: linear(p, "obs.force", 3, d)?,
            tip_in: linear(p, "obs.tip", 3, d)?,
            latent_in: linear(p, "obs.latent", c.latent, d)?,
            state_pos: p.get("obs.pos", &[3, d], embed)?,
            encoder: layers(p, "encoder", c.encoder_layers)?,
            encoder_norm: Norm::new(p, "encoder.norm", d)?,
            queries: p.get("decoder.queries", &[c.chunk, d], embed)?,
            decoder: (0..c.decoder_layers)
                .map(|i| DecoderLayer::new(p, &format!("decoder.{i}"), d, c.heads, c.ff_dim))
                .collect::<Result<_, _>>()?,
            decoder_norm: Norm::new(p, "decoder.norm", d)?,
            head: linear(p, "decoder.head", d, 3)?,
            vae_cls: p.get("vae.cls", &[1, d], embed)?,
            vae_force: linear(p, "vae.force", 3, d)?,
            vae_tip: linear(p, "vae.tip", 3, d)?,
            vae_action: linear(p, "vae.action", 3, d)?,
            vae_pos: p.get("vae.pos", &[c.chunk + 3, d], embed)?,
            vae: layers(p, "vae", c.vae_layers)?,
            vae_norm: Norm::new(p, "vae.norm", d)?,
            vae_out: linear(p, "vae.out", d, 2 * c.latent)?,
        })
    }

    /// A [b, n, d] copy of a [n, d] parameter.
    fn batch_of(t: &Tensor, b: usize) -> Result<Tensor, ActError> {
        let (n, d) = t.dims2()?;
        Ok(t.unsqueeze(0)?.broadcast_as((b, n, d))?.contiguous()?)
    }

    /// Predicted chunks [b, k, 3] from images [b, 2, h, w], force and tip [b, 3] and the
    /// latent z [b, latent] (all normalised).
    pub(crate) fn forward(
        &self,
        images: &Tensor,
        force: &Tensor,
        tip: &Tensor,
        z: &Tensor,
    ) -> Result<Tensor, ActError> {
        let b = images.dim(0)?;
        let d = self.config.d_model;
        let grid = self
            .conv2
            .forward(&self.conv1.forward(images)?.relu()?)?
            .relu()?;
        let (_, ch, gh, gw) = grid.dims4()?;
        let cells = grid
            .reshape((b, ch, gh * gw))?
            .transpose(1, 2)?
            .contiguous()?;
        let image = self
            .image_proj
            .forward(&cells)?
            .broadcast_add(&self.image_pos.unsqueeze(0)?)?;
        let state = Tensor::stack(
            &[
                self.latent_in.forward(z)?,
                self.force_in.forward(force)?,
                self.tip_in.forward(tip)?,
            ],
            1,
        )?
        .broadcast_add(&self.state_pos.unsqueeze(0)?)?;
        let mut memory = Tensor::cat(&[state, image], 1)?;
        for layer in &self.encoder {
            memory = layer.forward(&memory)?;
        }
        let memory = self.encoder_norm.forward(&memory)?;
        let mut x = Self::batch_of(&self.queries, b)?;
        for layer in &self.decoder {
            x = layer.forward(&x, &memory)?;
        }
        let x = self.decoder_norm.forward(&x)?;
        debug_assert_eq!(x.dim(2)?, d);
        Ok(self.head.forward(&x)?)
    }

    /// The CVAE posterior's mean and log-variance [b, latent] for demonstrated chunks
    /// `actions` [b, k, 3] on the state (force, tip [b, 3]).
    pub(crate) fn posterior(
        &self,
        force: &Tensor,
        tip: &Tensor,
        actions: &Tensor,
    ) -> Result<(Tensor, Tensor), ActError> {
        let b = force.dim(0)?;
        let tokens = Tensor::cat(
            &[
                Self::batch_of(&self.vae_cls, b)?,
                self.vae_force.forward(force)?.unsqueeze(1)?,
                self.vae_tip.forward(tip)?.unsqueeze(1)?,
                self.vae_action.forward(actions)?,
            ],
            1,
        )?
        .broadcast_add(&self.vae_pos.unsqueeze(0)?)?;
        let mut x = tokens;
        for layer in &self.vae {
            x = layer.forward(&x)?;
        }
        let cls = self.vae_norm.forward(&x.narrow(1, 0, 1)?.squeeze(1)?)?;
        let out = self.vae_out.forward(&cls)?;
        let l = self.config.latent;
        Ok((out.narrow(D::Minus1, 0, l)?, out.narrow(D::Minus1, l, l)?))
    }
}
