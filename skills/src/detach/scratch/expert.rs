//! The scripted expert: an operator's strategy at a tape's edge, with or without feeling
//! the force — the two demonstration sets of the paper.
//!
//! In the tip frame (x into the tape, z into the surface), per policy step of length T:
//!
//! - **along the tape**: Δx = v·T while the tip has travelled less than `travel`, then 0;
//! - **across**: Δy = −y/4, back towards the line it started on;
//! - **into the surface**, with force feedback: Δz = g·(F* − F_z)/K, a proportional
//!   force regulator on the measured pressing force F_z, with K = 500 N/m the impedance
//!   the node executes with and g = 0.3 (a third of the error per step: no overshoot at
//!   T = 50 ms); without it: Δz = clamp(d − z_c, ±r·T), the commanded depth z_c driven to
//!   a depth d below the first touch that the operator chose by eye. |Δz| ≤ 0.4 mm a step.
//!
//! Operators differ: each demonstration draws v, F* or d from its seed (uniform within the
//! ranges of [`ExpertParams::draw`]), and a hand's tremor adds N(0, 0.02 mm) per axis and
//! step. The same seed gives the same operator.

use hal::Vec3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::Observation;

/// Impedance stiffness the node executes expert and learned actions with, N/m.
pub const EXPERT_STIFFNESS: f64 = 500.0;
const GAIN: f64 = 0.3;
const MAX_DZ: f64 = 0.0004;
const DEPTH_RATE: f64 = 0.004;
const TREMOR: f64 = 0.00002;

/// One operator's strategy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExpertParams {
    /// Whether the operator feels the force.
    pub feedback: bool,
    /// Speed along the tape, m/s.
    pub speed: f64,
    /// Pressing force aimed at with feedback, N.
    pub force: f64,
    /// Depth pressed to without feedback, m (of the commanded target below the first
    /// touch; the surface and the impedance share it).
    pub depth: f64,
    /// Length of the stroke along the tape, m.
    pub travel: f64,
}

impl ExpertParams {
    /// The operator of demonstration `seed`: v ∈ [3, 5] mm/s, F* ∈ [1.6, 2.4] N,
    /// d ∈ [6, 10] mm, a 30 mm stroke.
    pub fn draw(feedback: bool, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x00E4_BE57);
        ExpertParams {
            feedback,
            speed: rng.random_range(0.003..0.005),
            force: rng.random_range(1.6..2.4),
            depth: rng.random_range(0.006..0.010),
            travel: 0.03,
        }
    }

    /// The median operator (for runs that are not demonstrations).
    pub fn typical(feedback: bool) -> Self {
        ExpertParams {
            feedback,
            speed: 0.004,
            force: 2.0,
            depth: 0.008,
            travel: 0.03,
        }
    }
}

/// The expert during one attempt.
#[derive(Clone, Debug)]
pub struct Expert {
    params: ExpertParams,
    commanded_depth: f64,
    rng: ChaCha8Rng,
    tremor: Normal<f64>,
}

impl Expert {
    /// An expert with these parameters; `seed` drives its tremor.
    pub fn new(params: ExpertParams, seed: u64) -> Self {
        Expert {
            params,
            commanded_depth: 0.0,
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x007E_3B08),
            // A constant standard deviation is always valid.
            tremor: Normal::new(0.0, TREMOR).unwrap_or_else(|_| unreachable!()),
        }
    }

    /// Its parameters.
    pub fn params(&self) -> &ExpertParams {
        &self.params
    }

    /// The next `chunk` displacements for an observation, at policy step `period` s: the
    /// action now and the same planned for the steps after it.
    pub fn act(&mut self, obs: &Observation, chunk: usize, period: f64) -> Vec<Vec3> {
        let p = &self.params;
        let dx = if obs.tip.x < p.travel {
            p.speed * period
        } else {
            0.0
        };
        let dy = -obs.tip.y / 4.0;
        let dz = if p.feedback {
            GAIN * (p.force - obs.pressing()) / EXPERT_STIFFNESS
        } else {
            (p.depth - self.commanded_depth).clamp(-DEPTH_RATE * period, DEPTH_RATE * period)
        }
        .clamp(-MAX_DZ, MAX_DZ);
        self.commanded_depth += dz;
        let mut tremor = || self.tremor.sample(&mut self.rng);
        let a = Vec3::new(dx + tremor(), dy + tremor(), dz + tremor());
        vec![a; chunk.max(1)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hal::Mask;

    fn obs(fz: f64, x: f64) -> Observation {
        Observation {
            t: 0.0,
            force: Vec3::new(0.0, 0.0, fz),
            tip: Vec3::new(x, 0.0, 0.0),
            tape: Mask::new(2, 2),
            fingertip: Mask::new(2, 2),
        }
    }

    #[test]
    fn with_feedback_it_regulates_force_and_without_it_presses_to_a_depth() {
        let mut ff = Expert::new(ExpertParams::typical(true), 1);
        assert!(
            ff.act(&obs(0.5, 0.0), 3, 0.05)[0].z > 0.0,
            "too light: press"
        );
        assert!(
            ff.act(&obs(4.0, 0.0), 3, 0.05)[0].z < 0.0,
            "too hard: ease off"
        );
        let mut nf = Expert::new(ExpertParams::typical(false), 1);
        // Whatever the force, it goes down at 4 mm/s until 8 mm, then stays.
        let depth: f64 = (0..100).map(|_| nf.act(&obs(9.0, 0.0), 1, 0.05)[0].z).sum();
        assert!((depth - 0.008).abs() < 0.0005, "{depth}");
        let a = nf.act(&obs(0.0, 0.0), 4, 0.05);
        assert_eq!(a.len(), 4);
        assert!((a[0].x - 0.0002).abs() < 1e-4, "4 mm/s for 50 ms");
        assert!(
            nf.act(&obs(0.0, 0.031), 1, 0.05)[0].x.abs() < 1e-4,
            "stroke over"
        );
    }

    #[test]
    fn operators_differ_by_seed_and_repeat_with_it() {
        let a = ExpertParams::draw(true, 3);
        assert_eq!(a, ExpertParams::draw(true, 3));
        assert_ne!(a, ExpertParams::draw(true, 4));
        for s in 0..50 {
            let p = ExpertParams::draw(false, s);
            assert!((0.003..0.005).contains(&p.speed) && (0.006..0.010).contains(&p.depth));
        }
    }
}
