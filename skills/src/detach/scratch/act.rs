//! The ACT policy in the skill: an [`Observation`] as the network's [`Frame`] (the camera
//! masks pooled to the model's image size, force and tip displacement), and the chunk it
//! predicts as tip-frame displacements.
//!
//! The masks are what the wrist camera device returns today: the simulator's tape and
//! fingertip masks. When the camera gives segmented frames instead, they enter here
//! unchanged, as the same two channels.

use std::path::Path;

use hal::{Mask, Vec3};
use skills_act::{ActError, ActModel, Frame, MaskView};

use super::Observation;

/// A trained ACT policy, ready to run.
#[derive(Debug)]
pub struct ActPolicy {
    model: ActModel,
}

fn view(m: &Mask) -> MaskView<'_> {
    MaskView {
        width: m.width as usize,
        height: m.height as usize,
        data: &m.data,
    }
}

impl ActPolicy {
    /// Wrap a model.
    pub fn new(model: ActModel) -> Self {
        ActPolicy { model }
    }

    /// Read a model file (safetensors).
    pub fn load(path: &Path) -> Result<Self, ActError> {
        ActModel::load(path).map(Self::new)
    }

    /// The model.
    pub fn model(&self) -> &ActModel {
        &self.model
    }

    /// Actions per chunk.
    pub fn chunk(&self) -> usize {
        self.model.chunk()
    }

    /// The policy step its demonstrations were recorded at, s.
    pub fn period_s(&self) -> f64 {
        self.model.period_s()
    }

    /// An observation as the network's input.
    pub fn frame(&self, obs: &Observation) -> Frame {
        frame(obs, self.model.image_size())
    }

    /// The chunk of displacements (tip frame, m) for an observation.
    pub fn predict(&self, obs: &Observation) -> Result<Vec<Vec3>, ActError> {
        let chunk = self.model.predict(&self.frame(obs))?;
        Ok(chunk.into_iter().map(Vec3::from).collect())
    }
}

/// An observation as a network frame of `size` (width, height).
pub fn frame(obs: &Observation, size: (usize, usize)) -> Frame {
    Frame::new(
        view(&obs.tape),
        view(&obs.fingertip),
        obs.force.into(),
        obs.tip.into(),
        size,
    )
}
