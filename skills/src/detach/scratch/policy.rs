//! The set of scratch policies a tree can name.

use std::sync::Arc;

use hal::{ControlMode, Vec3};

use super::{ActPolicy, ChunkModel, Expert, MotionPlan, Observation};
use crate::motion::move_to::impedance_mode;

/// A policy's name in tree files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PolicyKind {
    /// The motion-planning baseline.
    Mp,
    /// The scripted expert with force feedback.
    ExpertFf,
    /// The scripted expert without force feedback.
    ExpertNf,
    /// ACT trained on force-feedback demonstrations.
    FfAct,
    /// ACT trained on demonstrations without force feedback.
    NfAct,
    /// The ridge baseline fitted to force-feedback demonstrations.
    FfRidge,
    /// The ridge baseline fitted to demonstrations without force feedback.
    NfRidge,
}

/// Which kind of model file a learned policy runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// ACT ([`ActPolicy`]).
    Act,
    /// Ridge regression ([`ChunkModel`]).
    Ridge,
}

impl PolicyKind {
    /// Every policy, in table order.
    pub const ALL: [PolicyKind; 7] = [
        PolicyKind::Mp,
        PolicyKind::NfRidge,
        PolicyKind::FfRidge,
        PolicyKind::NfAct,
        PolicyKind::FfAct,
        PolicyKind::ExpertNf,
        PolicyKind::ExpertFf,
    ];

    /// Every name a tree may give: each policy's [`PolicyKind::name`], in the order of
    /// [`PolicyKind::ALL`], and `expert` (the scripted expert with force feedback).
    pub const NAMES: [&'static str; 8] = [
        "mp",
        "nf_ridge",
        "ff_ridge",
        "nf_act",
        "ff_act",
        "expert_nf",
        "expert_ff",
        "expert",
    ];

    /// The name trees and the CLI use.
    pub fn name(self) -> &'static str {
        match self {
            PolicyKind::Mp => "mp",
            PolicyKind::ExpertFf => "expert_ff",
            PolicyKind::ExpertNf => "expert_nf",
            PolicyKind::FfAct => "ff_act",
            PolicyKind::NfAct => "nf_act",
            PolicyKind::FfRidge => "ff_ridge",
            PolicyKind::NfRidge => "nf_ridge",
        }
    }

    /// Parse a name (`expert` is `expert_ff`).
    pub fn parse(s: &str) -> Result<Self, String> {
        if s == "expert" {
            return Ok(PolicyKind::ExpertFf);
        }
        if let Some(side) = s.strip_suffix("_il").filter(|p| *p == "ff" || *p == "nf") {
            return Err(format!(
                "unknown policy {s:?}: the ridge model once called {s} is now {side}_ridge, \
                 and ACT is {side}_act"
            ));
        }
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown policy {s:?}: use one of {}",
                    Self::ALL.map(|k| k.name()).join(", ")
                )
            })
    }

    /// Whether it runs a trained model.
    pub fn learned(self) -> bool {
        self.model().is_some()
    }

    /// The kind of model a learned policy runs.
    pub fn model(self) -> Option<ModelKind> {
        match self {
            PolicyKind::FfAct | PolicyKind::NfAct => Some(ModelKind::Act),
            PolicyKind::FfRidge | PolicyKind::NfRidge => Some(ModelKind::Ridge),
            _ => None,
        }
    }

    /// Whether it is a scripted expert (and with force feedback).
    pub fn expert(self) -> Option<bool> {
        match self {
            PolicyKind::ExpertFf => Some(true),
            PolicyKind::ExpertNf => Some(false),
            _ => None,
        }
    }
}

/// A policy during one attempt.
#[derive(Clone, Debug)]
pub enum Policy {
    /// The baseline; `None` until it has planned on the first frame.
    Mp(Option<MotionPlan>),
    /// A scripted expert (boxed: its random stream is large).
    Expert(Box<Expert>),
    /// The ridge baseline.
    Ridge(Arc<ChunkModel>),
    /// ACT.
    Act(Arc<ActPolicy>),
}

impl Policy {
    /// How the arm executes its actions: the baseline under position control, the others
    /// compliant (the operators teleoperated an impedance-controlled arm).
    pub fn mode(&self) -> ControlMode {
        match self {
            Policy::Mp(_) => ControlMode::Position,
            _ => impedance_mode(),
        }
    }

    /// The next `chunk` actions (tip frame, m) for an observation at step `period` s;
    /// an error when a model fails to run.
    pub fn act(
        &mut self,
        obs: &Observation,
        chunk: usize,
        period: f64,
    ) -> Result<Vec<Vec3>, String> {
        let mut c = match self {
            Policy::Mp(Some(plan)) => return Ok(plan.act(obs, chunk, period)),
            Policy::Mp(None) => return Ok(vec![Vec3::zeros(); chunk]),
            Policy::Expert(e) => return Ok(e.act(obs, chunk, period)),
            Policy::Ridge(m) => m.predict(obs),
            Policy::Act(m) => m.predict(obs).map_err(|e| e.to_string())?,
        };
        c.resize(chunk, *c.last().unwrap_or(&Vec3::zeros()));
        Ok(c)
    }

    /// Whether it looks at the camera's masks at every step.
    pub fn sees_masks(&self) -> bool {
        matches!(self, Policy::Ridge(_) | Policy::Act(_))
    }

    /// Whether the policy has finished its stroke.
    pub fn done(&self, obs: &Observation) -> bool {
        match self {
            Policy::Mp(Some(plan)) => plan.done(),
            Policy::Expert(e) => obs.tip.x >= e.params().travel,
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_policy_name_parses_back_and_unknown_names_list_the_choices() {
        for k in PolicyKind::ALL {
            assert_eq!(PolicyKind::parse(k.name()), Ok(k));
        }
        assert_eq!(PolicyKind::parse("expert"), Ok(PolicyKind::ExpertFf));
        for (k, name) in PolicyKind::ALL.iter().zip(PolicyKind::NAMES) {
            assert_eq!(k.name(), name);
        }
        for name in PolicyKind::NAMES {
            assert!(PolicyKind::parse(name).is_ok(), "{name}");
        }
        let e = PolicyKind::parse("act").unwrap_err();
        assert!(e.contains("mp, nf_ridge, ff_ridge, nf_act, ff_act"), "{e}");
        let e = PolicyKind::parse("ff_il").unwrap_err();
        assert!(e.contains("now ff_ridge") && e.contains("ff_act"), "{e}");
        assert_eq!(PolicyKind::FfAct.model(), Some(ModelKind::Act));
        assert_eq!(PolicyKind::NfRidge.model(), Some(ModelKind::Ridge));
        assert_eq!(PolicyKind::Mp.model(), None);
    }
}
