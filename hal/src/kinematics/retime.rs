//! Slowing a path where the joints cannot keep up, as a planner's time parameterisation
//! does: the poses stay, and only the stretches that need it take longer.
//!
//! Near a singularity a slow, smooth tool motion can need a fast joint motion. Slowing
//! the whole move by a fixed factor either is not enough there or wastes time everywhere
//! else; stretching each waypoint's segment to what its fastest joint needs is both
//! enough and no slower than necessary. Several arms moving together (a strip held
//! between two grips) are retimed by one common time warp, so they stay in step.

use std::time::Duration;

use thiserror::Error;

use super::chain::Chain;
use crate::types::{JointVector, Waypoint};

/// The shortest time a path's segment can take with every joint at its speed limit.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SegmentNeed {
    /// Seconds the segment needs (0 when the joints do not move).
    pub secs: f64,
    /// The joint that needs them, 0-based.
    pub joint: usize,
    /// That joint's motion over the segment, rad (unsigned).
    pub travel: f64,
}

/// What each segment of a joint path needs: segment `i` runs from `qs[i - 1]` (from
/// `q0` for the first) to `qs[i]`, at no joint faster than `headroom` times its limit.
pub fn segment_needs(
    chain: &Chain,
    q0: &JointVector,
    qs: &[JointVector],
    headroom: f64,
) -> Vec<SegmentNeed> {
    let limits = chain.velocity_limits() * headroom;
    let mut prev = *q0;
    qs.iter()
        .map(|q| {
            let mut need = SegmentNeed {
                secs: 0.0,
                joint: 0,
                travel: 0.0,
            };
            for (joint, (d, limit)) in (q - prev).iter().zip(limits.iter()).enumerate() {
                let secs = d.abs() / limit;
                if secs > need.secs {
                    need = SegmentNeed {
                        secs,
                        joint,
                        travel: d.abs(),
                    };
                }
            }
            prev = *q;
            need
        })
        .collect()
}

/// A segment that would have to be slowed more than allowed.
#[derive(Debug, Error, Clone, Copy, PartialEq)]
#[error("path {path}, waypoint {index}: the joints need {factor:.1}× the time given")]
pub struct TooSlow {
    /// Which of the paths, 0-based.
    pub path: usize,
    /// Its waypoint ending the segment, 0-based.
    pub index: usize,
    /// How many times its time the segment would need.
    pub factor: f64,
    /// What the joints need there.
    pub need: SegmentNeed,
    /// The segment's time as given, s.
    pub given: f64,
}

/// `paths` (each starting at time zero or later, times increasing) with one common time
/// warp applied, stretching every segment to at least what `needs` (one per waypoint, from
/// [`segment_needs`]) says, and nothing shortened. A segment needing more than
/// `max_stretch` times its time is refused: there the joints flip rather than move (a
/// singularity crossed, an IK branch changed) and slowing down would not make the motion
/// sensible.
pub fn retime(
    paths: &[&[Waypoint]],
    needs: &[Vec<SegmentNeed>],
    max_stretch: f64,
) -> Result<Vec<Vec<Waypoint>>, TooSlow> {
    // Every path's times on one grid, in nanoseconds so that the warp is exact.
    let mut grid: Vec<u128> = std::iter::once(0)
        .chain(
            paths
                .iter()
                .flat_map(|p| p.iter().map(|w| w.time.as_nanos())),
        )
        .collect();
    grid.sort_unstable();
    grid.dedup();
    // slope[k]: how much slower the interval grid[k]..grid[k + 1] runs.
    let mut slope = vec![1.0_f64; grid.len().saturating_sub(1)];
    for (path, (p, need)) in paths.iter().zip(needs).enumerate() {
        let mut start = 0_u128;
        for (index, (w, need)) in p.iter().zip(need).enumerate() {
            let end = w.time.as_nanos();
            let given = end.saturating_sub(start) as f64 * 1e-9;
            let factor = if need.secs <= 0.0 {
                1.0
            } else if given > 0.0 {
                need.secs / given
            } else {
                f64::INFINITY
            };
            if factor > max_stretch {
                return Err(TooSlow {
                    path,
                    index,
                    factor,
                    need: *need,
                    given,
                });
            }
            if factor > 1.0 {
                let (a, b) = (position(&grid, start), position(&grid, end));
                for s in &mut slope[a..b] {
                    *s = s.max(factor);
                }
            }
            start = end;
        }
    }
    // The warped time of each grid point: intervals rounded up, so that no segment comes
    // out a nanosecond short of its need.
    let mut warped = Vec::with_capacity(grid.len());
    let mut t = 0_u128;
    warped.push(0_u128);
    for (k, s) in slope.iter().enumerate() {
        let span = (grid[k + 1] - grid[k]) as f64;
        t += (span * s).ceil() as u128;
        warped.push(t);
    }
    let at = |time: Duration| {
        let n = warped[position(&grid, time.as_nanos())];
        Duration::from_nanos(u64::try_from(n).unwrap_or(u64::MAX))
    };
    Ok(paths
        .iter()
        .map(|p| {
            p.iter()
                .map(|w| Waypoint {
                    time: at(w.time),
                    pose: w.pose,
                })
                .collect()
        })
        .collect())
}

/// The index of `t` in `grid`, which holds it.
fn position(grid: &[u128], t: u128) -> usize {
    grid.binary_search(&t).unwrap_or_else(|i| i)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::types::Pose;

    fn path(times_ms: &[u64]) -> Vec<Waypoint> {
        times_ms
            .iter()
            .map(|t| Waypoint {
                time: Duration::from_millis(*t),
                pose: Pose::identity(),
            })
            .collect()
    }

    fn need(secs: f64) -> SegmentNeed {
        SegmentNeed {
            secs,
            joint: 3,
            travel: secs,
        }
    }

    fn ms(p: &[Waypoint]) -> Vec<f64> {
        p.iter().map(|w| w.time.as_secs_f64() * 1e3).collect()
    }

    #[test]
    fn only_the_segment_that_needs_it_is_slowed() {
        let p = path(&[0, 10, 20, 30]);
        let needs = vec![need(0.0), need(0.005), need(0.040), need(0.010)];
        let out = retime(&[&p], &[needs], 8.0).unwrap();
        assert_eq!(ms(&out[0]), vec![0.0, 10.0, 50.0, 60.0]);
    }

    #[test]
    fn arms_moving_together_share_the_warp() {
        let a = path(&[0, 10, 20]);
        let b = path(&[0, 10, 20]);
        let out = retime(
            &[&a, &b],
            &[
                vec![need(0.0), need(0.0), need(0.0)],
                vec![need(0.0), need(0.030), need(0.0)],
            ],
            8.0,
        )
        .unwrap();
        assert_eq!(ms(&out[0]), vec![0.0, 30.0, 40.0]);
        assert_eq!(out[0], out[1]);
    }

    #[test]
    fn different_grids_are_warped_consistently() {
        // b's segment 0..20 ms needs 40 ms: a's waypoint at 10 ms, half way, lands half
        // way through the stretched span.
        let a = path(&[0, 10, 20, 30]);
        let b = path(&[0, 20, 30]);
        let out = retime(
            &[&a, &b],
            &[vec![need(0.0); 4], vec![need(0.0), need(0.040), need(0.0)]],
            8.0,
        )
        .unwrap();
        assert_eq!(ms(&out[0]), vec![0.0, 20.0, 40.0, 50.0]);
        assert_eq!(ms(&out[1]), vec![0.0, 40.0, 50.0]);
    }

    #[test]
    fn a_flip_is_refused_not_slowed() {
        let p = path(&[0, 10, 20]);
        let err = retime(&[&p], &[vec![need(0.0), need(0.5), need(0.0)]], 8.0).unwrap_err();
        assert_eq!((err.path, err.index), (0, 1));
        assert!((err.factor - 50.0).abs() < 1e-9, "{err}");
    }

    #[test]
    fn motion_in_no_time_is_refused() {
        let p = path(&[0, 0, 10]);
        let err = retime(&[&p], &[vec![need(0.0), need(0.001), need(0.0)]], 8.0).unwrap_err();
        assert_eq!(err.index, 1);
        assert!(err.factor.is_infinite());
    }
}
