//! Demonstrations as plain data: what `redress demos record` writes and training reads.

use std::sync::{Arc, Mutex};

use hal::{Mask, Vec3};
use serde::{Deserialize, Serialize};

use super::Observation;

/// A mask run-length encoded: alternating runs of clear and set pixels in row-major order,
/// starting with clear (a camera mask of a few blobs is a few hundred runs, not 4,800
/// pixels).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RleMask {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Run lengths, clear first.
    pub runs: Vec<u32>,
}

impl RleMask {
    /// Encode a mask.
    pub fn encode(mask: &Mask) -> Self {
        let mut runs = Vec::new();
        let mut value = false;
        let mut run = 0u32;
        for &px in &mask.data {
            if px == value {
                run += 1;
            } else {
                runs.push(run);
                value = px;
                run = 1;
            }
        }
        runs.push(run);
        RleMask {
            width: mask.width,
            height: mask.height,
            runs,
        }
    }

    /// Decode, checking that the runs fill the image exactly.
    pub fn decode(&self) -> Result<Mask, String> {
        let n = u64::from(self.width) * u64::from(self.height);
        let total: u64 = self.runs.iter().map(|r| u64::from(*r)).sum();
        if total != n {
            return Err(format!(
                "mask runs cover {total} pixels, a {}×{} mask has {n}",
                self.width, self.height
            ));
        }
        let mut data = Vec::with_capacity(n as usize);
        for (i, r) in self.runs.iter().enumerate() {
            data.extend(std::iter::repeat_n(i % 2 == 1, *r as usize));
        }
        Ok(Mask {
            width: self.width,
            height: self.height,
            data,
        })
    }
}

/// One recorded step: the observation and the displacement the expert commanded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DemoStep {
    /// Time since the attempt began, s.
    pub t: f64,
    /// Force of the fingertip on the surface, tip frame, N.
    pub force: [f64; 3],
    /// Fingertip displacement since the start, tip frame, m.
    pub tip: [f64; 3],
    /// Tape mask.
    pub tape: RleMask,
    /// Fingertip mask.
    pub fingertip: RleMask,
    /// The commanded displacement for the next step, tip frame, m.
    pub action: [f64; 3],
}

impl DemoStep {
    /// Record an observation and the action taken on it.
    pub fn new(obs: &Observation, action: Vec3) -> Self {
        DemoStep {
            t: obs.t,
            force: obs.force.into(),
            tip: obs.tip.into(),
            tape: RleMask::encode(&obs.tape),
            fingertip: RleMask::encode(&obs.fingertip),
            action: action.into(),
        }
    }

    /// The observation back.
    pub fn observation(&self) -> Result<Observation, String> {
        Ok(Observation {
            t: self.t,
            force: self.force.into(),
            tip: self.tip.into(),
            tape: self.tape.decode()?,
            fingertip: self.fingertip.decode()?,
        })
    }

    /// The action.
    pub fn action(&self) -> Vec3 {
        self.action.into()
    }
}

/// One demonstration: an attempt from the aligned nail to the end of the scratch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Episode {
    /// Scenario name (e.g. `phantom`, `roll20`).
    pub scenario: String,
    /// The world's seed.
    pub seed: u64,
    /// Which expert (`expert_ff` or `expert_nf`).
    pub expert: String,
    /// Policy step, s.
    pub period_s: f64,
    /// Effective removal length the attempt reached, mm.
    pub erl_mm: f64,
    /// The steps, in order.
    pub steps: Vec<DemoStep>,
}

/// Where ScratchTapeEdge puts each step when it records a demonstration.
pub type DemoSink = Arc<Mutex<Vec<DemoStep>>>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_survive_run_length_encoding_and_bad_runs_are_refused() {
        let mut m = Mask::new(7, 5);
        for (u, v) in [(0, 0), (1, 0), (6, 4), (3, 2), (4, 2)] {
            m.set(u, v, true);
        }
        let rle = RleMask::encode(&m);
        assert_eq!(
            rle.runs[0], 0,
            "starts with an empty clear run when pixel 0 is set"
        );
        assert_eq!(rle.decode().unwrap(), m);
        assert_eq!(RleMask::encode(&Mask::new(3, 3)).runs, vec![9]);
        let mut bad = rle.clone();
        bad.runs.push(1);
        assert!(bad.decode().unwrap_err().contains("36 pixels"));
    }
}
