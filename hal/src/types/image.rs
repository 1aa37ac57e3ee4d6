//! Camera images: intrinsics, masks and depth.

use std::time::Duration;

use super::spatial::Vec3;

/// Pinhole intrinsics (pixels).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Intrinsics {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Focal length in x.
    pub fx: f64,
    /// Focal length in y.
    pub fy: f64,
    /// Principal point x.
    pub cx: f64,
    /// Principal point y.
    pub cy: f64,
}

impl Intrinsics {
    /// Pixel coordinates of a point in the camera frame (z forward), if in front and in view.
    pub fn project(&self, p: &Vec3) -> Option<(f64, f64)> {
        if p.z <= 1e-9 {
            return None;
        }
        let u = self.fx * p.x / p.z + self.cx;
        let v = self.fy * p.y / p.z + self.cy;
        (u >= 0.0 && v >= 0.0 && u < self.width as f64 && v < self.height as f64).then_some((u, v))
    }

    /// The camera-frame point at pixel (u, v) and depth z.
    pub fn back_project(&self, u: f64, v: f64, z: f64) -> Vec3 {
        Vec3::new((u - self.cx) * z / self.fx, (v - self.cy) * z / self.fy, z)
    }
}

/// A binary segmentation mask, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Mask {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `true` where the class is present.
    pub data: Vec<bool>,
}

impl Mask {
    /// An empty mask.
    pub fn new(width: u32, height: u32) -> Self {
        Mask {
            width,
            height,
            data: vec![false; (width * height) as usize],
        }
    }
    /// Value at pixel (u, v); false outside.
    pub fn get(&self, u: u32, v: u32) -> bool {
        u < self.width && v < self.height && self.data[(v * self.width + u) as usize]
    }
    /// Set pixel (u, v); ignored outside.
    pub fn set(&mut self, u: u32, v: u32, on: bool) {
        if u < self.width && v < self.height {
            self.data[(v * self.width + u) as usize] = on;
        }
    }
    /// Number of set pixels.
    pub fn count(&self) -> usize {
        self.data.iter().filter(|b| **b).count()
    }
}

/// A depth image in metres along the optical axis, row-major; NaN where nothing was seen.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Depth per pixel, m.
    pub data: Vec<f32>,
}

/// What a camera delivers at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraFrame {
    /// Capture time.
    pub stamp: Duration,
    /// Depth image.
    pub depth: DepthImage,
    /// Pixels showing tape.
    pub tape: Mask,
    /// Pixels showing the fingertip.
    pub fingertip: Mask,
}
