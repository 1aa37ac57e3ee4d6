//! The policies behind ScratchTapeEdge: what the nail does, step by step, to lift a tape's
//! end (the paper's tape initial detachment).
//!
//! A policy maps an [`Observation`] — the force of the fingertip on the surface (3), the
//! wrist camera's tape and fingertip masks, and the fingertip's displacement since the
//! attempt began — to an action chunk: C future fingertip displacements Δp, in the tip
//! frame (x along the tape, into it; z into the surface), one per policy step. The node
//! executes them with ACT's temporal ensembling ([`crate::detach::TipEnsemble`]).
//!
//! - [`MotionPlan`] (`mp`): the paper's baseline, a reference along the tape's centre line
//!   (skeleton → back-projection) pressed a fixed depth into the surface, tracked under
//!   position control with a PID on the tip's position.
//! - [`Expert`] (`expert_ff`, `expert_nf`): a scripted operator standing in for the
//!   paper's teleoperation, with force feedback (it regulates the pressing force) or
//!   without (it presses to a depth it chose, as an operator who only sees the tip does).
//! - [`ActPolicy`] (`ff_act`, `nf_act`): ACT, the paper's policy — a transformer
//!   encoder–decoder over the masks, force and tip displacement, trained as a CVAE on one
//!   expert's demonstrations (the `skills_act` crate).
//! - [`ChunkModel`] (`ff_ridge`, `nf_ridge`): a baseline learned from the same
//!   demonstrations, ridge regression from hand-made features to the chunk.

mod act;
mod demo;
pub(crate) mod expert;
mod features;
mod learned;
mod mp;
mod observation;
mod policy;

pub use act::{ActPolicy, frame};
pub use demo::{DemoSink, DemoStep, Episode, RleMask};
pub use expert::{Expert, ExpertParams};
pub use features::{FEATURE_SET, FEATURES, features};
pub use learned::{ChunkModel, FitReport, ModelError};
pub use mp::{MotionPlan, MpParams};
pub use observation::Observation;
pub use policy::{ModelKind, Policy, PolicyKind};
