//! One observation as the network takes it: the masks pooled to the model's image size
//! and the two 3-vectors in millimetres and newtons.

use serde::{Deserialize, Serialize};

/// A binary mask, row-major (the camera's `Mask` without the hardware layer).
#[derive(Clone, Copy, Debug)]
pub struct MaskView<'a> {
    /// Width, pixels.
    pub width: usize,
    /// Height, pixels.
    pub height: usize,
    /// Pixels, row-major.
    pub data: &'a [bool],
}

/// The share of set pixels in each cell of an `out_w`×`out_h` grid over the mask (area
/// pooling: a thin tape edge survives as a partly filled cell, where subsampling would
/// drop it).
pub fn pool(mask: MaskView<'_>, out_w: usize, out_h: usize) -> Vec<f32> {
    let mut out = vec![0f32; out_w * out_h];
    let (w, h) = (mask.width, mask.height);
    if w == 0 || h == 0 || mask.data.len() != w * h {
        return out;
    }
    let mut counts = vec![0u32; out_w * out_h];
    for v in 0..h {
        let cv = v * out_h / h;
        for u in 0..w {
            let i = cv * out_w + u * out_w / w;
            counts[i] += 1;
            if mask.data[v * w + u] {
                out[i] += 1.0;
            }
        }
    }
    for (o, c) in out.iter_mut().zip(counts) {
        if c > 0 {
            *o /= c as f32;
        }
    }
    out
}

/// One observation, ready for the network.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Tape then fingertip channel, each `image_h`×`image_w`, cell fill 0…1.
    pub image: Vec<f32>,
    /// Force on the surface, tip frame, N.
    pub force: [f32; 3],
    /// Tip displacement since the attempt began, tip frame, mm.
    pub tip_mm: [f32; 3],
}

impl Frame {
    /// Pool the two masks to `w`×`h` and take force (N) and tip displacement (m); a
    /// non-finite reading reads as 0, so it cannot poison the output.
    pub fn new(
        tape: MaskView<'_>,
        fingertip: MaskView<'_>,
        force: [f64; 3],
        tip_m: [f64; 3],
        (w, h): (usize, usize),
    ) -> Self {
        let mut image = pool(tape, w, h);
        image.extend(pool(fingertip, w, h));
        let finite = |v: f64| if v.is_finite() { v as f32 } else { 0.0 };
        Frame {
            image,
            force: force.map(finite),
            tip_mm: tip_m.map(|v| finite(v * 1e3)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pooling_keeps_the_share_of_set_pixels_per_cell() {
        // A 4×2 mask with its left column set, pooled to 2×1: the left cell is half full.
        let data = [true, false, false, false, true, false, false, false];
        let m = MaskView {
            width: 4,
            height: 2,
            data: &data,
        };
        assert_eq!(pool(m, 2, 1), vec![0.5, 0.0]);
        let f = Frame::new(m, m, [f64::NAN, 0.0, 2.0], [0.001, 0.0, 0.0], (2, 1));
        assert_eq!(f.image, vec![0.5, 0.0, 0.5, 0.0]);
        assert_eq!((f.force, f.tip_mm), ([0.0, 0.0, 2.0], [1.0, 0.0, 0.0]));
    }
}
