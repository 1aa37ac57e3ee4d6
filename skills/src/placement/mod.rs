//! Bimanual tape placement: the paper's Algorithm 1 on a skin mesh (pure computation).

mod algorithm;
mod residuals;

pub use algorithm::{PlanError, PlanParams, Side, TapePlan, plan};
pub use residuals::Residuals;
