//! The sizes of an ACT model: recorded with its weights, so a file says what it is.

use serde::{Deserialize, Serialize};

use crate::ActError;

/// Sizes and training weights of an ACT model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActConfig {
    /// Actions per predicted chunk, k.
    pub chunk: usize,
    /// Height of the pooled mask image the backbone sees, pixels.
    pub image_h: usize,
    /// Width of the pooled mask image, pixels.
    pub image_w: usize,
    /// Channels of the backbone's first and second convolutions.
    pub conv_channels: [usize; 2],
    /// Token width of the transformer, d.
    pub d_model: usize,
    /// Attention heads (divides `d_model`).
    pub heads: usize,
    /// Hidden width of each feed-forward block.
    pub ff_dim: usize,
    /// Layers of the observation encoder.
    pub encoder_layers: usize,
    /// Layers of the action decoder.
    pub decoder_layers: usize,
    /// Layers of the CVAE's action encoder (training only).
    pub vae_layers: usize,
    /// Size of the CVAE latent z.
    pub latent: usize,
    /// Weight β of the KL term: loss = L1 + β·KL.
    pub kl_weight: f64,
}

impl ActConfig {
    /// The configuration `redress train tid --model act` uses by default: the ACT paper's
    /// shape (CNN backbone, encoder–decoder, CVAE, β = 10), scaled to 80×60 masks pooled
    /// to 21×17 and to a few thousand training steps on two CPU cores.
    pub fn standard(chunk: usize) -> Self {
        ActConfig {
            chunk,
            image_h: 17,
            image_w: 21,
            conv_channels: [8, 16],
            d_model: 32,
            heads: 4,
            ff_dim: 64,
            encoder_layers: 1,
            decoder_layers: 1,
            vae_layers: 1,
            latent: 8,
            kl_weight: 10.0,
        }
    }

    /// A very small model for tests.
    pub fn tiny(chunk: usize) -> Self {
        ActConfig {
            chunk,
            image_h: 5,
            image_w: 9,
            conv_channels: [4, 8],
            d_model: 16,
            heads: 2,
            ff_dim: 32,
            encoder_layers: 1,
            decoder_layers: 1,
            vae_layers: 1,
            latent: 4,
            kl_weight: 10.0,
        }
    }

    /// Height and width of the backbone's output grid (two stride-2 convolutions).
    pub fn grid(&self) -> (usize, usize) {
        let half = |n: usize| n.div_ceil(2);
        (half(half(self.image_h)), half(half(self.image_w)))
    }

    /// Refuse sizes the network cannot be built with.
    pub fn check(&self) -> Result<(), ActError> {
        let bad = |why: String| Err(ActError::Config(why));
        if self.chunk == 0 || self.chunk > 200 {
            return bad(format!("chunk {} is not in 1..=200", self.chunk));
        }
        if self.image_h == 0 || self.image_w == 0 || self.image_h > 480 || self.image_w > 640 {
            return bad(format!("image {}×{}", self.image_w, self.image_h));
        }
        // Each 3×3 stride-2 convolution must tile its input exactly: candle's backward
        // pass has no output padding for the row or column a stride would drop.
        if !(self.image_h - 1).is_multiple_of(4) || !(self.image_w - 1).is_multiple_of(4) {
            return bad(format!(
                "image {}×{}: width and height must be 4·n + 1 (two stride-2 convolutions)",
                self.image_w, self.image_h
            ));
        }
        for (name, v) in [
            ("conv_channels[0]", self.conv_channels[0]),
            ("conv_channels[1]", self.conv_channels[1]),
            ("d_model", self.d_model),
            ("heads", self.heads),
            ("ff_dim", self.ff_dim),
            ("encoder_layers", self.encoder_layers),
            ("decoder_layers", self.decoder_layers),
            ("vae_layers", self.vae_layers),
            ("latent", self.latent),
        ] {
            if v == 0 || v > 4096 {
                return bad(format!("{name} = {v} is not in 1..=4096"));
            }
        }
        if !self.d_model.is_multiple_of(self.heads) {
            return bad(format!(
                "{} heads do not divide d_model = {}",
                self.heads, self.d_model
            ));
        }
        if !(self.kl_weight.is_finite() && self.kl_weight >= 0.0) {
            return bad(format!(
                "kl_weight {} is not finite and ≥ 0",
                self.kl_weight
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_standard_config_is_valid_and_bad_sizes_are_named() {
        ActConfig::standard(10).check().unwrap();
        assert_eq!(ActConfig::standard(10).grid(), (5, 6));
        let mut c = ActConfig::tiny(4);
        c.image_w = 8;
        assert!(c.check().unwrap_err().to_string().contains("4·n + 1"));
        c = ActConfig::tiny(4);
        c.heads = 3;
        assert!(c.check().unwrap_err().to_string().contains("3 heads"));
        c = ActConfig::tiny(0);
        assert!(c.check().unwrap_err().to_string().contains("chunk 0"));
    }
}
