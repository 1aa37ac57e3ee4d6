//! Training the learned detachment policies on demonstrations: ACT (the `skills_act`
//! crate) and the ridge baseline ([`ChunkModel`]).

use skills::detach::scratch::{ChunkModel, Episode, FitReport, ModelError, frame};
use skills_act::{ActError, ActModel, Demo, EpochReport, Progress, TrainSettings};

/// Episodes as ACT's demonstrations: each step's observation pooled to the model's image.
pub fn act_demos(episodes: &[Episode], settings: &TrainSettings) -> Result<Vec<Demo>, ActError> {
    let size = (settings.config.image_w, settings.config.image_h);
    episodes
        .iter()
        .enumerate()
        .map(|(e, ep)| {
            let mut demo = Demo {
                frames: Vec::with_capacity(ep.steps.len()),
                actions_m: Vec::with_capacity(ep.steps.len()),
            };
            for (t, step) in ep.steps.iter().enumerate() {
                let obs = step
                    .observation()
                    .map_err(|why| ActError::Data(format!("episode {e}, step {t}: {why}")))?;
                demo.frames.push(frame(&obs, size));
                demo.actions_m.push(step.action);
            }
            Ok(demo)
        })
        .collect()
}

/// The policy step every episode was recorded at, or why there is none.
pub fn period_s(episodes: &[Episode]) -> Result<f64, String> {
    let p = episodes
        .first()
        .map(|e| e.period_s)
        .ok_or_else(|| "no demonstrations".to_string())?;
    match episodes.iter().find(|e| e.period_s != p) {
        Some(e) => Err(format!(
            "episodes mix policy steps of {p} s and {} s",
            e.period_s
        )),
        None => Ok(p),
    }
}

/// Train ACT on episodes; `progress` hears of each batch and epoch.
pub fn train_act(
    episodes: &[Episode],
    settings: &TrainSettings,
    progress: impl FnMut(Progress<'_>),
) -> Result<(ActModel, Vec<EpochReport>), ActError> {
    let period = period_s(episodes).map_err(ActError::Data)?;
    let demos = act_demos(episodes, settings)?;
    skills_act::train(&demos, period, settings, progress)
}

/// Mini-batches per epoch of ACT training on these episodes (the progress bar's unit).
pub fn act_batches(episodes: &[Episode], batch: usize) -> usize {
    let held = skills_act::train::held_out(episodes.len());
    let steps: usize = episodes[..episodes.len() - held]
        .iter()
        .map(|e| e.steps.len())
        .sum();
    steps.div_ceil(batch.max(1))
}

/// Fit the ridge baseline.
pub fn train_ridge(
    episodes: &[Episode],
    chunk: usize,
    ridge: f64,
) -> Result<(ChunkModel, FitReport), ModelError> {
    ChunkModel::fit(episodes, chunk, ridge)
}
