//! The learned policy's input: an observation as a fixed feature vector.
//!
//! Raw values (force, tip displacement, a few moments of the two masks) plus Gaussian
//! radial-basis bumps over the quantities a nail's behaviour turns on — pressing force,
//! travel along the tape, pressing depth and the drag along the surface — so that a model
//! linear in the features can still switch behaviour (press harder when light, stop at
//! the end of a stroke). The set is versioned by [`FEATURE_SET`], which model files carry.

use hal::Mask;

use super::Observation;

/// Name of this feature set, stored with a model so that it is never fed another.
pub const FEATURE_SET: &str = "tid-rbf-1";

/// (first centre, spacing, count) of each bump family, in the units below.
const PRESS_N: (f64, f64, usize) = (0.0, 1.0, 9);
const TRAVEL_MM: (f64, f64, usize) = (-5.0, 5.0, 10);
const DEPTH_MM: (f64, f64, usize) = (-4.0, 2.0, 7);
const DRAG_N: (f64, f64, usize) = (0.0, 1.0, 5);
/// Bias, force (3), tip (3), tape area and centroid (3), fingertip centroid (2).
const RAW: usize = 12;

/// Length of the feature vector.
pub const FEATURES: usize = RAW + PRESS_N.2 + TRAVEL_MM.2 + DEPTH_MM.2 + DRAG_N.2;

/// Area fraction and centroid (each in −1…1 across the image) of a mask; zeros when empty.
fn moments(m: &Mask) -> (f64, f64, f64) {
    let (mut n, mut su, mut sv) = (0usize, 0usize, 0usize);
    for (i, &px) in m.data.iter().enumerate() {
        if px {
            n += 1;
            su += i % m.width.max(1) as usize;
            sv += i / m.width.max(1) as usize;
        }
    }
    if n == 0 {
        return (0.0, 0.0, 0.0);
    }
    let (w, h) = (f64::from(m.width.max(1)), f64::from(m.height.max(1)));
    let nf = n as f64;
    (
        nf / (w * h),
        2.0 * (su as f64 / nf + 0.5) / w - 1.0,
        2.0 * (sv as f64 / nf + 0.5) / h - 1.0,
    )
}

fn bumps(out: &mut [f64], x: f64, (first, spacing, count): (f64, f64, usize)) {
    for (k, o) in out.iter_mut().take(count).enumerate() {
        let d = (x - (first + spacing * k as f64)) / spacing;
        *o = (-0.5 * d * d).exp();
    }
}

/// The feature vector of an observation.
pub fn features(obs: &Observation) -> [f64; FEATURES] {
    let mut f = [0.0; FEATURES];
    let tip_mm = obs.tip * 1e3;
    let (area, tu, tv) = moments(&obs.tape);
    let (_, fu, fv) = moments(&obs.fingertip);
    let raw = [
        1.0,
        obs.force.x,
        obs.force.y,
        obs.force.z,
        tip_mm.x,
        tip_mm.y,
        tip_mm.z,
        area,
        tu,
        tv,
        fu,
        fv,
    ];
    f[..RAW].copy_from_slice(&raw);
    let mut at = RAW;
    for (x, family) in [
        (obs.pressing(), PRESS_N),
        (tip_mm.x, TRAVEL_MM),
        (tip_mm.z, DEPTH_MM),
        (obs.tangential(), DRAG_N),
    ] {
        bumps(&mut f[at..at + family.2], x, family);
        at += family.2;
    }
    // A non-finite reading must not poison the model's output: it reads as "nothing".
    for v in &mut f {
        if !v.is_finite() {
            *v = 0.0;
        }
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;
    use hal::Vec3;

    fn obs(force: Vec3, tip: Vec3) -> Observation {
        let mut tape = Mask::new(10, 10);
        for u in 0..10 {
            tape.set(u, 7, true);
        }
        Observation {
            t: 0.0,
            force,
            tip,
            tape,
            fingertip: Mask::new(10, 10),
        }
    }

    #[test]
    fn features_carry_the_raw_values_mask_moments_and_one_bump_per_centre() {
        let f = features(&obs(Vec3::new(-0.5, 0.0, 3.0), Vec3::new(0.01, 0.0, 0.002)));
        assert_eq!(f[0], 1.0);
        assert_eq!(&f[1..4], &[-0.5, 0.0, 3.0]);
        assert!((f[4] - 10.0).abs() < 1e-12 && (f[6] - 2.0).abs() < 1e-12);
        // A row of 10 pixels at v = 7 of 10: area 0.1, centroid (0, 0.5).
        assert!((f[7] - 0.1).abs() < 1e-12 && f[8].abs() < 1e-12 && (f[9] - 0.5).abs() < 1e-12);
        assert_eq!((f[10], f[11]), (0.0, 0.0), "an empty mask has zero moments");
        // The pressing bump centred on 3 N peaks at 1; its neighbours are e^(−1/2).
        let press = &f[RAW..RAW + PRESS_N.2];
        assert!((press[3] - 1.0).abs() < 1e-12);
        assert!((press[2] - (-0.5f64).exp()).abs() < 1e-12);
        assert_eq!(f.len(), FEATURES);
    }

    #[test]
    fn a_non_finite_reading_gives_finite_features() {
        let f = features(&obs(Vec3::new(f64::NAN, 0.0, f64::INFINITY), Vec3::zeros()));
        assert!(f.iter().all(|v| v.is_finite()));
    }
}
